// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/model/frame_range.h>
#include <trajfill/model/trial.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace trajfill {

/// The edit primitive: samples of one marker over one frame range. Holds the samples that
/// are NOT in the trial; swapWith() exchanges them, so calling it twice restores the trial
/// bit for bit (the undo command is built on this).
struct TrajectoryPatch
{
    std::size_t marker = 0;
    FrameRange range;
    std::vector<double> x, y, z;
    std::vector<std::uint8_t> valid;
    std::vector<float> residual; ///< empty when the trajectory has none
    std::vector<std::uint8_t> cameraMask; ///< empty when the trajectory has none

    /// Records appended to Trial::fills by the swap that applies the patch (and removed by the
    /// swap that undoes it).
    std::vector<FillRecord> records;
    bool recordsApplied = false;

    /// A patch that sets frames [range) of marker to the given valid samples (residual 0).
    static TrajectoryPatch filled(
        std::size_t marker, FrameRange range, std::vector<double> x, std::vector<double> y, std::vector<double> z);

    /// Exchange the patch's samples with the trial's. Applies on the first call, undoes on the second.
    void swapWith(Trial& trial);
};

} // namespace trajfill
