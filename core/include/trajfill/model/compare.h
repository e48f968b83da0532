// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/model/trial.h>

#include <cstddef>
#include <string>
#include <vector>

namespace trajfill {

/// What to compare and how closely. Coordinates match when
/// |a - b| <= absTolerance + relTolerance * max(|a|, |b|).
struct CompareOptions
{
    double absTolerance = 0.0;
    double relTolerance = 0.0;
    bool compareResiduals = true; ///< only when both trials carry residuals
    bool compareAnalog = true;
    bool compareEvents = true;
    bool compareParameters = true; ///< C3D parameter items (both trials must carry C3dMeta)
    bool compareFills = true; ///< Trial::fills provenance records
    /// Parameters expected to change on a write ("GROUP:NAME", or "GROUP:*" for a whole group).
    std::vector<std::string> ignoredParameters { "POINT:DATA_START", "TRAJFILL:*" };
    /// Parameters a C3D writer adds when the original lacks them; their values are the trial's
    /// rate, frame count, units and scale, compared on their own. Listed as notes, not differences.
    std::vector<std::string> addableParameters { "POINT:SCALE", "POINT:RATE", "POINT:FRAMES", "POINT:UNITS",
        "POINT:USED", "POINT:DATA_START", "POINT:LABELS", "POINT:DESCRIPTIONS", "ANALOG:USED", "ANALOG:RATE" };
    std::size_t maxReported = 40; ///< differences listed in full; the rest are only counted
};

struct CompareReport
{
    std::vector<std::string> differences; ///< plain words, e.g. "marker LASI frame 121: x 10.5 vs 10.7"
    std::size_t total = 0; ///< all differences found (may exceed differences.size())
    std::size_t samplesCompared = 0;
    std::vector<std::string> notes; ///< expected changes, e.g. "POINT:SCALE was added"

    bool same() const { return total == 0; }
    /// One paragraph: "identical (N samples)" or the listed differences.
    std::string summary() const;
};

/// Compare two trials: markers (labels, order, descriptions), frame count, rate, first frame,
/// units, every sample's validity and coordinates, residuals, analog channels, events,
/// C3D parameters and fill records. `expected` is the document, `actual` the file read back.
CompareReport compareTrials(const Trial& expected, const Trial& actual, const CompareOptions& options = {});

} // namespace trajfill
