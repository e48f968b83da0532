// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/check/problems.h>
#include <trajfill/edit/edits.h>
#include <trajfill/model/patch.h>

#include <QObject>
#include <QString>

#include <functional>
#include <memory>
#include <optional>
#include <vector>

class QAction;
class QMenu;
class QPoint;
class QUndoCommand;
class QWidget;
template <typename T>
class QFutureWatcher;

namespace trajfill::ui {

class Document;
class ProblemsDock;
class ProblemsModel;
class SelectionSync;
class TracePlotWidget;

/// Trajectory repair in the editor: the problems check (off the GUI thread) behind the Problems
/// dock, its Fix previews, and the edits of the Edit menu and the plots' context menu: delete the
/// selected frames of the current marker, swap them with another marker, move them to a marker
/// missing there (split and assign a fragment, an unlabelled *n included), smooth them (previewed
/// red over the measured green before it is applied), rename or delete the marker, crop the trial.
/// Every edit is one undo step (sample edits as patches, structural ones as a trial exchange).
class RepairController : public QObject
{
    Q_OBJECT
public:
    RepairController(Document* document, SelectionSync* selection, TracePlotWidget* plot, QWidget* window);
    ~RepairController() override;

    ProblemsModel* problemsModel() const { return m_model; }
    ProblemsDock* dock() const { return m_dock; }

    QAction* const checkProblems;
    QAction* const deleteFrames;
    QAction* const swapFrames;
    QAction* const assignFrames; ///< split: the selected frames move to a marker missing there
    QAction* const smoothFrames;
    QAction* const cropTrial;
    QAction* const renameMarker;
    QAction* const deleteMarker;
    QAction* const cancelFixAction; ///< Esc while a fix is previewed
    QList<QAction*> actions() const;
    /// The Edit menu's repair part and the plots' context menu.
    void addToMenu(QMenu* menu) const;

    /// Off: no dialogs; the answers below are used instead (none set: the edit is not made).
    void setInteractive(bool interactive) { m_interactive = interactive; }
    /// The marker chosen for Swap and Assign (its label).
    void setPartnerAnswer(std::function<QString()> answer) { m_partnerAnswer = std::move(answer); }
    void setRenameAnswer(std::function<QString()> answer) { m_renameAnswer = std::move(answer); }
    void setSmoothAnswer(std::function<std::optional<edit::ButterworthOptions>()> answer)
    {
        m_smoothAnswer = std::move(answer);
    }

    /// Run the check now (on a worker thread); problemsChecked() when done.
    void runCheck();
    /// True from runCheck() until the problems found are in the model (not only while the
    /// worker runs: its results are taken on the GUI thread afterwards).
    bool isChecking() const { return m_checking; }
    /// Preview the fix of a problem (Apply / Cancel in the dock); false when it has no fix or
    /// the fix cannot be made (the reason is reported).
    bool previewFix(const Problem& problem);
    bool hasFixPreview() const { return m_pending.has_value(); }
    bool applyFix();
    void cancelFix();

signals:
    void reported(const QString& message, bool error);
    /// A fix preview began (true) or ended: the window's Apply (Enter) applies it meanwhile.
    void fixPreviewChanged(bool shown);
    void problemsChecked(int count);

private:
    struct Pending
    {
        std::vector<TrajectoryPatch> patches;
        QString text;
        std::size_t marker = 0;
        FrameRange frames;
        bool fillAfter = false; ///< delete-and-fill: select the new gap after applying, so it previews a fill
    };

    void updateActions();
    void showProblem(const Problem& problem);
    void showPendingOverlay();
    void clearOverlay();
    void endFixPreview();
    /// Push patches as one undo step named `text`; false (reported) when there are none.
    bool pushPatches(std::vector<TrajectoryPatch> patches, const QString& text);
    /// The result of a core edit: its error is reported, its patches pushed.
    bool pushPatches(Result<std::vector<TrajectoryPatch>> patches, const QString& text);
    /// Apply a structural edit to a copy of the trial and push it as one undo step.
    bool pushTrialEdit(const std::function<Status(Trial&)>& edit, const QString& text, int selectAfter);
    void onDeleteFrames();
    /// The other marker of a swap or an assign, asked for (or the test's answer); with missingOnly,
    /// only markers missing over all of `range` are offered.
    std::optional<std::size_t> choosePartner(
        std::size_t marker, FrameRange range, bool missingOnly, const QString& title, const QString& prompt);
    void onSwapFrames();
    void onAssignFrames();
    void onSmoothFrames();
    void onCropTrial();
    void onRenameMarker();
    void onDeleteMarker();
    void onContextMenu(const QPoint& globalPos, qint64 frame);
    /// The current marker and the plots' selected frames; false (reported) without them.
    bool currentRange(std::size_t& marker, FrameRange& range) const;
    QString frames(FrameRange range) const;
    QString label(std::size_t marker) const;

    Document* m_document;
    SelectionSync* m_selection;
    TracePlotWidget* m_plot;
    QWidget* m_window;
    ProblemsModel* m_model;
    ProblemsDock* m_dock;
    std::unique_ptr<QFutureWatcher<std::vector<Problem>>> m_watcher;
    bool m_checking = false;
    bool m_checkAgain = false;
    bool m_outOfDate = false;
    bool m_applying = false;
    std::optional<Pending> m_pending;
    bool m_interactive = true;
    std::function<QString()> m_partnerAnswer;
    std::function<QString()> m_renameAnswer;
    std::function<std::optional<edit::ButterworthOptions>()> m_smoothAnswer;
};

} // namespace trajfill::ui
