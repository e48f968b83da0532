// SPDX-License-Identifier: GPL-3.0-or-later
#include "models/marker_list_model.h"

#include "document.h"

#include <trajfill/model/point_role.h>

#include <QBrush>
#include <QColor>
#include <QFont>

namespace trajfill::ui {

MarkerListModel::MarkerListModel(Document* document, QObject* parent)
    : QAbstractTableModel(parent)
    , m_document(document)
{
    connect(document, &Document::markersReset, this, &MarkerListModel::reset);
    connect(document, &Document::trajectoryChanged, this, [this](int marker, qint64, qint64) { refreshRow(marker); });
    connect(document, &Document::donorUseChanged, this, &MarkerListModel::refreshRow);
    reset();
}

MarkerListModel::Row MarkerListModel::computeRow(std::size_t marker) const
{
    const Trial& t = m_document->trial();
    Row r;
    r.summary = summarizeGaps(t.markers[marker].traj, marker);
    r.role = t.markers[marker].role;
    r.donorUse = t.markers[marker].donorUse;
    const std::string& label = t.markers[marker].label;
    for (const auto& rec : t.fills)
        if (rec.marker == label && !rec.isEdit())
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

QString MarkerListModel::roleText(PointRole role, DonorUse use)
{
    QString text = role == PointRole::Marker ? QString() : QString::fromLatin1(toString(role));
    if (use == DonorUse::Always && role != PointRole::Marker)
        text += tr(", donor");
    else if (use == DonorUse::Never)
        text = text.isEmpty() ? tr("not a donor") : text + tr(", not a donor");
    return text;
}

QString MarkerListModel::roleToolTip(PointRole role, DonorUse use)
{
    QString what;
    switch (role) {
    case PointRole::Marker: what = tr("physical marker"); break;
    case PointRole::ModelOutput:
        what = tr("model output (an angle, force, moment, power or scalar stored as a point)");
        break;
    case PointRole::Virtual: what = tr("virtual point (computed from other markers)"); break;
    case PointRole::Unlabeled: what = tr("unlabeled trajectory"); break;
    case PointRole::Constant: what = tr("constant point (never moves)"); break;
    case PointRole::Duplicate: what = tr("duplicate (a bit-identical copy of an earlier point)"); break;
    }
    QString donor;
    if (use == DonorUse::Always)
        donor = tr("used as a donor (included by you)");
    else if (use == DonorUse::Never)
        donor = tr("never used as a donor (excluded by you)");
    else if (role == PointRole::Marker)
        donor = tr("used as a donor");
    else
        donor = tr("never used as a donor unless included");
    return what + QStringLiteral(": ") + donor;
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
        case Label: return QString::fromStdString(m_document->trial().markers[row].label);
        case Gaps: return hasGaps ? QVariant(static_cast<qulonglong>(s.gapCount)) : QVariant(QString());
        case Missing: return hasGaps ? QVariant(QString::number(s.missingPercent(), 'f', 1)) : QVariant(QString());
        case Longest: return hasGaps ? QVariant(static_cast<qlonglong>(s.longestGap)) : QVariant(QString());
        case Filled: return r.filledSamples ? QVariant(static_cast<qulonglong>(r.filledSamples)) : QVariant(QString());
        case Role: return roleText(r.role, r.donorUse);
        }
        break;
    case SortRole:
        switch (index.column()) {
        case Label: return QString::fromStdString(m_document->trial().markers[row].label).toLower();
        case Gaps: return static_cast<qulonglong>(s.gapCount);
        case Missing: return s.missingPercent();
        case Longest: return static_cast<qlonglong>(s.longestGap);
        case Filled: return static_cast<qulonglong>(r.filledSamples);
        case Role: return roleText(r.role, r.donorUse);
        }
        break;
    case MarkerIndexRole: return index.row();
    case Qt::ForegroundRole:
        if (r.role != PointRole::Marker)
            return QBrush(QColor(110, 110, 140));
        if (s.neverSeen)
            return QBrush(QColor(128, 128, 128));
        if (hasGaps)
            return QBrush(QColor(176, 0, 0));
        break;
    case Qt::FontRole:
        if (hasGaps || r.role != PointRole::Marker) {
            QFont f;
            f.setBold(hasGaps && r.role == PointRole::Marker);
            f.setItalic(r.role != PointRole::Marker);
            return f;
        }
        break;
    case Qt::TextAlignmentRole:
        if (index.column() != Label && index.column() != Role)
            return QVariant::fromValue(Qt::Alignment(Qt::AlignRight | Qt::AlignVCenter));
        break;
    case Qt::ToolTipRole: {
        QString gaps;
        if (s.neverSeen)
            gaps = tr("Missing in every frame");
        else if (hasGaps)
            gaps =
                tr("%1 missing samples in %2 gaps, longest %3 frames").arg(s.missing).arg(s.gapCount).arg(s.longestGap);
        else
            gaps = tr("Complete");
        // The role first where it matters: a point that is not a plain donor marker.
        if (r.role != PointRole::Marker || r.donorUse != DonorUse::ByRole || index.column() == Role) {
            QString what = roleToolTip(r.role, r.donorUse);
            what[0] = what[0].toUpper();
            return what + QLatin1Char('\n') + gaps;
        }
        return gaps;
    }
    default: break;
    }
    return {};
}

QVariant MarkerListModel::headerData(int section, Qt::Orientation orientation, int role) const
{
    if (orientation != Qt::Horizontal || role != Qt::DisplayRole)
        return QAbstractTableModel::headerData(section, orientation, role);
    switch (section) {
    case Label: return tr("Marker");
    case Gaps: return tr("Gaps");
    case Missing: return tr("Missing %");
    case Longest: return tr("Longest");
    case Filled: return tr("Filled");
    case Role: return tr("Role");
    }
    return {};
}

} // namespace trajfill::ui
