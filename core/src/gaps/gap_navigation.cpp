// SPDX-License-Identifier: GPL-3.0-or-later
#include <trajfill/gaps/gap_navigation.h>

#include <algorithm>
#include <utility>

namespace trajfill {

std::optional<Gap> neighbourGap(
    const std::vector<Gap>& gaps, GapPosition here, GapDirection direction, const GapNavigationOptions& options)
{
    auto key = [](std::size_t marker, std::int64_t frame) {
        return std::pair<std::size_t, std::int64_t>(marker, frame);
    };
    auto eligible = [&](const Gap& g) { return !options.skipEndGaps || g.interior(); };
    const auto at = key(here.marker, here.frame);
    const Gap* first = nullptr;
    const Gap* last = nullptr;
    const Gap* pick = nullptr;
    for (const Gap& g : gaps) {
        if (!eligible(g))
            continue;
        if (!first)
            first = &g;
        last = &g;
        const auto k = key(g.marker, g.range.begin);
        if (direction == GapDirection::Next && !pick && k > at)
            pick = &g;
        if (direction == GapDirection::Previous && k < at)
            pick = &g;
    }
    if (!pick)
        pick = direction == GapDirection::Next ? first : last;
    if (!pick)
        return std::nullopt;
    return *pick;
}

std::size_t startMarker(const Trial& trial, const std::vector<Gap>& gaps)
{
    std::vector<std::int64_t> fillable(trial.markers.size(), 0);
    for (const Gap& g : gaps)
        if (g.interior() && g.marker < trial.markers.size() && trial.markers[g.marker].role == PointRole::Marker)
            fillable[g.marker] += g.length();
    const auto most = std::max_element(fillable.begin(), fillable.end());
    if (most != fillable.end() && *most > 0)
        return static_cast<std::size_t>(most - fillable.begin());
    return gaps.empty() ? 0 : gaps.front().marker;
}

} // namespace trajfill
