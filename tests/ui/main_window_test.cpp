// SPDX-License-Identifier: GPL-3.0-or-later
#include "docks/gap_dock.h"
#include "docks/marker_dock.h"
#include "document.h"
#include "fill/fill_controller.h"
#include "fill/fill_panel.h"
#include "main_window.h"
#include "models/gap_table_model.h"
#include "models/marker_list_model.h"
#include "plot/trace_plot_widget.h"
#include "trial_builders.h"
#include "ui_test_support.h"
#include "view3d/view3d_dock.h"
#include "view3d/view3d_widget.h"
#include "widgets/notice_banner.h"

#include <trajfill/gaps/gaps.h>
#include <trajfill/io/formats.h>
#include <trajfill/model/compare.h>

#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QElapsedTimer>
#include <QFile>
#include <QFontMetrics>
#include <QHeaderView>
#include <QImage>
#include <QLabel>
#include <QLayout>
#include <QLineEdit>
#include <QMessageBox>
#include <QMimeData>
#include <QPlainTextEdit>
#include <QPointer>
#include <QProgressDialog>
#include <QPushButton>
#include <QScrollBar>
#include <QSettings>
#include <QSortFilterProxyModel>
#include <QStatusBar>
#include <QTableView>
#include <QTemporaryDir>
#include <QTimer>
#include <QToolBar>
#include <QToolButton>
#include <QUndoStack>
#include <QtTest>

using namespace trajfill;
using namespace trajfill::ui;

namespace {

QString samplePath(const char* name)
{
    return QStringLiteral(TRAJFILL_SAMPLES_DIR "/") + QLatin1String(name);
}

/// Pixels close to a colour in an image region.
int countColor(const QImage& img, QColor c, int tol = 40)
{
    int n = 0;
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x) {
            const QColor p = img.pixelColor(x, y);
            if (std::abs(p.red() - c.red()) < tol && std::abs(p.green() - c.green()) < tol
                && std::abs(p.blue() - c.blue()) < tol)
                ++n;
        }
    return n;
}

/// A key as the user types it: to the widget with the focus (the window when none has it).
void press(MainWindow& w, Qt::Key key, Qt::KeyboardModifiers modifiers = Qt::NoModifier)
{
    QWidget* target = QApplication::focusWidget();
    QTest::keyClick(target ? target : &w, key, modifiers);
}

} // namespace

class MainWindowTest : public QObject
{
    Q_OBJECT
private:
    /// Load a file through the window (off the GUI thread) and wait for it.
    static bool load(MainWindow& w, const QString& path, QString* message)
    {
        QSignalSpy spy(&w, &MainWindow::loadFinished);
        if (!w.openFile(path))
            return false;
        if (!spy.wait(60000))
            return false;
        *message = spy.first().at(1).toString();
        return spy.first().at(0).toBool();
    }

private slots:
    void initTestCase() { test::isolateSettings(); }

    void fontsAvailable()
    {
        QVERIFY2(QFontMetrics(QFont()).inFontUcs4('A'), "no usable font: apt-get install fonts-dejavu-core");
    }

    void welcomeOffersSample()
    {
        MainWindow w;
        QVERIFY(!w.document()->hasTrial());
        const QString sample = MainWindow::findSampleTrial();
        QVERIFY2(!sample.isEmpty(), "the bundled sample trial was not found");
        QVERIFY(QFileInfo::exists(sample));
        QVERIFY(!w.action(QStringLiteral("actionSave"))->isEnabled());
    }

    void syntheticSelectPreviewApplyUndo()
    {
        MainWindow w;
        w.setInteractive(false);
        w.resize(1300, 850);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        Trial t = test::makeHelix(400, 3);
        test::punch(t, 1, 150, 180);
        test::punch(t, 2, 20, 30);
        w.document()->setTrial(std::move(t), QStringLiteral("synthetic.c3d"));
        QCOMPARE(w.currentMarker(), 1); // the first marker with a gap is selected
        QVERIFY(w.selectFirstGap());
        QCOMPARE(w.fillController()->gapMarker(), std::size_t(1));
        QCOMPARE(w.fillController()->gap(), (FrameRange { 150, 180 }));
        // The method's own answer, not a stand-in shown while it computes on a worker (auto under
        // ASan can take longer than the first checks below).
        QTRY_VERIFY(w.fillController()->preview() && !w.fillController()->isComputing());
        QVERIFY(w.previewText().contains(QStringLiteral("Preview")));
        QCOMPARE(w.tracePlot()->previewPointCount(), 32); // 30 filled + the two frames it joins
        QVERIFY(w.tracePlot()->contextPointCount() >= 2);
        const auto [lo, hi] = w.tracePlot()->visibleFrames();
        QVERIFY(lo <= 150 && hi >= 180); // the selected gap is in view
        w.action(QStringLiteral("actionZoomGap"))->trigger();
        const auto [zlo, zhi] = w.tracePlot()->visibleFrames();
        QVERIFY(zlo <= 150 && zhi >= 180);
        QVERIFY(zhi - zlo < 300); // zoomed to the gap with 3 x 30 frames of context each side

        // The grab shows the green measured curve and the red preview (once the queued replot ran).
        QTRY_VERIFY2(countColor(w.tracePlot()->grab().toImage(), QColor(220, 0, 0)) > 50, "no red preview pixels");
        QVERIFY2(countColor(w.tracePlot()->grab().toImage(), QColor(0, 150, 0)) > 50, "no green measured pixels");

        const TrajectoryPatch preview = w.fillController()->preview()->patch;
        const Trajectory before = w.document()->trial().markers[1].traj;
        QVERIFY(!w.isWindowModified());
        w.action(QStringLiteral("actionApply"))->trigger();
        QVERIFY(w.isWindowModified());
        QVERIFY(w.windowTitle().contains(QStringLiteral("[*]")));
        const Trajectory& after = w.document()->trial().markers[1].traj;
        QVERIFY(test::sameBits(std::vector<double>(after.x.begin() + 150, after.x.begin() + 180), preview.x));
        // The gap table now shows the stretch as filled.
        const int row = w.gapModel()->findRow(1, { 150, 180 });
        QVERIFY(row >= 0);
        QCOMPARE(w.gapModel()->row(row).state, GapTableModel::State::Filled);
        w.action(QStringLiteral("actionUndo"))->trigger();
        QVERIFY(test::sameTrajectory(w.document()->trial().markers[1].traj, before));
        QVERIFY(!w.isWindowModified());
        w.action(QStringLiteral("actionRedo"))->trigger();
        QVERIFY(test::sameBits(std::vector<double>(w.document()->trial().markers[1].traj.x.begin() + 150,
                                   w.document()->trial().markers[1].traj.x.begin() + 180),
            preview.x));
    }

