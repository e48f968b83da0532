// SPDX-License-Identifier: GPL-3.0-or-later
#include <trajfill/model/trial.h>
#include <trajfill/scene/marker_set.h>
#include <trajfill/scene/vertical_axis.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <string_view>

namespace trajfill {

std::string VerticalAxis::toString() const
{
    std::string s = sign < 0 ? "-" : "+";
    s += static_cast<char>('X' + axis);
    return s;
}

namespace {

constexpr std::size_t kMaxMarkers = 64; ///< markers used for the ordering score (spread over the trial's list)

std::string upperAfterPrefix(const std::string& label)
{
    std::string_view l = label;
    if (const auto colon = l.rfind(':'); colon != std::string_view::npos)
        l.remove_prefix(colon + 1);
    std::string s(l);
    for (char& c : s)
        c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    return s;
}

bool hasAny(const std::string& s, std::initializer_list<std::string_view> parts)
{
    return std::any_of(parts.begin(), parts.end(), [&](std::string_view p) { return s.find(p) != std::string::npos; });
}

/// A guess of how high on a standing body a marker sits, from its name: 5 head, 4 shoulders and
/// upper trunk, 3 pelvis, 2 thigh and knee, 1 shank and ankle, 0 foot; -1 when the name says nothing.
int heightLevel(const std::string& label)
{
    const std::string s = upperAfterPrefix(label);
    if (hasAny(s, { "HUM" })) // "HeadHum": the humeral head, at the shoulder
        return -1;
    if (hasAny(s, { "HEAD", "FHD", "BHD", "TEMPLE", "THEA", "FHEA", "RHEA", "LHEA", "TETE", "GLAB" }))
        return 5;
    if (hasAny(s, { "TOE", "HEE", "MT1", "MT5", "MTH", "FOOT", "CAL", "MIDFOOT", "SMH", "FMH", "VMH" }))
        return 0;
    if (hasAny(s, { "ANK", "MAL", "SHANK", "TIB", "SH1", "SH2", "SH3", "SH4", "SHN" }))
        return 1;
    if (hasAny(s, { "KNE", "KNEE", "THI", "TH1", "TH2", "TH3", "TH4", "FEM" }))
        return 2;
    if (hasAny(s, { "ASI", "PSI", "SACR", "SACRAL", "PELV" }))
        return 3;
    if (hasAny(s, { "C7", "CLAV", "STRN", "STERN", "SHO", "ACR" }))
        return 4;
    return -1;
}

} // namespace

VerticalAxis detectVerticalAxis(const Trial& trial, const MarkerSet* set, std::size_t maxFrames)
{
    VerticalAxis result;
    const std::size_t frames = trial.frameCount();
    if (frames == 0 || maxFrames == 0)
        return result;

    // Physical markers only: model outputs (angles, forces) and computed points would mislead.
    std::vector<int> markers;
    for (std::size_t i = 0; i < trial.markers.size(); ++i)
        if (trial.markers[i].role == PointRole::Marker && trial.markers[i].traj.frameCount() == frames)
            markers.push_back(static_cast<int>(i));
    if (markers.size() < 2)
        return result;
    if (markers.size() > kMaxMarkers) {
        std::vector<int> picked;
        for (std::size_t k = 0; k < kMaxMarkers; ++k)
            picked.push_back(markers[k * markers.size() / kMaxMarkers]);
        markers = std::move(picked);
    }
    const std::size_t m = markers.size();

    // Height levels: from the set's top/bottom lists when given, else guessed from the names.
    std::vector<int> level(m, -1);
    int minLevel = 99, maxLevel = -1;
    if (set && (!set->top.empty() || !set->bottom.empty())) {
        for (const auto& n : set->top)
            if (const int idx = findSceneMarker(trial, n); idx >= 0)
                for (std::size_t k = 0; k < m; ++k)
                    if (markers[k] == idx)
                        level[k] = 1;
        for (const auto& n : set->bottom)
            if (const int idx = findSceneMarker(trial, n); idx >= 0)
                for (std::size_t k = 0; k < m; ++k)
                    if (markers[k] == idx)
                        level[k] = 0;
    } else {
        for (std::size_t k = 0; k < m; ++k)
            level[k] = heightLevel(trial.markers[static_cast<std::size_t>(markers[k])].label);
    }

    for (const int l : level)
        if (l >= 0) {
            minLevel = std::min(minLevel, l);
            maxLevel = std::max(maxLevel, l);
        }
    const bool namesTell =
        set && (!set->top.empty() || !set->bottom.empty()) ? maxLevel > minLevel : maxLevel - minLevel >= 2;

    const std::size_t nFrames = std::min(frames, maxFrames);
    const std::size_t pairs = m * (m - 1) / 2;
    // Per pair and axis: frames where the first marker was above the second, and below.
    std::vector<std::array<int, 6>> order(pairs, std::array<int, 6> {});
    std::array<std::vector<double>, 3> extent; // per sampled frame: max - min along each axis
    std::array<std::vector<double>, 3> lowest; // per sampled frame: the lowest coordinate along each axis
    std::array<double, 3> levelCov {}; // sum over markers of (level - mean level) * coordinate
    std::array<double, 3> coordSum {};
    std::size_t coordCount = 0;
    std::vector<std::array<double, 3>> pos(m);
    std::vector<char> ok(m);
    int used = 0;
    for (std::size_t s = 0; s < nFrames; ++s) {
        const std::size_t f = nFrames == frames ? s : (s * (frames - 1)) / (nFrames - 1 > 0 ? nFrames - 1 : 1);
        int valid = 0;
        for (std::size_t k = 0; k < m; ++k) {
            const Trajectory& t = trial.markers[static_cast<std::size_t>(markers[k])].traj;
            ok[k] = t.valid[f] != 0 && std::isfinite(t.x[f]) && std::isfinite(t.y[f]) && std::isfinite(t.z[f]);
            if (ok[k]) {
                pos[k] = { t.x[f], t.y[f], t.z[f] };
                ++valid;
            }
        }
        if (valid < 2)
            continue;
        ++used;
        std::array<double, 3> lo { INFINITY, INFINITY, INFINITY }, hi { -INFINITY, -INFINITY, -INFINITY };
        double levelSum = 0;
        int levelCount = 0;
        for (std::size_t k = 0; k < m; ++k) {
            if (!ok[k])
                continue;
            for (int a = 0; a < 3; ++a) {
                lo[a] = std::min(lo[a], pos[k][a]);
                hi[a] = std::max(hi[a], pos[k][a]);
                coordSum[a] += pos[k][a];
            }
            ++coordCount;
            if (level[k] >= 0) {
                levelSum += level[k];
                ++levelCount;
            }
        }
        for (int a = 0; a < 3; ++a) {
            extent[a].push_back(hi[a] - lo[a]);
            lowest[a].push_back(lo[a]);
        }
        if (levelCount >= 2) {
            const double meanLevel = levelSum / levelCount;
            std::array<double, 3> mean {};
            for (std::size_t k = 0; k < m; ++k)
                if (ok[k] && level[k] >= 0)
                    for (int a = 0; a < 3; ++a)
                        mean[a] += pos[k][a] / levelCount;
            for (std::size_t k = 0; k < m; ++k)
                if (ok[k] && level[k] >= 0)
                    for (int a = 0; a < 3; ++a)
                        levelCov[a] += (level[k] - meanLevel) * (pos[k][a] - mean[a]);
        }
        std::size_t p = 0;
        for (std::size_t i = 0; i < m; ++i)
            for (std::size_t j = i + 1; j < m; ++j, ++p) {
                if (!ok[i] || !ok[j])
                    continue;
                for (int a = 0; a < 3; ++a) {
                    const double d = pos[i][a] - pos[j][a];
                    if (d > 0)
                        ++order[p][2 * a];
                    else if (d < 0)
                        ++order[p][2 * a + 1];
                }
            }
    }
    if (used == 0)
        return result;
    result.sampledFrames = used;

    // Consistency of each axis: over the pairs seen together, how strongly each pair keeps one order.
    std::array<double, 3> consistency {};
    for (int a = 0; a < 3; ++a) {
        double sum = 0;
        int n = 0;
        for (const auto& o : order) {
            const int above = o[2 * a], below = o[2 * a + 1];
            if (above + below < 1)
                continue;
            sum += std::abs(above - below) / static_cast<double>(above + below);
            ++n;
        }
        consistency[a] = n > 0 ? sum / n : 0.0;
    }
    std::array<double, 3> medianExtent {};
    for (int a = 0; a < 3; ++a) {
        auto& e = extent[a];
        std::nth_element(e.begin(), e.begin() + static_cast<std::ptrdiff_t>(e.size() / 2), e.end());
        medianExtent[a] = e[e.size() / 2];
    }
    const double maxExtent = std::max({ medianExtent[0], medianExtent[1], medianExtent[2] });
    // The floor: along the vertical the lowest marker (a foot) stays at about the same height while
    // the subject walks or runs; along a horizontal axis it travels with the subject.
    std::array<double, 3> floorSpread {};
    for (int a = 0; a < 3; ++a) {
        auto& l = lowest[a];
        std::sort(l.begin(), l.end());
        const std::size_t q1 = l.size() / 10, q9 = l.size() - 1 - l.size() / 10;
        floorSpread[a] = l[q9] - l[q1];
    }
    std::array<double, 3> score {};
    for (int a = 0; a < 3; ++a) {
        score[a] = consistency[a] * (maxExtent > 0 ? std::sqrt(medianExtent[a] / maxExtent) : 1.0);
        if (maxExtent > 0)
            score[a] /= 1.0 + floorSpread[a] / maxExtent;
    }
    int best = 2;
    for (int a = 0; a < 3; ++a)
        if (score[a] > score[best])
            best = a;
    result.axis = best;
    result.consistency = consistency[best];

    // Sign: head-like markers above foot-like ones when the names tell; else the lab's floor is
    // usually near the origin, so the markers' mean height is positive.
    if (namesTell && levelCov[best] != 0.0) {
        result.sign = levelCov[best] > 0 ? 1 : -1;
        result.fromNames = true;
    } else {
        result.sign = coordSum[best] >= 0 ? 1 : -1;
    }
    (void)coordCount;
    return result;
}

} // namespace trajfill
