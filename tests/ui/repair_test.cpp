// SPDX-License-Identifier: GPL-3.0-or-later
// Trajectory repair in the editor, used the way a person does: Shift+drag over the plots, the
// Delete key and the edit shortcuts, the Problems dock's Check / Fix / Apply buttons, and undo.
#include "commands/apply_fill_command.h"
#include "document.h"
#include "fill/fill_controller.h"
#include "main_window.h"
#include "plot/trace_plot_widget.h"
#include "repair/problems_dock.h"
#include "repair/problems_model.h"
#include "repair/repair_controller.h"
#include "trial_builders.h"
#include "ui_test_support.h"

#include <trajfill/io/formats.h>

#include <QAction>
#include <QApplication>
#include <QContextMenuEvent>
#include <QPushButton>
#include <QSortFilterProxyModel>
#include <QTableView>
#include <QUndoStack>
#include <QtTest>

using namespace trajfill;
using namespace trajfill::ui;

namespace {

QString samplePath(const char* name)
{
    return QStringLiteral(TRAJFILL_SAMPLES_DIR "/") + QLatin1String(name);
}

void press(MainWindow& w, Qt::Key key, Qt::KeyboardModifiers modifiers = Qt::NoModifier)
{
    QWidget* target = QApplication::focusWidget();
    QTest::keyClick(target ? target : &w, key, modifiers);
}

/// The Plug-in Gait walk with LANK pushed 40 mm along x over frames 100-102 (0-based): a spike.
Trial spikedPig(int* lank)
{
    auto r = readTrialFile(samplePath("PiG_Motion-FlatFoot-Hole.c3d").toStdString());
    if (!r)
        return {};
    Trial t = std::move(r->trial);
    *lank = t.findMarkerByName("LANK");
    auto& tr = t.markers[static_cast<std::size_t>(*lank)].traj;
    for (std::int64_t f = 100; f < 103; ++f)
        tr.set(f, tr.x[std::size_t(f)] + 40.0, tr.y[std::size_t(f)], tr.z[std::size_t(f)]);
    return t;
}

bool sameTrial(const Trial& a, const Trial& b)
{
    if (a.markers.size() != b.markers.size() || a.frameCount() != b.frameCount() || a.fills.size() != b.fills.size())
        return false;
    for (std::size_t m = 0; m < a.markers.size(); ++m)
        if (a.markers[m].label != b.markers[m].label || !test::sameTrajectory(a.markers[m].traj, b.markers[m].traj))
            return false;
    return true;
}

/// A Shift+drag over the x plot from frame `from` to frame `to`.
void shiftDrag(MainWindow& w, std::int64_t from, std::int64_t to)
{
    QWidget* plot = w.tracePlot()->plotWidget();
    QTest::mousePress(plot, Qt::LeftButton, Qt::ShiftModifier, w.tracePlot()->pixelOf(from, 0));
    QMouseEvent move(QEvent::MouseMove, w.tracePlot()->pixelOf(to, 0), plot->mapToGlobal(w.tracePlot()->pixelOf(to, 0)),
        Qt::NoButton, Qt::LeftButton, Qt::ShiftModifier);
    QApplication::sendEvent(plot, &move);
    QTest::mouseRelease(plot, Qt::LeftButton, Qt::ShiftModifier, w.tracePlot()->pixelOf(to, 0));
}

} // namespace

class RepairTest : public QObject
{
    Q_OBJECT
private slots:
    void initTestCase() { test::isolateSettings(); }

