// SPDX-License-Identifier: GPL-3.0-or-later
#include "fill/fill_util.h"

#include <trajfill/eval/evaluation.h>
#include <trajfill/fill/donors.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

namespace trajfill {

std::string EvalMethod::displayLabel() const
{
    if (!label.empty())
        return label;
    if (params.all().empty())
        return id;
    std::string s = id + "(";
    bool first = true;
    for (const auto& [k, v] : params.all()) {
        s += (first ? "" : ",") + k + "=" + v;
        first = false;
    }
    return s + ")";
}

const EvalStats* EvalReport::find(std::size_t marker, std::size_t methodIndex, std::int64_t gapFrames) const
{
    for (const auto& s : stats)
        if (s.marker == marker && s.methodIndex == methodIndex && s.gapFrames == gapFrames)
            return &s;
    return nullptr;
}

std::uint64_t uniformBelow(std::mt19937_64& rng, std::uint64_t n)
{
    // Accept only draws from a range whose size is a multiple of n, so r % n is exactly uniform.
    const std::uint64_t threshold = (0 - n) % n; // 2^64 mod n
    for (;;) {
        const std::uint64_t r = rng();
        if (r >= threshold)
            return r % n;
    }
}

double quantile(std::vector<double> values, double q)
{
    if (values.empty())
        return 0.0;
    std::sort(values.begin(), values.end());
    const double h = (static_cast<double>(values.size()) - 1.0) * std::clamp(q, 0.0, 1.0);
    const auto lo = static_cast<std::size_t>(std::floor(h));
    const std::size_t hi = std::min(lo + 1, values.size() - 1);
    return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

namespace {

/// splitmix64 finaliser: mixes the seed, label and length into one RNG seed.
std::uint64_t mix(std::uint64_t z)
{
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

std::uint64_t fnv1a(const std::string& s)
{
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (unsigned char c : s) {
        h ^= c;
        h *= 0x100000001b3ULL;
    }
    return h;
}

} // namespace

std::vector<FrameRange> choosePunchedGaps(const Trial& trial, std::size_t marker, std::int64_t length, int count,
    int context, std::uint64_t seed, const std::vector<std::size_t>& alsoValid)
{
    std::vector<FrameRange> out;
    if (marker >= trial.markers.size() || length < 1 || count < 1 || context < 0)
        return out;
    const Trajectory& t = trial.markers[marker].traj;
    const auto frames = static_cast<std::int64_t>(t.frameCount());
    const std::int64_t need = length + 2 * static_cast<std::int64_t>(context);
    // run[f] = valid frames from f onward without a break.
    std::vector<std::int64_t> run(static_cast<std::size_t>(frames) + 1, 0);
    for (std::int64_t f = frames - 1; f >= 0; --f)
        run[static_cast<std::size_t>(f)] = t.isValid(f) ? run[static_cast<std::size_t>(f) + 1] + 1 : 0;
    // together[f] = frames from f onward where every co-blanked marker is valid.
    std::vector<std::int64_t> together;
    if (!alsoValid.empty()) {
        together.assign(static_cast<std::size_t>(frames) + 1, 0);
        for (std::int64_t f = frames - 1; f >= 0; --f) {
            bool all = true;
            for (const std::size_t j : alsoValid)
                all = all && j < trial.markers.size() && trial.markers[j].traj.isValid(f);
            together[static_cast<std::size_t>(f)] = all ? together[static_cast<std::size_t>(f) + 1] + 1 : 0;
        }
    }
    std::vector<std::int64_t> starts;
    for (std::int64_t s = context; s + length + context <= frames; ++s)
        if (run[static_cast<std::size_t>(s - context)] >= need
            && (together.empty() || together[static_cast<std::size_t>(s)] >= length))
            starts.push_back(s);
    if (starts.empty())
        return out;
    std::mt19937_64 rng(mix(mix(seed) ^ fnv1a(trial.markers[marker].label) ^ mix(static_cast<std::uint64_t>(length))));
    for (int i = 0; i < count; ++i) {
        const std::int64_t s = starts[static_cast<std::size_t>(uniformBelow(rng, starts.size()))];
        out.push_back({ s, s + length });
    }
    return out;
}

std::vector<std::size_t> nearestMarkers(
    const Trial& trial, std::size_t marker, int count, std::vector<double>* distances)
{
    if (distances)
        distances->clear();
    std::vector<std::size_t> out;
    if (marker >= trial.markers.size() || count < 1)
        return out;
    const Trajectory& t = trial.markers[marker].traj;
    const auto frames = static_cast<std::int64_t>(t.frameCount());
    // At most ~2000 sampled frames, so this stays cheap on long trials; the same frames every run.
    constexpr std::int64_t kSamples = 2000;
    const std::int64_t stride = std::max<std::int64_t>(1, (frames + kSamples - 1) / kSamples);
    std::vector<std::pair<double, std::size_t>> candidates;
    for (const std::size_t c : physicalMarkers(trial)) {
        if (c == marker)
            continue;
        const Trajectory& o = trial.markers[c].traj;
        const auto n = std::min(frames, static_cast<std::int64_t>(o.frameCount()));
        double sum = 0.0;
        std::int64_t used = 0;
        for (std::int64_t f = 0; f < n; f += stride) {
            if (!t.isValid(f) || !o.isValid(f))
                continue;
            const auto i = static_cast<std::size_t>(f);
            const double d = std::hypot(t.x[i] - o.x[i], t.y[i] - o.y[i], t.z[i] - o.z[i]);
            if (!std::isfinite(d))
                continue;
            sum += d;
            ++used;
        }
        if (used > 0)
            candidates.push_back({ sum / static_cast<double>(used), c });
    }
    std::sort(candidates.begin(), candidates.end());
    for (std::size_t i = 0; i < candidates.size() && out.size() < static_cast<std::size_t>(count); ++i) {
        out.push_back(candidates[i].second);
        if (distances)
            distances->push_back(candidates[i].first);
    }
    return out;
}

Result<EvalReport> evaluateFillMethods(const Trial& trial, const EvalConfig& config, const EvalProgress& progress)
{
    const FillRegistry& reg = config.registry ? *config.registry : builtinFillMethods();
    if (config.methods.empty())
        return makeError(ErrorCode::InvalidArgument, "no methods to evaluate");
    if (config.gapLengths.empty())
        return makeError(ErrorCode::InvalidArgument, "no gap lengths to evaluate");
    if (config.gapsPerLength < 1 || config.gapsPerLength > 100000)
        return makeError(ErrorCode::InvalidArgument, "gaps per length must be between 1 and 100000");
    if (config.simultaneous < 1 || config.simultaneous > 1000)
        return makeError(ErrorCode::InvalidArgument, "simultaneous markers must be between 1 and 1000");
    std::vector<const FillMethod*> methods;
    for (const auto& m : config.methods) {
        const FillMethod* fm = reg.find(m.id);
        if (!fm)
            return makeError(ErrorCode::InvalidArgument, "unknown fill method '" + m.id + "'");
        methods.push_back(fm);
    }
    const auto frames = static_cast<std::int64_t>(trial.frameCount());
    for (const auto l : config.gapLengths)
        if (l < 1 || l > std::max<std::int64_t>(1, frames))
            return makeError(ErrorCode::InvalidArgument,
                "gap length " + std::to_string(l) + " is not between 1 and the trial's " + std::to_string(frames)
                    + " frames");

    EvalReport report;
    report.config = config;
    report.frameRate = trial.frameRate;
    std::vector<std::size_t> markers = config.markers;
    if (markers.empty())
        for (std::size_t m = 0; m < trial.markers.size(); ++m)
            markers.push_back(m);
    for (const auto m : markers)
        if (m >= trial.markers.size())
            return makeError(ErrorCode::InvalidArgument, "marker index " + std::to_string(m) + " is out of range");
    report.config.markers = markers;

    Trial work = fillutil::workingCopy(trial);

    const double total =
        static_cast<double>(markers.size() * config.gapLengths.size()) * static_cast<double>(config.gapsPerLength);
    double done = 0.0;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    // Errors are reported in mm whatever the trial's point units.
    double toMm = 1.0;
    if (trial.units == "m")
        toMm = 1000.0;
    else if (trial.units == "cm")
        toMm = 10.0;
    else if (trial.units != "mm")
        report.warnings.push_back("point units '" + trial.units + "' are not m, cm or mm; errors are in those units");

    for (const std::size_t m : markers) {
        const Trajectory& truth = trial.markers[m].traj;
        Trajectory& wt = work.markers[m].traj;
        // Markers blanked with the target: chosen once per target, the same for every length and method.
        std::vector<std::size_t> co;
        std::vector<std::string> coLabels;
        if (config.simultaneous > 1) {
            CoBlanked cb;
            cb.marker = m;
            cb.markerLabel = trial.markers[m].label;
            std::vector<double> dist;
            co = nearestMarkers(trial, m, config.simultaneous - 1, &dist);
            cb.markers = co;
            for (std::size_t i = 0; i < co.size(); ++i) {
                coLabels.push_back(trial.markers[co[i]].label);
                cb.meanDistanceMm.push_back(toMm * dist[i]);
            }
            cb.labels = coLabels;
            // (A marker never seen gets no gaps, which its own warning says.)
            if (co.size() + 1 < static_cast<std::size_t>(config.simultaneous) && truth.validCount() > 0)
                report.warnings.push_back(trial.markers[m].label + ": only " + std::to_string(co.size())
                    + " other physical markers to blank with it (asked for " + std::to_string(config.simultaneous - 1)
                    + ")");
            report.coBlanked.push_back(std::move(cb));
        }
        for (const std::int64_t len : config.gapLengths) {
            int ctx = config.contextFrames;
            if (ctx < 0) {
                ctx = static_cast<int>(std::max<std::int64_t>(len / 2 + 5, 3));
                for (std::size_t k = 0; k < methods.size(); ++k) {
                    const auto req = methods[k]->requirements(config.methods[k].params, len);
                    ctx = std::max({ ctx, req.framesBefore, req.framesAfter });
                }
            }
            const auto ranges = choosePunchedGaps(trial, m, len, config.gapsPerLength, ctx, config.seed, co);
            if (ranges.empty())
                report.warnings.push_back(trial.markers[m].label + ": no complete stretch of "
                    + std::to_string(len + 2 * ctx) + " frames for " + std::to_string(len) + "-frame gaps"
                    + (co.empty() ? "" : " where the markers blanked with it are valid"));
            std::vector<std::vector<double>> errors(methods.size());
            std::vector<double> jumpSum(methods.size(), 0.0);
            std::vector<int> failures(methods.size(), 0), filled(methods.size(), 0);
            std::vector<std::string> firstRefusal(methods.size());
            // Starts are drawn with replacement, so a start can repeat; its fills are the same
            // (same trial, same gap, deterministic methods) and are computed once.
            std::map<std::int64_t, std::vector<Result<FillOutcome>>> earlier;
            for (const FrameRange& r : ranges) {
                const auto seen = earlier.find(r.begin);
                std::vector<Result<FillOutcome>>* results = nullptr;
                if (seen == earlier.end())
                    results = &earlier.emplace(r.begin, std::vector<Result<FillOutcome>> {}).first->second;
                PunchedGapResult pg;
                pg.marker = m;
                pg.range = r;
                const auto n = static_cast<std::size_t>(len);
                const auto b = static_cast<std::size_t>(r.begin);
                if (config.keepGapDetails) {
                    pg.truthX.assign(truth.x.begin() + static_cast<std::ptrdiff_t>(b),
                        truth.x.begin() + static_cast<std::ptrdiff_t>(b + n));
                    pg.truthY.assign(truth.y.begin() + static_cast<std::ptrdiff_t>(b),
                        truth.y.begin() + static_cast<std::ptrdiff_t>(b + n));
                    pg.truthZ.assign(truth.z.begin() + static_cast<std::ptrdiff_t>(b),
                        truth.z.begin() + static_cast<std::ptrdiff_t>(b + n));
                }
                // Punch: missing, and coordinates poisoned so a method reading them shows up as non-finite.
                for (std::size_t i = b; i < b + n; ++i) {
                    wt.valid[i] = 0;
                    wt.x[i] = wt.y[i] = wt.z[i] = nan;
                }
                // The co-blanked markers go missing over the same frames (in place, restored below).
                for (const std::size_t j : co) {
                    Trajectory& cj = work.markers[j].traj;
                    for (std::size_t i = b; i < b + n; ++i) {
                        cj.valid[i] = 0;
                        cj.x[i] = cj.y[i] = cj.z[i] = nan;
                    }
                }
                for (std::size_t k = 0; k < methods.size(); ++k) {
                    MethodGapResult mr;
                    FillRequest req { &work, m, r, config.methods[k].params };
                    if (results)
                        results->push_back(methods[k]->fill(req));
                    const Result<FillOutcome>& res = results ? results->back() : seen->second[k];
                    bool good = res.ok() && res->patch.range == r && res->patch.x.size() == n;
                    if (good) {
                        const auto& p = res->patch;
                        std::vector<double> e(n);
                        double sum = 0.0, sum2 = 0.0, mx = 0.0;
                        for (std::size_t i = 0; i < n; ++i) {
                            e[i] = toMm
                                * std::hypot(p.x[i] - truth.x[b + i], p.y[i] - truth.y[b + i], p.z[i] - truth.z[b + i]);
                            if (!std::isfinite(e[i]))
                                good = false;
                            sum += e[i];
                            sum2 += e[i] * e[i];
                            mx = std::max(mx, e[i]);
                        }
                        if (good) {
                            mr.filled = true;
                            mr.chosenMethod = res->chosenMethod;
                            mr.meanMm = sum / static_cast<double>(n);
                            mr.rmseMm = std::sqrt(sum2 / static_cast<double>(n));
                            mr.maxMm = mx;
                            mr.edgeJumpMm = 0.5 * (e.front() + e.back());
                            if (config.keepGapDetails) {
                                mr.x = p.x;
                                mr.y = p.y;
                                mr.z = p.z;
                            }
                            errors[k].insert(errors[k].end(), e.begin(), e.end());
                            jumpSum[k] += mr.edgeJumpMm;
                            ++filled[k];
                        } else {
                            mr.refusal = "the fill has non-finite samples";
                        }
                    } else {
                        mr.refusal = res.ok() ? "the fill does not cover the gap" : res.error().message;
                    }
                    if (!mr.filled) {
                        ++failures[k];
                        if (firstRefusal[k].empty())
                            firstRefusal[k] = mr.refusal;
                    }
                    pg.methods.push_back(std::move(mr));
                }
                for (std::size_t i = b; i < b + n; ++i) {
                    wt.valid[i] = truth.valid[i];
                    wt.x[i] = truth.x[i];
                    wt.y[i] = truth.y[i];
                    wt.z[i] = truth.z[i];
                }
                for (const std::size_t j : co) {
                    const Trajectory& tj = trial.markers[j].traj;
                    Trajectory& cj = work.markers[j].traj;
                    for (std::size_t i = b; i < b + n; ++i) {
                        cj.valid[i] = tj.valid[i];
                        cj.x[i] = tj.x[i];
                        cj.y[i] = tj.y[i];
                        cj.z[i] = tj.z[i];
                    }
                }
                report.gaps.push_back(std::move(pg));
                done += 1.0;
                if (progress && !progress(done / total))
                    return makeError(ErrorCode::Cancelled, "the evaluation was cancelled");
            }
            if (ranges.empty()) {
                done += config.gapsPerLength;
                if (progress && !progress(done / total))
                    return makeError(ErrorCode::Cancelled, "the evaluation was cancelled");
            }
            for (std::size_t k = 0; k < methods.size(); ++k) {
                EvalStats s;
                s.marker = m;
                s.markerLabel = trial.markers[m].label;
                s.methodIndex = k;
                s.method = config.methods[k].displayLabel();
                s.gapFrames = len;
                s.gapMs = trial.frameRate > 0 ? 1000.0 * static_cast<double>(len) / trial.frameRate : 0.0;
                s.contextFrames = ctx;
                s.gaps = static_cast<int>(ranges.size());
                s.failures = failures[k];
                s.firstRefusal = firstRefusal[k];
                s.simultaneous = 1 + static_cast<int>(co.size());
                s.coBlanked = coLabels;
                const auto& e = errors[k];
                if (!e.empty()) {
                    double sum = 0.0, sum2 = 0.0;
                    for (const double v : e) {
                        sum += v;
                        sum2 += v * v;
                    }
                    s.meanMm = sum / static_cast<double>(e.size());
                    s.rmseMm = std::sqrt(sum2 / static_cast<double>(e.size()));
                    s.medianMm = quantile(e, 0.5);
                    s.p95Mm = quantile(e, 0.95);
                    s.maxMm = *std::max_element(e.begin(), e.end());
                    s.edgeJumpMm = jumpSum[k] / filled[k];
                } else {
                    s.meanMm = s.rmseMm = s.medianMm = s.p95Mm = s.maxMm = s.edgeJumpMm = nan;
                }
                report.stats.push_back(std::move(s));
            }
        }
    }
    return report;
}

} // namespace trajfill
