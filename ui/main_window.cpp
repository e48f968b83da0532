// SPDX-License-Identifier: GPL-3.0-or-later
#include "main_window.h"

#include "commands/command_ids.h"
#include "compare/compare_view.h"
#include "dialogs/about_dialog.h"
#include "dialogs/trial_properties_dialog.h"
#include "docks/gap_dock.h"
#include "docks/marker_dock.h"
#include "docks/side_docks.h"
#include "document.h"
#include "document_actions.h"
#include "eval/evaluation_window.h"
#include "fill/fill_controller.h"
#include "io/file_controller.h"
#include "io/recovery_controller.h"
#include "models/gap_table_model.h"
#include "models/marker_list_model.h"
#include "plot/trace_plot_widget.h"
#include "repair/problems_dock.h"
#include "repair/repair_controller.h"
#include "view3d/view3d_dock.h"
#include "welcome_page.h"
#include "widgets/frame_label.h"
#include "widgets/notice_banner.h"

#include <trajfill/fill/batch.h>

#include <QAction>
#include <QCloseEvent>
#include <QDockWidget>
#include <QLabel>
#include <QMenu>
#include <QMessageBox>
#include <QResizeEvent>
#include <QScrollArea>
#include <QSettings>
#include <QStackedWidget>
#include <QStatusBar>
#include <QTableView>
#include <QTimer>
#include <QToolButton>
#include <QUndoStack>
#include <QVBoxLayout>

#include <utility>
#include <vector>

