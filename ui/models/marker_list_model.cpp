// SPDX-License-Identifier: GPL-3.0-or-later
#include "models/marker_list_model.h"

#include "document.h"

#include <trajfill/fill/donors.h>

#include <QBrush>
#include <QColor>
#include <QFont>

namespace trajfill::ui {

MarkerListModel::MarkerListModel(Document* document, QObject* parent) : QAbstractTableModel(parent), m_document(document)
{
    connect(document, &Document::markersReset, this, &MarkerListModel::reset);
    connect(document, &Document::trajectoryChanged, this, [this](int marker, qint64, qint64) { refreshRow(marker); });
    reset();
}

MarkerListModel::Row MarkerListModel::computeRow(std::size_t marker) const
{
    const Trial& t = m_document->trial();
    Row r;
    r.summary = summarizeGaps(t.markers[marker].traj, marker);
    r.modelOutput = isModelOutput(t, marker);
    const std::string& label = t.markers[marker].label;
    for (const auto& rec : t.fills)
        if (rec.marker == label)
            r.filledSamples += static_cast<std::size_t>(rec.range.size());
    return r;
}

void MarkerListModel::reset()
{
    beginResetModel();
    m_rows.clear();
    if (m_document->hasTrial()) {
        const std::size_t n = m_document->trial().markers.size();
        m_rows.reserve(n);
        for (std::size_t m = 0; m < n; ++m)
            m_rows.push_back(computeRow(m));
    }
    endResetModel();
}

void MarkerListModel::refreshRow(int marker)
{
    if (marker < 0 || marker >= rowCount())
        return;
    m_rows[static_cast<std::size_t>(marker)] = computeRow(static_cast<std::size_t>(marker));
    emit dataChanged(index(marker, 0), index(marker, ColumnCount - 1));
}

int MarkerListModel::rowCount(const QModelIndex& parent) const
{
    return parent.isValid() ? 0 : static_cast<int>(m_rows.size());
}

int MarkerListModel::columnCount(const QModelIndex& parent) const
{
    return parent.isValid() ? 0 : ColumnCount;
}

QVariant MarkerListModel::data(const QModelIndex& index, int role) const
{
    if (!index.isValid() || index.row() >= rowCount() || index.column() >= ColumnCount)
        return {};
    const auto row = static_cast<std::size_t>(index.row());
    const Row& r = m_rows[row];
    const GapSummary& s = r.summary;
    const bool hasGaps = s.gapCount > 0;
    switch (role) {
    case Qt::DisplayRole:
        switch (index.column()) {
        case Label:
            return QString::fromStdString(m_document->trial().markers[row].label);
        case Gaps:
            return hasGaps ? QVariant(static_cast<qulonglong>(s.gapCount)) : QVariant(QString());
        case Missing:
            return hasGaps ? QVariant(QString::number(s.missingPercent(), 'f', 1)) : QVariant(QString());
        case Longest:
            return hasGaps ? QVariant(static_cast<qlonglong>(s.longestGap)) : QVariant(QString());
        case Filled:
            return r.filledSamples ? QVariant(static_cast<qulonglong>(r.filledSamples)) : QVariant(QString());
        }
        break;
    case SortRole:
        switch (index.column()) {
        case Label:
            return QString::fromStdString(m_document->trial().markers[row].label).toLower();
        case Gaps:
            return static_cast<qulonglong>(s.gapCount);
        case Missing:
            return s.missingPercent();
        case Longest:
            return static_cast<qlonglong>(s.longestGap);
        case Filled:
            return static_cast<qulonglong>(r.filledSamples);
        }
        break;
    case MarkerIndexRole:
        return index.row();
    case Qt::ForegroundRole:
        if (r.modelOutput)
            return QBrush(QColor(110, 110, 140));
        if (s.neverSeen)
            return QBrush(QColor(128, 128, 128));
        if (hasGaps)
            return QBrush(QColor(176, 0, 0));
        break;
    case Qt::FontRole:
        if (hasGaps || r.modelOutput) {
            QFont f;
            f.setBold(hasGaps && !r.modelOutput);
            f.setItalic(r.modelOutput);
            return f;
        }
        break;
    case Qt::TextAlignmentRole:
        if (index.column() != Label)
            return QVariant::fromValue(Qt::Alignment(Qt::AlignRight | Qt::AlignVCenter));
        break;
    case Qt::ToolTipRole:
        if (r.modelOutput)
            return tr("A model output (computed point), not a measured marker; never used as a donor");
        if (s.neverSeen)
            return tr("Missing in every frame");
        if (hasGaps)
            return tr("%1 missing samples in %2 gaps, longest %3 frames")
                .arg(s.missing)
                .arg(s.gapCount)
                .arg(s.longestGap);
        return tr("Complete");
    default:
        break;
    }
    return {};
}

QVariant MarkerListModel::headerData(int section, Qt::Orientation orientation, int role) const
{
    if (orientation != Qt::Horizontal || role != Qt::DisplayRole)
        return QAbstractTableModel::headerData(section, orientation, role);
    switch (section) {
    case Label:
        return tr("Marker");
    case Gaps:
        return tr("Gaps");
    case Missing:
        return tr("Missing %");
    case Longest:
        return tr("Longest");
    case Filled:
        return tr("Filled");
    }
    return {};
}

} // namespace trajfill::ui
