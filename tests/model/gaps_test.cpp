// SPDX-License-Identifier: GPL-3.0-or-later
#include "trial_builders.h"

#include <trajfill/gaps/gap_navigation.h>
#include <trajfill/gaps/gaps.h>

#include <gtest/gtest.h>

using namespace trajfill;

TEST(Gaps, FindsInteriorAndEdgeGaps)
{
    Trial t = test::makeHelix(100);
    test::punch(t, 0, 0, 3);
    test::punch(t, 0, 10, 15);
    test::punch(t, 0, 97, 100);
    const auto gaps = findGaps(t.markers[0].traj);
    ASSERT_EQ(gaps.size(), 3u);
    EXPECT_EQ(gaps[0].range, (FrameRange { 0, 3 }));
    EXPECT_TRUE(gaps[0].atStart);
    EXPECT_FALSE(gaps[0].atEnd);
    EXPECT_EQ(gaps[1].range, (FrameRange { 10, 15 }));
    EXPECT_TRUE(gaps[1].interior());
    EXPECT_DOUBLE_EQ(gaps[1].lengthMs(100.0), 50.0);
    EXPECT_TRUE(gaps[2].atEnd);
    EXPECT_EQ(gaps[2].length(), 3);
}

TEST(Gaps, CompleteMarkerHasNoGaps)
{
    Trial t = test::makeHelix(50);
    EXPECT_TRUE(findGaps(t.markers[0].traj).empty());
    const auto s = summarizeGaps(t.markers[0].traj);
    EXPECT_EQ(s.missing, 0u);
    EXPECT_EQ(s.gapCount, 0u);
    EXPECT_FALSE(s.neverSeen);
}

TEST(Gaps, SummaryCountsMissingAndLongest)
{
    Trial t = test::makeHelix(200, 2);
    test::punch(t, 1, 5, 7);
    test::punch(t, 1, 50, 80);
    const auto all = summarizeGaps(t);
    ASSERT_EQ(all.size(), 2u);
    EXPECT_EQ(all[1].missing, 32u);
    EXPECT_EQ(all[1].gapCount, 2u);
    EXPECT_EQ(all[1].longestGap, 30);
    EXPECT_DOUBLE_EQ(all[1].missingPercent(), 16.0);
    EXPECT_EQ(findGaps(t).size(), 2u);
    EXPECT_EQ(findGaps(t)[0].marker, 1u);
}

TEST(Gaps, NeverSeenMarker)
{
    Trial t = test::makeHelix(20);
    test::punch(t, 0, 0, 20);
    const auto gaps = findGaps(t.markers[0].traj);
    ASSERT_EQ(gaps.size(), 1u);
    EXPECT_TRUE(gaps[0].atStart && gaps[0].atEnd);
    EXPECT_TRUE(summarizeGaps(t.markers[0].traj).neverSeen);
}

// ---- navigation order (N / P in the editor) ----------------------------------------------

namespace {

/// Three markers of 300 frames: marker 0 has an interior gap; marker 1 a start gap, an
/// interior gap and an end gap; marker 2 an interior gap.
Trial navigationTrial()
{
    Trial t = test::makeHelix(300, 3);
    test::punch(t, 0, 50, 60);
    test::punch(t, 1, 0, 8);
    test::punch(t, 1, 100, 104);
    test::punch(t, 1, 290, 300);
    test::punch(t, 2, 10, 20);
    return t;
}

FrameRange rangeOf(const std::optional<Gap>& g)
{
    return g ? g->range : FrameRange { -1, -1 };
}

} // namespace

