// SPDX-License-Identifier: GPL-3.0-or-later
// The auto method in the editor: a provisional preview at once, auto's answer from a worker,
// apply while computing, the error band, point roles and the donor context menu.
#include "document.h"
#include "fill/fill_controller.h"
#include "main_window.h"
#include "models/marker_list_model.h"
#include "plot/trace_plot_widget.h"
#include "trial_builders.h"
#include "ui_test_support.h"

#include <trajfill/fill/fill_method.h>
#include <trajfill/io/formats.h>

#include <QAction>
#include <QApplication>
#include <QContextMenuEvent>
#include <QElapsedTimer>
#include <QMenu>
#include <QSortFilterProxyModel>
#include <QTableView>
#include <QThreadPool>
#include <QTimer>
#include <QUndoStack>
#include <QtTest>

#include <cmath>

using namespace trajfill;
using namespace trajfill::ui;

namespace {

QString samplePath(const char* name)
{
    return QStringLiteral(TRAJFILL_SAMPLES_DIR "/") + QLatin1String(name);
}

/// Five markers of one rigid body that turns and moves: rigid-body fills a gap of any of them.
Trial rigidCluster(std::size_t frames = 600)
{
    static const double offsets[5][3] = { { 0, 0, 0 }, { 60, 0, 0 }, { 0, 50, 0 }, { 0, 0, 40 }, { 30, 30, 30 } };
    Trial t = test::makeTrial(frames, { "A", "B", "C", "D", "E" }, [](std::size_t m, std::size_t i) {
        const double s = static_cast<double>(i) * 0.02;
        const double a = 0.8 * std::sin(s);
        const double* o = offsets[m];
        const double x = std::cos(a) * o[0] - std::sin(a) * o[1];
        const double y = std::sin(a) * o[0] + std::cos(a) * o[1];
        return std::array<double, 3> { 200 * std::cos(0.5 * s) + x, 150 * std::sin(s) + y,
            900 + 20 * std::sin(1.7 * s) + o[2] };
    });
    test::punch(t, 0, 300, 340);
    test::punch(t, 1, 100, 120);
    return t;
}

bool startsWithProvisional(const FillOutcome* p)
{
    return p && QString::fromStdString(p->note).startsWith(QStringLiteral("provisional ("));
}

/// Wait until every worker (QtConcurrent's global pool) is done and its answer has been
/// delivered: a dropped request must be seen to arrive and not be applied, not just waited for.
void settleWorkers()
{
    QTRY_VERIFY_WITH_TIMEOUT(QThreadPool::globalInstance()->activeThreadCount() == 0, 30000);
    QCoreApplication::sendPostedEvents();
    QCoreApplication::processEvents();
}

/// Open the marker list's context menu at this row (a real context-menu event on the view's
/// viewport) and trigger the named action from the keyboard.
bool chooseFromMarkerMenu(QTableView* view, int proxyRow, const char* actionName)
{
    const QModelIndex pi = view->model()->index(proxyRow, 0);
    view->scrollTo(pi);
    const QPoint pos = view->visualRect(pi).center();
    bool chosen = false;
    QTimer::singleShot(0, view, [&] {
        auto* menu = qobject_cast<QMenu*>(QApplication::activePopupWidget());
        if (!menu)
            return;
        auto* a = menu->findChild<QAction*>(QLatin1String(actionName));
        if (!a) {
            menu->close();
            return;
        }
        menu->setActiveAction(a);
        QTest::keyClick(menu, Qt::Key_Return);
        chosen = true;
    });
    QContextMenuEvent event(QContextMenuEvent::Mouse, pos, view->viewport()->mapToGlobal(pos));
    QApplication::sendEvent(view->viewport(), &event);
    return chosen;
}

} // namespace

class AutoPreviewTest : public QObject
{
    Q_OBJECT
private slots:
    void initTestCase() { test::isolateSettings(); }

