// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "docks/gap_dock.h"
#include "docks/marker_dock.h"
#include "document_actions.h"
#include "fill/fill_panel.h"
#include "io/file_controller.h"
#include "selection/selection_sync.h"

#include <trajfill/model/frame_range.h>
#include <trajfill/model/trial_properties.h>

#include <QMainWindow>
#include <QStringList>

#include <functional>
#include <optional>

class QAction;
class QDialog;
class QDockWidget;
class QLabel;
class QStackedWidget;
class QTableView;

namespace trajfill::ui {

class CompareView;
class Document;
class EvaluationWindow;
class FillController;
class GapTableModel;
class FrameLabel;
class MarkerListModel;
class NoticeBanner;
class RecoveryController;
class RepairController;
class TracePlotWidget;
class View3DDock;

/// The editor window: wires the marker and gap docks, the trace plots, the fill panel, the
/// compare view, the actions and the file controller together, and keeps the marker, the gap
/// and the plots in step. Holds no algorithm: files go through FileController, fills through
/// FillController.
class MainWindow : public QMainWindow
{
    Q_OBJECT
public:
    explicit MainWindow(QWidget* parent = nullptr);
    ~MainWindow() override;

    /// Off: no modal dialogs (tests, screenshots); errors go to the status bar and lastMessage().
    void setInteractive(bool interactive);
    /// Answer for "save changes?" when not interactive (default Discard).
    void setUnsavedAnswer(std::function<int()> answer) { m_files->setUnsavedAnswer(std::move(answer)); }
    /// Answer for "apply a fill longer than Max gap or touching an end?" when not interactive
    /// (default: apply). Called once per such Apply unless "Don't ask again" was chosen.
    void setRiskyApplyAnswer(std::function<bool()> answer) { m_fillPanel->setRiskyApplyAnswer(std::move(answer)); }

    /// Start loading a file off the GUI thread; emits loadFinished(). False if refused now
    /// (unsaved changes kept by the user, or a load already running).
    bool openFile(const QString& path) { return m_files->openFile(path); }
    /// Write the document; after writing, read the file back and compare. C3D saves mark the
    /// document clean. Returns false when the write failed (the document is unchanged).
    bool saveTo(const QString& path, const QString& formatId = QStringLiteral("c3d"), bool exportOnly = false)
    {
        return m_files->saveTo(path, formatId, exportOnly);
    }
    /// Ask Save / Discard / Cancel if there are unsaved changes. True = go on.
    bool maybeSave() { return m_files->maybeSave(); }

    /// Select a gap (0-based frames) in the table and the plots: previews it at once.
    void selectGap(std::size_t marker, FrameRange range) { m_selection->selectGap(marker, range); }
    bool selectFirstGap() { return m_selection->selectFirstGap(); }
    /// The next (direction > 0) or previous gap of the trial, by marker then frame.
    void nextGap(int direction) { m_selection->nextGap(direction); }
    bool applyPreview();
    void fillAll(FillScope scope);
    void setMethod(const QString& id) { m_fillPanel->setMethod(id); }
    void setMaxGap(int frames) { m_fillPanel->setMaxGap(frames); }
    void showCompare(bool on);
    /// Trial > Properties: ask for the frame rate, units and first frame (or take `answer`
    /// without a dialog) and apply them as one undo step. False when nothing changed.
    bool editTrialProperties(const std::optional<TrialProperties>& answer = std::nullopt);
    NoticeBanner* banner() const { return m_banner; }
    /// Open the evaluation mode on the current trial (a non-modal window; nullptr without a trial).
    EvaluationWindow* openEvaluation();

    static QString findSampleTrial() { return FileController::findSampleTrial(); }

    Document* document() const { return m_document; }
    FillController* fillController() const { return m_fill; }
    FileController* files() const { return m_files; }
    RecoveryController* recovery() const { return m_recovery; }
    RepairController* repair() const { return m_repair; }
    DocumentActions* actions() const { return m_actions; }
    FillPanel* fillPanel() const { return m_fillPanel; }
    MarkerDock* markerDock() const { return m_markerDock; }
    GapDock* gapDock() const { return m_gapDock; }
    TracePlotWidget* tracePlot() const { return m_plot; }
    View3DDock* view3d() const { return m_view3d; }
    MarkerListModel* markerModel() const { return m_markerModel; }
    GapTableModel* gapModel() const { return m_gapModel; }
    QTableView* markerView() const { return m_markerDock->view(); }
    QTableView* gapView() const { return m_gapDock->view(); }
    CompareView* compareView() const { return m_compare; }
    QString lastMessage() const { return m_lastMessage; }
    QString previewText() const { return m_fillPanel->previewText(); }
    QString batchSummary() const { return m_fillPanel->summary(); }
    int currentMarker() const { return m_selection->currentMarker(); }
    SelectionSync* selection() const { return m_selection; }
    /// The action of this object name (actionOpen, actionApply, ...), or nullptr.
    QAction* action(const QString& name) const { return m_actions->find(name); }
    /// Every warning the reader gave for the open file (empty for documents set directly).
    QStringList readerWarnings() const { return m_files->readerWarnings(); }
    /// List all reader warnings in a non-modal dialog (nullptr when there are none).
    QDialog* showReaderWarnings() { return m_files->showReaderWarnings(); }

signals:
    void loadFinished(bool ok, const QString& message);
    void saveFinished(bool ok, bool verified, const QString& message);

protected:
    void closeEvent(QCloseEvent* event) override;
    void resizeEvent(QResizeEvent* event) override;

private:
    void connectActions();
    void readSettings();
    void writeSettings();
    void updateTitle();
    void report(const QString& message, bool error = false);
    void fitListDocks();

    void onTrialReset();
    /// The open file's reader warnings: the Reader Warnings action and the banner above the plots.
    void onReaderWarnings(const QStringList& warnings);
    /// After an undo: clear what the undone step put on screen (status, batch summary, refusals).
    void onHistoryIndexChanged(int index);
    void onPreviewChanged();
    /// A fill was applied (at once, or when auto's deferred answer arrived): say so, keep it selected.
    void onPreviewApplied(std::size_t marker, trajfill::FrameRange gap);

    Document* m_document;
    FillController* m_fill;
    FileController* m_files;
    RecoveryController* m_recovery;
    RepairController* m_repair = nullptr;
    MarkerListModel* m_markerModel;
    GapTableModel* m_gapModel;
    DocumentActions* m_actions;
    SelectionSync* m_selection = nullptr;

    QStackedWidget* m_stack = nullptr;
    TracePlotWidget* m_plot = nullptr;
    CompareView* m_compare = nullptr;
    QDockWidget* m_compareDock = nullptr;
    QDockWidget* m_fillDock = nullptr;
    View3DDock* m_view3d = nullptr;
    MarkerDock* m_markerDock = nullptr;
    GapDock* m_gapDock = nullptr;
    FillPanel* m_fillPanel = nullptr;
    FrameLabel* m_cursorLabel = nullptr;
    NoticeBanner* m_banner = nullptr;

    QString m_lastMessage;
    bool m_interactive = true;
    int m_historyIndex = 0;
};

} // namespace trajfill::ui
