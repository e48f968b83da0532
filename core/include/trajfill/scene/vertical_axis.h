// SPDX-License-Identifier: GPL-3.0-or-later
// Which lab axis points up, found from the marker data (docs/marker-sets.md, "Vertical axis").
#pragma once

#include <cstddef>
#include <string>

namespace trajfill {

struct Trial;
struct MarkerSet;

struct VerticalAxis
{
    int axis = 2; ///< 0 = X, 1 = Y, 2 = Z
    int sign = 1; ///< +1: up is +axis, -1: up is -axis
    /// How the sign was chosen: from head-like markers above foot-like ones (names), or from the
    /// shape of the marker cloud (no names known). False also when the trial has too little data.
    bool fromNames = false;
    /// 0..1: how consistently marker heights kept their order along the chosen axis in the sampled frames.
    double consistency = 0.0;
    int sampledFrames = 0; ///< frames used (0: no data; the result is then the default +Z)

    /// "+Z", "-Y", ...
    std::string toString() const;
    bool operator==(const VerticalAxis&) const = default;
};

/// The lab's up direction of `trial`, sampling at most `maxFrames` frames spread over the trial
/// (cost independent of the trial's length; nothing is copied). `set`, when given, names the
/// markers at the top and bottom of the body (MarkerSet::top/bottom); otherwise head- and foot-like
/// names are guessed. A trial with no usable data gives +Z with sampledFrames = 0.
VerticalAxis detectVerticalAxis(const Trial& trial, const MarkerSet* set = nullptr, std::size_t maxFrames = 256);

} // namespace trajfill
