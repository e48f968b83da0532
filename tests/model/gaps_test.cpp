// SPDX-License-Identifier: GPL-3.0-or-later
#include "trial_builders.h"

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
