// SPDX-License-Identifier: GPL-3.0-or-later
#include "trial_builders.h"

#include <trajfill/eval/evaluation.h>
#include <trajfill/fill/donors.h>
#include <trajfill/model/patch.h>

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <memory>
#include <set>
#include <string>
#include <vector>

using namespace trajfill;

namespace {

EvalConfig basicConfig()
{
    EvalConfig c;
    c.gapLengths = { 5, 10 };
    c.gapsPerLength = 20;
    c.seed = 7;
    c.methods = { { "linear", {}, "" }, { "lagrange5", {}, "" }, { "cubic-spline", {}, "" } };
    return c;
}

} // namespace

TEST(Evaluation, UniformBelowIsInRangeAndCoversIt)
{
    std::mt19937_64 rng(42);
    std::set<std::uint64_t> seen;
    for (int i = 0; i < 2000; ++i) {
        const auto v = uniformBelow(rng, 7);
        ASSERT_LT(v, 7u);
        seen.insert(v);
    }
    EXPECT_EQ(seen.size(), 7u);
    // mt19937_64's output is fixed by the C++ standard (10000th value of the default seed), so the
    // mapping gives the same numbers everywhere.
    std::mt19937_64 std64;
    std64.discard(9999);
    EXPECT_EQ(std64(), 9981545732273789042ULL);
}

TEST(Evaluation, QuantileInterpolatesLinearly)
{
    EXPECT_DOUBLE_EQ(quantile({ 4, 1, 3, 2 }, 0.5), 2.5);
    EXPECT_DOUBLE_EQ(quantile({ 1, 2, 3, 4, 5 }, 0.95), 4.8);
    EXPECT_DOUBLE_EQ(quantile({ 9 }, 0.3), 9.0);
    EXPECT_DOUBLE_EQ(quantile({}, 0.5), 0.0);
}

TEST(Evaluation, SameSeedSameNumbersOtherSeedOtherGaps)
{
    const Trial t = test::makeHelix(400, 2);
    auto a = evaluateFillMethods(t, basicConfig());
    auto b = evaluateFillMethods(t, basicConfig());
    ASSERT_TRUE(a && b);
    ASSERT_EQ(a->stats.size(), 2u * 2u * 3u);
    ASSERT_EQ(a->stats.size(), b->stats.size());
    for (std::size_t i = 0; i < a->stats.size(); ++i) {
        EXPECT_EQ(a->stats[i].meanMm, b->stats[i].meanMm);
        EXPECT_EQ(a->stats[i].p95Mm, b->stats[i].p95Mm);
    }
    ASSERT_EQ(a->gaps.size(), b->gaps.size());
    for (std::size_t i = 0; i < a->gaps.size(); ++i)
        EXPECT_EQ(a->gaps[i].range, b->gaps[i].range);
    auto cfg = basicConfig();
    cfg.seed = 8;
    auto c = evaluateFillMethods(t, cfg);
    ASSERT_TRUE(c);
    int differ = 0;
    for (std::size_t i = 0; i < a->gaps.size(); ++i)
        differ += a->gaps[i].range != c->gaps[i].range;
    EXPECT_GT(differ, 10);
}

TEST(Evaluation, GapsNeverOverlapRealHolesAndLeaveContext)
{
    Trial t = test::makeHelix(300, 1);
    test::punch(t, 0, 40, 45);
    test::punch(t, 0, 180, 182);
    test::punch(t, 0, 230, 260);
    for (std::int64_t len : { 5, 20, 50 }) {
        const int ctx = static_cast<int>(len / 2 + 5);
        const auto gaps = choosePunchedGaps(t, 0, len, 200, ctx, 3);
        ASSERT_FALSE(gaps.empty()) << len;
        for (const auto& g : gaps) {
            ASSERT_EQ(g.size(), len);
            for (std::int64_t f = g.begin - ctx; f < g.end + ctx; ++f) {
                ASSERT_GE(f, 0);
                ASSERT_LT(f, 300);
                ASSERT_TRUE(t.markers[0].traj.isValid(f))
                    << "gap " << g.begin << "+" << len << " touches hole at " << f;
            }
        }
    }
    // Nothing fits: no gaps, and the evaluation says so.
    EXPECT_TRUE(choosePunchedGaps(t, 0, 120, 10, 65, 3).empty());
    EvalConfig c = basicConfig();
    c.gapLengths = { 120 };
    auto r = evaluateFillMethods(t, c);
    ASSERT_TRUE(r);
    ASSERT_FALSE(r->warnings.empty());
    EXPECT_EQ(r->stats[0].gaps, 0);
}

