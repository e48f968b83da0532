// SPDX-License-Identifier: GPL-3.0-or-later
#include "fault_injection.h"
#include "trial_builders.h"

#include <trajfill/check/problems.h>
#include <trajfill/io/formats.h>

#include <gtest/gtest.h>

using namespace trajfill;

namespace {

Trial readSample(const std::string& name)
{
    auto r = readTrialFile(std::string(TRAJFILL_SAMPLES_DIR) + "/" + name);
    EXPECT_TRUE(static_cast<bool>(r)) << name;
    return r ? r->trial : Trial {};
}

} // namespace

TEST(Check, KindNames)
{
    for (auto k : allProblemKinds())
        EXPECT_EQ(problemKindFromString(toString(k)), k);
    EXPECT_FALSE(problemKindFromString("nope"));
}

TEST(Check, LeftRightCounterpart)
{
    Trial t = test::makeTrial(
        10, { "LANK", "RANK", "s:l_knee", "s:r_knee", "HeadLeft", "C7" }, [](std::size_t m, std::size_t f) {
            return std::array<double, 3> { double(m), double(f), 0.0 };
        });
    EXPECT_EQ(leftRightCounterpart(t, 0), 1);
    EXPECT_EQ(leftRightCounterpart(t, 1), 0);
    EXPECT_EQ(leftRightCounterpart(t, 2), 3);
    EXPECT_EQ(leftRightCounterpart(t, 5), -1);
}

// The real trials as they are: PiG_Motion-FlatFoot-Hole (Vicon, 35 complete markers) has no problem at all;
// walkingOptiTrack (OptiTrack raw, 3361 frames) has at most 1 per 1,000 frames (docs/check.md lists them).
TEST(Check, CleanRealTrialsFewFalseProblems)
{
    const Trial pig = readSample("PiG_Motion-FlatFoot-Hole.c3d");
    const auto p1 = findProblems(pig);
    for (const auto& p : p1)
        ADD_FAILURE() << toString(p.kind) << ": " << p.reason;
    const Trial opti = readSample("walkingOptiTrack.c3d");
    const auto p2 = findProblems(opti);
    EXPECT_LE(1000.0 * static_cast<double>(p2.size()) / static_cast<double>(opti.frameCount()), 1.0);
    for (const auto& p : p2) {
        EXPECT_EQ(p.firstFileFrame, opti.toFileFrame(p.frames.begin));
        EXPECT_EQ(p.lastFileFrame, opti.toFileFrame(p.frames.end - 1));
        EXPECT_FALSE(p.reason.empty());
        EXPECT_FALSE(p.fixText.empty());
        for (auto m : p.markers)
            EXPECT_TRUE(m < opti.markers.size());
    }
}

namespace {

double recall(const Trial& clean, ProblemKind kind, int runs, std::vector<std::string>& missed)
{
    int tried = 0, found = 0;
    for (int seed = 1; seed <= runs; ++seed) {
        Trial t = clean;
        std::mt19937_64 rng(static_cast<std::uint64_t>(seed) * 7919u + static_cast<std::uint64_t>(kind));
        const auto fault = test::injectFault(t, kind, rng);
        if (!fault)
            continue;
        ++tried;
        if (test::detected(findProblems(t), *fault))
            ++found;
        else
            missed.push_back(fault->what);
    }
    EXPECT_GT(tried, runs / 2) << toString(kind);
    return tried ? static_cast<double>(found) / tried : 0.0;
}

} // namespace

// Faults injected with seeds into the Vicon Plug-in Gait walk: every spike, swap, frozen stretch and edge
// fragment is found (at least 95% of each).
TEST(Check, RecallInjectedFaultsPig)
{
    const Trial pig = readSample("PiG_Motion-FlatFoot-Hole.c3d");
    for (auto kind : { ProblemKind::Spike, ProblemKind::Swap, ProblemKind::Frozen, ProblemKind::EdgeJump }) {
        std::vector<std::string> missed;
        const double r = recall(pig, kind, 20, missed);
        EXPECT_GE(r, 0.95) << toString(kind) << " missed: " << (missed.empty() ? "" : missed.front());
    }
}

TEST(Check, RecallInjectedFaultsOptiTrack)
{
    const Trial opti = readSample("walkingOptiTrack.c3d");
    for (auto kind : { ProblemKind::Spike, ProblemKind::Swap, ProblemKind::Frozen, ProblemKind::EdgeJump }) {
        std::vector<std::string> missed;
        const double r = recall(opti, kind, 20, missed);
        EXPECT_GE(r, 0.95) << toString(kind) << " missed: " << (missed.empty() ? "" : missed.front());
    }
}

