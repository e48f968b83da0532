// SPDX-License-Identifier: GPL-3.0-or-later
#include "dialogs/trial_properties_dialog.h"

#include "commands/trial_properties_command.h"
#include "document.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QUndoStack>
#include <QVBoxLayout>

#include <limits>

namespace trajfill::ui {

TrialPropertiesDialog::TrialPropertiesDialog(const TrialProperties& current, std::size_t frames, QWidget* parent)
    : QDialog(parent)
    , m_frames(frames)
{
    setObjectName(QStringLiteral("trialPropertiesDialog"));
    setWindowTitle(tr("Trial properties"));
    auto* layout = new QVBoxLayout(this);
    auto* form = new QFormLayout;
    m_rate = new QDoubleSpinBox(this);
    m_rate->setObjectName(QStringLiteral("frameRate"));
    m_rate->setRange(0.0, 100000.0);
    m_rate->setDecimals(4);
    m_rate->setSuffix(tr(" Hz"));
    m_rate->setValue(current.frameRate);
    form->addRow(tr("&Frame rate"), m_rate);
    m_units = new QComboBox(this);
    m_units->setObjectName(QStringLiteral("units"));
    m_units->setEditable(true);
    m_units->addItems({ QStringLiteral("mm"), QStringLiteral("cm"), QStringLiteral("m") });
    m_units->setCurrentText(QString::fromStdString(current.units));
    m_units->setToolTip(tr("The label of the point values. Changing it converts no value: use it when the file "
                           "names the wrong units."));
    form->addRow(tr("&Units"), m_units);
    m_first = new QSpinBox(this);
    m_first->setObjectName(QStringLiteral("firstFrame"));
    m_first->setRange(0, std::numeric_limits<int>::max());
    m_first->setValue(static_cast<int>(current.firstFrame));
    form->addRow(tr("F&irst frame"), m_first);
    layout->addLayout(form);
    m_summary = new QLabel(this);
    m_summary->setObjectName(QStringLiteral("propertiesSummary"));
    layout->addWidget(m_summary);
    m_error = new QLabel(this);
    m_error->setObjectName(QStringLiteral("propertiesError"));
    m_error->setStyleSheet(QStringLiteral("color: #b00020;"));
    m_error->setWordWrap(true);
    layout->addWidget(m_error);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
    buttons->setObjectName(QStringLiteral("buttons"));
    layout->addWidget(buttons);
    connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    connect(m_rate, &QDoubleSpinBox::valueChanged, this, &TrialPropertiesDialog::updateState);
    connect(m_units, &QComboBox::currentTextChanged, this, &TrialPropertiesDialog::updateState);
    connect(m_first, &QSpinBox::valueChanged, this, &TrialPropertiesDialog::updateState);
    updateState();
}

TrialProperties TrialPropertiesDialog::properties() const
{
    return { m_rate->value(), m_units->currentText().trimmed().toStdString(), m_first->value() };
}

void TrialPropertiesDialog::updateState()
{
    const TrialProperties p = properties();
    const QString error = QString::fromStdString(validateProperties(p));
    m_error->setText(error.isEmpty() ? QString() : tr("Cannot save: %1.").arg(error));
    m_error->setVisible(!error.isEmpty());
    if (auto* buttons = findChild<QDialogButtonBox*>(QStringLiteral("buttons")))
        buttons->button(QDialogButtonBox::Ok)->setEnabled(error.isEmpty());
    const auto last = p.firstFrame + static_cast<std::int64_t>(m_frames) - 1;
    m_summary->setText(p.frameRate > 0 ? tr("%1 frames: %2 to %3, %4 s")
                                             .arg(m_frames)
                                             .arg(p.firstFrame)
                                             .arg(last)
                                             .arg(static_cast<double>(m_frames) / p.frameRate, 0, 'f', 3)
                                       : tr("%1 frames").arg(m_frames));
}

bool TrialPropertiesDialog::edit(
    Document* document, QWidget* parent, const std::optional<TrialProperties>& answer, QString* message)
{
    if (!document->hasTrial())
        return false;
    const TrialProperties before = propertiesOf(document->trial());
    TrialProperties after = before;
    if (answer) {
        after = *answer;
    } else {
        TrialPropertiesDialog dialog(before, document->trial().frameCount(), parent);
        if (dialog.exec() != QDialog::Accepted)
            return false;
        after = dialog.properties();
    }
    const std::string error = validateProperties(after);
    if (!error.empty()) {
        *message = tr("Trial properties not changed: %1.").arg(QString::fromStdString(error));
        return false;
    }
    if (after == before)
        return false;
    document->undoStack()->push(new TrialPropertiesCommand(document, before, after));
    *message = tr("Trial properties: %1 Hz, %2, first frame %3 (saved with the file; Undo reverts)")
                   .arg(after.frameRate)
                   .arg(QString::fromStdString(after.units))
                   .arg(after.firstFrame);
    return true;
}

} // namespace trajfill::ui