TEST(GapNavigation, NextAndPreviousSkipEndGapsByDefault)
{
    const auto gaps = findGaps(navigationTrial());
    ASSERT_EQ(gaps.size(), 5u);
    // Before anything: the first interior gap of the trial.
    auto g = neighbourGap(gaps, { 0, -1 }, GapDirection::Next);
    ASSERT_TRUE(g);
    EXPECT_EQ(g->marker, 0u);
    EXPECT_EQ(g->range, (FrameRange { 50, 60 }));
    // Marker 1's start gap is passed over.
    g = neighbourGap(gaps, { 0, 50 }, GapDirection::Next);
    ASSERT_TRUE(g);
    EXPECT_EQ(g->marker, 1u);
    EXPECT_EQ(g->range, (FrameRange { 100, 104 }));
    // ... and so is its end gap.
    g = neighbourGap(gaps, { 1, 100 }, GapDirection::Next);
    ASSERT_TRUE(g);
    EXPECT_EQ(g->marker, 2u);
    EXPECT_EQ(g->range, (FrameRange { 10, 20 }));
    // Past the last gap: wraps to the first.
    g = neighbourGap(gaps, { 2, 10 }, GapDirection::Next);
    EXPECT_EQ(rangeOf(g), (FrameRange { 50, 60 }));
    EXPECT_EQ(g->marker, 0u);
    // Previous goes back the same way and wraps to the last.
    g = neighbourGap(gaps, { 2, 10 }, GapDirection::Previous);
    EXPECT_EQ(rangeOf(g), (FrameRange { 100, 104 }));
    g = neighbourGap(gaps, { 0, 50 }, GapDirection::Previous);
    EXPECT_EQ(g->marker, 2u);
    EXPECT_EQ(rangeOf(g), (FrameRange { 10, 20 }));
}

TEST(GapNavigation, EndGapsVisitedWhenAsked)
{
    const auto gaps = findGaps(navigationTrial());
    GapNavigationOptions all;
    all.skipEndGaps = false;
    auto g = neighbourGap(gaps, { 0, 50 }, GapDirection::Next, all);
    ASSERT_TRUE(g);
    EXPECT_EQ(g->marker, 1u);
    EXPECT_EQ(g->range, (FrameRange { 0, 8 }));
    EXPECT_TRUE(g->atStart);
    g = neighbourGap(gaps, { 1, 100 }, GapDirection::Next, all);
    EXPECT_EQ(rangeOf(g), (FrameRange { 290, 300 }));
    EXPECT_TRUE(g->atEnd);
    g = neighbourGap(gaps, { 2, 10 }, GapDirection::Previous, all);
    EXPECT_EQ(rangeOf(g), (FrameRange { 290, 300 }));
    // From the middle of a marker's frames: the next gap starting after that frame.
    g = neighbourGap(gaps, { 1, 50 }, GapDirection::Next, all);
    EXPECT_EQ(rangeOf(g), (FrameRange { 100, 104 }));
    g = neighbourGap(gaps, { 1, 50 }, GapDirection::Previous, all);
    EXPECT_EQ(rangeOf(g), (FrameRange { 0, 8 }));
}

TEST(GapNavigation, NothingToVisit)
{
    EXPECT_FALSE(neighbourGap({}, { 0, -1 }, GapDirection::Next));
    // Only end gaps, skipped: nothing; not skipped: the one gap, from either side.
    Trial t = test::makeHelix(100, 1);
    test::punch(t, 0, 0, 5);
    const auto gaps = findGaps(t);
    EXPECT_FALSE(neighbourGap(gaps, { 0, -1 }, GapDirection::Next));
    GapNavigationOptions all;
    all.skipEndGaps = false;
    EXPECT_EQ(rangeOf(neighbourGap(gaps, { 0, 0 }, GapDirection::Next, all)), (FrameRange { 0, 5 }));
    EXPECT_EQ(rangeOf(neighbourGap(gaps, { 0, 0 }, GapDirection::Previous, all)), (FrameRange { 0, 5 }));
}

TEST(GapNavigation, StartMarkerIsThePhysicalMarkerWithMostToFill)
{
    Trial t = test::makeHelix(300, 4);
    test::punch(t, 0, 0, 200); // a start gap: cannot be interpolated, does not count
    test::punch(t, 1, 50, 60);
    test::punch(t, 2, 100, 140); // the most interior frames, but a model output
    test::punch(t, 3, 10, 30);
    t.markers[2].role = PointRole::ModelOutput;
    EXPECT_EQ(startMarker(t, findGaps(t)), 3u);
    t.markers[2].role = PointRole::Marker;
    EXPECT_EQ(startMarker(t, findGaps(t)), 2u);
    // Only an end gap: its marker; no gap at all: the first marker.
    Trial u = test::makeHelix(100, 3);
    test::punch(u, 1, 90, 100);
    EXPECT_EQ(startMarker(u, findGaps(u)), 1u);
    EXPECT_EQ(startMarker(test::makeHelix(100, 3), {}), 0u);
}
