// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/model/frame_range.h>

#include <QWidget>

#include <cstddef>
#include <functional>
#include <vector>

class QComboBox;
class QSettings;
class QLabel;
class QPlainTextEdit;
class QPushButton;
class QSpinBox;

namespace trajfill::ui {

class Document;
class FillController;
class ParamForm;

/// Which markers a batch fill covers.
enum class FillScope {
    Marker, ///< the current marker
    SelectedMarkers, ///< the markers selected in the marker list
    Trial, ///< every marker of the trial
};

/// The "Fill" dock's panel: the method and its parameters, what the preview of the selected
/// gap is (or why it was refused), Apply, the batch fill's maximum gap and what the last batch
/// fill did. Feeds the method and parameters to the FillController; asks the window to apply
/// or to fill in batch.
class FillPanel : public QWidget
{
    Q_OBJECT
public:
    FillPanel(Document* document, FillController* fill, QWidget* parent = nullptr);

    QString methodId() const;
    /// The chosen method's display name.
    QString methodText() const;
    void setMethod(const QString& id);
    /// Re-read the method's help and parameter form (the marker labels of a new trial) and
    /// hand both to the FillController.
    void refreshMethod();

    int maxGap() const;
    /// The maximum gap as the spin box shows it ("no limit", "25 frames").
    QString maxGapText() const;
    void setMaxGap(int frames);
    /// Show the maximum gap in ms at the trial's frame rate.
    void updateMaxGapLabel();

    /// Show the FillController's preview state (preview, computing, refused, nothing).
    void updatePreview();
    QString previewText() const;

    /// Batch-fill these markers' gaps (empty: the whole trial) with the panel's method and
    /// maximum gap, and show what was filled and refused in the summary. `message` gets the
    /// summary's first line, or why the batch failed (then false).
    bool fillBatch(const std::vector<std::size_t>& markers, QString* message);
    QString summary() const;
    void setSummary(const QString& text);
    void clearSummary();

    /// The method (default auto) and the maximum gap (default 25 frames) of the last session.
    void readSettings(const QSettings& settings);
    void writeSettings(QSettings& settings) const;

    /// Before applying a gap longer than Max gap or touching the trial's start or end (the
    /// batch fill refuses it): ask, unless the user said "Don't ask again" (setting
    /// fill/askBeforeRiskyApply). True = apply. Not interactive: the answer set below.
    bool confirmApply(std::size_t marker, FrameRange gap);
    void setInteractive(bool interactive) { m_interactive = interactive; }
    /// The answer confirmApply() gives when not interactive (default: apply).
    void setRiskyApplyAnswer(std::function<bool()> answer) { m_riskyApplyAnswer = std::move(answer); }

    ParamForm* paramForm() const { return m_paramForm; }

signals:
    void applyRequested();
    void fillRequested(trajfill::ui::FillScope scope);

private:
    Document* m_document;
    FillController* m_fill;
    QComboBox* m_method = nullptr;
    QLabel* m_methodHelp = nullptr;
    ParamForm* m_paramForm = nullptr;
    QLabel* m_previewLabel = nullptr;
    QPushButton* m_applyButton = nullptr;
    QSpinBox* m_maxGap = nullptr;
    QLabel* m_maxGapMs = nullptr;
    QPlainTextEdit* m_summary = nullptr;
    bool m_interactive = true;
    std::function<bool()> m_riskyApplyAnswer = [] { return true; };
};

} // namespace trajfill::ui
