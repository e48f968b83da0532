// SPDX-License-Identifier: GPL-3.0-or-later
// The contract every registered fill method keeps (house style 7.5): the patch covers exactly the
// gap with finite valid samples, nothing outside the gap changes, the same input gives the same
// output bit for bit, and unmet requirements give a refusal with a reason instead of samples.
#include "trial_builders.h"

#include <trajfill/fill/fill_method.h>

#include <cmath>
#include <cstring>
#include <gtest/gtest.h>

using namespace trajfill;

namespace {

/// Six markers moving together (a rotating, translating cluster) plus noise-free curvature,
/// so every method (single-marker and inter-marker) has what it needs.
Trial clusterTrial(std::size_t frames = 200)
{
    return test::makeTrial(frames, { "A", "B", "C", "D", "E", "F" }, [](std::size_t m, std::size_t i) {
        const double t = static_cast<double>(i) * 0.02;
        const double ang = 0.8 * std::sin(t);
        const double ox[6] = { 0, 80, 0, 0, 60, -50 }, oy[6] = { 0, 0, 70, 0, 40, 30 }, oz[6] = { 0, 0, 0, 90, 20, 60 };
        const double c = std::cos(ang), s = std::sin(ang);
        return std::array<double, 3> { 1000.0 * t + c * ox[m] - s * oy[m],
            200.0 * std::sin(2 * t) + s * ox[m] + c * oy[m], 900.0 + 30.0 * std::cos(3 * t) + oz[m] };
    });
}

bool sameBits(const Trial& a, const Trial& b)
{
    if (a.markers.size() != b.markers.size())
        return false;
    for (std::size_t m = 0; m < a.markers.size(); ++m) {
        const auto& p = a.markers[m].traj;
        const auto& q = b.markers[m].traj;
        if (p.valid != q.valid || p.x.size() != q.x.size())
            return false;
        if (std::memcmp(p.x.data(), q.x.data(), p.x.size() * sizeof(double)) != 0
            || std::memcmp(p.y.data(), q.y.data(), p.y.size() * sizeof(double)) != 0
            || std::memcmp(p.z.data(), q.z.data(), p.z.size() * sizeof(double)) != 0)
            return false;
    }
    return true;
}

class FillContract : public ::testing::TestWithParam<std::string>
{
};

} // namespace

TEST_P(FillContract, FillsExactlyTheGapWithFiniteValidSamples)
{
    const FillMethod* m = builtinFillMethods().find(GetParam());
    ASSERT_NE(m, nullptr);
    Trial t = clusterTrial();
    test::punch(t, 0, 100, 112);
    auto r = m->fill({ &t, 0, { 100, 112 }, {} });
    ASSERT_TRUE(r) << GetParam() << ": " << r.error().message;
    EXPECT_EQ(r->patch.marker, 0u);
    EXPECT_EQ(r->patch.range, (FrameRange { 100, 112 }));
    ASSERT_EQ(r->patch.x.size(), 12u);
    ASSERT_EQ(r->patch.y.size(), 12u);
    ASSERT_EQ(r->patch.z.size(), 12u);
    ASSERT_EQ(r->patch.valid.size(), 12u);
    for (std::size_t i = 0; i < 12; ++i) {
        EXPECT_TRUE(std::isfinite(r->patch.x[i]) && std::isfinite(r->patch.y[i]) && std::isfinite(r->patch.z[i]));
        EXPECT_EQ(r->patch.valid[i], 1);
    }
    EXPECT_FALSE(r->chosenMethod.empty());
    // A smooth trial: every method gets within a few mm of the truth on a 12-frame gap.
    const Trial truth = clusterTrial();
    double worst = 0;
    for (std::size_t i = 0; i < 12; ++i)
        worst = std::max(worst,
            std::hypot(r->patch.x[i] - truth.markers[0].traj.x[100 + i],
                r->patch.y[i] - truth.markers[0].traj.y[100 + i], r->patch.z[i] - truth.markers[0].traj.z[100 + i]));
    EXPECT_LT(worst, 60.0) << GetParam();
}

