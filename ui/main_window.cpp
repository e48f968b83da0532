// SPDX-License-Identifier: GPL-3.0-or-later
#include "main_window.h"

#include "compare/compare_view.h"
#include "document.h"
#include "eval/evaluation_window.h"
#include "fill/fill_controller.h"
#include "fill/param_form.h"
#include "io/export_dialog.h"
#include "io/file_dialogs.h"
#include "io/load_job.h"
#include "models/gap_table_model.h"
#include "models/marker_list_model.h"
#include "plot/trace_plot_widget.h"

#include <trajfill/fill/batch.h>
#include <trajfill/gaps/gaps.h>
#include <trajfill/io/formats.h>
#include <trajfill/model/compare.h>

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCheckBox>
#include <QCloseEvent>
#include <QComboBox>
#include <QCoreApplication>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QPlainTextEdit>
#include <QProgressDialog>
#include <QPushButton>
#include <QScrollBar>
#include <QSettings>
#include <QSortFilterProxyModel>
#include <QSpinBox>
#include <QStackedWidget>
#include <QStatusBar>
#include <QStyle>
#include <QTableView>
#include <QToolBar>
#include <QToolButton>
#include <QUndoStack>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

namespace trajfill::ui {

namespace {

constexpr int kMaxRecent = 8;

QString frames(const Trial& t, FrameRange r)
{
    return QString::fromStdString(describeFrames(t, r, true));
}

/// How closely a file read back must match, given how the format stores coordinates.
CompareOptions verifyOptions(const Trial& t, const QString& formatId, const WriteOptions& w)
{
    CompareOptions o;
    if (formatId == QLatin1String("c3d")) {
        const bool floats = !t.c3d || t.c3d->floatStorage;
        if (floats) {
            o.relTolerance = 1.2e-7; // one float rounding of a double
            o.absTolerance = 1e-9;
        } else {
            o.absTolerance = std::fabs(t.c3d->pointScale) * 0.5 + 1e-9;
            o.relTolerance = 1e-7;
        }
        o.compareParameters = t.c3d.has_value();
    } else {
        o.relTolerance = std::pow(10.0, 1 - w.precision);
        o.absTolerance = 1e-9;
        o.compareAnalog = false;
        o.compareEvents = false;
        o.compareParameters = false;
        o.compareFills = false;
        o.compareResiduals = false;
    }
    return o;
}

/// The marker list's context menu: use the clicked (or the selected) points as donors, never,
/// or by their role (Document::setDonorUse; the preview recomputes). Actions are named
/// actionDonorAlways, actionDonorNever and actionDonorByRole.
void addDonorContextMenu(QTableView* view, QSortFilterProxyModel* proxy, Document* document)
{
    view->setContextMenuPolicy(Qt::CustomContextMenu);
    QObject::connect(view, &QWidget::customContextMenuRequested, view, [view, proxy, document](const QPoint& pos) {
        const QModelIndex at = view->indexAt(pos);
        if (!at.isValid() || !document->hasTrial())
            return;
        std::vector<std::size_t> markers;
        if (view->selectionModel()->isRowSelected(at.row(), at.parent())) {
            for (const QModelIndex& pi : view->selectionModel()->selectedRows())
                markers.push_back(static_cast<std::size_t>(proxy->mapToSource(pi).row()));
        } else {
            markers.push_back(static_cast<std::size_t>(proxy->mapToSource(at).row()));
        }
        const Trial& t = document->trial();
        const DonorUse current = t.markers[markers.front()].donorUse;
        const bool same = std::all_of(
            markers.begin(), markers.end(), [&](std::size_t m) { return t.markers[m].donorUse == current; });
        QMenu menu(view);
        auto* group = new QActionGroup(&menu);
        auto add = [&](const QString& text, const char* name, DonorUse use) {
            QAction* a = menu.addAction(text);
            a->setObjectName(QLatin1String(name));
            a->setCheckable(true);
            a->setChecked(same && use == current);
            group->addAction(a);
            QObject::connect(a, &QAction::triggered, document, [document, markers, use] {
                for (std::size_t m : markers)
                    document->setDonorUse(m, use);
            });
        };
        add(QObject::tr("Use as donor"), "actionDonorAlways", DonorUse::Always);
        add(QObject::tr("Never use as donor"), "actionDonorNever", DonorUse::Never);
        add(QObject::tr("Donor by role"), "actionDonorByRole", DonorUse::ByRole);
        menu.exec(view->viewport()->mapToGlobal(pos));
    });
}

} // namespace

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent)
    , m_document(new Document(this))
    , m_fill(new FillController(m_document, this))
    , m_load(new LoadJob(this))
    , m_markerModel(new MarkerListModel(m_document, this))
    , m_gapModel(new GapTableModel(m_document, this))
    , m_markerProxy(new QSortFilterProxyModel(this))
    , m_gapProxy(new QSortFilterProxyModel(this))
{
    setObjectName(QStringLiteral("MainWindow"));
    setAcceptDrops(true);
    m_markerProxy->setSourceModel(m_markerModel);
    m_markerProxy->setSortRole(MarkerListModel::SortRole);
    m_markerProxy->setFilterKeyColumn(MarkerListModel::Label);
    m_markerProxy->setFilterCaseSensitivity(Qt::CaseInsensitive);
    m_gapProxy->setSourceModel(m_gapModel);
    m_gapProxy->setSortRole(GapTableModel::SortRole);

    m_stack = new QStackedWidget(this);
    auto* welcome = new QWidget(m_stack);
    {
        auto* l = new QVBoxLayout(welcome);
        l->addStretch();
        auto* title = new QLabel(tr("<h2>TrajFill</h2><p>Open a C3D, TRC, Mokka text or CSV trial to find and fill "
                                    "the gaps in its marker trajectories.</p>"),
            welcome);
        title->setAlignment(Qt::AlignCenter);
        l->addWidget(title);
        auto* row = new QHBoxLayout;
        row->addStretch();
        auto* openButton = new QPushButton(tr("Open a file..."), welcome);
        auto* sampleButton = new QPushButton(tr("Open the sample trial"), welcome);
        sampleButton->setObjectName(QStringLiteral("openSample"));
        row->addWidget(openButton);
        row->addWidget(sampleButton);
        row->addStretch();
        l->addLayout(row);
        m_sampleLabel = new QLabel(welcome);
        m_sampleLabel->setAlignment(Qt::AlignCenter);
        l->addWidget(m_sampleLabel);
        l->addStretch();
        const QString sample = findSampleTrial();
        sampleButton->setEnabled(!sample.isEmpty());
        m_sampleLabel->setText(sample.isEmpty() ? tr("(no sample trial found next to the program)")
                                                : tr("Sample: %1").arg(QDir::toNativeSeparators(sample)));
        connect(openButton, &QPushButton::clicked, this, &MainWindow::open);
        connect(sampleButton, &QPushButton::clicked, this, [this] {
            const QString s = findSampleTrial();
            if (!s.isEmpty())
                openFile(s);
        });
    }
    m_plot = new TracePlotWidget(m_document, m_stack);
    m_stack->addWidget(welcome);
    m_stack->addWidget(m_plot);
    setCentralWidget(m_stack);

    buildDocks();
    buildActions();

    m_warningsButton = new QToolButton(this);
    m_warningsButton->setObjectName(QStringLiteral("readerWarningsButton"));
    m_warningsButton->setAutoRaise(true);
    m_warningsButton->setToolButtonStyle(Qt::ToolButtonTextOnly);
    m_warningsButton->setVisible(false);
    connect(m_warningsButton, &QToolButton::clicked, this, &MainWindow::showReaderWarnings);
    statusBar()->addPermanentWidget(m_warningsButton);
    m_cursorLabel = new QLabel(this);
    m_cursorLabel->setMinimumWidth(260);
    statusBar()->addPermanentWidget(m_cursorLabel);

    connect(m_document, &Document::markersReset, this, &MainWindow::onTrialReset);
    connect(m_document, &Document::modifiedChanged, this, &MainWindow::updateTitle);
    connect(m_document, &Document::pathChanged, this, &MainWindow::updateTitle);
    connect(m_fill, &FillController::previewChanged, this, &MainWindow::onPreviewChanged);
    connect(m_load, &LoadJob::finished, this, &MainWindow::onLoadFinished);
    connect(m_load, &LoadJob::progress, this, [this](int permille) {
        if (m_progress)
            m_progress->setValue(permille);
    });
    connect(m_plot, &TracePlotWidget::gapClicked, this, [this](int marker, qint64 b, qint64 e) {
        selectGap(static_cast<std::size_t>(marker), FrameRange { b, e });
    });
    connect(m_plot, &TracePlotWidget::hoverFrame, this, [this](qint64 f) {
        const Trial& t = m_document->trial();
        if (!m_document->hasTrial() || f < 0 || f >= static_cast<qint64>(t.frameCount())) {
            m_cursorLabel->clear();
            return;
        }
        m_cursorLabel->setText(tr("frame %1  |  %2 s").arg(t.toFileFrame(f)).arg(t.timeOf(f), 0, 'f', 3));
    });
    connect(m_gapModel, &GapTableModel::rebuilt, this, [this] {
        // Rows move when the table is rebuilt: keep the selected gap selected.
        if (!m_fill->hasGap())
            return;
        const int row = m_gapModel->findRow(m_fill->gapMarker(), m_fill->gap());
        if (row < 0)
            return;
        m_selecting = true;
        const QModelIndex pi = m_gapProxy->mapFromSource(m_gapModel->index(row, 0));
        m_gapView->selectionModel()->setCurrentIndex(
            pi, QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
        m_selecting = false;
    });

    readSettings();
    updateTitle();
    onTrialReset();
}

MainWindow::~MainWindow()
{
    // The document dies with the window; no signal of it may reach half-destroyed views.
    m_document->blockSignals(true);
}

QAction* MainWindow::action(const QString& name) const
{
    return findChild<QAction*>(name);
}

void MainWindow::buildDocks()
{
    // Markers
    auto* markerPanel = new QWidget(this);
    {
        auto* l = new QVBoxLayout(markerPanel);
        l->setContentsMargins(4, 4, 4, 4);
        m_filter = new QLineEdit(markerPanel);
        m_filter->setPlaceholderText(tr("Filter markers"));
        m_filter->setClearButtonEnabled(true);
        l->addWidget(m_filter);
        m_markerView = new QTableView(markerPanel);
        m_markerView->setModel(m_markerProxy);
        m_markerView->setSortingEnabled(true);
        m_markerView->sortByColumn(-1, Qt::AscendingOrder);
        m_markerView->setSelectionBehavior(QAbstractItemView::SelectRows);
        m_markerView->setSelectionMode(QAbstractItemView::ExtendedSelection);
        m_markerView->verticalHeader()->hide();
        m_markerView->verticalHeader()->setDefaultSectionSize(m_markerView->fontMetrics().height() + 6);
        m_markerView->horizontalHeader()->setStretchLastSection(true);
        m_markerView->setAlternatingRowColors(true);
        m_markerView->setEditTriggers(QAbstractItemView::NoEditTriggers);
        l->addWidget(m_markerView);
        addDonorContextMenu(m_markerView, m_markerProxy, m_document);
        connect(m_filter, &QLineEdit::textChanged, m_markerProxy,
            qOverload<const QString&>(&QSortFilterProxyModel::setFilterFixedString));
        connect(m_markerView->selectionModel(), &QItemSelectionModel::currentRowChanged, this,
            &MainWindow::onMarkerSelected);
    }
    auto* markerDock = new QDockWidget(tr("Markers"), this);
    markerDock->setObjectName(QStringLiteral("markersDock"));
    markerDock->setWidget(markerPanel);
    addDockWidget(Qt::LeftDockWidgetArea, markerDock);

    // Gaps
    auto* gapPanel = new QWidget(this);
    {
        auto* l = new QVBoxLayout(gapPanel);
        l->setContentsMargins(4, 4, 4, 4);
        m_allGaps = new QCheckBox(tr("Gaps of all markers"), gapPanel);
        l->addWidget(m_allGaps);
        m_gapView = new QTableView(gapPanel);
        m_gapView->setModel(m_gapProxy);
        m_gapView->setSortingEnabled(true);
        m_gapView->sortByColumn(-1, Qt::AscendingOrder);
        m_gapView->setSelectionBehavior(QAbstractItemView::SelectRows);
        m_gapView->setSelectionMode(QAbstractItemView::ExtendedSelection);
        m_gapView->verticalHeader()->hide();
        m_gapView->verticalHeader()->setDefaultSectionSize(m_gapView->fontMetrics().height() + 6);
        m_gapView->horizontalHeader()->setStretchLastSection(true);
        m_gapView->setEditTriggers(QAbstractItemView::NoEditTriggers);
        l->addWidget(m_gapView);
        connect(m_gapView->selectionModel(), &QItemSelectionModel::currentRowChanged, this, &MainWindow::onGapSelected);
        connect(m_gapView, &QTableView::doubleClicked, this, &MainWindow::onGapActivated);
        connect(m_allGaps, &QCheckBox::toggled, this,
            [this](bool all) { m_gapModel->setMarker(all ? -1 : std::max(0, m_currentMarker)); });
    }
    auto* gapDock = new QDockWidget(tr("Gaps"), this);
    gapDock->setObjectName(QStringLiteral("gapsDock"));
    gapDock->setWidget(gapPanel);
    addDockWidget(Qt::LeftDockWidgetArea, gapDock);
    resizeDocks({ markerDock }, { 390 }, Qt::Horizontal);

    // Fill
    auto* fillPanel = new QWidget(this);
    buildFillPanel(fillPanel);
    auto* fillDock = new QDockWidget(tr("Fill"), this);
    fillDock->setObjectName(QStringLiteral("fillDock"));
    fillDock->setWidget(fillPanel);
    addDockWidget(Qt::RightDockWidgetArea, fillDock);

    // Compare
    m_compare = new CompareView(m_document, m_fill, this);
    auto* compareDock = new QDockWidget(tr("Compare methods"), this);
    compareDock->setObjectName(QStringLiteral("compareDock"));
    compareDock->setWidget(m_compare);
    addDockWidget(Qt::BottomDockWidgetArea, compareDock);
    compareDock->hide();
    connect(m_compare, &CompareView::overlaysChanged, this, [this] { m_plot->setOverlays(m_compare->overlays()); });
    connect(m_compare, &CompareView::applyRequested, this, [this](const QString& id) {
        const std::size_t marker = m_fill->gapMarker();
        const FrameRange gap = m_fill->gap();
        setMethod(id);
        if (!m_fill->hasGap())
            m_fill->setGap(marker, gap);
        applyPreview();
    });
}

void MainWindow::buildFillPanel(QWidget* panel)
{
    auto* l = new QVBoxLayout(panel);
    l->setContentsMargins(6, 6, 6, 6);
    auto* form = new QFormLayout;
    m_method = new QComboBox(panel);
    for (const auto& m : builtinFillMethods().methods())
        m_method->addItem(QString::fromStdString(m->displayName()), QString::fromStdString(m->id()));
    form->addRow(tr("Method"), m_method);
    l->addLayout(form);
    m_methodHelp = new QLabel(panel);
    m_methodHelp->setWordWrap(true);
    m_methodHelp->setStyleSheet(QStringLiteral("color: #444;"));
    l->addWidget(m_methodHelp);
    m_paramForm = new ParamForm(panel);
    l->addWidget(m_paramForm);

    m_previewLabel = new QLabel(panel);
    m_previewLabel->setObjectName(QStringLiteral("previewLabel"));
    m_previewLabel->setWordWrap(true);
    m_previewLabel->setFrameShape(QFrame::StyledPanel);
    m_previewLabel->setMinimumHeight(48);
    m_previewLabel->setTextInteractionFlags(Qt::TextSelectableByMouse);
    l->addWidget(m_previewLabel);
    m_applyButton = new QPushButton(tr("Apply preview (Space)"), panel);
    l->addWidget(m_applyButton);

    auto* batch = new QFormLayout;
    auto* maxRow = new QHBoxLayout;
    m_maxGap = new QSpinBox(panel);
    m_maxGap->setRange(0, 10000000);
    m_maxGap->setSpecialValueText(tr("no limit"));
    m_maxGap->setSuffix(tr(" frames"));
    m_maxGap->setValue(25);
    m_maxGapMs = new QLabel(panel);
    maxRow->addWidget(m_maxGap, 1);
    maxRow->addWidget(m_maxGapMs);
    batch->addRow(tr("Max gap"), maxRow);
    l->addSpacing(8);
    l->addLayout(batch);
    auto* fillMarker = new QPushButton(tr("Fill all gaps of this marker"), panel);
    auto* fillSelected = new QPushButton(tr("Fill gaps of selected markers"), panel);
    auto* fillTrial = new QPushButton(tr("Fill all gaps of the trial"), panel);
    l->addWidget(fillMarker);
    l->addWidget(fillSelected);
    l->addWidget(fillTrial);
    m_summary = new QPlainTextEdit(panel);
    m_summary->setReadOnly(true);
    m_summary->setPlaceholderText(tr("What a batch fill filled and refused appears here."));
    m_summary->setMaximumHeight(160);
    l->addWidget(m_summary);
    l->addStretch();

    connect(m_method, &QComboBox::currentIndexChanged, this, &MainWindow::onMethodChanged);
    connect(m_paramForm, &ParamForm::changed, this, [this] { m_fill->setParams(m_paramForm->values()); });
    connect(m_applyButton, &QPushButton::clicked, this, &MainWindow::applyPreview);
    connect(m_fill, &FillController::previewApplied, this, &MainWindow::onPreviewApplied);
    connect(m_maxGap, &QSpinBox::valueChanged, this, &MainWindow::updateMaxGapLabel);
    connect(fillMarker, &QPushButton::clicked, this, [this] { fillAll(0); });
    connect(fillSelected, &QPushButton::clicked, this, [this] { fillAll(1); });
    connect(fillTrial, &QPushButton::clicked, this, [this] { fillAll(2); });
    onMethodChanged();
}

void MainWindow::buildActions()
{
    auto make = [this](const QString& name, const QString& text, const QList<QKeySequence>& keys, auto slot) {
        auto* a = new QAction(text, this);
        a->setObjectName(name);
        a->setShortcuts(keys);
        connect(a, &QAction::triggered, this, slot);
        addAction(a);
        return a;
    };
    QMenu* file = menuBar()->addMenu(tr("&File"));
    file->addAction(make(QStringLiteral("actionOpen"), tr("&Open..."), { QKeySequence::Open }, [this] { open(); }));
    m_recentMenu = file->addMenu(tr("Open &Recent"));
    file->addAction(make(QStringLiteral("actionOpenSample"), tr("Open &Sample Trial"), {}, [this] {
        const QString s = findSampleTrial();
        if (s.isEmpty())
            report(tr("No sample trial was found next to the program."), true);
        else
            openFile(s);
    }));
    file->addSeparator();
    file->addAction(make(QStringLiteral("actionSave"), tr("&Save"), { QKeySequence::Save }, [this] { save(); }));
    file->addAction(make(QStringLiteral("actionSaveAs"), tr("Save &As..."),
        { QKeySequence(QStringLiteral("Ctrl+Shift+S")) }, [this] { saveAs(); }));
    file->addAction(make(QStringLiteral("actionExport"), tr("&Export Filled Text File..."),
        { QKeySequence(QStringLiteral("Ctrl+E")) }, [this] { exportText(); }));
    file->addSeparator();
    file->addAction(make(QStringLiteral("actionQuit"), tr("&Quit"), { QKeySequence::Quit }, [this] { close(); }));

    QMenu* edit = menuBar()->addMenu(tr("&Edit"));
    QAction* undo = m_document->undoStack()->createUndoAction(this, tr("&Undo"));
    undo->setShortcuts({ QKeySequence::Undo });
    undo->setObjectName(QStringLiteral("actionUndo"));
    QAction* redo = m_document->undoStack()->createRedoAction(this, tr("&Redo"));
    redo->setShortcuts({ QKeySequence(QStringLiteral("Ctrl+Shift+Z")), QKeySequence(QStringLiteral("Ctrl+Y")) });
    redo->setObjectName(QStringLiteral("actionRedo"));
    edit->addAction(undo);
    edit->addAction(redo);

    QMenu* fill = menuBar()->addMenu(tr("F&ill"));
    fill->addAction(make(QStringLiteral("actionApply"), tr("&Apply Preview"),
        { QKeySequence(Qt::Key_Space), QKeySequence(Qt::Key_Return), QKeySequence(Qt::Key_Enter) },
        [this] { applyPreview(); }));
    fill->addAction(
        make(QStringLiteral("actionNextGap"), tr("&Next Gap"), { QKeySequence(Qt::Key_N) }, [this] { nextGap(1); }));
    fill->addAction(make(
        QStringLiteral("actionPrevGap"), tr("&Previous Gap"), { QKeySequence(Qt::Key_P) }, [this] { nextGap(-1); }));
    fill->addSeparator();
    fill->addAction(make(QStringLiteral("actionFillMarker"), tr("Fill All Gaps of This &Marker"),
        { QKeySequence(QStringLiteral("Ctrl+M")) }, [this] { fillAll(0); }));
    fill->addAction(
        make(QStringLiteral("actionFillSelected"), tr("Fill Gaps of &Selected Markers"), {}, [this] { fillAll(1); }));
    fill->addAction(make(QStringLiteral("actionFillTrial"), tr("Fill All Gaps of the &Trial"),
        { QKeySequence(QStringLiteral("Ctrl+Shift+F")) }, [this] { fillAll(2); }));

    QMenu* view = menuBar()->addMenu(tr("&View"));
    view->addAction(
        make(QStringLiteral("actionFit"), tr("&Fit View"), { QKeySequence(Qt::Key_F) }, [this] { m_plot->fitView(); }));
    view->addAction(
        make(QStringLiteral("actionZoomGap"), tr("&Zoom to Selected Gap"), { QKeySequence(Qt::Key_Z) }, [this] {
            if (m_fill->hasGap())
                m_plot->zoomToFrames(m_fill->gap());
        }));
    auto* all = make(QStringLiteral("actionAllGaps"), tr("Gaps of &All Markers"), { QKeySequence(Qt::Key_A) },
        [this](bool on) { m_allGaps->setChecked(on); });
    all->setCheckable(true);
    connect(m_allGaps, &QCheckBox::toggled, all, &QAction::setChecked);
    view->addAction(all);
    auto* compare = make(QStringLiteral("actionCompare"), tr("&Compare Methods"), { QKeySequence(Qt::Key_C) },
        [this](bool on) { showCompare(on); });
    compare->setCheckable(true);
    view->addAction(compare);
    fill->addSeparator();
    fill->addAction(make(QStringLiteral("actionEvaluate"), tr("&Evaluate Methods..."),
        { QKeySequence(QStringLiteral("Ctrl+Shift+E")) }, [this] { openEvaluation(); }));
    auto* warnings =
        make(QStringLiteral("actionReaderWarnings"), tr("Reader &Warnings..."), {}, [this] { showReaderWarnings(); });
    warnings->setEnabled(false);
    view->addAction(warnings);
    view->addSeparator();
    for (auto* dock : findChildren<QDockWidget*>())
        view->addAction(dock->toggleViewAction());

    auto* bar = addToolBar(tr("Main"));
    bar->setObjectName(QStringLiteral("mainToolBar"));
    bar->addAction(action(QStringLiteral("actionOpen")));
    bar->addAction(action(QStringLiteral("actionSave")));
    bar->addSeparator();
    bar->addAction(undo);
    bar->addAction(redo);
    bar->addSeparator();
    bar->addAction(action(QStringLiteral("actionPrevGap")));
    bar->addAction(action(QStringLiteral("actionNextGap")));
    bar->addAction(action(QStringLiteral("actionApply")));
    bar->addAction(action(QStringLiteral("actionFit")));
    bar->addAction(compare);
}

void MainWindow::readSettings()
{
    QSettings s;
    m_recent = s.value(QStringLiteral("recentFiles")).toStringList();
    m_lastFolder = s.value(QStringLiteral("lastFolder")).toString();
    if (s.contains(QStringLiteral("geometry")))
        restoreGeometry(s.value(QStringLiteral("geometry")).toByteArray());
    else
        resize(1400, 900);
    if (s.contains(QStringLiteral("windowState")))
        restoreState(s.value(QStringLiteral("windowState")).toByteArray());
    const QString fallback = builtinFillMethods().find("auto") ? QStringLiteral("auto") : QStringLiteral("linear");
    const QString method = s.value(QStringLiteral("fill/method"), fallback).toString();
    setMethod(method);
    m_maxGap->setValue(s.value(QStringLiteral("fill/maxGap"), 25).toInt());
    m_allGaps->setChecked(s.value(QStringLiteral("view/allGaps"), false).toBool());
    updateRecentMenu();
    updateMaxGapLabel();
}

void MainWindow::writeSettings()
{
    QSettings s;
    s.setValue(QStringLiteral("recentFiles"), m_recent);
    s.setValue(QStringLiteral("lastFolder"), m_lastFolder);
    s.setValue(QStringLiteral("geometry"), saveGeometry());
    s.setValue(QStringLiteral("windowState"), saveState());
    s.setValue(QStringLiteral("fill/method"), m_fill->methodId());
    s.setValue(QStringLiteral("fill/maxGap"), m_maxGap->value());
    s.setValue(QStringLiteral("view/allGaps"), m_allGaps->isChecked());
}

void MainWindow::updateTitle()
{
    const QString name = m_document->hasTrial() ? m_document->displayName() : tr("no trial");
    setWindowTitle(QStringLiteral("%1[*] - TrajFill").arg(name));
    setWindowModified(m_document->isModified());
}

void MainWindow::updateRecentMenu()
{
    m_recentMenu->clear();
    for (const QString& path : m_recent) {
        QAction* a = m_recentMenu->addAction(QDir::toNativeSeparators(path));
        connect(a, &QAction::triggered, this, [this, path] { openFile(path); });
    }
    m_recentMenu->setEnabled(!m_recent.isEmpty());
}

void MainWindow::addRecent(const QString& path)
{
    const QString abs = QFileInfo(path).absoluteFilePath();
    m_recent.removeAll(abs);
    m_recent.prepend(abs);
    while (m_recent.size() > kMaxRecent)
        m_recent.removeLast();
    m_lastFolder = QFileInfo(abs).absolutePath();
    updateRecentMenu();
    QSettings s;
    s.setValue(QStringLiteral("recentFiles"), m_recent);
    s.setValue(QStringLiteral("lastFolder"), m_lastFolder);
}

void MainWindow::report(const QString& message, bool error)
{
    m_lastMessage = message;
    statusBar()->showMessage(message.section(QLatin1Char('\n'), 0, 0), error ? 0 : 8000);
    if (error && m_interactive)
        QMessageBox::warning(this, tr("TrajFill"), message);
}

void MainWindow::updateWarnings()
{
    if (QAction* a = action(QStringLiteral("actionReaderWarnings")))
        a->setEnabled(!m_warnings.isEmpty());
    if (!m_warningsButton)
        return;
    m_warningsButton->setVisible(!m_warnings.isEmpty());
    m_warningsButton->setText(
        m_warnings.size() == 1 ? tr("1 reader warning") : tr("%1 reader warnings").arg(m_warnings.size()));
    m_warningsButton->setToolTip(m_warnings.join(QLatin1Char('\n')));
}

QDialog* MainWindow::showReaderWarnings()
{
    if (m_warnings.isEmpty())
        return nullptr;
    if (auto* old = findChild<QDialog*>(QStringLiteral("readerWarningsDialog")))
        old->close();
    auto* dialog = new QDialog(this);
    dialog->setObjectName(QStringLiteral("readerWarningsDialog"));
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    dialog->setWindowTitle(tr("Reader warnings - %1").arg(m_document->displayName()));
    auto* l = new QVBoxLayout(dialog);
    l->addWidget(
        new QLabel(tr("Reading %1 gave %2 warning(s):").arg(m_document->displayName()).arg(m_warnings.size()), dialog));
    auto* text = new QPlainTextEdit(dialog);
    text->setObjectName(QStringLiteral("readerWarningsText"));
    text->setReadOnly(true);
    text->setLineWrapMode(QPlainTextEdit::WidgetWidth);
    QStringList lines;
    for (int i = 0; i < m_warnings.size(); ++i)
        lines << QStringLiteral("%1. %2").arg(i + 1).arg(m_warnings[i]);
    text->setPlainText(lines.join(QLatin1Char('\n')));
    l->addWidget(text);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, dialog);
    connect(buttons, &QDialogButtonBox::rejected, dialog, &QDialog::close);
    l->addWidget(buttons);
    dialog->resize(720, 360);
    dialog->show();
    return dialog;
}