TEST(Evaluation, IdenticalGapSetsForEveryMethodAndTruthKept)
{
    const Trial t = test::makeHelix(300, 1);
    auto r = evaluateFillMethods(t, basicConfig());
    ASSERT_TRUE(r);
    for (const auto& g : r->gaps) {
        ASSERT_EQ(g.methods.size(), 3u);
        ASSERT_EQ(g.truthX.size(), static_cast<std::size_t>(g.range.size()));
        for (std::size_t i = 0; i < g.truthX.size(); ++i)
            EXPECT_EQ(g.truthX[i], t.markers[0].traj.x[static_cast<std::size_t>(g.range.begin) + i]);
        for (const auto& m : g.methods) {
            ASSERT_TRUE(m.filled) << m.refusal;
            ASSERT_EQ(m.x.size(), g.truthX.size());
            // The stored per-gap error is the mean distance between fill and truth.
            double sum = 0;
            for (std::size_t i = 0; i < m.x.size(); ++i)
                sum += std::hypot(m.x[i] - g.truthX[i], m.y[i] - g.truthY[i], m.z[i] - g.truthZ[i]);
            EXPECT_NEAR(m.meanMm, sum / static_cast<double>(m.x.size()), 1e-12);
            EXPECT_LE(m.meanMm, m.rmseMm + 1e-12);
            EXPECT_LE(m.rmseMm, m.maxMm + 1e-12);
        }
    }
    // The trial itself is not modified.
    EXPECT_EQ(t.markers[0].traj.validCount(), 300u);
}

TEST(Evaluation, StatsAreConsistentAndOrderMethodsByAccuracyOnACurve)
{
    const Trial t = test::makeHelix(500, 1);
    auto cfg = basicConfig();
    cfg.gapLengths = { 20 };
    cfg.gapsPerLength = 30;
    auto r = evaluateFillMethods(t, cfg);
    ASSERT_TRUE(r);
    const EvalStats* lin = r->find(0, 0, 20);
    const EvalStats* l5 = r->find(0, 1, 20);
    const EvalStats* cs = r->find(0, 2, 20);
    ASSERT_TRUE(lin && l5 && cs);
    for (const EvalStats* s : { lin, l5, cs }) {
        EXPECT_EQ(s->gaps, 30);
        EXPECT_EQ(s->failures, 0);
        EXPECT_LE(s->medianMm, s->p95Mm);
        EXPECT_LE(s->p95Mm, s->maxMm);
        EXPECT_LE(s->meanMm, s->rmseMm);
        EXPECT_DOUBLE_EQ(s->gapMs, 200.0);
        EXPECT_EQ(s->contextFrames, 15); // floor(20/2) + 5, what the spline asks for too
    }
    // On a helix (constant curvature) a 20-frame chord is far off; polynomials are not.
    EXPECT_GT(lin->meanMm, 20 * l5->meanMm);
    EXPECT_GT(lin->meanMm, 20 * cs->meanMm);
    // The chord error of a circle of radius 100 over an arc of 21 * 0.05 rad peaks at
    // r (1 - cos(half arc)) = 100 * (1 - cos(0.525)) ~ 13.5 mm at mid-gap.
    EXPECT_NEAR(lin->maxMm, 100.0 * (1.0 - std::cos(0.525)), 0.5);
}

TEST(Evaluation, RefusalsCountAsFailures)
{
    const Trial t = test::makeHelix(300, 1);
    auto cfg = basicConfig();
    cfg.methods = { { "linear", {}, "" }, { "pattern", {}, "" } }; // no donor in a one-marker trial
    auto r = evaluateFillMethods(t, cfg);
    ASSERT_TRUE(r);
    const EvalStats* p = r->find(0, 1, 5);
    ASSERT_NE(p, nullptr);
    EXPECT_EQ(p->failures, p->gaps);
    EXPECT_TRUE(std::isnan(p->meanMm));
    EXPECT_FALSE(p->firstRefusal.empty());
    EXPECT_EQ(r->find(0, 0, 5)->failures, 0);
}

