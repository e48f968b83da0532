// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QDialog>

class QLabel;
class QMainWindow;

namespace trajfill::ui {

/// Help > About TrajFill: the version, the git commit the editor was built from, and the licences
/// of TrajFill, the libraries it is built with and the bundled sample trials.
class AboutDialog : public QDialog
{
    Q_OBJECT
public:
    explicit AboutDialog(QWidget* parent = nullptr);

    /// The project version (CMake's PROJECT_VERSION).
    static QString version();
    /// `git describe --always --dirty` of the source tree when it was configured, "unknown" without git.
    static QString commit();
    /// The dialog's text as rich text (what the label shows).
    static QString text();

    QLabel* label() const { return m_label; }

private:
    QLabel* m_label = nullptr;
};

/// Adds the Help menu (objectName "helpMenu") to the window's menu bar with About TrajFill
/// ("actionAbout", opens one AboutDialog, not modal for the rest of the application) and About Qt.
void addHelpMenu(QMainWindow* window);

} // namespace trajfill::ui
