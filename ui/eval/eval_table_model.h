// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/eval/evaluation.h>

#include <QAbstractTableModel>

#include <memory>
#include <vector>

namespace trajfill::ui {

/// The founding paper's Table 1 layout for one gap length: markers down, methods across,
/// one error statistic per cell (mean by default; RMSE, median, max on demand).
class EvalTableModel : public QAbstractTableModel
{
    Q_OBJECT
public:
    enum class Statistic { Mean, Rmse, Median, Max };

    explicit EvalTableModel(QObject* parent = nullptr);

    void setReport(std::shared_ptr<const EvalReport> report);
    const EvalReport* report() const { return m_report.get(); }
    void setGapLength(std::int64_t frames);
    std::int64_t gapLength() const { return m_length; }
    void setStatistic(Statistic s);

    /// Marker index (trial) of a row, method index of a column.
    std::size_t markerOfRow(int row) const { return m_markers[static_cast<std::size_t>(row)]; }
    const EvalStats* stats(int row, int column) const;
    static double value(const EvalStats& s, Statistic st);
    /// The best method (column) of a row for the current statistic, or -1: the lowest error
    /// among the methods that filled every test gap; a method that refused some is best only
    /// when none filled them all.
    int bestColumn(int row) const;
    /// The line under the table that explains its marks (bold, "*N").
    static QString legendText();

    int rowCount(const QModelIndex& parent = {}) const override;
    int columnCount(const QModelIndex& parent = {}) const override;
    QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
    QVariant headerData(int section, Qt::Orientation orientation, int role = Qt::DisplayRole) const override;

private:
    std::shared_ptr<const EvalReport> m_report;
    std::vector<std::size_t> m_markers;
    std::vector<std::string> m_labels;
    std::int64_t m_length = 0;
    Statistic m_statistic = Statistic::Mean;
};

} // namespace trajfill::ui
