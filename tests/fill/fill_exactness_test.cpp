// SPDX-License-Identifier: GPL-3.0-or-later
// Each single-marker method is exact on the functions it can represent, and the Lagrange node
// rule is the documented one (hand-computed values).
#include "trial_builders.h"

#include <trajfill/fill/fill_method.h>

#include <cmath>
#include <gtest/gtest.h>

using namespace trajfill;

namespace {

Result<FillOutcome> fillWith(
    const std::string& id, const Trial& t, std::size_t marker, FrameRange gap, ParamValues params = {})
{
    const FillMethod* m = builtinFillMethods().find(id);
    EXPECT_NE(m, nullptr) << id;
    return m->fill({ &t, marker, gap, std::move(params) });
}

/// A trial whose x, y, z are polynomials of degree `deg` in the frame index (different per axis).
Trial polynomialTrial(int deg, std::size_t frames = 80)
{
    return test::makeTrial(frames, { "P" }, [deg](std::size_t, std::size_t i) {
        const double u = (static_cast<double>(i) - 40.0) / 10.0;
        double x = 0, y = 0, z = 0;
        for (int k = 0; k <= deg; ++k) {
            x += (k + 1.0) * std::pow(u, k);
            y += (k % 2 ? -2.0 : 0.5) * std::pow(u, k);
            z += 3.0 / (k + 1.0) * std::pow(u, k);
        }
        return std::array<double, 3> { x, y, z };
    });
}

void expectExact(const FillOutcome& o, const Trial& truth, std::size_t marker, double tol)
{
    const auto& t = truth.markers[marker].traj;
    for (std::size_t i = 0; i < o.patch.x.size(); ++i) {
        const auto f = static_cast<std::size_t>(o.patch.range.begin) + i;
        EXPECT_NEAR(o.patch.x[i], t.x[f], tol) << "frame " << f;
        EXPECT_NEAR(o.patch.y[i], t.y[f], tol) << "frame " << f;
        EXPECT_NEAR(o.patch.z[i], t.z[f], tol) << "frame " << f;
    }
}

double maxError(const FillOutcome& o, const Trial& truth, std::size_t marker)
{
    double e = 0;
    const auto& t = truth.markers[marker].traj;
    for (std::size_t i = 0; i < o.patch.x.size(); ++i) {
        const auto f = static_cast<std::size_t>(o.patch.range.begin) + i;
        e = std::max(e, std::hypot(o.patch.x[i] - t.x[f], o.patch.y[i] - t.y[f], o.patch.z[i] - t.z[f]));
    }
    return e;
}

} // namespace

TEST(LagrangeFill, DegreeNIsExactOnDegreeNPolynomials)
{
    for (int deg = 1; deg <= 9; ++deg) {
        const Trial truth = polynomialTrial(deg);
        Trial t = truth;
        test::punch(t, 0, 35, 47);
        ParamValues p;
        p.set("degree", std::to_string(deg));
        auto r = fillWith("lagrange", t, 0, { 35, 47 }, p);
        ASSERT_TRUE(r) << r.error().message;
        expectExact(*r, truth, 0, 1e-6 * std::pow(10.0, deg / 3));
    }
}

TEST(LagrangeFill, LowerDegreeIsNotExactOnAHigherDegreePolynomial)
{
    // Guards the exactness test: a degree-4 polynomial is not reproduced by degree 2 or 3.
    const Trial truth = polynomialTrial(4);
    Trial t = truth;
    test::punch(t, 0, 35, 47);
    auto r = fillWith("lagrange2", t, 0, { 35, 47 });
    ASSERT_TRUE(r);
    EXPECT_GT(maxError(*r, truth, 0), 0.1);
}

TEST(LagrangeFill, FixedDegreeMethodsAreExactOnTheirDegree)
{
    for (auto [id, deg] :
        { std::pair { "lagrange2", 2 }, std::pair { "lagrange5", 5 }, std::pair { "polynomial", 3 } }) {
        const Trial truth = polynomialTrial(deg);
        Trial t = truth;
        test::punch(t, 0, 20, 30);
        auto r = fillWith(id, t, 0, { 20, 30 });
        ASSERT_TRUE(r) << id << ": " << r.error().message;
        expectExact(*r, truth, 0, 1e-7);
    }
}

TEST(LagrangeFill, Degree5UsesThreeNodesEachSide)
{
    Trial t = polynomialTrial(1, 40);
    test::punch(t, 0, 20, 25);
    auto r = fillWith("lagrange5", t, 0, { 20, 25 });
    ASSERT_TRUE(r);
    EXPECT_EQ(r->contextFrames, (std::vector<std::int64_t> { 17, 18, 19, 25, 26, 27 }));
}

