// SPDX-License-Identifier: GPL-3.0-or-later
// Faults injected into real trials with a seed, for the recall of trajfill/check (docs/check.md).
#pragma once

#include <trajfill/check/problems.h>
#include <trajfill/fill/donors.h>
#include <trajfill/model/trial.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace trajfill::test {

struct InjectedFault
{
    ProblemKind kind = ProblemKind::Spike;
    std::vector<std::size_t> markers;
    FrameRange frames;
    std::string what; ///< for failure messages
};

inline bool validOver(const Trajectory& t, std::int64_t b, std::int64_t e)
{
    if (b < 0 || e > static_cast<std::int64_t>(t.frameCount()))
        return false;
    for (std::int64_t f = b; f < e; ++f)
        if (!t.isValid(f))
            return false;
    return true;
}

inline double meanDistance(const Trajectory& a, const Trajectory& b)
{
    double s = 0;
    int n = 0;
    for (std::size_t f = 0; f < a.frameCount(); f += 5)
        if (a.valid[f] && b.valid[f]) {
            s += std::hypot(a.x[f] - b.x[f], a.y[f] - b.y[f], a.z[f] - b.z[f]);
            ++n;
        }
    return n ? s / n : 1e300;
}

inline double pathLength(const Trajectory& t, std::int64_t b, std::int64_t e)
{
    double s = 0;
    for (std::int64_t f = b + 1; f < e; ++f) {
        const auto i = static_cast<std::size_t>(f);
        s += std::hypot(t.x[i] - t.x[i - 1], t.y[i] - t.y[i - 1], t.z[i] - t.z[i - 1]);
    }
    return s;
}

/// Partners of swaps and edge fragments are at least this far from the marker on average (closer markers,
/// such as the copies some trials hold, exchange nothing visible).
inline constexpr double kMinPartnerMm = 30.0;

