// SPDX-License-Identifier: GPL-3.0-or-later
#include "fill/param_form.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QListWidget>
#include <QSpinBox>

#include <cmath>
#include <limits>

namespace trajfill::ui {

ParamForm::ParamForm(QWidget* parent)
    : QWidget(parent)
    , m_layout(new QFormLayout(this))
{
    m_layout->setContentsMargins(0, 0, 0, 0);
}

void ParamForm::setSpecs(
    const std::vector<ParamSpec>& specs, const QStringList& markerLabels, const ParamValues& values)
{
    while (m_layout->rowCount() > 0)
        m_layout->removeRow(0);
    m_fields.clear();
    for (const ParamSpec& spec : specs) {
        const QString value = QString::fromStdString(values.has(spec.key) ? values.text(spec.key) : spec.defaultValue);
        QWidget* w = nullptr;
        const bool hasRange = spec.max > spec.min;
        switch (spec.kind) {
        case ParamSpec::Kind::Int: {
            auto* s = new QSpinBox(this);
            s->setRange(hasRange ? static_cast<int>(spec.min) : 0, hasRange ? static_cast<int>(spec.max) : 1000000);
            s->setValue(value.toInt());
            connect(s, &QSpinBox::valueChanged, this, &ParamForm::changed);
            w = s;
            break;
        }
        case ParamSpec::Kind::Double: {
            auto* s = new QDoubleSpinBox(this);
            s->setDecimals(4);
            s->setRange(hasRange ? spec.min : -1e9, hasRange ? spec.max : 1e9);
            s->setValue(value.toDouble());
            connect(s, &QDoubleSpinBox::valueChanged, this, &ParamForm::changed);
            w = s;
            break;
        }
        case ParamSpec::Kind::Bool: {
            auto* c = new QCheckBox(this);
            c->setChecked(value == QLatin1String("true") || value == QLatin1String("1"));
            connect(c, &QCheckBox::toggled, this, &ParamForm::changed);
            w = c;
            break;
        }
        case ParamSpec::Kind::Choice: {
            auto* c = new QComboBox(this);
            for (const auto& ch : spec.choices)
                c->addItem(QString::fromStdString(ch));
            c->setCurrentText(value);
            connect(c, &QComboBox::currentIndexChanged, this, &ParamForm::changed);
            w = c;
            break;
        }
        case ParamSpec::Kind::Marker: {
            auto* c = new QComboBox(this);
            c->addItem(tr("(automatic)"), QString());
            for (const QString& l : markerLabels)
                c->addItem(l, l);
            const int i = c->findData(value);
            c->setCurrentIndex(i < 0 ? 0 : i);
            connect(c, &QComboBox::currentIndexChanged, this, &ParamForm::changed);
            w = c;
            break;
        }
        case ParamSpec::Kind::MarkerList: {
            auto* l = new QListWidget(this);
            l->setSelectionMode(QAbstractItemView::MultiSelection);
            l->setMaximumHeight(110);
            const QStringList chosen = value.split(QLatin1Char(','), Qt::SkipEmptyParts);
            for (const QString& label : markerLabels) {
                auto* item = new QListWidgetItem(label, l);
                item->setSelected(chosen.contains(label));
            }
            connect(l, &QListWidget::itemSelectionChanged, this, &ParamForm::changed);
            w = l;
            break;
        }
        }
        w->setObjectName(QString::fromStdString(spec.key));
        w->setToolTip(QString::fromStdString(spec.help));
        m_layout->addRow(QString::fromStdString(spec.label), w);
        m_fields.push_back({ spec, w });
    }
}

ParamValues ParamForm::values() const
{
    ParamValues v;
    for (const Field& f : m_fields) {
        QString text;
        switch (f.spec.kind) {
        case ParamSpec::Kind::Int: text = QString::number(static_cast<QSpinBox*>(f.widget)->value()); break;
        case ParamSpec::Kind::Double:
            text = QString::number(static_cast<QDoubleSpinBox*>(f.widget)->value(), 'g', 10);
            break;
        case ParamSpec::Kind::Bool:
            text = static_cast<QCheckBox*>(f.widget)->isChecked() ? QStringLiteral("true") : QStringLiteral("false");
            break;
        case ParamSpec::Kind::Choice: text = static_cast<QComboBox*>(f.widget)->currentText(); break;
        case ParamSpec::Kind::Marker: text = static_cast<QComboBox*>(f.widget)->currentData().toString(); break;
        case ParamSpec::Kind::MarkerList: {
            QStringList chosen;
            auto* l = static_cast<QListWidget*>(f.widget);
            for (int i = 0; i < l->count(); ++i)
                if (l->item(i)->isSelected())
                    chosen << l->item(i)->text();
            text = chosen.join(QLatin1Char(','));
            break;
        }
        }
        v.set(f.spec.key, text.toStdString());
    }
    return v;
}

QWidget* ParamForm::field(const QString& key) const
{
    for (const Field& f : m_fields)
        if (QString::fromStdString(f.spec.key) == key)
            return f.widget;
    return nullptr;
}

} // namespace trajfill::ui
