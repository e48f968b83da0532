// SPDX-License-Identifier: GPL-3.0-or-later
// Automatic method choice, measured on the trial itself (docs/fill-methods.md, "auto"):
//  1. Window: the work happens on a copy of the frames within `search` frames of the gap (plus
//     context), so the cost of a gap does not depend on the trial's length.
//  2. Test gaps of the gap's length L: up to `test-gaps` stretches of the same marker with
//     floor(L/2)+5 valid frames either side, spread evenly over the window (not only the nearest,
//     which may all fall in one slow phase of the movement), apart from one another and from the
//     real gap, and first where every donor seen throughout the real gap is seen too (a test gap
//     over another marker's hole would measure a fill without that donor, and train on other
//     frames). They are punched all at once, so the inter-marker methods train once for all, and
//     each copies the real gap's co-missing pattern (markers missing in the gap are blanked at the
//     same offsets in the test gap), so donors missing in the real gap are missing in the tests.
//  3. Cross-marker tests: while there are fewer than `test-gaps`, the gap's own frames are punched,
//     one marker at a time, into the nearest donor candidates seen around them. A marker in a short
//     trial with no complete stretch is thus still tested, on the motion of its neighbours.
//  4. Every other method fills every test gap; one that refuses any is out. Single-marker
//     interpolators may not win a gap longer than 10 frames on fewer than 3 test gaps.
//  5. Combinations scored on the test fills: model averaging (Tits et al. 2018, weights from the
//     test errors) of the best methods within 1.5x of the best error (at most 3, weights 1/error^2);
//     stacking of the best 4 within 3x (the non-negative weights summing to 1 that minimise the
//     squared test error, scored with each test gap left out of its own fit); and blends of the
//     best interpolator at the gap's edges into the best inter-marker method, or into the average
//     of the best inter-marker methods, inside it. A combination is used when it measures better
//     than the best single method.
//  6. With nothing to test on, methods are tried in a fixed order, inter-marker first (kFallback).
// Every fill carries its estimate: mean and SD over the test gaps of each gap's mean error.
#include "fill/fill_util.h"
#include "fill/methods.h"

