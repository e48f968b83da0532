// SPDX-License-Identifier: GPL-3.0-or-later
// The 3D view's plain code: the orbit camera, projection and its inverse, back-to-front order,
// picking, what a frame shows (preview, applied fills, missing samples, trail) and the
// playback clock. Known answers, no widget.
#include "trial_builders.h"
#include "ui_test_support.h"
#include "view3d/orbit_camera.h"
#include "view3d/playback_clock.h"
#include "view3d/scene_frame.h"

#include <trajfill/fill/fill_method.h>
#include <trajfill/io/formats.h>

#include <QtTest>

#include <cmath>

using namespace trajfill;
using namespace trajfill::ui::view3d;

namespace {

bool near(QPointF a, QPointF b, double tol = 1e-3)
{
    return std::abs(a.x() - b.x()) <= tol && std::abs(a.y() - b.y()) <= tol;
}

QString show(QPointF p)
{
    return QStringLiteral("(%1, %2)").arg(p.x()).arg(p.y());
}

OrbitCamera cameraAt(UpAxis axis, QVector3D target = {}, float distance = 1000.0F)
{
    OrbitCamera c;
    c.setUpAxis(axis);
    c.setViewport(QSizeF(800, 600));
    c.setTarget(target);
    c.setDistance(distance);
    return c;
}

FillOutcome outcome(std::size_t marker, FrameRange r, QVector3D p)
{
    FillOutcome o;
    o.patch.marker = marker;
    o.patch.range = r;
    const auto n = static_cast<std::size_t>(r.size());
    o.patch.x.assign(n, p.x());
    o.patch.y.assign(n, p.y());
    o.patch.z.assign(n, p.z());
    o.patch.valid.assign(n, 1);
    return o;
}

} // namespace

class CameraTest : public QObject
{
    Q_OBJECT
private slots:
    void targetProjectsToCentre_data()
    {
        QTest::addColumn<int>("axis");
        QTest::addColumn<float>("yaw");
        QTest::addColumn<float>("pitch");
        for (int a = 0; a < 6; ++a) {
            for (float yaw : { -120.0F, 0.0F, 45.0F }) {
                for (float pitch : { -30.0F, 0.0F, 60.0F, 90.0F })
                    QTest::addRow("axis%d yaw%g pitch%g", a, double(yaw), double(pitch)) << a << yaw << pitch;
            }
        }
    }
    void targetProjectsToCentre()
    {
        QFETCH(int, axis);
        QFETCH(float, yaw);
        QFETCH(float, pitch);
        OrbitCamera c = cameraAt(static_cast<UpAxis>(axis), QVector3D(120, -40, 900), 2500);
        c.setAngles(yaw, pitch);
        const ScreenPoint s = c.project(c.target());
        QVERIFY(s.visible);
        QVERIFY2(near(s.pos, QPointF(400, 300)), qPrintable(show(s.pos)));
        QCOMPARE_LE(std::abs(s.depth - 2500.0F), 0.05F);
        // Any point on the line of sight projects to the centre too, nearer or farther.
        const QVector3D onAxis = c.target() + 700.0F * c.forward();
        QVERIFY(near(c.project(onAxis).pos, QPointF(400, 300)));
        QVERIFY(std::abs(c.project(onAxis).depth - 3200.0F) < 0.1F);
        // A point behind the eye is not visible.
        QVERIFY(!c.project(c.eye() - 10.0F * c.forward()).visible);
    }

    void basisIsRightHanded()
    {
        for (int a = 0; a < 6; ++a) {
            const GroundBasis b = groundBasis(static_cast<UpAxis>(a));
            QVERIFY((QVector3D::crossProduct(b.e1, b.e2) - b.up).length() < 1e-6F);
        }
        QCOMPARE(upVector(UpAxis::PlusY), QVector3D(0, 1, 0));
        QCOMPARE(upVector(UpAxis::MinusZ), QVector3D(0, 0, -1));
    }

