// SPDX-License-Identifier: GPL-3.0-or-later
#include "fill/fill_util.h"

#include <trajfill/fill/donors.h>
#include <trajfill/fill/suspect.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace trajfill {

std::string toString(SuspectKind kind)
{
    switch (kind) {
    case SuspectKind::EdgeJump: return "edge jump";
    case SuspectKind::Swap: return "swap";
    }
    return "unknown";
}

namespace {

using fillutil::at;
using fillutil::Vec3;
constexpr auto dist = fillutil::distance;

double unitToMm(const std::string& units)
{
    if (units == "m")
        return 1000.0;
    if (units == "cm")
        return 10.0;
    return 1.0;
}

/// Velocity (units per frame) at the last valid frame before an edge (dir = -1, from frames
/// p-2..p) or the first after it (dir = +1, from q..q+2); zero when the neighbours are missing.
Vec3 edgeVelocity(const Trajectory& t, std::int64_t f, int dir)
{
    const auto n = static_cast<std::int64_t>(t.frameCount());
    for (int k = 2; k >= 1; --k) {
        const std::int64_t g = f + dir * k;
        if (g < 0 || g >= n || !t.isValid(g))
            continue;
        bool through = true;
        for (int j = 1; j < k; ++j)
            through = through && t.isValid(f + dir * j);
        if (!through)
            continue;
        const Vec3 a = at(t, f), b = at(t, g);
        const double s = static_cast<double>(dir * k);
        return { (b[0] - a[0]) / s, (b[1] - a[1]) / s, (b[2] - a[2]) / s };
    }
    return { 0.0, 0.0, 0.0 };
}

/// Mismatch (units) of joining `before` at frame p to `after` at frame q: the displacement
/// minus what the two edge velocities predict over the q - p frames (trapezoid rule).
double mismatch(const Trajectory& before, const Trajectory& after, std::int64_t p, std::int64_t q)
{
    const Vec3 a = at(before, p), b = at(after, q);
    const Vec3 va = edgeVelocity(before, p, -1), vb = edgeVelocity(after, q, +1);
    const double s = static_cast<double>(q - p);
    Vec3 r;
    for (int i = 0; i < 3; ++i)
        r[static_cast<std::size_t>(i)] = b[static_cast<std::size_t>(i)] - a[static_cast<std::size_t>(i)]
            - 0.5 * (va[static_cast<std::size_t>(i)] + vb[static_cast<std::size_t>(i)]) * s;
    return std::hypot(r[0], r[1], r[2]);
}

double quantile(std::vector<double> v, double q)
{
    if (v.empty())
        return 0.0;
    q = std::clamp(q, 0.0, 1.0);
    const double pos = q * static_cast<double>(v.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(pos));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(lo), v.end());
    const double a = v[lo];
    if (lo + 1 >= v.size())
        return a;
    const double b = *std::min_element(v.begin() + static_cast<std::ptrdiff_t>(lo) + 1, v.end());
    return a + (pos - static_cast<double>(lo)) * (b - a);
}

std::string ordinal(double fraction)
{
    const int p = static_cast<int>(std::lround(fraction * 100.0));
    const char* suffix = (p % 100 >= 11 && p % 100 <= 13) ? "th"
        : p % 10 == 1                                     ? "st"
        : p % 10 == 2                                     ? "nd"
        : p % 10 == 3                                     ? "rd"
                                                          : "th";
    return std::to_string(p) + suffix;
}

std::string frameText(const Trial& t, std::int64_t a, std::int64_t b)
{
    return "frames " + std::to_string(t.toFileFrame(a)) + "-" + std::to_string(t.toFileFrame(b));
}

/// "4.1 m/s" from mm per frame, or "12 mm/frame" without a frame rate.
std::string speedText(const Trial& t, double mmPerFrame)
{
    char buf[48];
    if (t.frameRate > 0) {
        const double ms = mmPerFrame * t.frameRate / 1000.0;
        std::snprintf(buf, sizeof buf, ms < 0.095 ? "%.3f m/s" : ms < 9.95 ? "%.2f m/s" : "%.1f m/s", ms);
    } else {
        std::snprintf(buf, sizeof buf, "%.1f mm/frame", mmPerFrame);
    }
    return buf;
}

std::string mmText(double mm)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f mm", mm);
    return buf;
}

std::string ratioText(double r)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, r < 9.95 ? "%.1fx" : "%.0fx", r);
    return buf;
}

} // namespace

