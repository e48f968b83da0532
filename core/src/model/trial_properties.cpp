// SPDX-License-Identifier: GPL-3.0-or-later
#include <trajfill/model/trial_properties.h>

#include <cmath>
#include <limits>

namespace trajfill {

TrialProperties propertiesOf(const Trial& trial)
{
    return { trial.frameRate, trial.units, trial.firstFrame };
}

void applyProperties(Trial& trial, const TrialProperties& p)
{
    trial.frameRate = p.frameRate;
    trial.units = p.units;
    trial.firstFrame = p.firstFrame;
    if (trial.analog.samplesPerFrame > 0 && trial.analog.rate > 0)
        trial.analog.rate = p.frameRate * trial.analog.samplesPerFrame;
}

std::string validateProperties(const TrialProperties& p)
{
    if (!std::isfinite(p.frameRate) || p.frameRate <= 0.0 || p.frameRate > 100000.0)
        return "the frame rate must be more than 0 and at most 100000 Hz";
    if (p.units.empty() || p.units.size() > 4)
        return "the units must be 1 to 4 characters (mm, cm, m)";
    for (const char c : p.units)
        if (c <= ' ' || c > '~')
            return "the units must be printable characters without spaces";
    if (p.firstFrame < 0 || p.firstFrame > std::numeric_limits<std::int32_t>::max())
        return "the first frame must be between 0 and 2147483647";
    return {};
}

} // namespace trajfill
