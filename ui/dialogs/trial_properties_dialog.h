// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/model/trial_properties.h>

#include <QDialog>

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QSpinBox;

namespace trajfill::ui {

/// Trial > Properties: frame rate, units and first frame, with what the reader assumed shown
/// beside them. OK is only enabled for values that can be saved (validateProperties()).
class TrialPropertiesDialog : public QDialog
{
    Q_OBJECT
public:
    TrialPropertiesDialog(const TrialProperties& current, std::size_t frames, QWidget* parent = nullptr);

    TrialProperties properties() const;

private:
    void updateState();

    std::size_t m_frames;
    QDoubleSpinBox* m_rate = nullptr;
    QComboBox* m_units = nullptr;
    QSpinBox* m_first = nullptr;
    QLabel* m_summary = nullptr;
    QLabel* m_error = nullptr;
};

} // namespace trajfill::ui