TEST(Evaluation, ProgressReachesOneAndCancelStops)
{
    const Trial t = test::makeHelix(300, 1);
    double last = 0;
    int calls = 0;
    auto r = evaluateFillMethods(t, basicConfig(), [&](double p) {
        EXPECT_GE(p, last);
        last = p;
        ++calls;
        return true;
    });
    ASSERT_TRUE(r);
    EXPECT_DOUBLE_EQ(last, 1.0);
    EXPECT_EQ(calls, 40);
    auto c = evaluateFillMethods(t, basicConfig(), [](double p) { return p < 0.3; });
    ASSERT_FALSE(c);
    EXPECT_EQ(c.error().code, ErrorCode::Cancelled);
}

TEST(Evaluation, RejectsBadConfigurations)
{
    const Trial t = test::makeHelix(100, 1);
    auto cfg = basicConfig();
    cfg.methods.push_back({ "nope", {}, "" });
    EXPECT_EQ(evaluateFillMethods(t, cfg).error().code, ErrorCode::InvalidArgument);
    cfg = basicConfig();
    cfg.gapLengths = { 0 };
    EXPECT_FALSE(evaluateFillMethods(t, cfg));
    cfg = basicConfig();
    cfg.markers = { 3 };
    EXPECT_FALSE(evaluateFillMethods(t, cfg));
    cfg = basicConfig();
    cfg.methods.clear();
    EXPECT_FALSE(evaluateFillMethods(t, cfg));
}

TEST(Evaluation, MethodLabelsNameParameters)
{
    ParamValues p;
    p.set("degree", "3");
    EvalMethod m { "lagrange", p, "" };
    EXPECT_EQ(m.displayLabel(), "lagrange(degree=3)");
    m.label = "L3";
    EXPECT_EQ(m.displayLabel(), "L3");
}

TEST(Evaluation, AddingAMarkerDoesNotMoveAnotherMarkersGaps)
{
    const Trial t = test::makeHelix(400, 3);
    auto one = basicConfig();
    one.markers = { 1 };
    auto three = basicConfig();
    three.markers = { 0, 1, 2 };
    auto a = evaluateFillMethods(t, one);
    auto b = evaluateFillMethods(t, three);
    ASSERT_TRUE(a && b);
    std::vector<FrameRange> ga, gb;
    for (const auto& g : a->gaps)
        ga.push_back(g.range);
    for (const auto& g : b->gaps)
        if (g.marker == 1)
            gb.push_back(g.range);
    EXPECT_EQ(ga, gb);
    EXPECT_EQ(a->find(1, 0, 10)->meanMm, b->find(1, 0, 10)->meanMm);
}

TEST(Evaluation, WithoutDetailsKeepsStatisticsOnly)
{
    const Trial t = test::makeHelix(300, 1);
    auto cfg = basicConfig();
    cfg.keepGapDetails = false;
    auto r = evaluateFillMethods(t, cfg);
    auto full = evaluateFillMethods(t, basicConfig());
    ASSERT_TRUE(r && full);
    ASSERT_EQ(r->gaps.size(), full->gaps.size());
    EXPECT_TRUE(r->gaps[0].truthX.empty());
    EXPECT_TRUE(r->gaps[0].methods[0].x.empty());
    EXPECT_EQ(r->gaps[0].methods[0].meanMm, full->gaps[0].methods[0].meanMm);
    for (std::size_t i = 0; i < r->stats.size(); ++i)
        EXPECT_EQ(r->stats[i].p95Mm, full->stats[i].p95Mm);
}