TEST_P(FillContract, LeavesEverythingOutsideTheGapUntouched)
{
    const FillMethod* m = builtinFillMethods().find(GetParam());
    Trial t = clusterTrial();
    test::punch(t, 2, 60, 75);
    const Trial before = t;
    auto r = m->fill({ &t, 2, { 60, 75 }, {} });
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_TRUE(sameBits(t, before)) << "fill() must not modify the trial";
    // Applying the patch changes only the gap frames of marker 2, and undoing restores all bits.
    Trial applied = t;
    r->patch.swapWith(applied);
    for (std::size_t mk = 0; mk < t.markers.size(); ++mk)
        for (std::int64_t f = 0; f < 200; ++f) {
            const bool inGap = mk == 2 && f >= 60 && f < 75;
            if (!inGap) {
                ASSERT_EQ(applied.markers[mk].traj.x[static_cast<std::size_t>(f)],
                    t.markers[mk].traj.x[static_cast<std::size_t>(f)]);
                ASSERT_EQ(applied.markers[mk].traj.valid[static_cast<std::size_t>(f)],
                    t.markers[mk].traj.valid[static_cast<std::size_t>(f)]);
            } else {
                ASSERT_TRUE(applied.markers[mk].traj.isValid(f));
            }
        }
    r->patch.swapWith(applied);
    EXPECT_TRUE(sameBits(applied, before));
}

TEST_P(FillContract, IsDeterministic)
{
    const FillMethod* m = builtinFillMethods().find(GetParam());
    Trial t = clusterTrial();
    test::punch(t, 1, 140, 150);
    auto a = m->fill({ &t, 1, { 140, 150 }, {} });
    auto b = m->fill({ &t, 1, { 140, 150 }, {} });
    ASSERT_TRUE(a && b);
    EXPECT_EQ(std::memcmp(a->patch.x.data(), b->patch.x.data(), 10 * sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(a->patch.y.data(), b->patch.y.data(), 10 * sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(a->patch.z.data(), b->patch.z.data(), 10 * sizeof(double)), 0);
    EXPECT_EQ(a->note, b->note);
    EXPECT_EQ(a->donors, b->donors);
}

TEST_P(FillContract, RefusesWithAReasonWhenContextIsMissing)
{
    const FillMethod* m = builtinFillMethods().find(GetParam());
    // The gap starts the trial: no single-marker method has context before it; and there is only
    // one marker, so inter-marker methods have no donors.
    Trial t = test::makeHelix(60, 1);
    test::punch(t, 0, 0, 10);
    auto r = m->fill({ &t, 0, { 0, 10 }, {} });
    ASSERT_FALSE(r) << GetParam() << " filled a gap it cannot fill";
    EXPECT_FALSE(r.error().message.empty());
    EXPECT_TRUE(r.error().code == ErrorCode::NotEnoughContext || r.error().code == ErrorCode::NotEnoughDonors
        || r.error().code == ErrorCode::Refused)
        << r.error().message;
}

TEST_P(FillContract, RejectsARangeOutsideTheTrial)
{
    const FillMethod* m = builtinFillMethods().find(GetParam());
    Trial t = clusterTrial(50);
    auto r = m->fill({ &t, 0, { 45, 60 }, {} });
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument);
    auto r2 = m->fill({ &t, 9, { 10, 12 }, {} });
    ASSERT_FALSE(r2);
    EXPECT_EQ(r2.error().code, ErrorCode::InvalidArgument);
}

TEST_P(FillContract, DescribesItselfAndItsParameters)
{
    const FillMethod* m = builtinFillMethods().find(GetParam());
    EXPECT_FALSE(m->displayName().empty());
    EXPECT_FALSE(m->description().empty());
    for (const auto& p : m->parameters()) {
        EXPECT_FALSE(p.key.empty());
        EXPECT_FALSE(p.label.empty());
        EXPECT_FALSE(p.help.empty());
        if (p.kind == ParamSpec::Kind::Choice) {
            EXPECT_NE(std::find(p.choices.begin(), p.choices.end(), p.defaultValue), p.choices.end()) << p.key;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(EveryMethod, FillContract, ::testing::ValuesIn(builtinFillMethods().ids()),
    [](const ::testing::TestParamInfo<std::string>& param) {
        std::string s = param.param;
        for (auto& c : s)
            if (c == '-')
                c = '_';
        return s;
    });

TEST(FillRegistry, HasEveryMethodTheProductPromises)
{
    for (const char* id : { "linear", "lagrange2", "lagrange5", "lagrange", "polynomial", "cubic-spline", "pchip",
             "makima", "pattern", "rigid-body", "pca", "auto" })
        EXPECT_NE(builtinFillMethods().find(id), nullptr) << id;
    // Ids are unique.
    auto ids = builtinFillMethods().ids();
    std::sort(ids.begin(), ids.end());
    EXPECT_EQ(std::adjacent_find(ids.begin(), ids.end()), ids.end());
}
