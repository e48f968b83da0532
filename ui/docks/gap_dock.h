// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/model/frame_range.h>

#include <QDockWidget>

#include <cstddef>

class QCheckBox;
class QLabel;
class QSortFilterProxyModel;
class QTableView;

namespace trajfill::ui {

class GapTableModel;

/// The "Gaps" dock: the gap table of the current marker, or of all markers ("Gaps of all
/// markers" toggle).
class GapDock : public QDockWidget
{
    Q_OBJECT
public:
    explicit GapDock(GapTableModel* model, QWidget* parent = nullptr);

    QTableView* view() const { return m_view; }
    QSortFilterProxyModel* proxy() const { return m_proxy; }

    bool showsAllGaps() const;
    void setShowAllGaps(bool all);
    /// The marker whose gaps the table lists when it does not list all of them.
    void setMarker(int marker);
    /// Make the row of this gap current and selected (nothing when the table does not list it).
    void selectGap(std::size_t marker, FrameRange range, bool scroll);
    int contentWidth() const;

signals:
    /// The user made a row current (emitted for programmatic changes too).
    void gapSelected(std::size_t marker, trajfill::FrameRange range);
    /// A row was double-clicked.
    void gapActivated(std::size_t marker, trajfill::FrameRange range);
    void showAllGapsChanged(bool all);

private:
    void updateEmptyText();

    GapTableModel* m_model;
    QSortFilterProxyModel* m_proxy;
    QCheckBox* m_allGaps = nullptr;
    QLabel* m_empty = nullptr;
    QTableView* m_view = nullptr;
    int m_marker = -1;
};

} // namespace trajfill::ui
