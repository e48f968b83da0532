// SPDX-License-Identifier: GPL-3.0-or-later
#include "fill/fill_util.h"

#include <trajfill/fill/work_count.h>
#include <trajfill/model/roles.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace trajfill {
namespace {
thread_local std::uint64_t t_framesVisited = 0;
}
std::uint64_t fillFramesVisited()
{
    return t_framesVisited;
}
void resetFillFramesVisited()
{
    t_framesVisited = 0;
}
} // namespace trajfill

namespace trajfill::fillutil {

void countFrames(std::int64_t n)
{
    if (n > 0)
        t_framesVisited += static_cast<std::uint64_t>(n);
}

Status checkRequest(const FillRequest& req)
{
    if (!req.trial)
        return makeError(ErrorCode::InvalidArgument, "no trial given");
    if (req.marker >= req.trial->markers.size())
        return makeError(ErrorCode::InvalidArgument, "marker index " + std::to_string(req.marker) + " is out of range");
    const auto n = static_cast<std::int64_t>(req.trial->markers[req.marker].traj.frameCount());
    if (req.gap.empty() || req.gap.begin < 0 || req.gap.end > n)
        return makeError(ErrorCode::InvalidArgument,
            "the frames to fill are not inside the trial (" + std::to_string(n) + " frames)");
    return Ok {};
}

std::vector<std::int64_t> validBefore(
    const Trajectory& t, std::int64_t edge, int count, int stride, std::int64_t maxReach)
{
    std::vector<std::int64_t> out;
    std::int64_t limit = edge; // next node must be < limit
    for (int k = 0; k < count; ++k) {
        std::int64_t f = std::min(edge - 1 - static_cast<std::int64_t>(k) * stride, limit - 1);
        while (f >= 0 && !t.isValid(f))
            --f;
        if (f < 0 || (maxReach > 0 && edge - f > maxReach))
            break;
        out.push_back(f);
        limit = f;
    }
    return out;
}

std::vector<std::int64_t> validAfter(
    const Trajectory& t, std::int64_t edge, int count, int stride, std::int64_t maxReach)
{
    std::vector<std::int64_t> out;
    const auto n = static_cast<std::int64_t>(t.frameCount());
    std::int64_t limit = edge - 1; // next node must be > limit
    for (int k = 0; k < count; ++k) {
        std::int64_t f = std::max(edge + static_cast<std::int64_t>(k) * stride, limit + 1);
        while (f < n && !t.isValid(f))
            ++f;
        if (f >= n || (maxReach > 0 && f - edge + 1 > maxReach))
            break;
        out.push_back(f);
        limit = f;
    }
    return out;
}

Error notEnoughContext(int need, std::size_t have, const char* side)
{
    return makeError(ErrorCode::NotEnoughContext,
        "needs " + std::to_string(need) + " valid frame" + (need == 1 ? "" : "s") + " " + side + " the gap; there "
            + (have == 1 ? "is " : "are ") + std::to_string(have));
}

Status checkBoundingFrames(const Trajectory& t, FrameRange gap)
{
    const std::int64_t t0 = gap.begin - 1, t1 = gap.end;
    if (t0 < 0 || !t.isValid(t0))
        return notEnoughContext(1, 0, "before");
    if (t1 >= static_cast<std::int64_t>(t.frameCount()) || !t.isValid(t1))
        return notEnoughContext(1, 0, "after");
    return Ok {};
}

Trial workingCopy(const Trial& trial)
{
    Trial work;
    work.frameRate = trial.frameRate;
    work.firstFrame = trial.firstFrame;
    work.units = trial.units;
    work.markers = trial.markers;
    if (trial.c3d) {
        work.c3d.emplace();
        work.c3d->items = trial.c3d->items;
    }
    return work;
}

Trial windowCopy(const Trial& trial, std::int64_t begin, std::int64_t end)
{
    Trial work;
    windowCopy(trial, begin, end, work);
    return work;
}

void windowCopy(const Trial& trial, std::int64_t begin, std::int64_t end, Trial& work)
{
    thread_local std::vector<std::size_t> all;
    all.resize(trial.markers.size());
    for (std::size_t m = 0; m < all.size(); ++m)
        all[m] = m;
    windowCopy(trial, begin, end, all, work);
}

void windowCopy(
    const Trial& trial, std::int64_t begin, std::int64_t end, const std::vector<std::size_t>& markers, Trial& work)
{
    // Frames copied, per marker: the work of a gap must grow neither with the trial's length nor
    // with its marker count (tests/fill/fill_engine_v2_test.cpp counts it).
    countFrames((end - begin) * static_cast<std::int64_t>(markers.size()));
    work.frameRate = trial.frameRate;
    work.firstFrame = trial.firstFrame + begin;
    work.units = trial.units;
    work.markers.resize(markers.size());
    const auto b = static_cast<std::ptrdiff_t>(begin), e = static_cast<std::ptrdiff_t>(end);
    for (std::size_t i = 0; i < markers.size(); ++i) {
        const Marker& src = trial.markers[markers[i]];
        Marker& dst = work.markers[i];
        dst.label = src.label;
        dst.role = src.role;
        dst.donorUse = src.donorUse;
        dst.traj.x.assign(src.traj.x.begin() + b, src.traj.x.begin() + e);
        dst.traj.y.assign(src.traj.y.begin() + b, src.traj.y.begin() + e);
        dst.traj.z.assign(src.traj.z.begin() + b, src.traj.z.begin() + e);
        dst.traj.valid.assign(src.traj.valid.begin() + b, src.traj.valid.begin() + e);
    }
    work.setFrameCountHint(static_cast<std::size_t>(end - begin));
}

std::string framesText(const Trial& trial, std::int64_t begin, std::int64_t end)
{
    if (end - begin <= 1)
        return "frame " + std::to_string(trial.toFileFrame(begin));
    return "frames " + std::to_string(trial.toFileFrame(begin)) + "-" + std::to_string(trial.toFileFrame(end - 1));
}

std::string firstMissingRun(const Trial& trial, const Trajectory& t, std::int64_t begin, std::int64_t end)
{
    for (std::int64_t f = begin; f < end; ++f) {
        if (t.isValid(f))
            continue;
        std::int64_t e = f;
        while (e < end && !t.isValid(e))
            ++e;
        return framesText(trial, f, e);
    }
    return {};
}

bool validThroughout(const Trajectory& t, std::int64_t begin, std::int64_t end)
{
    if (begin < 0 || end > static_cast<std::int64_t>(t.frameCount()))
        return false;
    for (std::int64_t f = begin; f < end; ++f)
        if (!t.isValid(f))
            return false;
    return true;
}

FillOutcome makeOutcome(const FillRequest& req, std::vector<double> x, std::vector<double> y, std::vector<double> z,
    std::vector<std::int64_t> context, std::string method)
{
    FillOutcome out;
    out.patch = TrajectoryPatch::filled(req.marker, req.gap, std::move(x), std::move(y), std::move(z));
    out.contextFrames = std::move(context);
    out.chosenMethod = std::move(method);
    return out;
}

Result<std::size_t> markerByLabel(const Trial& trial, const std::string& label)
{
    const int m = trial.findMarker(label);
    if (m < 0)
        return makeError(ErrorCode::InvalidArgument, "there is no marker named '" + label + "'");
    return static_cast<std::size_t>(m);
}

DistanceStats distanceStats(const Trajectory& a, const Trajectory& b, const std::vector<std::int64_t>& frames)
{
    DistanceStats s;
    countFrames(static_cast<std::int64_t>(frames.size()));
    // Plain pointers and local accumulators: the loop then keeps everything in registers (a count
    // kept in `s` made it reload every array pointer each frame). Same sums in the same order.
    const std::uint8_t *va = a.valid.data(), *vb = b.valid.data();
    const double *ax = a.x.data(), *ay = a.y.data(), *az = a.z.data();
    const double *bx = b.x.data(), *by = b.y.data(), *bz = b.z.data();
    double sum = 0.0, sum2 = 0.0;
    std::size_t count = 0;
    for (const std::int64_t f : frames) {
        const auto i = static_cast<std::size_t>(f);
        if (!va[i] || !vb[i])
            continue;
        // sqrt of the sum of squares, not std::hypot: marker coordinates cannot overflow, and the
        // three-argument hypot's scaling made this loop a fifth of a PCA fill's time.
        const double dx = ax[i] - bx[i], dy = ay[i] - by[i], dz = az[i] - bz[i];
        const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
        sum += d;
        sum2 += d * d;
        ++count;
    }
    s.count = count;
    if (s.count) {
        const double n = static_cast<double>(s.count);
        s.mean = sum / n;
        s.sd = std::sqrt(std::max(0.0, sum2 / n - s.mean * s.mean));
    }
    return s;
}

namespace {
struct DistanceMemoState
{
    int depth = 0;
    struct Entry
    {
        std::vector<std::int64_t> frames;
        DistanceStats stats;
    };
    std::map<std::pair<const Trajectory*, const Trajectory*>, std::vector<Entry>> entries;
};
DistanceMemoState& distanceMemo()
{
    thread_local DistanceMemoState state;
    return state;
}
} // namespace

DistanceMemo::DistanceMemo()
{
    ++distanceMemo().depth;
}

DistanceMemo::~DistanceMemo()
{
    auto& m = distanceMemo();
    if (--m.depth == 0)
        m.entries.clear();
}

DistanceStats memoDistanceStats(const Trajectory& a, const Trajectory& b, const std::vector<std::int64_t>& frames)
{
    auto& m = distanceMemo();
    if (m.depth == 0)
        return distanceStats(a, b, frames);
    auto& list = m.entries[{ &a, &b }];
    for (const auto& e : list)
        if (e.frames == frames)
            return e.stats;
    list.push_back({ frames, distanceStats(a, b, frames) });
    return list.back().stats;
}

std::vector<std::size_t> nearestDonors(const Trial& trial, std::size_t target, FrameRange gap, std::size_t max)
{
    std::vector<std::size_t> all = donorCandidates(trial);
    all.erase(std::remove(all.begin(), all.end(), target), all.end());
    if (all.size() <= max)
        return all;
    const Trajectory& t = trial.markers[target].traj;
    const auto frames = contextWindow(t, gap, 16);
    std::vector<std::pair<double, std::size_t>> ranked;
    ranked.reserve(all.size());
    for (const std::size_t m : all) {
        const auto s = distanceStats(t, trial.markers[m].traj, frames);
        ranked.push_back({ s.count ? s.mean : std::numeric_limits<double>::infinity(), m });
    }
    countFrames(static_cast<std::int64_t>(frames.size() * all.size()));
    std::nth_element(ranked.begin(), ranked.begin() + static_cast<std::ptrdiff_t>(max), ranked.end());
    ranked.resize(max);
    std::vector<std::size_t> out;
    for (const auto& r : ranked)
        out.push_back(r.second);
    std::sort(out.begin(), out.end());
    return out;
}

std::vector<std::int64_t> contextWindow(const Trajectory& target, FrameRange gap, std::int64_t reach)
{
    countFrames(2 * reach);
    std::vector<std::int64_t> out;
    const auto n = static_cast<std::int64_t>(target.frameCount());
    for (std::int64_t f = std::max<std::int64_t>(0, gap.begin - reach); f < gap.begin; ++f)
        if (target.isValid(f))
            out.push_back(f);
    for (std::int64_t f = gap.end; f < std::min(n, gap.end + reach); ++f)
        if (target.isValid(f))
            out.push_back(f);
    return out;
}

double unitScale(const std::string& units)
{
    if (units == "m")
        return 0.001;
    if (units == "cm")
        return 0.1;
    return 1.0;
}

bool allFinite(const std::vector<double>& v)
{
    for (const double d : v)
        if (!std::isfinite(d))
            return false;
    return true;
}

} // namespace trajfill::fillutil
