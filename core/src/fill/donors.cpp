// SPDX-License-Identifier: GPL-3.0-or-later
#include <trajfill/fill/donors.h>

#include <algorithm>
#include <array>
#include <set>
#include <string>

namespace trajfill {
namespace {

std::string trim(std::string s)
{
    while (!s.empty() && (s.back() == ' ' || s.back() == '\0'))
        s.pop_back();
    std::size_t b = 0;
    while (b < s.size() && s[b] == ' ')
        ++b;
    return s.substr(b);
}

/// Labels listed in the C3D POINT group's model-output parameters (character arrays).
std::set<std::string> c3dModelOutputLabels(const Trial& trial)
{
    std::set<std::string> out;
    if (!trial.c3d)
        return out;
    const auto& items = trial.c3d->items;
    std::int8_t pointGroup = 0;
    for (const auto& it : items)
        if (it.isGroup && it.name == "POINT")
            pointGroup = it.groupId;
    if (pointGroup == 0)
        return out;
    static const std::array<const char*, 6> names { "ANGLES", "FORCES", "MOMENTS", "POWERS", "SCALARS", "REACTIONS" };
    for (const auto& it : items) {
        if (it.isGroup || it.groupId != pointGroup || it.type != -1 || it.dims.empty())
            continue;
        if (std::find_if(names.begin(), names.end(), [&](const char* n) { return it.name == n; }) == names.end())
            continue;
        const std::size_t len = it.dims[0];
        if (len == 0)
            continue;
        for (std::size_t off = 0; off + len <= it.data.size(); off += len)
            out.insert(trim(std::string(it.data.begin() + static_cast<std::ptrdiff_t>(off),
                                        it.data.begin() + static_cast<std::ptrdiff_t>(off + len))));
    }
    return out;
}

bool isPigBonePoint(const std::string& label)
{
    static const std::set<std::string> segments { "PEL", "LFE", "RFE", "LTI", "RTI", "LFO", "RFO", "LTO", "RTO",
                                                  "HED", "TRX", "LCL", "RCL", "LHU", "RHU", "LRA", "RRA", "LHN",
                                                  "RHN" };
    if (label.size() != 4)
        return false;
    const char c = label[3];
    return (c == 'O' || c == 'A' || c == 'L' || c == 'P') && segments.count(label.substr(0, 3)) != 0;
}

bool looksLikeModelOutput(const std::string& label)
{
    static const std::array<const char*, 8> parts { "Angle", "Power", "Force", "Moment", "GRF", "CentreOfMass",
                                                    "CenterOfMass", "Reaction" };
    for (const char* p : parts)
        if (label.find(p) != std::string::npos)
            return true;
    return false;
}

/// The label without a Vicon subject prefix ("Subject:LFEO" -> "LFEO").
std::string bare(const std::string& label)
{
    const auto colon = label.rfind(':');
    return colon == std::string::npos ? label : label.substr(colon + 1);
}

} // namespace

bool isModelOutput(const Trial& trial, std::size_t marker)
{
    const std::string label = bare(trial.markers.at(marker).label);
    if (!label.empty() && label[0] == '*')
        return true;
    if (isPigBonePoint(label) || looksLikeModelOutput(label))
        return true;
    const auto listed = c3dModelOutputLabels(trial);
    return listed.count(label) != 0 || listed.count(trial.markers[marker].label) != 0;
}

std::vector<std::size_t> physicalMarkers(const Trial& trial)
{
    const auto listed = c3dModelOutputLabels(trial);
    std::vector<std::size_t> out;
    for (std::size_t m = 0; m < trial.markers.size(); ++m) {
        const std::string label = bare(trial.markers[m].label);
        if ((!label.empty() && label[0] == '*') || isPigBonePoint(label) || looksLikeModelOutput(label)
            || listed.count(trial.markers[m].label) || listed.count(label))
            continue;
        out.push_back(m);
    }
    return out;
}

} // namespace trajfill
