// SPDX-License-Identifier: GPL-3.0-or-later
#include "compare/compare_model.h"

#include <QBrush>
#include <QFont>
#include <QPainter>
#include <QPixmap>

namespace trajfill::ui {

CompareModel::CompareModel(QObject* parent)
    : QAbstractTableModel(parent)
{
}

void CompareModel::setRows(std::vector<Row> rows)
{
    beginResetModel();
    m_rows = std::move(rows);
    endResetModel();
}

int CompareModel::bestRow() const
{
    int best = -1;
    for (std::size_t i = 0; i < m_rows.size(); ++i) {
        const Row& r = m_rows[i];
        if (!r.fills || !r.evaluated || r.gaps == r.failures)
            continue;
        if (best < 0) {
            best = static_cast<int>(i);
            continue;
        }
        const Row& b = m_rows[static_cast<std::size_t>(best)];
        // Filling every test gap ranks first: a low mean over the few gaps a method took is no win.
        const bool allR = r.failures == 0, allB = b.failures == 0;
        if (allR != allB ? allR : r.meanMm < b.meanMm)
            best = static_cast<int>(i);
    }
    return best;
}

int CompareModel::rowCount(const QModelIndex& parent) const
{
    return parent.isValid() ? 0 : static_cast<int>(m_rows.size());
}

int CompareModel::columnCount(const QModelIndex& parent) const
{
    return parent.isValid() ? 0 : ColumnCount;
}

QVariant CompareModel::data(const QModelIndex& index, int role) const
{
    if (!index.isValid() || index.row() >= rowCount() || index.column() >= ColumnCount)
        return {};
    const Row& r = m_rows[static_cast<std::size_t>(index.row())];
    const bool numbers = r.evaluated && r.gaps > r.failures;
    if (role == Qt::DisplayRole || role == SortRole) {
        const bool sort = role == SortRole;
        switch (index.column()) {
        case Method: return r.name;
        case Mean:
            return numbers ? (sort ? QVariant(r.meanMm) : QVariant(QString::number(r.meanMm, 'f', 2)))
                           : QVariant(sort ? 1e300 : QVariant(QString()));
        case Max:
            return numbers ? (sort ? QVariant(r.maxMm) : QVariant(QString::number(r.maxMm, 'f', 2)))
                           : QVariant(sort ? 1e300 : QVariant(QString()));
        case EdgeJump:
            return numbers ? (sort ? QVariant(r.edgeJumpMm) : QVariant(QString::number(r.edgeJumpMm, 'f', 2)))
                           : QVariant(sort ? 1e300 : QVariant(QString()));
        case Tested:
            if (!r.evaluated)
                return sort ? QVariant(0) : QVariant(QString());
            return sort ? QVariant(r.gaps - r.failures)
                        : QVariant(QStringLiteral("%1/%2").arg(r.gaps - r.failures).arg(r.gaps));
        case Status:
            if (!r.fills)
                return tr("refused: %1").arg(r.refusal);
            return r.evalNote.isEmpty() ? tr("fills this gap") : tr("fills this gap (%1)").arg(r.evalNote);
        }
    }
    if (role == Qt::DecorationRole && index.column() == Method && r.fills) {
        // The method's line as drawn over the traces: its colour and dash style.
        QPixmap swatch(22, 12);
        swatch.fill(Qt::transparent);
        QPainter p(&swatch);
        QPen pen(r.color, 2.0);
        pen.setStyle(r.dash);
        p.setPen(pen);
        p.drawLine(QPointF(1, 6), QPointF(21, 6));
        return swatch;
    }
    if (role == Qt::ForegroundRole && index.column() == Status && !r.fills)
        return QBrush(QColor(160, 0, 0));
    if (role == Qt::FontRole && index.row() == bestRow()) {
        QFont f;
        f.setBold(true);
        return f;
    }
    if (role == Qt::ToolTipRole && index.column() == Status)
        return r.fills ? r.evalNote : r.refusal;
    if (role == Qt::TextAlignmentRole && index.column() >= Mean && index.column() <= Tested)
        return QVariant::fromValue(Qt::Alignment(Qt::AlignRight | Qt::AlignVCenter));
    return {};
}

QVariant CompareModel::headerData(int section, Qt::Orientation orientation, int role) const
{
    if (orientation != Qt::Horizontal || role != Qt::DisplayRole)
        return QAbstractTableModel::headerData(section, orientation, role);
    switch (section) {
    case Method: return tr("Method");
    case Mean: return tr("Mean mm");
    case Max: return tr("Max mm");
    case EdgeJump: return tr("Edge mm");
    case Tested: return tr("Test gaps");
    case Status: return tr("This gap");
    }
    return {};
}

} // namespace trajfill::ui
