// SPDX-License-Identifier: GPL-3.0-or-later
#include "fill/fill_panel.h"

#include "document.h"
#include "fill/fill_controller.h"
#include "fill/param_form.h"

#include <trajfill/fill/batch.h>
#include <trajfill/fill/fill_method.h>
#include <trajfill/model/trial.h>

#include <QCheckBox>
#include <QComboBox>
#include <QElapsedTimer>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QSettings>
#include <QSpinBox>
#include <QVBoxLayout>

namespace trajfill::ui {

FillPanel::FillPanel(Document* document, FillController* fill, QWidget* parent)
    : QWidget(parent)
    , m_document(document)
    , m_fill(fill)
{
    setObjectName(QStringLiteral("fillPanel"));
    auto* l = new QVBoxLayout(this);
    l->setContentsMargins(6, 6, 6, 6);
    auto* form = new QFormLayout;
    m_method = new QComboBox(this);
    m_method->setObjectName(QStringLiteral("fillMethod"));
    // The longest method name does not set the dock's width; the list shows names whole.
    m_method->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    m_method->setMinimumContentsLength(14);
    for (const auto& m : builtinFillMethods().methods())
        m_method->addItem(QString::fromStdString(m->displayName()), QString::fromStdString(m->id()));
    form->addRow(tr("Method"), m_method);
    l->addLayout(form);
    m_methodHelp = new QLabel(this);
    m_methodHelp->setWordWrap(true);
    m_methodHelp->setStyleSheet(QStringLiteral("color: #444;"));
    l->addWidget(m_methodHelp);
    m_paramForm = new ParamForm(this);
    l->addWidget(m_paramForm);

    m_previewLabel = new QLabel(this);
    m_previewLabel->setObjectName(QStringLiteral("previewLabel"));
    m_previewLabel->setWordWrap(true);
    m_previewLabel->setFrameShape(QFrame::StyledPanel);
    m_previewLabel->setMinimumHeight(48);
    m_previewLabel->setTextInteractionFlags(Qt::TextSelectableByMouse);
    l->addWidget(m_previewLabel);
    m_applyButton = new QPushButton(tr("Apply preview (Space)"), this);
    m_applyButton->setObjectName(QStringLiteral("applyButton"));
    l->addWidget(m_applyButton);

    auto* batch = new QFormLayout;
    auto* maxRow = new QHBoxLayout;
    m_maxGap = new QSpinBox(this);
    m_maxGap->setObjectName(QStringLiteral("maxGap"));
    m_maxGap->setRange(0, 10000000);
    m_maxGap->setSpecialValueText(tr("no limit"));
    m_maxGap->setSuffix(tr(" frames"));
    m_maxGap->setValue(25);
    m_maxGapMs = new QLabel(this);
    maxRow->addWidget(m_maxGap, 1);
    maxRow->addWidget(m_maxGapMs);
    batch->addRow(tr("Max gap"), maxRow);
    l->addSpacing(8);
    l->addLayout(batch);
    auto* fillMarker = new QPushButton(tr("Fill all gaps of this marker"), this);
    auto* fillSelected = new QPushButton(tr("Fill gaps of selected markers"), this);
    auto* fillTrial = new QPushButton(tr("Fill all gaps of the trial"), this);
    l->addWidget(fillMarker);
    l->addWidget(fillSelected);
    l->addWidget(fillTrial);
    m_summary = new QPlainTextEdit(this);
    m_summary->setObjectName(QStringLiteral("batchSummary"));
    m_summary->setReadOnly(true);
    m_summary->setPlaceholderText(tr("What a batch fill filled and refused appears here."));
    m_summary->setMaximumHeight(160);
    l->addWidget(m_summary);
    l->addStretch();

    connect(m_method, &QComboBox::currentIndexChanged, this, &FillPanel::refreshMethod);
    connect(m_paramForm, &ParamForm::changed, this, [this] { m_fill->setParams(m_paramForm->values()); });
    connect(m_applyButton, &QPushButton::clicked, this, &FillPanel::applyRequested);
    connect(m_maxGap, &QSpinBox::valueChanged, this, &FillPanel::updateMaxGapLabel);
    connect(fillMarker, &QPushButton::clicked, this, [this] { emit fillRequested(FillScope::Marker); });
    connect(fillSelected, &QPushButton::clicked, this, [this] { emit fillRequested(FillScope::SelectedMarkers); });
    connect(fillTrial, &QPushButton::clicked, this, [this] { emit fillRequested(FillScope::Trial); });
    refreshMethod();
}

QString FillPanel::methodId() const
{
    return m_method->currentData().toString();
}

QString FillPanel::methodText() const
{
    return m_method->currentText();
}

void FillPanel::setMethod(const QString& id)
{
    const int i = m_method->findData(id);
    if (i >= 0)
        m_method->setCurrentIndex(i);
}

void FillPanel::refreshMethod()
{
    const QString id = methodId();
    const FillMethod* fm = builtinFillMethods().find(id.toStdString());
    QStringList labels;
    for (const Marker& m : m_document->trial().markers)
        labels << QString::fromStdString(m.label);
    if (fm) {
        m_methodHelp->setText(QString::fromStdString(fm->description()));
        m_paramForm->setSpecs(fm->parameters(), labels);
    }
    m_fill->setMethod(id, m_paramForm->values());
}

int FillPanel::maxGap() const
{
    return m_maxGap->value();
}

QString FillPanel::maxGapText() const
{
    return m_maxGap->text();
}

void FillPanel::setMaxGap(int frames)
{
    m_maxGap->setValue(frames);
}

void FillPanel::updateMaxGapLabel()
{
    const double rate = m_document->hasTrial() ? m_document->trial().frameRate : 0.0;
    if (m_maxGap->value() == 0)
        m_maxGapMs->setText(QString());
    else if (rate > 0)
        m_maxGapMs->setText(tr("= %1 ms").arg(1000.0 * m_maxGap->value() / rate, 0, 'f', 0));
    else
        m_maxGapMs->setText(tr("(rate unknown)"));
}

void FillPanel::updatePreview()
{
    const Trial& t = m_document->trial();
    const FillOutcome* p = m_fill->preview();
    if (p) {
        QString text = tr("<b>Preview</b>: %1, %2 of %3<br>computed in %4 ms")
                           .arg(QString::fromStdString(
                                    p->chosenMethod.empty() ? m_fill->methodId().toStdString() : p->chosenMethod),
                               QString::fromStdString(describeFrames(t, p->patch.range, true)),
                               QString::fromStdString(t.markers[p->patch.marker].label))
                           .arg(m_fill->lastPreviewMs(), 0, 'f', 2);
        if (!p->note.empty())
            text += QStringLiteral("<br>") + QString::fromStdString(p->note).toHtmlEscaped();
        m_previewLabel->setText(text);
        m_previewLabel->setStyleSheet(QStringLiteral("color: #000;"));
    } else if (m_fill->isComputing()) {
        m_previewLabel->setText(tr("Computing the preview with %1...").arg(methodText().toHtmlEscaped()));
        m_previewLabel->setStyleSheet(QStringLiteral("color: #555;"));
    } else if (m_fill->hasGap() && !m_fill->refusal().isEmpty()) {
        m_previewLabel->setText(tr("<b>Refused</b>: %1").arg(m_fill->refusal().toHtmlEscaped()));
        m_previewLabel->setStyleSheet(QStringLiteral("color: #a00000;"));
    } else {
        m_previewLabel->setText(tr("Select a gap in the table or click its band in the plot to preview a fill."));
        m_previewLabel->setStyleSheet(QStringLiteral("color: #555;"));
    }
    m_applyButton->setEnabled(p != nullptr);
}

QString FillPanel::previewText() const
{
    return m_previewLabel->text();
}

bool FillPanel::fillBatch(const std::vector<std::size_t>& markers, QString* message)
{
    QElapsedTimer timer;
    timer.start();
    Result<BatchFillResult> r = m_fill->fillAll(markers, maxGap());
    if (!r.ok()) {
        *message = tr("Batch fill failed: %1").arg(QString::fromStdString(r.error().describe()));
        return false;
    }
    const QString text = FillController::describe(r.value(), m_document->trial())
        + tr("\n(%1, max gap %2, %3 ms)").arg(methodText(), maxGapText()).arg(timer.elapsed());
    setSummary(text);
    *message = text.section(QLatin1Char('\n'), 0, 0);
    return true;
}

QString FillPanel::summary() const
{
    return m_summary->toPlainText();
}

void FillPanel::setSummary(const QString& text)
{
    m_summary->setPlainText(text);
}

void FillPanel::clearSummary()
{
    m_summary->clear();
}

void FillPanel::readSettings(const QSettings& s)
{
    const QString fallback = builtinFillMethods().find("auto") ? QStringLiteral("auto") : QStringLiteral("linear");
    setMethod(s.value(QStringLiteral("fill/method"), fallback).toString());
    setMaxGap(s.value(QStringLiteral("fill/maxGap"), 25).toInt());
    updateMaxGapLabel();
}

void FillPanel::writeSettings(QSettings& s) const
{
    s.setValue(QStringLiteral("fill/method"), methodId());
    s.setValue(QStringLiteral("fill/maxGap"), maxGap());
}

bool FillPanel::confirmApply(std::size_t marker, FrameRange gap)
{
    static const QString kAskRiskyApply = QStringLiteral("fill/askBeforeRiskyApply");
    const Trial& t = m_document->trial();
    const int limit = maxGap(); // 0 = no limit
    const bool tooLong = limit > 0 && gap.size() > limit;
    const bool atStart = gap.begin <= 0;
    const bool atEnd = gap.end >= static_cast<std::int64_t>(t.frameCount());
    if (!tooLong && !atStart && !atEnd)
        return true;
    QSettings settings;
    if (!settings.value(kAskRiskyApply, true).toBool())
        return true;
    if (!m_interactive)
        return m_riskyApplyAnswer();

    QStringList why;
    if (tooLong)
        why << tr("it is %1 frames long, longer than Max gap (%2)").arg(gap.size()).arg(maxGapText());
    if (atStart && atEnd)
        why << tr("the marker is never measured");
    else if (atStart || atEnd)
        why << tr("it touches the trial's %1, so %2 can only extrapolate it")
                   .arg(atStart ? tr("start") : tr("end"), methodText());
    QMessageBox box(QMessageBox::Question, tr("Apply this fill?"),
        tr("The gap of %1 %2: %3.\nThe batch fill refuses such a gap. Apply the fill anyway?")
            .arg(QString::fromStdString(t.markers[marker].label), QString::fromStdString(describeFrames(t, gap, true)),
                why.join(tr("; "))),
        QMessageBox::NoButton, window());
    box.setObjectName(QStringLiteral("riskyApplyBox"));
    QPushButton* applyButton = box.addButton(tr("Apply"), QMessageBox::AcceptRole);
    box.addButton(QMessageBox::Cancel);
    box.setDefaultButton(applyButton);
    auto* dontAsk = new QCheckBox(tr("Don't ask again"), &box);
    dontAsk->setObjectName(QStringLiteral("dontAskAgain"));
    box.setCheckBox(dontAsk);
    box.exec();
    const bool apply = box.clickedButton() == applyButton;
    if (apply && dontAsk->isChecked())
        settings.setValue(kAskRiskyApply, false); // remembered for the next Apply and session
    return apply;
}

} // namespace trajfill::ui