void MainWindow::fitListDocks()
{
    // Widen the left docks so every column of the marker list and the gap table shows
    // (never narrower than now, at most 40 % of the window).
    auto* dock = findChild<QDockWidget*>(QStringLiteral("markersDock"));
    if (!dock || !dock->isVisible())
        return;
    auto contentWidth = [](QTableView* v) {
        int w = 0;
        const int columns = v->model()->columnCount();
        for (int c = 0; c < columns; ++c) {
            // The columns as resized to their contents; the stretched last one does not shrink
            // below the header's default section size.
            const int hint = std::max(static_cast<const QAbstractItemView*>(v)->sizeHintForColumn(c),
                v->horizontalHeader()->sectionSizeHint(c));
            w += c + 1 < columns ? std::max(hint, v->columnWidth(c))
                                 : std::max(hint, v->horizontalHeader()->defaultSectionSize());
        }
        return w + 2 * v->frameWidth() + v->verticalScrollBar()->sizeHint().width();
    };
    const int margins = 8 + 2 * dock->style()->pixelMetric(QStyle::PM_DockWidgetFrameWidth) + 16;
    const int need = std::max(contentWidth(m_markerView), contentWidth(m_gapView)) + margins;
    const int cap = std::max(250, width() * 2 / 5);
    const int target = std::min(need, cap);
    if (dock->width() < target)
        resizeDocks({ dock }, { target }, Qt::Horizontal);
}

