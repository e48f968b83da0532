// SPDX-License-Identifier: GPL-3.0-or-later
// Suspect gaps: before filling, look at a gap's edges for discontinuities that mean a fill
// would be wrong. Two physical causes: the samples after the gap belong to another marker
// (a label swap with a neighbour), or one edge holds a fragment of another marker (a jump
// no real movement of this marker explains). Filling such a gap joins two different
// markers smoothly and hides the error; the batch fill leaves it unless asked.
#pragma once

#include <trajfill/model/frame_range.h>
#include <trajfill/model/trial.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace trajfill {

/// Thresholds of checkGapEdges. Speeds are compared with the marker's own distribution of
/// frame-to-frame speed, taken from a bounded window around the gap (so the cost does not
/// grow with the trial's length); jumps must also exceed an absolute size in mm, so noise on
/// a marker that hardly moves does not count.
struct SuspectOptions
{
    double windowSeconds = 3.0; ///< frames each side of the gap for the speed distribution
    std::int64_t windowFramesNoRate = 300; ///< the same when the trial has no frame rate
    double percentile = 0.99; ///< reference speed: this quantile of the window's speeds
    std::size_t minSpeedSamples = 10; ///< fewer speeds in the window: no speed test (swap test still runs)
    /// Bridging speed (displacement from the last valid frame before to the first valid frame
    /// after, over the time between them) above jumpRatio x the reference speed is a jump...
    double jumpRatio = 2.0;
    /// ...and so is a frame-to-frame step within edgeFrames of an edge above spikeRatio x the
    /// reference (a fragment of another marker just before or after the gap)...
    double spikeRatio = 3.0;
    int edgeFrames = 3;
    /// ...when the displacement is also this much (mm) more than the reference speed explains.
    double minJumpMm = 40.0;
    /// Swap: exchanging the target's after-gap samples with a neighbour's (and the neighbour's
    /// with the target's) must cut the change of their separation across the gap to at most
    /// swapRatio of what it is, by at least minJumpMm, and must also make each marker's edges
    /// fit its own edge velocities better.
    double swapRatio = 0.35;
    /// Up to 4 other markers near the pair must confirm a swap: their distances to the pair are
    /// exchanged too (otherwise it is a rotation of a body or a wheel, not a swap).
    double neighbourRadiusMm = 500.0; ///< neighbours: within this distance at the last frame before
    std::size_t maxNeighbours = 8; ///< the nearest this many
    /// The physical markers: only these are judged (a model output or an unlabelled point may
    /// jump without anything being wrong) and only these are partners of a swap. Empty =
    /// physicalMarkers(trial), computed per call, so a caller checking many gaps passes it once.
    std::vector<std::size_t> partners;
};

enum class SuspectKind {
    EdgeJump, ///< a jump at the gap (across it or within edgeFrames of it) far beyond the marker's speed
    Swap ///< exchanging the marker with `partner` after the gap removes the jump
};

struct SuspectGap
{
    SuspectKind kind = SuspectKind::EdgeJump;
    std::size_t marker = 0;
    FrameRange gap;
    int partner = -1; ///< swap: the neighbour's marker index; -1 otherwise
    double measured =
        0.0; ///< edge jump: speed in mm/s (mm/frame without a rate); swap: change of the separation kept, mm
    double threshold = 0.0; ///< edge jump: the speed limit it broke; swap: the change exchanged, mm
    std::string reason; ///< one line in the file's frame numbering and mm
};

/// Check one gap (0-based, half-open, every frame missing) of one marker. Only interior gaps
/// of physical markers are judged (a gap at the trial start or end has one edge). nullopt: nothing suspect, or not
/// enough valid data around the gap to judge. Marker out of range or a range outside the trial:
/// nullopt.
std::optional<SuspectGap> checkGapEdges(
    const Trial& trial, std::size_t marker, FrameRange gap, const SuspectOptions& options = {});

std::string toString(SuspectKind kind);

} // namespace trajfill
