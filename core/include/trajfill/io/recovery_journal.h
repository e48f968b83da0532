// SPDX-License-Identifier: GPL-3.0-or-later
// The editor's crash recovery: the edits made to an open trial since it was read, as the samples
// they set (not a copy of the trial), so that after a crash the same file can be read again and
// the edits put back bit for bit.
#pragma once

#include <trajfill/model/frame_range.h>
#include <trajfill/model/patch.h>
#include <trajfill/model/trial.h>
#include <trajfill/model/trial_properties.h>
#include <trajfill/util/result.h>

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace trajfill {

/// What a recovery file holds. The source is identified by its path, size and modification time;
/// the trial it applies to by its labels and frame count (a journal never applies to another
/// trial, however similar).
struct RecoveryJournal
{
    std::string sourcePath;
    std::uint64_t sourceSize = 0;
    std::int64_t sourceModified = 0; ///< nanoseconds since the epoch, as the file system said
    std::int64_t writtenAt = 0; ///< seconds since the epoch, when the journal was made
    std::uint64_t frames = 0;
    std::vector<std::string> labels;
    TrialProperties properties;
    /// The samples the edits set, one patch per touched stretch of a marker, in the state that
    /// TrajectoryPatch::swapWith() puts into the trial.
    std::vector<TrajectoryPatch> patches;
    /// Trial::fills as it was when the journal was made.
    std::vector<FillRecord> fills;
};

/// The journal of `current`, the trial after edits that touched these marker frame ranges
/// (overlapping and adjacent ranges of one marker are merged; ranges outside the trial are cut).
RecoveryJournal makeRecoveryJournal(
    const Trial& current, const std::vector<std::pair<std::size_t, FrameRange>>& touched);

/// The journal as bytes (a versioned binary layout with a checksum; doubles stored bit for bit).
std::vector<std::byte> encodeRecoveryJournal(const RecoveryJournal& journal);
/// Read a journal back. A file that is torn, of another version or inconsistent is an error naming
/// `name` and what is wrong; counts are checked against the bytes before anything is allocated.
Result<RecoveryJournal> decodeRecoveryJournal(std::span<const std::byte> bytes, const std::string& name);

/// Why `journal` does not apply to `trial` (empty when it does): another frame count, other labels,
/// a patch outside the trial, or fill records that do not continue the trial's own.
std::string recoveryMismatch(const RecoveryJournal& journal, const Trial& trial);

/// The patches that turn `trial` (the source read again) into the journalled state, each ready for
/// TrajectoryPatch::swapWith(); the fill records the trial does not have yet ride on the first
/// patch. Requires recoveryMismatch() to be empty.
std::vector<TrajectoryPatch> recoveryPatches(const RecoveryJournal& journal, const Trial& trial);

} // namespace trajfill