QString MainWindow::findSampleTrial()
{
    QStringList dirs;
    const QString exe = QCoreApplication::applicationDirPath();
    dirs << exe + QStringLiteral("/samples") << exe + QStringLiteral("/../share/trajfill/samples")
         << exe + QStringLiteral("/../resources/samples") << exe + QStringLiteral("/../../resources/samples");
#ifdef TRAJFILL_SAMPLES_DIR
    dirs << QStringLiteral(TRAJFILL_SAMPLES_DIR);
#endif
    for (const QString& d : dirs) {
        // The default trial has real interior gaps (see resources/samples/PROVENANCE.md).
        const QString preferred = QDir(d).filePath(QStringLiteral("walkingOptiTrack.c3d"));
        if (QFileInfo::exists(preferred))
            return QDir::cleanPath(preferred);
    }
    for (const QString& d : dirs) {
        const QStringList found = QDir(d).entryList(readablePatterns(), QDir::Files, QDir::Name);
        if (!found.isEmpty())
            return QDir::cleanPath(QDir(d).filePath(found.front()));
    }
    return {};
}

// ---- files -------------------------------------------------------------------------------

bool MainWindow::maybeSave()
{
    if (!m_document->isModified())
        return true;
    int answer = QMessageBox::Discard;
    if (m_interactive) {
        answer = QMessageBox::question(this, tr("Unsaved changes"),
            tr("%1 has unsaved changes. Save them first?").arg(m_document->displayName()),
            QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
    } else if (m_unsavedAnswer) {
        answer = m_unsavedAnswer();
    }
    if (answer == QMessageBox::Save)
        return save();
    return answer == QMessageBox::Discard;
}

void MainWindow::open()
{
    if (!maybeSave())
        return;
    const QString path = QFileDialog::getOpenFileName(this, tr("Open trial"), m_lastFolder, openFilter());
    if (!path.isEmpty())
        openFile(path);
}

bool MainWindow::openFile(const QString& path)
{
    if (m_load->isRunning()) {
        report(tr("Still loading %1.").arg(m_pendingPath));
        return false;
    }
    if (!maybeSave())
        return false;
    m_pendingPath = path;
    statusBar()->showMessage(tr("Loading %1...").arg(QFileInfo(path).fileName()));
    if (m_interactive) {
        m_progress =
            new QProgressDialog(tr("Reading %1...").arg(QFileInfo(path).fileName()), tr("Cancel"), 0, 1000, this);
        m_progress->setWindowModality(Qt::WindowModal);
        m_progress->setMinimumDuration(400);
        m_progress->setAutoClose(false);
        m_progress->setAutoReset(false);
        m_progress->setValue(0);
        connect(m_progress, &QProgressDialog::canceled, m_load, &LoadJob::cancel);
    }
    m_load->start(path);
    return true;
}

void MainWindow::onLoadFinished()
{
    if (m_progress) {
        m_progress->deleteLater();
        m_progress = nullptr;
    }
    LoadResult r = m_load->takeResult();
    if (!r.outcome) {
        const QString msg = r.cancelled ? tr("Loading %1 was cancelled.").arg(QFileInfo(r.path).fileName())
                                        : tr("Could not open %1:\n%2").arg(QFileInfo(r.path).fileName(), r.error);
        report(msg, !r.cancelled);
        emit loadFinished(false, msg);
        return;
    }
    const auto warnings = r.outcome->warnings;
    m_document->setTrial(std::move(r.outcome->trial), r.path);
    addRecent(r.path);
    const Trial& t = m_document->trial();
    QString msg = tr("Opened %1: %2 markers, %3 frames at %4 Hz, %5 gaps (%6 ms).")
                      .arg(QFileInfo(r.path).fileName())
                      .arg(t.markers.size())
                      .arg(t.frameCount())
                      .arg(t.frameRate)
                      .arg(findGaps(t).size())
                      .arg(r.milliseconds, 0, 'f', 0);
    for (const auto& w : warnings)
        m_warnings << QString::fromStdString(w);
    if (!m_warnings.isEmpty()) {
        // The status bar shows the first line only: it names the first warning; the rest are
        // one click away (the status bar button or View > Reader Warnings).
        QString first = m_warnings.front().simplified();
        if (first.size() > 140)
            first = first.left(139) + QChar(0x2026);
        msg += m_warnings.size() == 1
            ? tr(" 1 warning: %1").arg(first)
            : tr(" %1 warnings, the first: %2 (View > Reader Warnings lists all)").arg(m_warnings.size()).arg(first);
        for (const QString& w : m_warnings)
            msg += QStringLiteral("\n") + w;
    }
    updateWarnings();
    report(msg);
    emit loadFinished(true, msg);
}

bool MainWindow::save()
{
    if (!m_document->hasTrial())
        return false;
    const QString path = m_document->path();
    const bool c3d = m_document->trial().source.format == "c3d"
        || QFileInfo(path).suffix().compare(QLatin1String("c3d"), Qt::CaseInsensitive) == 0;
    if (path.isEmpty() || !c3d)
        return saveAs();
    return saveTo(path);
}

bool MainWindow::saveAs()
{
    if (!m_document->hasTrial())
        return false;
    QString suggestion = m_document->path();
    if (QFileInfo(suggestion).suffix().compare(QLatin1String("c3d"), Qt::CaseInsensitive) != 0)
        suggestion = QFileInfo(suggestion).path() + QLatin1Char('/') + QFileInfo(suggestion).completeBaseName()
            + QStringLiteral(".c3d");
    QString path =
        QFileDialog::getSaveFileName(this, tr("Save trial as C3D"), suggestion, saveFilter(QStringLiteral("c3d")));
    if (path.isEmpty())
        return false;
    if (QFileInfo(path).suffix().isEmpty())
        path += QStringLiteral(".c3d");
    return saveTo(path);
}

void MainWindow::exportText()
{
    if (!m_document->hasTrial())
        return;
    ExportDialog dialog(this);
    if (dialog.exec() != QDialog::Accepted)
        return;
    const QString id = dialog.formatId();
    const QString base =
        QFileInfo(m_document->path()).path() + QLatin1Char('/') + QFileInfo(m_document->path()).completeBaseName();
    QString path = QFileDialog::getSaveFileName(
        this, tr("Export"), base + QStringLiteral("_filled.") + defaultExtension(id), saveFilter(id));
    if (path.isEmpty())
        return;
    const WriteOptions opts = dialog.options();
    const Status st = writeTrialFile(m_document->trial(), path.toStdString(), id.toStdString(), opts);
    if (!st.ok()) {
        report(tr("Could not export %1:\n%2")
                   .arg(QFileInfo(path).fileName(), QString::fromStdString(st.error().describe())),
            true);
        return;
    }
    Result<ReadOutcome> back = readTrialFile(path.toStdString());
    if (!back.ok()) {
        report(tr("Exported %1, but it cannot be read back: %2")
                   .arg(QFileInfo(path).fileName(), QString::fromStdString(back.error().describe())),
            true);
        return;
    }
    const CompareReport cmp =
        compareTrials(m_document->trial(), back->trial, verifyOptions(m_document->trial(), id, opts));
    report(cmp.same()
            ? tr("Exported and verified %1: %2").arg(QFileInfo(path).fileName(), QString::fromStdString(cmp.summary()))
            : tr("Exported %1; reading it back shows %2")
                  .arg(QFileInfo(path).fileName(), QString::fromStdString(cmp.summary())),
        !cmp.same());
}

bool MainWindow::saveTo(const QString& path, const QString& formatId, bool exportOnly)
{
    if (!m_document->hasTrial())
        return false;
    WriteOptions opts;
    const Status st = writeTrialFile(m_document->trial(), path.toStdString(), formatId.toStdString(), opts);
    if (!st.ok()) {
        const QString msg = tr("Could not save %1:\n%2\nThe document is unchanged.")
                                .arg(QFileInfo(path).fileName(), QString::fromStdString(st.error().describe()));
        report(msg, true);
        emit saveFinished(false, false, msg);
        return false;
    }
    bool verified = false;
    QString msg;
    Result<ReadOutcome> back = readTrialFile(path.toStdString());
    if (!back.ok()) {
        msg = tr("Saved %1, but it cannot be read back: %2")
                  .arg(QFileInfo(path).fileName(), QString::fromStdString(back.error().describe()));
    } else {
        const CompareReport cmp =
            compareTrials(m_document->trial(), back->trial, verifyOptions(m_document->trial(), formatId, opts));
        verified = cmp.same();
        msg = verified
            ? tr("Saved and verified %1: %2").arg(QFileInfo(path).fileName(), QString::fromStdString(cmp.summary()))
            : tr("Saved %1, but reading it back shows %2")
                  .arg(QFileInfo(path).fileName(), QString::fromStdString(cmp.summary()));
    }
    if (!exportOnly && formatId == QLatin1String("c3d")) {
        m_document->setPath(path);
        m_document->markSaved();
        addRecent(path);
    }
    report(msg, !verified);
    emit saveFinished(true, verified, msg);
    return true;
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

void MainWindow::dragEnterEvent(QDragEnterEvent* event)
{
    if (event->mimeData()->hasUrls() && !event->mimeData()->urls().isEmpty()
        && event->mimeData()->urls().front().isLocalFile())
        event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event)
{
    const auto urls = event->mimeData()->urls();
    if (urls.isEmpty() || !urls.front().isLocalFile())
        return;
    event->acceptProposedAction();
    openFile(urls.front().toLocalFile());
}

// ---- selection and fill ------------------------------------------------------------------

void MainWindow::onTrialReset()
{
    const bool has = m_document->hasTrial();
    m_stack->setCurrentIndex(has ? 1 : 0);
    m_currentMarker = -1;
    m_summary->clear();
    m_warnings.clear();
    updateWarnings();
    m_plot->setMessage({});
    for (const QString& name : { QStringLiteral("actionSave"), QStringLiteral("actionSaveAs"),
             QStringLiteral("actionExport"), QStringLiteral("actionFillMarker"), QStringLiteral("actionFillSelected"),
             QStringLiteral("actionFillTrial") })
        if (QAction* a = action(name))
            a->setEnabled(has);
    onMethodChanged();
    if (!has)
        return;
    m_markerView->resizeColumnsToContents();
    // Start on the first marker with a gap (or the first marker).
    const auto gaps = findGaps(m_document->trial());
    selectMarker(gaps.empty() ? 0 : static_cast<int>(gaps.front().marker));
    fitListDocks();
    m_plot->fitView();
    updateMaxGapLabel();
    updateTitle();
}

void MainWindow::selectMarker(int marker)
{
    if (marker < 0 || marker >= m_markerModel->rowCount())
        return;
    const QModelIndex pi = m_markerProxy->mapFromSource(m_markerModel->index(marker, 0));
    if (!pi.isValid()) {
        m_filter->clear();
    }
    const QModelIndex pj = m_markerProxy->mapFromSource(m_markerModel->index(marker, 0));
    m_markerView->selectionModel()->setCurrentIndex(
        pj, QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
    m_markerView->scrollTo(pj);
    if (m_currentMarker != marker)
        onMarkerSelected();
}

void MainWindow::onMarkerSelected()
{
    const QModelIndex pi = m_markerView->selectionModel()->currentIndex();
    const int marker = pi.isValid() ? m_markerProxy->mapToSource(pi).row() : -1;
    if (marker == m_currentMarker)
        return;
    m_currentMarker = marker;
    m_plot->setMarker(marker);
    if (!m_allGaps->isChecked())
        m_gapModel->setMarker(std::max(0, marker));
    m_gapView->resizeColumnsToContents();
    fitListDocks();
    if (!m_selecting && m_fill->hasGap() && static_cast<int>(m_fill->gapMarker()) != marker)
        m_fill->clearGap();
    m_compare->setGap(marker, {});
}

void MainWindow::onGapSelected()
{
    if (m_selecting)
        return;
    const QModelIndex pi = m_gapView->selectionModel()->currentIndex();
    if (!pi.isValid())
        return;
    const GapTableModel::Row row = m_gapModel->row(m_gapProxy->mapToSource(pi).row());
    selectGap(row.marker, row.range);
}

void MainWindow::onGapActivated(const QModelIndex& index)
{
    if (!index.isValid())
        return;
    const GapTableModel::Row& row = m_gapModel->row(m_gapProxy->mapToSource(index).row());
    m_plot->zoomToFrames(row.range);
}

void MainWindow::selectGap(std::size_t marker, FrameRange range)
{
    if (!m_document->hasTrial() || marker >= m_document->trial().markers.size())
        return;
    m_selecting = true;
    selectMarker(static_cast<int>(marker));
    const int row = m_gapModel->findRow(marker, range);
    if (row >= 0) {
        const QModelIndex pi = m_gapProxy->mapFromSource(m_gapModel->index(row, 0));
        m_gapView->selectionModel()->setCurrentIndex(
            pi, QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
        m_gapView->scrollTo(pi);
    }
    m_selecting = false;
    m_plot->setSelectedGap(range);
    // Zoom when the gap is out of view or lost in a view much wider than the gap with its context.
    const auto [lo, hi] = m_plot->visibleFrames();
    const auto [zlo, zhi] = m_plot->gapZoomRange(range);
    if (static_cast<double>(range.begin) < lo || static_cast<double>(range.end) > hi || (hi - lo) > 3.0 * (zhi - zlo))
        m_plot->zoomToFrames(range);
    m_plot->setCursorFrame(range.begin);
    m_fill->setGap(marker, range);
    m_compare->setGap(static_cast<int>(marker), range);
}

bool MainWindow::selectFirstGap()
{
    if (!m_document->hasTrial())
        return false;
    for (const Gap& g : findGaps(m_document->trial())) {
        if (g.interior()) {
            selectGap(g.marker, g.range);
            return true;
        }
    }
    const auto all = findGaps(m_document->trial());
    if (all.empty())
        return false;
    selectGap(all.front().marker, all.front().range);
    return true;
}

void MainWindow::nextGap(int direction)
{
    if (!m_document->hasTrial())
        return;
    const auto gaps = findGaps(m_document->trial());
    if (gaps.empty()) {
        report(tr("The trial has no gaps."));
        return;
    }
    const std::size_t marker =
        m_fill->hasGap() ? m_fill->gapMarker() : static_cast<std::size_t>(std::max(0, m_currentMarker));
    const std::int64_t frame =
        m_fill->hasGap() ? m_fill->gap().begin : std::max<std::int64_t>(-1, m_plot->cursorFrame());
    auto key = [](std::size_t m, std::int64_t f) { return std::pair<std::size_t, std::int64_t>(m, f); };
    const auto here = key(marker, frame);
    const Gap* pick = nullptr;
    if (direction > 0) {
        for (const Gap& g : gaps)
            if (key(g.marker, g.range.begin) > here) {
                pick = &g;
                break;
            }
        if (!pick)
            pick = &gaps.front();
    } else {
        for (auto it = gaps.rbegin(); it != gaps.rend(); ++it)
            if (key(it->marker, it->range.begin) < here) {
                pick = &*it;
                break;
            }
        if (!pick)
            pick = &gaps.back();
    }
    selectGap(pick->marker, pick->range);
    m_plot->zoomToFrames(pick->range);
}

void MainWindow::onPreviewChanged()
{
    const Trial& t = m_document->trial();
    const FillOutcome* p = m_fill->preview();
    m_plot->setPreview(p);
    if (p) {
        QString text = tr("<b>Preview</b>: %1, %2 of %3<br>computed in %4 ms")
                           .arg(QString::fromStdString(
                                    p->chosenMethod.empty() ? m_fill->methodId().toStdString() : p->chosenMethod),
                               frames(t, p->patch.range), QString::fromStdString(t.markers[p->patch.marker].label))
                           .arg(m_fill->lastPreviewMs(), 0, 'f', 2);
        if (!p->note.empty())
            text += QStringLiteral("<br>") + QString::fromStdString(p->note).toHtmlEscaped();
        m_previewLabel->setText(text);
        m_previewLabel->setStyleSheet(QStringLiteral("color: #000;"));
        m_plot->setMessage({});
    } else if (m_fill->isComputing()) {
        m_previewLabel->setText(tr("Computing the preview with %1...").arg(m_method->currentText().toHtmlEscaped()));
        m_previewLabel->setStyleSheet(QStringLiteral("color: #555;"));
        m_plot->setMessage({});
    } else if (m_fill->hasGap() && !m_fill->refusal().isEmpty()) {
        const QString reason = m_fill->refusal();
        m_previewLabel->setText(tr("<b>Refused</b>: %1").arg(reason.toHtmlEscaped()));
        m_previewLabel->setStyleSheet(QStringLiteral("color: #a00000;"));
        m_plot->setMessage(tr("%1 refused: %2").arg(m_method->currentText(), reason), m_fill->gap());
    } else {
        m_previewLabel->setText(tr("Select a gap in the table or click its band in the plot to preview a fill."));
        m_previewLabel->setStyleSheet(QStringLiteral("color: #555;"));
        m_plot->setMessage({});
    }
    m_applyButton->setEnabled(p != nullptr);
    if (QAction* a = action(QStringLiteral("actionApply")))
        a->setEnabled(p != nullptr);
    if (!m_fill->hasGap())
        m_plot->clearSelectedGap();
}

QString MainWindow::previewText() const
{
    return m_previewLabel->text();
}

QString MainWindow::batchSummary() const
{
    return m_summary->toPlainText();
}

bool MainWindow::applyPreview()
{
    if (!m_fill->preview())
        return false;
    const std::size_t marker = m_fill->gapMarker();
    const FrameRange gap = m_fill->gap();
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
    // Keep the filled stretch selected so the user sees the result.
    m_plot->setSelectedGap(gap);
    const int row = m_gapModel->findRow(marker, gap);
    if (row >= 0) {
        m_selecting = true;
        m_gapView->selectionModel()->setCurrentIndex(m_gapProxy->mapFromSource(m_gapModel->index(row, 0)),
            QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
        m_selecting = false;
    }
}

std::vector<std::size_t> MainWindow::selectedMarkers() const
{
    std::vector<std::size_t> out;
    for (const QModelIndex& pi : m_markerView->selectionModel()->selectedRows())
        out.push_back(static_cast<std::size_t>(m_markerProxy->mapToSource(pi).row()));
    std::sort(out.begin(), out.end());
    return out;
}

void MainWindow::fillAll(int scope)
{
    if (!m_document->hasTrial())
        return;
    std::vector<std::size_t> markers;
    if (scope == 0) {
        if (m_currentMarker < 0)
            return;
        markers = { static_cast<std::size_t>(m_currentMarker) };
    } else if (scope == 1) {
        markers = selectedMarkers();
        if (markers.empty())
            return;
    }
    QElapsedTimer timer;
    timer.start();
    Result<BatchFillResult> r = m_fill->fillAll(markers, m_maxGap->value());
    if (!r.ok()) {
        report(tr("Batch fill failed: %1").arg(QString::fromStdString(r.error().describe())), true);
        return;
    }
    const QString text = FillController::describe(r.value(), m_document->trial())
        + tr("\n(%1, max gap %2, %3 ms)").arg(m_method->currentText(), m_maxGap->text()).arg(timer.elapsed());
    m_summary->setPlainText(text);
    report(text.section(QLatin1Char('\n'), 0, 0));
}

void MainWindow::setMethod(const QString& id)
{
    const int i = m_method->findData(id);
    if (i >= 0)
        m_method->setCurrentIndex(i);
}

void MainWindow::setMaxGap(int frames)
{
    m_maxGap->setValue(frames);
}

void MainWindow::onMethodChanged()
{
    const QString id = m_method->currentData().toString();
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

void MainWindow::updateMaxGapLabel()
{
    const double rate = m_document->hasTrial() ? m_document->trial().frameRate : 0.0;
    if (m_maxGap->value() == 0)
        m_maxGapMs->setText(QString());
    else if (rate > 0)
        m_maxGapMs->setText(tr("= %1 ms").arg(1000.0 * m_maxGap->value() / rate, 0, 'f', 0));
    else
        m_maxGapMs->setText(tr("(rate unknown)"));
}

EvaluationWindow* MainWindow::openEvaluation()
{
    if (!m_document->hasTrial())
        return nullptr;
    auto* w = new EvaluationWindow(m_document, this);
    w->setAttribute(Qt::WA_DeleteOnClose);
    connect(m_document, &Document::markersReset, w, &QWidget::close);
    w->show();
    return w;
}

void MainWindow::showCompare(bool on)
{
    if (auto* dock = findChild<QDockWidget*>(QStringLiteral("compareDock")))
        dock->setVisible(on);
    m_compare->setActive(on);
    if (QAction* a = action(QStringLiteral("actionCompare")))
        a->setChecked(on);
    if (!on)
        m_plot->setOverlays({});
}

} // namespace trajfill::ui