    void presetViews_data()
    {
        QTest::addColumn<int>("axis");
        QTest::addRow("Z up") << int(UpAxis::PlusZ);
        QTest::addRow("Y up") << int(UpAxis::PlusY);
        QTest::addRow("X up") << int(UpAxis::PlusX);
        QTest::addRow("-Z up") << int(UpAxis::MinusZ);
    }
    void presetViews()
    {
        QFETCH(int, axis);
        const auto ax = static_cast<UpAxis>(axis);
        const GroundBasis b = groundBasis(ax);
        OrbitCamera c = cameraAt(ax, QVector3D(10, 20, 30), 3000);
        const QVector3D t = c.target();
        auto at = [&](QVector3D d) { return c.project(t + 100.0F * d).pos - QPointF(400, 300); };

        // Front: e1 to the right, up up the screen, looking along +e2.
        c.setPreset(PresetView::Front);
        QVERIFY((c.forward() - b.e2).length() < 1e-5F);
        QVERIFY2(at(b.e1).x() > 5 && std::abs(at(b.e1).y()) < 1e-3, qPrintable(show(at(b.e1))));
        QVERIFY(at(b.up).y() < -5 && std::abs(at(b.up).x()) < 1e-3);
        QVERIFY(near(at(b.e2), QPointF(0, 0))); // along the line of sight

        // Side: e2 to the right, up up, looking along -e1.
        c.setPreset(PresetView::Side);
        QVERIFY((c.forward() + b.e1).length() < 1e-5F);
        QVERIFY(at(b.e2).x() > 5 && std::abs(at(b.e2).y()) < 1e-3);
        QVERIFY(at(b.up).y() < -5 && std::abs(at(b.up).x()) < 1e-3);

        // Top: looking down the up axis, e1 to the right, e2 up the screen.
        c.setPreset(PresetView::Top);
        QVERIFY((c.forward() + b.up).length() < 1e-5F);
        QVERIFY(at(b.e1).x() > 5 && std::abs(at(b.e1).y()) < 1e-3);
        QVERIFY(at(b.e2).y() < -5 && std::abs(at(b.e2).x()) < 1e-3);
        QVERIFY(near(at(b.up), QPointF(0, 0)));
        // Near points are larger: 100 units at 3000 - 100 depth beats 100 units at 3000.
        QVERIFY(std::abs(c.project(t + 100.0F * b.up + 100.0F * b.e1).pos.x() - 400) > at(b.e1).x());
    }

    void unprojectInvertsProject()
    {
        OrbitCamera c = cameraAt(UpAxis::PlusY, QVector3D(300, 900, -200), 4000);
        c.setAngles(33, 17);
        for (const QVector3D p : { QVector3D(0, 0, 0), QVector3D(500, 1500, 250), QVector3D(-900, 20, 700) }) {
            const ScreenPoint s = c.project(p);
            QVERIFY(s.visible);
            QVERIFY((c.unproject(s.pos, s.depth) - p).length() < 0.05F);
        }
    }

    void orbitPanZoom()
    {
        OrbitCamera c = cameraAt(UpAxis::PlusZ, QVector3D(0, 0, 1000), 2000);
        c.setAngles(0, 0);
        c.orbit(100, 0); // 0.4 degree per pixel
        QCOMPARE(c.yawDeg(), -40.0F);
        QCOMPARE(c.pitchDeg(), 0.0F);
        c.orbit(0, 1000); // clamped at the top
        QCOMPARE(c.pitchDeg(), 90.0F);
        QVERIFY(std::isfinite(c.screenUp().length()) && std::abs(c.screenUp().length() - 1.0F) < 1e-5F);
        c.orbit(0, -5000);
        QCOMPARE(c.pitchDeg(), -90.0F);

        // Pan: the point under the old centre follows the mouse.
        c.setAngles(-60, 20);
        const QVector3D old = c.target();
        c.pan(40, -25);
        QVERIFY2(near(c.project(old).pos, QPointF(440, 275), 0.05), qPrintable(show(c.project(old).pos)));
        QCOMPARE(c.distance(), 2000.0F);

        c.zoom(2.0F);
        QCOMPARE(c.distance(), 1000.0F);
        c.zoom(0.5F);
        QCOMPARE(c.distance(), 2000.0F);
        c.zoom(-1.0F); // ignored
        QCOMPARE(c.distance(), 2000.0F);
    }

