// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/model/frame_range.h>
#include <trajfill/model/trial.h>

#include <cstddef>
#include <vector>

namespace trajfill {

/// A run of missing samples of one marker.
struct Gap
{
    std::size_t marker = 0;
    FrameRange range; ///< the missing frames, 0-based, half-open
    bool atStart = false; ///< touches frame 0: no valid frame before it
    bool atEnd = false; ///< touches the last frame: no valid frame after it

    bool interior() const { return !atStart && !atEnd; }
    std::int64_t length() const { return range.size(); }
    double lengthMs(double frameRate) const
    {
        return frameRate > 0 ? 1000.0 * static_cast<double>(length()) / frameRate : 0.0;
    }
};

/// Every gap of one trajectory, in frame order. A marker missing everywhere gives one gap
/// with atStart and atEnd set.
std::vector<Gap> findGaps(const Trajectory& traj, std::size_t marker = 0);

/// Every gap of every marker, ordered by marker then frame.
std::vector<Gap> findGaps(const Trial& trial);

struct GapSummary
{
    std::size_t marker = 0;
    std::size_t frames = 0;
    std::size_t missing = 0; ///< missing samples
    std::size_t gapCount = 0;
    std::int64_t longestGap = 0; ///< frames
    bool neverSeen = false; ///< missing in every frame

    double missingPercent() const
    {
        return frames ? 100.0 * static_cast<double>(missing) / static_cast<double>(frames) : 0.0;
    }
};

GapSummary summarizeGaps(const Trajectory& traj, std::size_t marker = 0);
std::vector<GapSummary> summarizeGaps(const Trial& trial);

} // namespace trajfill
