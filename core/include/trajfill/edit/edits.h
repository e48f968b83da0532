// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

// Trajectory repair edits (Qt-free). Sample edits are returned as TrajectoryPatch values that the caller
// applies with TrajectoryPatch::swapWith (twice restores the trial bit for bit: the editor's undo); each
// patch carries the FillRecord that documents the edit in the TRAJFILL provenance group (method "edit-..."),
// so a saved file says what was changed. Structural edits (rename, delete a marker, crop) change the trial
// in place; the editor undoes them from a copy of what they removed.
#include <trajfill/model/frame_range.h>
#include <trajfill/model/patch.h>
#include <trajfill/model/trial.h>
#include <trajfill/util/result.h>

#include <cstddef>
#include <string>
#include <vector>

namespace trajfill::edit {

/// Frames [range) of `marker` become missing (a spike or fragment turned into a gap the fill engine fills).
Result<std::vector<TrajectoryPatch>> deleteRange(const Trial& trial, std::size_t marker, FrameRange range);

/// Markers a and b exchange their samples over [range) (a label swap undone).
Result<std::vector<TrajectoryPatch>> swapRange(const Trial& trial, std::size_t a, std::size_t b, FrameRange range);

/// The samples of `from` over [range) move to `to` (which must be missing there) and `from` becomes missing
/// there: a fragment (an unlabelled `*n` point, or the tail of a trajectory split at range.begin) assigned.
Result<std::vector<TrajectoryPatch>> assignRange(
    const Trial& trial, std::size_t from, std::size_t to, FrameRange range);

struct ButterworthOptions
{
    int order = 4; ///< of the zero-lag result (each pass has order/2); even, 2..8
    double cutoffHz = 6.0; ///< the result's -3 dB frequency (corrected for the double pass, see docs/edit.md)
};

/// Zero-lag low-pass Butterworth (forward-backward) of one signal sampled at `rateHz`, ends padded by
/// reflection. Fails for a cutoff at or above Nyquist or a non-positive one.
Result<std::vector<double>> butterworthFiltFilt(
    const std::vector<double>& signal, double rateHz, ButterworthOptions options);

/// `marker` smoothed over [range): each run of valid samples in the range is filtered on its own (gaps are
/// not bridged); runs shorter than a few samples are left as they are.
Result<std::vector<TrajectoryPatch>> smoothRange(
    const Trial& trial, std::size_t marker, FrameRange range, ButterworthOptions options);

/// Rename: fails on an empty label or one another point already has.
Status renameMarker(Trial& trial, std::size_t marker, const std::string& label);

/// Remove a point (its C3D parameter entries, e.g. POINT:DESCRIPTIONS, stay consistent on writing).
/// Returns the removed marker so an undo can put it back with insertMarker.
Result<Marker> deleteMarker(Trial& trial, std::size_t marker);
void insertMarker(Trial& trial, std::size_t at, Marker marker);

/// Keep frames [range) only: markers, analog samples, events (those outside dropped, see below),
/// fill records and the first frame (the file numbering of the kept frames does not change).
/// (Event times count from the file's frame 1, so with the numbering kept a kept event keeps its time; events
/// more than half a frame outside the kept frames are dropped. The C3D's raw analog words are cut too.)
Status cropTrial(Trial& trial, FrameRange range);

// --- added with the implementation (docs/edit.md)

/// Runs of valid samples shorter than this are left as measured by smoothRange (a zero-lag filter needs some
/// signal around each sample; the record's note counts them).
inline constexpr std::size_t kMinSmoothRun = 12;

/// Whether a Trial::fills record documents an edit (method "edit-...") rather than a fill: such a record does
/// not mean the samples of its range were filled (those of "edit-delete" are missing).
bool isEditRecord(const FillRecord& record);

/// Samples of odd reflection added at each end of a signal of `samples` samples (at least 2) by
/// butterworthFiltFilt: max(3 x (order/2 + 1), 2 x rate / cutoff); a shorter signal is reflected again.
std::size_t butterworthPadding(std::size_t samples, double rateHz, ButterworthOptions options);

/// What deleteMarker changed, for an undo that restores the C3D parameter lists too (insertMarker puts the
/// point back; POINT:LABELS and DESCRIPTIONS follow it on writing, but the model-output lists such as
/// POINT:ANGLES that named it only come back with these parameters).
struct MarkerDeletion
{
    std::size_t index = 0;
    Marker marker;
    std::vector<C3dMeta::Item> parametersBefore; ///< Trial::c3d->items before the deletion (empty without c3d)
};
Result<MarkerDeletion> deleteMarkerForUndo(Trial& trial, std::size_t marker);
/// Undo of deleteMarkerForUndo: the trial as it was, bit for bit.
void restoreMarker(Trial& trial, MarkerDeletion deletion);

/// The cutoff each of the two passes is designed at (Hz): the one whose prewarped analog frequency is
/// tan(pi cutoff / rate) / C with Winter's C = (sqrt(2) - 1)^(1 / order), so the result is -3 dB at the cutoff.
double butterworthPassCutoffHz(double rateHz, ButterworthOptions options);

} // namespace trajfill::edit