    void fitBoxShowsEveryCorner()
    {
        for (QSizeF vp : { QSizeF(800, 600), QSizeF(300, 900), QSizeF(1600, 200) }) {
            OrbitCamera c = cameraAt(UpAxis::PlusZ);
            c.setViewport(vp);
            c.setAngles(-37, 25);
            const QVector3D lo(-2000, -500, 0), hi(3000, 700, 1800);
            c.fitBox(lo, hi);
            QCOMPARE(c.target(), 0.5F * (lo + hi));
            for (int k = 0; k < 8; ++k) {
                const QVector3D p((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(), (k & 4) ? hi.z() : lo.z());
                const ScreenPoint s = c.project(p);
                QVERIFY(s.visible);
                QVERIFY2(QRectF(QPointF(0, 0), vp).contains(s.pos), qPrintable(show(s.pos)));
            }
        }
    }

    void fitAllOnARealTrial()
    {
        // Every measured sample of the bundled OptiTrack walk (Y up), at every frame, lands
        // inside the viewport after fitting its bounds, from any of the preset directions.
        auto read = readTrialFile(TRAJFILL_SAMPLES_DIR "/walkingOptiTrack.c3d");
        QVERIFY(read.ok());
        const Trial& t = read->trial;
        const Bounds b = trialBounds(t, {}, nullptr, 100000);
        QVERIFY(!b.empty);
        for (PresetView v : { PresetView::Front, PresetView::Side, PresetView::Top }) {
            OrbitCamera c = cameraAt(UpAxis::PlusY);
            c.setViewport(QSizeF(640, 480));
            c.setPreset(v);
            c.fitBox(b.lo, b.hi);
            const Projector proj(c);
            std::size_t checked = 0;
            for (const Marker& m : t.markers) {
                for (std::size_t f = 0; f < t.frameCount(); ++f) {
                    if (!m.traj.valid[f])
                        continue;
                    const ScreenPoint s = proj.project(static_cast<float>(m.traj.x[f]), static_cast<float>(m.traj.y[f]),
                        static_cast<float>(m.traj.z[f]));
                    QVERIFY(s.visible && QRectF(0, 0, 640, 480).contains(s.pos));
                    ++checked;
                }
            }
            QVERIFY(checked > 30000);
        }
        // Sampling frames (what the widget does) still covers the trial within the fit margin.
        const Bounds sampled = trialBounds(t, {}, nullptr, 200);
        QVERIFY((sampled.hi - sampled.lo).length() > 0.9F * (b.hi - b.lo).length());
    }

    void segmentsAreClippedAtTheEye()
    {
        OrbitCamera c = cameraAt(UpAxis::PlusZ, {}, 1000);
        c.setAngles(0, 0);
        const Projector proj(c);
        QPointF a, b;
        // A segment from behind the eye to the target: drawn from the near plane on.
        QVERIFY(proj.projectSegment(c.eye() - 500.0F * c.forward(), c.target(), a, b));
        QVERIFY(near(b, QPointF(400, 300)));
        QVERIFY(std::isfinite(a.x()) && std::isfinite(a.y()));
        // Wholly behind: not drawn.
        QVERIFY(!proj.projectSegment(c.eye() - 500.0F * c.forward(), c.eye() - 100.0F * c.forward(), a, b));
    }

    void backToFrontAndPicking()
    {
        OrbitCamera c = cameraAt(UpAxis::PlusZ, {}, 1000);
        c.setPreset(PresetView::Front); // looking along +Y: larger y is farther
        std::vector<ScenePoint> pts = {
            { 0, QVector3D(0, 0, 0) }, // centre, depth 1000
            { 1, QVector3D(0, 300, 0) }, // centre, farther
            { 2, QVector3D(0, -300, 0) }, // centre, nearer
            { 3, QVector3D(100, 0, 0) }, // right of centre
            { 4, QVector3D(0, -2000, 0) }, // behind the eye
        };
        std::vector<ProjectedPoint> proj;
        projectBackToFront(Projector(c), pts, proj);
        QCOMPARE(proj.size(), std::size_t(4)); // the one behind the eye is dropped
        QCOMPARE(proj[0].index, 1);
        QCOMPARE(proj[3].index, 2);
        for (std::size_t i = 1; i < proj.size(); ++i)
            QVERIFY(proj[i - 1].depth >= proj[i].depth);

        // Three markers project to the centre: the nearest to the eye wins.
        QCOMPARE(pickNearest(proj, pts, QPointF(400, 300), 10), 2);
        const QPointF right = c.project(pts[3].pos).pos;
        QVERIFY(right.x() > 430);
        QCOMPARE(pickNearest(proj, pts, right + QPointF(3, -2), 10), 3);
        QCOMPARE(pickNearest(proj, pts, right + QPointF(30, 0), 10), -1);
        QCOMPARE(pickNearest({}, pts, right, 10), -1);
    }

    void framePointsPreviewFillsAndTrail()
    {
        Trial t = test::makeTrial(100, { "A", "B", "LKJC" }, [](std::size_t m, std::size_t i) {
            return std::array<double, 3> { double(i), 10.0 * double(m), 1000.0 };
        });
        t.markers[2].role = PointRole::Virtual;
        test::punch(t, 0, 40, 50);
        // Frames 60-69 of B were filled (an applied fill's record).
        FillRecord rec;
        rec.marker = "B";
        rec.range = { 60, 70 };
        rec.method = "linear";
        t.fills.push_back(rec);
        FillIndex fills;
        fills.rebuild(t);
        QVERIFY(fills.isFilled(1, 60) && fills.isFilled(1, 69));
        QVERIFY(!fills.isFilled(1, 70) && !fills.isFilled(0, 65));

        std::vector<ScenePoint> pts;
        collectScenePoints(t, 45, fills, nullptr, {}, pts);
        QCOMPARE(pts.size(), std::size_t(1)); // A missing, the virtual point hidden
        QCOMPARE(pts[0].marker, 1);
        collectScenePoints(t, 45, fills, nullptr, PointFilter { true }, pts);
        QCOMPARE(pts.size(), std::size_t(2));

        // The preview of A's gap puts A back at its previewed position, as Preview.
        const FillOutcome o = outcome(0, { 40, 50 }, QVector3D(7, 8, 9));
        collectScenePoints(t, 45, fills, &o, {}, pts);
        QCOMPARE(pts.size(), std::size_t(2));
        QCOMPARE(pts[0].marker, 0);
        QCOMPARE(pts[0].state, SampleState::Preview);
        QCOMPARE(pts[0].pos, QVector3D(7, 8, 9));
        QCOMPARE(pts[1].state, SampleState::Measured);
        collectScenePoints(t, 65, fills, &o, {}, pts);
        QCOMPARE(pts[1].marker, 1);
        QCOMPARE(pts[1].state, SampleState::Filled);
        QCOMPARE(pts[0].state, SampleState::Measured); // outside the preview: the trial's sample

        // Trail of A around frame 45, 10 frames each side: 35..55, missing 40..49 without preview.
        std::vector<TrailSegment> trail;
        collectTrail(t, 0, 45, 10, fills, nullptr, trail);
        QCOMPARE(trail.size(), std::size_t(4 + 5)); // 35-39 and 50-55
        for (const TrailSegment& s : trail)
            QCOMPARE(s.state, SampleState::Measured);
        collectTrail(t, 0, 45, 10, fills, &o, trail);
        QCOMPARE(trail.size(), std::size_t(20));
        const auto previewed = std::count_if(
            trail.begin(), trail.end(), [](const TrailSegment& s) { return s.state == SampleState::Preview; });
        QCOMPARE(previewed, std::ptrdiff_t(11)); // 39-40 ... 49-50
        collectTrail(t, 1, 65, 10, fills, nullptr, trail);
        const auto filled = std::count_if(
            trail.begin(), trail.end(), [](const TrailSegment& s) { return s.state == SampleState::Filled; });
        QCOMPARE(filled, std::ptrdiff_t(11));
        // Clamped at the trial's ends.
        collectTrail(t, 1, 2, 10, fills, nullptr, trail);
        QCOMPARE(trail.size(), std::size_t(12));
    }

    void playbackClock()
    {
        PlaybackClock c;
        c.setFrameRate(100);
        c.setFrameCount(150);
        c.setLoop(false);
        c.start(10, 1000.0);
        QVERIFY(c.isRunning());
        QCOMPARE(c.frameAt(1000.0), std::int64_t(10));
        QCOMPARE(c.frameAt(1500.0), std::int64_t(60)); // 0.5 s at 100 Hz
        c.setSpeed(2.0, 1500.0); // no jump when the speed changes
        QCOMPARE(c.frameAt(1500.0), std::int64_t(60));
        QCOMPARE(c.frameAt(1750.0), std::int64_t(110)); // 0.25 s at 200 frames/s
        QVERIFY(c.isRunning());
        QCOMPARE(c.frameAt(5000.0), std::int64_t(149)); // held at the last frame, stopped
        QVERIFY(!c.isRunning());
        // From the last frame, play starts again at the first.
        c.start(149, 0.0);
        QCOMPARE(c.frameAt(0.0), std::int64_t(0));
        // Loop wraps.
        c.setLoop(true);
        c.setSpeed(1.0, 0.0);
        c.start(100, 0.0);
        QCOMPARE(c.frameAt(1000.0), std::int64_t(50)); // 200 % 150
        QVERIFY(c.isRunning());
        // Speed limits.
        c.setSpeed(100.0, 0.0);
        QCOMPARE(c.speed(), PlaybackClock::kMaxSpeed);
        c.setSpeed(0.0, 0.0);
        QCOMPARE(c.speed(), PlaybackClock::kMinSpeed);
        // Slow: 0.1x at 160 Hz is 16 frames per second.
        PlaybackClock slow;
        slow.setFrameRate(160);
        slow.setFrameCount(1000);
        slow.setSpeed(0.1, 0.0);
        slow.start(0, 0.0);
        QCOMPARE(slow.frameAt(1000.0), std::int64_t(16));
    }
};

QTEST_GUILESS_MAIN(CameraTest)
#include "camera_test.moc"
