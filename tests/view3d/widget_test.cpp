// SPDX-License-Identifier: GPL-3.0-or-later
// The 3D view widget and dock on real trials, driven by real mouse and key events offscreen:
// click selection, camera gestures, keys, the previewed and applied fill as drawn, playback.
#include "document.h"
#include "fill/fill_controller.h"
#include "trial_builders.h"
#include "ui_test_support.h"
#include "view3d/scene_frame.h"
#include "view3d/view3d_dock.h"
#include "view3d/view3d_widget.h"

#include <trajfill/gaps/gaps.h>
#include <trajfill/io/formats.h>
#include <trajfill/model/trial_properties.h>

#include <QAction>
#include <QComboBox>
#include <QElapsedTimer>
#include <QSettings>
#include <QSignalSpy>
#include <QSpinBox>
#include <QToolBar>
#include <QUndoStack>
#include <QWheelEvent>
#include <QtTest>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

using namespace trajfill;
using namespace trajfill::ui;
using namespace trajfill::ui::view3d;

namespace {

Trial sample(const char* name)
{
    auto read = readTrialFile(std::string(TRAJFILL_SAMPLES_DIR "/") + name);
    if (!read.ok())
        qFatal("cannot read %s", name);
    return std::move(read).value().trial;
}

/// The first frame where every marker is measured.
qint64 completeFrame(const Trial& t)
{
    for (std::size_t f = 0; f < t.frameCount(); ++f) {
        bool all = true;
        for (const Marker& m : t.markers)
            all = all && m.traj.valid[f];
        if (all)
            return static_cast<qint64>(f);
    }
    return -1;
}

/// Markers whose projection is at least `clearance` pixels from every other drawn marker.
std::vector<int> separatedMarkers(const View3DWidget& w, const Trial& t, double clearance)
{
    std::vector<int> out;
    for (std::size_t a = 0; a < t.markers.size(); ++a) {
        const auto pa = w.projectedPosition(static_cast<int>(a));
        if (!pa || !w.rect().contains(pa->toPoint()))
            continue;
        bool alone = true;
        for (std::size_t b = 0; b < t.markers.size() && alone; ++b) {
            const auto pb = w.projectedPosition(static_cast<int>(b));
            alone = b == a || !pb || std::hypot(pa->x() - pb->x(), pa->y() - pb->y()) >= clearance;
        }
        if (alone)
            out.push_back(static_cast<int>(a));
    }
    return out;
}

/// Share of the measured samples (every `step`-th frame) drawn inside the widget.
double shareInside(const View3DWidget& w, const Trial& t, std::size_t step)
{
    std::size_t in = 0, all = 0;
    const OrbitCamera& c = w.camera();
    for (const Marker& m : t.markers) {
        for (std::size_t f = 0; f < t.frameCount(); f += step) {
            if (!m.traj.valid[f])
                continue;
            ++all;
            const ScreenPoint s = c.project(QVector3D(
                static_cast<float>(m.traj.x[f]), static_cast<float>(m.traj.y[f]), static_cast<float>(m.traj.z[f])));
            in += s.visible && QRectF(w.rect()).contains(s.pos) ? 1 : 0;
        }
    }
    return all ? static_cast<double>(in) / static_cast<double>(all) : 0.0;
}

bool isRed(QRgb c)
{
    return qRed(c) > 180 && qGreen(c) < 70 && qBlue(c) < 70;
}

QString rgb(QRgb c)
{
    return QStringLiteral("rgb(%1, %2, %3)").arg(qRed(c)).arg(qGreen(c)).arg(qBlue(c));
}

/// Pixels within [r0, r1] of `at` whose blue clearly dominates (the applied-fill ring).
int bluePixelsAround(const QImage& img, QPointF at, double r0, double r1)
{
    int n = 0;
    for (int dy = -int(r1) - 1; dy <= int(r1) + 1; ++dy) {
        for (int dx = -int(r1) - 1; dx <= int(r1) + 1; ++dx) {
            const double d = std::hypot(dx, dy);
            const QPoint p = at.toPoint() + QPoint(dx, dy);
            if (d < r0 || d > r1 || !img.rect().contains(p))
                continue;
            const QRgb c = img.pixel(p);
            n += qBlue(c) > qRed(c) + 60 && qBlue(c) > qGreen(c) + 40 ? 1 : 0;
        }
    }
    return n;
}

QWidget* buttonOf(QDockWidget& dock, const char* actionName)
{
    auto* action = dock.findChild<QAction*>(QLatin1String(actionName));
    auto* bar = dock.findChild<QToolBar*>();
    return action && bar ? bar->widgetForAction(action) : nullptr;
}

void wheel(QWidget* w, QPoint at, int steps)
{
    QWheelEvent e(QPointF(at), QPointF(w->mapToGlobal(at)), QPoint(), QPoint(0, 120 * steps), Qt::NoButton,
        Qt::NoModifier, Qt::NoScrollPhase, false);
    QCoreApplication::sendEvent(w, &e);
}

} // namespace

