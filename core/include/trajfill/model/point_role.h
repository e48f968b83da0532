// SPDX-License-Identifier: GPL-3.0-or-later
// What a point of a trial is: a physical marker, or something computed from the markers.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace trajfill {

/// The role of a point, set when a trial is read (assignPointRoles). Only `Marker` points serve
/// as donors of inter-marker fills unless the user includes others (Marker::donorUse).
enum class PointRole : std::uint8_t {
    Marker, ///< a physical marker seen by the cameras
    ModelOutput, ///< angles, forces, moments, powers, scalars (C3D POINT lists, Vicon names)
    Virtual, ///< computed positions: joint and segment centres, bone axes, centre of mass
    Unlabeled, ///< an unlabelled trajectory ("*12")
    Constant, ///< never moves (all measured samples equal)
    Duplicate ///< a bit-identical copy of an earlier point
};

/// The user's override of the donor rule for one point.
enum class DonorUse : std::uint8_t {
    ByRole, ///< a donor when its role is Marker
    Always, ///< included by the user (--include-donors)
    Never ///< excluded by the user (--exclude-donors)
};

/// "marker", "model-output", "virtual", "unlabeled", "constant", "duplicate" (stable: JSON, CSV).
const char* toString(PointRole role);
std::optional<PointRole> pointRoleFromString(std::string_view text);

} // namespace trajfill
