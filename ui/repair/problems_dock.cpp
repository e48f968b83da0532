// SPDX-License-Identifier: GPL-3.0-or-later
#include "repair/problems_dock.h"

#include "docks/list_table.h"
#include "repair/problems_model.h"

#include <QApplication>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSortFilterProxyModel>
#include <QTableView>
#include <QVBoxLayout>

namespace trajfill::ui {

ProblemsDock::ProblemsDock(ProblemsModel* model, QWidget* parent)
    : QDockWidget(tr("Problems"), parent)
    , m_model(model)
    , m_proxy(new QSortFilterProxyModel(this))
{
    setObjectName(QStringLiteral("problemsDock"));
    m_proxy->setSourceModel(model);
    m_proxy->setSortRole(ProblemsModel::SortRole);

    auto* panel = new QWidget(this);
    auto* l = new QVBoxLayout(panel);
    l->setContentsMargins(4, 4, 4, 4);
    auto* row = new QHBoxLayout;
    m_check = new QPushButton(tr("Check"), panel);
    m_check->setObjectName(QStringLiteral("checkProblemsButton"));
    m_check->setToolTip(tr("Look for spikes, swaps, edge jumps, frozen markers, drift and fragments (Ctrl+Shift+K)"));
    m_status = new QLabel(panel);
    m_status->setObjectName(QStringLiteral("problemsStatus"));
    m_fix = new QPushButton(tr("Fix"), panel);
    m_fix->setObjectName(QStringLiteral("fixProblemButton"));
    m_fix->setToolTip(tr("Preview the suggested fix of the selected problem"));
    m_apply = new QPushButton(tr("Apply fix"), panel);
    m_apply->setObjectName(QStringLiteral("applyFixButton"));
    m_cancel = new QPushButton(tr("Cancel"), panel);
    m_cancel->setObjectName(QStringLiteral("cancelFixButton"));
    row->addWidget(m_check);
    row->addWidget(m_status, 1);
    row->addWidget(m_fix);
    row->addWidget(m_apply);
    row->addWidget(m_cancel);
    l->addLayout(row);
    m_view = makeListTable(panel, QStringLiteral("problemsView"), m_proxy);
    m_view->setSelectionMode(QAbstractItemView::SingleSelection);
    m_view->horizontalHeader()->setStretchLastSection(true);
    l->addWidget(m_view);
    setWidget(panel);
    setFixPreviewed(false);
    setStatus(tr("Not checked yet"));

    connect(m_check, &QPushButton::clicked, this, &ProblemsDock::checkRequested);
    connect(m_fix, &QPushButton::clicked, this, [this] {
        if (const Problem* p = currentProblem())
            emit fixRequested(*p);
    });
    connect(m_apply, &QPushButton::clicked, this, &ProblemsDock::applyFixRequested);
    connect(m_cancel, &QPushButton::clicked, this, &ProblemsDock::cancelFixRequested);
    connect(m_view->selectionModel(), &QItemSelectionModel::currentRowChanged, this, [this](const QModelIndex& pi) {
        if (m_previewed)
            emit cancelFixRequested(); // another problem: the preview of this one's fix goes
        updateFixButton();
        if (const Problem* p = pi.isValid() ? &m_model->problem(m_proxy->mapToSource(pi).row()) : nullptr)
            emit problemSelected(*p);
    });
    connect(m_view, &QTableView::activated, this, [this](const QModelIndex& pi) {
        if (pi.isValid() && !m_previewed)
            emit fixRequested(m_model->problem(m_proxy->mapToSource(pi).row()));
    });
    connect(m_model, &QAbstractItemModel::modelReset, this, [this] {
        m_view->resizeColumnsToContents();
        updateFixButton();
    });
}

void ProblemsDock::selectProblem(int index)
{
    const QModelIndex pi = m_proxy->mapFromSource(m_model->index(index, 0));
    if (!pi.isValid())
        return;
    m_view->setCurrentIndex(pi);
    m_view->scrollTo(pi);
}

QString ProblemsDock::statusText() const
{
    return m_status->text();
}

const Problem* ProblemsDock::currentProblem() const
{
    const QModelIndex pi = m_view->currentIndex();
    if (!pi.isValid())
        return nullptr;
    return &m_model->problem(m_proxy->mapToSource(pi).row());
}

void ProblemsDock::setStatus(const QString& text)
{
    m_status->setText(text);
}

void ProblemsDock::setFixPreviewed(bool previewed)
{
    m_previewed = previewed;
    m_apply->setVisible(previewed);
    m_cancel->setVisible(previewed);
    m_fix->setVisible(!previewed);
    m_check->setEnabled(!previewed);
    // The focus stays in the list (not on a button that hides), so the keys go on working there.
    QWidget* focus = QApplication::focusWidget();
    if (!previewed && (!focus || !focus->isVisible() || isAncestorOf(focus)))
        m_view->setFocus();
    updateFixButton();
}

void ProblemsDock::updateFixButton()
{
    const Problem* p = currentProblem();
    m_fix->setEnabled(!m_previewed && p && p->fix != FixKind::Inspect);
}

} // namespace trajfill::ui
