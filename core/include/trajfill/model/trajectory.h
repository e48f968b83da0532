// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/model/frame_range.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace trajfill {

/// One marker's samples, structure-of-arrays. x/y/z are in the trial's units.
/// A sample is missing when valid[f] == 0; its coordinates are then meaningless
/// (kept as read, usually 0). residual/cameraMask are empty when the format has none.
struct Trajectory
{
    std::vector<double> x, y, z;
    std::vector<std::uint8_t> valid; ///< 1 = measured or filled, 0 = missing
    std::vector<float> residual; ///< C3D residual (>= 0 for valid samples); may be empty
    std::vector<std::uint8_t> cameraMask; ///< C3D camera contribution byte; may be empty

    std::size_t frameCount() const { return valid.size(); }
    bool isValid(std::int64_t f) const { return valid[static_cast<std::size_t>(f)] != 0; }
    bool hasResidual() const { return !residual.empty(); }

    /// Resize all arrays to n frames (new samples missing). Keeps residual/cameraMask
    /// present if they already were (or if withResidual is set).
    void resize(std::size_t n, bool withResidual = false);

    /// Count of valid samples.
    std::size_t validCount() const;

    /// Set a sample valid with the given coordinates (residual 0 if present).
    void set(std::int64_t f, double px, double py, double pz);
    /// Mark a sample missing (coordinates zeroed, residual -1 if present).
    void clear(std::int64_t f);
};

} // namespace trajfill
