// SPDX-License-Identifier: GPL-3.0-or-later
// The lab's vertical axis found from the data of real trials (docs/marker-sets.md, "Vertical axis").
#include "scene_test_util.h"

#include <trajfill/scene/marker_set.h>
#include <trajfill/scene/vertical_axis.h>

#include <chrono>
#include <utility>

using namespace trajfill;
using namespace scene_test;

namespace {

VerticalAxis detect(const Trial& t)
{
    const auto m = matchMarkerSet(builtinMarkerSets(), t);
    return detectVerticalAxis(t, m ? &builtinMarkerSets()[m->setIndex] : nullptr);
}

/// Turn the lab: new (x, y, z) = (x, z, -y), so what was +Z up becomes +Y up.
void zUpToYUp(Trial& t)
{
    for (auto& mk : t.markers)
        for (std::size_t f = 0; f < mk.traj.frameCount(); ++f) {
            const double y = mk.traj.y[f];
            mk.traj.y[f] = mk.traj.z[f];
            mk.traj.z[f] = -y;
        }
}

void renameAll(Trial& t)
{
    for (std::size_t i = 0; i < t.markers.size(); ++i)
        t.markers[i].label = "P" + std::to_string(i);
}

} // namespace

TEST(VerticalAxis, PlugInGaitSampleIsZUp)
{
    const Trial t = load(kSamples / "PiG_Motion-FlatFoot-Hole.c3d");
    const VerticalAxis v = detect(t);
    EXPECT_EQ(v.toString(), "+Z");
    EXPECT_TRUE(v.fromNames);
    EXPECT_GT(v.consistency, 0.9);
    EXPECT_GT(v.sampledFrames, 200);
    // The same without a set: head- and foot-like names are guessed.
    EXPECT_EQ(detectVerticalAxis(t).toString(), "+Z");
}

TEST(VerticalAxis, OptiTrackSampleIsZUp)
{
    // walkingOptiTrack.c3d stores Z up (foot plate at 20-100 mm, thigh cluster at 330-390 mm, the
    // subject walking over about 2 x 1 m of the X-Y plane), although Motive's own default is Y up.
    const Trial t = load(kSamples / "walkingOptiTrack.c3d");
    const VerticalAxis v = detect(t);
    EXPECT_EQ(v.toString(), "+Z");
    EXPECT_TRUE(v.fromNames); // the set's top (Leg_Marker*) and bottom (Foot_Marker*)
    EXPECT_EQ(detectVerticalAxis(t).toString(), "+Z");
}

TEST(VerticalAxis, BtkGaitTrcIsZUp)
{
    // tests/data/text/Gait.trc (BTK's Motion Analysis TRC): C7 at ~1.4 m on Z, heels at ~30 mm.
    const Trial t = load(kTestData / "text" / "Gait.trc");
    EXPECT_EQ(detect(t).toString(), "+Z");
}

TEST(VerticalAxis, TurnedLabIsFoundWithAndWithoutNames)
{
    Trial t = load(kSamples / "PiG_Motion-FlatFoot-Hole.c3d");
    zUpToYUp(t);
    EXPECT_EQ(detect(t).toString(), "+Y");
    // Upside down (a lab whose vertical points to the floor).
    Trial down = t;
    for (auto& mk : down.markers)
        for (auto& y : mk.traj.y)
            y = -y;
    EXPECT_EQ(detect(down).toString(), "-Y");
    EXPECT_TRUE(detect(down).fromNames);
    // No names: the most stable ordering picks the axis; the floor near the origin gives the sign.
    renameAll(t);
    const VerticalAxis v = detectVerticalAxis(t);
    EXPECT_EQ(v.toString(), "+Y");
    EXPECT_FALSE(v.fromNames);
}

TEST(VerticalAxis, OptiTrackTurnedToYUpWithoutNames)
{
    Trial t = load(kSamples / "walkingOptiTrack.c3d");
    zUpToYUp(t);
    renameAll(t);
    EXPECT_EQ(detectVerticalAxis(t).toString(), "+Y");
}

TEST(VerticalAxis, SharedOpenSimTrcsAreYUp)
{
    int seen = 0;
    for (const char* file :
        { "opensim-trc/subject01_walk1.trc", "opensim-trc/motion_capture_walk.trc", "opensim-trc/leg39_swing.trc" }) {
        const auto t = loadShared(file);
        if (!t)
            continue;
        ++seen;
        const VerticalAxis v = detect(*t);
        EXPECT_EQ(v.toString(), "+Y") << file;
        EXPECT_TRUE(v.fromNames) << file;
    }
    if (seen == 0)
        GTEST_SKIP() << "shared data not found at " << kShared;
}

TEST(VerticalAxis, SharedZUpFiles)
{
    int seen = 0;
    for (const char* file : { "btkdata/PiG/PiG_Motion3_FF.c3d", "pycgm-sampledata/Movement_trial.c3d",
             "cmu-walk/07_01.c3d", "kineticstoolkit/kinematics_tennis_serve.c3d", "btkdata/TRC/Anto.trc" }) {
        const auto t = loadShared(file);
        if (!t)
            continue;
        ++seen;
        EXPECT_EQ(detect(*t).toString(), "+Z") << file;
    }
    if (seen == 0)
        GTEST_SKIP() << "shared data not found at " << kShared;
}

TEST(VerticalAxis, NoDataGivesTheDefault)
{
    Trial empty;
    const VerticalAxis v = detectVerticalAxis(empty);
    EXPECT_EQ(v.toString(), "+Z");
    EXPECT_EQ(v.sampledFrames, 0);
    Trial missing = load(kSamples / "walkingOptiTrack.c3d");
    for (auto& mk : missing.markers)
        std::fill(mk.traj.valid.begin(), mk.traj.valid.end(), std::uint8_t { 0 });
    EXPECT_EQ(detectVerticalAxis(missing).sampledFrames, 0);
}

TEST(VerticalAxis, LongTrialCostsABoundedNumberOfFrames)
{
    // 360,000 frames (an hour at 100 Hz) of eight PiG markers, the sample's 320 frames repeated.
    const Trial src = load(kSamples / "PiG_Motion-FlatFoot-Hole.c3d");
    Trial t;
    t.frameRate = 100;
    for (const char* name : { "LFHD", "RFHD", "C7", "LASI", "RASI", "LKNE", "LANK", "RTOE" }) {
        const Marker& from = src.markers[static_cast<std::size_t>(src.findMarker(name))];
        Marker mk;
        mk.label = name;
        mk.traj.resize(360000);
        const std::size_t n = from.traj.frameCount();
        for (std::size_t f = 0; f < 360000; ++f) {
            const std::size_t g = f % n;
            if (from.traj.valid[g])
                mk.traj.set(static_cast<std::int64_t>(f), from.traj.x[g], from.traj.y[g], from.traj.z[g]);
        }
        t.markers.push_back(std::move(mk));
    }
    const auto start = std::chrono::steady_clock::now();
    const VerticalAxis v = detectVerticalAxis(t, nullptr, 256);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(v.toString(), "+Z");
    EXPECT_LE(v.sampledFrames, 256);
    EXPECT_GT(v.sampledFrames, 200);
    EXPECT_LT(ms, 200.0) << "sampling must not depend on the trial's length";
    RecordProperty("detect_ms", std::to_string(ms));
}
