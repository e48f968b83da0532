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

    QString formatId() const;
    WriteOptions options() const;

private:
    void updateEnabled();

    QComboBox* m_format;
    QComboBox* m_separator;
    QComboBox* m_missing;
    QSpinBox* m_precision;
};

} // namespace trajfill::ui
