// SPDX-License-Identifier: GPL-3.0-or-later
#include "repair/smooth_dialog.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QPushButton>
#include <QSettings>
#include <QVBoxLayout>

#include <algorithm>

namespace trajfill::ui {

SmoothDialog::SmoothDialog(double frameRate, QWidget* parent)
    : QDialog(parent)
    , m_cutoff(new QDoubleSpinBox(this))
    , m_order(new QComboBox(this))
    , m_error(new QLabel(this))
{
    setWindowTitle(tr("Smooth Selected Frames"));
    setObjectName(QStringLiteral("smoothDialog"));
    auto* l = new QVBoxLayout(this);
    auto* form = new QFormLayout;
    const double nyquist = frameRate > 0 ? frameRate / 2.0 : 1000.0;
    QSettings settings;
    m_cutoff->setObjectName(QStringLiteral("smoothCutoff"));
    m_cutoff->setDecimals(1);
    m_cutoff->setRange(0.1, std::max(0.2, nyquist - 0.1));
    m_cutoff->setSuffix(tr(" Hz"));
    m_cutoff->setValue(
        std::min(settings.value(QStringLiteral("smooth/cutoffHz"), 6.0).toDouble(), m_cutoff->maximum()));
    m_cutoff->setToolTip(tr("The -3 dB frequency of the zero-lag result (corrected for the forward-backward pass)"));
    m_order->setObjectName(QStringLiteral("smoothOrder"));
    for (int o : { 2, 4, 6, 8 })
        m_order->addItem(QString::number(o), o);
    m_order->setCurrentIndex(std::max(0, m_order->findData(settings.value(QStringLiteral("smooth/order"), 4).toInt())));
    form->addRow(tr("Cutoff:"), m_cutoff);
    form->addRow(tr("Order:"), m_order);
    l->addLayout(form);
    auto* note = new QLabel(tr("Zero-lag low-pass Butterworth; the preview shows the result in red."), this);
    note->setWordWrap(true);
    l->addWidget(note);
    m_error->setStyleSheet(QStringLiteral("color: #b01c1c;"));
    m_error->setWordWrap(true);
    m_error->hide();
    l->addWidget(m_error);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
    m_ok = buttons->button(QDialogButtonBox::Ok);
    m_ok->setText(tr("Smooth"));
    l->addWidget(buttons);
    connect(buttons, &QDialogButtonBox::accepted, this, [this] {
        QSettings s;
        s.setValue(QStringLiteral("smooth/cutoffHz"), m_cutoff->value());
        s.setValue(QStringLiteral("smooth/order"), m_order->currentData().toInt());
        accept();
    });
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    connect(m_cutoff, &QDoubleSpinBox::valueChanged, this, &SmoothDialog::optionsChanged);
    connect(m_order, &QComboBox::currentIndexChanged, this, &SmoothDialog::optionsChanged);
}

edit::ButterworthOptions SmoothDialog::options() const
{
    edit::ButterworthOptions o;
    o.cutoffHz = m_cutoff->value();
    o.order = m_order->currentData().toInt();
    return o;
}

void SmoothDialog::setError(const QString& text)
{
    m_error->setText(text);
    m_error->setVisible(!text.isEmpty());
    m_ok->setEnabled(text.isEmpty());
}

} // namespace trajfill::ui
