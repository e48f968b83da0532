// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QDockWidget>

#include <cstddef>
#include <vector>

class QCheckBox;
class QLineEdit;
class QSortFilterProxyModel;
class QTableView;

namespace trajfill::ui {

class Document;
class MarkerListModel;

/// The "Markers" dock: a filter box over the marker table, and the table's context menu
/// (use as donor, never, by role). Says which marker is current; holds no selection logic
/// beyond its own table.
class MarkerDock : public QDockWidget
{
    Q_OBJECT
public:
    MarkerDock(Document* document, MarkerListModel* model, QWidget* parent = nullptr);

    QTableView* view() const { return m_view; }
    QSortFilterProxyModel* proxy() const { return m_proxy; }
    QLineEdit* filter() const { return m_filter; }

    /// The marker (source row) of the table's current row, or -1.
    int currentMarker() const;
    /// Make the marker the current, selected row; clears the filter when it hides the marker.
    void selectMarker(int marker);
    /// The selected markers (source rows), in ascending order.
    std::vector<std::size_t> selectedMarkers() const;
    /// Width the table needs to show every column, frame and scroll bar included.
    int contentWidth() const;
    /// Whether never-seen points and model outputs are listed (off by default).
    bool showsAllPoints() const;
    void setShowAllPoints(bool all);
    /// A never-seen point or a model output: not listed unless showsAllPoints().
    static bool hiddenByDefault(const MarkerListModel& model, int row);
    /// Leave the filter box (focus to the table) if it has the focus.
    void leaveFilter();

signals:
    void currentMarkerChanged(int marker);

protected:
    bool eventFilter(QObject* watched, QEvent* event) override;

private:
    void showContextMenu(const QPoint& pos);

    Document* m_document;
    MarkerListModel* m_model;
    QSortFilterProxyModel* m_proxy;
    QLineEdit* m_filter = nullptr;
    QCheckBox* m_showAll = nullptr;
    QTableView* m_view = nullptr;
};

} // namespace trajfill::ui