class WidgetTest : public QObject
{
    Q_OBJECT
private slots:
    void initTestCase()
    {
        test::isolateSettings();
        QSettings().clear(); // the test's own settings: no choice left by an earlier run
    }

    void clickSelectsTheMarkerUnderTheMouse()
    {
        Document doc;
        doc.setTrial(sample("PiG_Motion-FlatFoot-Hole.c3d"), QStringLiteral("PiG.c3d"));
        FillController fill(&doc);
        View3DWidget w(&doc, &fill);
        w.resize(900, 700);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        const Trial& t = doc.trial();
        w.setCurrentFrame(150);
        w.setPreset(PresetView::Front);
        w.fitFrame();
        const std::vector<int> alone = separatedMarkers(w, t, 2.5 * View3DWidget::kPickRadius);
        QVERIFY2(alone.size() >= 5, qPrintable(QString::number(alone.size())));
        QSignalSpy spy(&w, &View3DWidget::markerClicked);
        for (int m : alone) {
            spy.clear();
            const QPoint at = w.projectedPosition(m)->toPoint() + QPoint(2, -1);
            QTest::mouseClick(&w, Qt::LeftButton, {}, at);
            QCOMPARE(spy.count(), 1);
            QCOMPARE(spy.at(0).at(0).toInt(), m);
            QCOMPARE(w.selectedMarker(), m);
        }
        // A virtual point is hidden, so it cannot be clicked; shown, it can.
        const int com = t.findMarker("CentreOfMass");
        QVERIFY(com >= 0);
        QVERIFY(!w.projectedPosition(com));
        w.setShowComputed(true);
        QVERIFY(w.projectedPosition(com));
        w.setShowComputed(false);
        // Empty space selects nothing.
        spy.clear();
        QTest::mouseClick(&w, Qt::LeftButton, {}, QPoint(3, 3));
        QCOMPARE(spy.count(), 0);
        QCOMPARE(w.selectedMarker(), alone.back());
        // Hovering a marker shows its label.
        const int m = alone.front();
        QTest::mouseMove(&w, w.projectedPosition(m)->toPoint());
        QTRY_COMPARE(w.hoveredMarker(), m);
        QCOMPARE(w.toolTip(), QString::fromStdString(t.markers[static_cast<std::size_t>(m)].label));
    }

    void dragOrbitsAndPansWheelZooms()
    {
        Document doc;
        doc.setTrial(sample("walkingOptiTrack.c3d"), QStringLiteral("walk.c3d"));
        View3DWidget w(&doc, nullptr);
        w.resize(800, 600);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QSignalSpy clicked(&w, &View3DWidget::markerClicked);
        w.camera().setAngles(0, 10);
        const QPoint c(400, 300);
        QTest::mousePress(&w, Qt::LeftButton, {}, c);
        QTest::mouseMove(&w, c + QPoint(30, 0));
        QTest::mouseMove(&w, c + QPoint(60, 25));
        QTest::mouseRelease(&w, Qt::LeftButton, {}, c + QPoint(60, 25));
        QCOMPARE(clicked.count(), 0); // a drag is not a click
        // 0.4 degree per pixel, from the first move past the click slop.
        QCOMPARE(w.camera().yawDeg(), -24.0F);
        QCOMPARE(w.camera().pitchDeg(), 20.0F);

        const QVector3D target = w.camera().target();
        QTest::mousePress(&w, Qt::RightButton, {}, c);
        QTest::mouseMove(&w, c + QPoint(0, 10));
        QTest::mouseMove(&w, c + QPoint(50, 10));
        QTest::mouseRelease(&w, Qt::RightButton, {}, c + QPoint(50, 10));
        QVERIFY((w.camera().target() - target).length() > 1.0F);
        // The old target follows the mouse: 50 px right, 10 px down of where it was.
        const QPointF moved = w.camera().project(target).pos;
        QVERIFY2(std::abs(moved.x() - 450) < 1.0 && std::abs(moved.y() - 310) < 1.0,
            qPrintable(QStringLiteral("%1 %2").arg(moved.x()).arg(moved.y())));
        QCOMPARE(w.camera().yawDeg(), -24.0F);

        const float d = w.camera().distance();
        wheel(&w, c, 2);
        QVERIFY(std::abs(w.camera().distance() - d / (1.15F * 1.15F)) < 1e-2F * d);
        wheel(&w, c, -2);
        QVERIFY(std::abs(w.camera().distance() - d) < 1e-3F * d);
    }

