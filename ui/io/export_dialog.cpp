// SPDX-License-Identifier: GPL-3.0-or-later
#include "io/export_dialog.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QFormLayout>
#include <QSpinBox>

namespace trajfill::ui {

ExportDialog::ExportDialog(QWidget* parent)
    : QDialog(parent)
    , m_format(new QComboBox(this))
    , m_separator(new QComboBox(this))
    , m_missing(new QComboBox(this))
    , m_precision(new QSpinBox(this))
{
    setWindowTitle(tr("Export filled trajectories"));
    for (const auto& f : builtinFormats().formats())
        if (f->canWrite() && f->id() != "c3d")
            m_format->addItem(QString::fromStdString(f->displayName()), QString::fromStdString(f->id()));
    m_separator->addItem(tr("Comma ( , )"), QStringLiteral(","));
    m_separator->addItem(tr("Tab"), QStringLiteral("\t"));
    m_separator->addItem(tr("Semicolon ( ; )"), QStringLiteral(";"));
    m_separator->addItem(tr("Space"), QStringLiteral(" "));
    m_missing->addItem(tr("Empty field"), static_cast<int>(MissingStyle::Empty));
    m_missing->addItem(tr("Zero"), static_cast<int>(MissingStyle::Zero));
    // Digits, never kExactPrecision: the export is verified by reading it back within this precision.
    m_precision->setRange(3, 17);
    m_precision->setValue(kDefaultPrecision);
    m_precision->setSuffix(tr(" significant digits"));
    m_precision->setToolTip(tr("Significant digits of every coordinate in TRC, Mokka text and CSV "
                               "(6 is what Mokka writes; 17 reads back exactly)"));

    auto* form = new QFormLayout(this);
    form->addRow(tr("Format"), m_format);
    form->addRow(tr("Separator"), m_separator);
    form->addRow(tr("Missing samples"), m_missing);
    form->addRow(tr("Precision"), m_precision);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
    form->addRow(buttons);
    connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    connect(m_format, &QComboBox::currentIndexChanged, this, &ExportDialog::updateEnabled);
    updateEnabled();
}

void ExportDialog::updateEnabled()
{
    // TRC has its own fixed layout (tab separated); the separator choice is for the text formats.
    const bool trc = formatId() == QLatin1String("trc");
    m_separator->setEnabled(!trc);
}

QString ExportDialog::formatId() const
{
    return m_format->currentData().toString();
}

WriteOptions ExportDialog::options() const
{
    WriteOptions o;
    o.separator = m_separator->currentData().toString().toStdString();
    o.missing = static_cast<MissingStyle>(m_missing->currentData().toInt());
    o.precision = m_precision->value();
    return o;
}

} // namespace trajfill::ui
