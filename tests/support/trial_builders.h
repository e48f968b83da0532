// SPDX-License-Identifier: GPL-3.0-or-later
// Synthetic trials for tests: small, readable, built in code.
#pragma once

#include <trajfill/model/trial.h>

#include <cmath>
#include <functional>
#include <string>

namespace trajfill::test {

/// A trial with one marker per label whose samples come from f(markerIndex, frame) -> {x,y,z}.
inline Trial makeTrial(std::size_t frames, const std::vector<std::string>& labels,
    const std::function<std::array<double, 3>(std::size_t, std::size_t)>& f, double rate = 100.0,
    bool withResidual = false)
{
    Trial t;
    t.frameRate = rate;
    t.firstFrame = 1;
    for (std::size_t m = 0; m < labels.size(); ++m) {
        Marker mk;
        mk.label = labels[m];
        mk.traj.resize(frames, withResidual);
        for (std::size_t i = 0; i < frames; ++i) {
            const auto p = f(m, i);
            mk.traj.set(static_cast<std::int64_t>(i), p[0], p[1], p[2]);
        }
        t.markers.push_back(std::move(mk));
    }
    return t;
}

/// A helix per marker (offset by marker index): smooth, non-polynomial.
inline Trial makeHelix(std::size_t frames, std::size_t markers = 1, double rate = 100.0)
{
    std::vector<std::string> labels;
    for (std::size_t m = 0; m < markers; ++m)
        labels.push_back("M" + std::to_string(m + 1));
    return makeTrial(
        frames, labels,
        [](std::size_t m, std::size_t i) {
            const double t = static_cast<double>(i) * 0.05;
            return std::array<double, 3> { 100.0 * std::cos(t) + 50.0 * static_cast<double>(m), 100.0 * std::sin(t),
                10.0 * t };
        },
        rate);
}

/// Mark frames [begin, end) of marker m missing.
inline void punch(Trial& t, std::size_t m, std::int64_t begin, std::int64_t end)
{
    for (std::int64_t f = begin; f < end; ++f)
        t.markers[m].traj.clear(f);
}

} // namespace trajfill::test
