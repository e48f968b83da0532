// SPDX-License-Identifier: GPL-3.0-or-later
// Suspect gaps (trajfill/fill/suspect.h) on real trials: a raw gait trial (C3D.ORG sample03,
// tests/data/c3d/gait-raw.c3d, 50 Hz) with two neighbouring markers' labels exchanged for 30
// frames, the ordinary gaps of real walking trials, and the batch fill policy for suspect gaps.
#include <trajfill/fill/batch.h>
#include <trajfill/fill/suspect.h>
#include <trajfill/gaps/gaps.h>
#include <trajfill/io/formats.h>

#include <gtest/gtest.h>
#include <string>
#include <utility>

using namespace trajfill;

namespace {

const std::string kGaitRaw = std::string(TRAJFILL_TEST_DATA_DIR) + "/c3d/gait-raw.c3d";
const std::string kPig = std::string(TRAJFILL_SAMPLES_DIR) + "/PiG_Motion-FlatFoot-Hole.c3d";
const std::string kOptiTrack = std::string(TRAJFILL_SAMPLES_DIR) + "/walkingOptiTrack.c3d";

Trial readOrFail(const std::string& path)
{
    auto r = readTrialFile(path);
    EXPECT_TRUE(r) << (r ? "" : r.error().describe());
    return r ? std::move(r).value().trial : Trial {};
}

std::size_t markerOf(const Trial& t, const char* label)
{
    const int m = t.findMarker(label);
    EXPECT_GE(m, 0) << label;
    return m < 0 ? 0 : static_cast<std::size_t>(m);
}

/// Exchange the samples of markers a and b over frames [from, from + 30).
void exchange30(Trial& t, std::size_t a, std::size_t b, std::int64_t from)
{
    auto& ta = t.markers[a].traj;
    auto& tb = t.markers[b].traj;
    for (std::int64_t f = from; f < from + 30; ++f) {
        const auto i = static_cast<std::size_t>(f);
        std::swap(ta.x[i], tb.x[i]);
        std::swap(ta.y[i], tb.y[i]);
        std::swap(ta.z[i], tb.z[i]);
        std::swap(ta.valid[i], tb.valid[i]);
    }
}

void punch(Trial& t, std::size_t m, FrameRange r)
{
    for (std::int64_t f = r.begin; f < r.end; ++f)
        t.markers[m].traj.clear(f);
}

} // namespace

TEST(SuspectGap, LabelsExchangedFor30FramesOnARealGaitTrialAreASwapWithTheRightPartner)
{
    const Trial raw = readOrFail(kGaitRaw);
    ASSERT_EQ(raw.frameCount(), 142u);
    ASSERT_DOUBLE_EQ(raw.frameRate, 50.0);
    // Neighbours 170-230 mm apart: ankle and tibia wand, thigh wand and knee, in both legs.
    const std::pair<const char*, const char*> pairs[] = { { "RANK", "RTIB" }, { "LTHI", "LKNE" }, { "RKNE", "RTHI" } };
    int checked = 0;
    for (const auto& [la, lb] : pairs) {
        const std::size_t a = markerOf(raw, la), b = markerOf(raw, lb);
        for (const std::int64_t from : { 20, 40, 60, 80 }) {
            for (const std::int64_t len : { 1, 3, 6 }) {
                for (const bool atEnd : { false, true }) {
                    // The gap straddles the first (or the last) frame of the exchange.
                    const std::int64_t boundary = atEnd ? from + 30 : from;
                    const FrameRange gap { boundary - len / 2, boundary - len / 2 + len };
                    Trial t = raw;
                    exchange30(t, a, b, from);
                    punch(t, a, gap);
                    const auto s = checkGapEdges(t, a, gap);
                    SCOPED_TRACE(std::string(la) + "<->" + lb + " from " + std::to_string(from) + " gap "
                        + std::to_string(gap.begin) + "-" + std::to_string(gap.end));
                    ASSERT_TRUE(s.has_value());
                    EXPECT_EQ(s->kind, SuspectKind::Swap);
                    EXPECT_EQ(s->partner, static_cast<int>(b));
                    EXPECT_EQ(s->marker, a);
                    EXPECT_EQ(s->gap, gap);
                    EXPECT_GT(s->measured, 3.0 * s->threshold);
                    EXPECT_EQ(
                        s->reason.rfind(
                            "swap with " + std::string(lb) + " after the gap: exchanging them removes the jump", 0),
                        0u)
                        << s->reason;
                    // Frames in the file's numbering (first frame 1): the last valid frame before the gap.
                    EXPECT_NE(s->reason.find("frames " + std::to_string(gap.begin)), std::string::npos) << s->reason;

                    // The same gap without the exchange is ordinary.
                    Trial clean = raw;
                    punch(clean, a, gap);
                    const auto c = checkGapEdges(clean, a, gap);
                    EXPECT_FALSE(c.has_value()) << c->reason;
                    ++checked;
                }
            }
        }
    }
    EXPECT_EQ(checked, 3 * 4 * 3 * 2);
}