    void gapZoomShowsContext()
    {
        MainWindow w;
        w.setInteractive(false);
        w.resize(1300, 850);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        Trial t = test::makeHelix(3000, 1); // 100 Hz
        test::punch(t, 0, 30, 35);
        test::punch(t, 0, 1000, 1001);
        test::punch(t, 0, 2000, 2060);
        w.document()->setTrial(std::move(t), QStringLiteral("synthetic"));
        TracePlotWidget* plot = w.tracePlot();
        // A 1-frame gap: 10 frames each side, so the gap is a readable share of the plot
        // (1 s of context made it ~1 px wide at 250 Hz).
        w.selectGap(0, { 1000, 1001 });
        auto [lo, hi] = plot->visibleFrames();
        QVERIFY2(
            lo <= 1000 - 10 && hi >= 1000 + 10 && hi - lo < 30, qPrintable(QStringLiteral("%1..%2").arg(lo).arg(hi)));
        // Double-click in the gap table and Z zoom the same way.
        plot->fitView();
        const int row = w.gapModel()->findRow(0, { 1000, 1001 });
        QVERIFY(row >= 0);
        auto* proxy = qobject_cast<QSortFilterProxyModel*>(w.gapView()->model());
        QVERIFY(proxy);
        const QModelIndex pi = proxy->mapFromSource(w.gapModel()->index(row, 0));
        QVERIFY(pi.isValid());
        emit w.gapView()->doubleClicked(pi);
        std::tie(lo, hi) = plot->visibleFrames();
        QVERIFY2(lo <= 990 && hi >= 1010 && hi - lo < 30, qPrintable(QStringLiteral("%1..%2").arg(lo).arg(hi)));
        // A 60-frame gap: 3 x 60 = 180 frames each side (more than 1 s).
        w.selectGap(0, { 2000, 2060 });
        w.action(QStringLiteral("actionZoomGap"))->trigger();
        std::tie(lo, hi) = plot->visibleFrames();
        QVERIFY2(lo <= 2000 - 180 && hi >= 2059 + 180 && hi - lo < 600,
            qPrintable(QStringLiteral("%1..%2").arg(lo).arg(hi)));
        // A 5-frame gap near the start: 15 frames each side.
        w.selectGap(0, { 30, 35 });
        w.action(QStringLiteral("actionZoomGap"))->trigger();
        std::tie(lo, hi) = plot->visibleFrames();
        QVERIFY2(lo >= 14 && lo <= 15 && hi >= 49 && hi < 51, qPrintable(QStringLiteral("%1..%2").arg(lo).arg(hi)));
    }

    void isolatedSamplesAreDots()
    {
        MainWindow w;
        w.setInteractive(false);
        w.resize(1900, 850); // a wide plot: 210 frames in view get at least 3 pixels each
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        Trial t = test::makeHelix(1000, 1);
        test::punch(t, 0, 500, 510);
        test::punch(t, 0, 511, 520); // frame 510 is measured, alone between two gaps
        w.document()->setTrial(std::move(t), QStringLiteral("synthetic"));
        TracePlotWidget* plot = w.tracePlot();
        QCOMPARE(plot->isolatedSampleCount(), 1);
        plot->fitView();
        QVERIFY(!plot->sampleDotsShown()); // the whole trial: lines only
        w.selectGap(0, { 500, 510 });
        const auto [lo, hi] = plot->visibleFrames();
        QVERIFY(hi - lo < TracePlotWidget::kDotsBelowFrames);
        QVERIFY(plot->sampleDotsShown()); // zoomed in: every measured sample is a dot
        // Filling one neighbouring gap leaves the sample joined by the fill's dashes, still drawn.
        QTRY_VERIFY(!w.fillController()->isComputing()); // auto's own answer, not a stand-in
        QVERIFY(w.applyPreview());
        QCOMPARE(plot->isolatedSampleCount(), 1);
        plot->fitView();
        QVERIFY(!plot->sampleDotsShown());
    }

    void readerWarningsListed()
    {
        MainWindow w;
        w.setInteractive(false);
        w.resize(1500, 950);
        w.show();
        QString msg;
        QVERIFY2(load(w, samplePath("561xxa01_anonym.C3D"), &msg), qPrintable(msg));
        const QStringList warnings = w.readerWarnings();
        QVERIFY2(!warnings.isEmpty(), "this sample's reader warnings are what this test lists");
        // The status bar names the first warning instead of ending in "warnings:".
        const QString status = w.statusBar()->currentMessage();
        QVERIFY2(!status.trimmed().endsWith(QLatin1Char(':')), qPrintable(status));
        QVERIFY2(status.contains(warnings.front().simplified().left(40)), qPrintable(status));
        QAction* a = w.action(QStringLiteral("actionReaderWarnings"));
        QVERIFY(a && a->isEnabled());
        QDialog* dialog = w.showReaderWarnings();
        QVERIFY(dialog);
        auto* text = dialog->findChild<QPlainTextEdit*>(QStringLiteral("readerWarningsText"));
        QVERIFY(text);
        for (const QString& warning : warnings)
            QVERIFY2(text->toPlainText().contains(warning), qPrintable(warning));
        dialog->close();
        // A trial without reader warnings clears them.
        w.document()->setTrial(test::makeHelix(50, 1), QStringLiteral("synthetic"));
        QVERIFY(w.readerWarnings().isEmpty());
        QVERIFY(!a->isEnabled());
        QVERIFY(!w.showReaderWarnings());
    }

    void markerListColumnsAllShow()
    {
        MainWindow w;
        w.setInteractive(false);
        // Six marker columns (Role added) need about 600 px beside the fill panel and the plot.
        w.resize(1600, 950);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QString msg;
        QVERIFY2(load(w, samplePath("walkingOptiTrack.c3d"), &msg), qPrintable(msg));
        w.selectGap(6, { 873, 923 }); // as in docs/screenshots/editor.png
        QTRY_COMPARE(w.gapView()->horizontalScrollBar()->maximum(), 0);
        QTableView* v = w.markerView();
        const int last = v->model()->columnCount() - 1;
        QVERIFY(last >= 4);
        // Every column, the last ("Filled") included, fits in the view at its content width.
        QTRY_COMPARE(v->horizontalScrollBar()->maximum(), 0);
        for (int c = 0; c <= last; ++c)
            QVERIFY2(v->columnWidth(c) >= std::max(static_cast<const QAbstractItemView*>(v)->sizeHintForColumn(c),
                                              v->horizontalHeader()->sectionSizeHint(c))
                        - 1,
                qPrintable(QStringLiteral("column %1: %2 < %3")
                               .arg(c)
                               .arg(v->columnWidth(c))
                               .arg(v->horizontalHeader()->sectionSizeHint(c))));
        QVERIFY(
            v->columnViewportPosition(last) + v->horizontalHeader()->sectionSizeHint(last) <= v->viewport()->width());
        // Many markers (a vertical scroll bar) and the compare dock open: still no column cut off.
        QVERIFY2(load(w, samplePath("PiG_Motion-FlatFoot-Hole.c3d"), &msg), qPrintable(msg));
        w.showCompare(true);
        QTRY_VERIFY2(v->horizontalHeader()->length() <= v->viewport()->width(),
            qPrintable(QStringLiteral("%1 > %2").arg(v->horizontalHeader()->length()).arg(v->viewport()->width())));
        QVERIFY(w.gapView()->horizontalHeader()->length() <= w.gapView()->viewport()->width());
    }

