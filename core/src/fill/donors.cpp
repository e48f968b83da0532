// SPDX-License-Identifier: GPL-3.0-or-later
#include <trajfill/fill/donors.h>

namespace trajfill {

bool isModelOutput(const Trial& trial, std::size_t marker)
{
    return trial.markers.at(marker).role != PointRole::Marker;
}

std::vector<std::size_t> physicalMarkers(const Trial& trial)
{
    return donorCandidates(trial);
}

} // namespace trajfill