// One spike, reported in the file's numbering with its fix; only that kind with --kinds.
TEST(Check, SpikeReportInFileFrames)
{
    Trial t = readSample("PiG_Motion-FlatFoot-Hole.c3d");
    const int m = t.findMarkerByName("LANK");
    ASSERT_GE(m, 0);
    auto& tr = t.markers[static_cast<std::size_t>(m)].traj;
    for (std::int64_t f = 100; f < 103; ++f)
        tr.set(f, tr.x[std::size_t(f)] + 40.0, tr.y[std::size_t(f)], tr.z[std::size_t(f)]);
    CheckOptions o;
    o.kinds = { ProblemKind::Spike };
    const auto ps = findProblems(t, o);
    ASSERT_EQ(ps.size(), 1u);
    EXPECT_EQ(ps[0].kind, ProblemKind::Spike);
    EXPECT_EQ(ps[0].markers, std::vector<std::size_t> { std::size_t(m) });
    EXPECT_EQ(ps[0].frames, (FrameRange { 100, 103 }));
    EXPECT_EQ(ps[0].firstFileFrame, t.firstFrame + 100);
    EXPECT_EQ(ps[0].lastFileFrame, t.firstFrame + 102);
    EXPECT_EQ(ps[0].fix, FixKind::DeleteAndFill);
    EXPECT_NE(ps[0].reason.find("40.0 mm"), std::string::npos) << ps[0].reason;
    o.kinds = { ProblemKind::Frozen };
    EXPECT_TRUE(findProblems(t, o).empty());
}

// Model outputs and virtual points are never judged: a spike in an angle is not a problem.
TEST(Check, OnlyPhysicalMarkers)
{
    Trial t = readSample("PiG_Motion-FlatFoot-Hole.c3d");
    std::size_t judged = 0;
    for (std::size_t m = 0; m < t.markers.size(); ++m) {
        if (t.markers[m].role == PointRole::Marker)
            continue;
        auto& tr = t.markers[m].traj;
        if (!tr.isValid(150) || !tr.isValid(149) || !tr.isValid(151))
            continue;
        tr.set(150, tr.x[150] + 500.0, tr.y[150], tr.z[150]);
        ++judged;
    }
    ASSERT_GT(judged, 10u);
    EXPECT_TRUE(findProblems(t).empty());
}

// A head marker knocked 40 mm away from its neighbour RFHD for 40 frames: segment-length drift of a pair
// learned from the trial (its distance's robust SD is small); nothing for the clean trial.
TEST(Check, DriftOfALearnedRigidPair)
{
    Trial t = readSample("PiG_Motion-FlatFoot-Hole.c3d");
    CheckOptions o;
    o.kinds = { ProblemKind::Drift };
    EXPECT_TRUE(findProblems(t, o).empty());
    const int m = t.findMarkerByName("LFHD"), r = t.findMarkerByName("RFHD");
    ASSERT_GE(m, 0);
    ASSERT_GE(r, 0);
    auto& tr = t.markers[static_cast<std::size_t>(m)].traj;
    const auto& rr = t.markers[static_cast<std::size_t>(r)].traj;
    for (std::size_t f = 230; f < 270; ++f) {
        const double dx = tr.x[f] - rr.x[f], dy = tr.y[f] - rr.y[f], dz = tr.z[f] - rr.z[f];
        const double k = 40.0 / std::hypot(dx, dy, dz);
        tr.set(std::int64_t(f), tr.x[f] + dx * k, tr.y[f] + dy * k, tr.z[f] + dz * k);
    }
    const auto ps = findProblems(t, o);
    ASSERT_FALSE(ps.empty());
    bool withLpsi = false;
    for (const auto& p : ps) {
        EXPECT_EQ(p.kind, ProblemKind::Drift);
        EXPECT_EQ(p.markers.size(), 2u);
        EXPECT_EQ(p.fix, FixKind::Inspect);
        withLpsi = withLpsi || p.markers[0] == std::size_t(m) || p.markers[1] == std::size_t(m);
        EXPECT_GE(p.frames.begin, 230);
        EXPECT_LE(p.frames.end, 270);
    }
    EXPECT_TRUE(withLpsi);
}