namespace trajfill::ui {

namespace {

QString frames(const Trial& t, FrameRange r)
{
    return QString::fromStdString(describeFrames(t, r, true));
}

QDockWidget* addDock(
    QMainWindow* window, const QString& title, const char* name, QWidget* content, Qt::DockWidgetArea area)
{
    auto* dock = new QDockWidget(title, window);
    dock->setObjectName(QLatin1String(name));
    dock->setWidget(content);
    window->addDockWidget(area, dock);
    return dock;
}

} // namespace

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent)
    , m_document(new Document(this))
    , m_fill(new FillController(m_document, this))
    , m_files(new FileController(m_document, this))
    , m_markerModel(new MarkerListModel(m_document, this))
    , m_gapModel(new GapTableModel(m_document, this))
    , m_actions(new DocumentActions(m_document, m_fill, this))
{
    setObjectName(QStringLiteral("MainWindow"));
    m_stack = new QStackedWidget(this);
    auto* welcome = new WelcomePage(FileController::findSampleTrial(), m_stack);
    auto* tracePage = new QWidget(m_stack);
    auto* traceLayout = new QVBoxLayout(tracePage);
    traceLayout->setContentsMargins(0, 0, 0, 0);
    traceLayout->setSpacing(2);
    m_banner = new NoticeBanner(tracePage);
    traceLayout->addWidget(m_banner);
    m_plot = new TracePlotWidget(m_document, tracePage);
    traceLayout->addWidget(m_plot, 1);
    m_stack->addWidget(welcome);
    m_stack->addWidget(tracePage);
    setCentralWidget(m_stack);

    m_markerDock = new MarkerDock(m_document, m_markerModel, this);
    addDockWidget(Qt::LeftDockWidgetArea, m_markerDock);
    m_gapDock = new GapDock(m_gapModel, this);
    addDockWidget(Qt::LeftDockWidgetArea, m_gapDock);
    resizeDocks({ m_markerDock }, { 390 }, Qt::Horizontal);
    m_fillPanel = new FillPanel(m_document, m_fill, this);
    // The panel scrolls rather than squashing its form when the window is small (1024x700).
    auto* fillScroll = new QScrollArea(this);
    fillScroll->setObjectName(QStringLiteral("fillScroll"));
    fillScroll->setWidgetResizable(true);
    fillScroll->setFrameShape(QFrame::NoFrame);
    fillScroll->setWidget(m_fillPanel);
    fillScroll->setMinimumWidth(240);
    m_fillDock = addDock(this, tr("Fill"), "fillDock", fillScroll, Qt::RightDockWidgetArea);
    m_compare = new CompareView(m_document, m_fill, this);
    m_compareDock = addDock(this, tr("Compare methods"), "compareDock", m_compare, Qt::BottomDockWidgetArea);
    m_compareDock->hide();
    m_selection = new SelectionSync(m_document, m_fill, m_markerDock, m_gapDock, m_gapModel, m_plot, m_compare, this);
    m_view3d = new View3DDock(m_document, m_fill, this);
    addDockWidget(Qt::RightDockWidgetArea, m_view3d);
    splitDockWidget(m_fillDock, m_view3d, Qt::Vertical);

    // Trajectory repair: the Problems dock (below the plots, shown by Check for Problems) and the edits.
    m_repair = new RepairController(m_document, m_selection, m_plot, this);
    addDockWidget(Qt::BottomDockWidgetArea, m_repair->dock());
    m_repair->dock()->hide();
    connect(m_repair->checkProblems, &QAction::triggered, this, [this] {
        if (m_repair->dock()->isVisible())
            return;
        // A list a few rows high under the plots, which keep their height.
        m_repair->dock()->show();
        resizeDocks({ m_repair->dock() }, { 170 }, Qt::Vertical);
    });
    connect(m_repair, &RepairController::reported, this, [this](const QString& m, bool error) { report(m, error); });
    connect(m_repair, &RepairController::fixPreviewChanged, this, [this](bool shown) {
        if (shown)
            m_fill->clearGap(); // Enter applies the fix, not a fill previewed before it
        m_actions->setOtherPreviewShown(shown);
    });

    m_actions->addMenusAndToolBar(this, m_files->recentMenu(),
        { m_markerDock->toggleViewAction(), m_gapDock->toggleViewAction(), m_fillDock->toggleViewAction(),
            m_view3d->toggleViewAction(), m_compareDock->toggleViewAction(), m_repair->dock()->toggleViewAction() });
    if (auto* edit = findChild<QMenu*>(QStringLiteral("editMenu"))) {
        edit->addSeparator();
        m_repair->addToMenu(edit);
    }
    addHelpMenu(this);
    connectActions();

    statusBar()->addPermanentWidget(m_files->warningsButton());
    m_cursorLabel = new FrameLabel(m_document, this);
    statusBar()->addPermanentWidget(m_cursorLabel);

    connect(welcome, &WelcomePage::openRequested, m_files, &FileController::open);
    connect(welcome, &WelcomePage::openSampleRequested, m_files, &FileController::openSample);
    connect(m_files, &FileController::reported, this, [this](const QString& m, bool error) { report(m, error); });
    connect(m_files, &FileController::busy, this, [this](const QString& m) { statusBar()->showMessage(m); });
    connect(m_files, &FileController::readerWarningsChanged, this, &MainWindow::onReaderWarnings);
    connect(m_banner, &NoticeBanner::detailsRequested, m_files, &FileController::showReaderWarnings);
    connect(m_document, &Document::propertiesChanged, m_fillPanel, &FillPanel::updateMaxGapLabel);
    connect(m_files, &FileController::loadFinished, this, &MainWindow::loadFinished);
    connect(m_files, &FileController::saveFinished, this, &MainWindow::saveFinished);
    m_recovery = new RecoveryController(m_document, m_files, this);
    connect(
        m_recovery, &RecoveryController::reported, this, [this](const QString& m, bool error) { report(m, error); });

    connect(m_document, &Document::markersReset, this, &MainWindow::onTrialReset);
    connect(m_document->undoStack(), &QUndoStack::indexChanged, this, &MainWindow::onHistoryIndexChanged);
    connect(m_document, &Document::modifiedChanged, this, &MainWindow::updateTitle);
    connect(m_document, &Document::pathChanged, this, &MainWindow::updateTitle);
    connect(m_selection, &SelectionSync::markerChanged, this, &MainWindow::fitListDocks);
    m_selection->addView3d(m_view3d);
    connect(m_selection, &SelectionSync::reported, this, [this](const QString& m) { report(m); });
    connect(m_fill, &FillController::previewChanged, this, &MainWindow::onPreviewChanged);
    connect(m_fill, &FillController::previewApplied, this, &MainWindow::onPreviewApplied);
    connect(m_fillPanel, &FillPanel::applyRequested, this, &MainWindow::applyPreview);
    connect(m_fillPanel, &FillPanel::fillRequested, this, &MainWindow::fillAll);
    connect(m_compare, &CompareView::overlaysChanged, this, [this] { m_plot->setOverlays(m_compare->overlays()); });
    connect(m_compare, &CompareView::applyRequested, this, [this](const QString& id) {
        const std::size_t marker = m_fill->gapMarker();
        const FrameRange gap = m_fill->gap();
        setMethod(id);
        if (!m_fill->hasGap())
            m_fill->setGap(marker, gap);
        applyPreview();
    });
    connect(m_plot, &TracePlotWidget::hoverFrame, m_cursorLabel, &FrameLabel::showFrame);

    readSettings();
    updateTitle();
    onTrialReset();
}

MainWindow::~MainWindow()
{
    // The document dies with the window; no signal of it (nor of its undo stack, which clear()s
    // itself and says so) may reach half-destroyed views.
    m_document->blockSignals(true);
    m_document->undoStack()->blockSignals(true);
}

