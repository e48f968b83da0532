// SPDX-License-Identifier: GPL-3.0-or-later
#include <trajfill/gaps/gaps.h>

#include <algorithm>

namespace trajfill {

std::vector<Gap> findGaps(const Trajectory& traj, std::size_t marker)
{
    std::vector<Gap> gaps;
    const auto n = static_cast<std::int64_t>(traj.frameCount());
    const std::uint8_t* v = traj.valid.data();
    std::int64_t f = 0;
    while (f < n) {
        // Skip valid runs quickly.
        while (f < n && v[f])
            ++f;
        if (f >= n)
            break;
        const std::int64_t start = f;
        while (f < n && !v[f])
            ++f;
        Gap g;
        g.marker = marker;
        g.range = { start, f };
        g.atStart = start == 0;
        g.atEnd = f == n;
        gaps.push_back(g);
    }
    return gaps;
}

std::vector<Gap> findGaps(const Trial& trial)
{
    std::vector<Gap> all;
    for (std::size_t m = 0; m < trial.markers.size(); ++m) {
        auto g = findGaps(trial.markers[m].traj, m);
        all.insert(all.end(), g.begin(), g.end());
    }
    return all;
}

GapSummary summarizeGaps(const Trajectory& traj, std::size_t marker)
{
    GapSummary s;
    s.marker = marker;
    s.frames = traj.frameCount();
    for (const Gap& g : findGaps(traj, marker)) {
        ++s.gapCount;
        s.missing += static_cast<std::size_t>(g.length());
        s.longestGap = std::max(s.longestGap, g.length());
    }
    s.neverSeen = s.frames > 0 && s.missing == s.frames;
    return s;
}

std::vector<GapSummary> summarizeGaps(const Trial& trial)
{
    std::vector<GapSummary> out;
    out.reserve(trial.markers.size());
    for (std::size_t m = 0; m < trial.markers.size(); ++m)
        out.push_back(summarizeGaps(trial.markers[m].traj, m));
    return out;
}

} // namespace trajfill