    // Shift+drag selects frames, Delete turns them into a gap, Ctrl+Z brings them back bit for bit.
    void shiftDragThenDeleteKeyMakesAGapAndUndoRestoresIt()
    {
        MainWindow w;
        w.setInteractive(false);
        w.resize(1400, 900);
        w.show();
        QVERIFY(QTest::qWaitForWindowActive(&w));
        w.document()->setTrial(test::makeHelix(300, 3), QStringLiteral("synthetic"));
        w.selection()->selectMarker(1);
        w.tracePlot()->fitView();
        QWidget* plot = w.tracePlot()->plotWidget();
        QTRY_VERIFY(plot->isVisible() && plot->rect().contains(w.tracePlot()->pixelOf(150, 0)));
        const Trial before = w.document()->trial();
        QSignalSpy ranges(w.tracePlot(), &TracePlotWidget::rangeSelected);
        shiftDrag(w, 120, 140);
        QVERIFY(!ranges.isEmpty());
        const FrameRange sel = w.tracePlot()->selectedRange();
        QVERIFY2(std::abs(sel.begin - 120) <= 1 && std::abs(sel.end - 141) <= 1,
            qPrintable(QStringLiteral("%1-%2").arg(sel.begin).arg(sel.end)));
        QVERIFY(w.repair()->deleteFrames->isEnabled());

        press(w, Qt::Key_Delete);
        const Trajectory t = w.document()->trial().markers[1].traj;
        for (std::int64_t f = sel.begin; f < sel.end; ++f)
            QVERIFY(!t.valid[std::size_t(f)]);
        QVERIFY(t.valid[std::size_t(sel.begin - 1)] && t.valid[std::size_t(sel.end)]);
        QVERIFY(w.document()->trial().markers[0].traj.validCount() == 300); // only the current marker
        QCOMPARE(w.document()->undoStack()->count(), 1);
        QVERIFY(w.document()->undoStack()->text(0).startsWith(QStringLiteral("Delete M2")));

        press(w, Qt::Key_Z, Qt::ControlModifier);
        QVERIFY(sameTrial(w.document()->trial(), before));
        press(w, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
        QVERIFY(!w.document()->trial().markers[1].traj.valid[std::size_t(sel.begin)]);

        // A right click inside the selection keeps it; outside it, the frame under the mouse is selected
        // (the menu itself is not opened in a non-interactive window).
        QSignalSpy menus(w.tracePlot(), &TracePlotWidget::contextMenuRequested);
        auto rightClick = [&](std::int64_t frame) {
            const QPoint at = w.tracePlot()->pixelOf(frame, 1);
            QContextMenuEvent e(QContextMenuEvent::Mouse, at, plot->mapToGlobal(at));
            QApplication::sendEvent(plot, &e);
        };
        rightClick((sel.begin + sel.end) / 2);
        QCOMPARE(menus.count(), 1);
        QCOMPARE(w.tracePlot()->selectedRange(), sel);
        rightClick(60);
        QCOMPARE(menus.count(), 2);
        const FrameRange one = w.tracePlot()->selectedRange();
        QVERIFY2(one.size() == 1 && std::abs(one.begin - 60) <= 1, qPrintable(QString::number(one.begin)));
    }

    // The Problems dock finds an injected spike on a real walk; a click on it shows the frames, Fix
    // previews the deletion, Apply fix deletes and previews the gap's fill, Enter fills; undo twice
    // gives back the trial as it was.
    void problemsDockFindsAndFixesASpike()
    {
        MainWindow w;
        w.setInteractive(false);
        w.setMethod(QStringLiteral("cubic-spline"));
        w.resize(1400, 900);
        w.show();
        QVERIFY(QTest::qWaitForWindowActive(&w));
        int lank = -1;
        Trial spiked = spikedPig(&lank);
        QVERIFY(lank >= 0);
        w.document()->setTrial(spiked, QStringLiteral("spiked"));
        ProblemsDock* dock = w.repair()->dock();
        QVERIFY(!dock->isVisible());
        QSignalSpy checked(w.repair(), &RepairController::problemsChecked);
        press(w, Qt::Key_K, Qt::ControlModifier | Qt::ShiftModifier);
        QVERIFY(dock->isVisible());
        QVERIFY(checked.wait(30000));
        ProblemsModel* model = w.repair()->problemsModel();
        int row = -1;
        for (int i = 0; i < model->rowCount(); ++i)
            if (model->problem(i).kind == ProblemKind::Spike && model->problem(i).markers[0] == std::size_t(lank))
                row = i;
        QVERIFY2(row >= 0, qPrintable(dock->statusText()));
        QVERIFY(dock->statusText().contains(QStringLiteral("problem")));

        // A click on the row: LANK is current, the frames are selected in the plots.
        QTableView* view = dock->view();
        auto* proxy = qobject_cast<QSortFilterProxyModel*>(view->model());
        const QModelIndex pi = proxy->mapFromSource(model->index(row, ProblemsModel::Reason));
        view->scrollTo(pi);
        QTest::mouseClick(view->viewport(), Qt::LeftButton, Qt::NoModifier, view->visualRect(pi).center());
        QCOMPARE(w.currentMarker(), lank);
        QCOMPARE(w.tracePlot()->selectedRange(), (FrameRange { 100, 103 }));

        QVERIFY(dock->fixButton()->isEnabled());
        QTest::mouseClick(dock->fixButton(), Qt::LeftButton);
        QVERIFY(w.repair()->hasFixPreview());
        QVERIFY(dock->applyButton()->isVisible());
        QCOMPARE(w.document()->undoStack()->count(), 0); // a preview changes nothing
        // Another change of the trial (here an edit of another marker, then its undo) drops the preview, so
        // patches computed from the old samples are never applied.
        w.document()->undoStack()->push(new ApplyFillCommand(
            w.document(), TrajectoryPatch::filled(0, { 10, 11 }, { 1.0 }, { 2.0 }, { 3.0 }), QStringLiteral("other")));
        QVERIFY(!w.repair()->hasFixPreview());
        press(w, Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(w.document()->undoStack()->index(), 0);
        QVERIFY(sameTrial(w.document()->trial(), spiked));
        QTest::mouseClick(dock->fixButton(), Qt::LeftButton);
        QVERIFY(w.repair()->hasFixPreview());
        // Esc cancels the preview; Fix again, and Enter applies it (as Apply fix would).
        press(w, Qt::Key_Escape);
        QVERIFY(!w.repair()->hasFixPreview());
        QVERIFY(!dock->applyButton()->isVisible());
        QTest::mouseClick(dock->fixButton(), Qt::LeftButton);
        QVERIFY(w.repair()->hasFixPreview());
        press(w, Qt::Key_Return);
        QVERIFY(!w.repair()->hasFixPreview());
        // (The trial is copied on write while a worker holds it: look it up after each change.)
        auto lankNow = [&]() -> const Trajectory& { return w.document()->trial().markers[std::size_t(lank)].traj; };
        for (std::size_t f = 100; f < 103; ++f)
            QVERIFY(!lankNow().valid[f]);
        QCOMPARE(w.document()->undoStack()->count(), 1);
        // The new gap is selected and its fill previewed: Enter applies it.
        QTRY_VERIFY(w.fillController()->preview());
        QVERIFY(w.fillController()->gap().contains(100) && w.fillController()->gap().contains(102));
        press(w, Qt::Key_Return);
        QTRY_COMPARE(w.document()->undoStack()->count(), 2);
        for (std::size_t f = 100; f < 103; ++f)
            QVERIFY(lankNow().valid[f]);
        // The fill lands near the real path, not on the spike.
        auto r = readTrialFile(samplePath("PiG_Motion-FlatFoot-Hole.c3d").toStdString());
        QVERIFY(r);
        const Trajectory& truth = r->trial.markers[std::size_t(lank)].traj;
        QVERIFY(std::abs(lankNow().x[101] - truth.x[101]) < 10.0);
        // The check ran again after the fix: the spike is gone from the list.
        QTRY_VERIFY(!w.repair()->isChecking());
        for (int i = 0; i < model->rowCount(); ++i)
            QVERIFY(!(model->problem(i).kind == ProblemKind::Spike && model->problem(i).markers[0] == std::size_t(lank)
                && model->problem(i).frames.overlaps({ 100, 103 })));

        press(w, Qt::Key_Z, Qt::ControlModifier);
        press(w, Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(w.document()->undoStack()->index(), 0);
        QCOMPARE(w.document()->trial().fills.size(), spiked.fills.size());
        QVERIFY(sameTrial(w.document()->trial(), spiked));
    }

    // Swap (Ctrl+Shift+W), smooth (Ctrl+Shift+M), rename (F2), delete marker (Shift+Delete) and crop
    // (Ctrl+Shift+X), each one undo step that restores the trial exactly.
    void editShortcutsAreEachOneUndoStep()
    {
        MainWindow w;
        w.setInteractive(false);
        w.resize(1400, 900);
        w.show();
        QVERIFY(QTest::qWaitForWindowActive(&w));
        Trial noisy = test::makeHelix(400, 3);
        for (std::size_t f = 0; f < 400; ++f)
            noisy.markers[0].traj.x[f] += (f % 2 ? 1.5 : -1.5); // 50 Hz noise at 100 Hz
        w.document()->setTrial(noisy, QStringLiteral("synthetic"));
        const Trial original = w.document()->trial();
        w.selection()->selectMarker(0);
        w.tracePlot()->setSelectedRange({ 100, 200 });
        QUndoStack* undo = w.document()->undoStack();

        w.repair()->setPartnerAnswer([] { return QStringLiteral("M3"); });
        press(w, Qt::Key_W, Qt::ControlModifier | Qt::ShiftModifier);
        QCOMPARE(undo->count(), 1);
        QCOMPARE(w.document()->trial().markers[0].traj.x[150], original.markers[2].traj.x[150]);
        QCOMPARE(w.document()->trial().markers[2].traj.x[150], original.markers[0].traj.x[150]);
        QCOMPARE(w.document()->trial().markers[0].traj.x[99], original.markers[0].traj.x[99]);
        undo->undo();
        QVERIFY(sameTrial(w.document()->trial(), original));

        // Assign (Ctrl+Shift+A): M1's frames 100-199 move to M2, missing there; M1 is missing there after.
        test::punch(noisy, 1, 100, 200);
        w.document()->setTrial(noisy, QStringLiteral("synthetic"));
        const Trial withGap = w.document()->trial();
        w.selection()->selectMarker(0);
        w.tracePlot()->setSelectedRange({ 100, 200 });
        w.repair()->setPartnerAnswer([] { return QStringLiteral("M2"); });
        press(w, Qt::Key_A, Qt::ControlModifier | Qt::ShiftModifier);
        QCOMPARE(undo->count(), 1);
        QCOMPARE(w.document()->trial().markers[1].traj.x[150], withGap.markers[0].traj.x[150]);
        QVERIFY(!w.document()->trial().markers[0].traj.valid[150]);
        QVERIFY(w.document()->trial().markers[0].traj.valid[99]);
        undo->undo();
        QVERIFY(sameTrial(w.document()->trial(), withGap));
        // M3 is not missing there: not offered, nothing changes.
        w.repair()->setPartnerAnswer([] { return QStringLiteral("M3"); });
        press(w, Qt::Key_A, Qt::ControlModifier | Qt::ShiftModifier);
        QCOMPARE(undo->count(), 1);
        QCOMPARE(undo->index(), 0);
        w.document()->setTrial(original, QStringLiteral("synthetic"));
        w.selection()->selectMarker(0);
        w.tracePlot()->setSelectedRange({ 100, 200 });

        w.repair()->setSmoothAnswer([] {
            edit::ButterworthOptions o;
            o.cutoffHz = 6.0;
            return std::optional(o);
        });
        press(w, Qt::Key_M, Qt::ControlModifier | Qt::ShiftModifier);
        QCOMPARE(undo->count(), 1);
        const Trajectory s = w.document()->trial().markers[0].traj;
        QVERIFY(std::abs(s.x[150] - original.markers[0].traj.x[150]) > 0.5); // the noise is gone...
        QCOMPARE(s.x[99], original.markers[0].traj.x[99]); // ...only over the selected frames
        QCOMPARE(s.x[200], original.markers[0].traj.x[200]);
        undo->undo();
        QVERIFY(sameTrial(w.document()->trial(), original));

        w.repair()->setRenameAnswer([] { return QStringLiteral("LHEE"); });
        press(w, Qt::Key_F2);
        QCOMPARE(QString::fromStdString(w.document()->trial().markers[0].label), QStringLiteral("LHEE"));
        QCOMPARE(w.currentMarker(), 0);
        // The rename's provenance record is not a fill: nothing is drawn as filled.
        QVERIFY(w.document()->trial().fills.back().isEdit());
        QVERIFY(w.tracePlot()->series().fillBands().empty());
        QVERIFY(!w.document()->fillRecordFor(0, { 0, 400 }));
        press(w, Qt::Key_Z, Qt::ControlModifier);
        QVERIFY(sameTrial(w.document()->trial(), original));

        w.selection()->selectMarker(1);
        press(w, Qt::Key_Delete, Qt::ShiftModifier);
        QCOMPARE(w.document()->trial().markers.size(), std::size_t(2));
        QCOMPARE(QString::fromStdString(w.document()->trial().markers[1].label), QStringLiteral("M3"));
        press(w, Qt::Key_Z, Qt::ControlModifier);
        QVERIFY(sameTrial(w.document()->trial(), original));

        w.tracePlot()->setSelectedRange({ 50, 250 });
        press(w, Qt::Key_X, Qt::ControlModifier | Qt::ShiftModifier);
        QCOMPARE(w.document()->trial().frameCount(), std::size_t(200));
        QCOMPARE(w.document()->trial().firstFrame, original.firstFrame + 50); // file numbering kept
        QCOMPARE(w.document()->trial().markers[2].traj.x[0], original.markers[2].traj.x[50]);
        press(w, Qt::Key_Z, Qt::ControlModifier);
        QVERIFY(sameTrial(w.document()->trial(), original));
        QCOMPARE(w.document()->trial().firstFrame, original.firstFrame);
    }
};

QTEST_MAIN(RepairTest)
#include "repair_test.moc"