    void keysStepFitAndPresets()
    {
        Document doc;
        doc.setTrial(sample("walkingOptiTrack.c3d"), QStringLiteral("walk.c3d"));
        View3DWidget w(&doc, nullptr);
        w.resize(800, 600);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        w.setFocus();
        const Trial& t = doc.trial();
        const auto n = static_cast<qint64>(t.frameCount());
        QSignalSpy frames(&w, &View3DWidget::currentFrameChanged);
        QTest::keyClick(&w, Qt::Key_Right);
        QCOMPARE(w.currentFrame(), qint64(1));
        QTest::keyClick(&w, Qt::Key_Right, Qt::ShiftModifier);
        QCOMPARE(w.currentFrame(), qint64(11));
        QTest::keyClick(&w, Qt::Key_Left);
        QCOMPARE(w.currentFrame(), qint64(10));
        QCOMPARE(frames.count(), 3);
        QCOMPARE(frames.last().at(0).toLongLong(), qint64(10));
        QTest::keyClick(&w, Qt::Key_End);
        QCOMPARE(w.currentFrame(), n - 1);
        QTest::keyClick(&w, Qt::Key_Right); // clamped: no change, no signal
        QCOMPARE(w.currentFrame(), n - 1);
        QCOMPARE(frames.count(), 4);
        QTest::keyClick(&w, Qt::Key_Home);
        QCOMPARE(w.currentFrame(), qint64(0));

        // Zoomed far in, most of the walk is out of view; F shows every sample of the trial.
        w.camera().setDistance(150.0F);
        QVERIFY(shareInside(w, t, 7) < 0.5);
        QTest::keyClick(&w, Qt::Key_F);
        QCOMPARE(shareInside(w, t, 1), 1.0);

        QTest::keyClick(&w, Qt::Key_3);
        QCOMPARE(w.camera().pitchDeg(), 90.0F);
        QTest::keyClick(&w, Qt::Key_1);
        QCOMPARE(w.camera().pitchDeg(), 0.0F);
        QCOMPARE(w.camera().yawDeg(), -90.0F);
        QTest::keyClick(&w, Qt::Key_2);
        QCOMPARE(w.camera().yawDeg(), 0.0F);
        QCOMPARE(w.camera().pitchDeg(), 0.0F);
        // Still everything inside after a preset and F.
        QTest::keyClick(&w, Qt::Key_F);
        QCOMPARE(shareInside(w, t, 1), 1.0);
        // Shift+F fits the current frame: closer than the whole walk.
        const float all = w.camera().distance();
        w.setCurrentFrame(completeFrame(t));
        QTest::keyClick(&w, Qt::Key_F, Qt::ShiftModifier);
        QVERIFY(w.camera().distance() < 0.7F * all);
    }

