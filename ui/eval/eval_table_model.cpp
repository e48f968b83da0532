// SPDX-License-Identifier: GPL-3.0-or-later
#include "eval/eval_table_model.h"

#include <QBrush>
#include <QColor>
#include <QFont>

#include <algorithm>
#include <limits>

namespace trajfill::ui {

EvalTableModel::EvalTableModel(QObject* parent)
    : QAbstractTableModel(parent)
{
}

void EvalTableModel::setReport(std::shared_ptr<const EvalReport> report)
{
    beginResetModel();
    m_report = std::move(report);
    m_markers.clear();
    m_labels.clear();
    if (m_report) {
        for (const EvalStats& s : m_report->stats) {
            if (std::find(m_markers.begin(), m_markers.end(), s.marker) == m_markers.end()) {
                m_markers.push_back(s.marker);
                m_labels.push_back(s.markerLabel);
            }
        }
        if (!m_report->config.gapLengths.empty())
            m_length = m_report->config.gapLengths.front();
    }
    endResetModel();
}

void EvalTableModel::setGapLength(std::int64_t frames)
{
    m_length = frames;
    if (rowCount() > 0)
        emit dataChanged(index(0, 0), index(rowCount() - 1, columnCount() - 1));
}

void EvalTableModel::setStatistic(Statistic s)
{
    m_statistic = s;
    if (rowCount() > 0)
        emit dataChanged(index(0, 0), index(rowCount() - 1, columnCount() - 1));
}

const EvalStats* EvalTableModel::stats(int row, int column) const
{
    if (!m_report || row < 0 || row >= rowCount() || column < 0 || column >= columnCount())
        return nullptr;
    return m_report->find(m_markers[static_cast<std::size_t>(row)], static_cast<std::size_t>(column), m_length);
}

double EvalTableModel::value(const EvalStats& s, Statistic st)
{
    switch (st) {
    case Statistic::Mean: return s.meanMm;
    case Statistic::Rmse: return s.rmseMm;
    case Statistic::Median: return s.medianMm;
    case Statistic::Max: return s.maxMm;
    }
    return s.meanMm;
}

int EvalTableModel::bestColumn(int row) const
{
    int best = -1;
    bool bestAll = false;
    double bestValue = std::numeric_limits<double>::infinity();
    for (int c = 0; c < columnCount(); ++c) {
        const EvalStats* o = stats(row, c);
        if (!o || o->gaps <= o->failures)
            continue;
        const bool all = o->failures == 0;
        const double v = value(*o, m_statistic);
        // Filling every test gap ranks first: a low error over the few gaps a method took is no win.
        if (best < 0 || (all != bestAll ? all : v < bestValue)) {
            best = c;
            bestAll = all;
            bestValue = v;
        }
    }
    return best;
}

QString EvalTableModel::legendText()
{
    return tr("Bold: the best method of each marker among those that filled every test gap. "
              "*N: the method refused N of the test gaps; its error is over the gaps it filled only.");
}

int EvalTableModel::rowCount(const QModelIndex& parent) const
{
    return parent.isValid() ? 0 : static_cast<int>(m_markers.size());
}

int EvalTableModel::columnCount(const QModelIndex& parent) const
{
    return parent.isValid() || !m_report ? 0 : static_cast<int>(m_report->config.methods.size());
}

QVariant EvalTableModel::data(const QModelIndex& index, int role) const
{
    const EvalStats* s = index.isValid() ? stats(index.row(), index.column()) : nullptr;
    if (!s)
        return {};
    const bool any = s->gaps > s->failures;
    switch (role) {
    case Qt::DisplayRole:
        if (!any)
            return s->gaps == 0 ? tr("n/a") : tr("refused");
        // "*N": N test gaps refused, the number is over the others only (legendText()).
        return QString::number(value(*s, m_statistic), 'f', 2)
            + (s->failures ? QStringLiteral(" *%1").arg(s->failures) : QString());
    case Qt::UserRole: return any ? value(*s, m_statistic) : std::numeric_limits<double>::quiet_NaN();
    case Qt::TextAlignmentRole: return QVariant::fromValue(Qt::Alignment(Qt::AlignRight | Qt::AlignVCenter));
    case Qt::ToolTipRole:
        return tr(
            "%1, %2, %3 frames: %4 test gaps, %5 refused; mean %6 mm, RMSE %7, median %8, max %9, edge jump %10%11")
            .arg(QString::fromStdString(s->markerLabel), QString::fromStdString(s->method))
            .arg(s->gapFrames)
            .arg(s->gaps)
            .arg(s->failures)
            .arg(s->meanMm, 0, 'f', 2)
            .arg(s->rmseMm, 0, 'f', 2)
            .arg(s->medianMm, 0, 'f', 2)
            .arg(s->maxMm, 0, 'f', 2)
            .arg(s->edgeJumpMm, 0, 'f', 2)
            .arg(s->firstRefusal.empty() ? QString() : QStringLiteral("\n") + QString::fromStdString(s->firstRefusal));
    case Qt::FontRole: {
        // The best method of the row in bold.
        if (bestColumn(index.row()) == index.column()) {
            QFont f;
            f.setBold(true);
            return f;
        }
        return {};
    }
    case Qt::ForegroundRole: return any ? QVariant() : QVariant(QBrush(QColor(150, 0, 0)));
    default: return {};
    }
}

QVariant EvalTableModel::headerData(int section, Qt::Orientation orientation, int role) const
{
    if (role != Qt::DisplayRole || !m_report)
        return QAbstractTableModel::headerData(section, orientation, role);
    if (orientation == Qt::Horizontal && section < columnCount())
        return QString::fromStdString(m_report->config.methods[static_cast<std::size_t>(section)].displayLabel());
    if (orientation == Qt::Vertical && section < rowCount())
        return QString::fromStdString(m_labels[static_cast<std::size_t>(section)]);
    return {};
}

} // namespace trajfill::ui
