// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/fill/fill_method.h>

#include <QStringList>
#include <QWidget>

#include <vector>

class QFormLayout;

namespace trajfill::ui {

/// A form built from a method's ParamSpec list: spin boxes for numbers, check boxes for
/// flags, combo boxes for choices and marker pickers. Emits changed() on every edit.
class ParamForm : public QWidget
{
    Q_OBJECT
public:
    explicit ParamForm(QWidget* parent = nullptr);

    void setSpecs(const std::vector<ParamSpec>& specs, const QStringList& markerLabels, const ParamValues& values = {});
    ParamValues values() const;
    int fieldCount() const { return static_cast<int>(m_fields.size()); }
    /// The editor widget for a parameter key (for tests), or nullptr.
    QWidget* field(const QString& key) const;

signals:
    void changed();

private:
    struct Field
    {
        ParamSpec spec;
        QWidget* widget = nullptr;
    };
    QFormLayout* m_layout;
    std::vector<Field> m_fields;
};

} // namespace trajfill::ui