    void previewedGapIsRedAppliedFillHollow()
    {
        Document doc;
        doc.setTrial(sample("walkingOptiTrack.c3d"), QStringLiteral("walk.c3d"));
        FillController fill(&doc);
        fill.setAsyncThreshold(std::numeric_limits<std::size_t>::max());
        View3DWidget w(&doc, &fill);
        w.resize(800, 600);
        const Trial& t = doc.trial();
        const int m = t.findMarker("Knee_Marker2");
        QVERIFY(m >= 0);
        // Its 7th gap (frames 873-922 in the file), the one docs/editor.md shows.
        const std::vector<Gap> gaps =
            findGaps(t.markers[static_cast<std::size_t>(m)].traj, static_cast<std::size_t>(m));
        QVERIFY(gaps.size() >= 7);
        const Gap g = gaps[6];
        QVERIFY(g.interior());
        const qint64 mid = (g.range.begin + g.range.end) / 2;
        w.setCurrentFrame(mid);
        w.setSelectedMarker(m);
        w.setPreset(PresetView::Side);
        w.fitFrame();

        // Missing and no preview: not drawn, nothing red.
        QVERIFY(!w.projectedPosition(m));
        fill.setMethod(QStringLiteral("linear"));
        fill.setGap(static_cast<std::size_t>(m), g.range);
        QVERIFY(fill.preview());
        const auto at = w.projectedPosition(m);
        QVERIFY(at);
        QImage img = w.renderImage(w.size());
        QVERIFY2(isRed(img.pixel(at->toPoint())), qPrintable(rgb(img.pixel(at->toPoint()))));
        // A measured marker at this frame is not red.
        const int other = t.findMarker("Knee_Marker1");
        const auto atOther = w.projectedPosition(other);
        QVERIFY(atOther);
        QVERIFY2(!isRed(img.pixel(atOther->toPoint())), qPrintable(rgb(img.pixel(atOther->toPoint()))));
        // The trail: the previewed part red, measured green, around the marker.
        int green = 0;
        for (int y = 0; y < img.height(); ++y) {
            for (int x = 0; x < img.width(); ++x) {
                const QRgb c = img.pixel(x, y);
                green += qGreen(c) > 120 && qRed(c) < 60 && qBlue(c) < 60 ? 1 : 0;
            }
        }
        QVERIFY2(green > 30, qPrintable(QString::number(green)));

        // Applied: drawn hollow in the fill colour, no longer red.
        QVERIFY(fill.applyPreview());
        QVERIFY(!fill.preview()); // applied: the controller dropped it
        const auto applied = w.projectedPosition(m);
        QVERIFY(applied);
        img = w.renderImage(w.size());
        QVERIFY2(!isRed(img.pixel(applied->toPoint())), qPrintable(rgb(img.pixel(applied->toPoint()))));
        QVERIFY(bluePixelsAround(img, *applied, 3.0, 9.0) >= 4);
        // Undone: missing again, not drawn.
        doc.undoStack()->undo();
        fill.clearGap();
        QVERIFY(!w.projectedPosition(m));
    }

    void sticksAreDrawnBetweenLinkedMarkers()
    {
        Document doc;
        doc.setTrial(sample("PiG_Motion-FlatFoot-Hole.c3d"), QStringLiteral("PiG.c3d"));
        View3DWidget w(&doc, nullptr);
        w.resize(800, 600);
        w.setCurrentFrame(100);
        w.setPreset(PresetView::Front);
        w.fitFrame();
        const Trial& t = doc.trial();
        const int a = t.findMarker("LASI"), b = t.findMarker("LKNE");
        QVERIFY(a >= 0 && b >= 0);
        const QPointF pa = *w.projectedPosition(a), pb = *w.projectedPosition(b);
        const QPoint midpoint = (0.5 * (pa + pb)).toPoint();
        auto isStick = [](QRgb c) {
            return std::abs(qRed(c) - 120) < 25 && std::abs(qGreen(c) - 128) < 25 && std::abs(qBlue(c) - 140) < 25;
        };
        QVERIFY(!isStick(w.renderImage(w.size()).pixel(midpoint)));
        w.setLinks({ { a, b } });
        QVERIFY(isStick(w.renderImage(w.size()).pixel(midpoint)));
    }