    void provisionalThenAuto()
    {
        Document doc;
        doc.setTrial(rigidCluster(), QStringLiteral("synthetic"));
        FillController fill(&doc);
        fill.setMethod(QStringLiteral("auto"));
        QSignalSpy spy(&fill, &FillController::previewChanged);
        fill.setGap(0, { 300, 340 });
        // At once, before any event is processed: a fast method's fill, marked provisional.
        QVERIFY(fill.isComputing());
        QVERIFY(fill.isProvisional());
        QVERIFY(fill.preview());
        QVERIFY2(startsWithProvisional(fill.preview()), fill.preview()->note.c_str());
        QCOMPARE(QString::fromStdString(fill.preview()->chosenMethod), QStringLiteral("rigid-body"));
        QVERIFY(!fill.preview()->estimate);
        QCOMPARE(fill.preview()->patch.range, (FrameRange { 300, 340 }));
        QCOMPARE(spy.count(), 1);
        // Then auto's answer replaces it.
        QTRY_VERIFY_WITH_TIMEOUT(!fill.isComputing(), 30000);
        QVERIFY(!fill.isProvisional());
        QVERIFY2(fill.preview(), qPrintable(fill.refusal()));
        QVERIFY2(!startsWithProvisional(fill.preview()), fill.preview()->note.c_str());
        QVERIFY(fill.preview()->estimate.has_value());
        QVERIFY(fill.preview()->estimate->tests > 0);
        QCOMPARE(spy.count(), 2);

        // A gap rigid-body cannot fill (no donors): cubic-spline stands in.
        Trial single = test::makeHelix(300, 1);
        test::punch(single, 0, 100, 110);
        doc.setTrial(std::move(single), QStringLiteral("one marker"));
        fill.setGap(0, { 100, 110 });
        QVERIFY(fill.isProvisional());
        QVERIFY(fill.preview());
        QCOMPARE(QString::fromStdString(fill.preview()->chosenMethod), QStringLiteral("cubic-spline"));
        QTRY_VERIFY_WITH_TIMEOUT(!fill.isComputing(), 30000);
        QVERIFY(!fill.isProvisional());
    }

    void applyWhileComputingAppliesAuto()
    {
        Document doc;
        doc.setTrial(rigidCluster(), QStringLiteral("synthetic"));
        // What auto gives on this gap, computed directly.
        const FillMethod* autoMethod = builtinFillMethods().find("auto");
        QVERIFY(autoMethod);
        FillRequest req;
        req.trial = &doc.trial();
        req.marker = 0;
        req.gap = { 300, 340 };
        Result<FillOutcome> expected = autoMethod->fill(req);
        QVERIFY(expected.ok());

        FillController fill(&doc);
        fill.setMethod(QStringLiteral("auto"));
        QSignalSpy applied(&fill, &FillController::previewApplied);
        fill.setGap(0, { 300, 340 });
        QVERIFY(fill.isProvisional());
        QVERIFY(fill.applyPreview()); // accepted, not applied yet
        QVERIFY(fill.isApplyPending());
        QCOMPARE(doc.undoStack()->count(), 0);
        QVERIFY(!doc.trial().markers[0].traj.isValid(320));
        QTRY_COMPARE_WITH_TIMEOUT(doc.undoStack()->count(), 1, 30000);
        QCOMPARE(applied.count(), 1);
        QVERIFY(!fill.isApplyPending());
        QVERIFY(!fill.hasGap());
        const Trajectory& tr = doc.trial().markers[0].traj;
        const TrajectoryPatch& want = expected.value().patch;
        for (std::size_t k = 0; k < want.x.size(); ++k) {
            QVERIFY(tr.isValid(300 + static_cast<std::int64_t>(k)));
            QCOMPARE(tr.x[300 + k], want.x[k]);
            QCOMPARE(tr.z[300 + k], want.z[k]);
        }
        // The record names auto's choice and carries its estimate.
        const FillRecord& rec = doc.trial().fills.back();
        QCOMPARE(rec.method, expected.value().chosenMethod);
        QVERIFY2(rec.note.rfind("provisional", 0) != 0, rec.note.c_str());
        QVERIFY(expected.value().estimate);
        QCOMPARE(rec.estimatedErrorMm, expected.value().estimate->meanMm);
        QCOMPARE(rec.estimatedErrorSdMm, expected.value().estimate->sdMm);
        QCOMPARE(rec.estimateTests, expected.value().estimate->tests);
        QVERIFY(rec.estimateTests > 0);
    }

    void pendingApplyDroppedWhenTheGapChanges()
    {
        Document doc;
        doc.setTrial(rigidCluster(), QStringLiteral("synthetic"));
        FillController fill(&doc);
        fill.setMethod(QStringLiteral("auto"));
        fill.setGap(0, { 300, 340 });
        QVERIFY(fill.applyPreview());
        QVERIFY(fill.isApplyPending());
        fill.setGap(1, { 100, 120 }); // another gap: the request is dropped
        QVERIFY(!fill.isApplyPending());
        QTRY_VERIFY_WITH_TIMEOUT(!fill.isComputing(), 30000);
        settleWorkers();
        QCOMPARE(doc.undoStack()->count(), 0);
        QVERIFY(fill.preview());

        // The same for a change of method.
        fill.setGap(0, { 300, 340 });
        QVERIFY(fill.applyPreview());
        fill.setMethod(QStringLiteral("linear"));
        QVERIFY(!fill.isApplyPending());
        settleWorkers(); // the dropped auto request's answer has arrived, and is not applied
        QCOMPARE(doc.undoStack()->count(), 0);

        // A synchronous method applies at once.
        QVERIFY(fill.applyPreview());
        QCOMPARE(doc.undoStack()->count(), 1);
        QCOMPARE(doc.trial().fills.back().estimateTests, 0);
    }

