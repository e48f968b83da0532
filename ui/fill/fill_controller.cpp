// SPDX-License-Identifier: GPL-3.0-or-later
#include "fill/fill_controller.h"

#include "commands/apply_fill_command.h"
#include "commands/command_ids.h"
#include "document.h"

#include <QElapsedTimer>
#include <QUndoStack>

#include <algorithm>

namespace trajfill::ui {

namespace {

class BatchFillCommand : public QUndoCommand
{
public:
    using QUndoCommand::QUndoCommand;
    int id() const override { return static_cast<int>(CommandId::BatchFill); }
};

QString count(int n, const char* one, const char* many)
{
    return QStringLiteral("%1 %2").arg(n).arg(QLatin1String(n == 1 ? one : many));
}

QString frameText(const Trial& t, FrameRange r)
{
    return QString::fromStdString(describeFrames(t, r));
}

} // namespace

FillController::FillController(Document* document, QObject* parent)
    : QObject(parent)
    , m_document(document)
{
    connect(document, &Document::trajectoryChanged, this, &FillController::onTrajectoryChanged);
    connect(document, &Document::markersReset, this, &FillController::clearGap);
    // A donor included or excluded by the user changes what an inter-marker fill may use.
    connect(document, &Document::donorUseChanged, this, [this](int) {
        if (m_gap)
            recompute();
    });
    // Methods that model time (Kalman, Woltring) depend on the frame rate.
    connect(document, &Document::propertiesChanged, this, [this] {
        if (m_gap)
            recompute();
    });
}

const FillMethod* FillController::method() const
{
    return builtinFillMethods().find(m_methodId.toStdString());
}

void FillController::setMethod(const QString& id)
{
    if (id == m_methodId)
        return;
    m_methodId = id;
    m_params = {};
    recompute();
}

void FillController::setMethod(const QString& id, const ParamValues& params)
{
    m_methodId = id;
    m_params = params;
    recompute();
}

void FillController::setParams(const ParamValues& params)
{
    m_params = params;
    recompute();
}

void FillController::setGap(std::size_t marker, FrameRange gap)
{
    m_marker = marker;
    m_gap = gap;
    recompute();
}

void FillController::clearGap()
{
    ++m_generation;
    m_computing = false;
    m_provisional = false;
    m_applyPending = false;
    m_gap.reset();
    m_preview.reset();
    m_refusal.clear();
    emit previewChanged();
}

const std::vector<std::string>& FillController::provisionalMethods()
{
    static const std::vector<std::string> ids { "rigid-body", "cubic-spline", "linear" };
    return ids;
}

void FillController::computeProvisional(const Trial& trial, const FillRequest& request)
{
    // Fast methods with their default parameters (auto's parameters are not theirs); the
    // first that fills stands in until auto's answer arrives.
    QElapsedTimer timer;
    timer.start();
    for (const std::string& id : provisionalMethods()) {
        const FillMethod* fm = builtinFillMethods().find(id);
        if (!fm)
            continue;
        FillRequest req;
        req.trial = &trial;
        req.marker = request.marker;
        req.gap = request.gap;
        Result<FillOutcome> r = fm->fill(req);
        if (!r.ok())
            continue;
        FillOutcome outcome = std::move(r).value();
        if (outcome.chosenMethod.empty())
            outcome.chosenMethod = id;
        std::string note = "provisional (" + id + ") while auto measures the methods on test gaps...";
        if (!outcome.note.empty())
            note += " " + outcome.note;
        if (m_applyPending)
            note += " Apply requested: auto's fill is applied as soon as it arrives.";
        outcome.note = std::move(note);
        outcome.estimate.reset();
        m_preview = std::move(outcome);
        m_provisional = true;
        break;
    }
    m_lastMs = static_cast<double>(timer.nsecsElapsed()) / 1e6;
}

void FillController::recompute(bool keepPendingApply)
{
    ++m_generation;
    m_computing = false;
    m_provisional = false;
    if (!keepPendingApply)
        m_applyPending = false;
    m_preview.reset();
    m_refusal.clear();
    if (m_gap && m_document->hasTrial() && m_marker < m_document->trial().markers.size()) {
        const FillMethod* fm = method();
        if (!fm) {
            m_refusal = tr("no fill method \"%1\"").arg(m_methodId);
        } else {
            const Trial& trial = m_document->trial();
            const Trajectory& traj = trial.markers[m_marker].traj;
            bool missing = false;
            for (std::int64_t f = m_gap->begin; f < m_gap->end && !missing; ++f)
                missing = !traj.isValid(f);
            if (!missing) {
                m_refusal = tr("these frames are already filled");
            } else {
                FillRequest req;
                req.marker = m_marker;
                req.gap = *m_gap;
                req.params = m_params;
                const std::size_t samples = trial.frameCount() * trial.markers.size();
                const bool slow = m_methodId == QLatin1String("auto");
                if (slow || samples > m_asyncThreshold) {
                    // Large trial or auto: compute on a worker from a snapshot; the GUI stays
                    // responsive. Auto shows a fast method's fill meanwhile.
                    auto work = std::make_shared<Work>();
                    work->generation = m_generation;
                    work->trial = m_document->snapshot();
                    m_computing = true;
                    m_job.start(
                        [work, fm, req](JobControl&) mutable {
                            QElapsedTimer timer;
                            timer.start();
                            req.trial = work->trial.get();
                            work->result = fm->fill(req);
                            work->milliseconds = static_cast<double>(timer.nsecsElapsed()) / 1e6;
                            return work;
                        },
                        [this](std::shared_ptr<Work> done) { onWorkerFinished(done); });
                    if (slow)
                        computeProvisional(trial, req);
                } else {
                    req.trial = &trial;
                    QElapsedTimer timer;
                    timer.start();
                    Result<FillOutcome> r = fm->fill(req);
                    m_lastMs = static_cast<double>(timer.nsecsElapsed()) / 1e6;
                    if (r.ok())
                        m_preview = std::move(r).value();
                    else
                        m_refusal = QString::fromStdString(r.error().message);
                }
            }
        }
    }
    emit previewChanged();
}

void FillController::onWorkerFinished(const std::shared_ptr<Work>& work)
{
    if (!work)
        return;
    // Let go of the snapshot at once: while it is held, every edit copies the trial.
    const bool sameTrial = work->trial == m_document->snapshot();
    work->trial.reset();
    // A newer request makes this result stale; an edit since the snapshot asks for a new one.
    if (work->generation != m_generation || !work->result)
        return;
    if (!sameTrial) {
        recompute(true);
        return;
    }
    m_computing = false;
    m_provisional = false;
    m_lastMs = work->milliseconds;
    m_preview.reset();
    if (work->result->ok())
        m_preview = std::move(*work->result).value();
    else
        m_refusal = QString::fromStdString(work->result->error().message);
    const bool apply = m_applyPending && m_preview;
    m_applyPending = false;
    emit previewChanged();
    if (apply)
        applyNow();
}

bool FillController::applyPreview()
{
    if (!m_preview || !m_gap)
        return false;
    if (m_provisional && m_computing) {
        // Never apply the stand-in: apply auto's answer when it arrives (onWorkerFinished).
        if (m_applyPending)
            return true;
        m_applyPending = true;
        m_preview->note += " Apply requested: auto's fill is applied as soon as it arrives.";
        emit previewChanged();
        return true;
    }
    return applyNow();
}

bool FillController::applyNow()
{
    if (!m_preview || !m_gap)
        return false;
    const Trial& t = m_document->trial();
    TrajectoryPatch patch = m_preview->patch;
    FillRecord rec;
    rec.marker = t.markers[patch.marker].label;
    rec.range = patch.range;
    rec.method = m_preview->chosenMethod.empty() ? m_methodId.toStdString() : m_preview->chosenMethod;
    rec.params = m_params.all();
    rec.note = m_preview->note;
    if (m_preview->estimate) {
        rec.estimatedErrorMm = m_preview->estimate->meanMm;
        rec.estimatedErrorSdMm = m_preview->estimate->sdMm;
        rec.estimateTests = m_preview->estimate->tests;
    }
    patch.records = { rec };
    patch.recordsApplied = false;
    const QString text =
        tr("Fill %1 %2 (%3)")
            .arg(QString::fromStdString(rec.marker), frameText(t, patch.range), QString::fromStdString(rec.method));
    m_applying = true;
    m_document->undoStack()->push(new ApplyFillCommand(m_document, std::move(patch), text));
    m_applying = false;
    const std::size_t marker = m_marker;
    const FrameRange gap = *m_gap;
    m_document->setRefusal(m_marker, gap, {});
    clearGap();
    emit previewApplied(marker, gap);
    return true;
}

Result<BatchFillResult> FillController::fillAll(const std::vector<std::size_t>& markers, std::int64_t maxGapFrames)
{
    BatchFillOptions opt;
    opt.method = m_methodId.toStdString();
    opt.params = m_params;
    opt.markers = markers;
    opt.maxGapFrames = maxGapFrames;
    Result<BatchFillResult> plan = planBatchFill(m_document->trial(), opt);
    if (!plan.ok())
        return plan;
    BatchFillResult& result = plan.value();
    const Trial& t = m_document->trial();
    for (const GapFillResult& g : result.gaps) {
        if (g.status == GapFillStatus::Refused)
            m_document->setRefusal(g.marker, g.range, QString::fromStdString(g.message));
        else if (g.status == GapFillStatus::TooLong)
            m_document->setRefusal(g.marker, g.range, tr("longer than the maximum gap"));
    }
    if (!result.patches.empty()) {
        auto* parent = new BatchFillCommand(
            tr("Fill %1 (%2)").arg(count(static_cast<int>(result.patches.size()), "gap", "gaps"), m_methodId));
        for (TrajectoryPatch& p : result.patches) {
            const QString text =
                tr("Fill %1 %2").arg(QString::fromStdString(t.markers[p.marker].label), frameText(t, p.range));
            new ApplyFillCommand(m_document, p, text, parent);
        }
        m_applying = true;
        m_document->undoStack()->push(parent);
        m_applying = false;
    }
    clearGap();
    return plan;
}

QString FillController::describe(const BatchFillResult& r, const Trial& trial)
{
    QString s = tr("Filled %1").arg(count(r.filled, "gap", "gaps"));
    if (r.held)
        s += tr(", held %1 at the trial ends").arg(r.held);
    if (r.refused)
        s += tr(", refused %1").arg(r.refused);
    if (r.tooLong)
        s += tr(", left %1 longer than the maximum").arg(r.tooLong);
    if (r.atEdge)
        s += tr(", left %1 at the trial start or end").arg(r.atEdge);
    if (r.neverSeen)
        s += tr(", %1 never seen").arg(count(r.neverSeen, "marker", "markers"));
    if (r.suspect)
        s += tr(", left %1 (edges look discontinuous; fill each on its own if it is right)")
                 .arg(count(r.suspect, "suspect gap", "suspect gaps"));
    s += QLatin1Char('.');
    int listed = 0;
    for (const GapFillResult& g : r.gaps) {
        if ((g.status != GapFillStatus::Refused && g.status != GapFillStatus::Suspect) || listed >= 8)
            continue;
        s += QStringLiteral("\n%1 %2: %3")
                 .arg(QString::fromStdString(g.markerLabel), frameText(trial, g.range),
                     QString::fromStdString(g.message));
        ++listed;
    }
    if (r.refused + r.suspect > listed)
        s += tr("\n... and %1 more").arg(count(r.refused + r.suspect - listed, "gap", "gaps"));
    return s;
}

void FillController::onTrajectoryChanged(int marker, qint64, qint64)
{
    if (!m_gap || m_applying)
        return;
    bool affected = static_cast<std::size_t>(marker) == m_marker;
    if (m_preview)
        affected = affected
            || std::find(m_preview->donors.begin(), m_preview->donors.end(), static_cast<std::size_t>(marker))
                != m_preview->donors.end();
    if (affected)
        clearGap();
}

} // namespace trajfill::ui