    void dockPlaysInRealTimeAndSteps()
    {
        Document doc;
        doc.setTrial(sample("walkingOptiTrack.c3d"), QStringLiteral("walk.c3d"));
        FillController fill(&doc);
        View3DDock dock(&doc, &fill);
        dock.resize(900, 700);
        dock.show();
        QVERIFY(QTest::qWaitForWindowExposed(&dock));
        QCOMPARE(dock.objectName(), QStringLiteral("view3dDock"));
        const auto n = static_cast<qint64>(doc.trial().frameCount());
        dock.setSpeed(1.0);
        dock.setLoop(true);
        QSignalSpy frames(&dock, &View3DDock::currentFrameChanged);

        // Play with the tool button: 160 Hz in real time, so 40 frames take 250 ms or more.
        QWidget* play = buttonOf(dock, "view3dPlay");
        QVERIFY(play);
        QElapsedTimer clock;
        clock.start();
        QTest::mouseClick(play, Qt::LeftButton);
        QVERIFY(dock.isPlaying());
        QTRY_VERIFY(dock.currentFrame() >= 40);
        const qint64 ms = clock.elapsed();
        QVERIFY2(ms >= 240, qPrintable(QString::number(ms)));
        QVERIFY(frames.count() >= 2);
        QTest::mouseClick(play, Qt::LeftButton);
        QVERIFY(!dock.isPlaying());

        // 4x: 160 frames go by in about 250 ms, never faster than real time x 4.
        dock.setSpeed(4.0);
        QCOMPARE(dock.speed(), 4.0);
        dock.setCurrentFrame(0);
        frames.clear();
        clock.restart();
        dock.play();
        QTRY_VERIFY(dock.currentFrame() >= 160);
        QVERIFY(clock.elapsed() >= 240);
        dock.pause();
        // Other views heard of it at most 30 times a second, and of the frame it stopped on.
        QVERIFY2(frames.count() <= clock.elapsed() / 33 + 3,
            qPrintable(QStringLiteral("%1 in %2 ms").arg(frames.count()).arg(clock.elapsed())));
        QVERIFY(frames.count() >= 2);
        QCOMPARE(frames.last().at(0).toLongLong(), dock.currentFrame());

        // Without loop, playback stops on the last frame.
        dock.setLoop(false);
        dock.setCurrentFrame(n - 30);
        dock.play();
        QTRY_VERIFY(!dock.isPlaying());
        QCOMPARE(dock.currentFrame(), n - 1);
        // With loop, it wraps to the start.
        dock.setLoop(true);
        dock.setCurrentFrame(n - 30);
        dock.play();
        QTRY_VERIFY(dock.currentFrame() < n - 30);
        QVERIFY(dock.isPlaying());
        // Space in the view pauses and plays.
        dock.view()->setFocus();
        QTest::keyClick(dock.view(), Qt::Key_Space);
        QVERIFY(!dock.isPlaying());
        QTest::keyClick(dock.view(), Qt::Key_Space);
        QVERIFY(dock.isPlaying());
        // A step pauses and moves one frame.
        dock.pause();
        dock.setCurrentFrame(100);
        QTest::mouseClick(buttonOf(dock, "view3dStepForward"), Qt::LeftButton);
        QCOMPARE(dock.currentFrame(), qint64(101));
        QTest::mouseClick(buttonOf(dock, "view3dStepBack"), Qt::LeftButton);
        QTest::mouseClick(buttonOf(dock, "view3dStepBack"), Qt::LeftButton);
        QCOMPARE(dock.currentFrame(), qint64(99));
        // Right in the view steps too, and the dock tells.
        frames.clear();
        dock.view()->setFocus();
        QTest::keyClick(dock.view(), Qt::Key_Right);
        QCOMPARE(dock.currentFrame(), qint64(100));
        QCOMPARE(frames.count(), 1);
        QCOMPARE(frames.at(0).at(0).toLongLong(), qint64(100));
        // The frame box is in the file's numbering.
        auto* box = dock.findChild<QSpinBox*>(QStringLiteral("view3dFrameBox"));
        QVERIFY(box);
        QCOMPARE(box->value(), int(doc.trial().toFileFrame(100)));
        box->setValue(int(doc.trial().toFileFrame(250)));
        QCOMPARE(dock.currentFrame(), qint64(250));
        // The same frame again changes nothing and emits nothing.
        frames.clear();
        dock.setCurrentFrame(250);
        QCOMPARE(frames.count(), 0);
    }

