// SPDX-License-Identifier: GPL-3.0-or-later
// Marker sets: which labels a protocol uses and which pairs of markers the 3D view joins with sticks.
#pragma once

#include <trajfill/util/result.h>

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace trajfill {

struct Trial;

/// Two marker labels joined by a stick in the 3D view.
using LabelPair = std::pair<std::string, std::string>;

/// One marker-set definition (format: docs/marker-sets.md).
struct MarkerSet
{
    std::string id; ///< stable key, e.g. "plug-in-gait-full-body" (the file name without ".markerset")
    std::string name; ///< for display, e.g. "Plug-in Gait full body"
    std::string description; ///< one line, may be empty
    std::vector<std::string> markers; ///< the `marker:` labels in file order (without such lines: the links' labels)
    std::vector<LabelPair> links; ///< sticks, in file order
    std::vector<std::string> top; ///< markers highest on a standing body (head), for the vertical axis
    std::vector<std::string> bottom; ///< markers lowest on a standing body (feet)
};

/// Parse a definition. `source` names the text in errors ("plug-in-gait.markerset", a path);
/// `id` becomes MarkerSet::id (when empty, `source` without folders and ".markerset").
/// Errors are ErrorCode::Malformed with Error::line set and a message that starts with `source`.
Result<MarkerSet> parseMarkerSet(std::string_view text, const std::string& source, const std::string& id = {});

/// The sets shipped in resources/markersets, compiled into the library; sorted by id.
const std::vector<MarkerSet>& builtinMarkerSets();

/// A marker set's labels resolved against one trial.
struct MarkerSetMatch
{
    std::size_t setIndex = 0; ///< into the `sets` given to matchMarkerSet
    std::string setId;
    std::string setName;
    int matchedMarkers = 0; ///< set markers found in the trial
    int setMarkers = 0; ///< markers the set declares
    /// Sticks whose two ends are both in the trial, as marker indices into Trial::markers (first < second).
    std::vector<std::pair<int, int>> links;
    double fraction() const { return setMarkers > 0 ? static_cast<double>(matchedMarkers) / setMarkers : 0.0; }
};

/// A set matches a trial when at least this share of its markers is found... (Real trials lack a
/// protocol's static-only markers, such as medial knees and ankles: OpenSim walks carry 41 of 49.
/// Other protocols share only a few names: a Plug-in Gait set finds 1-7 of its markers in
/// Motion Analysis, Codamotion or OpenSim files, and Helen Hayes files 10-12 of the 16 lower-body ones,
/// whose sticks then still fit.)
inline constexpr double kMarkerSetMinFraction = 0.6;
/// ...and at least this many of them (so a set of a few markers does not match by chance).
inline constexpr int kMarkerSetMinMarkers = 4;

/// Index of the trial's marker for `name`: Trial::findMarkerByName (exact label, or the one label
/// whose part after a "subject:" prefix equals it), else the same rules ignoring ASCII case; -1 if none.
int findSceneMarker(const Trial& trial, const std::string& name);

/// `set` resolved against `trial` whatever share of it is found (for a set the user picks by hand);
/// setIndex is 0.
MarkerSetMatch resolveMarkerSet(const MarkerSet& set, const Trial& trial);

/// The set that fits the trial best: among the sets that match (kMarkerSetMinFraction and
/// kMarkerSetMinMarkers), the one with the most markers found, then the highest share found,
/// then the earliest in `sets`. Nothing when no set matches: the view then shows points only.
std::optional<MarkerSetMatch> matchMarkerSet(const std::vector<MarkerSet>& sets, const Trial& trial);

/// The user's changes to a set's sticks, by label (as the editor keeps them in its settings).
struct LinkEdits
{
    std::vector<LabelPair> added;
    std::vector<LabelPair> removed;
};

/// The links of `match` (may be empty: points only) with the edits applied, as marker index pairs:
/// removed pairs go (either order), added pairs whose labels both resolve (findSceneMarker) come in
/// unless already there; edits naming markers the trial lacks are ignored. Sorted, no duplicates.
std::vector<std::pair<int, int>> applyLinkEdits(
    const std::optional<MarkerSetMatch>& match, const LinkEdits& edits, const Trial& trial);

} // namespace trajfill
