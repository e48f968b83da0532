// SPDX-License-Identifier: GPL-3.0-or-later
// Which points of a trial may serve as donors of inter-marker fills (by role, trajfill/model/roles.h).
#pragma once

#include <trajfill/model/roles.h>
#include <trajfill/model/trial.h>

#include <cstddef>
#include <vector>

namespace trajfill {

/// True for points that are not physical markers (Marker::role is not PointRole::Marker):
/// model outputs, virtual points, unlabelled, constant and duplicate points. They are derived
/// from the markers (a joint centre moves with the markers it was computed from), so a fill
/// must not use them unless the user includes them.
bool isModelOutput(const Trial& trial, std::size_t marker);

/// Indexes of every point that may serve as a donor (donorCandidates: role Marker, minus the
/// user's exclusions, plus the user's inclusions).
std::vector<std::size_t> physicalMarkers(const Trial& trial);

} // namespace trajfill