    void dockJumpsToTheSelectedGap()
    {
        Document doc;
        doc.setTrial(sample("walkingOptiTrack.c3d"), QStringLiteral("walk.c3d"));
        FillController fill(&doc);
        View3DDock dock(&doc, &fill);
        dock.resize(900, 700);
        dock.show();
        QVERIFY(QTest::qWaitForWindowExposed(&dock));
        QWidget* gapButton = buttonOf(dock, "view3dJumpToGap");
        QVERIFY(gapButton);
        QVERIFY(!gapButton->isEnabled());
        const int m = doc.trial().findMarker("Knee_Marker2");
        const Gap g = findGaps(doc.trial().markers[static_cast<std::size_t>(m)].traj)[6];
        dock.setSelectedGap(static_cast<std::size_t>(m), g.range);
        QCOMPARE(dock.selectedMarker(), m);
        QVERIFY(gapButton->isEnabled());
        QTest::mouseClick(gapButton, Qt::LeftButton);
        QCOMPARE(dock.currentFrame(), qint64(g.range.begin));
        // A click on a marker in the dock's view reaches the dock's signal.
        QSignalSpy clicked(&dock, &View3DDock::markerClicked);
        dock.setCurrentFrame(completeFrame(doc.trial()));
        dock.view()->fitFrame();
        const std::vector<int> alone = separatedMarkers(*dock.view(), doc.trial(), 2.5 * View3DWidget::kPickRadius);
        QVERIFY(!alone.empty());
        QTest::mouseClick(dock.view(), Qt::LeftButton, {}, dock.view()->projectedPosition(alone[0])->toPoint());
        QCOMPARE(clicked.count(), 1);
        QCOMPARE(clicked.at(0).at(0).toInt(), alone[0]);
        // A new trial clears the gap and goes back to frame 0.
        doc.setTrial(sample("PiG_Motion-FlatFoot-Hole.c3d"), QStringLiteral("PiG.c3d"));
        QVERIFY(!gapButton->isEnabled());
        QCOMPARE(dock.currentFrame(), qint64(0));
        QVERIFY(!dock.selectedGap());
    }

    void dockFindsSticksAndTheUpAxis()
    {
        Document doc;
        doc.setTrial(sample("PiG_Motion-FlatFoot-Hole.c3d"), QStringLiteral("/data/PiG.c3d"));
        View3DDock dock(&doc, nullptr);
        QVERIFY2(!dock.markerSetName().isEmpty(), "no marker set matched the Plug-in Gait walk");
        QVERIFY2(dock.view()->links().size() >= 20, qPrintable(QString::number(dock.view()->links().size())));
        QCOMPARE(dock.detectedUpAxis(), UpAxis::PlusZ); // Vicon: Z up
        QCOMPARE(dock.view()->upAxis(), UpAxis::PlusZ);

        // The bundled OptiTrack walk is Z up too (feet ~40 mm, knees ~220 mm, shanks ~370 mm).
        doc.setTrial(sample("walkingOptiTrack.c3d"), QStringLiteral("/data/walk.c3d"));
        QCOMPARE(dock.detectedUpAxis(), UpAxis::PlusZ);
        QCOMPARE(dock.view()->upAxis(), UpAxis::PlusZ);
        QVERIFY(!dock.upAxisOverride());
        // The user's choice wins and is remembered for this file.
        auto* box = dock.findChild<QComboBox*>(QStringLiteral("view3dUpAxis"));
        QVERIFY(box);
        box->setCurrentIndex(box->findData(int(UpAxis::PlusY)));
        QCOMPARE(dock.view()->upAxis(), UpAxis::PlusY);
        doc.setTrial(sample("PiG_Motion-FlatFoot-Hole.c3d"), QStringLiteral("/data/PiG.c3d"));
        QVERIFY(!dock.upAxisOverride());
        QCOMPARE(dock.view()->upAxis(), UpAxis::PlusZ);
        doc.setTrial(sample("walkingOptiTrack.c3d"), QStringLiteral("/data/walk.c3d"));
        QCOMPARE(dock.upAxisOverride(), std::optional<UpAxis>(UpAxis::PlusY));
        QCOMPARE(dock.view()->upAxis(), UpAxis::PlusY);
        dock.setUpAxisOverride(std::nullopt);
        QCOMPARE(dock.view()->upAxis(), UpAxis::PlusZ);
        doc.setTrial(sample("walkingOptiTrack.c3d"), QStringLiteral("/data/walk.c3d"));
        QVERIFY(!dock.upAxisOverride());
    }

