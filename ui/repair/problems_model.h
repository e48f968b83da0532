// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/check/problems.h>

#include <QAbstractTableModel>

#include <vector>

namespace trajfill::ui {

/// The Problems dock's table: one row per problem of the last check (severity, kind, markers,
/// frames in the file's numbering, reason, suggested fix). SortRole sorts severities from errors
/// down and frames numerically.
class ProblemsModel : public QAbstractTableModel
{
    Q_OBJECT
public:
    enum Column { Severity, Kind, Markers, Frames, Fix, Reason, ColumnCount };
    static constexpr int SortRole = Qt::UserRole + 1;

    explicit ProblemsModel(QObject* parent = nullptr);

    void setProblems(std::vector<Problem> problems);
    const std::vector<Problem>& problems() const { return m_problems; }
    const Problem& problem(int row) const { return m_problems.at(static_cast<std::size_t>(row)); }
    /// Forget the problems (the trial changed under them): the table empties until the next check.
    void clear();

    int rowCount(const QModelIndex& parent = {}) const override;
    int columnCount(const QModelIndex& parent = {}) const override;
    QVariant data(const QModelIndex& index, int role) const override;
    QVariant headerData(int section, Qt::Orientation orientation, int role) const override;

private:
    std::vector<Problem> m_problems;
};

} // namespace trajfill::ui
