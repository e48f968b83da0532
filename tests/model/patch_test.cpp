// SPDX-License-Identifier: GPL-3.0-or-later
#include "trial_builders.h"

#include <trajfill/model/patch.h>

#include <cstring>
#include <gtest/gtest.h>

using namespace trajfill;

namespace {
bool sameBits(const Trajectory& a, const Trajectory& b)
{
    return a.x.size() == b.x.size() && std::memcmp(a.x.data(), b.x.data(), a.x.size() * sizeof(double)) == 0
        && std::memcmp(a.y.data(), b.y.data(), a.y.size() * sizeof(double)) == 0
        && std::memcmp(a.z.data(), b.z.data(), a.z.size() * sizeof(double)) == 0 && a.valid == b.valid
        && a.residual == b.residual && a.cameraMask == b.cameraMask;
}
} // namespace

TEST(TrajectoryPatch, SwapTwiceRestoresBitForBit)
{
    Trial t = test::makeTrial(
        30, { "A" },
        [](std::size_t, std::size_t i) {
            return std::array<double, 3> { 1.0 * i, 2.0 * i, 3.0 * i };
        },
        100.0, /*withResidual*/ true);
    t.markers[0].traj.residual[12] = 1.25f;
    test::punch(t, 0, 10, 14);
    t.markers[0].traj.residual[10] = -3.0f; // an unusual invalid residual must come back too
    const Trial before = t;

    auto p = TrajectoryPatch::filled(0, { 10, 14 }, { 1, 2, 3, 4 }, { 5, 6, 7, 8 }, { 9, 10, 11, 12 });
    p.records.push_back(FillRecord { "A", { 10, 14 }, "linear", {}, {} });
    p.swapWith(t);
    EXPECT_TRUE(t.markers[0].traj.isValid(11));
    EXPECT_DOUBLE_EQ(t.markers[0].traj.y[12], 7.0);
    EXPECT_EQ(t.markers[0].traj.residual[12], 0.0f);
    EXPECT_DOUBLE_EQ(t.markers[0].traj.x[9], 9.0); // outside untouched
    ASSERT_EQ(t.fills.size(), 1u);

    p.swapWith(t);
    EXPECT_TRUE(sameBits(t.markers[0].traj, before.markers[0].traj));
    EXPECT_TRUE(t.fills.empty());

    p.swapWith(t); // redo equals the first apply
    EXPECT_DOUBLE_EQ(t.markers[0].traj.z[13], 12.0);
    EXPECT_EQ(t.fills.size(), 1u);
}