    void ctrlClickTogglesAStick()
    {
        Document doc;
        doc.setTrial(sample("PiG_Motion-FlatFoot-Hole.c3d"), QStringLiteral("/data/PiG.c3d"));
        auto dock = std::make_unique<View3DDock>(&doc, nullptr);
        dock->resize(900, 700);
        dock->show();
        QVERIFY(QTest::qWaitForWindowExposed(dock.get()));
        View3DWidget* w = dock->view();
        w->setCurrentFrame(150);
        w->setPreset(PresetView::Front);
        w->fitFrame();
        const std::vector<int> alone = separatedMarkers(*w, doc.trial(), 2.5 * View3DWidget::kPickRadius);
        auto linked = [&](int a, int b) {
            const auto& l = dock->view()->links();
            return std::find(l.begin(), l.end(), Link(std::min(a, b), std::max(a, b))) != l.end();
        };
        // Two markers without a stick between them.
        int a = -1, b = -1;
        for (std::size_t i = 0; i < alone.size() && a < 0; ++i) {
            for (std::size_t j = i + 1; j < alone.size() && a < 0; ++j) {
                if (!linked(alone[i], alone[j])) {
                    a = alone[i];
                    b = alone[j];
                }
            }
        }
        QVERIFY(a >= 0);
        const std::size_t before = w->links().size();
        QTest::mouseClick(w, Qt::LeftButton, {}, w->projectedPosition(a)->toPoint());
        QCOMPARE(w->selectedMarker(), a);
        QTest::mouseClick(w, Qt::LeftButton, Qt::ControlModifier, w->projectedPosition(b)->toPoint());
        QCOMPARE(w->selectedMarker(), a); // Ctrl+click links, it does not select
        QVERIFY(linked(a, b));
        QCOMPARE(w->links().size(), before + 1);
        // Kept in the settings: a new dock on the same protocol has it.
        dock = std::make_unique<View3DDock>(&doc, nullptr);
        QVERIFY(linked(a, b));
        dock->resize(900, 700);
        dock->show();
        QVERIFY(QTest::qWaitForWindowExposed(dock.get()));
        w = dock->view();
        w->setCurrentFrame(150);
        w->setPreset(PresetView::Front);
        w->fitFrame();
        w->setSelectedMarker(b);
        QTest::mouseClick(w, Qt::LeftButton, Qt::ControlModifier, w->projectedPosition(a)->toPoint());
        QVERIFY(!linked(a, b));
        QCOMPARE(w->links().size(), before);
    }

    void followTrailAndSpeedFromTheToolBar()
    {
        Document doc;
        doc.setTrial(sample("walkingOptiTrack.c3d"), QStringLiteral("walk.c3d"));
        View3DDock dock(&doc, nullptr);
        dock.resize(900, 700);
        dock.show();
        QVERIFY(QTest::qWaitForWindowExposed(&dock));
        View3DWidget* w = dock.view();
        const qint64 f = completeFrame(doc.trial());
        dock.setCurrentFrame(f);
        const int m = doc.trial().findMarker("Leg_Marker1");
        dock.setSelectedMarker(m);
        const QPointF centre(0.5 * w->width(), 0.5 * w->height());
        QVERIFY(std::hypot(w->projectedPosition(m)->x() - centre.x(), w->projectedPosition(m)->y() - centre.y()) > 5);
        // Follow: the selected marker stays at the centre while the frame changes.
        QTest::mouseClick(buttonOf(dock, "view3dFollow"), Qt::LeftButton);
        QVERIFY(w->followSelected());
        for (qint64 step : { 0, 200, 400 }) {
            dock.setCurrentFrame(f + step);
            const auto at = w->projectedPosition(m);
            QVERIFY(at);
            QVERIFY2(std::hypot(at->x() - centre.x(), at->y() - centre.y()) < 0.5,
                qPrintable(QStringLiteral("%1 %2").arg(at->x()).arg(at->y())));
        }
        QTest::mouseClick(buttonOf(dock, "view3dFollow"), Qt::LeftButton);
        QVERIFY(!w->followSelected());
        dock.setCurrentFrame(f);
        QVERIFY(std::hypot(w->projectedPosition(m)->x() - centre.x(), w->projectedPosition(m)->y() - centre.y()) > 5);

        auto* trail = dock.findChild<QSpinBox*>(QStringLiteral("view3dTrail"));
        QVERIFY(trail);
        trail->setValue(0);
        QCOMPARE(w->trailHalfWindow(), qint64(0));
        trail->setValue(250);
        QCOMPARE(w->trailHalfWindow(), qint64(250));

        auto* speed = dock.findChild<QComboBox*>(QStringLiteral("view3dSpeed"));
        QVERIFY(speed);
        speed->setCurrentIndex(speed->findText(QStringLiteral("0.25x")));
        QCOMPARE(dock.speed(), 0.25);
        speed->setCurrentIndex(speed->findText(QStringLiteral("1x")));
        QCOMPARE(dock.speed(), 1.0);

        // Virtual points: the Plug-in Gait centre of mass appears with the toggle.
        doc.setTrial(sample("PiG_Motion-FlatFoot-Hole.c3d"), QStringLiteral("PiG.c3d"));
        const int com = doc.trial().findMarker("CentreOfMass");
        QVERIFY(!w->projectedPosition(com));
        QTest::mouseClick(buttonOf(dock, "view3dShowComputed"), Qt::LeftButton);
        QVERIFY(w->showComputed());
        QVERIFY(w->projectedPosition(com));
        QTest::mouseClick(buttonOf(dock, "view3dShowComputed"), Qt::LeftButton);
        QVERIFY(!w->projectedPosition(com));
    }

