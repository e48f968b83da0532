// SPDX-License-Identifier: GPL-3.0-or-later
#include "repair/repair_controller.h"

#include "commands/apply_fill_command.h"
#include "commands/trial_edit_command.h"
#include "document.h"
#include "document_actions.h"
#include "plot/trace_plot_widget.h"
#include "repair/problems_dock.h"
#include "repair/problems_model.h"
#include "repair/smooth_dialog.h"
#include "selection/selection_sync.h"

#include <trajfill/gaps/gaps.h>

#include <QAction>
#include <QFutureWatcher>
#include <QInputDialog>
#include <QMenu>
#include <QPushButton>
#include <QUndoStack>
#include <QtConcurrent/QtConcurrentRun>

#include <cmath>
#include <limits>

namespace trajfill::ui {

namespace {

/// The trajectory after the patches, over their frames, for the plot's red overlay (NaN where missing).
std::vector<TraceOverlay> overlaysOf(const std::vector<TrajectoryPatch>& patches, std::size_t marker)
{
    std::vector<TraceOverlay> out;
    for (const auto& p : patches) {
        if (p.marker != marker || p.range.empty())
            continue;
        TraceOverlay o;
        o.name = QObject::tr("after the edit");
        o.color = QColor(220, 30, 30);
        o.range = p.range;
        const double nan = std::numeric_limits<double>::quiet_NaN();
        for (std::size_t i = 0; i < p.valid.size(); ++i) {
            o.x.push_back(p.valid[i] ? p.x[i] : nan);
            o.y.push_back(p.valid[i] ? p.y[i] : nan);
            o.z.push_back(p.valid[i] ? p.z[i] : nan);
        }
        out.push_back(std::move(o));
    }
    return out;
}

/// "1 problem (1 error)", "12 problems (3 errors)", "2 problems".
QString problemCountText(int count, int errors)
{
    QString text = count == 1 ? QObject::tr("1 problem") : QObject::tr("%1 problems").arg(count);
    if (errors > 0)
        text += errors == 1 ? QObject::tr(" (1 error)") : QObject::tr(" (%1 errors)").arg(errors);
    return text;
}

} // namespace

RepairController::RepairController(Document* document, SelectionSync* selection, TracePlotWidget* plot, QWidget* window)
    : QObject(window)
    , checkProblems(makeAction(
          window, "actionCheckProblems", tr("&Check for Problems"), { QKeySequence(QStringLiteral("Ctrl+Shift+K")) }))
    , deleteFrames(makeAction(window, "actionDeleteFrames", tr("&Delete Selected Frames"), { QKeySequence::Delete }))
    , swapFrames(makeAction(window, "actionSwapFrames", tr("S&wap Selected Frames With..."),
          { QKeySequence(QStringLiteral("Ctrl+Shift+W")) }))
    , assignFrames(makeAction(window, "actionAssignFrames", tr("&Assign Selected Frames To..."),
          { QKeySequence(QStringLiteral("Ctrl+Shift+A")) }))
    , smoothFrames(makeAction(window, "actionSmoothFrames", tr("&Smooth Selected Frames..."),
          { QKeySequence(QStringLiteral("Ctrl+Shift+M")) }))
    , cropTrial(makeAction(window, "actionCropTrial", tr("C&rop Trial to Selected Frames"),
          { QKeySequence(QStringLiteral("Ctrl+Shift+X")) }))
    , renameMarker(makeAction(window, "actionRenameMarker", tr("Re&name Marker..."), { QKeySequence(Qt::Key_F2) }))
    , deleteMarker(makeAction(
          window, "actionDeleteMarker", tr("Delete &Marker"), { QKeySequence(QStringLiteral("Shift+Delete")) }))
    , cancelFixAction(
          makeAction(window, "actionCancelFix", tr("Cancel the Fix Preview"), { QKeySequence(Qt::Key_Escape) }))
    , m_document(document)
    , m_selection(selection)
    , m_plot(plot)
    , m_window(window)
    , m_model(new ProblemsModel(this))
    , m_dock(new ProblemsDock(m_model, window))
    , m_watcher(std::make_unique<QFutureWatcher<std::vector<Problem>>>())
{
    connect(checkProblems, &QAction::triggered, this, &RepairController::runCheck);
    connect(deleteFrames, &QAction::triggered, this, &RepairController::onDeleteFrames);
    connect(swapFrames, &QAction::triggered, this, &RepairController::onSwapFrames);
    connect(assignFrames, &QAction::triggered, this, &RepairController::onAssignFrames);
    connect(smoothFrames, &QAction::triggered, this, &RepairController::onSmoothFrames);
    connect(cropTrial, &QAction::triggered, this, &RepairController::onCropTrial);
    connect(renameMarker, &QAction::triggered, this, &RepairController::onRenameMarker);
    connect(deleteMarker, &QAction::triggered, this, &RepairController::onDeleteMarker);
    connect(cancelFixAction, &QAction::triggered, this, &RepairController::cancelFix);
    cancelFixAction->setEnabled(false);

    connect(m_dock, &ProblemsDock::checkRequested, this, &RepairController::runCheck);
    connect(m_dock, &ProblemsDock::problemSelected, this, &RepairController::showProblem);
    connect(m_dock, &ProblemsDock::fixRequested, this, &RepairController::previewFix);
    connect(m_dock, &ProblemsDock::applyFixRequested, this, &RepairController::applyFix);
    connect(m_dock, &ProblemsDock::cancelFixRequested, this, &RepairController::cancelFix);
    connect(m_plot, &TracePlotWidget::contextMenuRequested, this, &RepairController::onContextMenu);
    connect(m_plot, &TracePlotWidget::rangeSelected, this, &RepairController::updateActions);
    connect(m_selection, &SelectionSync::markerChanged, this, &RepairController::updateActions);

    connect(m_watcher.get(), &QFutureWatcher<std::vector<Problem>>::finished, this, [this] {
        m_checking = false;
        if (std::exchange(m_checkAgain, false)) {
            runCheck();
            return;
        }
        std::vector<Problem> problems = m_watcher->result();
        const auto errors = std::count_if(
            problems.begin(), problems.end(), [](const Problem& p) { return p.severity == Severity::Error; });
        const int count = static_cast<int>(problems.size());
        m_model->setProblems(std::move(problems));
        m_outOfDate = false;
        m_dock->setStatus(count == 0 ? tr("No problems found") : problemCountText(count, static_cast<int>(errors)));
        m_dock->checkButton()->setEnabled(true);
        emit problemsChecked(count);
    });
    // The list describes the trial it was made from: a new trial empties it; an edit makes it out of date.
    connect(m_document, &Document::trialOpened, this, [this] {
        cancelFix();
        m_model->clear();
        m_dock->setStatus(m_document->hasTrial() ? tr("Not checked yet") : QString());
    });
    auto stale = [this] {
        if (m_applying || m_model->problems().empty() || m_outOfDate)
            return;
        m_outOfDate = true;
        m_dock->setStatus(m_dock->statusText() + tr(" - the trial changed since: Check again"));
    };
    // A previewed fix was computed from the samples as they were: any other change (an undo, a fill)
    // drops it, so a stale patch is never applied.
    connect(m_document, &Document::trajectoryChanged, this, [this, stale] {
        if (m_pending && !m_applying) {
            cancelFix();
            emit reported(tr("The fix preview was dropped: the trial changed"), false);
        }
        stale();
    });
    connect(m_document, &Document::markersReset, this, [this, stale] {
        if (m_pending && !m_applying)
            cancelFix();
        stale();
        updateActions();
    });
    updateActions();
}

RepairController::~RepairController()
{
    m_watcher->waitForFinished();
}

QList<QAction*> RepairController::actions() const
{
    return { checkProblems, deleteFrames, swapFrames, assignFrames, smoothFrames, cropTrial, renameMarker, deleteMarker,
        cancelFixAction };
}

void RepairController::addToMenu(QMenu* menu) const
{
    menu->addActions({ deleteFrames, swapFrames, assignFrames, smoothFrames, cropTrial });
    menu->addSeparator();
    menu->addActions({ renameMarker, deleteMarker });
    menu->addSeparator();
    menu->addAction(checkProblems);
}

void RepairController::updateActions()
{
    const bool has = m_document->hasTrial();
    const bool marker = has && m_selection->currentMarker() >= 0;
    const bool range = marker && !m_plot->selectedRange().empty();
    checkProblems->setEnabled(has);
    deleteFrames->setEnabled(range);
    swapFrames->setEnabled(range && m_document->trial().markers.size() > 1);
    assignFrames->setEnabled(range && m_document->trial().markers.size() > 1);
    smoothFrames->setEnabled(range);
    cropTrial->setEnabled(has && !m_plot->selectedRange().empty());
    renameMarker->setEnabled(marker);
    deleteMarker->setEnabled(marker);
}

void RepairController::runCheck()
{
    if (!m_document->hasTrial())
        return;
    if (m_checking) {
        m_checkAgain = true;
        return;
    }
    m_checking = true;
    m_dock->setStatus(tr("Checking..."));
    m_dock->checkButton()->setEnabled(false);
    std::shared_ptr<const Trial> trial = m_document->snapshot();
    m_watcher->setFuture(QtConcurrent::run([trial] { return findProblems(*trial); }));
}

QString RepairController::frames(FrameRange range) const
{
    const Trial& t = m_document->trial();
    return range.size() <= 1
        ? QString::number(t.toFileFrame(range.begin))
        : QStringLiteral("%1-%2").arg(t.toFileFrame(range.begin)).arg(t.toFileFrame(range.end - 1));
}

QString RepairController::label(std::size_t marker) const
{
    return QString::fromStdString(m_document->trial().markers.at(marker).label);
}

void RepairController::showProblem(const Problem& problem)
{
    if (!m_document->hasTrial() || problem.markers.empty() || problem.markers[0] >= m_document->trial().markers.size())
        return;
    m_selection->selectMarker(static_cast<int>(problem.markers[0]));
    m_plot->zoomToFrames(problem.frames);
    m_plot->setSelectedRange(problem.frames);
    m_plot->setCursorFrame(problem.frames.begin);
}

bool RepairController::previewFix(const Problem& problem)
{
    if (!m_document->hasTrial() || problem.markers.empty())
        return false;
    cancelFix();
    const Trial& t = m_document->trial();
    for (std::size_t m : problem.markers)
        if (m >= t.markers.size())
            return false;
    Result<std::vector<TrajectoryPatch>> patches =
        makeError(ErrorCode::InvalidArgument, "this problem has no automatic fix");
    Pending p;
    p.marker = problem.markers[0];
    p.frames = problem.frames;
    switch (problem.fix) {
    case FixKind::DeleteAndFill:
        patches = edit::deleteRange(t, p.marker, problem.frames);
        p.text = tr("Delete %1 %2").arg(label(p.marker), frames(problem.frames));
        p.fillAfter = true;
        break;
    case FixKind::SwapRange:
        if (problem.markers.size() >= 2) {
            patches = edit::swapRange(t, problem.markers[0], problem.markers[1], problem.frames);
            p.text = tr("Swap %1 and %2 %3")
                         .arg(label(problem.markers[0]), label(problem.markers[1]), frames(problem.frames));
        }
        break;
    case FixKind::AssignFragment:
        if (problem.markers.size() >= 2) {
            patches = edit::assignRange(t, problem.markers[1], problem.markers[0], problem.frames);
            p.text = tr("Assign %1 to %2 %3")
                         .arg(label(problem.markers[1]), label(problem.markers[0]), frames(problem.frames));
        }
        break;
    case FixKind::Inspect: break;
    }
    if (!patches) {
        emit reported(tr("Cannot fix: %1").arg(QString::fromStdString(patches.error().message)), true);
        return false;
    }
    p.patches = std::move(patches).value();
    showProblem(problem);
    m_pending = std::move(p);
    showPendingOverlay();
    m_dock->setFixPreviewed(true);
    cancelFixAction->setEnabled(true);
    emit fixPreviewChanged(true);
    emit reported(tr("Preview: %1 (Enter or Apply fix applies it, Esc cancels)").arg(m_pending->text), false);
    return true;
}

void RepairController::showPendingOverlay()
{
    if (!m_pending)
        return;
    m_plot->setOverlays(
        overlaysOf(m_pending->patches, static_cast<std::size_t>(std::max(0, m_selection->currentMarker()))));
}

void RepairController::clearOverlay()
{
    m_plot->setOverlays({});
}

bool RepairController::applyFix()
{
    if (!m_pending)
        return false;
    Pending p = std::move(*m_pending);
    m_pending.reset();
    endFixPreview();
    if (!pushPatches(std::move(p.patches), p.text))
        return false;
    if (p.fillAfter) {
        // The deleted frames are now (part of) a gap: select it, so the fill panel previews its fill.
        for (const Gap& g : findGaps(m_document->trial().markers.at(p.marker).traj, p.marker))
            if (g.range.overlaps(p.frames)) {
                m_selection->selectGap(p.marker, g.range);
                emit reported(tr("%1; the gap's fill is previewed: Apply (Enter) fills it").arg(p.text), false);
                break;
            }
    }
    runCheck();
    return true;
}

void RepairController::cancelFix()
{
    if (!m_pending)
        return;
    m_pending.reset();
    endFixPreview();
}

void RepairController::endFixPreview()
{
    m_dock->setFixPreviewed(false);
    cancelFixAction->setEnabled(false);
    clearOverlay();
    emit fixPreviewChanged(false);
}

bool RepairController::pushPatches(Result<std::vector<TrajectoryPatch>> patches, const QString& text)
{
    if (!patches) {
        emit reported(QString::fromStdString(patches.error().message), true);
        return false;
    }
    return pushPatches(std::move(patches).value(), text);
}

bool RepairController::pushPatches(std::vector<TrajectoryPatch> patches, const QString& text)
{
    if (patches.empty()) {
        emit reported(tr("%1: nothing to change").arg(text), false);
        return false;
    }
    auto* cmd = new QUndoCommand(text);
    for (TrajectoryPatch& p : patches)
        new ApplyFillCommand(m_document, std::move(p), text, cmd);
    m_applying = true;
    m_document->undoStack()->push(cmd);
    m_applying = false;
    emit reported(text, false);
    return true;
}

bool RepairController::pushTrialEdit(const std::function<Status(Trial&)>& edit, const QString& text, int selectAfter)
{
    Trial after = m_document->trial();
    if (const Status st = edit(after); !st) {
        emit reported(tr("%1: %2").arg(text, QString::fromStdString(st.error().message)), true);
        return false;
    }
    m_applying = true;
    m_document->undoStack()->push(new TrialEditCommand(m_document, std::move(after), text));
    m_applying = false;
    if (selectAfter >= 0 && static_cast<std::size_t>(selectAfter) < m_document->trial().markers.size())
        m_selection->selectMarker(selectAfter);
    emit reported(text, false);
    return true;
}

bool RepairController::currentRange(std::size_t& marker, FrameRange& range) const
{
    const int m = m_selection->currentMarker();
    range = m_plot->selectedRange();
    if (!m_document->hasTrial() || m < 0 || range.empty()) {
        emit const_cast<RepairController*>(this)->reported(tr("Select frames first: Shift+drag over the plots"), true);
        return false;
    }
    marker = static_cast<std::size_t>(m);
    return true;
}

void RepairController::onDeleteFrames()
{
    std::size_t m = 0;
    FrameRange r;
    if (!currentRange(m, r))
        return;
    auto patches = edit::deleteRange(m_document->trial(), m, r);
    pushPatches(std::move(patches), tr("Delete %1 %2").arg(label(m), frames(r)));
}

std::optional<std::size_t> RepairController::choosePartner(
    std::size_t marker, FrameRange range, bool missingOnly, const QString& title, const QString& prompt)
{
    const Trial& t = m_document->trial();
    QStringList candidates;
    for (std::size_t i = 0; i < t.markers.size(); ++i) {
        if (i == marker)
            continue;
        const Trajectory& tr = t.markers[i].traj;
        bool missing = true;
        for (std::int64_t f = range.begin; f < range.end && missing; ++f)
            missing = !tr.valid[static_cast<std::size_t>(f)];
        if (!missingOnly || missing)
            candidates << label(i);
    }
    if (candidates.isEmpty()) {
        emit reported(tr("%1: no marker is missing over frames %2").arg(title, frames(range)), true);
        return std::nullopt;
    }
    QString chosen;
    if (m_interactive) {
        bool ok = false;
        chosen = QInputDialog::getItem(m_window, title, prompt, candidates, 0, false, &ok);
        if (!ok)
            return std::nullopt;
    } else if (m_partnerAnswer) {
        chosen = m_partnerAnswer();
    }
    if (!candidates.contains(chosen))
        return std::nullopt;
    // The trial of before the dialog may be gone (copy on write): look the marker up in today's.
    const int chosenIndex = m_document->trial().findMarkerByName(chosen.toStdString());
    if (chosenIndex < 0)
        return std::nullopt;
    return static_cast<std::size_t>(chosenIndex);
}

void RepairController::onSwapFrames()
{
    std::size_t m = 0;
    FrameRange r;
    if (!currentRange(m, r))
        return;
    const auto b =
        choosePartner(m, r, false, tr("Swap Frames"), tr("Swap %1 over frames %2 with:").arg(label(m), frames(r)));
    if (!b)
        return;
    auto patches = edit::swapRange(m_document->trial(), m, *b, r);
    pushPatches(std::move(patches), tr("Swap %1 and %2 %3").arg(label(m), label(*b), frames(r)));
}

void RepairController::onAssignFrames()
{
    std::size_t m = 0;
    FrameRange r;
    if (!currentRange(m, r))
        return;
    const auto to = choosePartner(m, r, true, tr("Assign Frames"),
        tr("Move the samples of %1 over frames %2 to (markers missing there):").arg(label(m), frames(r)));
    if (!to)
        return;
    auto patches = edit::assignRange(m_document->trial(), m, *to, r);
    pushPatches(std::move(patches), tr("Assign %1 %2 to %3").arg(label(m), frames(r), label(*to)));
}

void RepairController::onSmoothFrames()
{
    std::size_t m = 0;
    FrameRange r;
    if (!currentRange(m, r))
        return;
    // The preview works on a snapshot (the trial may change while the dialog is open, e.g. a deferred
    // fill landing); the edit itself is made from the trial as it is when the user says Smooth.
    const std::shared_ptr<const Trial> shown = m_document->snapshot();
    std::optional<edit::ButterworthOptions> options;
    if (m_interactive) {
        SmoothDialog dialog(shown->frameRate, m_window);
        // The result is previewed red over the measured green as the user changes the filter.
        auto preview = [&] {
            auto p = edit::smoothRange(*shown, m, r, dialog.options());
            dialog.setError(p ? QString() : QString::fromStdString(p.error().message));
            m_plot->setOverlays(p ? overlaysOf(*p, m) : std::vector<TraceOverlay> {});
        };
        connect(&dialog, &SmoothDialog::optionsChanged, this, preview);
        preview();
        const bool ok = dialog.exec() == QDialog::Accepted;
        clearOverlay();
        if (!ok)
            return;
        options = dialog.options();
    } else if (m_smoothAnswer) {
        options = m_smoothAnswer();
    }
    if (!options)
        return;
    auto patches = edit::smoothRange(m_document->trial(), m, r, *options);
    pushPatches(std::move(patches),
        tr("Smooth %1 %2 (Butterworth, %3 Hz, order %4)")
            .arg(label(m), frames(r))
            .arg(options->cutoffHz)
            .arg(options->order));
}

void RepairController::onCropTrial()
{
    const FrameRange r = m_plot->selectedRange();
    if (!m_document->hasTrial() || r.empty()) {
        emit reported(tr("Select frames first: Shift+drag over the plots"), true);
        return;
    }
    const int keep = m_selection->currentMarker();
    pushTrialEdit(
        [r](Trial& t) { return edit::cropTrial(t, r); }, tr("Crop the trial to frames %1").arg(frames(r)), keep);
}

void RepairController::onRenameMarker()
{
    const int m = m_selection->currentMarker();
    if (!m_document->hasTrial() || m < 0)
        return;
    const auto mi = static_cast<std::size_t>(m);
    QString name;
    if (m_interactive) {
        bool ok = false;
        name = QInputDialog::getText(
            m_window, tr("Rename Marker"), tr("New name of %1:").arg(label(mi)), QLineEdit::Normal, label(mi), &ok);
        if (!ok)
            return;
    } else if (m_renameAnswer) {
        name = m_renameAnswer();
    }
    name = name.trimmed();
    if (name.isEmpty() || name == label(mi))
        return;
    const std::string text = name.toStdString();
    pushTrialEdit([mi, text](Trial& t) { return edit::renameMarker(t, mi, text); },
        tr("Rename %1 to %2").arg(label(mi), name), m);
}

void RepairController::onDeleteMarker()
{
    const int m = m_selection->currentMarker();
    if (!m_document->hasTrial() || m < 0)
        return;
    const auto mi = static_cast<std::size_t>(m);
    const auto n = static_cast<int>(m_document->trial().markers.size());
    pushTrialEdit(
        [mi](Trial& t) -> Status {
            auto removed = edit::deleteMarker(t, mi);
            if (!removed)
                return removed.error();
            return Ok {};
        },
        tr("Delete marker %1").arg(label(mi)), std::min(m, n - 2));
}

void RepairController::onContextMenu(const QPoint& globalPos, qint64 frame)
{
    if (!m_document->hasTrial())
        return;
    // A right click outside the selected frames selects the frame under the mouse.
    if (frame >= 0 && !m_plot->selectedRange().contains(frame))
        m_plot->setSelectedRange({ frame, frame + 1 });
    QMenu menu(m_window);
    addToMenu(&menu);
    if (m_interactive)
        menu.exec(globalPos);
}

} // namespace trajfill::ui
