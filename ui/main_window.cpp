// SPDX-License-Identifier: GPL-3.0-or-later
#include "main_window.h"

namespace trajfill::ui {

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent)
{
    setWindowTitle(QStringLiteral("TrajFill"));
}

} // namespace trajfill::ui