    void dockFollowsEditedTrialProperties()
    {
        // Trial > Properties: a new first frame renumbers the frame box, a new rate changes
        // the playback speed.
        Document doc;
        doc.setTrial(sample("walkingOptiTrack.c3d"), QStringLiteral("walk.c3d"));
        View3DDock dock(&doc, nullptr);
        dock.setCurrentFrame(100);
        auto* box = dock.findChild<QSpinBox*>(QStringLiteral("view3dFrameBox"));
        QVERIFY(box);
        QCOMPARE(box->value(), int(doc.trial().toFileFrame(100)));
        TrialProperties p = propertiesOf(doc.trial());
        p.firstFrame = 1000;
        p.frameRate = 10.0;
        doc.setProperties(p);
        QCOMPARE(box->value(), 1100);
        QCOMPARE(box->minimum(), 1000);
        QCOMPARE(dock.currentFrame(), qint64(100));
        // At 10 Hz, 5 frames take half a second.
        QElapsedTimer clock;
        clock.start();
        dock.play();
        QTRY_VERIFY(dock.currentFrame() >= 105);
        QVERIFY2(clock.elapsed() >= 480, qPrintable(QString::number(clock.elapsed())));
        dock.pause();
    }

    void viewOutlivingItsDocumentDrawsNothing()
    {
        auto doc = std::make_unique<Document>();
        doc->setTrial(sample("walkingOptiTrack.c3d"), QStringLiteral("walk.c3d"));
        auto fill = std::make_unique<FillController>(doc.get());
        View3DWidget w(doc.get(), fill.get());
        w.resize(400, 300);
        w.setCurrentFrame(20);
        QVERIFY(w.projectedPosition(0) || w.projectedPosition(1));
        fill.reset();
        doc.reset();
        const QImage img = w.renderImage(QSize(400, 300));
        QVERIFY(!img.isNull());
        QVERIFY(!w.projectedPosition(0));
        QCOMPARE(w.markerAt(QPointF(200, 150)), -1);
        w.setCurrentFrame(30);
        QCOMPARE(w.currentFrame(), qint64(0));
    }

    void longTrialIsNotCopied()
    {
        // 360,000 frames: the view reads the document's trial, holds no snapshot and no copy.
        Document doc;
        doc.setTrial(test::makeHelix(360000, 4), QStringLiteral("long"));
        const Trial* before = &doc.trial();
        QElapsedTimer clock;
        clock.start();
        View3DDock dock(&doc, nullptr);
        dock.resize(800, 600);
        dock.show();
        QVERIFY(QTest::qWaitForWindowExposed(&dock));
        dock.setCurrentFrame(359999);
        const QImage img = dock.view()->renderImage(QSize(800, 600));
        QVERIFY(!img.isNull());
        QCOMPARE(doc.snapshot().use_count(), 2L); // the document's and this temporary
        QCOMPARE(&doc.trial(), before);
        qInfo("dock opened and drew the 360,000-frame trial in %lld ms", static_cast<long long>(clock.elapsed()));
    }
};

QTEST_MAIN(WidgetTest)
#include "widget_test.moc"