TEST(LagrangeFill, HandComputedDegree2WithKnownNodes)
{
    // x values at nodes: frame 8 -> 1, frame 9 -> 4, frame 12 -> 2, frame 13 -> 0 (others far away).
    // Gap = frames 10, 11.
    // more-before nodes {8, 9, 12}: p(10) = 1*(0*-2)/((−1)(−4)) ... computed by hand:
    //   l8(10) = (10-9)(10-12)/((8-9)(8-12)) = (1)(-2)/((-1)(-4)) = -0.5
    //   l9(10) = (10-8)(10-12)/((9-8)(9-12)) = (2)(-2)/((1)(-3)) = 4/3
    //   l12(10) = (10-8)(10-9)/((12-8)(12-9)) = 2/12 = 1/6
    //   p(10) = 1*(-0.5) + 4*(4/3) + 2*(1/6) = -0.5 + 16/3 + 1/3 = 31/6
    //   p(11): l8 = (2)(-1)/4 = -0.5, l9 = (3)(-1)/(-3) = 1, l12 = (3)(2)/12 = 0.5 -> -0.5 + 4 + 1 = 4.5
    // more-after nodes {9, 12, 13}:
    //   p(10): l9 = (10-12)(10-13)/((9-12)(9-13)) = 6/12 = 0.5, l12 = (10-9)(10-13)/((12-9)(12-13)) = -3/-3 = 1,
    //          l13 = (10-9)(10-12)/((13-9)(13-12)) = -2/4 = -0.5 -> 4*0.5 + 2*1 + 0 = 4
    //   p(11): l9 = (-1)(-2)/12 = 1/6, l12 = (2)(-2)/(-3) = 4/3, l13 = (2)(-1)/4 = -0.5 -> 4/6 + 8/3 = 10/3
    Trial t = test::makeTrial(20, { "A" }, [](std::size_t, std::size_t i) {
        double x = 100.0;
        if (i == 8)
            x = 1;
        if (i == 9)
            x = 4;
        if (i == 12)
            x = 2;
        if (i == 13)
            x = 0;
        return std::array<double, 3> { x, 0.0, 0.0 };
    });
    test::punch(t, 0, 10, 12);
    ParamValues before, after, avg;
    before.set("split", "more-before");
    after.set("split", "more-after");
    auto rb = fillWith("lagrange2", t, 0, { 10, 12 }, before);
    auto ra = fillWith("lagrange2", t, 0, { 10, 12 }, after);
    auto rv = fillWith("lagrange2", t, 0, { 10, 12 }, avg);
    ASSERT_TRUE(rb && ra && rv);
    EXPECT_NEAR(rb->patch.x[0], 31.0 / 6.0, 1e-12);
    EXPECT_NEAR(rb->patch.x[1], 4.5, 1e-12);
    EXPECT_NEAR(ra->patch.x[0], 4.0, 1e-12);
    EXPECT_NEAR(ra->patch.x[1], 10.0 / 3.0, 1e-12);
    // The default averages both node sets.
    EXPECT_NEAR(rv->patch.x[0], (31.0 / 6.0 + 4.0) / 2.0, 1e-12);
    EXPECT_NEAR(rv->patch.x[1], (4.5 + 10.0 / 3.0) / 2.0, 1e-12);
    EXPECT_EQ(rb->contextFrames, (std::vector<std::int64_t> { 8, 9, 12 }));
    EXPECT_EQ(ra->contextFrames, (std::vector<std::int64_t> { 9, 12, 13 }));
}

TEST(LagrangeFill, MissingNodeStepsOutwardAndStrideSpacesNodes)
{
    Trial t = polynomialTrial(5, 60);
    test::punch(t, 0, 30, 34);
    test::punch(t, 0, 28, 29); // a missing frame among the nodes before the gap
    auto r = fillWith("lagrange5", t, 0, { 30, 34 });
    ASSERT_TRUE(r);
    EXPECT_EQ(r->contextFrames, (std::vector<std::int64_t> { 26, 27, 29, 34, 35, 36 }));
    expectExact(*r, polynomialTrial(5, 60), 0, 1e-6);

    ParamValues p;
    p.set("stride", "3");
    auto s = fillWith("lagrange5", t, 0, { 30, 34 }, p);
    ASSERT_TRUE(s);
    // before: 29, 26, 23; after: 34, 37, 40.
    EXPECT_EQ(s->contextFrames, (std::vector<std::int64_t> { 23, 26, 29, 34, 37, 40 }));
}

TEST(LagrangeFill, RefusalNamesWhatIsMissing)
{
    Trial t = polynomialTrial(2, 40);
    test::punch(t, 0, 0, 1);
    test::punch(t, 0, 2, 10); // only frame 1 is valid before the gap 2..10
    auto r = fillWith("lagrange5", t, 0, { 2, 10 });
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::NotEnoughContext);
    EXPECT_EQ(r.error().message, "needs 3 valid frames before the gap; there is 1");
    ParamValues bad;
    bad.set("degree", "12");
    auto b = fillWith("lagrange", polynomialTrial(2, 40), 0, { 20, 22 }, bad);
    ASSERT_FALSE(b);
    EXPECT_EQ(b.error().code, ErrorCode::InvalidArgument);
}

