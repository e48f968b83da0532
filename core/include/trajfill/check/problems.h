// SPDX-License-Identifier: GPL-3.0-or-later
// Problem detection: the problems of a trial listed the way a compiler lists errors (docs/check.md).
// Spikes, label swaps, jumps at gap edges, frozen markers, segment-length drift and unlabelled
// fragments that continue a labelled marker's gap. Only physical markers (PointRole::Marker) are
// judged; the cost is linear in frames x markers (each marker is compared with its nearest few
// neighbours only).
#pragma once

#include <trajfill/model/frame_range.h>
#include <trajfill/model/trial.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace trajfill {

enum class ProblemKind : std::uint8_t {
    Spike, ///< a short excursion (1-5 frames) whose acceleration is far outside the marker's own distribution
    Swap, ///< two markers whose trajectories exchange at a frame (and back, or to the end)
    EdgeJump, ///< a discontinuity at a gap edge (a fragment of another marker), from checkGapEdges
    Frozen, ///< a marker that stops moving while its neighbours move
    Drift, ///< the distance of two markers that keep it steady over the trial changes beyond a tolerance
    Fragment ///< an unlabelled point whose samples fill a labelled marker's gap and meet its edges
};

enum class Severity : std::uint8_t { Info, Warning, Error };

/// What the user (or the editor's Fix button) would do about a problem.
enum class FixKind : std::uint8_t {
    DeleteAndFill, ///< delete the frames of markers[0] and fill the gap
    SwapRange, ///< swap markers[0] and markers[1] over the frames
    AssignFragment, ///< assign the unlabelled markers[1] to markers[0] over the frames
    Inspect ///< no automatic fix: look at the markers (segment-length drift)
};

struct Problem
{
    ProblemKind kind = ProblemKind::Spike;
    std::vector<std::size_t> markers; ///< indexes into Trial::markers; the marker judged first
    std::vector<std::string> labels; ///< their labels, same order
    FrameRange frames; ///< 0-based, half-open
    std::int64_t firstFileFrame = 0; ///< frames.begin in the file's numbering (Trial::toFileFrame)
    std::int64_t lastFileFrame = 0; ///< the last frame (inclusive) in the file's numbering
    Severity severity = Severity::Warning;
    double measured = 0.0; ///< the measured value the reason quotes (units in the reason)
    double threshold = 0.0; ///< the limit it broke
    std::string reason; ///< one line, frames in the file's numbering, mm
    FixKind fix = FixKind::Inspect;
    std::string fixText; ///< the suggested fix in words, e.g. "delete LANK 120-122 and fill"
};

struct CheckOptions
{
    /// The kinds to look for; empty = every kind.
    std::vector<ProblemKind> kinds;
    /// Neighbours of a marker (swap partners, frozen and drift references): the nearest this many
    /// by median distance over the trial, plus its left/right counterpart by label (LANK/RANK).
    std::size_t neighbours = 6;

    // spike
    /// A frame's acceleration (second difference, mm/frame^2) is an outlier beyond
    /// median + spikeMadRatio x 1.4826 x MAD of the marker's accelerations...
    double spikeMadRatio = 12.0;
    /// ...and beyond this absolute value, so a quiet marker's noise does not count.
    double spikeMinAccelMm = 8.0;
    /// ...and at most this many times the 90th percentile of those accelerations: a marker whose accelerations
    /// are bimodal (still in stance, fast in swing, at 60 Hz) has a MAD that puts median + 12 robust SDs above
    /// every acceleration of its clean trial; 0 = no cap.
    double spikeQuantileRatio = 3.0;
    int spikeMaxFrames = 5; ///< longest excursion called a spike
    double spikeMinMm = 15.0; ///< the excursion must leave the bridged path by this much...
    /// ...and by this much (and by half the excursion) in the marker's position relative to each of its 3
    /// nearest neighbours (else it is movement the neighbour shares, or jitter against it); 0 = only half.
    double spikeMinRelativeMm = 15.0;
    /// An excursion that at least spikeSharedNeighbours of those 3
    /// make on their own too (each at least spikeSharedRatio of the marker's, over the same frames) is a
    /// whole cluster's movement (a foot landing from a jump), not a spike; 0 = never.
    int spikeSharedNeighbours = 2;
    double spikeSharedRatio = 0.5;

    // edge jump and swap at a gap (checkGapEdges)
    /// SuspectOptions::minJumpMm for the check: lower than the fill's default (40), so a fragment of a
    /// marker of the same rigid cluster (30-40 mm away) is found too.
    double edgeMinJumpMm = 20.0;

    // swap (not at a gap)
    /// At a frame F, exchanging the two markers from F on must cut the sum of their jumps
    /// (distance from the position extrapolated from F-2, F-1) to at most swapRatio of it...
    double swapRatio = 0.3;
    /// ...by at least this much (mm).
    double swapMinMm = 20.0;
    std::int64_t swapMaxFrames = 100000; ///< a swap with no swap back within this many frames runs to the end
    /// Besides the neighbours and the counterpart, at each frame where a marker jumps (by swapMinMm / 2 from
    /// its extrapolated position) its nearest this many markers are tried as partners (a dense hand cluster
    /// has more than `neighbours` markers nearer than the one it swaps with); 0 = only the neighbours.
    std::size_t swapCandidates = 24;

    // frozen
    double frozenStepMm = 0.02; ///< a frame-to-frame step below this is "not moving"
    int frozenMinFrames = 20; ///< for at least this many frames...
    double frozenNeighbourMoveMm = 20.0; ///< ...while the median neighbour's path over them is at least this

    // segment-length drift
    double driftStableSdMm = 2.0; ///< a pair is one rigid segment when its distance's robust SD is below this
    double driftToleranceMm = 20.0; ///< a change of the distance beyond this (from its median)...
    double driftSdRatio = 8.0; ///< ...and beyond this many robust SDs...
    int driftMinFrames = 8; ///< ...for at least this many frames is a drift...
    /// ...that starts or holds a step: the distance changes by at least this much from one frame to the next
    /// within the stretch or the 2 frames before it. A distance that changes smoothly (1-4 mm per frame at
    /// 120 Hz) is a joint that flexes between two markers that seldom move (elbow, ankle), not a marker that
    /// moved; 0 = no step needed.
    double driftMinStepMm = 6.0;
    double driftMinValidShare = 0.5; ///< pairs seen together in less of the trial are not learned

    // fragment
    double fragmentEdgeMm =
        40.0; ///< the fragment's end lies this near the edge position extrapolated over the frames between
    int fragmentMinFrames = 2; ///< fragments shorter than this are not assigned
};

/// Every problem of the trial's physical markers, ordered by first frame, then kind, then marker.
/// A trial without a frame rate is checked per frame (speeds in mm/frame).
std::vector<Problem> findProblems(const Trial& trial, const CheckOptions& options = {});

/// "spike", "swap", "edge-jump", "frozen", "drift", "fragment" (stable: JSON, --kinds).
const char* toString(ProblemKind kind);
std::optional<ProblemKind> problemKindFromString(std::string_view text);
/// Every kind, in the order above.
const std::vector<ProblemKind>& allProblemKinds();
/// "info", "warning", "error".
const char* toString(Severity severity);
/// "delete-and-fill", "swap-range", "assign-fragment", "inspect".
const char* toString(FixKind fix);

/// The left/right counterpart of a label by its side prefix ("LANK" -> "RANK", "l_knee" -> "r_knee",
/// "LeftHip" -> "RightHip"; a Vicon "subject:" prefix kept); -1 when the trial has none.
int leftRightCounterpart(const Trial& trial, std::size_t marker);

} // namespace trajfill
