// SPDX-License-Identifier: GPL-3.0-or-later
#include "commands/apply_fill_command.h"
#include "document.h"
#include "fill/fill_controller.h"
#include "trial_builders.h"
#include "ui_test_support.h"

#include <QUndoStack>
#include <QtTest>

using namespace trajfill;
using namespace trajfill::ui;

class UndoTest : public QObject
{
    Q_OBJECT
private:
    /// A helix with residuals, one interior gap whose missing samples keep odd "as read" values
    /// (a reader keeps coordinates of missing samples): undo must bring those back too.
    static Trial gappy()
    {
        Trial t = test::makeTrial(
            300, { "A", "B" },
            [](std::size_t m, std::size_t i) {
                const double s = static_cast<double>(i) * 0.031;
                return std::array<double, 3> { 100 * std::sin(s) + static_cast<double>(m), 80 * std::cos(s),
                    0.1 * static_cast<double>(i) };
            },
            100.0, true);
        for (std::size_t f = 0; f < 300; ++f)
            t.markers[0].traj.residual[f] = 0.25f + 0.001f * static_cast<float>(f);
        for (std::int64_t f = 100; f < 130; ++f) {
            auto& tr = t.markers[0].traj;
            const auto i = static_cast<std::size_t>(f);
            tr.valid[i] = 0;
            tr.residual[i] = -1.0f;
            tr.x[i] = -0.0; // signed zero: only a bit-for-bit restore keeps it
            tr.y[i] = 1e-300 * static_cast<double>(f);
            tr.z[i] = 0.0;
        }
        test::punch(t, 0, 200, 205);
        test::punch(t, 1, 40, 60);
        return t;
    }

private slots:
    void initTestCase() { test::isolateSettings(); }

    void applyUndoRedoIsExact()
    {
        Document doc;
        doc.setTrial(gappy(), QStringLiteral("synthetic"));
        const Trajectory before = doc.trial().markers[0].traj;
        const auto fillsBefore = doc.trial().fills.size();
        FillController fill(&doc);
        fill.setMethod(QStringLiteral("linear"));
        QSignalSpy previewSpy(&fill, &FillController::previewChanged);
        fill.setGap(0, { 100, 130 });
        QVERIFY(previewSpy.count() >= 1);
        QVERIFY2(fill.preview(), qPrintable(fill.refusal()));
        const TrajectoryPatch preview = fill.preview()->patch;
        QCOMPARE(preview.range, (FrameRange { 100, 130 }));
        QVERIFY(!doc.isModified());

        QVERIFY(fill.applyPreview());
        QVERIFY(doc.isModified());
        QCOMPARE(doc.undoStack()->count(), 1);
        const Trajectory& after = doc.trial().markers[0].traj;
        for (std::size_t k = 0; k < 30; ++k) {
            const std::size_t f = 100 + k;
            QCOMPARE(after.valid[f], std::uint8_t(1));
            QVERIFY(std::memcmp(&after.x[f], &preview.x[k], sizeof(double)) == 0);
            QVERIFY(std::memcmp(&after.y[f], &preview.y[k], sizeof(double)) == 0);
            QVERIFY(std::memcmp(&after.z[f], &preview.z[k], sizeof(double)) == 0);
        }
        // Samples outside the gap are untouched.
        QCOMPARE(after.x[99], before.x[99]);
        QCOMPARE(after.residual[130], before.residual[130]);
        QCOMPARE(doc.trial().fills.size(), fillsBefore + 1);
        QCOMPARE(QString::fromStdString(doc.trial().fills.back().method), QStringLiteral("linear"));
        QCOMPARE(doc.trial().fills.back().range, (FrameRange { 100, 130 }));

        const Trajectory applied = after;
        doc.undoStack()->undo();
        QVERIFY(test::sameTrajectory(doc.trial().markers[0].traj, before));
        QVERIFY(std::signbit(doc.trial().markers[0].traj.x[100])); // -0.0 came back
        QCOMPARE(doc.trial().fills.size(), fillsBefore);
        QVERIFY(!doc.isModified());

        doc.undoStack()->redo();
        QVERIFY(test::sameTrajectory(doc.trial().markers[0].traj, applied));
        QVERIFY(doc.isModified());
    }

    void refusalHasReasonAndNoPreview()
    {
        Document doc;
        Trial t = test::makeHelix(100, 1);
        test::punch(t, 0, 0, 10); // at the start: linear has no frame before it
        doc.setTrial(std::move(t), QStringLiteral("synthetic"));
        FillController fill(&doc);
        fill.setGap(0, { 0, 10 });
        QVERIFY(!fill.preview());
        QVERIFY(!fill.refusal().isEmpty());
        QVERIFY(!fill.applyPreview());
        QCOMPARE(doc.undoStack()->count(), 0);
    }

