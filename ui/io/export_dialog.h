// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/io/formats.h>

#include <QDialog>

class QComboBox;
class QSpinBox;

namespace trajfill::ui {

/// Options of a text export: format (every writable non-C3D format), separator, how missing
/// samples are written, precision.
class ExportDialog : public QDialog
{
    Q_OBJECT
public:
    explicit ExportDialog(QWidget* parent = nullptr);

    /// The precision the dialog starts with: Mokka's 6 significant digits.
    static constexpr int kDefaultPrecision = 6;

    QString formatId() const;
    /// Separator, missing style and precision, for whichever format is chosen (precision applies to all).
    WriteOptions options() const;

private:
    void updateEnabled();

    QComboBox* m_format;
    QComboBox* m_separator;
    QComboBox* m_missing;
    QSpinBox* m_precision;
};

} // namespace trajfill::ui
