// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/gaps/gaps.h>
#include <trajfill/model/trial.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace trajfill {

/// Where the user stands when asking for the next or previous gap: a marker and a frame
/// (0-based; -1 = before the first frame).
struct GapPosition
{
    std::size_t marker = 0;
    std::int64_t frame = -1;
};

enum class GapDirection { Next, Previous };

struct GapNavigationOptions
{
    /// Leave out gaps that touch the trial's first or last frame: no measured sample on one
    /// side, so only extrapolating methods can fill them.
    bool skipEndGaps = true;
};

/// The gap to visit after (Next) or before (Previous) `here`, in the order of findGaps(Trial):
/// by marker, then by first frame. Wraps around at either end. Empty when no gap qualifies.
/// `gaps` must be in that order (as findGaps(Trial) returns them).
std::optional<Gap> neighbourGap(
    const std::vector<Gap>& gaps, GapPosition here, GapDirection direction, const GapNavigationOptions& options = {});

/// The marker a newly opened trial starts on: the physical marker (PointRole::Marker) with the
/// most missing frames in interior gaps (the ones a fill can interpolate); else the marker of
/// the first gap; else marker 0. `gaps` as findGaps(trial) returns them.
std::size_t startMarker(const Trial& trial, const std::vector<Gap>& gaps);

} // namespace trajfill
