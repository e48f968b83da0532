// SPDX-License-Identifier: GPL-3.0-or-later
#include "docks/side_docks.h"

#include "docks/gap_dock.h"
#include "docks/marker_dock.h"

#include <QMainWindow>
#include <QStyle>

#include <algorithm>

namespace trajfill::ui {

void fitSideDocks(QMainWindow* window, MarkerDock* markers, GapDock* gaps, QDockWidget* fill)
{
    if (!markers->isVisible())
        return;
    const int width = window->width();
    const int margins = 8 + 2 * markers->style()->pixelMetric(QStyle::PM_DockWidgetFrameWidth) + 16;
    const int need = std::max(markers->contentWidth(), gaps->contentWidth()) + margins;
    // The fill dock (with the 3D view below it) keeps 280 px to a quarter of the window.
    const int fillCap = std::max(280, width / 4);
    const int fillMin = std::min(fillCap, 280);
    const bool hasFill = fill && fill->isVisible();
    const int fillWidth = hasFill ? std::clamp(fill->width(), fillMin, fillCap) : 0;
    const int cap = std::max(220, std::min(width * 2 / 5, width - fillWidth - 540));
    const int left = std::min(need, cap);
    QList<QDockWidget*> docks;
    QList<int> sizes;
    if (markers->width() < left || markers->width() > cap) {
        docks << markers;
        sizes << (markers->width() < left ? left : cap);
    }
    if (hasFill && fill->width() != fillWidth) {
        docks << fill;
        sizes << fillWidth;
    }
    if (!docks.isEmpty())
        window->resizeDocks(docks, sizes, Qt::Horizontal);
}

} // namespace trajfill::ui
