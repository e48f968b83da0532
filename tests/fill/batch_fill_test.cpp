// SPDX-License-Identifier: GPL-3.0-or-later
#include "trial_builders.h"

#include <trajfill/fill/batch.h>

#include <gtest/gtest.h>

using namespace trajfill;

namespace {

Trial gappy()
{
    Trial t = test::makeHelix(100, 2);
    test::punch(t, 0, 0, 5); // trial start
    test::punch(t, 0, 20, 24); // 4 frames
    test::punch(t, 0, 50, 80); // 30 frames
    test::punch(t, 0, 95, 100); // trial end
    test::punch(t, 1, 10, 11); // 1 frame
    return t;
}

} // namespace

TEST(BatchFill, ReportsEveryGapAndLeavesEndsAndLongGapsMissing)
{
    const Trial t = gappy();
    BatchFillOptions o;
    o.method = "cubic-spline";
    o.maxGapFrames = 20;
    auto r = planBatchFill(t, o);
    ASSERT_TRUE(r) << r.error().message;
    ASSERT_EQ(r->gaps.size(), 5u);
    EXPECT_EQ(r->gaps[0].status, GapFillStatus::AtEdge);
    EXPECT_EQ(r->gaps[1].status, GapFillStatus::Filled);
    EXPECT_EQ(r->gaps[2].status, GapFillStatus::TooLong);
    EXPECT_EQ(r->gaps[2].message, "gap of 30 frames (300 ms) is longer than the maximum 20 frames (200 ms)");
    EXPECT_EQ(r->gaps[3].status, GapFillStatus::AtEdge);
    EXPECT_EQ(r->gaps[4].status, GapFillStatus::Filled);
    EXPECT_EQ(r->filled, 2);
    EXPECT_EQ(r->atEdge, 2);
    EXPECT_EQ(r->tooLong, 1);
    ASSERT_EQ(r->patches.size(), 2u);
    EXPECT_EQ(r->gaps[1].patchIndex, 0);
    EXPECT_EQ(r->gaps[4].patchIndex, 1);
    // Provenance on every patch.
    ASSERT_EQ(r->patches[0].records.size(), 1u);
    EXPECT_EQ(r->patches[0].records[0].marker, "M1");
    EXPECT_EQ(r->patches[0].records[0].method, "cubic-spline");
    EXPECT_EQ(r->patches[0].records[0].range, (FrameRange { 20, 24 }));
}

TEST(BatchFill, HoldsEndsOnlyWhenAskedAndApplyAndUndoRoundTrip)
{
    Trial t = gappy();
    const Trial original = t;
    BatchFillOptions o;
    o.method = "linear";
    o.holdEnds = true;
    o.markers = { 0 };
    auto r = planBatchFill(t, o);
    ASSERT_TRUE(r);
    ASSERT_EQ(r->gaps.size(), 4u);
    EXPECT_EQ(r->gaps[0].status, GapFillStatus::Held);
    EXPECT_EQ(r->gaps[3].status, GapFillStatus::Held);
    EXPECT_EQ(r->held, 2);
    EXPECT_EQ(r->filled, 2);
    applyPatches(t, r->patches);
    EXPECT_EQ(t.markers[0].traj.validCount(), 100u);
    EXPECT_EQ(t.fills.size(), 4u);
    EXPECT_EQ(t.markers[0].traj.x[0], original.markers[0].traj.x[5]);
    EXPECT_EQ(t.markers[0].traj.x[99], original.markers[0].traj.x[94]);
    EXPECT_EQ(t.fills[0].method, "hold");
    // Undo in reverse order restores the original trial exactly.
    std::reverse(r->patches.begin(), r->patches.end());
    applyPatches(t, r->patches);
    EXPECT_EQ(t.markers[0].traj.valid, original.markers[0].traj.valid);
    EXPECT_EQ(t.markers[0].traj.x, original.markers[0].traj.x);
    EXPECT_TRUE(t.fills.empty());
}