TEST(Evaluation, ErrorsAreInMillimetresWhateverTheUnits)
{
    Trial mm = test::makeHelix(300, 1);
    Trial m = mm;
    m.units = "m";
    for (auto& v : m.markers[0].traj.x)
        v /= 1000.0;
    for (auto& v : m.markers[0].traj.y)
        v /= 1000.0;
    for (auto& v : m.markers[0].traj.z)
        v /= 1000.0;
    auto a = evaluateFillMethods(mm, basicConfig());
    auto b = evaluateFillMethods(m, basicConfig());
    ASSERT_TRUE(a && b);
    for (std::size_t i = 0; i < a->stats.size(); ++i)
        EXPECT_NEAR(a->stats[i].meanMm, b->stats[i].meanMm, 1e-6 * a->stats[i].meanMm + 1e-9);
    Trial odd = mm;
    odd.units = "furlong";
    auto c = evaluateFillMethods(odd, basicConfig());
    ASSERT_TRUE(c);
    EXPECT_FALSE(c->warnings.empty());
}

// --- Several markers missing at once (EvalConfig::simultaneous) ---------------------------------

namespace {

/// Records, for every gap it is asked to fill, which markers are missing throughout the gap.
class SpyMethod : public FillMethod
{
public:
    struct Seen
    {
        std::size_t target = 0;
        FrameRange gap;
        std::vector<bool> missingThroughout, validThroughout; ///< per marker of the trial
    };
    std::shared_ptr<std::vector<Seen>> seen = std::make_shared<std::vector<Seen>>();

    std::string id() const override { return "spy"; }
    std::string displayName() const override { return "Spy"; }
    std::string description() const override { return "records what it sees; fills with the bounding frame"; }
    FillRequirements requirements(const ParamValues&, std::int64_t) const override { return {}; }
    Result<FillOutcome> fill(const FillRequest& req) const override
    {
        Seen s;
        s.target = req.marker;
        s.gap = req.gap;
        for (const auto& mk : req.trial->markers) {
            bool allMissing = true, allValid = true;
            for (std::int64_t f = req.gap.begin; f < req.gap.end; ++f) {
                allMissing = allMissing && !mk.traj.isValid(f);
                allValid = allValid && mk.traj.isValid(f);
            }
            s.missingThroughout.push_back(allMissing);
            s.validThroughout.push_back(allValid);
        }
        seen->push_back(std::move(s));
        const Trajectory& t = req.trial->markers[req.marker].traj;
        const auto b = static_cast<std::size_t>(req.gap.begin - 1);
        const auto n = static_cast<std::size_t>(req.gap.size());
        FillOutcome out;
        out.patch = TrajectoryPatch::filled(req.marker, req.gap, std::vector<double>(n, t.x[b]),
            std::vector<double>(n, t.y[b]), std::vector<double>(n, t.z[b]));
        out.chosenMethod = id();
        return out;
    }
};

/// Five markers riding one helix at fixed offsets from M1: 40, 10, 30 and 20 mm (so M3 and M5
/// are M1's nearest); with `star`, also an unlabelled "*6" 1 mm from M1.
Trial offsetMarkers(std::size_t frames, bool star = false)
{
    const double offset[] = { 0, 40, 10, 30, 20, 1 };
    std::vector<std::string> labels = { "M1", "M2", "M3", "M4", "M5" };
    if (star)
        labels.push_back("*6");
    return test::makeTrial(frames, labels, [&](std::size_t m, std::size_t i) {
        const double t = static_cast<double>(i) * 0.05;
        return std::array<double, 3> { 100.0 * std::cos(t) + offset[m], 100.0 * std::sin(t), 10.0 * t };
    });
}

} // namespace

