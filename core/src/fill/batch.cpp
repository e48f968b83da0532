// SPDX-License-Identifier: GPL-3.0-or-later
#include "fill/fill_util.h"

#include <trajfill/fill/batch.h>
#include <trajfill/fill/donors.h>
#include <trajfill/fill/suspect.h>
#include <trajfill/gaps/gaps.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <thread>

namespace trajfill {

std::string describeFrames(const Trial& trial, FrameRange range, bool withMs)
{
    std::string s = fillutil::framesText(trial, range.begin, range.end);
    if (withMs && trial.frameRate > 0) {
        char buf[48];
        std::snprintf(buf, sizeof buf, " (%.0f ms)", 1000.0 * static_cast<double>(range.size()) / trial.frameRate);
        s += buf;
    }
    return s;
}

std::string toString(GapFillStatus status)
{
    switch (status) {
    case GapFillStatus::Filled: return "filled";
    case GapFillStatus::Held: return "held";
    case GapFillStatus::Refused: return "refused";
    case GapFillStatus::TooLong: return "too long";
    case GapFillStatus::AtEdge: return "at trial edge";
    case GapFillStatus::NeverSeen: return "never seen";
    case GapFillStatus::Suspect: return "suspect";
    }
    return "unknown";
}

namespace {

std::string framesWithMs(const Trial& trial, std::int64_t frames)
{
    std::string s = std::to_string(frames) + " frame" + (frames == 1 ? "" : "s");
    if (trial.frameRate > 0) {
        char buf[48];
        std::snprintf(buf, sizeof buf, " (%.0f ms)", 1000.0 * static_cast<double>(frames) / trial.frameRate);
        s += buf;
    }
    return s;
}

FillRecord recordFor(const Trial& trial, std::size_t marker, FrameRange range, const std::string& method,
    const ParamValues& params, const std::string& note)
{
    FillRecord r;
    r.marker = trial.markers[marker].label;
    r.range = range;
    r.method = method;
    r.params = params.all();
    r.note = note;
    return r;
}

} // namespace

MethodRule ruleForGap(const BatchFillOptions& options, std::int64_t gapFrames)
{
    for (const MethodRule& r : options.rules)
        if (r.matches(gapFrames))
            return r;
    MethodRule r;
    r.method = options.method;
    r.params = options.params;
    return r;
}

Result<BatchFillResult> planBatchFill(const Trial& trial, const BatchFillOptions& options)
{
    const FillRegistry& reg = options.registry ? *options.registry : builtinFillMethods();
    if (!reg.find(options.method))
        return makeError(ErrorCode::InvalidArgument, "unknown fill method '" + options.method + "'");
    for (const MethodRule& r : options.rules)
        if (!reg.find(r.method))
            return makeError(ErrorCode::InvalidArgument, "unknown fill method '" + r.method + "'");
    if (options.maxGapFrames < 0)
        return makeError(ErrorCode::InvalidArgument, "the maximum gap length cannot be negative");
    std::vector<std::size_t> markers = options.markers;
    if (markers.empty())
        for (std::size_t m = 0; m < trial.markers.size(); ++m)
            markers.push_back(m);
    for (const std::size_t m : markers)
        if (m >= trial.markers.size())
            return makeError(ErrorCode::InvalidArgument, "marker index " + std::to_string(m) + " is out of range");

    std::vector<Gap> gaps;
    for (const std::size_t m : markers) {
        auto g = findGaps(trial.markers[m].traj, m);
        gaps.insert(gaps.end(), g.begin(), g.end());
    }

    SuspectOptions suspectOptions;
    if (options.checkSuspect)
        suspectOptions.partners = physicalMarkers(trial);

    // The fills (and suspect checks) are independent of one another: compute them on every core
    // first, then assemble the result in gap order, so it does not depend on the thread count.
    auto needsFill = [&](const Gap& g) {
        return !(g.atStart && g.atEnd) && !(options.maxGapFrames > 0 && g.length() > options.maxGapFrames)
            && g.interior();
    };
    struct Pending
    {
        std::optional<SuspectGap> suspect;
        std::optional<Result<FillOutcome>> result;
    };
    std::vector<Pending> pending(gaps.size());
    std::vector<std::size_t> todo;
    for (std::size_t gi = 0; gi < gaps.size(); ++gi)
        if (needsFill(gaps[gi]))
            todo.push_back(gi);
    {
        std::atomic<std::size_t> next { 0 }, done { 0 };
        std::atomic<bool> cancel { false };
        auto one = [&](std::size_t gi) {
            const Gap& g = gaps[gi];
            Pending& p = pending[gi];
            if (options.checkSuspect)
                p.suspect = checkGapEdges(trial, g.marker, g.range, suspectOptions);
            if (!p.suspect || options.fillSuspect) {
                const MethodRule rule = ruleForGap(options, g.length());
                p.result = reg.find(rule.method)->fill({ &trial, g.marker, g.range, rule.params });
            }
        };
        auto worker = [&] {
            for (std::size_t i; !cancel && (i = next++) < todo.size();) {
                one(todo[i]);
                ++done;
            }
        };
        unsigned threads =
            options.threads > 0 ? static_cast<unsigned>(options.threads) : std::thread::hardware_concurrency();
        threads =
            std::max(1u, std::min<unsigned>(threads, static_cast<unsigned>(std::max<std::size_t>(1, todo.size()))));
        if (options.progress && !options.progress(0.0))
            return makeError(ErrorCode::Cancelled, "filling was cancelled");
        std::vector<std::thread> pool;
        for (unsigned k = 1; k < threads; ++k)
            pool.emplace_back(worker);
        for (std::size_t i; !cancel && (i = next++) < todo.size();) {
            one(todo[i]);
            ++done;
            if (options.progress && !options.progress(static_cast<double>(done) / static_cast<double>(todo.size() + 1)))
                cancel = true;
        }
        for (auto& t : pool)
            t.join();
        if (cancel)
            return makeError(ErrorCode::Cancelled, "filling was cancelled");
    }

    BatchFillResult out;
    for (std::size_t gi = 0; gi < gaps.size(); ++gi) {
        const Gap& g = gaps[gi];
        const Trajectory& t = trial.markers[g.marker].traj;
        GapFillResult r;
        r.marker = g.marker;
        r.markerLabel = trial.markers[g.marker].label;
        r.range = g.range;
        if (g.atStart && g.atEnd) {
            r.status = GapFillStatus::NeverSeen;
            r.message = "the marker is never seen";
            ++out.neverSeen;
        } else if (options.maxGapFrames > 0 && g.length() > options.maxGapFrames) {
            r.status = GapFillStatus::TooLong;
            r.message = "gap of " + framesWithMs(trial, g.length()) + " is longer than the maximum "
                + framesWithMs(trial, options.maxGapFrames);
            ++out.tooLong;
        } else if (!g.interior() && !options.holdEnds) {
            r.status = GapFillStatus::AtEdge;
            r.message = std::string("the gap ") + (g.atStart ? "starts" : "ends")
                + " the trial; left missing (hold the nearest value with the hold option)";
            ++out.atEdge;
        } else if (!g.interior()) {
            const std::int64_t src = g.atStart ? g.range.end : g.range.begin - 1;
            const auto n = static_cast<std::size_t>(g.length());
            const auto si = static_cast<std::size_t>(src);
            TrajectoryPatch p = TrajectoryPatch::filled(g.marker, g.range, std::vector<double>(n, t.x[si]),
                std::vector<double>(n, t.y[si]), std::vector<double>(n, t.z[si]));
            r.status = GapFillStatus::Held;
            r.method = "hold";
            r.message = "held at the value of " + describeFrames(trial, { src, src + 1 });
            p.records.push_back(recordFor(trial, g.marker, g.range, "hold", {}, r.message));
            r.patchIndex = static_cast<int>(out.patches.size());
            out.patches.push_back(std::move(p));
            ++out.held;
        } else {
            const std::optional<SuspectGap>& sus = pending[gi].suspect;
            const MethodRule rule = ruleForGap(options, g.length());
            r.suspect = sus;
            if (sus && !options.fillSuspect) {
                r.status = GapFillStatus::Suspect;
                r.method = rule.method;
                r.message = sus->reason;
                ++out.suspect;
                out.gaps.push_back(std::move(r));
                continue;
            }
            auto& res = *pending[gi].result;
            if (!res) {
                r.status = GapFillStatus::Refused;
                r.method = rule.method;
                r.message = res.error().message;
                ++out.refused;
            } else {
                FillOutcome& o = res.value();
                r.status = GapFillStatus::Filled;
                r.method = o.chosenMethod.empty() ? rule.method : o.chosenMethod;
                r.message = o.note;
                r.estimate = o.estimate;
                if (sus) {
                    r.message = "suspect: " + sus->reason + (o.note.empty() ? "" : "; " + o.note);
                    ++out.suspectFilled;
                }
                ParamValues recorded = rule.params;
                if (r.method != rule.method)
                    recorded.set("chosen-by", rule.method);
                FillRecord rec = recordFor(trial, g.marker, g.range, r.method, recorded, sus ? r.message : o.note);
                if (o.estimate) {
                    rec.estimatedErrorMm = o.estimate->meanMm;
                    rec.estimatedErrorSdMm = o.estimate->sdMm;
                    rec.estimateTests = o.estimate->tests;
                }
                o.patch.records.push_back(std::move(rec));
                r.patchIndex = static_cast<int>(out.patches.size());
                out.patches.push_back(std::move(o.patch));
                ++out.filled;
            }
        }
        out.gaps.push_back(std::move(r));
    }
    if (options.progress)
        options.progress(1.0);
    return out;
}

void applyPatches(Trial& trial, std::vector<TrajectoryPatch>& patches)
{
    for (auto& p : patches)
        p.swapWith(trial);
}

} // namespace trajfill
