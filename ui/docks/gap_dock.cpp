// SPDX-License-Identifier: GPL-3.0-or-later
#include "docks/gap_dock.h"

#include "docks/list_table.h"
#include "models/gap_table_model.h"

#include <QCheckBox>
#include <QHeaderView>
#include <QLabel>
#include <QSortFilterProxyModel>
#include <QTableView>
#include <QVBoxLayout>

#include <algorithm>

namespace trajfill::ui {

GapDock::GapDock(GapTableModel* model, QWidget* parent)
    : QDockWidget(tr("Gaps"), parent)
    , m_model(model)
    , m_proxy(new QSortFilterProxyModel(this))
{
    setObjectName(QStringLiteral("gapsDock"));
    m_proxy->setSourceModel(model);
    m_proxy->setSortRole(GapTableModel::SortRole);

    auto* panel = new QWidget(this);
    auto* l = new QVBoxLayout(panel);
    l->setContentsMargins(4, 4, 4, 4);
    m_allGaps = new QCheckBox(tr("Gaps of all markers"), panel);
    m_allGaps->setObjectName(QStringLiteral("allGaps"));
    l->addWidget(m_allGaps);
    m_empty = new QLabel(panel);
    m_empty->setObjectName(QStringLiteral("noGapsLabel"));
    m_empty->setAlignment(Qt::AlignCenter);
    m_empty->setStyleSheet(QStringLiteral("color: #555; padding: 6px;"));
    m_empty->hide();
    l->addWidget(m_empty);
    m_view = makeListTable(panel, QStringLiteral("gapView"), m_proxy);
    l->addWidget(m_view);
    setWidget(panel);

    connect(m_view->selectionModel(), &QItemSelectionModel::currentRowChanged, this, [this](const QModelIndex& pi) {
        if (!pi.isValid())
            return;
        const GapTableModel::Row row = m_model->row(m_proxy->mapToSource(pi).row());
        emit gapSelected(row.marker, row.range);
    });
    connect(m_view, &QTableView::doubleClicked, this, [this](const QModelIndex& pi) {
        if (!pi.isValid())
            return;
        const GapTableModel::Row row = m_model->row(m_proxy->mapToSource(pi).row());
        emit gapActivated(row.marker, row.range);
    });
    connect(m_model, &GapTableModel::rebuilt, this, &GapDock::updateEmptyText);
    connect(m_allGaps, &QCheckBox::toggled, this, [this](bool all) {
        m_model->setMarker(all ? -1 : std::max(0, m_marker));
        emit showAllGapsChanged(all);
    });
}

bool GapDock::showsAllGaps() const
{
    return m_allGaps->isChecked();
}

void GapDock::setShowAllGaps(bool all)
{
    m_allGaps->setChecked(all);
}

void GapDock::setMarker(int marker)
{
    m_marker = marker;
    if (!showsAllGaps())
        m_model->setMarker(std::max(0, marker));
    m_view->resizeColumnsToContents();
}

void GapDock::selectGap(std::size_t marker, FrameRange range, bool scroll)
{
    const int row = m_model->findRow(marker, range);
    if (row < 0)
        return;
    const QModelIndex pi = m_proxy->mapFromSource(m_model->index(row, 0));
    m_view->selectionModel()->setCurrentIndex(pi, QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
    if (scroll)
        m_view->scrollTo(pi);
}

void GapDock::updateEmptyText()
{
    const QString text = m_model->emptyText();
    m_empty->setText(text);
    m_empty->setVisible(!text.isEmpty());
}

int GapDock::contentWidth() const
{
    return tableContentWidth(m_view);
}

} // namespace trajfill::ui
