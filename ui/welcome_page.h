// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QWidget>

namespace trajfill::ui {

/// The page shown while no trial is open: what the editor is for, Open, and the bundled
/// sample trial (the button is disabled when none was found next to the program).
class WelcomePage : public QWidget
{
    Q_OBJECT
public:
    explicit WelcomePage(const QString& samplePath, QWidget* parent = nullptr);

signals:
    void openRequested();
    void openSampleRequested();
};

} // namespace trajfill::ui
