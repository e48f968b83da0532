// SPDX-License-Identifier: GPL-3.0-or-later
#include "docks/list_table.h"

#include <QHeaderView>
#include <QScrollBar>
#include <QTableView>

#include <algorithm>

namespace trajfill::ui {

QTableView* makeListTable(QWidget* parent, const QString& objectName, QAbstractItemModel* model)
{
    auto* view = new QTableView(parent);
    view->setObjectName(objectName);
    view->setModel(model);
    view->setSortingEnabled(true);
    view->sortByColumn(-1, Qt::AscendingOrder);
    view->setSelectionBehavior(QAbstractItemView::SelectRows);
    view->setSelectionMode(QAbstractItemView::ExtendedSelection);
    view->verticalHeader()->hide();
    view->verticalHeader()->setDefaultSectionSize(view->fontMetrics().height() + 6);
    view->horizontalHeader()->setStretchLastSection(true);
    view->setEditTriggers(QAbstractItemView::NoEditTriggers);
    return view;
}

int tableContentWidth(const QTableView* v)
{
    int w = 0;
    const int columns = v->model()->columnCount();
    for (int c = 0; c < columns; ++c) {
        // The columns as resized to their contents; the stretched last one does not shrink
        // below the header's default section size.
        const int hint = std::max(
            static_cast<const QAbstractItemView*>(v)->sizeHintForColumn(c), v->horizontalHeader()->sectionSizeHint(c));
        w += c + 1 < columns ? std::max(hint, v->columnWidth(c))
                             : std::max(hint, v->horizontalHeader()->defaultSectionSize());
    }
    return w + 2 * v->frameWidth() + v->verticalScrollBar()->sizeHint().width();
}

} // namespace trajfill::ui
