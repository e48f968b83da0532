// SPDX-License-Identifier: GPL-3.0-or-later
// Inter-marker methods (pattern, rigid body, PCA) and the automatic choice.
#include "trial_builders.h"

#include <trajfill/fill/donors.h>
#include <trajfill/fill/fill_method.h>

#include <cmath>
#include <gtest/gtest.h>

using namespace trajfill;

namespace {

Result<FillOutcome> fillWith(
    const std::string& id, const Trial& t, std::size_t marker, FrameRange gap, ParamValues params = {})
{
    return builtinFillMethods().find(id)->fill({ &t, marker, gap, std::move(params) });
}

double maxError(const FillOutcome& o, const Trial& truth, std::size_t marker)
{
    double e = 0;
    const auto& t = truth.markers[marker].traj;
    for (std::size_t i = 0; i < o.patch.x.size(); ++i) {
        const auto f = static_cast<std::size_t>(o.patch.range.begin) + i;
        e = std::max(e, std::hypot(o.patch.x[i] - t.x[f], o.patch.y[i] - t.y[f], o.patch.z[i] - t.z[f]));
    }
    return e;
}

/// A rigid body of 5 markers (body-fixed offsets) turning about a tilted axis while travelling on a
/// curve; marker 0 is the target. Fully rigid, so rigid-body fill must be exact.
Trial rigidTrial(std::size_t frames = 150)
{
    return test::makeTrial(frames, { "T", "D1", "D2", "D3", "D4" }, [](std::size_t m, std::size_t i) {
        const double t = static_cast<double>(i) * 0.03;
        const double off[5][3] = { { 40, 10, -20 }, { 0, 0, 0 }, { 100, 0, 0 }, { 0, 80, 0 }, { 20, 30, 90 } };
        // Rotation: about z by a, then about x by b.
        const double a = 1.5 * std::sin(t), b = 0.6 * std::cos(0.7 * t);
        const double* o = off[m];
        const double x1 = std::cos(a) * o[0] - std::sin(a) * o[1], y1 = std::sin(a) * o[0] + std::cos(a) * o[1],
                     z1 = o[2];
        const double y2 = std::cos(b) * y1 - std::sin(b) * z1, z2 = std::sin(b) * y1 + std::cos(b) * z1;
        return std::array<double, 3> { 500.0 * t + x1, 300.0 * std::sin(t) + y2, 800.0 + 100.0 * std::cos(2 * t) + z2 };
    });
}

} // namespace

TEST(PatternFill, ExactWhenTheTargetIsTheDonorPlusAConstant)
{
    const Trial truth = test::makeTrial(100, { "T", "D", "Far" }, [](std::size_t m, std::size_t i) {
        const double t = static_cast<double>(i) * 0.07;
        const double dx = 300 * std::sin(t), dy = 100 * std::cos(1.3 * t), dz = 50 * t * t;
        if (m == 0)
            return std::array<double, 3> { dx + 12, dy - 40, dz + 7 };
        if (m == 1)
            return std::array<double, 3> { dx, dy, dz };
        return std::array<double, 3> { 5.0 * std::cos(3 * t) * 100, 2000.0, -100.0 * t };
    });
    Trial t = truth;
    test::punch(t, 0, 40, 70);
    auto r = fillWith("pattern", t, 0, { 40, 70 });
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_LT(maxError(*r, truth, 0), 1e-9);
    EXPECT_EQ(r->donors, (std::vector<std::size_t> { 1 })) << "auto must pick the donor at constant distance";
    EXPECT_NE(r->note.find("donor D"), std::string::npos) << r->note;
    // Linear alone is far off on this curve: the donor is what makes it exact.
    auto lin = fillWith("linear", t, 0, { 40, 70 });
    ASSERT_TRUE(lin);
    EXPECT_GT(maxError(*lin, truth, 0), 10.0);

    ParamValues p;
    p.set("donor", "Far");
    auto far = fillWith("pattern", t, 0, { 40, 70 }, p);
    ASSERT_TRUE(far);
    EXPECT_GT(maxError(*far, truth, 0), 10.0) << "the chosen donor must be used";
}

TEST(PatternFill, RefusesADonorMissingInTheGapAndNamesTheFrames)
{
    Trial t = test::makeHelix(100, 2);
    test::punch(t, 0, 40, 50);
    test::punch(t, 1, 44, 47);
    ParamValues p;
    p.set("donor", "M2");
    auto r = fillWith("pattern", t, 0, { 40, 50 }, p);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::NotEnoughDonors);
    // File numbering: first frame 1, so indexes 44..46 are frames 45-47.
    EXPECT_EQ(r.error().message, "donor M2 is missing in frames 45-47");
    p.set("donor", "NOPE");
    auto u = fillWith("pattern", t, 0, { 40, 50 }, p);
    ASSERT_FALSE(u);
    EXPECT_EQ(u.error().code, ErrorCode::InvalidArgument);
    EXPECT_NE(u.error().message.find("NOPE"), std::string::npos);
}

