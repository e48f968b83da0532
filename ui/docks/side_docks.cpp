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
    const int fillCap = std::max(260, width / 4);
    const int fillWidth = fill && fill->isVisible() ? std::min(fill->width(), fillCap) : 0;
    const int cap = std::max(220, std::min(width * 2 / 5, width - fillWidth - 540));
    const int left = std::min(need, cap);
    QList<QDockWidget*> docks;
    QList<int> sizes;
    if (markers->width() < left || markers->width() > cap) {
        docks << markers;
        sizes << (markers->width() < left ? left : cap);
    }
    if (fill && fill->isVisible() && fill->width() > fillCap) {
        docks << fill;
        sizes << fillCap;
    }
    if (!docks.isEmpty())
        window->resizeDocks(docks, sizes, Qt::Horizontal);
}

} // namespace trajfill::ui