TEST(EvaluationSimultaneous, NearestMarkersArePhysicalAndOrderedByMeanDistance)
{
    const Trial t = offsetMarkers(300);
    std::vector<double> d;
    EXPECT_EQ(nearestMarkers(t, 0, 2, &d), (std::vector<std::size_t> { 2, 4 }));
    ASSERT_EQ(d.size(), 2u);
    EXPECT_NEAR(d[0], 10.0, 1e-9);
    EXPECT_NEAR(d[1], 20.0, 1e-9);
    EXPECT_EQ(nearestMarkers(t, 0, 10), (std::vector<std::size_t> { 2, 4, 3, 1 }));
    // Ties (exactly 10 mm each way between still points): the lower index first.
    const Trial still = test::makeTrial(50, { "A", "B", "C", "D" }, [](std::size_t m, std::size_t) {
        const double x[] = { 0, 20, 10, 30 };
        return std::array<double, 3> { x[m], 0.0, 0.0 };
    });
    EXPECT_EQ(nearestMarkers(still, 2, 2), (std::vector<std::size_t> { 0, 1 }));
    EXPECT_EQ(nearestMarkers(still, 3, 3), (std::vector<std::size_t> { 1, 2, 0 }));
    // Only physicalMarkers() are candidates: an unlabelled "*6" 1 mm away is chosen only if that
    // function counts it as physical (it does not by label; by role only once roles are assigned).
    const Trial star = offsetMarkers(300, true);
    const auto phys = physicalMarkers(star);
    const bool starPhysical = std::find(phys.begin(), phys.end(), 5u) != phys.end();
    EXPECT_EQ(nearestMarkers(star, 0, 2),
        starPhysical ? (std::vector<std::size_t> { 5, 2 }) : (std::vector<std::size_t> { 2, 4 }));
    // A marker never valid together with the target is no candidate.
    Trial u = t;
    test::punch(u, 2, 0, 300);
    EXPECT_EQ(nearestMarkers(u, 0, 2), (std::vector<std::size_t> { 4, 3 }));
    // Long trials are sampled on a stride; the answer stays the same.
    EXPECT_EQ(nearestMarkers(offsetMarkers(25000), 0, 2), (std::vector<std::size_t> { 2, 4 }));
}

TEST(EvaluationSimultaneous, OneIsTheSingleMarkerProtocol)
{
    const Trial t = test::makeHelix(400, 3);
    auto cfg = basicConfig();
    cfg.methods = { { "linear", {}, "" }, { "pattern", {}, "" }, { "pca", {}, "" } }; // pca refuses here: nan
    auto a = evaluateFillMethods(t, cfg);
    cfg.simultaneous = 1;
    auto b = evaluateFillMethods(t, cfg);
    ASSERT_TRUE(a && b);
    EXPECT_TRUE(a->coBlanked.empty());
    ASSERT_EQ(a->stats.size(), b->stats.size());
    for (std::size_t i = 0; i < a->stats.size(); ++i) {
        EXPECT_EQ(a->stats[i].simultaneous, 1);
        EXPECT_TRUE(a->stats[i].coBlanked.empty());
        EXPECT_EQ(std::isnan(a->stats[i].meanMm), std::isnan(b->stats[i].meanMm));
        if (!std::isnan(a->stats[i].meanMm)) {
            EXPECT_EQ(a->stats[i].meanMm, b->stats[i].meanMm);
        }
        EXPECT_EQ(a->stats[i].failures, b->stats[i].failures);
    }
    // The gaps are those choosePunchedGaps draws without co-blanked markers.
    std::vector<FrameRange> expected, got;
    for (std::size_t m = 0; m < 3; ++m)
        for (const std::int64_t len : cfg.gapLengths) {
            const auto g = choosePunchedGaps(t, m, len, cfg.gapsPerLength, a->find(m, 0, len)->contextFrames, cfg.seed);
            expected.insert(expected.end(), g.begin(), g.end());
        }
    for (const auto& g : a->gaps)
        got.push_back(g.range);
    EXPECT_EQ(got, expected);
}