TEST(RigidBodyFill, ExactUnderRigidMotion)
{
    const Trial truth = rigidTrial();
    Trial t = truth;
    test::punch(t, 0, 50, 90);
    auto r = fillWith("rigid-body", t, 0, { 50, 90 });
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_LT(maxError(*r, truth, 0), 1e-8);
    EXPECT_GE(r->donors.size(), 3u);
    ParamValues p;
    p.set("donors", "D1,D2,D3");
    auto c = fillWith("rigid-body", t, 0, { 50, 90 }, p);
    ASSERT_TRUE(c) << c.error().message;
    EXPECT_LT(maxError(*c, truth, 0), 1e-8);
    EXPECT_EQ(c->donors, (std::vector<std::size_t> { 1, 2, 3 }));
    // Single-marker methods cannot follow the rotation over 40 frames.
    auto s = fillWith("cubic-spline", t, 0, { 50, 90 });
    ASSERT_TRUE(s);
    EXPECT_GT(maxError(*s, truth, 0), 1.0);
}

TEST(RigidBodyFill, RefusesTooFewOrCollinearDonors)
{
    Trial t = rigidTrial();
    test::punch(t, 0, 50, 60);
    ParamValues two;
    two.set("donors", "D1,D2");
    auto r = fillWith("rigid-body", t, 0, { 50, 60 }, two);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::NotEnoughDonors);
    EXPECT_EQ(r.error().message, "needs at least 3 donor markers; 2 given");

    Trial line = test::makeTrial(80, { "T", "A", "B", "C" }, [](std::size_t m, std::size_t i) {
        const double u = static_cast<double>(i) * 0.05;
        return std::array<double, 3> { 100.0 * u + 50.0 * static_cast<double>(m), 10.0 * u, m == 0 ? 40.0 : 0.0 };
    });
    test::punch(line, 0, 30, 40);
    ParamValues abc;
    abc.set("donors", "A,B,C");
    auto l = fillWith("rigid-body", line, 0, { 30, 40 }, abc);
    ASSERT_FALSE(l);
    EXPECT_NE(l.error().message.find("one line"), std::string::npos) << l.error().message;
}

TEST(PcaFill, ReconstructsLowRankMovement)
{
    // 8 markers whose coordinates are fixed mixtures of 2 smooth sources plus per-marker offsets:
    // rank 2 after removing the mean, the setting PCA reconstruction is built for.
    const Trial truth =
        test::makeTrial(300, { "A", "B", "C", "D", "E", "F", "G", "H" }, [](std::size_t m, std::size_t i) {
            const double t = static_cast<double>(i) * 0.04;
            const double s1 = std::sin(t), s2 = std::cos(2.3 * t + 0.4);
            const double k = static_cast<double>(m);
            return std::array<double, 3> { 100 * k + (20 + 5 * k) * s1 + (3 * k - 8) * s2,
                50 * k - (10 + 2 * k) * s1 + (15 - k) * s2, 900 + 7 * k + (4 * k) * s1 + 12 * s2 };
        });
    Trial t = truth;
    test::punch(t, 3, 120, 180);
    auto r = fillWith("pca", t, 3, { 120, 180 });
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_LT(maxError(*r, truth, 3), 0.5) << r->note;
    auto lin = fillWith("linear", t, 3, { 120, 180 });
    ASSERT_TRUE(lin);
    EXPECT_GT(maxError(*lin, truth, 3), 10 * maxError(*r, truth, 3) + 1.0);
}

