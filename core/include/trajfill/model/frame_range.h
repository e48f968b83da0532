// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <algorithm>
#include <cstdint>

namespace trajfill {

/// Frames inside core are 0-based indexes into the trial's arrays. Ranges are half-open.
/// Conversion to the file's own numbering (Trial::firstFrame) happens only at the edges.
struct FrameRange
{
    std::int64_t begin = 0;
    std::int64_t end = 0; ///< one past the last frame

    std::int64_t size() const { return end > begin ? end - begin : 0; }
    bool empty() const { return end <= begin; }
    bool contains(std::int64_t f) const { return f >= begin && f < end; }
    bool overlaps(const FrameRange& o) const { return begin < o.end && o.begin < end; }
    FrameRange intersect(const FrameRange& o) const
    {
        return { std::max(begin, o.begin), std::max(std::max(begin, o.begin), std::min(end, o.end)) };
    }
    friend bool operator==(const FrameRange&, const FrameRange&) = default;
};

} // namespace trajfill