    void errorBandFollowsTheEstimate()
    {
        Document doc;
        Trial t = test::makeHelix(200, 1);
        test::punch(t, 0, 80, 100);
        doc.setTrial(std::move(t), QStringLiteral("synthetic"));
        TracePlotWidget plot(&doc);
        plot.resize(800, 600);
        plot.setMarker(0);
        FillOutcome o;
        o.patch = TrajectoryPatch::filled(
            0, { 80, 100 }, std::vector<double>(20, 1.0), std::vector<double>(20, 2.0), std::vector<double>(20, 3.0));
        plot.setPreview(&o); // no estimate: no band
        QCOMPARE(plot.previewPointCount(), 22);
        QCOMPARE(plot.errorBandPointCount(), 0);
        QCOMPARE(plot.errorBandHalfWidth(), 0.0);

        o.estimate = FillEstimate { 2.5, 0.7, 6, {} };
        plot.setPreview(&o);
        QCOMPARE(plot.errorBandPointCount(), 20);
        QCOMPARE(plot.errorBandHalfWidth(), 2.5); // the trial is in mm

        plot.setPreview(nullptr); // the band goes with the preview
        QCOMPARE(plot.errorBandPointCount(), 0);
        QCOMPARE(plot.errorBandHalfWidth(), 0.0);

        QCOMPARE(TracePlotWidget::mmToUnits(2.5, "m"), 0.0025);
        QCOMPARE(TracePlotWidget::mmToUnits(2.5, "cm"), 0.25);
        QCOMPARE(TracePlotWidget::mmToUnits(2.5, "mm"), 2.5);
    }

    void autoPreviewInTheWindowShowsProvisionalThenBand()
    {
        MainWindow w;
        w.setInteractive(false);
        w.resize(1300, 850);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        w.setMethod(QStringLiteral("auto"));
        w.document()->setTrial(rigidCluster(), QStringLiteral("synthetic.c3d"));
        QElapsedTimer timer;
        timer.start();
        w.selectGap(0, { 300, 340 });
        const double firstMs = static_cast<double>(timer.nsecsElapsed()) / 1e6;
        QVERIFY(w.fillController()->isProvisional());
        QVERIFY(w.tracePlot()->previewPointCount() > 0); // drawn at once
        QCOMPARE(w.tracePlot()->errorBandPointCount(), 0); // the stand-in has no estimate
        QVERIFY2(w.previewText().contains(QStringLiteral("provisional")), qPrintable(w.previewText()));
        qInfo("first preview after %.1f ms", firstMs);
        QTRY_VERIFY_WITH_TIMEOUT(!w.fillController()->isComputing(), 30000);
        QVERIFY(!w.previewText().contains(QStringLiteral("provisional")));
        QCOMPARE(w.tracePlot()->errorBandPointCount(), 40);
        QVERIFY(w.tracePlot()->errorBandHalfWidth() > 0.0);
    }

    void spaceWhileAutoMeasuresSaysSoThenFilled()
    {
        MainWindow w;
        w.setInteractive(false);
        w.resize(1300, 850);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        w.setMethod(QStringLiteral("auto"));
        w.document()->setTrial(rigidCluster(), QStringLiteral("synthetic.c3d"));
        w.selectGap(0, { 300, 340 });
        QVERIFY(w.fillController()->isComputing());
        QVERIFY(w.applyPreview()); // as Space does, while auto still measures
        QVERIFY2(w.lastMessage().contains(QStringLiteral("as soon as it is measured")), qPrintable(w.lastMessage()));
        QVERIFY(!w.lastMessage().startsWith(QStringLiteral("Filled")));
        QTRY_VERIFY_WITH_TIMEOUT(w.lastMessage().startsWith(QStringLiteral("Filled")), 30000);
        QVERIFY(w.document()->trial().markers[0].traj.isValid(320));
    }