/// Injects one fault of `kind` (Spike: 20-100 mm over 1-5 frames; Swap: 10-60 frames between a marker and
/// its nearest neighbour at least kMinPartnerMm away or, half the time, its left/right counterpart; Frozen: 20-60
/// frames held where the marker moves at least 30 mm; EdgeJump: a 5-15 frame gap whose 2 frames after it hold the
/// nearest neighbour's samples). Only physical markers, only where they and their partner are seen around the fault.
/// nullopt when no place was found in 200 tries.
inline std::optional<InjectedFault> injectFault(Trial& t, ProblemKind kind, std::mt19937_64& rng)
{
    const auto phys = physicalMarkers(t);
    const auto n = static_cast<std::int64_t>(t.frameCount());
    if (phys.size() < 2 || n < 120)
        return std::nullopt;
    const double unitMm = t.units == "m" ? 1000.0 : t.units == "cm" ? 10.0 : 1.0;
    auto uni = [&](std::int64_t a, std::int64_t b) { return std::uniform_int_distribution<std::int64_t>(a, b)(rng); };
    for (int attempt = 0; attempt < 200; ++attempt) {
        const std::size_t m = phys[static_cast<std::size_t>(uni(0, static_cast<std::int64_t>(phys.size()) - 1))];
        Trajectory& a = t.markers[m].traj;
        InjectedFault fault;
        fault.kind = kind;
        fault.markers = { m };
        if (kind == ProblemKind::Spike) {
            const std::int64_t len = uni(1, 5);
            const std::int64_t s = uni(10, n - 20);
            if (!validOver(a, s - 5, s + len + 5))
                continue;
            const double amp = std::uniform_real_distribution<double>(20.0, 100.0)(rng);
            std::normal_distribution<double> g;
            std::array<double, 3> d { g(rng), g(rng), g(rng) };
            const double nd = std::hypot(d[0], d[1], d[2]);
            const double k = amp / (nd > 0 ? nd : 1.0) / (t.units == "m" ? 1000.0 : t.units == "cm" ? 10.0 : 1.0);
            for (std::int64_t f = s; f < s + len; ++f) {
                const auto i = static_cast<std::size_t>(f);
                a.x[i] += d[0] * k;
                a.y[i] += d[1] * k;
                a.z[i] += d[2] * k;
            }
            fault.frames = { s, s + len };
            fault.what = "spike " + t.markers[m].label + " " + std::to_string(amp) + " mm at " + std::to_string(s) + "+"
                + std::to_string(len);
            return fault;
        }
        // The partner: the nearest physical marker, or the left/right counterpart.
        std::size_t partner = m;
        const int lr = leftRightCounterpart(t, m);
        if (kind == ProblemKind::Swap && lr >= 0 && std::find(phys.begin(), phys.end(), lr) != phys.end()
            && uni(0, 1) == 1) {
            partner = static_cast<std::size_t>(lr);
        } else {
            double best = 1e300;
            for (auto b : phys)
                if (b != m) {
                    const double d = meanDistance(a, t.markers[b].traj) * unitMm;
                    if (d >= kMinPartnerMm && d < best) {
                        best = d;
                        partner = b;
                    }
                }
        }
        if (partner == m)
            continue;
        Trajectory& b = t.markers[partner].traj;
        if (kind == ProblemKind::Swap) {
            const std::int64_t len = uni(10, 60);
            const std::int64_t s = uni(10, n - len - 10);
            if (!validOver(a, s - 5, s + len + 5) || !validOver(b, s - 5, s + len + 5))
                continue;
            for (std::int64_t f = s; f < s + len; ++f) {
                const auto i = static_cast<std::size_t>(f);
                std::swap(a.x[i], b.x[i]);
                std::swap(a.y[i], b.y[i]);
                std::swap(a.z[i], b.z[i]);
            }
            fault.markers = { m, partner };
            fault.frames = { s, s + len };
            fault.what = "swap " + t.markers[m].label + "," + t.markers[partner].label + " at " + std::to_string(s)
                + "+" + std::to_string(len);
            return fault;
        }
        if (kind == ProblemKind::Frozen) {
            const std::int64_t len = uni(20, 60);
            const std::int64_t s = uni(10, n - len - 10);
            if (!validOver(a, s - 2, s + len + 2) || pathLength(a, s, s + len) < 30.0)
                continue;
            const auto i0 = static_cast<std::size_t>(s);
            for (std::int64_t f = s + 1; f < s + len; ++f)
                a.set(f, a.x[i0], a.y[i0], a.z[i0]);
            fault.frames = { s, s + len };
            fault.what = "frozen " + t.markers[m].label + " at " + std::to_string(s) + "+" + std::to_string(len);
            return fault;
        }
        if (kind == ProblemKind::EdgeJump) {
            const std::int64_t len = uni(5, 15);
            const std::int64_t s = uni(30, n - len - 30);
            if (!validOver(a, s - 20, s + len + 20) || !validOver(b, s + len, s + len + 2))
                continue;
            for (std::int64_t f = s; f < s + len; ++f)
                a.clear(f);
            for (std::int64_t f = s + len; f < s + len + 2; ++f) {
                const auto i = static_cast<std::size_t>(f);
                a.set(f, b.x[i], b.y[i], b.z[i]);
            }
            fault.markers = { m, partner };
            fault.frames = { s, s + len + 2 };
            fault.what = "edge jump " + t.markers[m].label + " (fragment of " + t.markers[partner].label + ") at "
                + std::to_string(s) + "+" + std::to_string(len);
            return fault;
        }
        return std::nullopt;
    }
    return std::nullopt;
}

/// Whether `problems` hold one that finds `fault`: the same kind (an edge jump found as a swap at the gap
/// counts), a marker in common, frames within 3 of the fault's.
inline bool detected(const std::vector<Problem>& problems, const InjectedFault& fault)
{
    for (const auto& p : problems) {
        const bool kindOk =
            p.kind == fault.kind || (fault.kind == ProblemKind::EdgeJump && p.kind == ProblemKind::Swap);
        if (!kindOk)
            continue;
        if (std::find(p.markers.begin(), p.markers.end(), fault.markers.front()) == p.markers.end())
            continue;
        if (p.frames.begin < fault.frames.end + 3 && fault.frames.begin < p.frames.end + 3)
            return true;
    }
    return false;
}

} // namespace trajfill::test
