// SPDX-License-Identifier: GPL-3.0-or-later
#include "main_window.h"

#include <QApplication>

int main(int argc, char** argv)
{
    QApplication app(argc, argv);
    trajfill::ui::MainWindow w;
    w.show();
    return app.exec();
}
