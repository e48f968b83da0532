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

namespace {

/// The physical markers of `t` nearest to `m` by median distance, nearest first.
std::vector<std::size_t> nearestMarkers(const Trial& t, std::size_t m)
{
    std::vector<std::pair<double, std::size_t>> ds;
    const auto& a = t.markers[m].traj;
    for (auto b : physicalMarkers(t)) {
        if (b == m)
            continue;
        const auto& u = t.markers[b].traj;
        std::vector<double> d;
        for (std::size_t f = 0; f < a.frameCount(); ++f)
            if (a.valid[f] && u.valid[f])
                d.push_back(std::hypot(a.x[f] - u.x[f], a.y[f] - u.y[f], a.z[f] - u.z[f]));
        if (d.empty())
            continue;
        std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
        ds.emplace_back(d[d.size() / 2], b);
    }
    std::sort(ds.begin(), ds.end());
    std::vector<std::size_t> r;
    for (const auto& [d, b] : ds)
        r.push_back(b);
    return r;
}

void shift(Trajectory& t, std::int64_t b, std::int64_t e, double dx, double dy, double dz)
{
    for (std::int64_t f = b; f < e; ++f) {
        const auto i = static_cast<std::size_t>(f);
        t.set(f, t.x[i] + dx, t.y[i] + dy, t.z[i] + dz);
    }
}

std::size_t countKind(const std::vector<Problem>& ps, ProblemKind k)
{
    return static_cast<std::size_t>(std::count_if(ps.begin(), ps.end(), [&](const Problem& p) { return p.kind == k; }));
}

} // namespace

// A whole body that jolts for 3 frames (as both feet of CMU 16_07 do landing from a jump, frames 312-319: each
// foot marker leaves its path by 15-30 mm, its neighbours by 20-30 mm, in directions that differ as the foot
// rotates) is movement, not 9 spikes: the neighbours' own excursions share it (spikeSharedNeighbours).
TEST(Check, WholeClusterJoltIsNotASpike)
{
    Trial t = readSample("PiG_Motion-FlatFoot-Hole.c3d");
    std::size_t i = 0;
    for (auto m : physicalMarkers(t)) {
        const double angle = 2.39996 * static_cast<double>(i++); // the golden angle: neighbours differ
        shift(t.markers[m].traj, 150, 153, 30.0 * std::cos(angle), 30.0 * std::sin(angle), 0.0);
    }
    CheckOptions o;
    o.kinds = { ProblemKind::Spike };
    for (const auto& p : findProblems(t, o))
        ADD_FAILURE() << p.reason;
    CheckOptions before = o; // the detector before the shared-excursion check
    before.spikeSharedNeighbours = 0;
    before.spikeMinRelativeMm = 0.0;
    EXPECT_GT(findProblems(t, before).size(), 5u);
    // A spike of one marker at the same frames is still found: its neighbours do not share it.
    Trial one = readSample("PiG_Motion-FlatFoot-Hole.c3d");
    const int m = one.findMarkerByName("LANK");
    ASSERT_GE(m, 0);
    shift(one.markers[std::size_t(m)].traj, 150, 153, 30.0, 0.0, 0.0);
    const auto ps = findProblems(one, o);
    ASSERT_EQ(ps.size(), 1u);
    EXPECT_EQ(ps[0].markers.front(), std::size_t(m));
}

// A marker whose excursion its nearest neighbour half shares (18 mm against the neighbour's 8 mm: 10 mm
// relative, as T10 of PiG_Motion-FlatFoot-One leaves its path by 17 mm at the trial's last frames while its
// neighbours move with it) is jitter against the neighbour, not a spike (spikeMinRelativeMm).
TEST(Check, ExcursionSharedWithTheNearestNeighbourIsNotASpike)
{
    Trial t = readSample("PiG_Motion-FlatFoot-Hole.c3d");
    const int m = t.findMarkerByName("RHEE");
    ASSERT_GE(m, 0);
    const auto near = nearestMarkers(t, std::size_t(m));
    ASSERT_FALSE(near.empty());
    shift(t.markers[std::size_t(m)].traj, 150, 153, 18.0, 0.0, 0.0);
    shift(t.markers[near.front()].traj, 150, 153, 8.0, 0.0, 0.0);
    CheckOptions o;
    o.kinds = { ProblemKind::Spike };
    for (const auto& p : findProblems(t, o))
        ADD_FAILURE() << p.reason;
    o.spikeMinRelativeMm = 0.0; // before: only "less than half the excursion" counted as shared
    EXPECT_EQ(countKind(findProblems(t, o), ProblemKind::Spike), 1u);
}

