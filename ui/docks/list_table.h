// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

class QAbstractItemModel;
class QString;
class QTableView;
class QWidget;

namespace trajfill::ui {

/// The docks' list table (markers, gaps): sortable (unsorted at first: the model's order),
/// whole rows selected, several at once, compact rows without a row header, read-only.
QTableView* makeListTable(QWidget* parent, const QString& objectName, QAbstractItemModel* model);

/// Width a table needs to show all its columns at their content width.
int tableContentWidth(const QTableView* view);

} // namespace trajfill::ui