TEST(PcaFill, EdgeCorrectionMeetsTheMeasuredDataAtBothEdges)
{
    // Low-rank movement as above, but the target also carries a slow movement of its own that no
    // other marker shares: the reconstruction misses it and, uncorrected, steps at the gap edges.
    const Trial truth =
        test::makeTrial(300, { "A", "B", "C", "D", "E", "F", "G", "H" }, [](std::size_t m, std::size_t i) {
            const double t = static_cast<double>(i) * 0.04;
            const double s1 = std::sin(t), s2 = std::cos(2.3 * t + 0.4);
            const double k = static_cast<double>(m);
            const double own = m == 3 ? 8.0 * std::sin(0.5 * t) : 0.0;
            return std::array<double, 3> { 100 * k + (20 + 5 * k) * s1 + (3 * k - 8) * s2 + own,
                50 * k - (10 + 2 * k) * s1 + (15 - k) * s2 - own, 900 + 7 * k + (4 * k) * s1 + 12 * s2 };
        });
    Trial t = truth;
    const FrameRange gap { 120, 130 };
    test::punch(t, 3, gap.begin, gap.end);
    ParamValues off;
    off.set("edge-correction", "false");
    auto plain = fillWith("pca", t, 3, gap, off);
    auto corrected = fillWith("pca", t, 3, gap);
    ASSERT_TRUE(plain) << plain.error().message;
    ASSERT_TRUE(corrected) << corrected.error().message;
    const auto& tr = truth.markers[3].traj;
    // Error at the first and last gap frame (the evaluation's edge jump).
    auto edgeError = [&](const FillOutcome& o) {
        const std::size_t last = o.patch.x.size() - 1;
        const auto f0 = static_cast<std::size_t>(gap.begin), f1 = static_cast<std::size_t>(gap.end - 1);
        return 0.5
            * (std::hypot(o.patch.x[0] - tr.x[f0], o.patch.y[0] - tr.y[f0], o.patch.z[0] - tr.z[f0])
                + std::hypot(o.patch.x[last] - tr.x[f1], o.patch.y[last] - tr.y[f1], o.patch.z[last] - tr.z[f1]));
    };
    EXPECT_GT(edgeError(*plain), 1.0) << plain->note;
    EXPECT_LT(edgeError(*corrected), 0.05 * edgeError(*plain)) << corrected->note;
    EXPECT_LT(maxError(*corrected, truth, 3), maxError(*plain, truth, 3));
    // The corrected fill continues the measured data: the step from the last measured frame to the
    // first filled one is the true movement's step (about 0.3 mm/frame here), not the uncorrected offset.
    const auto b = static_cast<std::size_t>(gap.begin - 1);
    const double stepTrue = std::hypot(tr.x[b + 1] - tr.x[b], tr.y[b + 1] - tr.y[b], tr.z[b + 1] - tr.z[b]);
    const double stepFill =
        std::hypot(corrected->patch.x[0] - tr.x[b], corrected->patch.y[0] - tr.y[b], corrected->patch.z[0] - tr.z[b]);
    EXPECT_NEAR(stepFill, stepTrue, 0.05);
    EXPECT_NE(corrected->note.find("edge-corrected"), std::string::npos) << corrected->note;
    EXPECT_EQ(plain->note.find("edge-corrected"), std::string::npos) << plain->note;
}

TEST(PcaFill, DistanceConstraintsKeepTheDistanceToAHingePartner)
{
    // T swings on a 250 mm link about marker P through +-50 degrees; P and six more markers move
    // as parts of a walking-like body. The swing's sine and cosine hold harmonics that no other
    // marker carries, so the linear reconstruction drifts off the circle mid-gap; only P keeps a
    // constant distance to T, which the constraint restores.
    const Trial truth =
        test::makeTrial(400, { "T", "P", "M2", "M3", "M4", "M5", "M6", "M7" }, [](std::size_t m, std::size_t i) {
            const double t = static_cast<double>(i) / 100.0;
            auto body = [t](double md) {
                return std::array<double, 3> { 300.0 * std::sin(0.5 * t) + 80.0 * md + 30.0 * std::sin(6.0 * t + md),
                    200.0 * md + 20.0 * std::cos(6.0 * t + 0.5 * md),
                    900.0 + 40.0 * md + 15.0 * std::sin(12.0 * t + md) };
            };
            if (m > 0)
                return body(static_cast<double>(m));
            const auto p = body(1.0);
            const double a = 0.9 * std::sin(6.0 * t + 0.3);
            return std::array<double, 3> { p[0] + 250.0 * std::sin(a), p[1], p[2] - 250.0 * std::cos(a) };
        });
    Trial t = truth;
    const FrameRange gap { 150, 200 };
    test::punch(t, 0, gap.begin, gap.end);
    ParamValues off, on;
    off.set("distance-constraint", "false");
    on.set("distance-constraint", "true");
    auto plain = fillWith("pca", t, 0, gap, off);
    auto kept = fillWith("pca", t, 0, gap, on);
    ASSERT_TRUE(plain && kept);
    EXPECT_EQ(plain->note.find("distances to"), std::string::npos) << plain->note;
    EXPECT_NE(kept->note.find("distance to 1 marker kept"), std::string::npos) << kept->note;
    const double ePlain = maxError(*plain, truth, 0), eKept = maxError(*kept, truth, 0);
    EXPECT_GT(ePlain, 5.0);
    // The radial part of the error goes; the tangential part stays.
    EXPECT_LT(eKept, 0.85 * ePlain) << ePlain << " " << eKept;
    // The distance to the hinge stays at 250 mm, which the plain fill does not.
    const auto& p = truth.markers[1].traj;
    auto worstLinkError = [&](const FillOutcome& o) {
        double worst = 0.0;
        for (std::size_t i = 0; i < o.patch.x.size(); ++i) {
            const auto f = static_cast<std::size_t>(gap.begin) + i;
            worst = std::max(worst,
                std::abs(std::hypot(o.patch.x[i] - p.x[f], o.patch.y[i] - p.y[f], o.patch.z[i] - p.z[f]) - 250.0));
        }
        return worst;
    };
    EXPECT_LT(worstLinkError(*kept), 0.1 * worstLinkError(*plain)) << worstLinkError(*plain);
    // local-pca constrains by default; a partner count outside 1-12 is refused.
    auto local = fillWith("local-pca", t, 0, gap);
    ASSERT_TRUE(local);
    EXPECT_NE(local->note.find("distance to 1 marker kept"), std::string::npos) << local->note;
    ParamValues bad;
    bad.set("partners", "0");
    EXPECT_FALSE(fillWith("local-pca", t, 0, gap, bad));
}

