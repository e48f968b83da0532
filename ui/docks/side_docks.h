// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

class QDockWidget;
class QMainWindow;

namespace trajfill::ui {

class GapDock;
class MarkerDock;

/// Size the window's side docks for its width: the left docks (marker list, gap table) show
/// every column when the window has room (at most 40 % of it, leaving the plots 540 px);
/// the fill dock keeps 280 px to a quarter of the window; in a small window (1024 wide) the
/// side docks give way to the plots.
void fitSideDocks(QMainWindow* window, MarkerDock* markers, GapDock* gaps, QDockWidget* fill);

} // namespace trajfill::ui