TEST(BatchFill, CountsRefusalsWithTheirReasons)
{
    Trial t = test::makeHelix(60, 1);
    test::punch(t, 0, 1, 5); // one valid frame before: lagrange5 needs 3
    BatchFillOptions o;
    o.method = "lagrange5";
    auto r = planBatchFill(t, o);
    ASSERT_TRUE(r);
    ASSERT_EQ(r->gaps.size(), 1u);
    EXPECT_EQ(r->gaps[0].status, GapFillStatus::Refused);
    EXPECT_EQ(r->gaps[0].message, "needs 3 valid frames before the gap; there is 1");
    EXPECT_EQ(r->refused, 1);
    EXPECT_TRUE(r->patches.empty());
}

TEST(BatchFill, RejectsUnknownMethodsAndMarkersAndCanBeCancelled)
{
    const Trial t = gappy();
    BatchFillOptions o;
    o.method = "magic";
    auto r = planBatchFill(t, o);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument);
    o.method = "linear";
    o.markers = { 7 };
    EXPECT_FALSE(planBatchFill(t, o));
    o.markers = {};
    o.progress = [](double) { return false; };
    auto c = planBatchFill(t, o);
    ASSERT_FALSE(c);
    EXPECT_EQ(c.error().code, ErrorCode::Cancelled);
}

TEST(BatchFill, AutoRecordsTheWinningMethod)
{
    Trial t = test::makeHelix(200, 1);
    test::punch(t, 0, 100, 110);
    BatchFillOptions o;
    o.method = "auto";
    auto r = planBatchFill(t, o);
    ASSERT_TRUE(r);
    ASSERT_EQ(r->filled, 1);
    EXPECT_NE(r->gaps[0].method, "auto");
    EXPECT_EQ(r->patches[0].records[0].method, r->gaps[0].method);
    EXPECT_EQ(r->patches[0].records[0].params.at("chosen-by"), "auto");
    EXPECT_NE(r->gaps[0].message.find("auto: "), std::string::npos);
}

TEST(BatchFill, DescribesFramesInTheFilesNumbering)
{
    Trial t = test::makeHelix(10, 1);
    t.firstFrame = 143;
    EXPECT_EQ(describeFrames(t, { 0, 5 }, true), "frames 143-147 (50 ms)");
    EXPECT_EQ(describeFrames(t, { 2, 3 }), "frame 145");
}

TEST(BatchFill, PolicyRulesChooseTheMethodAndParametersByGapLength)
{
    const Trial t = gappy();
    BatchFillOptions o;
    o.method = "linear"; // gaps no rule matches
    MethodRule shortGaps;
    shortGaps.maxFrames = 4;
    shortGaps.method = "cubic-spline";
    MethodRule longGaps;
    longGaps.minFrames = 25;
    longGaps.maxFrames = 40;
    longGaps.method = "lagrange";
    longGaps.params.set("degree", "5");
    o.rules = { shortGaps, longGaps };
    auto r = planBatchFill(t, o);
    ASSERT_TRUE(r) << r.error().message;
    ASSERT_EQ(r->gaps.size(), 5u);
    EXPECT_EQ(r->gaps[1].method, "cubic-spline"); // 4 frames
    EXPECT_EQ(r->gaps[2].method, "lagrange"); // 30 frames
    EXPECT_EQ(r->gaps[4].method, "cubic-spline"); // 1 frame
    ASSERT_EQ(r->patches.size(), 3u);
    EXPECT_EQ(r->patches[1].records[0].method, "lagrange");
    EXPECT_EQ(r->patches[1].records[0].params.at("degree"), "5");
    // The first matching rule wins; a gap no rule matches takes the default method.
    o.rules = { longGaps };
    r = planBatchFill(t, o);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->gaps[1].method, "linear");
    EXPECT_EQ(r->gaps[2].method, "lagrange");
    // A rule naming an unknown method is refused before anything is filled.
    MethodRule bad;
    bad.method = "no-such-method";
    o.rules = { bad };
    r = planBatchFill(t, o);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("no-such-method"), std::string::npos);
}