std::optional<SuspectGap> checkGapEdges(const Trial& trial, std::size_t marker, FrameRange gap, const SuspectOptions& o)
{
    if (marker >= trial.markers.size())
        return std::nullopt;
    const Trajectory& t = trial.markers[marker].traj;
    const auto n = static_cast<std::int64_t>(t.frameCount());
    const std::int64_t p = gap.begin - 1, q = gap.end;
    if (gap.empty() || p < 0 || q >= n || !t.isValid(p) || !t.isValid(q))
        return std::nullopt;
    const double toMm = unitToMm(trial.units);
    const double fr = trial.frameRate;
    const auto span = static_cast<double>(q - p);

    SuspectGap out;
    out.marker = marker;
    out.gap = gap;

    // 1. Swap with a neighbour valid at both edges.
    {
        std::vector<std::size_t> own;
        const std::vector<std::size_t>* cands = &o.partners;
        if (o.partners.empty()) {
            own = physicalMarkers(trial);
            cands = &own;
        }
        // Only physical markers are judged: a model output (an angle, a force) or an unlabelled
        // point may jump without anything being wrong.
        if (std::find(cands->begin(), cands->end(), marker) == cands->end())
            return std::nullopt;
        const Vec3 mp = at(t, p);
        std::vector<std::pair<double, std::size_t>> near;
        for (const std::size_t c : *cands) {
            if (c == marker || c >= trial.markers.size())
                continue;
            const Trajectory& ct = trial.markers[c].traj;
            if (ct.frameCount() != t.frameCount() || !ct.isValid(p) || !ct.isValid(q))
                continue;
            const double d = dist(at(ct, p), mp) * toMm;
            if (d <= o.neighbourRadiusMm)
                near.push_back({ d, c });
        }
        std::sort(near.begin(), near.end());
        if (near.size() > o.maxNeighbours)
            near.resize(o.maxNeighbours);
        // Three tests must agree. (1) The target-neighbour separation r = m - n: kept, it changes
        // by |r(q) - r(p)|; exchanged after the gap, by |r(q) + r(p)|. Markers of one segment
        // keep r nearly constant, so exchanging wins only if r turned by more than about 140
        // degrees across the gap (at swapRatio 0.35); a swap flips it. (2) Continuity of each
        // marker with its own edge velocities (trapezoid rule) must be better exchanged, for the
        // target and for the pair; this keeps a fast marker of another segment, whose
        // separation happens to flip during a long gap, from counting.
        const Vec3 mq = at(t, q);
        const double ownMismatch = mismatch(t, t, p, q);
        double bestGain = 0.0;
        for (const auto& [d, c] : near) {
            const Trajectory& ct = trial.markers[c].traj;
            const Vec3 np = at(ct, p), nq = at(ct, q);
            const Vec3 rp { mp[0] - np[0], mp[1] - np[1], mp[2] - np[2] };
            const Vec3 rq { mq[0] - nq[0], mq[1] - nq[1], mq[2] - nq[2] };
            const double keep = std::hypot(rq[0] - rp[0], rq[1] - rp[1], rq[2] - rp[2]) * toMm;
            const double swapped = std::hypot(rq[0] + rp[0], rq[1] + rp[1], rq[2] + rp[2]) * toMm;
            const double gain = keep - swapped;
            if (swapped > o.swapRatio * keep || gain < o.minJumpMm || gain <= bestGain)
                continue;
            const double targetSwapped = mismatch(t, ct, p, q);
            const double pairKept = ownMismatch + mismatch(ct, ct, p, q);
            const double pairSwapped = targetSwapped + mismatch(ct, t, p, q);
            if (targetSwapped >= ownMismatch || pairSwapped >= pairKept)
                continue;
            // (3) Third markers near both: a swap exchanges their distances to the pair too.
            // Unless those distances say the labels were exchanged, it is no swap (a wheel, or a
            // body that turned half round during the gap, flips the separation too).
            double keptDist = 0.0, swappedDist = 0.0;
            std::size_t thirds = 0;
            for (const auto& [dk, k] : near) {
                if (k == c || thirds >= 4)
                    continue;
                const Trajectory& kt = trial.markers[k].traj;
                const Vec3 kp = at(kt, p), kq = at(kt, q);
                const double mkp = dist(mp, kp), mkq = dist(mq, kq), nkp = dist(np, kp), nkq = dist(nq, kq);
                keptDist += (std::abs(mkq - mkp) + std::abs(nkq - nkp)) * toMm;
                swappedDist += (std::abs(mkq - nkp) + std::abs(nkq - mkp)) * toMm;
                ++thirds;
            }
            if (thirds > 0 && swappedDist >= keptDist)
                continue;
            bestGain = gain;
            out.kind = SuspectKind::Swap;
            out.partner = static_cast<int>(c);
            out.measured = keep;
            out.threshold = swapped;
        }
        if (out.partner >= 0) {
            out.reason = "swap with " + trial.markers[static_cast<std::size_t>(out.partner)].label
                + " after the gap: exchanging them removes the jump (their separation changes by "
                + mmText(out.measured) + " across " + frameText(trial, p, q) + ", by " + mmText(out.threshold)
                + " exchanged)";
            return out;
        }
    }

    // 2. The marker's own frame-to-frame speed, away from the edges, in a bounded window.
    const std::int64_t w =
        fr > 0 ? std::max<std::int64_t>(1, std::llround(o.windowSeconds * fr)) : o.windowFramesNoRate;
    const std::int64_t e = std::max(1, o.edgeFrames);
    std::vector<double> speeds;
    auto collect = [&](std::int64_t from, std::int64_t to) { // pairs (f, f+1) with from <= f, f+1 <= to
        for (std::int64_t f = std::max<std::int64_t>(0, from); f + 1 <= std::min(to, n - 1); ++f)
            if (t.isValid(f) && t.isValid(f + 1))
                speeds.push_back(dist(at(t, f), at(t, f + 1)) * toMm);
    };
    collect(p - w, p - e);
    collect(q + e, q + w);
    if (speeds.size() < o.minSpeedSamples)
        return std::nullopt;
    const double ref = quantile(speeds, o.percentile);
    const std::string refText =
        "the marker's " + ordinal(o.percentile) + " percentile speed (" + speedText(trial, ref) + ")";

    // 2a. Across the gap. A marker already moving fast at an edge may bridge fast (an impact,
    // a throw): the limit is taken from the faster of the reference and the two edge speeds.
    auto stepAt = [&](std::int64_t f) { // f -> f+1, or 0 when either is missing
        return f >= 0 && f + 1 < n && t.isValid(f) && t.isValid(f + 1) ? dist(at(t, f), at(t, f + 1)) * toMm : 0.0;
    };
    const double edgeSpeed = std::max(stepAt(p - 1), stepAt(q));
    const double limitRef = std::max(ref, edgeSpeed);
    const double jump = dist(at(t, p), at(t, q)) * toMm;
    const double bridging = jump / span;
    if (bridging > o.jumpRatio * limitRef && jump - limitRef * span >= o.minJumpMm) {
        out.kind = SuspectKind::EdgeJump;
        out.measured = fr > 0 ? bridging * fr : bridging;
        out.threshold = fr > 0 ? o.jumpRatio * limitRef * fr : o.jumpRatio * limitRef;
        out.reason = "edge jump: " + mmText(jump) + " across " + frameText(trial, p, q) + " ("
            + speedText(trial, bridging) + "), "
            + (ref > 0 ? ratioText(bridging / ref) + " " + refText : "while the marker otherwise does not move");
        return out;
    }

    // 2b. Next to an edge: a step far beyond the marker's speed (a fragment of another marker).
    double worst = 0.0;
    std::int64_t worstFrame = -1;
    auto step = [&](std::int64_t f) {
        if (f < 0 || f + 1 >= n || !t.isValid(f) || !t.isValid(f + 1))
            return;
        const double s = dist(at(t, f), at(t, f + 1)) * toMm;
        if (s > o.spikeRatio * ref && s - ref >= o.minJumpMm && s > worst) {
            worst = s;
            worstFrame = f;
        }
    };
    for (std::int64_t k = 1; k <= e; ++k) {
        step(p - k);
        step(q + k - 1);
    }
    if (worstFrame >= 0) {
        out.kind = SuspectKind::EdgeJump;
        out.measured = fr > 0 ? worst * fr : worst;
        out.threshold = fr > 0 ? o.spikeRatio * ref * fr : o.spikeRatio * ref;
        out.reason = "edge jump: " + mmText(worst) + " in one frame, " + frameText(trial, worstFrame, worstFrame + 1)
            + (worstFrame < p ? " just before" : " just after") + " the gap (" + speedText(trial, worst) + "), "
            + (ref > 0 ? ratioText(worst / ref) + " " + refText : "while the marker otherwise does not move");
        return out;
    }
    return std::nullopt;
}

} // namespace trajfill