    void nextAndPreviousGapAcrossMarkers()
    {
        MainWindow w;
        w.setInteractive(false);
        Trial t = test::makeHelix(300, 3);
        test::punch(t, 0, 50, 60);
        test::punch(t, 2, 10, 20);
        test::punch(t, 2, 100, 104);
        w.document()->setTrial(std::move(t), QStringLiteral("synthetic"));
        w.nextGap(1); // no gap selected yet: the first gap of the marker shown (2, the most to fill)
        QCOMPARE(w.fillController()->gapMarker(), std::size_t(2));
        QCOMPARE(w.fillController()->gap(), (FrameRange { 10, 20 }));
        w.selectGap(0, { 50, 60 });
        w.action(QStringLiteral("actionNextGap"))->trigger();
        QCOMPARE(w.fillController()->gapMarker(), std::size_t(2));
        QCOMPARE(w.fillController()->gap(), (FrameRange { 10, 20 }));
        QCOMPARE(w.currentMarker(), 2);
        w.action(QStringLiteral("actionNextGap"))->trigger();
        QCOMPARE(w.fillController()->gap(), (FrameRange { 100, 104 }));
        w.action(QStringLiteral("actionNextGap"))->trigger(); // wraps around
        QCOMPARE(w.fillController()->gapMarker(), std::size_t(0));
        w.action(QStringLiteral("actionPrevGap"))->trigger();
        QCOMPARE(w.fillController()->gap(), (FrameRange { 100, 104 }));
    }

    void clickingAGapBandSelectsIt()
    {
        MainWindow w;
        w.setInteractive(false);
        w.resize(1300, 850);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        Trial t = test::makeHelix(300, 1);
        test::punch(t, 0, 60, 80);
        test::punch(t, 0, 200, 230);
        w.document()->setTrial(std::move(t), QStringLiteral("synthetic"));
        QWidget* plot = w.tracePlot()->plotWidget();
        QTRY_VERIFY(plot->isVisible() && plot->rect().contains(w.tracePlot()->pixelOf(215, 1)));
        QTest::mouseClick(plot, Qt::LeftButton, Qt::NoModifier, w.tracePlot()->pixelOf(215, 1));
        QVERIFY(w.fillController()->hasGap());
        QCOMPARE(w.fillController()->gap(), (FrameRange { 200, 230 }));
        QVERIFY(w.fillController()->preview());
        QCOMPARE(w.tracePlot()->cursorFrame(), std::int64_t(200)); // the cursor moves to the gap start
        // A click on measured samples selects nothing new.
        QTest::mouseClick(plot, Qt::LeftButton, Qt::NoModifier, w.tracePlot()->pixelOf(120, 0));
        QCOMPARE(w.fillController()->gap(), (FrameRange { 200, 230 }));
        QCOMPARE(w.tracePlot()->cursorFrame(), std::int64_t(120));
    }

