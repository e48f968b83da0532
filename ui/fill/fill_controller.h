// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "util/background_job.h"

#include <trajfill/fill/batch.h>
#include <trajfill/fill/fill_method.h>
#include <trajfill/model/frame_range.h>

#include <QObject>
#include <QString>

#include <memory>
#include <optional>
#include <vector>

namespace trajfill::ui {

class Document;

/// Preview, then apply. Holds the chosen method and parameters and the selected gap, computes
/// the preview with the same FillMethod::fill() that apply uses, and on apply pushes exactly
/// that patch. The preview is dropped whenever the target or a donor changes.
///
/// `auto` (slow: it measures every method on test gaps) always computes on a worker; until
/// its answer arrives a fast method (rigid-body, else cubic-spline, else linear) is shown as a
/// provisional preview (isProvisional()). Applying while auto computes applies auto's answer
/// when it arrives, never the provisional fill.
class FillController : public QObject
{
    Q_OBJECT
public:
    explicit FillController(Document* document, QObject* parent = nullptr);

    void setMethod(const QString& id);
    /// Method and its parameters at once (one recomputation).
    void setMethod(const QString& id, const ParamValues& params);
    QString methodId() const { return m_methodId; }
    const FillMethod* method() const;
    void setParams(const ParamValues& params);
    const ParamValues& params() const { return m_params; }

    /// Select one gap (0-based frames) and compute its preview at once.
    void setGap(std::size_t marker, FrameRange gap);
    void clearGap();
    bool hasGap() const { return m_gap.has_value(); }
    std::size_t gapMarker() const { return m_marker; }
    FrameRange gap() const { return m_gap.value_or(FrameRange {}); }

    /// The current preview, or nullptr when there is none (no gap, or refused).
    const FillOutcome* preview() const { return m_preview ? &*m_preview : nullptr; }
    /// Why the method refused the selected gap (empty when it did not).
    QString refusal() const { return m_refusal; }
    /// True while a preview is being computed on a worker thread (large trials, auto).
    bool isComputing() const { return m_computing; }
    /// True while preview() is a fast method's stand-in shown until auto's answer arrives.
    bool isProvisional() const { return m_provisional; }
    /// True after applyPreview() was asked while auto computed: its answer is applied on arrival.
    bool isApplyPending() const { return m_applyPending; }
    /// The methods tried in order for the provisional preview of auto.
    static const std::vector<std::string>& provisionalMethods();
    /// Trials with more samples than this compute previews off the GUI thread (0 = always).
    void setAsyncThreshold(std::size_t samples) { m_asyncThreshold = samples; }
    /// Wall time of the last preview computation in milliseconds.
    double lastPreviewMs() const { return m_lastMs; }

    /// Push the previewed patch as one undo step. False when there is nothing to apply.
    /// While auto computes (isProvisional()), remembers the request and returns true: auto's
    /// answer is applied as soon as it arrives, unless the gap, method or parameters change
    /// first (then the request is dropped).
    bool applyPreview();

    /// Fill every gap of these markers (all when empty) no longer than maxGapFrames (0 = no
    /// limit) as one undo step. Refusals are noted in the document. Returns the plan.
    Result<BatchFillResult> fillAll(const std::vector<std::size_t>& markers, std::int64_t maxGapFrames);

    /// One-line account of a batch result for a user.
    static QString describe(const BatchFillResult& result, const Trial& trial);

signals:
    void previewChanged();
    /// A fill was pushed by applyPreview() (at once, or when auto's answer arrived).
    void previewApplied(std::size_t marker, trajfill::FrameRange gap);

private:
    struct Work
    {
        quint64 generation = 0;
        std::shared_ptr<const Trial> trial;
        std::optional<Result<FillOutcome>> result;
        double milliseconds = 0.0;
    };

    /// keepPendingApply: a recomputation of the same request (the trial changed under the
    /// worker) keeps a pending apply.
    void recompute(bool keepPendingApply = false);
    void computeProvisional(const Trial& trial, const FillRequest& request);
    bool applyNow();
    void onWorkerFinished(const std::shared_ptr<Work>& work);
    void onTrajectoryChanged(int marker, qint64 begin, qint64 end);

    Document* m_document;
    QString m_methodId = QStringLiteral("linear");
    ParamValues m_params;
    std::size_t m_marker = 0;
    std::optional<FrameRange> m_gap;
    std::optional<FillOutcome> m_preview;
    QString m_refusal;
    double m_lastMs = 0.0;
    bool m_applying = false;
    bool m_computing = false;
    bool m_provisional = false;
    bool m_applyPending = false;
    std::size_t m_asyncThreshold = 250000;
    quint64 m_generation = 0;
    BackgroundJob<std::shared_ptr<Work>> m_job { this };
};

} // namespace trajfill::ui
