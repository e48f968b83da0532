// SPDX-License-Identifier: GPL-3.0-or-later
#include "trial_builders.h"

#include <trajfill/fill/fill_method.h>

#include <gtest/gtest.h>

using namespace trajfill;

TEST(LinearFill, ExactOnAStraightLine)
{
    Trial t = test::makeTrial(40, { "A" }, [](std::size_t, std::size_t i) {
        return std::array<double, 3> { 2.0 * i + 1, -0.5 * i, 7.0 };
    });
    test::punch(t, 0, 10, 20);
    const FillMethod* m = builtinFillMethods().find("linear");
    ASSERT_NE(m, nullptr);
    FillRequest req { &t, 0, { 10, 20 }, {} };
    auto r = m->fill(req);
    ASSERT_TRUE(r) << r.error().message;
    ASSERT_EQ(r->patch.x.size(), 10u);
    for (int i = 0; i < 10; ++i) {
        EXPECT_NEAR(r->patch.x[i], 2.0 * (10 + i) + 1, 1e-12);
        EXPECT_NEAR(r->patch.y[i], -0.5 * (10 + i), 1e-12);
        EXPECT_NEAR(r->patch.z[i], 7.0, 1e-12);
    }
}

TEST(LinearFill, RefusesAGapAtTheStart)
{
    Trial t = test::makeHelix(20);
    test::punch(t, 0, 0, 5);
    auto r = builtinFillMethods().find("linear")->fill({ &t, 0, { 0, 5 }, {} });
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::NotEnoughContext);
}