    void roleColumnAndDonorMenu()
    {
        MainWindow w;
        w.setInteractive(false);
        w.resize(1300, 850);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QSignalSpy loaded(&w, &MainWindow::loadFinished);
        QVERIFY(w.openFile(samplePath("PiG_Motion-FlatFoot-Hole.c3d")));
        QVERIFY(loaded.wait(60000));
        QVERIFY2(loaded.first().at(0).toBool(), qPrintable(loaded.first().at(1).toString()));
        const Trial& t = w.document()->trial();
        const int lfeo = t.findMarker("LFEO");
        const int lbhd = t.findMarker("LBHD");
        QVERIFY(lfeo >= 0 && lbhd >= 0);
        MarkerListModel* model = w.markerModel();
        QCOMPARE(model->headerData(MarkerListModel::Role, Qt::Horizontal).toString(), QStringLiteral("Role"));
        QCOMPARE(model->index(lfeo, MarkerListModel::Role).data().toString(), QStringLiteral("virtual"));
        QCOMPARE(model->index(lbhd, MarkerListModel::Role).data().toString(), QString()); // plain markers stay quiet
        const QString tip = model->index(lfeo, MarkerListModel::Label).data(Qt::ToolTipRole).toString();
        QVERIFY2(tip.contains(QStringLiteral(
                     "irtual point (computed from other markers): never used as a donor unless included")),
            qPrintable(tip));
        QVERIFY(model->index(lfeo, MarkerListModel::Label).data(Qt::FontRole).value<QFont>().italic());
        QVERIFY(!model->index(lbhd, MarkerListModel::Label).data(Qt::FontRole).value<QFont>().italic());

        // Sortable: sorted by role, the plain markers (empty role) come first.
        QTableView* view = w.markerView();
        view->sortByColumn(MarkerListModel::Role, Qt::DescendingOrder);
        auto* proxy = qobject_cast<QSortFilterProxyModel*>(view->model());
        QVERIFY(proxy);
        QVERIFY(!proxy->index(0, MarkerListModel::Role).data().toString().isEmpty());
        view->sortByColumn(MarkerListModel::Role, Qt::AscendingOrder);
        QVERIFY(proxy->index(0, MarkerListModel::Role).data().toString().isEmpty());

        // The context menu includes LFEO as a donor, then excludes LBHD, then puts LFEO back.
        const bool modifiedBefore = w.document()->isModified();
        QSignalSpy donorSpy(w.document(), &Document::donorUseChanged);
        const int lfeoRow = proxy->mapFromSource(model->index(lfeo, 0)).row();
        QVERIFY(chooseFromMarkerMenu(view, lfeoRow, "actionDonorAlways"));
        QCOMPARE(t.markers[static_cast<std::size_t>(lfeo)].donorUse, DonorUse::Always);
        QCOMPARE(donorSpy.count(), 1);
        QCOMPARE(model->index(lfeo, MarkerListModel::Role).data().toString(), QStringLiteral("virtual, donor"));
        QVERIFY(model->index(lfeo, 0).data(Qt::ToolTipRole).toString().contains(QStringLiteral("included by you")));
        const int lbhdRow = proxy->mapFromSource(model->index(lbhd, 0)).row();
        QVERIFY(chooseFromMarkerMenu(view, lbhdRow, "actionDonorNever"));
        QCOMPARE(w.document()->trial().markers[static_cast<std::size_t>(lbhd)].donorUse, DonorUse::Never);
        QCOMPARE(model->index(lbhd, MarkerListModel::Role).data().toString(), QStringLiteral("not a donor"));
        QVERIFY(chooseFromMarkerMenu(view, proxy->mapFromSource(model->index(lfeo, 0)).row(), "actionDonorByRole"));
        QCOMPARE(w.document()->trial().markers[static_cast<std::size_t>(lfeo)].donorUse, DonorUse::ByRole);
        QCOMPARE(donorSpy.count(), 3);
        QCOMPARE(w.document()->isModified(), modifiedBefore); // a session setting, not an edit

        // A donor change recomputes the preview of the selected gap.
        Trial punched = w.document()->trial();
        const int lasi = punched.findMarker("LASI");
        QVERIFY(lasi >= 0);
        test::punch(punched, static_cast<std::size_t>(lasi), 150, 170);
        w.document()->setTrial(std::move(punched), QStringLiteral("punched.c3d"));
        w.setMethod(QStringLiteral("rigid-body"));
        w.selectGap(static_cast<std::size_t>(lasi), { 150, 170 });
        QVERIFY2(w.fillController()->preview(), qPrintable(w.fillController()->refusal()));
        QSignalSpy previewSpy(w.fillController(), &FillController::previewChanged);
        const std::vector<std::size_t> donors = w.fillController()->preview()->donors;
        QVERIFY(!donors.empty());
        const std::size_t donor = donors.front();
        w.document()->setDonorUse(donor, DonorUse::Never); // exclude a donor the preview used
        QCOMPARE(previewSpy.count(), 1);
        QVERIFY2(w.fillController()->preview(), qPrintable(w.fillController()->refusal()));
        for (std::size_t d : w.fillController()->preview()->donors)
            QVERIFY(d != donor);
        QVERIFY(!w.document()->isModified());
    }
};

QTEST_MAIN(AutoPreviewTest)
#include "auto_preview_test.moc"