TEST(PcaFill, LocalFrameMakesRigidMotionExact)
{
    // Five markers of one rigid body turning by up to 1.5 rad: in world axes the coordinates are
    // not a linear mixture of a few sources, so PCA is close but not exact; in the frame fitted to
    // the donors (step 3) every coordinate is constant and the reconstruction is exact.
    const Trial truth = rigidTrial(300);
    Trial t = truth;
    test::punch(t, 0, 140, 170);
    auto local = fillWith("pca", t, 0, { 140, 170 });
    ASSERT_TRUE(local) << local.error().message;
    EXPECT_LT(maxError(*local, truth, 0), 1e-6) << local->note;
    EXPECT_NE(local->note.find("local frame of 4 markers"), std::string::npos) << local->note;
    ParamValues world;
    world.set("frame-markers", "0");
    auto global = fillWith("pca", t, 0, { 140, 170 }, world);
    ASSERT_TRUE(global) << global.error().message;
    EXPECT_GT(maxError(*global, truth, 0), 0.05) << global->note;
    EXPECT_EQ(global->note.find("local frame"), std::string::npos) << global->note;
    ParamValues bad;
    bad.set("frame-markers", "13");
    EXPECT_FALSE(fillWith("pca", t, 0, { 140, 170 }, bad));
}

TEST(PcaFill, LocalFrameFollowsATrialThatChanged)
{
    // The per-frame rotations are kept between fills of one thread (auto's test gaps share them).
    // A second trial with the same markers and the same first frame, but turned by 90 degrees from
    // frame 100 on, must get rotations of its own: its fill is exact too.
    const Trial first = rigidTrial(300);
    Trial turned = first;
    for (auto& m : turned.markers)
        for (std::size_t i = 100; i < m.traj.x.size(); ++i) {
            const double x = m.traj.x[i], y = m.traj.y[i];
            m.traj.x[i] = -y + 1000.0;
            m.traj.y[i] = x;
        }
    for (const Trial* truth : { &first, static_cast<const Trial*>(&turned) }) {
        Trial t = *truth;
        test::punch(t, 0, 140, 170);
        auto r = fillWith("pca", t, 0, { 140, 170 });
        ASSERT_TRUE(r) << r.error().message;
        EXPECT_LT(maxError(*r, *truth, 0), 1e-6) << r->note;
    }
}

TEST(PcaFill, CollinearFrameMarkersKeepTheWorldAxes)
{
    // Three donors on one straight line leave the turn about that line undetermined: PCA keeps the
    // world axes (only the centroid removed) rather than fitting an arbitrary roll.
    const Trial truth = test::makeTrial(300, { "T", "A", "B", "C" }, [](std::size_t m, std::size_t i) {
        const double t = static_cast<double>(i) * 0.03;
        const double a = 0.8 * std::sin(t);
        const double along = m == 0 ? 50.0 : 100.0 * static_cast<double>(m);
        const double side = m == 0 ? 40.0 : 0.0;
        return std::array<double, 3> { 300.0 * t + std::cos(a) * along - std::sin(a) * side,
            std::sin(a) * along + std::cos(a) * side, 900.0 + 20.0 * std::sin(2 * t) };
    });
    Trial t = truth;
    test::punch(t, 0, 140, 170);
    auto r = fillWith("pca", t, 0, { 140, 170 });
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(r->note.find("local frame"), std::string::npos) << r->note;
    EXPECT_LT(maxError(*r, truth, 0), 5.0) << r->note;
}