void MainWindow::connectActions()
{
    DocumentActions* a = m_actions;
    connect(a->open, &QAction::triggered, m_files, &FileController::open);
    connect(a->openSample, &QAction::triggered, m_files, &FileController::openSample);
    connect(a->save, &QAction::triggered, m_files, &FileController::save);
    connect(a->saveAs, &QAction::triggered, m_files, &FileController::saveAs);
    connect(a->exportText, &QAction::triggered, m_files, &FileController::exportText);
    connect(a->quit, &QAction::triggered, this, &QWidget::close);
    connect(a->apply, &QAction::triggered, this, &MainWindow::applyPreview);
    connect(a->nextGap, &QAction::triggered, this, [this] { nextGap(1); });
    connect(a->previousGap, &QAction::triggered, this, [this] { nextGap(-1); });
    connect(a->fillMarker, &QAction::triggered, this, [this] { fillAll(FillScope::Marker); });
    connect(a->fillSelected, &QAction::triggered, this, [this] { fillAll(FillScope::SelectedMarkers); });
    connect(a->fillTrial, &QAction::triggered, this, [this] { fillAll(FillScope::Trial); });
    connect(a->evaluate, &QAction::triggered, this, &MainWindow::openEvaluation);
    connect(a->fit, &QAction::triggered, this, [this] { m_plot->fitView(); });
    connect(a->zoomGap, &QAction::triggered, this, [this] {
        if (m_fill->hasGap())
            m_plot->zoomToFrames(m_fill->gap());
    });
    connect(a->allGaps, &QAction::triggered, m_gapDock, &GapDock::setShowAllGaps);
    connect(m_gapDock, &GapDock::showAllGapsChanged, a->allGaps, &QAction::setChecked);
    connect(a->compare, &QAction::triggered, this, &MainWindow::showCompare);
    connect(a->readerWarnings, &QAction::triggered, m_files, &FileController::showReaderWarnings);
    connect(a->trialProperties, &QAction::triggered, this, [this] { editTrialProperties(); });
}

void MainWindow::onReaderWarnings(const QStringList& warnings)
{
    m_actions->setHasReaderWarnings(!warnings.isEmpty());
    m_banner->showReaderWarnings(m_document->displayName(), warnings);
}

bool MainWindow::editTrialProperties(const std::optional<TrialProperties>& answer)
{
    QString message;
    const bool changed = TrialPropertiesDialog::edit(m_document, this, answer, &message);
    if (!message.isEmpty())
        report(message, !changed);
    return changed;
}

void MainWindow::setInteractive(bool interactive)
{
    m_interactive = interactive;
    m_files->setInteractive(interactive);
    m_recovery->setInteractive(interactive);
    m_fillPanel->setInteractive(interactive);
    m_repair->setInteractive(interactive);
}

void MainWindow::readSettings()
{
    QSettings s;
    m_files->readSettings(s);
    if (s.contains(QStringLiteral("geometry")))
        restoreGeometry(s.value(QStringLiteral("geometry")).toByteArray());
    else
        resize(1400, 900);
    if (s.contains(QStringLiteral("windowState")))
        restoreState(s.value(QStringLiteral("windowState")).toByteArray());
    else // the fill panel above the 3D view, about half each
        resizeDocks({ m_fillDock, m_view3d }, { 5 * height() / 10, 4 * height() / 10 }, Qt::Vertical);
    m_fillPanel->readSettings(s);
    m_gapDock->setShowAllGaps(s.value(QStringLiteral("view/allGaps"), false).toBool());
}

void MainWindow::writeSettings()
{
    QSettings s;
    m_files->writeSettings(s);
    s.setValue(QStringLiteral("geometry"), saveGeometry());
    s.setValue(QStringLiteral("windowState"), saveState());
    m_fillPanel->writeSettings(s);
    s.setValue(QStringLiteral("view/allGaps"), m_gapDock->showsAllGaps());
}

void MainWindow::updateTitle()
{
    const QString name = m_document->hasTrial() ? m_document->displayName() : tr("no trial");
    setWindowTitle(QStringLiteral("%1[*] - TrajFill").arg(name));
    setWindowModified(m_document->isModified());
}

void MainWindow::report(const QString& message, bool error)
{
    m_lastMessage = message;
    statusBar()->showMessage(message.section(QLatin1Char('\n'), 0, 0), error ? 0 : 8000);
    if (error && m_interactive)
        QMessageBox::warning(this, tr("TrajFill"), message);
}

void MainWindow::fitListDocks()
{
    fitSideDocks(this, m_markerDock, m_gapDock, m_fillDock);
}