TEST(EvaluationSimultaneous, CoBlankedNearestMarkersAreMissingDuringEveryFill)
{
    Trial t = offsetMarkers(400);
    test::punch(t, 2, 100, 150); // M3, nearest to M1: its truth is unknown here, so no gap may touch it
    FillRegistry reg;
    auto spy = std::make_unique<SpyMethod>();
    auto seen = spy->seen;
    reg.add(std::move(spy));
    EvalConfig cfg;
    cfg.markers = { 0 };
    cfg.gapLengths = { 5, 20 };
    cfg.gapsPerLength = 30;
    cfg.seed = 11;
    cfg.methods = { { "spy", {}, "" } };
    cfg.registry = &reg;
    cfg.simultaneous = 3;
    const Trial before = t;
    auto r = evaluateFillMethods(t, cfg);
    ASSERT_TRUE(r) << r.error().message;
    ASSERT_EQ(r->coBlanked.size(), 1u);
    EXPECT_EQ(r->coBlanked[0].marker, 0u);
    EXPECT_EQ(r->coBlanked[0].markers, (std::vector<std::size_t> { 2, 4 }));
    EXPECT_EQ(r->coBlanked[0].labels, (std::vector<std::string> { "M3", "M5" }));
    EXPECT_NEAR(r->coBlanked[0].meanDistanceMm[0], 10.0, 1e-9);
    for (const auto& s : r->stats) {
        EXPECT_EQ(s.simultaneous, 3);
        EXPECT_EQ(s.coBlanked, (std::vector<std::string> { "M3", "M5" }));
        EXPECT_EQ(s.gaps, 30);
    }
    ASSERT_FALSE(seen->empty());
    for (const auto& s : *seen) {
        EXPECT_EQ(s.target, 0u);
        EXPECT_TRUE(s.missingThroughout[0]);
        EXPECT_TRUE(s.missingThroughout[2]) << s.gap.begin;
        EXPECT_TRUE(s.missingThroughout[4]) << s.gap.begin;
        EXPECT_TRUE(s.validThroughout[1]);
        EXPECT_TRUE(s.validThroughout[3]);
        // Only frames with ground truth: the co-blanked M3 is valid over every punched gap.
        EXPECT_TRUE(s.gap.end <= 100 || s.gap.begin >= 150) << s.gap.begin << "-" << s.gap.end;
    }
    // Every gap is restored before the next: the working copy never accumulates holes, and the
    // caller's trial is untouched.
    for (std::size_t m = 0; m < t.markers.size(); ++m)
        EXPECT_EQ(t.markers[m].traj.valid, before.markers[m].traj.valid);
    EXPECT_EQ(r->find(0, 0, 5)->gaps, 30);
}

TEST(EvaluationSimultaneous, DonorMethodsLoseTheirDonors)
{
    // Three markers: with K = 3 both possible donors of each target are blanked with it, so
    // pattern (one donor) and rigid-body (three) refuse every gap; linear does not care.
    const Trial t = test::makeHelix(400, 3);
    auto cfg = basicConfig();
    cfg.methods = { { "linear", {}, "" }, { "pattern", {}, "" }, { "rigid-body", {}, "" } };
    auto one = evaluateFillMethods(t, cfg);
    cfg.simultaneous = 3;
    auto three = evaluateFillMethods(t, cfg);
    ASSERT_TRUE(one && three);
    for (std::size_t m = 0; m < 3; ++m)
        for (const std::int64_t len : cfg.gapLengths) {
            EXPECT_EQ(one->find(m, 1, len)->failures, 0) << one->find(m, 1, len)->firstRefusal;
            EXPECT_EQ(three->find(m, 0, len)->failures, 0);
            EXPECT_EQ(
                three->find(m, 0, len)->meanMm, one->find(m, 0, len)->meanMm); // the same gaps: M valid throughout
            EXPECT_EQ(three->find(m, 1, len)->failures, three->find(m, 1, len)->gaps);
            EXPECT_EQ(three->find(m, 2, len)->failures, three->find(m, 2, len)->gaps);
        }
    // K = 2 on three markers: each target keeps one donor, the farther one.
    cfg.simultaneous = 2;
    auto two = evaluateFillMethods(t, cfg);
    ASSERT_TRUE(two);
    ASSERT_EQ(two->coBlanked.size(), 3u);
    EXPECT_EQ(two->coBlanked[0].markers, (std::vector<std::size_t> { 1 }));
    EXPECT_EQ(two->find(0, 1, 5)->failures, 0) << two->find(0, 1, 5)->firstRefusal;
}

TEST(EvaluationSimultaneous, TooFewMarkersWarnsAndCountsWhatWasBlanked)
{
    const Trial t = test::makeHelix(300, 2);
    auto cfg = basicConfig();
    cfg.markers = { 0 };
    cfg.simultaneous = 4;
    auto r = evaluateFillMethods(t, cfg);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->stats[0].simultaneous, 2);
    EXPECT_EQ(r->stats[0].coBlanked, (std::vector<std::string> { "M2" }));
    bool warned = false;
    for (const auto& w : r->warnings)
        warned = warned || w.find("only 1 other") != std::string::npos;
    EXPECT_TRUE(warned);
    cfg.simultaneous = 0;
    EXPECT_EQ(evaluateFillMethods(t, cfg).error().code, ErrorCode::InvalidArgument);
}
