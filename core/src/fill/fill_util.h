// SPDX-License-Identifier: GPL-3.0-or-later
// Helpers shared by the built-in fill methods (private to core): node/context selection,
// user-facing refusal messages, and the outcome builder.
#pragma once

#include <trajfill/fill/fill_method.h>
#include <trajfill/util/result.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace trajfill::fillutil {

using Vec3 = std::array<double, 3>;

inline Vec3 at(const Trajectory& t, std::int64_t f)
{
    const auto i = static_cast<std::size_t>(f);
    return { t.x[i], t.y[i], t.z[i] };
}

/// Euclidean distance between two points.
inline double distance(const Vec3& a, const Vec3& b)
{
    return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

/// The gap must be inside the trial and every frame of it missing or not; checks the
/// request is well formed (marker index, range inside the trial, non-empty).
Status checkRequest(const FillRequest& req);

/// Up to `count` valid frames of `t` before frame `edge` (exclusive), nearest first.
/// Node k is taken at edge - 1 - k*stride, or, if that frame is missing (or not beyond the
/// previous node), the next valid frame further out. Never looks past `maxReach` frames
/// from the edge (0 = no limit).
std::vector<std::int64_t> validBefore(
    const Trajectory& t, std::int64_t edge, int count, int stride = 1, std::int64_t maxReach = 0);
/// The same after frame `edge` (inclusive start), nearest first.
std::vector<std::int64_t> validAfter(
    const Trajectory& t, std::int64_t edge, int count, int stride = 1, std::int64_t maxReach = 0);

/// The gap's bounding frames (last valid before, first valid after) must both be valid;
/// otherwise the refusal a user reads ("needs 1 valid frame before the gap; there are 0").
Status checkBoundingFrames(const Trajectory& t, FrameRange gap);

/// A light working copy of a trial to punch test gaps into: rate, numbering, units, markers and
/// the C3D parameters (some methods read POINT group lists); no analog, events or raw bytes.
Trial workingCopy(const Trial& trial);

/// A copy of frames [begin, end) of a trial (markers with their roles and donor settings, rate,
/// units; frame numbering kept: firstFrame moves by `begin`). No residuals, analog, events or C3D
/// parameters. Lets a method work on a bounded window of a long trial.
Trial windowCopy(const Trial& trial, std::int64_t begin, std::int64_t end);
/// The same into `work`, reusing its storage.
void windowCopy(const Trial& trial, std::int64_t begin, std::int64_t end, Trial& work);
/// The same for the listed markers only, in that order (work.markers[i] is trial.markers[markers[i]]).
void windowCopy(
    const Trial& trial, std::int64_t begin, std::int64_t end, const std::vector<std::size_t>& markers, Trial& work);

/// "needs 3 valid frames before the gap; there is 1" (side = "before"/"after").
Error notEnoughContext(int need, std::size_t have, const char* side);

/// "frames 40-44" / "frame 40" in the file's numbering.
std::string framesText(const Trial& trial, std::int64_t begin, std::int64_t end);

/// The first run of frames in [begin, end) where `t` is missing, as "frames a-b", or "".
std::string firstMissingRun(const Trial& trial, const Trajectory& t, std::int64_t begin, std::int64_t end);

/// True when every frame in [begin, end) is valid.
bool validThroughout(const Trajectory& t, std::int64_t begin, std::int64_t end);

/// Build the outcome from per-frame samples covering exactly req.gap.
FillOutcome makeOutcome(const FillRequest& req, std::vector<double> x, std::vector<double> y, std::vector<double> z,
    std::vector<std::int64_t> context, std::string method);

/// Resolve a marker label given by a user, or an error naming it.
Result<std::size_t> markerByLabel(const Trial& trial, const std::string& label);

/// Mean and standard deviation of the target-donor distance over the frames in `frames`
/// where both are valid; count = frames used.
struct DistanceStats
{
    double mean = 0.0;
    double sd = 0.0;
    std::size_t count = 0;
};
DistanceStats distanceStats(const Trajectory& a, const Trajectory& b, const std::vector<std::int64_t>& frames);

/// While a DistanceMemo lives on this thread, memoDistanceStats() hands back the result of an
/// earlier call with the same two trajectories (same objects) and the same frames instead of
/// computing it again. Only for code that leaves those trajectories unchanged while the memo lives:
/// auto holds one while every method fills its same-marker test gaps (all punched at once), so the
/// PCA family measures its donor distances once per gap instead of once per test gap. Without a
/// memo it is distanceStats().
class DistanceMemo
{
public:
    DistanceMemo();
    ~DistanceMemo();
    DistanceMemo(const DistanceMemo&) = delete;
    DistanceMemo& operator=(const DistanceMemo&) = delete;
};
DistanceStats memoDistanceStats(const Trajectory& a, const Trajectory& b, const std::vector<std::int64_t>& frames);

/// The most donors an inter-marker fill considers for one gap. With more physical markers than
/// this (dense marker sets, several subjects), the nearest ones around the gap are used, so the
/// cost of a gap does not grow with the marker count beyond one cheap distance scan.
constexpr std::size_t kMaxDonors = 64;

/// Every donor candidate of `target` (donorCandidates() without the target, in index order) when
/// there are at most `max`; else the `max` nearest by mean distance over up to 16 frames on either
/// side of the gap where both are seen (candidates never seen with the target there rank last),
/// returned in index order.
std::vector<std::size_t> nearestDonors(
    const Trial& trial, std::size_t target, FrameRange gap, std::size_t max = kMaxDonors);

/// Frames around a gap used to judge donors: up to `reach` frames each side of [gap),
/// where the target is valid.
std::vector<std::int64_t> contextWindow(const Trajectory& target, FrameRange gap, std::int64_t reach);

/// Trial units per millimetre: 0.001 for "m", 0.1 for "cm", else 1 (mm or unknown). Parameters
/// given in mm (weight scales, noise variances) are multiplied by it.
double unitScale(const std::string& units);

/// Checks that every sample is finite; a method that produced non-finite values refuses.
bool allFinite(const std::vector<double>& v);

} // namespace trajfill::fillutil
