// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/model/trial.h>

#include <cstdint>
#include <string>

namespace trajfill {

/// The facts about a trial a reader may have had to assume (a headerless CSV gets 100 Hz, a
/// file without units gets mm) and the user may correct: saved with the trial by every writer
/// (C3D POINT:RATE / POINT:UNITS / header first frame, TRC DataRate / Units, text time column).
struct TrialProperties
{
    double frameRate = 0.0; ///< point frames per second
    std::string units = "mm"; ///< point units label; changing it relabels, it converts no value
    std::int64_t firstFrame = 1; ///< the file's number of frame index 0

    bool operator==(const TrialProperties&) const = default;
};

TrialProperties propertiesOf(const Trial& trial);
/// Set the properties. The analog rate follows the point rate (the samples per frame stay),
/// so analog channels keep their place against the points.
void applyProperties(Trial& trial, const TrialProperties& properties);
/// Why these properties cannot be saved (empty when they can): a rate that is not a finite
/// number in (0, 100000] Hz, units that are empty, longer than 4 characters or not printable
/// ASCII (C3D stores POINT:UNITS as text; "mm", "cm", "m"), a first frame outside
/// [0, 2^31 - 1].
std::string validateProperties(const TrialProperties& properties);

} // namespace trajfill
