// SPDX-License-Identifier: GPL-3.0-or-later
// Which points of a trial are physical markers, and so may serve as donors of inter-marker fills.
#pragma once

#include <trajfill/model/trial.h>

#include <cstddef>
#include <vector>

namespace trajfill {

/// True for points that are model outputs rather than measured markers: labels listed in the
/// C3D POINT group's ANGLES, FORCES, MOMENTS, POWERS, SCALARS or REACTIONS parameters,
/// Plug-in Gait bone points (PELO, LFEA, ... : segment code + O/A/L/P), centre-of-mass
/// points, and unlabelled "*n" trajectories. Such points are derived from the markers
/// (a bone point moves with the marker it was computed from), so a fill must not use them.
bool isModelOutput(const Trial& trial, std::size_t marker);

/// Indexes of every point that is not a model output.
std::vector<std::size_t> physicalMarkers(const Trial& trial);

} // namespace trajfill