// The middle of a gap punched into LANK moved to an unlabelled "*99": a fragment to assign to LANK; the same
// point far from LANK's edges is not.
TEST(Check, UnlabelledFragmentContinuesAGap)
{
    Trial t = readSample("PiG_Motion-FlatFoot-Hole.c3d");
    const int m = t.findMarkerByName("LANK");
    ASSERT_GE(m, 0);
    Marker u;
    u.label = "*99";
    u.role = PointRole::Unlabeled;
    u.traj.resize(t.frameCount());
    auto& tr = t.markers[static_cast<std::size_t>(m)].traj;
    for (std::int64_t f = 100; f < 130; ++f) {
        if (f >= 105 && f < 125)
            u.traj.set(f, tr.x[std::size_t(f)], tr.y[std::size_t(f)], tr.z[std::size_t(f)]);
        tr.clear(f);
    }
    t.markers.push_back(u);
    CheckOptions o;
    o.kinds = { ProblemKind::Fragment };
    auto ps = findProblems(t, o);
    ASSERT_EQ(ps.size(), 1u);
    EXPECT_EQ(ps[0].markers, (std::vector<std::size_t> { std::size_t(m), t.markers.size() - 1 }));
    EXPECT_EQ(ps[0].frames, (FrameRange { 105, 125 }));
    EXPECT_EQ(ps[0].fix, FixKind::AssignFragment);
    EXPECT_NE(ps[0].fixText.find("*99"), std::string::npos);
    auto& ut = t.markers.back().traj;
    for (std::int64_t f = 105; f < 125; ++f)
        ut.set(f, ut.x[std::size_t(f)] + 300.0, ut.y[std::size_t(f)], ut.z[std::size_t(f)]);
    EXPECT_TRUE(findProblems(t, o).empty());
}

// Swap not at a gap, between left and right: the reason and fix name both markers and the frames in the
// file's numbering.
TEST(Check, LeftRightSwapReported)
{
    Trial t = readSample("PiG_Motion-FlatFoot-Hole.c3d");
    const int a = t.findMarkerByName("LKNE"), b = t.findMarkerByName("RKNE");
    ASSERT_GE(a, 0);
    ASSERT_GE(b, 0);
    auto& ta = t.markers[std::size_t(a)].traj;
    auto& tb = t.markers[std::size_t(b)].traj;
    for (std::size_t f = 120; f < 160; ++f) {
        std::swap(ta.x[f], tb.x[f]);
        std::swap(ta.y[f], tb.y[f]);
        std::swap(ta.z[f], tb.z[f]);
    }
    CheckOptions o;
    o.kinds = { ProblemKind::Swap };
    const auto ps = findProblems(t, o);
    ASSERT_EQ(ps.size(), 1u);
    EXPECT_EQ(ps[0].frames, (FrameRange { 120, 160 }));
    EXPECT_EQ(ps[0].fix, FixKind::SwapRange);
    EXPECT_EQ(ps[0].fixText,
        "swap LKNE,RKNE over " + std::to_string(t.firstFrame + 120) + "-" + std::to_string(t.firstFrame + 159));
}

// Degenerate trials give an empty list, never a crash: no markers, 2 frames, a marker never seen, every other
// frame missing, a trial in metres (thresholds stay in mm: a 30 mm spike is 0.03 m).
TEST(Check, DegenerateTrialsAndUnits)
{
    EXPECT_TRUE(findProblems(Trial {}).empty());
    EXPECT_TRUE(findProblems(test::makeHelix(2, 3)).empty());
    Trial t = test::makeHelix(400, 4);
    for (std::int64_t f = 0; f < 400; ++f)
        t.markers[0].traj.clear(f);
    for (std::int64_t f = 0; f < 400; f += 2)
        t.markers[1].traj.clear(f);
    EXPECT_NO_THROW(findProblems(t));
    Trial pig = readSample("PiG_Motion-FlatFoot-Hole.c3d");
    for (auto& m : pig.markers)
        for (std::size_t f = 0; f < m.traj.frameCount(); ++f) {
            m.traj.x[f] /= 1000.0;
            m.traj.y[f] /= 1000.0;
            m.traj.z[f] /= 1000.0;
        }
    pig.units = "m";
    EXPECT_TRUE(findProblems(pig).empty());
    const int m = pig.findMarkerByName("RHEE");
    ASSERT_GE(m, 0);
    auto& tr = pig.markers[std::size_t(m)].traj;
    tr.set(200, tr.x[200], tr.y[200] + 0.03, tr.z[200]);
    const auto ps = findProblems(pig);
    ASSERT_EQ(ps.size(), 1u);
    EXPECT_EQ(ps[0].kind, ProblemKind::Spike);
    EXPECT_NEAR(ps[0].measured, 60.0, 3.0) << ps[0].reason; // a 30 mm one-frame spike: 2 x 30 mm/frame^2
}
