// SPDX-License-Identifier: GPL-3.0-or-later
// Punched-gap evaluation of fill methods (the protocol of docs/fill-methods.md, "Evaluation"):
// gaps of known length are punched into complete stretches of a marker, every method fills the
// same gaps, and the filled samples are compared with the samples that were removed.
#pragma once

#include <trajfill/fill/fill_method.h>
#include <trajfill/model/frame_range.h>
#include <trajfill/model/trial.h>
#include <trajfill/util/result.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace trajfill {

/// One method as evaluated: registry id plus parameters. `label` names the table column
/// (empty = the id, e.g. "lagrange5" or "lagrange(degree=3)").
struct EvalMethod
{
    std::string id;
    ParamValues params;
    std::string label;

    std::string displayLabel() const;
};

struct EvalConfig
{
    std::vector<std::size_t> markers; ///< markers to punch (trial indexes); empty = every marker
    std::vector<std::int64_t> gapLengths; ///< frames, e.g. {5, 10, 20, 50}
    int gapsPerLength = 50; ///< punched gaps per marker and length
    std::uint64_t seed = 1; ///< logged; same seed + same trial = same gaps
    std::vector<EvalMethod> methods;
    /// Valid frames demanded on each side of a punched gap; -1 = automatic:
    /// max(floor(L/2) + 5, 3, what every method says it needs for length L).
    int contextFrames = -1;
    bool keepGapDetails = true; ///< keep per-frame truth and fills (PunchedGapResult)
    const FillRegistry* registry = nullptr; ///< null = builtinFillMethods()
    /// Markers missing at once (the protocol of Gloersen & Federolf 2016): each punched gap also
    /// blanks the simultaneous-1 physical markers nearest to the target (mean distance over the
    /// trial) over the same frames, so they cannot serve as donors. The error is measured on the
    /// target only. 1 = only the target is punched (the single-marker protocol).
    int simultaneous = 1;
};

/// The markers blanked together with one target marker (EvalConfig::simultaneous > 1).
struct CoBlanked
{
    std::size_t marker = 0; ///< the target (trial index)
    std::string markerLabel;
    std::vector<std::size_t> markers; ///< co-blanked markers, nearest first
    std::vector<std::string> labels; ///< their labels, parallel to `markers`
    std::vector<double> meanDistanceMm; ///< their mean distance to the target, parallel to `markers`
};

/// One method's result on one punched gap.
struct MethodGapResult
{
    bool filled = false;
    std::string refusal; ///< the method's reason when !filled (counted as a failure)
    std::string chosenMethod; ///< FillOutcome::chosenMethod (auto reports its winner)
    std::vector<double> x, y, z; ///< filled samples, one per gap frame (kept if keepGapDetails)
    double meanMm = 0.0; ///< mean 3D Euclidean error over the gap frames
    double rmseMm = 0.0;
    double maxMm = 0.0;
    double edgeJumpMm = 0.0; ///< mean of the errors at the first and last gap frame
};

/// One punched gap with the truth and every method's fill. Frames are 0-based trial indexes;
/// the editor draws truth (green) and fills (red) from these.
struct PunchedGapResult
{
    std::size_t marker = 0;
    FrameRange range; ///< the punched frames
    std::vector<double> truthX, truthY, truthZ; ///< the removed samples (kept if keepGapDetails)
    std::vector<MethodGapResult> methods; ///< parallel to EvalConfig::methods
};

/// Aggregate per marker x method x gap length. Errors are pooled over every filled frame of
/// every filled gap (all gaps of a row have the same length, so mean = mean of gap means).
/// All errors are in mm: trials in m or cm are converted (Trial::units).
struct EvalStats
{
    std::size_t marker = 0;
    std::string markerLabel;
    std::size_t methodIndex = 0; ///< into EvalConfig::methods
    std::string method; ///< EvalMethod::displayLabel()
    std::int64_t gapFrames = 0;
    double gapMs = 0.0;
    int contextFrames = 0; ///< valid frames demanded on each side of these gaps
    int gaps = 0; ///< punched gaps
    int failures = 0; ///< refusals (included in gaps)
    double meanMm = 0.0, rmseMm = 0.0, medianMm = 0.0, p95Mm = 0.0, maxMm = 0.0;
    double edgeJumpMm = 0.0; ///< mean over filled gaps of MethodGapResult::edgeJumpMm
    std::string firstRefusal; ///< an example reason, for reports
    /// Markers missing in these gaps: the target plus the co-blanked ones (less than
    /// EvalConfig::simultaneous when the trial has too few physical markers to blank).
    int simultaneous = 1;
    std::vector<std::string> coBlanked; ///< labels of the co-blanked markers, nearest first
};

struct EvalReport
{
    EvalConfig config; ///< as run (markers resolved; per-length context in EvalStats)
    double frameRate = 0.0;
    std::vector<EvalStats> stats; ///< marker-major, then gap length, then method
    std::vector<PunchedGapResult> gaps; ///< marker-major, then length, then draw order
    std::vector<std::string> warnings; ///< e.g. "LWRA: no complete stretch of 70 frames for 50-frame gaps"
    std::vector<CoBlanked> coBlanked; ///< per target marker, in EvalConfig::markers order (empty when simultaneous = 1)

    /// The row for (marker, method, length), or nullptr.
    const EvalStats* find(std::size_t marker, std::size_t methodIndex, std::int64_t gapFrames) const;
};

/// Progress in [0,1]; return false to cancel (evaluate then returns ErrorCode::Cancelled).
/// Called from the thread running evaluateFillMethods.
using EvalProgress = std::function<bool(double)>;

/// Run the experiment. The trial is not modified (work happens on a private copy), so the
/// editor may call this from a worker thread on a snapshot of its document.
/// Errors: InvalidArgument (unknown method id, marker index out of range, length < 1,
/// no methods), Cancelled.
Result<EvalReport> evaluateFillMethods(const Trial& trial, const EvalConfig& config, const EvalProgress& progress = {});

/// The punched gaps for one marker and length: `count` starts drawn uniformly (with
/// replacement) among the starts whose gap plus `context` frames each side are all valid
/// and where every marker of `alsoValid` is valid over the gap frames (the co-blanked markers,
/// whose truth must be known), from an RNG seeded by (seed, marker label, length). Empty when
/// no start qualifies. With `alsoValid` empty the gaps are those of the single-marker protocol.
std::vector<FrameRange> choosePunchedGaps(const Trial& trial, std::size_t marker, std::int64_t length, int count,
    int context, std::uint64_t seed, const std::vector<std::size_t>& alsoValid = {});

/// The `count` physical markers (physicalMarkers) nearest to `marker` by mean distance over the
/// frames where both are valid, nearest first (ties: lower index). The mean is taken over a
/// deterministic stride of at most about 2000 frames. Markers never valid together with the
/// target are not candidates, so fewer than `count` may come back. `distances` (if given)
/// receives the mean distances in the trial's units.
std::vector<std::size_t> nearestMarkers(
    const Trial& trial, std::size_t marker, int count, std::vector<double>* distances = nullptr);

/// Uniform integer in [0, n) from a 64-bit Mersenne Twister by rejection sampling: the same
/// numbers with every standard library (std::uniform_int_distribution is not portable). n > 0.
std::uint64_t uniformBelow(std::mt19937_64& rng, std::uint64_t n);

/// Linear-interpolated quantile (q in [0,1]) of unsorted values; 0 for an empty list.
double quantile(std::vector<double> values, double q);

} // namespace trajfill