    void previewDroppedWhenTargetChanges()
    {
        Document doc;
        doc.setTrial(gappy(), QStringLiteral("synthetic"));
        FillController fill(&doc);
        fill.setGap(0, { 200, 205 });
        QVERIFY(fill.preview());
        // Another edit of marker B leaves the preview of A alone...
        TrajectoryPatch other = TrajectoryPatch::filled(
            1, { 40, 60 }, std::vector<double>(20, 0.0), std::vector<double>(20, 0.0), std::vector<double>(20, 0.0));
        doc.undoStack()->push(new ApplyFillCommand(&doc, other, QStringLiteral("B")));
        QVERIFY(fill.preview());
        // ...an edit of A drops it.
        TrajectoryPatch same = TrajectoryPatch::filled(
            0, { 100, 130 }, std::vector<double>(30, 0.0), std::vector<double>(30, 0.0), std::vector<double>(30, 0.0));
        QSignalSpy spy(&fill, &FillController::previewChanged);
        doc.undoStack()->push(new ApplyFillCommand(&doc, same, QStringLiteral("A")));
        QVERIFY(!fill.preview());
        QVERIFY(!fill.hasGap());
        QCOMPARE(spy.count(), 1);
    }

    void batchFillIsOneUndoStep()
    {
        Document doc;
        doc.setTrial(gappy(), QStringLiteral("synthetic"));
        const Trial before = doc.trial();
        FillController fill(&doc);
        fill.setMethod(QStringLiteral("linear"));
        // Max gap 25 frames: A[200,205) and B[40,60) are filled, A[100,130) (30 frames) is not.
        Result<BatchFillResult> r = fill.fillAll({}, 25);
        QVERIFY2(r.ok(), r.ok() ? "" : r.error().message.c_str());
        QCOMPARE(r->filled, 2);
        QCOMPARE(r->tooLong, 1);
        QCOMPARE(doc.undoStack()->count(), 1);
        QCOMPARE(doc.undoStack()->index(), 1);
        QVERIFY(doc.trial().markers[0].traj.isValid(202));
        QVERIFY(doc.trial().markers[1].traj.isValid(50));
        QVERIFY(!doc.trial().markers[0].traj.isValid(110));
        QVERIFY(!doc.refusal(0, { 100, 130 }).isEmpty());
        QCOMPARE(doc.trial().fills.size(), before.fills.size() + 2);
        const QString summary = FillController::describe(r.value(), doc.trial());
        QVERIFY2(summary.contains(QStringLiteral("Filled 2 gaps")), qPrintable(summary));
        QVERIFY2(summary.contains(QStringLiteral("longer than the maximum")), qPrintable(summary));
        doc.undoStack()->undo();
        for (std::size_t m = 0; m < 2; ++m)
            QVERIFY(test::sameTrajectory(doc.trial().markers[m].traj, before.markers[m].traj));
        QCOMPARE(doc.trial().fills.size(), before.fills.size());
        QVERIFY(!doc.isModified());
    }

    void largeTrialPreviewComputesOffTheGuiThread()
    {
        Document doc;
        doc.setTrial(gappy(), QStringLiteral("synthetic"));
        FillController fill(&doc);
        fill.setMethod(QStringLiteral("linear"));
        fill.setAsyncThreshold(0); // every trial counts as large
        fill.setGap(0, { 100, 130 });
        QVERIFY(fill.isComputing());
        QVERIFY(!fill.preview());
        QTRY_VERIFY_WITH_TIMEOUT(fill.preview() != nullptr, 10000);
        QVERIFY(!fill.isComputing());
        // The same samples as the synchronous path.
        FillController sync(&doc);
        sync.setMethod(QStringLiteral("linear"));
        sync.setGap(0, { 100, 130 });
        QVERIFY(sync.preview());
        QVERIFY(test::sameBits(fill.preview()->patch.x, sync.preview()->patch.x));

        // An edit of another marker while the worker runs: the stale result is not shown, a new
        // one is computed on the edited trial, and the worker's snapshot never saw the edit.
        fill.setGap(0, { 200, 205 });
        QVERIFY(fill.isComputing());
        TrajectoryPatch other = TrajectoryPatch::filled(
            1, { 40, 60 }, std::vector<double>(20, 7.0), std::vector<double>(20, 7.0), std::vector<double>(20, 7.0));
        doc.undoStack()->push(new ApplyFillCommand(&doc, other, QStringLiteral("B")));
        QVERIFY(doc.trial().markers[1].traj.isValid(50));
        QTRY_VERIFY_WITH_TIMEOUT(fill.preview() != nullptr, 10000);
        QCOMPARE(fill.preview()->patch.range, (FrameRange { 200, 205 }));
        QVERIFY(fill.applyPreview());
        QCOMPARE(doc.undoStack()->count(), 2);
    }

    void batchOfOneMarker()
    {
        Document doc;
        doc.setTrial(gappy(), QStringLiteral("synthetic"));
        FillController fill(&doc);
        Result<BatchFillResult> r = fill.fillAll({ 1 }, 0);
        QVERIFY(r.ok());
        QCOMPARE(r->filled, 1);
        QVERIFY(doc.trial().markers[1].traj.isValid(45));
        QVERIFY(!doc.trial().markers[0].traj.isValid(110)); // marker A untouched
    }
};

QTEST_MAIN(UndoTest)
#include "undo_test.moc"