TEST(PcaFill, RefusesWithoutDonors)
{
    Trial t = test::makeHelix(100, 2);
    test::punch(t, 0, 40, 60);
    auto r = fillWith("pca", t, 0, { 40, 60 });
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::NotEnoughDonors);
}

TEST(AutoFill, PicksAnExactMethodAndReportsIt)
{
    const Trial truth = rigidTrial(300);
    Trial t = truth;
    test::punch(t, 0, 140, 170);
    auto r = fillWith("auto", t, 0, { 140, 170 });
    ASSERT_TRUE(r) << r.error().message;
    // Rigid motion: rigid-body, and PCA in its local frame, are exact on every test gap, so
    // nothing beats them; auto picks one of them and names it.
    EXPECT_TRUE(r->chosenMethod == "rigid-body" || r->chosenMethod == "pca" || r->chosenMethod == "local-pca")
        << r->note;
    EXPECT_LT(maxError(*r, truth, 0), 1e-6);
    EXPECT_EQ(r->note.rfind("auto: " + r->chosenMethod, 0), 0u) << r->note;
}

TEST(AutoFill, OnASingleMarkerCubicPicksAMethodExactOnCubics)
{
    const Trial truth = test::makeTrial(200, { "P" }, [](std::size_t, std::size_t i) {
        const double u = static_cast<double>(i) / 50.0;
        return std::array<double, 3> { u * u * u - 2 * u, 3 * u * u, -u * u * u + u };
    });
    Trial t = truth;
    test::punch(t, 0, 90, 100);
    auto r = fillWith("auto", t, 0, { 90, 100 });
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_LT(maxError(*r, truth, 0), 1e-6) << r->chosenMethod;
    EXPECT_NE(r->chosenMethod, "linear");
    EXPECT_NE(r->chosenMethod, "lagrange2");
}

TEST(AutoFill, NeverRefusesALongGapInAShortTrial)
{
    // 150 frames, a 100-frame gap: no stretch of the marker is long enough to test on, so auto
    // tests on the same frames punched into its neighbours and still fills, with an estimate.
    Trial t = test::makeHelix(150, 6);
    const Trial truth = t;
    test::punch(t, 0, 25, 125);
    auto r = fillWith("auto", t, 0, { 25, 125 });
    ASSERT_TRUE(r) << r.error().message;
    ASSERT_TRUE(r->estimate.has_value()) << r->note;
    EXPECT_GT(r->estimate->tests, 0);
    EXPECT_NE(r->note.find("in neighbours"), std::string::npos) << r->note;
    EXPECT_LT(maxError(*r, truth, 0), 1.0) << r->note;
}

TEST(AutoFill, FallsBackWhenThereIsNowhereToTest)
{
    // One marker, 30 frames: nothing to test on, so the documented fallback order decides.
    Trial t = test::makeHelix(30, 1);
    test::punch(t, 0, 5, 25);
    auto r = fillWith("auto", t, 0, { 5, 25 });
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_FALSE(r->estimate.has_value());
    EXPECT_NE(r->note.find("nothing to test on"), std::string::npos) << r->note;
}

TEST(Donors, ModelOutputsAreNotDonors)
{
    auto moving = [](std::size_t f, std::size_t m) {
        return std::array<double, 3> { static_cast<double>(f) + 10.0 * static_cast<double>(m), 1.0, 2.0 };
    };
    Trial t = test::makeTrial(
        3, { "LANK", "LTIO", "LKneeAngles", "*12", "PELO", "LTHI", "CentreOfMass", "LTIA", "PELA" }, moving);
    assignPointRoles(t);
    EXPECT_EQ(physicalMarkers(t), (std::vector<std::size_t> { 0, 5 }));
    EXPECT_TRUE(isModelOutput(t, 1));
    EXPECT_FALSE(isModelOutput(t, 0));
    // Vicon subject prefixes do not hide a bone point.
    Trial p = test::makeTrial(3, { "Sub:LANK", "Sub:LTIO", "Sub:LTIL" }, moving);
    assignPointRoles(p);
    EXPECT_EQ(physicalMarkers(p), (std::vector<std::size_t> { 0 }));
    // The user's overrides win over the role.
    p.markers[1].donorUse = DonorUse::Always;
    p.markers[0].donorUse = DonorUse::Never;
    EXPECT_EQ(physicalMarkers(p), (std::vector<std::size_t> { 1 }));
}
