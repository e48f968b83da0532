// SPDX-License-Identifier: GPL-3.0-or-later
#include "about_dialog.h"

#include <QAction>
#include <QApplication>
#include <QDialogButtonBox>
#include <QIcon>
#include <QLabel>
#include <QMainWindow>
#include <QMenu>
#include <QMenuBar>
#include <QPointer>
#include <QVBoxLayout>
#include <qcustomplot.h>

#include <Eigen/Core>
#include <memory>

// Both come from the top-level CMakeLists.txt (cmake/TrajFillBuildInfo.cmake) as properties of this file only.
#ifndef TRAJFILL_VERSION
#define TRAJFILL_VERSION "unknown"
#endif
#ifndef TRAJFILL_GIT_COMMIT
#define TRAJFILL_GIT_COMMIT "unknown"
#endif

namespace trajfill::ui {

namespace {

QString row(const QString& what, const QString& licence)
{
    return QStringLiteral("<tr><td>%1</td><td>&nbsp;&nbsp;%2</td></tr>").arg(what, licence);
}

} // namespace

QString AboutDialog::version()
{
    return QStringLiteral(TRAJFILL_VERSION);
}

QString AboutDialog::commit()
{
    const QString c = QStringLiteral(TRAJFILL_GIT_COMMIT);
    return c.isEmpty() ? QStringLiteral("unknown") : c;
}

QString AboutDialog::text()
{
    const QString eigen =
        QStringLiteral("%1.%2.%3").arg(EIGEN_WORLD_VERSION).arg(EIGEN_MAJOR_VERSION).arg(EIGEN_MINOR_VERSION);
    QString t;
    t += QStringLiteral("<h2>TrajFill %1</h2>").arg(version().toHtmlEscaped());
    t += QStringLiteral("<p>") + tr("Built from commit %1").arg(commit().toHtmlEscaped()) + QStringLiteral("</p>");
    t += QStringLiteral("<p>") + tr("Fills gaps in motion-capture marker trajectories.") + QStringLiteral("</p>");
    t += QStringLiteral("<p><b>") + tr("Licences") + QStringLiteral("</b></p><table>");
    t += row(QStringLiteral("TrajFill"), tr("GNU GPL 3.0 or later (GPL-3.0-or-later)"));
    t += row(QStringLiteral("QCustomPlot " QCUSTOMPLOT_VERSION_STR), tr("GNU GPL 3.0 (GPL-3.0)"));
    t += row(QStringLiteral("Qt %1").arg(QLatin1String(qVersion())), tr("GNU LGPL 3.0 (LGPL-3.0)"));
    t += row(QStringLiteral("Eigen ") + eigen, tr("Mozilla Public License 2.0 (MPL-2.0)"));
    t += row(tr("CLI11 (trajfill-cli only)"), tr("BSD 3-Clause (BSD-3-Clause)"));
    t += QStringLiteral("</table><p><b>") + tr("Bundled sample trials") + QStringLiteral("</b></p><table>");
    const QString btk = tr("BTKData, BSD 3-Clause style (© 2009-2013 Arnaud Barré)");
    t += row(QStringLiteral("PiG_Motion-FlatFoot-Hole.c3d"), btk);
    t += row(QStringLiteral("561xxa01_anonym.C3D"), btk);
    t += row(QStringLiteral("walkingOptiTrack.c3d"), tr("Kinetics Toolkit, Apache-2.0 (© Félix Chénier)"));
    // Lines broken here: a word-wrapped rich-text label can be laid out shorter than its text.
    t += QStringLiteral("</table><p>")
        + tr("TrajFill comes with ABSOLUTELY NO WARRANTY. It is free software: you may<br>redistribute it under "
             "the terms of the GNU General Public License, version 3 or later.")
        + QStringLiteral("</p>");
    return t;
}

AboutDialog::AboutDialog(QWidget* parent)
    : QDialog(parent)
{
    setObjectName(QStringLiteral("aboutDialog"));
    setWindowTitle(tr("About TrajFill"));
    auto* layout = new QVBoxLayout(this);
    const QIcon icon = QIcon::fromTheme(QStringLiteral("io.github.trajfill.TrajFill"));
    if (!icon.isNull()) {
        auto* iconLabel = new QLabel(this);
        iconLabel->setPixmap(icon.pixmap(64, 64));
        layout->addWidget(iconLabel, 0, Qt::AlignHCenter);
    }
    m_label = new QLabel(text(), this);
    m_label->setObjectName(QStringLiteral("aboutText"));
    m_label->setTextFormat(Qt::RichText);
    m_label->setTextInteractionFlags(Qt::TextSelectableByMouse);
    layout->addWidget(m_label);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, this);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    layout->addWidget(buttons);
}

void addHelpMenu(QMainWindow* window)
{
    QMenu* help = window->menuBar()->addMenu(QMenu::tr("&Help"));
    help->setObjectName(QStringLiteral("helpMenu"));
    QAction* about = help->addAction(QMenu::tr("&About TrajFill"));
    about->setObjectName(QStringLiteral("actionAbout"));
    about->setMenuRole(QAction::AboutRole);
    QAction* aboutQt = help->addAction(QMenu::tr("About &Qt"));
    aboutQt->setObjectName(QStringLiteral("actionAboutQt"));
    aboutQt->setMenuRole(QAction::AboutQtRole);
    QObject::connect(aboutQt, &QAction::triggered, qApp, &QApplication::aboutQt);
    // One dialog, raised again when asked for while open.
    auto dialog = std::make_shared<QPointer<AboutDialog>>();
    QObject::connect(about, &QAction::triggered, window, [window, dialog] {
        if (!*dialog) {
            *dialog = new AboutDialog(window);
            (*dialog)->setAttribute(Qt::WA_DeleteOnClose);
        }
        (*dialog)->show();
        (*dialog)->raise();
        (*dialog)->activateWindow();
    });
}

} // namespace trajfill::ui
