// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/edit/edits.h>

#include <QDialog>

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;

namespace trajfill::ui {

/// Edit > Smooth Selected Frames: the zero-lag Butterworth's cutoff (Hz, below Nyquist) and order.
/// optionsChanged() lets the caller preview the result as the user changes them.
class SmoothDialog : public QDialog
{
    Q_OBJECT
public:
    explicit SmoothDialog(double frameRate, QWidget* parent = nullptr);

    edit::ButterworthOptions options() const;
    /// Shown under the fields (empty hides it); OK is disabled while there is one.
    void setError(const QString& text);

signals:
    void optionsChanged();

private:
    QDoubleSpinBox* m_cutoff;
    QComboBox* m_order;
    QLabel* m_error;
    QPushButton* m_ok = nullptr;
};

} // namespace trajfill::ui