#include <trajfill/fill/donors.h>
#include <trajfill/fill/model_averaging.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace trajfill {
namespace {

using namespace fillutil;

/// Methods tried in this order when there is no test gap at all: inter-marker first.
constexpr const char* kFallback[] = { "pca", "rigid-body", "kalman", "local-pca", "pattern", "woltring", "cubic-spline",
    "lagrange5", "linear" };

/// Methods auto never runs as candidates: itself, and the generic Lagrange (lagrange2/5 stand for it).
bool excluded(const std::string& id)
{
    return id == "auto" || id == "lagrange";
}

struct TestGap
{
    std::size_t marker;
    FrameRange range; // in the window's frames
};

struct Candidate
{
    const FillMethod* method = nullptr;
    ParamValues params; // what auto passes to the method
    std::string label; // the method's id, with the parameters that differ from auto's own
    std::vector<double> gapErrors; // per test gap: mean 3D error (trial units)
    std::vector<std::vector<double>> fills; // per test gap: x.., y.., z.. (3 L values)
    double mean = 0.0;
};

/// Mean 3D distance between a fill stored as x.., y.., z.. (3 L values) and the truth from frame `first`.
double meanError(const std::vector<double>& xyz, const Trajectory& truth, std::size_t first)
{
    const std::size_t len = xyz.size() / 3;
    double sum = 0.0;
    for (std::size_t i = 0; i < len; ++i) {
        const std::size_t f = first + i;
        sum += std::sqrt(std::pow(xyz[i] - truth.x[f], 2) + std::pow(xyz[len + i] - truth.y[f], 2)
            + std::pow(xyz[2 * len + i] - truth.z[f], 2));
    }
    return sum / static_cast<double>(len);
}

/// A single-marker method (it needs no donors).
bool isInterpolator(const FillMethod& m, std::int64_t len)
{
    return m.requirements({}, len).donorsNeeded == 0;
}

double meanOf(const std::vector<double>& v)
{
    double s = 0.0;
    for (const double d : v)
        s += d;
    return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

double sdOf(const std::vector<double>& v)
{
    if (v.size() < 2)
        return 0.0;
    const double m = meanOf(v);
    double s = 0.0;
    for (const double d : v)
        s += (d - m) * (d - m);
    return std::sqrt(s / static_cast<double>(v.size() - 1));
}

class AutoFill final : public FillMethod
{
public:
    std::string id() const override { return "auto"; }
    std::string displayName() const override { return "Automatic (best measured)"; }
    std::string description() const override
    {
        return "Punches test gaps of the same length around the gap (in the marker, or in its neighbours), "
               "fills them with every method, and uses the best, or a weighted average of the best few.";
    }
    std::vector<ParamSpec> parameters() const override
    {
        return { { "test-gaps", "Test gaps", ParamSpec::Kind::Int, "10", 1, 20, {},
                     "How many test gaps each method fills." },
            { "search", "Search distance (frames)", ParamSpec::Kind::Int, "2000", 10, 100000, {},
                "How far from the gap test gaps and training frames may lie." },
            { "average", "Model averaging", ParamSpec::Kind::Bool, "true", 0, 0, {},
                "Average the best methods weighted by their test error when that measures better." },
            { "variants", "Test PCA variants", ParamSpec::Kind::Bool, "true", 0, 0, {},
                "For gaps of 20 frames or more, also test pca with min-cum-sv 0.999 and 0.95 and, where "
                "every other marker is seen, pca with weight-scale 100 and local-pca with bandwidth 1: "
                "which suits a gap varies from marker to marker (docs/fill-methods.md)." },
            { "kalman", "Test the Kalman smoother", ParamSpec::Kind::Bool, "false", 0, 0, {},
                "Also test kalman: it costs more than half of auto's time and was the best method on 2% "
                "of the walking rows measured (docs/fill-methods.md)." } };
    }
    FillRequirements requirements(const ParamValues&, std::int64_t gapLength) const override
    {
        const int c = static_cast<int>(std::min<std::int64_t>(gapLength / 2 + 5, 500));
        return { c, c, 0 };
    }

    Result<FillOutcome> fill(const FillRequest& req) const override;
};

/// Parameters auto passes to a candidate: the PCA family trains on the whole window; woltring
/// interpolates (its GCV search was a seventh of auto's time, and below 32 frames, where it can win,
/// GCV interpolates anyway).
ParamValues candidateParams(const FillMethod& m)
{
    ParamValues p;
    if (m.id() == "pca" || m.id() == "local-pca")
        p.set("window", "0");
    if (m.id() == "woltring")
        p.set("mode", "interpolate");
    return p;
}

Result<FillOutcome> AutoFill::fill(const FillRequest& req) const
{
    if (auto st = checkRequest(req); !st)
        return st.error();
    const std::int64_t testGaps = req.params.integer("test-gaps", 10);
    const std::int64_t search = req.params.integer("search", 2000);
    const bool average = req.params.flag("average", true);
    const bool withKalman = req.params.flag("kalman", false);
    const bool variants = req.params.flag("variants", true);
    if (testGaps < 1 || testGaps > 20 || search < 10)
        return makeError(ErrorCode::InvalidArgument, "test-gaps must be 1..20 and search at least 10 frames");
    const Trial& trial = *req.trial;
    const std::int64_t len = req.gap.size();
    const std::int64_t ctx = std::max<std::int64_t>(len / 2 + 5, 3);
    const auto frames = static_cast<std::int64_t>(trial.frameCount());

    // 1. The window.
    const std::int64_t wBegin = std::max<std::int64_t>(0, req.gap.begin - search - len - ctx);
    const std::int64_t wEnd = std::min(frames, req.gap.end + search + len + ctx);
    // The window copy is kept per thread: its arrays keep their storage from gap to gap.
    thread_local Trial work;
    // With more physical markers than kMaxDonors, only the target and its nearest donors are
    // copied (work.markers[i] is trial.markers[pool[i]]), so a gap's cost does not grow with the
    // marker count; otherwise every point is, at its own index.
    std::vector<std::size_t> pool;
    std::size_t target = req.marker;
    {
        const std::size_t donors = donorCandidates(trial).size();
        if (donors > kMaxDonors + (isDonorCandidate(trial.markers[req.marker]) ? 1 : 0)) {
            pool = nearestDonors(trial, req.marker, req.gap);
            pool.insert(std::lower_bound(pool.begin(), pool.end(), req.marker), req.marker);
            target = static_cast<std::size_t>(std::lower_bound(pool.begin(), pool.end(), req.marker) - pool.begin());
            windowCopy(trial, wBegin, wEnd, pool, work);
        } else {
            windowCopy(trial, wBegin, wEnd, work);
        }
    }
    auto orig = [&pool](std::size_t m) { return pool.empty() ? m : pool[m]; };
    const FrameRange gap { req.gap.begin - wBegin, req.gap.end - wBegin };
    const auto wFrames = wEnd - wBegin;
    Trajectory& wt = work.markers[target].traj;

    // Donor candidates seen throughout the real gap, and whether another is missing somewhere in
    // it (a co-occurring gap).
    std::vector<std::size_t> seenInGap;
    bool coMissing = false;
    for (std::size_t m = 0; m < work.markers.size(); ++m) {
        if (m == target || !isDonorCandidate(work.markers[m]))
            continue;
        if (validThroughout(work.markers[m].traj, gap.begin, gap.end))
            seenInGap.push_back(m);
        else
            coMissing = true;
    }

    // 2. Same-marker test gaps, spread over the window.
    std::vector<TestGap> tests;
    {
        std::vector<std::int64_t> run(static_cast<std::size_t>(wFrames) + 1, 0); // valid run from f on
        for (std::int64_t f = wFrames - 1; f >= 0; --f)
            run[static_cast<std::size_t>(f)] = wt.isValid(f) ? run[static_cast<std::size_t>(f) + 1] + 1 : 0;
        // Frames where a donor seen throughout the real gap is missing (prefix counts): a test gap
        // over one would be filled without a donor the real gap has, by other donors and other
        // training frames, so it would measure another problem. Such test gaps are taken last.
        std::vector<std::int64_t> lacking(static_cast<std::size_t>(wFrames) + 1, 0);
        {
            std::vector<std::uint8_t> missing(static_cast<std::size_t>(wFrames), 0);
            for (const std::size_t m : seenInGap) {
                const Trajectory& t = work.markers[m].traj;
                for (std::int64_t f = 0; f < wFrames; ++f)
                    missing[static_cast<std::size_t>(f)] |= t.isValid(f) ? 0 : 1;
            }
            for (std::int64_t f = 0; f < wFrames; ++f)
                lacking[static_cast<std::size_t>(f) + 1] =
                    lacking[static_cast<std::size_t>(f)] + missing[static_cast<std::size_t>(f)];
        }
        std::vector<std::int64_t> clean, other;
        for (std::int64_t s = ctx; s + len + ctx <= wFrames; ++s)
            if (run[static_cast<std::size_t>(s - ctx)] >= len + 2 * ctx)
                (lacking[static_cast<std::size_t>(s + len)] == lacking[static_cast<std::size_t>(s)] ? clean : other)
                    .push_back(s);
        // Evenly over the candidates, each apart from the others by its context: the clean ones
        // first, then, if too few, the others.
        std::vector<std::int64_t> chosen;
        const auto want = static_cast<std::size_t>(testGaps);
        for (const auto* starts : { &clean, &other })
            for (int pass = 0; pass < 2 && chosen.size() < want && !starts->empty(); ++pass) {
                const double step = static_cast<double>(starts->size()) / static_cast<double>(want);
                for (std::size_t i = 0; i < want; ++i) {
                    const std::size_t idx = std::min(starts->size() - 1,
                        static_cast<std::size_t>((static_cast<double>(i) + (pass ? 0.0 : 0.5)) * step));
                    const std::int64_t s = (*starts)[idx];
                    const bool clear = std::all_of(
                        chosen.begin(), chosen.end(), [&](std::int64_t c) { return std::llabs(c - s) >= len + ctx; });
                    if (clear && chosen.size() < want)
                        chosen.push_back(s);
                }
            }
        std::sort(chosen.begin(), chosen.end());
        for (const std::int64_t s : chosen)
            tests.push_back({ target, { s, s + len } });
    }
    const std::size_t sameMarkerTests = tests.size();

    // 3. Cross-marker tests: the gap's frames punched into the nearest complete neighbours.
    if (tests.size() < static_cast<std::size_t>(testGaps)) {
        // The neighbour must be seen over the gap and its context (clipped to the window).
        const std::int64_t a = std::max<std::int64_t>(0, gap.begin - ctx), b = std::min(wFrames, gap.end + ctx);
        std::vector<std::int64_t> near;
        for (std::int64_t f = a; f < b; ++f)
            if (wt.isValid(f))
                near.push_back(f);
        std::vector<std::pair<double, std::size_t>> cands;
        for (const std::size_t m : physicalMarkers(work)) {
            if (m == target || !validThroughout(work.markers[m].traj, a, b))
                continue;
            const auto s = distanceStats(wt, work.markers[m].traj, near);
            cands.push_back({ s.count ? s.mean : std::numeric_limits<double>::infinity(), m });
        }
        std::sort(cands.begin(), cands.end());
        for (const auto& c : cands) {
            if (tests.size() >= static_cast<std::size_t>(testGaps))
                break;
            tests.push_back({ c.second, gap });
        }
    }

    const FillRegistry& reg = builtinFillMethods();
    const double toMm = 1.0 / unitScale(trial.units);
    const char* unit = (trial.units == "m" || trial.units == "cm" || trial.units == "mm") ? "mm" : trial.units.c_str();

    // 4. Every candidate on every test gap. Same-marker tests are punched together; each
    //    cross-marker test alone.
    std::vector<Candidate> cands;
    for (const auto& method : reg.methods())
        if (!excluded(method->id()) && (withKalman || method->id() != "kalman"))
            cands.push_back({ method.get(), candidateParams(*method), method->id(), {}, {}, 0.0 });
    if (variants && len >= 20) {
        // The PCA family with other distance weights, bandwidths and numbers of axes: which suits a
        // gap varies from marker to marker, and the test gaps measure it. Below 20 frames the
        // interpolators win. With co-occurring gaps only the numbers of axes vary: there the
        // narrower weights can leave the fit to far donors of tiny weight, and a fill that passed
        // its test gaps can go astray in the real one (measured with 3 markers missing together:
        // errors of metres), while fewer or more axes of the same weighted fit stay near it.
        for (std::size_t c = 0, n = cands.size(); c < n; ++c) {
            const std::string id = cands[c].method->id();
            std::vector<std::pair<std::string, std::string>> alt;
            if (id == "pca") {
                alt = { { "min-cum-sv", "0.999" }, { "min-cum-sv", "0.95" } };
                if (!coMissing)
                    alt.insert(alt.begin(), { "weight-scale", "100" });
            } else if (id == "local-pca" && !coMissing) {
                alt = { { "bandwidth", "1" } };
            }
            for (const auto& [k, v] : alt) {
                Candidate cd { cands[c].method, cands[c].params, id + "(" + k + "=" + v + ")", {}, {}, 0.0 };
                cd.params.set(k, v);
                cands.push_back(std::move(cd));
            }
        }
    }
    std::vector<bool> out(cands.size(), false);
    auto runTest = [&](const TestGap& tg) {
        const Trajectory& truth = trial.markers[orig(tg.marker)].traj;
        for (std::size_t c = 0; c < cands.size(); ++c) {
            if (out[c])
                continue;
            FillRequest tr { &work, tg.marker, tg.range, cands[c].params };
            auto res = cands[c].method->fill(tr);
            if (!res) {
                out[c] = true;
                continue;
            }
            std::vector<double> f(res->patch.x);
            f.insert(f.end(), res->patch.y.begin(), res->patch.y.end());
            f.insert(f.end(), res->patch.z.begin(), res->patch.z.end());
            cands[c].gapErrors.push_back(meanError(f, truth, static_cast<std::size_t>(tg.range.begin + wBegin)));
            cands[c].fills.push_back(std::move(f));
        }
    };
    auto punch = [&](const TestGap& tg, std::uint8_t v) {
        auto& valid = work.markers[tg.marker].traj.valid;
        for (std::int64_t f = tg.range.begin; f < tg.range.end; ++f)
            valid[static_cast<std::size_t>(f)] = v;
    };
    // Same-marker test gaps copy the real gap's co-missing pattern: a marker missing at gap frame
    // begin+i is blanked at test frame s+i too, so inter-marker methods are tested without the
    // donors they will lack in the real gap (the samples blanked are restored afterwards).
    std::vector<std::pair<std::size_t, std::size_t>> coBlanked; // (marker, frame) set missing for the tests
    for (std::size_t m = 0; m < work.markers.size(); ++m) {
        if (m == target || !isDonorCandidate(work.markers[m]))
            continue;
        auto& valid = work.markers[m].traj.valid;
        for (std::int64_t i = 0; i < len; ++i) {
            if (valid[static_cast<std::size_t>(gap.begin + i)])
                continue;
            for (std::size_t t = 0; t < sameMarkerTests; ++t) {
                const auto f = static_cast<std::size_t>(tests[t].range.begin + i);
                if (valid[f]) {
                    valid[f] = 0;
                    coBlanked.emplace_back(m, f);
                }
            }
        }
    }
    for (std::size_t i = 0; i < sameMarkerTests; ++i)
        punch(tests[i], 0);
    {
        // The window does not change while the same-marker tests are filled: methods may reuse
        // donor distances measured for an earlier test gap (identical inputs, identical result).
        DistanceMemo memo;
        for (std::size_t i = 0; i < sameMarkerTests; ++i)
            runTest(tests[i]);
    }
    for (std::size_t i = 0; i < sameMarkerTests; ++i)
        punch(tests[i], 1);
    for (const auto& [m, f] : coBlanked)
        work.markers[m].traj.valid[f] = 1;
    for (std::size_t i = sameMarkerTests; i < tests.size(); ++i) {
        punch(tests[i], 0);
        runTest(tests[i]);
        punch(tests[i], 1);
    }

    // Rank the candidates that filled every test gap.
    std::vector<std::size_t> ranked;
    for (std::size_t c = 0; c < cands.size(); ++c) {
        if (out[c] || tests.empty())
            continue;
        const bool interpolator = isInterpolator(*cands[c].method, len);
        if (interpolator && len > 10 && tests.size() < 3)
            continue;
        cands[c].mean = meanOf(cands[c].gapErrors);
        ranked.push_back(c);
    }
    std::stable_sort(
        ranked.begin(), ranked.end(), [&](std::size_t a, std::size_t b) { return cands[a].mean < cands[b].mean; });

    const std::string testsText = std::to_string(tests.size()) + " test gap" + (tests.size() == 1 ? "" : "s")
        + (tests.size() > sameMarkerTests ? " (" + std::to_string(tests.size() - sameMarkerTests) + " in neighbours)"
                                          : "");
    auto fillReal = [&](const Candidate& cd) {
        FillRequest real { &work, target, gap, cd.params };
        return cd.method->fill(real);
    };
    auto finish = [&](FillOutcome o, const std::string& chosen, std::vector<double> errors, const std::string& how) {
        o.patch.marker = req.marker;
        for (auto& d : o.donors)
            d = orig(d);
        o.patch.range = req.gap;
        for (auto& f : o.contextFrames)
            f += wBegin;
        o.chosenMethod = chosen;
        char buf[200];
        if (!errors.empty()) {
            FillEstimate e { meanOf(errors) * toMm, sdOf(errors) * toMm, static_cast<int>(errors.size()), {} };
            for (const auto& tg : tests)
                e.testGaps.push_back({ orig(tg.marker), { tg.range.begin + wBegin, tg.range.end + wBegin } });
            std::snprintf(buf, sizeof buf, "auto: %s, %.2f \u00b1 %.2f %s on %s", how.c_str(), e.meanMm, e.sdMm, unit,
                testsText.c_str());
            o.estimate = e;
        } else {
            std::snprintf(buf, sizeof buf,
                "auto: %s (nothing to test on: first method of the fallback order that fills)", how.c_str());
        }
        const std::string inner = o.note;
        o.note = buf;
        if (!inner.empty())
            o.note += " (" + inner + ")";
        return o;
    };

    // 5. Combinations, scored on the test fills already made (no further fills):
    //    - average: the best methods within 1.5x of the best error (at most 3), weights 1/error^2
    //      (Tits et al. 2018's model averaging, with weights from the measured errors);
    //    - stacking: the best 4 within 3x, weights from stackingWeights (least squares, >= 0, sum 1),
    //      each test gap scored with the weights fitted on the others;
    //    - blend: the best interpolator near the gap's edges handing over to the best inter-marker
    //      method (or the 1/error^2 average of the best 3 within 1.5x) inside it,
    //      w(t) = exp(-d(t)/tau), d = frames to the nearer edge, tau in L/8..L/2.
    //    The combination is used when it measures better than the best single method.
    struct Combo
    {
        std::vector<std::size_t> members; // into cands
        std::vector<double> weights; // average: per member
        double tau = 0.0; // blend: > 0 (members = interpolator, inter-marker)
        std::string how;
        std::vector<double> errors;
        std::vector<std::vector<double>> heldOut; // stacked: per test gap, weights fitted without it
    };
    auto weightAt = [&](const Combo& cb, std::size_t k, std::size_t i) {
        if (cb.tau <= 0.0)
            return cb.weights[k];
        const double d = static_cast<double>(std::min<std::size_t>(i + 1, static_cast<std::size_t>(len) - i));
        const double wi = std::exp(-d / cb.tau);
        return k == 0 ? wi : (1.0 - wi) * cb.weights[k];
    };
    auto scoreCombo = [&](Combo& cb) {
        for (std::size_t t = 0; t < tests.size(); ++t) {
            const auto n = static_cast<std::size_t>(len);
            std::vector<double> blend(3 * n, 0.0);
            for (std::size_t i = 0; i < n; ++i)
                for (std::size_t k = 0; k < cb.members.size(); ++k)
                    for (std::size_t d = 0; d < 3; ++d)
                        blend[d * n + i] += (cb.heldOut.empty() ? weightAt(cb, k, i) : cb.heldOut[t][k])
                            * cands[cb.members[k]].fills[t][d * n + i];
            cb.errors.push_back(meanError(blend, trial.markers[orig(tests[t].marker)].traj,
                static_cast<std::size_t>(tests[t].range.begin + wBegin)));
        }
    };
    std::vector<Combo> combos;
    // Weights 1/error^2 over `members` (normalised), and the "a 60% + b 40%" text.
    auto averageWeights = [&](const std::vector<std::size_t>& members, std::vector<double>& weights) {
        double wsum = 0.0;
        for (const std::size_t c : members) {
            const double e = std::max(cands[c].mean, 1e-9);
            weights.push_back(1.0 / (e * e));
            wsum += weights.back();
        }
        std::string how;
        for (std::size_t k = 0; k < members.size(); ++k) {
            weights[k] /= wsum;
            char b[64];
            std::snprintf(
                b, sizeof b, "%s%s %.0f%%", k ? " + " : "", cands[members[k]].label.c_str(), 100.0 * weights[k]);
            how += b;
        }
        return how;
    };
    if (average && !ranked.empty()) {
        Combo avg;
        for (const std::size_t c : ranked)
            if (avg.members.size() < 3 && cands[c].mean <= 1.5 * cands[ranked.front()].mean)
                avg.members.push_back(c);
        if (avg.members.size() >= 2) {
            avg.how = "average of " + averageWeights(avg.members, avg.weights);
            combos.push_back(std::move(avg));
        }
        // Stacking: the weights (summing to 1, none negative) that minimise the squared error of the
        // combined test fills, from the Gram matrix of the members' errors. Scored by leaving each
        // test gap out of the fit in turn, so it competes with the single methods on equal terms.
        std::vector<std::size_t> stack;
        for (const std::size_t c : ranked)
            if (stack.size() < 4 && cands[c].mean <= 3.0 * cands[ranked.front()].mean)
                stack.push_back(c);
        if (stack.size() >= 2 && tests.size() >= 3) {
            const auto m = static_cast<Eigen::Index>(stack.size());
            std::vector<Eigen::MatrixXd> gram(tests.size(), Eigen::MatrixXd::Zero(m, m));
            const auto n = static_cast<std::size_t>(len);
            for (std::size_t t = 0; t < tests.size(); ++t) {
                const Trajectory& truth = trial.markers[orig(tests[t].marker)].traj;
                const auto first = static_cast<std::size_t>(tests[t].range.begin + wBegin);
                Eigen::MatrixXd r(static_cast<Eigen::Index>(3 * n), m);
                for (Eigen::Index k = 0; k < m; ++k) {
                    const auto& f = cands[stack[static_cast<std::size_t>(k)]].fills[t];
                    for (std::size_t i = 0; i < n; ++i) {
                        r(static_cast<Eigen::Index>(i), k) = f[i] - truth.x[first + i];
                        r(static_cast<Eigen::Index>(n + i), k) = f[n + i] - truth.y[first + i];
                        r(static_cast<Eigen::Index>(2 * n + i), k) = f[2 * n + i] - truth.z[first + i];
                    }
                }
                gram[t].noalias() = r.transpose() * r;
            }
            auto solve = [&](const Eigen::MatrixXd& g) {
                std::vector<double> flat(static_cast<std::size_t>(m * m));
                for (Eigen::Index j = 0; j < m; ++j)
                    for (Eigen::Index k = 0; k < m; ++k)
                        flat[static_cast<std::size_t>(j * m + k)] = g(j, k);
                return stackingWeights(flat, stack.size());
            };
            Eigen::MatrixXd all = Eigen::MatrixXd::Zero(m, m);
            for (const auto& g : gram)
                all += g;
            Combo st;
            st.members = stack;
            st.weights = solve(all);
            for (std::size_t t = 0; t < tests.size(); ++t)
                st.heldOut.push_back(solve(all - gram[t]));
            std::string how;
            for (std::size_t k = 0; k < stack.size(); ++k) {
                if (st.weights[k] <= 0.0)
                    continue;
                char b[64];
                std::snprintf(b, sizeof b, "%s%s %.0f%%", how.empty() ? "" : " + ", cands[stack[k]].label.c_str(),
                    100.0 * st.weights[k]);
                how += b;
            }
            st.how = "least-squares blend of " + how;
            combos.push_back(std::move(st));
        }
        // The inter-marker methods alone, averaged the same way: what the edge blends hand over to.
        std::vector<std::size_t> inters;
        for (const std::size_t c : ranked)
            if (!isInterpolator(*cands[c].method, len) && inters.size() < 3
                && (inters.empty() || cands[c].mean <= 1.5 * cands[inters.front()].mean))
                inters.push_back(c);
        const auto interp = std::find_if(
            ranked.begin(), ranked.end(), [&](std::size_t c) { return isInterpolator(*cands[c].method, len); });
        if (interp != ranked.end() && !inters.empty() && len >= 4) {
            std::vector<double> interWeights;
            const std::string interHow = averageWeights(inters, interWeights);
            for (const bool averaged : { false, true }) {
                if (averaged && inters.size() < 2)
                    continue;
                for (const double frac : { 0.125, 0.25, 0.5 }) {
                    Combo bl;
                    bl.members = { *interp };
                    bl.weights = { 0.0 };
                    if (averaged) {
                        bl.members.insert(bl.members.end(), inters.begin(), inters.end());
                        bl.weights.insert(bl.weights.end(), interWeights.begin(), interWeights.end());
                    } else {
                        bl.members.push_back(inters.front());
                        bl.weights.push_back(1.0);
                    }
                    bl.tau = std::max(1.0, frac * static_cast<double>(len));
                    char b[160];
                    std::snprintf(b, sizeof b, "%s at the edges into %s (%.0f frames)", cands[*interp].label.c_str(),
                        averaged ? ("the average of " + interHow).c_str() : cands[inters.front()].label.c_str(),
                        bl.tau);
                    bl.how = b;
                    combos.push_back(std::move(bl));
                }
            }
        }
    }
    const Combo* bestCombo = nullptr;
    double bestComboErr = ranked.empty() ? 0.0 : cands[ranked.front()].mean;
    for (auto& cb : combos) {
        scoreCombo(cb);
        if (meanOf(cb.errors) < bestComboErr) {
            bestComboErr = meanOf(cb.errors);
            bestCombo = &cb;
        }
    }
    Combo pruned; // a stacked blend without its zero-weight members (they need no real fill)
    if (bestCombo && !bestCombo->heldOut.empty()) {
        for (std::size_t k = 0; k < bestCombo->members.size(); ++k)
            if (bestCombo->weights[k] > 0.0) {
                pruned.members.push_back(bestCombo->members[k]);
                pruned.weights.push_back(bestCombo->weights[k]);
            }
        pruned.how = bestCombo->how;
        pruned.errors = bestCombo->errors;
        bestCombo = &pruned;
    }
    if (bestCombo) {
        std::vector<FillOutcome> parts;
        for (const std::size_t c : bestCombo->members) {
            auto r = fillReal(cands[c]);
            if (!r)
                break;
            parts.push_back(std::move(r).value());
        }
        if (parts.size() == bestCombo->members.size()) {
            const std::size_t n = parts.front().patch.x.size();
            std::vector<double> ax(n, 0.0), ay(n, 0.0), az(n, 0.0);
            for (std::size_t k = 0; k < parts.size(); ++k)
                for (std::size_t i = 0; i < n; ++i) {
                    const double w = weightAt(*bestCombo, k, i);
                    ax[i] += w * parts[k].patch.x[i];
                    ay[i] += w * parts[k].patch.y[i];
                    az[i] += w * parts[k].patch.z[i];
                }
            // The inter-marker member names the result (its donors and context frames).
            const std::size_t lead = bestCombo->tau > 0.0 ? 1 : 0;
            FillOutcome o = std::move(parts[lead]);
            o.patch.x = std::move(ax);
            o.patch.y = std::move(ay);
            o.patch.z = std::move(az);
            for (std::size_t k = 0; k < parts.size(); ++k)
                if (k != lead)
                    for (const std::size_t d : parts[k].donors)
                        if (std::find(o.donors.begin(), o.donors.end(), d) == o.donors.end())
                            o.donors.push_back(d);
            o.note.clear();
            return finish(
                std::move(o), cands[bestCombo->members[lead]].method->id(), bestCombo->errors, bestCombo->how);
        }
    }
    for (const std::size_t c : ranked) {
        auto r = fillReal(cands[c]);
        if (r)
            return finish(std::move(r).value(), cands[c].method->id(), cands[c].gapErrors, cands[c].label);
    }

    // 6. Nothing measured: the fallback order.
    std::string reasons;
    for (const char* id : kFallback) {
        const FillMethod* m = reg.find(id);
        if (!m)
            continue;
        auto r = fillReal(Candidate { m, candidateParams(*m), id, {}, {}, 0.0 });
        if (r)
            return finish(std::move(r).value(), id, {}, id);
        if (reasons.size() < 300)
            reasons += std::string(reasons.empty() ? "" : "; ") + id + ": " + r.error().message;
    }
    return makeError(ErrorCode::Refused,
        "no method can fill " + framesText(trial, req.gap.begin, req.gap.end) + " (" + reasons + ")");
}

} // namespace

std::unique_ptr<FillMethod> makeAutoFill()
{
    return std::make_unique<AutoFill>();
}

} // namespace trajfill