void MainWindow::resizeEvent(QResizeEvent* event)
{
    QMainWindow::resizeEvent(event);
    // After the layout has settled: a window that grew gives the left docks their share back,
    // one that shrank takes width from the side docks for the plots.
    if (event->size().width() != event->oldSize().width())
        QTimer::singleShot(0, this, &MainWindow::fitListDocks);
}

void MainWindow::closeEvent(QCloseEvent* event)
{
    if (!maybeSave()) {
        event->ignore();
        return;
    }
    writeSettings();
    event->accept();
}

// ---- selection and fill ------------------------------------------------------------------

void MainWindow::onTrialReset()
{
    const bool has = m_document->hasTrial();
    m_stack->setCurrentIndex(has ? 1 : 0);
    m_fillPanel->clearSummary();
    m_plot->setMessage({});
    m_fillPanel->refreshMethod();
    if (!has)
        return;
    m_markerDock->leaveFilter(); // a new trial starts with the shortcuts working
    markerView()->resizeColumnsToContents();
    m_selection->reset();
    fitListDocks();
    m_plot->fitView();
    m_fillPanel->updateMaxGapLabel();
    updateTitle();
}

void MainWindow::onHistoryIndexChanged(int index)
{
    QUndoStack* stack = m_document->undoStack();
    const int before = std::exchange(m_historyIndex, index);
    if (index >= before || stack->count() == 0) // a push, a redo, or the history cleared
        return;
    // What the undone steps said is no longer true: "Filled ...", a batch's summary and refusals.
    for (int i = index; i < before && i < stack->count(); ++i)
        if (stack->command(i)->id() == static_cast<int>(CommandId::BatchFill)) {
            m_fillPanel->clearSummary();
            m_document->clearRefusals();
        }
    report(tr("Undone: %1").arg(stack->text(index)));
}

void MainWindow::onPreviewChanged()
{
    const FillOutcome* p = m_fill->preview();
    m_plot->setPreview(p);
    m_fillPanel->updatePreview();
    if (!p && !m_fill->isComputing() && m_fill->hasGap() && !m_fill->refusal().isEmpty())
        m_plot->setMessage(tr("%1 refused: %2").arg(m_fillPanel->methodText(), m_fill->refusal()), m_fill->gap());
    else
        m_plot->setMessage({});
    if (!m_fill->hasGap())
        m_plot->clearSelectedGap();
}

bool MainWindow::applyPreview()
{
    if (m_repair->hasFixPreview())
        return m_repair->applyFix();
    if (!m_fill->preview())
        return false;
    const std::size_t marker = m_fill->gapMarker();
    const FrameRange gap = m_fill->gap();
    if (!m_fillPanel->confirmApply(marker, gap))
        return false;
    if (!m_fill->applyPreview())
        return false;
    // Applied at once: onPreviewApplied has reported it. Deferred (auto still measuring): say so.
    if (m_fill->isApplyPending())
        report(tr("Filling %1 %2 with auto's answer as soon as it is measured...")
                   .arg(QString::fromStdString(m_document->trial().markers[marker].label),
                       frames(m_document->trial(), gap)));
    return true;
}

void MainWindow::onPreviewApplied(std::size_t marker, FrameRange gap)
{
    report(
        tr("Filled %1 %2.")
            .arg(QString::fromStdString(m_document->trial().markers[marker].label), frames(m_document->trial(), gap)));
    m_selection->keepSelected(marker, gap);
}

void MainWindow::fillAll(FillScope scope)
{
    if (!m_document->hasTrial())
        return;
    std::vector<std::size_t> markers; // empty: the whole trial
    if (scope == FillScope::Marker) {
        if (currentMarker() < 0)
            return;
        markers = { static_cast<std::size_t>(currentMarker()) };
    } else if (scope == FillScope::SelectedMarkers) {
        markers = m_markerDock->selectedMarkers();
        if (markers.empty())
            return;
    }
    QString message;
    const bool ok = m_fillPanel->fillBatch(markers, &message);
    report(message, !ok);
}

EvaluationWindow* MainWindow::openEvaluation()
{
    if (!m_document->hasTrial())
        return nullptr;
    auto* w = new EvaluationWindow(m_document, this);
    w->setAttribute(Qt::WA_DeleteOnClose);
    connect(m_document, &Document::markersReset, w, &QWidget::close);
    connect(m_document, &Document::propertiesChanged, w, &QWidget::close);
    w->show();
    return w;
}

void MainWindow::showCompare(bool on)
{
    m_compareDock->setVisible(on);
    m_compare->setActive(on);
    m_actions->compare->setChecked(on);
    if (!on)
        m_plot->setOverlays({});
}

} // namespace trajfill::ui