TEST(SuspectGap, OrdinaryGapsOfTheRealGaitTrialAreNotSuspect)
{
    const Trial raw = readOrFail(kGaitRaw);
    // Its one real interior gap (LTOE, file frame 120).
    int interior = 0;
    for (const Gap& g : findGaps(raw)) {
        if (!g.interior())
            continue;
        ++interior;
        const auto s = checkGapEdges(raw, g.marker, g.range);
        EXPECT_FALSE(s.has_value()) << raw.markers[g.marker].label << ": " << s->reason;
    }
    EXPECT_EQ(interior, 1);
    // Punched gaps of 1 to 20 frames (20 ms to 400 ms) all along every marker with data.
    int punched = 0;
    for (std::size_t m = 0; m < raw.markers.size(); ++m) {
        const Trajectory& tr = raw.markers[m].traj;
        for (const std::int64_t len : { 1, 5, 10, 20 }) {
            for (std::int64_t b = 5; b + len + 5 < static_cast<std::int64_t>(raw.frameCount()); b += 9) {
                bool inside = true;
                for (std::int64_t f = b - 3; f < b + len + 3; ++f)
                    inside = inside && tr.isValid(f);
                if (!inside)
                    continue;
                Trial t = raw;
                punch(t, m, { b, b + len });
                const auto s = checkGapEdges(t, m, { b, b + len });
                EXPECT_FALSE(s.has_value()) << raw.markers[m].label << " " << b << "+" << len << ": " << s->reason;
                ++punched;
            }
        }
    }
    EXPECT_GT(punched, 300);
}

TEST(SuspectGap, RealGapsOfRealWalkingTrialsAreNotSuspect)
{
    // walkingOptiTrack: 122 real interior gaps (up to 635 frames of Knee_Marker2 in 38 gaps).
    const Trial ot = readOrFail(kOptiTrack);
    int interior = 0;
    for (const Gap& g : findGaps(ot)) {
        if (!g.interior())
            continue;
        ++interior;
        const auto s = checkGapEdges(ot, g.marker, g.range);
        EXPECT_FALSE(s.has_value()) << ot.markers[g.marker].label << ": " << s->reason;
    }
    EXPECT_GE(interior, 100);
    // The complete Plug-in Gait walk: 10-frame gaps punched every 25 frames in LANK, LTOE, LWRA, LBHD.
    const Trial pig = readOrFail(kPig);
    for (const char* label : { "LANK", "LTOE", "LWRA", "LBHD" }) {
        const std::size_t m = markerOf(pig, label);
        for (std::int64_t b = 10; b + 20 < static_cast<std::int64_t>(pig.frameCount()); b += 25) {
            Trial t = pig;
            punch(t, m, { b, b + 10 });
            const auto s = checkGapEdges(t, m, { b, b + 10 });
            EXPECT_FALSE(s.has_value()) << label << " " << b << ": " << s->reason;
        }
    }
}

TEST(SuspectGap, AFragmentOfAnotherMarkerAtTheEdgeIsAnEdgeJump)
{
    const Trial pig = readOrFail(kPig);
    const std::size_t lank = markerOf(pig, "LANK"), other = markerOf(pig, "RANK");
    Trial t = pig;
    // The last 3 frames before the gap are the other ankle's (a fragment of another marker).
    const FrameRange gap { 150, 160 };
    for (std::int64_t f = gap.begin - 3; f < gap.begin; ++f) {
        const auto i = static_cast<std::size_t>(f);
        t.markers[lank].traj.set(
            f, pig.markers[other].traj.x[i], pig.markers[other].traj.y[i], pig.markers[other].traj.z[i]);
    }
    punch(t, lank, gap);
    const auto s = checkGapEdges(t, lank, gap);
    ASSERT_TRUE(s.has_value());
    EXPECT_EQ(s->kind, SuspectKind::EdgeJump) << s->reason;
    EXPECT_EQ(s->partner, -1);
    EXPECT_GT(s->measured, s->threshold);
    EXPECT_EQ(s->reason.rfind("edge jump: ", 0), 0u) << s->reason;
    EXPECT_NE(s->reason.find("m/s"), std::string::npos) << s->reason;
    EXPECT_NE(s->reason.find("99th percentile speed"), std::string::npos) << s->reason;
    EXPECT_EQ(toString(s->kind), "edge jump");
    EXPECT_EQ(toString(SuspectKind::Swap), "swap");
}