// The distance of two markers that seldom moves changes smoothly by 30 mm over 60 frames (at most 1.6 mm per
// frame, as an elbow flexing: CMU 16_07 RR6-RHUM6 changes 27 mm at under 2 mm per frame over 245-264): a joint,
// not a drift (driftMinStepMm). The same change as a step (DriftOfALearnedRigidPair) is one.
TEST(Check, SmoothDistanceChangeIsNotADrift)
{
    Trial t = readSample("PiG_Motion-FlatFoot-Hole.c3d");
    const int m = t.findMarkerByName("LFHD"), r = t.findMarkerByName("RFHD");
    ASSERT_GE(m, 0);
    ASSERT_GE(r, 0);
    auto& tr = t.markers[static_cast<std::size_t>(m)].traj;
    const auto& rr = t.markers[static_cast<std::size_t>(r)].traj;
    for (std::size_t f = 200; f < 260; ++f) {
        const double dx = tr.x[f] - rr.x[f], dy = tr.y[f] - rr.y[f], dz = tr.z[f] - rr.z[f];
        const double k = 30.0 * std::sin(3.14159265 * static_cast<double>(f - 200) / 60.0) / std::hypot(dx, dy, dz);
        tr.set(std::int64_t(f), tr.x[f] + dx * k, tr.y[f] + dy * k, tr.z[f] + dz * k);
    }
    CheckOptions o;
    o.kinds = { ProblemKind::Drift };
    for (const auto& p : findProblems(t, o))
        ADD_FAILURE() << p.reason;
    o.driftMinStepMm = 0.0; // before
    EXPECT_FALSE(findProblems(t, o).empty());
}

// A swap in a dense cluster: LANK with LTOE while 8 extra markers sit 4-18 mm around each, so neither is among
// the other's 6 nearest (CMU 16_07's hand: LTB2 swapped with LFI8, its 27th nearest). Found through swapCandidates.
TEST(Check, SwapInADenseCluster)
{
    Trial t = readSample("PiG_Motion-FlatFoot-Hole.c3d");
    const int a = t.findMarkerByName("LANK"), b = t.findMarkerByName("LTOE");
    ASSERT_GE(a, 0);
    ASSERT_GE(b, 0);
    for (const int around : { a, b })
        for (int k = 0; k < 8; ++k) {
            Marker c = t.markers[std::size_t(around)];
            c.label += "C" + std::to_string(k);
            const double angle = 0.785 * k, r = 4.0 + 2.0 * k;
            shift(c.traj, 0, static_cast<std::int64_t>(c.traj.frameCount()), r * std::cos(angle), r * std::sin(angle),
                0.0);
            t.markers.push_back(c);
        }
    const auto near = nearestMarkers(t, std::size_t(a));
    ASSERT_GT(std::find(near.begin(), near.end(), std::size_t(b)) - near.begin(), 6);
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
    EXPECT_EQ(ps[0].markers, (std::vector<std::size_t> { std::size_t(a), std::size_t(b) }));
    o.swapCandidates = 0; // before
    EXPECT_TRUE(findProblems(t, o).empty());
}

// At 50 Hz (the Plug-in Gait walk with every other frame) the accelerations of a foot marker are bimodal (still
// in stance, fast in swing): median + 12 robust SDs lies above every acceleration of the clean trial, so a 20 mm
// spike over 5 frames passed (OpenSim subject01_walk1, 60 Hz: R.Midfoot.Sup, its limit 29.6 mm/frame^2 over a
// largest acceleration of 7.4). The limit is capped at 3 x the 90th percentile, and the excursion's own 5 frames
// are reported, not a 2-frame window on one of its edges (here on the heel and ankle at frame 60, in stance).
TEST(Check, SpikeAtALowFrameRate)
{
    const Trial full = readSample("PiG_Motion-FlatFoot-Hole.c3d");
    Trial t = full;
    for (auto& mk : t.markers) {
        Trajectory half;
        half.resize(full.frameCount() / 2);
        for (std::size_t f = 0; f < half.frameCount(); ++f)
            if (mk.traj.valid[2 * f])
                half.set(std::int64_t(f), mk.traj.x[2 * f], mk.traj.y[2 * f], mk.traj.z[2 * f]);
        mk.traj = half;
    }
    t.frameRate = full.frameRate / 2;
    CheckOptions o;
    o.kinds = { ProblemKind::Spike };
    for (const auto& p : findProblems(t, o))
        ADD_FAILURE() << "clean: " << p.reason;
    std::size_t found = 0, foundUncapped = 0, tried = 0;
    for (const char* name : { "RHEE", "RANK" }) {
        const int m = t.findMarkerByName(name);
        ASSERT_GE(m, 0);
        Trial s = t;
        shift(s.markers[std::size_t(m)].traj, 60, 65, 0.0, 0.0, 20.0);
        ++tried;
        const auto ps = findProblems(s, o);
        for (const auto& p : ps)
            if (p.markers.front() == std::size_t(m) && p.frames == FrameRange { 60, 65 })
                ++found;
        o.spikeQuantileRatio = 0.0; // before
        foundUncapped += countKind(findProblems(s, o), ProblemKind::Spike);
        o.spikeQuantileRatio = CheckOptions {}.spikeQuantileRatio;
    }
    EXPECT_EQ(found, tried);
    EXPECT_EQ(foundUncapped, 0u);
}
