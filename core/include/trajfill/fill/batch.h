// SPDX-License-Identifier: GPL-3.0-or-later
// Fill many gaps at once with one method and one policy. Nothing is applied: the caller gets
// one patch per filled gap (the editor pushes them as one undo step, the CLI applies them).
#pragma once

#include <trajfill/fill/fill_method.h>
#include <trajfill/fill/suspect.h>
#include <trajfill/model/frame_range.h>
#include <trajfill/model/patch.h>
#include <trajfill/model/trial.h>
#include <trajfill/util/result.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace trajfill {

/// A fill policy's rule: gaps of minFrames..maxFrames frames are filled by `method` with `params`.
struct MethodRule
{
    std::int64_t minFrames = 1;
    std::int64_t maxFrames = 0; ///< 0 = no upper limit
    std::string method; ///< registry id
    ParamValues params;
    bool matches(std::int64_t gapFrames) const
    {
        return gapFrames >= minFrames && (maxFrames <= 0 || gapFrames <= maxFrames);
    }
};

struct BatchFillOptions
{
    std::string method = "linear"; ///< registry id; the method of gaps no rule matches
    ParamValues params;
    /// Per gap length, the first rule that matches chooses method and parameters instead of
    /// method/params (a policy: "linear up to 10 frames, pca up to 60, auto beyond").
    std::vector<MethodRule> rules;
    std::vector<std::size_t> markers; ///< empty = every marker
    std::int64_t maxGapFrames = 0; ///< longer gaps are left missing; 0 = no limit
    /// Gaps touching the trial's first or last frame are left missing unless this is set;
    /// then they take the nearest valid value ("hold"). A marker never seen stays missing.
    bool holdEnds = false;
    /// Interior gaps are first checked for discontinuities at their edges (checkGapEdges in
    /// trajfill/fill/suspect.h: a label swap, a fragment of another marker). A suspect gap is
    /// left missing, with the reason, unless this is set; then it is filled and its message
    /// starts "suspect: ...".
    bool fillSuspect = false;
    bool checkSuspect = true; ///< false: no edge check at all (as before the check existed)
    const FillRegistry* registry = nullptr; ///< null = builtinFillMethods()
    int threads = 0; ///< worker threads for the fills; 0 = one per core
    std::function<bool(double)> progress; ///< [0,1]; return false to cancel (ErrorCode::Cancelled)
};

enum class GapFillStatus {
    Filled, ///< the method filled it; a patch is in BatchFillResult::patches
    Held, ///< trial start/end, held at the nearest valid value (holdEnds)
    Refused, ///< the method declined; `message` says why
    TooLong, ///< longer than maxGapFrames
    AtEdge, ///< touches the trial start or end and holdEnds is off
    NeverSeen, ///< the marker has no valid sample at all
    Suspect ///< its edges look discontinuous (swap, fragment); left missing, `message` says why
};

/// What happened to one gap. Frames are 0-based; messages use the file's numbering.
struct GapFillResult
{
    std::size_t marker = 0;
    std::string markerLabel;
    FrameRange range;
    GapFillStatus status = GapFillStatus::Refused;
    std::string method; ///< method that produced the samples (auto: the winner)
    std::string message; ///< note of the fill or reason it was not filled
    int patchIndex = -1; ///< into BatchFillResult::patches, or -1
    std::optional<SuspectGap> suspect; ///< what the edge check found (also when filled by fillSuspect)
    std::optional<FillEstimate> estimate; ///< the fill's error measured on test gaps (auto), when known
};

struct BatchFillResult
{
    std::vector<GapFillResult> gaps; ///< every gap of the chosen markers, marker then frame order
    std::vector<TrajectoryPatch> patches; ///< each with one FillRecord; apply with applyPatches()
    int filled = 0, held = 0, refused = 0, tooLong = 0, atEdge = 0, neverSeen = 0;
    int suspect = 0; ///< status Suspect: left missing (the counts above and this one add up to gaps.size())
    int suspectFilled = 0; ///< found suspect but filled (fillSuspect); also counted in `filled`
};

/// The rule of `options` that fills a gap of this many frames: the first matching rule, else
/// one made of options.method and options.params.
MethodRule ruleForGap(const BatchFillOptions& options, std::int64_t gapFrames);

/// Plan the fills of every gap of the chosen markers. All fills are computed on the trial as
/// given (a fill does not see another fill of the same batch), so the result does not depend
/// on gap order. Errors: InvalidArgument (unknown method in options or a rule, marker out of range),
/// Cancelled.
Result<BatchFillResult> planBatchFill(const Trial& trial, const BatchFillOptions& options);

/// Apply patches in order (each swapWith appends its FillRecord to trial.fills). Calling it
/// again with the same patches in reverse order undoes them.
void applyPatches(Trial& trial, std::vector<TrajectoryPatch>& patches);

/// "frames 40-44" / "frame 40" in the file's numbering, with the duration in ms when the
/// rate is known: "frames 40-44 (50 ms)".
std::string describeFrames(const Trial& trial, FrameRange range, bool withMs = false);

std::string toString(GapFillStatus status);

} // namespace trajfill
