// SPDX-License-Identifier: GPL-3.0-or-later
#include <trajfill/model/c3d_meta.h>
#include <trajfill/model/patch.h>
#include <trajfill/model/trajectory.h>
#include <trajfill/model/trial.h>
#include <trajfill/util/result.h>

#include <algorithm>
#include <cassert>
#include <utility>

namespace trajfill {

std::string Error::describe() const
{
    std::string s = message;
    if (offset)
        s += " (at byte " + std::to_string(*offset) + ")";
    else if (line)
        s += " (line " + std::to_string(*line) + ")";
    return s;
}

void Trajectory::resize(std::size_t n, bool withResidual)
{
    x.resize(n, 0.0);
    y.resize(n, 0.0);
    z.resize(n, 0.0);
    valid.resize(n, 0);
    if (withResidual || !residual.empty())
        residual.resize(n, -1.0f);
    if (!cameraMask.empty())
        cameraMask.resize(n, 0);
}

std::size_t Trajectory::validCount() const
{
    return static_cast<std::size_t>(std::count_if(valid.begin(), valid.end(), [](std::uint8_t v) { return v != 0; }));
}

void Trajectory::set(std::int64_t f, double px, double py, double pz)
{
    const auto i = static_cast<std::size_t>(f);
    x[i] = px;
    y[i] = py;
    z[i] = pz;
    valid[i] = 1;
    if (!residual.empty())
        residual[i] = 0.0f;
}

void Trajectory::clear(std::int64_t f)
{
    const auto i = static_cast<std::size_t>(f);
    x[i] = y[i] = z[i] = 0.0;
    valid[i] = 0;
    if (!residual.empty())
        residual[i] = -1.0f;
    if (!cameraMask.empty())
        cameraMask[i] = 0;
}

int Trial::findMarker(const std::string& label) const
{
    for (std::size_t i = 0; i < markers.size(); ++i)
        if (markers[i].label == label)
            return static_cast<int>(i);
    return -1;
}

int Trial::findMarkerByName(const std::string& name) const
{
    if (const int m = findMarker(name); m >= 0)
        return m;
    int found = -1, count = 0;
    for (std::size_t i = 0; i < markers.size(); ++i) {
        const std::string& l = markers[i].label;
        const auto colon = l.rfind(':');
        if (colon != std::string::npos && l.compare(colon + 1, std::string::npos, name) == 0) {
            found = static_cast<int>(i);
            ++count;
        }
    }
    return count == 1 ? found : -1;
}

std::string C3dMeta::processorName() const
{
    switch (processor) {
    case Processor::Intel: return "Intel";
    case Processor::Dec: return "DEC";
    case Processor::Mips: return "MIPS";
    }
    return "unknown";
}

TrajectoryPatch TrajectoryPatch::filled(
    std::size_t marker, FrameRange range, std::vector<double> x, std::vector<double> y, std::vector<double> z)
{
    assert(x.size() == static_cast<std::size_t>(range.size()));
    TrajectoryPatch p;
    p.marker = marker;
    p.range = range;
    p.valid.assign(x.size(), 1);
    p.x = std::move(x);
    p.y = std::move(y);
    p.z = std::move(z);
    return p;
}

void TrajectoryPatch::swapWith(Trial& trial)
{
    Trajectory& t = trial.markers.at(marker).traj;
    const auto b = static_cast<std::size_t>(range.begin);
    const auto n = static_cast<std::size_t>(range.size());
    assert(b + n <= t.frameCount());
    for (std::size_t i = 0; i < n; ++i) {
        std::swap(x[i], t.x[b + i]);
        std::swap(y[i], t.y[b + i]);
        std::swap(z[i], t.z[b + i]);
        std::swap(valid[i], t.valid[b + i]);
    }
    // Residual: a patch made by a fill has none; the first swap stores the trial's residuals
    // and writes 0 (valid) / -1 (missing), the second swap restores them exactly.
    if (t.hasResidual()) {
        if (residual.size() != n) {
            residual.resize(n);
            for (std::size_t i = 0; i < n; ++i)
                residual[i] = t.valid[b + i] ? 0.0f : -1.0f;
        }
        for (std::size_t i = 0; i < n; ++i)
            std::swap(residual[i], t.residual[b + i]);
    }
    if (!t.cameraMask.empty()) {
        if (cameraMask.size() != n)
            cameraMask.assign(n, 0);
        for (std::size_t i = 0; i < n; ++i)
            std::swap(cameraMask[i], t.cameraMask[b + i]);
    }
    if (!recordsApplied) {
        trial.fills.insert(trial.fills.end(), records.begin(), records.end());
        recordsApplied = true;
    } else {
        trial.fills.resize(trial.fills.size() - records.size());
        recordsApplied = false;
    }
}

} // namespace trajfill
