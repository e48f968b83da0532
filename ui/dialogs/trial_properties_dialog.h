// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/model/trial_properties.h>

#include <QDialog>

#include <optional>

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QSpinBox;

namespace trajfill::ui {

class Document;

/// Trial > Properties: frame rate, units and first frame, with what the reader assumed shown
/// beside them. OK is only enabled for values that can be saved (validateProperties()).
class TrialPropertiesDialog : public QDialog
{
    Q_OBJECT
public:
    TrialPropertiesDialog(const TrialProperties& current, std::size_t frames, QWidget* parent = nullptr);

    TrialProperties properties() const;

    /// Trial > Properties on the document: ask (or take `answer` without a dialog), check,
    /// and push the change as one undo step. `message` says what was done or why not.
    /// True when the properties changed.
    static bool edit(
        Document* document, QWidget* parent, const std::optional<TrialProperties>& answer, QString* message);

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