TEST(SuspectGap, OnlyInteriorGapsWithValidEdgesAreJudged)
{
    Trial t = readOrFail(kGaitRaw);
    const std::size_t rank = markerOf(t, "RANK");
    punch(t, rank, { 0, 5 });
    EXPECT_FALSE(checkGapEdges(t, rank, { 0, 5 })); // trial start: one edge
    EXPECT_FALSE(checkGapEdges(t, rank, { 137, 142 })); // frames valid, last = trial end
    EXPECT_FALSE(checkGapEdges(t, rank, { 140, 150 })); // past the trial
    EXPECT_FALSE(checkGapEdges(t, 999, { 10, 12 })); // no such marker
    EXPECT_FALSE(checkGapEdges(t, rank, { 20, 20 })); // empty
}

TEST(SuspectGap, BatchFillLeavesASuspectGapWithItsReasonUnlessAsked)
{
    Trial t = readOrFail(kGaitRaw);
    const std::size_t rank = markerOf(t, "RANK"), rtib = markerOf(t, "RTIB"), rthi = markerOf(t, "RTHI");
    exchange30(t, rank, rtib, 60);
    punch(t, rank, { 58, 62 });
    punch(t, rthi, { 58, 62 }); // an ordinary gap beside it
    BatchFillOptions o;
    o.method = "cubic-spline";
    o.markers = { rank, rthi };
    auto r = planBatchFill(t, o);
    ASSERT_TRUE(r) << r.error().message;
    ASSERT_EQ(r->gaps.size(), 2u);
    const GapFillResult& sus = r->gaps[0];
    EXPECT_EQ(sus.status, GapFillStatus::Suspect);
    EXPECT_EQ(sus.patchIndex, -1);
    ASSERT_TRUE(sus.suspect.has_value());
    EXPECT_EQ(sus.suspect->partner, static_cast<int>(rtib));
    EXPECT_EQ(sus.message.rfind("swap with RTIB after the gap", 0), 0u) << sus.message;
    EXPECT_EQ(r->gaps[1].status, GapFillStatus::Filled);
    EXPECT_FALSE(r->gaps[1].suspect.has_value());
    EXPECT_EQ(r->suspect, 1);
    EXPECT_EQ(r->filled, 1);
    EXPECT_EQ(r->suspectFilled, 0);
    EXPECT_EQ(r->filled + r->held + r->refused + r->tooLong + r->atEdge + r->neverSeen + r->suspect, 2);
    EXPECT_EQ(toString(GapFillStatus::Suspect), "suspect");

    // Asked: filled, and the note (also in the fill record) says it was suspect.
    o.fillSuspect = true;
    auto f = planBatchFill(t, o);
    ASSERT_TRUE(f);
    EXPECT_EQ(f->gaps[0].status, GapFillStatus::Filled);
    EXPECT_TRUE(f->gaps[0].suspect.has_value());
    EXPECT_EQ(f->gaps[0].message.rfind("suspect: swap with RTIB", 0), 0u) << f->gaps[0].message;
    EXPECT_EQ(f->filled, 2);
    EXPECT_EQ(f->suspect, 0);
    EXPECT_EQ(f->suspectFilled, 1);
    ASSERT_GE(f->gaps[0].patchIndex, 0);
    const auto& rec = f->patches[static_cast<std::size_t>(f->gaps[0].patchIndex)].records;
    ASSERT_EQ(rec.size(), 1u);
    EXPECT_EQ(rec[0].note.rfind("suspect: ", 0), 0u) << rec[0].note;

    // The check switched off: filled as before it existed.
    o.fillSuspect = false;
    o.checkSuspect = false;
    auto n = planBatchFill(t, o);
    ASSERT_TRUE(n);
    EXPECT_EQ(n->filled, 2);
    EXPECT_FALSE(n->gaps[0].suspect.has_value());
}
