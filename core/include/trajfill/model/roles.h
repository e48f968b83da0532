// SPDX-License-Identifier: GPL-3.0-or-later
// The rules that give each point of a trial its role (docs/fill-methods.md, "Point roles").
#pragma once

#include <trajfill/model/point_role.h>
#include <trajfill/model/trial.h>

#include <optional>
#include <set>
#include <string>
#include <vector>

namespace trajfill {

/// One naming rule of the role table.
struct RoleNameRule
{
    const char* id; ///< stable name, e.g. "pig-bone", "cgm2-segment", "joint-centre"
    PointRole role;
    const char* description; ///< for docs and `trajfill-cli info`
};

/// Every naming rule, in the order they are tried.
const std::vector<RoleNameRule>& roleNameRules();

/// The rule a label (subject prefix "Name:" ignored) matches, or nullopt for a physical marker.
std::optional<RoleNameRule> matchRoleName(const std::string& label);

/// Labels listed in the C3D POINT group's ANGLES, FORCES, MOMENTS, POWERS, SCALARS and REACTIONS
/// parameters (empty without C3D parameters).
std::set<std::string> c3dModelOutputLabels(const Trial& trial);

/// The label without a Vicon subject prefix ("Subject:LFEO" -> "LFEO").
std::string bareLabel(const std::string& label);

/// Set Marker::role of every point: C3D model-output lists first, then the name rules, then
/// the data (a point whose measured samples are all equal is Constant; a point bit-identical
/// to an earlier one is Duplicate). Called by readTrialFile/readTrialBytes; call it again after
/// building a trial by hand. Cost: one pass over the samples.
void assignPointRoles(Trial& trial);

/// Points that may serve as donors: role Marker and not excluded by the user, plus the points
/// the user included (DonorUse::Always).
std::vector<std::size_t> donorCandidates(const Trial& trial);
bool isDonorCandidate(const Marker& marker);

/// Apply the user's --include-donors / --exclude-donors labels (subject prefixes may be left out).
/// Returns the labels that name no point.
std::vector<std::string> setDonorUse(Trial& trial, const std::vector<std::string>& labels, DonorUse use);

} // namespace trajfill
