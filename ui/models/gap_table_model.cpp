// SPDX-License-Identifier: GPL-3.0-or-later
#include "models/gap_table_model.h"

#include "document.h"

#include <trajfill/fill/donors.h>
#include <trajfill/fill/suspect.h>
#include <trajfill/gaps/gaps.h>

#include <QApplication>
#include <QBrush>
#include <QColor>
#include <QStyle>

#include <algorithm>

namespace trajfill::ui {

GapTableModel::GapTableModel(Document* document, QObject* parent)
    : QAbstractTableModel(parent)
    , m_document(document)
{
    connect(document, &Document::markersReset, this, [this] {
        m_marker = -1;
        rebuild();
    });
    connect(document, &Document::trajectoryChanged, this, &GapTableModel::rebuild);
    connect(document, &Document::notesChanged, this, &GapTableModel::rebuild);
    connect(document, &Document::propertiesChanged, this, &GapTableModel::rebuild);
    rebuild();
}

void GapTableModel::setMarker(int marker)
{
    if (marker == m_marker)
        return;
    m_marker = marker;
    rebuild();
}

void GapTableModel::rebuild()
{
    beginResetModel();
    m_rows.clear();
    if (m_document->hasTrial()) {
        const Trial& t = m_document->trial();
        const std::size_t n = t.markers.size();
        const bool one = m_marker >= 0 && static_cast<std::size_t>(m_marker) < n;
        SuspectOptions so;
        so.partners = physicalMarkers(t);
        auto addMarker = [&](std::size_t m) {
            for (const Gap& g : findGaps(t.markers[m].traj, m)) {
                Row r;
                r.marker = m;
                r.range = g.range;
                r.atStart = g.atStart;
                r.atEnd = g.atEnd;
                r.detail = m_document->refusal(m, g.range);
                r.state = r.detail.isEmpty() ? State::Open : State::Refused;
                if (r.state == State::Open && g.interior())
                    if (auto sg = checkGapEdges(t, m, g.range, so))
                        r.suspect = QString::fromStdString(sg->reason);
                m_rows.push_back(r);
            }
            const std::string& label = t.markers[m].label;
            for (const FillRecord& rec : t.fills) {
                if (rec.marker != label || rec.isEdit())
                    continue;
                Row r;
                r.marker = m;
                r.range = rec.range;
                r.state = State::Filled;
                r.detail = QString::fromStdString(rec.method);
                m_rows.push_back(r);
            }
        };
        if (one)
            addMarker(static_cast<std::size_t>(m_marker));
        else if (m_marker < 0)
            for (std::size_t m = 0; m < n; ++m)
                if (t.markers[m].traj.validCount() > 0) // a never-seen point has nothing to fill from
                    addMarker(m);
        std::stable_sort(m_rows.begin(), m_rows.end(), [](const Row& a, const Row& b) {
            return a.marker != b.marker ? a.marker < b.marker : a.range.begin < b.range.begin;
        });
    }
    endResetModel();
    emit rebuilt();
}

int GapTableModel::findRow(std::size_t marker, FrameRange range) const
{
    for (std::size_t i = 0; i < m_rows.size(); ++i)
        if (m_rows[i].marker == marker && m_rows[i].range == range)
            return static_cast<int>(i);
    return -1;
}

int GapTableModel::rowCount(const QModelIndex& parent) const
{
    return parent.isValid() ? 0 : static_cast<int>(m_rows.size());
}

int GapTableModel::columnCount(const QModelIndex& parent) const
{
    return parent.isValid() ? 0 : ColumnCount;
}

QVariant GapTableModel::data(const QModelIndex& index, int role) const
{
    if (!index.isValid() || index.row() >= rowCount() || index.column() >= ColumnCount)
        return {};
    const Row& r = m_rows[static_cast<std::size_t>(index.row())];
    const Trial& t = m_document->trial();
    const double ms = t.frameRate > 0 ? 1000.0 * static_cast<double>(r.range.size()) / t.frameRate : 0.0;
    if (role == Qt::DisplayRole || role == SortRole) {
        const bool sort = role == SortRole;
        switch (index.column()) {
        case Marker:
            return sort ? QVariant(static_cast<qulonglong>(r.marker))
                        : QVariant(QString::fromStdString(t.markers[r.marker].label));
        case First: return static_cast<qlonglong>(t.toFileFrame(r.range.begin));
        case Last: return static_cast<qlonglong>(t.toFileFrame(r.range.end - 1));
        case Frames: return static_cast<qlonglong>(r.range.size());
        case Milliseconds: return sort ? QVariant(ms) : QVariant(QString::number(ms, 'f', 0));
        case Status:
            switch (r.state) {
            case State::Open: {
                QString s = tr("open");
                if (r.atStart && r.atEnd)
                    s += tr(" (never seen)");
                else if (r.atStart)
                    s += tr(" (at start)");
                else if (r.atEnd)
                    s += tr(" (at end)");
                else if (!r.suspect.isEmpty())
                    s += tr(" (suspect)");
                return s;
            }
            case State::Filled: return tr("filled by %1").arg(r.detail);
            case State::Refused: return tr("refused: %1").arg(r.detail);
            }
        }
        return {};
    }
    if (role == Qt::ForegroundRole && index.column() == Status) {
        switch (r.state) {
        case State::Open: return QBrush(QColor(176, 0, 0));
        case State::Filled: return QBrush(QColor(0, 110, 0));
        case State::Refused: return QBrush(QColor(150, 90, 0));
        }
    }
    if (role == Qt::ToolTipRole && index.column() == Status && r.state == State::Refused)
        return r.detail;
    if (role == Qt::ToolTipRole && index.column() == Status && !r.suspect.isEmpty())
        return tr("Suspect: %1. Filling all gaps leaves it; select it to fill it on its own.").arg(r.suspect);
    if (role == Qt::DecorationRole && index.column() == Status && !r.suspect.isEmpty())
        return QApplication::style()->standardIcon(QStyle::SP_MessageBoxWarning);
    if (role == Qt::TextAlignmentRole && index.column() != Marker && index.column() != Status)
        return QVariant::fromValue(Qt::Alignment(Qt::AlignRight | Qt::AlignVCenter));
    return {};
}

QVariant GapTableModel::headerData(int section, Qt::Orientation orientation, int role) const
{
    if (orientation != Qt::Horizontal || role != Qt::DisplayRole)
        return QAbstractTableModel::headerData(section, orientation, role);
    switch (section) {
    case Marker: return tr("Marker");
    case First: return tr("First");
    case Last: return tr("Last");
    case Frames: return tr("Frames");
    case Milliseconds: return tr("ms");
    case Status: return tr("Status");
    }
    return {};
}

QString GapTableModel::emptyText() const
{
    if (!m_rows.empty() || !m_document->hasTrial() || m_document->trial().markers.empty())
        return {};
    const auto& markers = m_document->trial().markers;
    if (m_marker < 0 || static_cast<std::size_t>(m_marker) >= markers.size())
        return tr("The trial has no gaps.");
    return tr("%1 has no gaps.").arg(QString::fromStdString(markers[static_cast<std::size_t>(m_marker)].label));
}

} // namespace trajfill::ui