    void dropOpensTheFile()
    {
        MainWindow w;
        w.setInteractive(false);
        QSignalSpy spy(&w, &MainWindow::loadFinished);
        QMimeData mime;
        mime.setUrls({ QUrl::fromLocalFile(samplePath("561xxa01_anonym.C3D")) });
        QDragEnterEvent enter(QPoint(10, 10), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
        QCoreApplication::sendEvent(&w, &enter);
        QVERIFY(enter.isAccepted());
        QDropEvent drop(QPointF(10, 10), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
        QCoreApplication::sendEvent(&w, &drop);
        QVERIFY(spy.wait(30000));
        QVERIFY2(spy.first().at(0).toBool(), qPrintable(spy.first().at(1).toString()));
        QCOMPARE(QFileInfo(w.document()->path()).fileName(), QStringLiteral("561xxa01_anonym.C3D"));
    }

    void settingsRemembered()
    {
        {
            MainWindow w;
            w.setInteractive(false);
            w.setMethod(QStringLiteral("cubic-spline"));
            w.setMaxGap(42);
            w.close();
        }
        MainWindow w2;
        QCOMPARE(w2.fillController()->methodId(), QStringLiteral("cubic-spline"));
        QCOMPARE(w2.fillPanel()->maxGap(), 42);
        QVERIFY(w2.action(QStringLiteral("actionApply")));
        w2.setMethod(QStringLiteral("linear"));
        w2.setMaxGap(25);
        w2.close();
    }

    void refusalShownWherePreviewWouldBe()
    {
        MainWindow w;
        w.setInteractive(false);
        Trial t = test::makeHelix(200, 1);
        test::punch(t, 0, 0, 12);
        w.document()->setTrial(std::move(t), QStringLiteral("synthetic"));
        w.setMethod(QStringLiteral("linear"));
        w.selectGap(0, { 0, 12 });
        QVERIFY(!w.fillController()->preview());
        QVERIFY(w.previewText().contains(QStringLiteral("Refused")));
        QVERIFY(!w.tracePlot()->message().isEmpty());
        QVERIFY(!w.action(QStringLiteral("actionApply"))->isEnabled());
        QVERIFY(!w.applyPreview());
    }

    void batchFillSummary()
    {
        MainWindow w;
        w.setInteractive(false);
        Trial t = test::makeHelix(300, 2);
        test::punch(t, 0, 50, 60);
        test::punch(t, 0, 100, 160);
        test::punch(t, 1, 0, 5);
        w.document()->setTrial(std::move(t), QStringLiteral("synthetic"));
        w.setMaxGap(20);
        w.fillAll(FillScope::Trial);
        QVERIFY(w.document()->trial().markers[0].traj.isValid(55));
        QVERIFY(!w.document()->trial().markers[0].traj.isValid(120));
        QCOMPARE(w.document()->undoStack()->count(), 1);
        const QString s = w.batchSummary();
        QVERIFY2(s.contains(QStringLiteral("Filled 1 gap")), qPrintable(s));
        QVERIFY2(s.contains(QStringLiteral("longer than the maximum")), qPrintable(s));
    }

    void unsavedChangesAskFirst()
    {
        MainWindow w;
        w.setInteractive(false);
        Trial t = test::makeHelix(100, 1);
        test::punch(t, 0, 40, 45);
        w.document()->setTrial(std::move(t), QStringLiteral("synthetic"));
        w.selectFirstGap();
        QTRY_VERIFY(!w.fillController()->isComputing()); // auto's own answer, not a stand-in
        QVERIFY(w.applyPreview());
        int asked = 0;
        w.setUnsavedAnswer([&] {
            ++asked;
            return int(QMessageBox::Cancel);
        });
        QVERIFY(!w.maybeSave());
        QVERIFY(!w.openFile(samplePath("PiG_Motion-FlatFoot-Hole.c3d")));
        QCOMPARE(asked, 2);
        QVERIFY(w.document()->isModified()); // nothing was lost
        w.setUnsavedAnswer([] { return int(QMessageBox::Discard); });
        QVERIFY(w.maybeSave());
    }

    void sampleOpenFillSaveReopen()
    {
        MainWindow w;
        w.setInteractive(false);
        w.resize(1300, 850);
        w.show();
        QString msg;
        QVERIFY2(load(w, samplePath("561xxa01_anonym.C3D"), &msg), qPrintable(msg));
        const Trial& t = w.document()->trial();
        // Facts from resources/samples/PROVENANCE.md.
        QCOMPARE(t.markers.size(), std::size_t(34));
        QCOMPARE(t.frameCount(), std::size_t(361));
        std::size_t missing = 0;
        for (const auto& s : summarizeGaps(t))
            missing += s.missing;
        QCOMPARE(missing, std::size_t(982));
        QCOMPARE(w.markerModel()->rowCount(), 34);

        // Every gap of this trial touches its start or end, so an interpolation refuses it
        // and an inter-marker method (chosen by auto) fills it.
        w.setMethod(QStringLiteral("linear"));
        QVERIFY(w.selectFirstGap());
        QVERIFY(!w.fillController()->preview());
        QVERIFY(w.previewText().contains(QStringLiteral("Refused")));
        w.setMethod(QStringLiteral("auto"));
        QTRY_VERIFY_WITH_TIMEOUT(!w.fillController()->isComputing(), 30000);
        QVERIFY2(w.fillController()->preview(), qPrintable(w.fillController()->refusal()));
        const std::size_t marker = w.fillController()->gapMarker();
        const FrameRange gap = w.fillController()->gap();
        const TrajectoryPatch preview = w.fillController()->preview()->patch;
        const Trajectory before = t.markers[marker].traj;
        QTRY_VERIFY(!w.fillController()->isComputing()); // auto's own answer, not a stand-in
        QVERIFY(w.applyPreview());
        w.document()->undoStack()->undo();
        QVERIFY(test::sameTrajectory(w.document()->trial().markers[marker].traj, before));
        w.document()->undoStack()->redo();
        QVERIFY(w.isWindowModified());

        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        const QString out = dir.filePath(QStringLiteral("filled.c3d"));
        QSignalSpy saved(&w, &MainWindow::saveFinished);
        QVERIFY2(w.saveTo(out), qPrintable(w.lastMessage()));
        QCOMPARE(saved.count(), 1);
        QVERIFY2(saved.first().at(2).toString().contains(QStringLiteral("verified")),
            qPrintable(saved.first().at(2).toString()));
        QVERIFY2(saved.first().at(1).toBool(), qPrintable(saved.first().at(2).toString()));
        QVERIFY(!w.isWindowModified());

        // Reopen in a fresh window and compare with what was saved.
        const Trial saveState = w.document()->trial();
        MainWindow w2;
        w2.setInteractive(false);
        QVERIFY2(load(w2, out, &msg), qPrintable(msg));
        const Trial& back = w2.document()->trial();
        QCOMPARE(back.markers.size(), saveState.markers.size());
        const Trajectory& filled = back.markers[marker].traj;
        for (std::int64_t f = gap.begin; f < gap.end; ++f) {
            const auto k = static_cast<std::size_t>(f - gap.begin);
            QVERIFY(filled.isValid(f));
            QCOMPARE(static_cast<float>(filled.x[static_cast<std::size_t>(f)]), static_cast<float>(preview.x[k]));
        }
        CompareOptions o;
        o.relTolerance = 1.2e-7;
        o.absTolerance = 1e-9;
        const CompareReport cmp = compareTrials(saveState, back, o);
        QVERIFY2(cmp.same(), cmp.summary().c_str());
    }

    void trialPropertiesAreAnUndoableEditSavedWithTheFile()
    {
        // Issue 12, friction 7: a headerless CSV gets an assumed 100 Hz. The banner above the
        // plots says so (with Show details); Trial > Properties (Alt+Enter) sets the rate as
        // one undo step, and Save keeps it.
        MainWindow w;
        w.setInteractive(false);
        w.resize(1300, 850);
        w.show();
        QVERIFY(QTest::qWaitForWindowActive(&w));
        QString msg;
        QVERIFY2(load(w, QStringLiteral(TRAJFILL_TEST_DATA_DIR "/text/csv_spaces_nan.txt"), &msg), qPrintable(msg));
        QCOMPARE(w.document()->trial().frameRate, 100.0);
        QTRY_VERIFY(w.banner()->isVisible());
        QVERIFY2(w.banner()->text().contains(QStringLiteral("2 warnings")), qPrintable(w.banner()->text()));
        auto* details = w.banner()->findChild<QPushButton*>(QStringLiteral("noticeDetails"));
        QVERIFY(details);
        QTest::mouseClick(details, Qt::LeftButton);
        auto* list = w.findChild<QDialog*>(QStringLiteral("readerWarningsDialog"));
        QTRY_VERIFY(list && list->isVisible());
        auto* listText = list->findChild<QPlainTextEdit*>(QStringLiteral("readerWarningsText"));
        QVERIFY(listText && listText->toPlainText().contains(QStringLiteral("assuming 100 Hz")));
        list->close();
        w.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&w));

        // Answer the dialog from inside its event loop with the keyboard: a bad unit first
        // (OK stays disabled), then 250 Hz and m.
        bool sawDisabledOk = false;
        QTimer poll;
        poll.setInterval(20);
        connect(&poll, &QTimer::timeout, this, [&] {
            auto* dialog = qobject_cast<QDialog*>(QApplication::activeModalWidget());
            if (!dialog || dialog->objectName() != QStringLiteral("trialPropertiesDialog") || !dialog->isVisible())
                return;
            poll.stop();
            auto* rate = dialog->findChild<QAbstractSpinBox*>(QStringLiteral("frameRate"));
            auto* units = dialog->findChild<QComboBox*>(QStringLiteral("units"));
            auto* buttons = dialog->findChild<QDialogButtonBox*>(QStringLiteral("buttons"));
            QVERIFY(rate && units && buttons);
            units->lineEdit()->selectAll();
            QTest::keyClicks(units->lineEdit(), QStringLiteral("m m"));
            sawDisabledOk = !buttons->button(QDialogButtonBox::Ok)->isEnabled();
            units->lineEdit()->selectAll();
            QTest::keyClicks(units->lineEdit(), QStringLiteral("m"));
            rate->setFocus();
            rate->selectAll();
            QTest::keyClicks(rate, QStringLiteral("250"));
            QTest::keyClick(rate, Qt::Key_Return);
        });
        poll.start();
        press(w, Qt::Key_Return, Qt::AltModifier);
        QVERIFY(sawDisabledOk);
        QCOMPARE(w.document()->trial().frameRate, 250.0);
        QCOMPARE(w.document()->trial().units, std::string("m"));
        QVERIFY(w.document()->isModified());
        QUndoStack* undo = w.document()->undoStack();
        QCOMPARE(undo->count(), 1);
        w.activateWindow(); // the offscreen platform does not give the focus back after a dialog
        QVERIFY(QTest::qWaitForWindowActive(&w));
        press(w, Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(w.document()->trial().frameRate, 100.0);
        QCOMPARE(w.document()->trial().units, std::string("mm"));
        press(w, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
        QCOMPARE(w.document()->trial().frameRate, 250.0);

        QTemporaryDir dir;
        const QString out = dir.filePath(QStringLiteral("props.c3d"));
        QVERIFY(w.saveTo(out));
        QVERIFY2(load(w, out, &msg), qPrintable(msg));
        QCOMPARE(w.document()->trial().frameRate, 250.0);
        QCOMPARE(w.document()->trial().units, std::string("m"));
        QVERIFY(!w.banner()->isVisible()); // the saved file reads without warnings
    }

    void truncatedFileShowsABanner()
    {
        QTemporaryDir dir;
        QFile src(samplePath("PiG_Motion-FlatFoot-Hole.c3d"));
        QVERIFY(src.open(QIODevice::ReadOnly));
        const QByteArray bytes = src.readAll();
        QFile cut(dir.filePath(QStringLiteral("cut.c3d")));
        QVERIFY(cut.open(QIODevice::WriteOnly));
        cut.write(bytes.left(bytes.size() * 2 / 3));
        cut.close();
        MainWindow w;
        w.setInteractive(false);
        w.resize(1300, 850);
        w.show();
        QString msg;
        QVERIFY2(load(w, cut.fileName(), &msg), qPrintable(msg));
        QTRY_VERIFY(w.banner()->isVisible());
        QVERIFY2(w.banner()->text().contains(QStringLiteral("holds only")), qPrintable(w.banner()->text()));
        QVERIFY(w.banner()->text().contains(QStringLiteral("cut.c3d")));
        // The close button hides it; a trial without warnings never shows it.
        auto* close = w.banner()->findChild<QToolButton*>(QStringLiteral("noticeClose"));
        QVERIFY(close);
        QTest::mouseClick(close, Qt::LeftButton);
        QVERIFY(!w.banner()->isVisible());
        w.document()->setTrial(test::makeHelix(50, 1), QStringLiteral("synthetic"));
        QVERIFY(!w.banner()->isVisible());
    }

    void firstGapIsAPhysicalMarkers()
    {
        // A Plug-in Gait trial lists model outputs (LAnklePower) first; the first gap shown is a
        // marker's, not an output's.
        MainWindow w;
        w.setInteractive(false);
        Trial t = test::makeHelix(300, 3);
        test::punch(t, 0, 40, 50);
        test::punch(t, 2, 100, 120);
        t.markers[0].role = PointRole::ModelOutput;
        w.document()->setTrial(std::move(t), QStringLiteral("synthetic"));
        QVERIFY(w.selectFirstGap());
        QCOMPARE(w.fillController()->gapMarker(), std::size_t(2));
        QCOMPARE(w.fillController()->gap(), (FrameRange { 100, 120 }));
    }

    void view3dSharesSelectionAndTime()
    {
        // Issue 8: a click on a marker in the 3D view selects it in the list, the gap table and
        // the plots; the list's selection shows in 3D; the plots' cursor and the 3D frame move
        // together.
        MainWindow w;
        w.setInteractive(false);
        w.resize(1500, 950);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QString msg;
        QVERIFY2(load(w, samplePath("walkingOptiTrack.c3d"), &msg), qPrintable(msg));
        View3DDock* dock = w.view3d();
        QVERIFY(dock && dock->isVisible());
        View3DWidget* view = dock->view();
        QTRY_VERIFY(view->width() > 100 && view->height() > 100);
        const int start = w.currentMarker();
        QTRY_COMPARE(dock->selectedMarker(), start);
        // The plots' cursor moves the 3D frame.
        w.tracePlot()->setCursorFrame(1200);
        QCOMPARE(dock->currentFrame(), qint64(1200));
        view->fitFrame();
        // Click another marker measured at this frame, where the view draws it.
        const Trial& t = w.document()->trial();
        int target = -1;
        for (int m = 0; m < static_cast<int>(t.markers.size()) && target < 0; ++m)
            if (m != start && t.markers[static_cast<std::size_t>(m)].traj.isValid(1200) && view->projectedPosition(m)
                && view->markerAt(*view->projectedPosition(m)) == m)
                target = m;
        QVERIFY(target >= 0);
        QTest::mouseClick(view, Qt::LeftButton, {}, view->projectedPosition(target)->toPoint());
        QTRY_COMPARE(w.currentMarker(), target);
        QCOMPARE(w.markerDock()->currentMarker(), target);
        QCOMPARE(w.gapModel()->marker(), target);
        // Back from the list: the 3D view highlights the list's marker.
        w.markerDock()->selectMarker(start);
        QTRY_COMPARE(dock->selectedMarker(), start);
        // A step in the 3D view moves the plots' cursor.
        view->setFocus();
        QTest::keyClick(view, Qt::Key_Right);
        QTRY_COMPARE(w.tracePlot()->cursorFrame(), std::int64_t(1201));
        // A drag along the missing strip scrubs the plots' cursor, and the 3D frame with it.
        QWidget* plotWidget = w.tracePlot()->plotWidget();
        const QRect strip = w.tracePlot()->stripRect();
        QVERIFY(strip.width() > 100);
        const QPoint from(strip.left() + strip.width() / 4, strip.center().y());
        const QPoint to(strip.left() + 3 * strip.width() / 4, strip.center().y());
        QTest::mousePress(plotWidget, Qt::LeftButton, {}, from);
        const qint64 atPress = dock->currentFrame();
        QCOMPARE(w.tracePlot()->cursorFrame(), atPress);
        QMouseEvent move(QEvent::MouseMove, QPointF(to), plotWidget->mapToGlobal(QPointF(to)), Qt::NoButton,
            Qt::LeftButton, Qt::NoModifier);
        QApplication::sendEvent(plotWidget, &move);
        QTest::mouseRelease(plotWidget, Qt::LeftButton, {}, to);
        QVERIFY2(dock->currentFrame() > atPress + 100,
            qPrintable(QStringLiteral("%1 -> %2").arg(atPress).arg(dock->currentFrame())));
        QCOMPARE(w.tracePlot()->cursorFrame(), dock->currentFrame());
        // Selecting a gap puts the 3D view at the gap's first frame.
        const auto gaps = findGaps(t);
        QVERIFY(!gaps.empty());
        w.selectGap(gaps.back().marker, gaps.back().range);
        QCOMPARE(dock->currentFrame(), gaps.back().range.begin);
        QCOMPARE(dock->selectedMarker(), static_cast<int>(gaps.back().marker));
    }

    void gapTableSaysWhenThereAreNoGaps()
    {
        MainWindow w;
        w.setInteractive(false);
        w.resize(1300, 850);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        Trial t = test::makeHelix(200, 2);
        test::punch(t, 1, 50, 60);
        w.document()->setTrial(std::move(t), QStringLiteral("synthetic"));
        auto* label = w.gapDock()->findChild<QLabel*>(QStringLiteral("noGapsLabel"));
        QVERIFY(label);
        QCOMPARE(w.currentMarker(), 1); // the marker with a gap
        QVERIFY(!label->isVisible());
        // Marker 0 (clicked in the list) has none.
        const QModelIndex first = w.markerView()->model()->index(0, 0);
        QTest::mouseClick(w.markerView()->viewport(), Qt::LeftButton, {}, w.markerView()->visualRect(first).center());
        QCOMPARE(w.currentMarker(), 0);
        QTRY_VERIFY(label->isVisible());
        QVERIFY2(label->text().contains(QStringLiteral("has no gaps")), qPrintable(label->text()));
        // A complete trial, all markers: the trial has none.
        w.document()->setTrial(test::makeHelix(200, 2), QStringLiteral("complete"));
        w.action(QStringLiteral("actionAllGaps"))->trigger();
        QTRY_COMPARE(label->text(), QStringLiteral("The trial has no gaps."));
        QVERIFY(label->isVisible());
    }

    void completeSampleHasNoGaps()
    {
        MainWindow w;
        w.setInteractive(false);
        QString msg;
        QVERIFY2(load(w, samplePath("PiG_Motion-FlatFoot-Hole.c3d"), &msg), qPrintable(msg));
        QCOMPARE(w.document()->trial().frameCount(), std::size_t(320));
        QCOMPARE(w.document()->trial().firstFrame, std::int64_t(143));
        // The 35 physical markers are complete (PROVENANCE.md); their rows show no gaps.
        const int lbhd = w.document()->trial().findMarker("LBHD");
        QVERIFY(lbhd >= 0);
        QCOMPARE(w.markerModel()->summary(lbhd).gapCount, std::size_t(0));
        // Its 10 gait events (PROVENANCE.md) are drawn as lines on each of the three plots.
        QCOMPARE(w.document()->trial().events.size(), std::size_t(10));
        QCOMPARE(w.tracePlot()->eventLineCount(), 30);
        // Plug-in Gait model outputs stand apart from the measured markers.
        const int lkneeAngles = w.document()->trial().findMarker("LKneeAngles");
        QVERIFY(lkneeAngles >= 0);
        QVERIFY(w.markerModel()->index(lkneeAngles, 0).data(Qt::FontRole).value<QFont>().italic());
        QVERIFY(!w.markerModel()->index(lbhd, 0).data(Qt::FontRole).value<QFont>().italic());
    }

    void brokenFileGivesPlainError()
    {
        QTemporaryDir dir;
        const QString bad = dir.filePath(QStringLiteral("broken.c3d"));
        {
            QFile f(bad);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write(QByteArray("\x02\x50garbage", 9));
        }
        MainWindow w;
        w.setInteractive(false);
        Trial t = test::makeHelix(50, 1);
        w.document()->setTrial(t, QStringLiteral("kept"));
        QString msg;
        QVERIFY(!load(w, bad, &msg));
        QVERIFY2(msg.contains(QStringLiteral("broken.c3d")), qPrintable(msg));
        // The open document is untouched by the failed load.
        QCOMPARE(w.document()->path(), QStringLiteral("kept"));
        QCOMPARE(w.document()->trial().frameCount(), std::size_t(50));
    }

    void failedOpenErrorBoxCanBeClosed()
    {
        // Issue 12, defect 1: with a trial open, a file that cannot be read gives an error box
        // that Enter closes; the "Reading..." progress dialog never comes back over it.
        QTemporaryDir dir;
        const QString bad = dir.filePath(QStringLiteral("empty.c3d"));
        {
            QFile f(bad);
            QVERIFY(f.open(QIODevice::WriteOnly));
        }
        MainWindow w;
        w.setInteractive(false);
        w.resize(1300, 850);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QString msg;
        QVERIFY2(load(w, samplePath("561xxa01_anonym.C3D"), &msg), qPrintable(msg));
        w.setInteractive(true);

        QPointer<QMessageBox> box; // null again once the box is gone
        bool shown = false;
        QElapsedTimer sinceShown;
        QString onTop; // what Enter went to, when not the box
        bool pressed = false;
        bool forced = false; // Enter did not close it; the test did
        QTimer poll;
        poll.setInterval(50);
        connect(&poll, &QTimer::timeout, &w, [&] {
            QWidget* modal = QApplication::activeModalWidget();
            if (!shown) {
                for (QWidget* top : QApplication::topLevelWidgets())
                    if (auto* b = qobject_cast<QMessageBox*>(top); b && b->isVisible()) {
                        box = b;
                        shown = true;
                        sinceShown.start();
                        b->activateWindow(); // as the window system does for a new box
                    }
                return;
            }
            if (!pressed && !box) {
                poll.stop(); // closed before Enter: "pressed" stays false
                return;
            }
            if (!pressed) {
                // Past the progress dialog's 400 ms, as a user reading the message would be.
                if (sinceShown.elapsed() < 900)
                    return;
                // Enter goes to the window on top, as it would for the user.
                QWidget* top = modal != box ? modal : nullptr;
                for (QWidget* t : QApplication::topLevelWidgets())
                    if (qobject_cast<QProgressDialog*>(t) && t->isVisible())
                        top = t;
                if (top)
                    onTop = QString::fromLatin1(top->metaObject()->className());
                QWidget* focus = QApplication::focusWidget();
                QTest::keyClick(top ? top : focus && box->isAncestorOf(focus) ? focus : box.data(), Qt::Key_Return);
                pressed = true;
                sinceShown.restart();
                return;
            }
            if (box && box->isVisible() && sinceShown.elapsed() > 1000) {
                // Enter did not close it: close everything so the test ends (and fails).
                forced = true;
                poll.stop();
                for (QWidget* t : QApplication::topLevelWidgets())
                    if (qobject_cast<QProgressDialog*>(t))
                        t->hide();
                box->done(QMessageBox::Ok);
            }
        });
        poll.start();
        QSignalSpy finished(&w, &MainWindow::loadFinished);
        QVERIFY(w.openFile(bad));
        QVERIFY(finished.wait(30000));
        poll.stop();
        QVERIFY2(shown, qPrintable(QStringLiteral("no error box was shown; ") + finished.first().at(1).toString()));
        QVERIFY2(onTop.isEmpty(), qPrintable(QStringLiteral("%1 was over the error box").arg(onTop)));
        QVERIFY2(pressed, "Enter was never pressed");
        QVERIFY2(!forced && !box, "Enter did not close the error box");
        QVERIFY(!finished.first().at(0).toBool());
        QCOMPARE(w.document()->trial().markers.size(), std::size_t(34)); // the open trial is kept
    }

    void singleKeyShortcutsWorkAfterOpen()
    {
        // Issue 12, defect 2: N, P, F, Space ... work wherever the focus is after an open; the
        // marker filter does not take the focus, Esc leaves it.
        MainWindow w;
        w.setInteractive(false);
        w.setMethod(QStringLiteral("linear"));
        w.resize(1500, 950);
        w.show();
        QVERIFY(QTest::qWaitForWindowActive(&w));
        QString msg;
        QVERIFY2(load(w, samplePath("walkingOptiTrack.c3d"), &msg), qPrintable(msg));
        QLineEdit* filter = w.markerDock()->filter();
        const int markers = w.markerModel()->rowCount();
        QVERIFY(!filter->hasFocus());
        QVERIFY(!w.fillController()->hasGap());

        press(w, Qt::Key_N);
        QVERIFY2(filter->text().isEmpty(), qPrintable(filter->text()));
        QCOMPARE(w.markerDock()->proxy()->rowCount(), markers);
        QVERIFY(w.fillController()->hasGap());
        const FrameRange first = w.fillController()->gap();
        const std::size_t firstMarker = w.fillController()->gapMarker();
        press(w, Qt::Key_N);
        QVERIFY(w.fillController()->gap() != first || w.fillController()->gapMarker() != firstMarker);
        press(w, Qt::Key_P);
        QCOMPARE(w.fillController()->gap(), first);
        QCOMPARE(w.fillController()->gapMarker(), firstMarker);
        press(w, Qt::Key_F); // the whole trial in view
        auto [lo, hi] = w.tracePlot()->visibleFrames();
        QVERIFY(lo <= 0 && hi >= static_cast<double>(w.document()->trial().frameCount()) - 1);
        // Space applies the preview of an interior gap.
        w.selectGap(6, { 873, 923 });
        QVERIFY(w.fillController()->preview());
        press(w, Qt::Key_Space);
        QCOMPARE(w.document()->undoStack()->count(), 1);
        QCOMPARE(filter->text(), QString());

        // Typing in the filter filters; Esc leaves it and the shortcuts work again.
        QTest::mouseClick(filter, Qt::LeftButton);
        QVERIFY(filter->hasFocus());
        QTest::keyClicks(filter, QStringLiteral("L"));
        QCOMPARE(filter->text(), QStringLiteral("L"));
        press(w, Qt::Key_Escape);
        QVERIFY(!filter->hasFocus());
        const FrameRange before = w.fillController()->gap();
        press(w, Qt::Key_N);
        QVERIFY(w.fillController()->gap() != before);
        QVERIFY(filter->text() == QStringLiteral("L") || filter->text().isEmpty());
    }

    void staleStateResetOnNewTrialAndUndo()
    {
        // Issue 12, defect 7: nothing of the previous trial or of an undone fill stays on screen.
        MainWindow w;
        w.setInteractive(false);
        w.setMethod(QStringLiteral("linear"));
        w.resize(1300, 850);
        w.show();
        QVERIFY(QTest::qWaitForWindowActive(&w));
        Trial t = test::makeHelix(300, 2);
        test::punch(t, 0, 50, 60);
        test::punch(t, 0, 100, 160);
        test::punch(t, 1, 200, 205);
        w.document()->setTrial(t, QStringLiteral("first"));
        auto* cursor = w.findChild<QLabel*>(QStringLiteral("cursorLabel"));
        QVERIFY(cursor);
        QWidget* plot = w.tracePlot()->plotWidget();
        QTRY_VERIFY(plot->rect().contains(w.tracePlot()->pixelOf(250, 0)));
        QTest::mouseMove(plot, w.tracePlot()->pixelOf(250, 0));
        QTRY_VERIFY2(cursor->text().startsWith(QStringLiteral("frame")), qPrintable(cursor->text()));
        // Another trial: no frame of the old one in the status bar.
        w.document()->setTrial(test::makeHelix(100, 1), QStringLiteral("second"));
        QVERIFY2(cursor->text().isEmpty(), qPrintable(cursor->text()));

        // Undo of a fill: the status bar no longer says it was filled.
        w.document()->setTrial(t, QStringLiteral("first"));
        w.selectGap(0, { 50, 60 });
        QTRY_VERIFY(!w.fillController()->isComputing()); // auto's own answer, not a stand-in
        QVERIFY(w.applyPreview());
        QVERIFY(w.statusBar()->currentMessage().startsWith(QStringLiteral("Filled")));
        press(w, Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(w.document()->undoStack()->index(), 0);
        QVERIFY2(!w.statusBar()->currentMessage().startsWith(QStringLiteral("Filled")),
            qPrintable(w.statusBar()->currentMessage()));
        QVERIFY(!w.lastMessage().startsWith(QStringLiteral("Filled")));

        // Undo of a batch fill: its summary and its refusal notes go with it.
        w.setMaxGap(20);
        w.fillAll(FillScope::Trial);
        QVERIFY(!w.batchSummary().isEmpty());
        QVERIFY(!w.document()->refusal(0, { 100, 160 }).isEmpty());
        press(w, Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(w.document()->undoStack()->index(), 0);
        QVERIFY2(w.batchSummary().isEmpty(), qPrintable(w.batchSummary()));
        QVERIFY(w.document()->refusal(0, { 100, 160 }).isEmpty());
        QVERIFY(!w.document()->trial().markers[0].traj.isValid(55));
    }
    void riskyApplyAsksOnceAndNavigationSkipsEndGaps()
    {
        // Issue 12, friction 1: Space on a gap the batch fill would refuse (longer than Max gap,
        // or touching an end) asks first, with "Don't ask again"; N and P pass end gaps by.
        QSettings().remove(QStringLiteral("fill/askBeforeRiskyApply"));
        QSettings().remove(QStringLiteral("navigation/skipEndGaps"));
        MainWindow w;
        w.setMethod(QStringLiteral("linear"));
        w.setMaxGap(25);
        w.resize(1300, 850);
        w.show();
        QVERIFY(QTest::qWaitForWindowActive(&w));
        Trial t = test::makeHelix(400, 3);
        test::punch(t, 0, 100, 160); // 60 frames: longer than Max gap
        test::punch(t, 1, 50, 90);
        test::punch(t, 1, 200, 210);
        test::punch(t, 2, 0, 30); // touches the start
        test::punch(t, 2, 300, 340);
        w.document()->setTrial(std::move(t), QStringLiteral("synthetic"));

        // Answer the box the way a user would, from inside its event loop.
        int boxes = 0;
        bool answerApply = false;
        bool answerDontAsk = false;
        QString boxText;
        QTimer poll;
        poll.setInterval(20);
        connect(&poll, &QTimer::timeout, this, [&] {
            auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
            if (!box || !box->isVisible())
                return;
            ++boxes;
            boxText = box->text();
            if (answerDontAsk && box->checkBox())
                QTest::mouseClick(box->checkBox(), Qt::LeftButton);
            const auto role = answerApply ? QMessageBox::AcceptRole : QMessageBox::RejectRole;
            for (QAbstractButton* b : box->buttons())
                if (box->buttonRole(b) == role) {
                    QTest::mouseClick(b, Qt::LeftButton);
                    return;
                }
            box->reject();
        });
        poll.start();
        QUndoStack* undo = w.document()->undoStack();

        w.selectGap(0, { 100, 160 });
        QTRY_VERIFY(w.fillController()->preview());
        press(w, Qt::Key_Space); // Cancel: nothing filled
        QCOMPARE(boxes, 1);
        QVERIFY2(boxText.contains(QStringLiteral("Max gap")), qPrintable(boxText));
        QCOMPARE(undo->count(), 0);
        answerApply = true;
        answerDontAsk = true;
        w.activateWindow(); // the offscreen platform does not give the focus back after a box
        QVERIFY(QTest::qWaitForWindowActive(&w));
        press(w, Qt::Key_Space); // Apply, and don't ask again
        QCOMPARE(boxes, 2);
        QCOMPARE(undo->count(), 1);
        QCOMPARE(QSettings().value(QStringLiteral("fill/askBeforeRiskyApply")).toBool(), false);
        w.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&w));
        w.selectGap(2, { 300, 340 });
        QTRY_VERIFY(w.fillController()->preview());
        press(w, Qt::Key_Space); // remembered: applied without a box
        QCOMPARE(boxes, 2);
        QCOMPARE(undo->count(), 2);
        poll.stop();

        // Not interactive: the settable answer decides, and is asked once per Apply.
        QSettings().remove(QStringLiteral("fill/askBeforeRiskyApply"));
        w.setInteractive(false);
        int asked = 0;
        w.setRiskyApplyAnswer([&] {
            ++asked;
            return false;
        });
        w.selectGap(1, { 50, 90 });
        QTRY_VERIFY(w.fillController()->preview());
        press(w, Qt::Key_Space);
        QCOMPARE(asked, 1);
        QCOMPARE(undo->count(), 2);
        w.selectGap(1, { 200, 210 }); // a short interior gap: no question
        QTRY_VERIFY(w.fillController()->preview());
        press(w, Qt::Key_Space);
        QCOMPARE(asked, 1);
        QCOMPARE(undo->count(), 3);

        // N passes the start gap of marker 2 by; P comes back.
        while (undo->canUndo())
            undo->undo();
        w.selectGap(1, { 50, 90 });
        press(w, Qt::Key_N);
        QCOMPARE(w.fillController()->gapMarker(), std::size_t(1));
        QCOMPARE(w.fillController()->gap(), (FrameRange { 200, 210 }));
        press(w, Qt::Key_N);
        QCOMPARE(w.fillController()->gapMarker(), std::size_t(2));
        QCOMPARE(w.fillController()->gap(), (FrameRange { 300, 340 }));
        press(w, Qt::Key_P);
        QCOMPARE(w.fillController()->gap(), (FrameRange { 200, 210 }));
        // The setting lets N visit end gaps again.
        QSettings().setValue(QStringLiteral("navigation/skipEndGaps"), false);
        press(w, Qt::Key_N);
        QCOMPARE(w.fillController()->gapMarker(), std::size_t(2));
        QCOMPARE(w.fillController()->gap(), (FrameRange { 0, 30 }));
        QSettings().remove(QStringLiteral("navigation/skipEndGaps"));
    }
    void toolBarButtonsStayPutAsUndoTextGrows()
    {
        // Issue 12, friction 5: the tool bar's buttons keep their place when the Undo text grows.
        MainWindow w;
        w.setInteractive(false);
        w.resize(1300, 850);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        w.document()->setTrial(test::makeHelix(200, 2), QStringLiteral("synthetic"));
        auto* bar = w.findChild<QToolBar*>(QStringLiteral("mainToolBar"));
        QVERIFY(bar);
        auto positions = [bar] {
            QCoreApplication::sendPostedEvents(nullptr, QEvent::LayoutRequest);
            bar->layout()->activate();
            QList<int> xs;
            for (QAction* a : bar->actions())
                if (QWidget* b = bar->widgetForAction(a); b && b->isVisible())
                    xs << b->x() + b->width();
            return xs;
        };
        const QList<int> before = positions();
        QVERIFY(before.size() >= 8);
        w.document()->undoStack()->push(new QUndoCommand(QStringLiteral("Fill 270 gaps (auto) of 41 markers")));
        QVERIFY(w.action(QStringLiteral("actionUndo"))->text().contains(QStringLiteral("270 gaps")));
        QCOMPARE(positions(), before);
        // The full text is still there: the Edit menu's action and the button's tool tip.
        QToolButton* undoButton = nullptr;
        for (QAction* a : bar->actions())
            if (a->text() == QStringLiteral("Undo") || a->text().contains(QStringLiteral("270")))
                undoButton = qobject_cast<QToolButton*>(bar->widgetForAction(a));
        QVERIFY(undoButton);
        QVERIFY(undoButton->isEnabled());
        QVERIFY2(undoButton->toolTip().contains(QStringLiteral("270 gaps")), qPrintable(undoButton->toolTip()));
        QTest::mouseClick(undoButton, Qt::LeftButton); // the short button still undoes
        QCOMPARE(w.document()->undoStack()->index(), 0);
        QCOMPARE(positions(), before);
    }
    void openSelectsTheMarkerMostWorthFilling()
    {
        // Issue 12, friction 4: a new trial starts on the physical marker with the most
        // fillable missing frames; never-seen points and model outputs are hidden behind a
        // toggle; the list sorts by any column; the all-gaps list leaves never-seen points out.
        MainWindow w;
        w.setInteractive(false);
        w.resize(1300, 850);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        Trial t = test::makeHelix(300, 5);
        test::punch(t, 0, 0, 120); // the first in file order, but an end gap
        test::punch(t, 1, 40, 50);
        test::punch(t, 2, 100, 160); // the most fillable frames
        test::punch(t, 3, 0, 300); // never seen
        test::punch(t, 4, 50, 250); // a model output
        t.markers[4].role = PointRole::ModelOutput;
        w.document()->setTrial(std::move(t), QStringLiteral("synthetic"));
        QCOMPARE(w.currentMarker(), 2);

        QSortFilterProxyModel* proxy = w.markerDock()->proxy();
        auto listed = [proxy] {
            QList<int> rows;
            for (int r = 0; r < proxy->rowCount(); ++r)
                rows << proxy->mapToSource(proxy->index(r, 0)).row();
            return rows;
        };
        QCOMPARE(listed(), (QList<int> { 0, 1, 2 }));
        auto* toggle = w.markerDock()->findChild<QCheckBox*>(QStringLiteral("showAllPoints"));
        QVERIFY(toggle);
        QVERIFY(!toggle->isChecked());
        QTest::mouseClick(toggle, Qt::LeftButton, {}, QPoint(10, toggle->height() / 2)); // on its box
        QCOMPARE(listed().size(), 5);
        QCOMPARE(w.currentMarker(), 2); // the selection stays
        QTest::mouseClick(toggle, Qt::LeftButton, {}, QPoint(10, toggle->height() / 2)); // on its box
        QCOMPARE(listed().size(), 3);

        // A click on the Missing header sorts by it (twice: the other way round).
        QHeaderView* header = w.markerView()->horizontalHeader();
        const int x = header->sectionViewportPosition(MarkerListModel::Missing) + 5;
        QTest::mouseClick(header->viewport(), Qt::LeftButton, {}, QPoint(x, header->height() / 2));
        const QList<int> once = listed();
        QTest::mouseClick(header->viewport(), Qt::LeftButton, {}, QPoint(x, header->height() / 2));
        const QList<int> twice = listed();
        QCOMPARE(once.size(), 3);
        QVERIFY(once == (QList<int> { 1, 2, 0 }) || once == (QList<int> { 0, 2, 1 }));
        QCOMPARE(twice, (QList<int>(once.rbegin(), once.rend())));

        // Gaps of all markers: none of the never-seen point.
        w.gapDock()->setShowAllGaps(true);
        for (int r = 0; r < w.gapModel()->rowCount(); ++r)
            QVERIFY(w.gapModel()->row(r).marker != 3);
        QVERIFY(w.gapModel()->rowCount() >= 4);
    }
    void sidePanelsWidenAgainWhenTheWindowGrows()
    {
        // Issue 12, defect 6: shrink to 1024x700, grow to 1600x1000: the left docks widen again.
        MainWindow w;
        w.setInteractive(false);
        w.resize(1600, 1000);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QString msg;
        QVERIFY2(load(w, samplePath("walkingOptiTrack.c3d"), &msg), qPrintable(msg));
        QTRY_VERIFY(w.markerDock()->width() > 250);
        const int wide = w.markerDock()->width();
        w.resize(1024, 700);
        // Small: the side docks give way, the plots keep at least about half of the width.
        QTRY_VERIFY(w.markerDock()->width() < wide && w.tracePlot()->width() >= 480);
        const int small = w.markerDock()->width();
        w.resize(1600, 1000);
        // Every column of the marker list shows again (the dock is not left at its small width).
        QTableView* v = w.markerView();
        QTRY_VERIFY2(w.markerDock()->width() > small + 100 && v->horizontalHeader()->length() <= v->viewport()->width(),
            qPrintable(QStringLiteral("dock %1 (small %2), header %3 > %4")
                           .arg(w.markerDock()->width())
                           .arg(small)
                           .arg(v->horizontalHeader()->length())
                           .arg(v->viewport()->width())));
    }
};

QTEST_MAIN(MainWindowTest)
#include "main_window_test.moc"