TEST(LinearFill, ExactOnLinesInAllThreeAxes)
{
    const Trial truth = polynomialTrial(1);
    Trial t = truth;
    test::punch(t, 0, 5, 60);
    auto r = fillWith("linear", t, 0, { 5, 60 });
    ASSERT_TRUE(r);
    expectExact(*r, truth, 0, 1e-9);
}

TEST(CubicSplineFill, ExactOnCubics)
{
    const Trial truth = polynomialTrial(3, 120);
    Trial t = truth;
    test::punch(t, 0, 50, 70);
    auto r = fillWith("cubic-spline", t, 0, { 50, 70 });
    ASSERT_TRUE(r) << r.error().message;
    expectExact(*r, truth, 0, 1e-6);
    // The seed window is floor(20/2)+5 = 15 frames each side.
    ASSERT_EQ(r->contextFrames.size(), 30u);
    EXPECT_EQ(r->contextFrames.front(), 35);
    EXPECT_EQ(r->contextFrames.back(), 84);
}

TEST(CubicSplineFill, IsNotExactOnAQuarticButClose)
{
    const Trial truth = polynomialTrial(4, 120);
    Trial t = truth;
    test::punch(t, 0, 50, 60);
    auto r = fillWith("cubic-spline", t, 0, { 50, 60 });
    ASSERT_TRUE(r);
    const double e = maxError(*r, truth, 0);
    EXPECT_GT(e, 1e-6);
    EXPECT_LT(e, 1.0);
}

TEST(CubicSplineFill, AcceptsFiveFramesAndRefusesFour)
{
    Trial t = polynomialTrial(3, 60);
    test::punch(t, 0, 0, 15);
    test::punch(t, 0, 20, 40); // 5 valid frames (15..19) before the gap
    auto r = fillWith("cubic-spline", t, 0, { 20, 40 });
    ASSERT_TRUE(r) << r.error().message;
    expectExact(*r, polynomialTrial(3, 60), 0, 1e-6);
    test::punch(t, 0, 15, 16);
    auto r2 = fillWith("cubic-spline", t, 0, { 20, 40 });
    ASSERT_FALSE(r2);
    EXPECT_EQ(r2.error().message, "needs 5 valid frames before the gap; there are 4");
}

TEST(PchipMakimaFill, ExactOnLinesAndMonotoneBetweenMonotoneData)
{
    const Trial line = polynomialTrial(1);
    for (const char* id : { "pchip", "makima" }) {
        Trial t = line;
        test::punch(t, 0, 30, 45);
        auto r = fillWith(id, t, 0, { 30, 45 });
        ASSERT_TRUE(r) << id;
        expectExact(*r, line, 0, 1e-9);
    }
    // A step: PCHIP never leaves the range of the two bounding values.
    Trial step = test::makeTrial(40, { "S" }, [](std::size_t, std::size_t i) {
        return std::array<double, 3> { i < 20 ? 0.0 : 10.0, 0.0, 0.0 };
    });
    test::punch(step, 0, 18, 22);
    auto r = fillWith("pchip", step, 0, { 18, 22 });
    ASSERT_TRUE(r);
    for (double v : r->patch.x) {
        EXPECT_GE(v, 0.0);
        EXPECT_LE(v, 10.0);
    }
    for (std::size_t i = 1; i < r->patch.x.size(); ++i)
        EXPECT_GE(r->patch.x[i], r->patch.x[i - 1]);
}

TEST(PchipMakimaFill, HandComputedPchipOnAParabola)
{
    // Nodes at frames 8, 9 | gap 10, 11 | 12, 13 with x = f^2 - 20 f (secants: -3, -1 (over 3 frames), 5).
    // Node 9: secants -3 (8->9) and (x12-x9)/3 = (-96 - -99)/3 = 1 -> signs differ -> slope 0.
    // Node 12: secants 1 and (x13 - x12) = -91 - -96 = 5 -> same sign; w1 = 2*1 + 3 = 5, w2 = 1 + 2*3 = 7;
    //   slope = 12 / (5/1 + 7/5) = 12 / 6.4 = 1.875.
    // Hermite on [9, 12], y0 = -99, y1 = -96, d0 = 0, d1 = 1.875, h = 3:
    //   t = 1/3: h00 = 20/27, h01 = 7/27, h11 = -2/27 -> -99*20/27 - 96*7/27 - 2/27*3*1.875 = -98.4259259...
    Trial t = test::makeTrial(20, { "Q" }, [](std::size_t, std::size_t i) {
        const double f = static_cast<double>(i);
        return std::array<double, 3> { f * f - 20 * f, 0.0, 0.0 };
    });
    test::punch(t, 0, 10, 12);
    auto r = fillWith("pchip", t, 0, { 10, 12 });
    ASSERT_TRUE(r);
    EXPECT_NEAR(r->patch.x[0], (-99.0 * 20 - 96.0 * 7 - 2.0 * 3 * 1.875) / 27.0, 1e-12);
}
