// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/check/problems.h>

#include <QDockWidget>

class QLabel;
class QPushButton;
class QSortFilterProxyModel;
class QTableView;

namespace trajfill::ui {

class ProblemsModel;

/// The "Problems" dock: the problems of the trial's physical markers (spikes, swaps, edge jumps,
/// frozen markers, drift, fragments) as a sortable list, the way a compiler lists errors. A click
/// jumps the plots to the problem; Fix previews the suggested fix, then Apply or Cancel.
class ProblemsDock : public QDockWidget
{
    Q_OBJECT
public:
    explicit ProblemsDock(ProblemsModel* model, QWidget* parent = nullptr);

    QTableView* view() const { return m_view; }
    QPushButton* checkButton() const { return m_check; }
    QPushButton* fixButton() const { return m_fix; }
    QPushButton* applyButton() const { return m_apply; }
    QPushButton* cancelButton() const { return m_cancel; }
    QString statusText() const;

    /// Make the row of problem `index` (ProblemsModel order) current: the plots jump to it.
    void selectProblem(int index);
    /// The problem of the current row, or nullptr.
    const Problem* currentProblem() const;
    /// "Checking...", "3 problems (1 error)", "No problems found", or a note.
    void setStatus(const QString& text);
    /// While a fix is previewed: Apply fix and Cancel shown instead of Fix (Enter and Esc do the
    /// same); another row cancels the preview.
    void setFixPreviewed(bool previewed);

signals:
    void checkRequested();
    void problemSelected(const trajfill::Problem& problem);
    void fixRequested(const trajfill::Problem& problem);
    void applyFixRequested();
    void cancelFixRequested();

private:
    void updateFixButton();

    ProblemsModel* m_model;
    QSortFilterProxyModel* m_proxy;
    QTableView* m_view = nullptr;
    QLabel* m_status = nullptr;
    QPushButton* m_check = nullptr;
    QPushButton* m_fix = nullptr;
    QPushButton* m_apply = nullptr;
    QPushButton* m_cancel = nullptr;
    bool m_previewed = false;
};

} // namespace trajfill::ui
