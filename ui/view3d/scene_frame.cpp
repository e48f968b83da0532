// SPDX-License-Identifier: GPL-3.0-or-later
#include "view3d/scene_frame.h"

#include <trajfill/fill/fill_method.h>
#include <trajfill/model/trial.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace trajfill::ui::view3d {

namespace {

const std::vector<FrameRange> kNoRanges;

bool inPreview(const FillOutcome* preview, std::size_t marker, std::int64_t frame)
{
    return preview && preview->patch.marker == marker && preview->patch.range.contains(frame);
}

} // namespace

void FillIndex::rebuild(const Trial& trial)
{
    m_ranges.assign(trial.markers.size(), {});
    if (trial.fills.empty())
        return;
    std::unordered_map<std::string, std::size_t> byLabel;
    byLabel.reserve(trial.markers.size());
    for (std::size_t m = 0; m < trial.markers.size(); ++m)
        byLabel.emplace(trial.markers[m].label, m);
    for (const FillRecord& rec : trial.fills) {
        const auto it = byLabel.find(rec.marker);
        if (it != byLabel.end() && !rec.range.empty() && !rec.isEdit())
            m_ranges[it->second].push_back(rec.range);
    }
    for (auto& r : m_ranges)
        std::sort(r.begin(), r.end(), [](const FrameRange& a, const FrameRange& b) { return a.begin < b.begin; });
}

const std::vector<FrameRange>& FillIndex::ranges(std::size_t marker) const
{
    return marker < m_ranges.size() ? m_ranges[marker] : kNoRanges;
}

bool FillIndex::isFilled(std::size_t marker, std::int64_t frame) const
{
    // Few fills per marker: a linear scan is fine.
    for (const FrameRange& r : ranges(marker)) {
        if (r.begin > frame)
            break;
        if (r.contains(frame))
            return true;
    }
    return false;
}

bool roleShown(PointRole role, const PointFilter& filter)
{
    return filter.showComputed || (role != PointRole::ModelOutput && role != PointRole::Virtual);
}

std::optional<std::pair<QVector3D, SampleState>> samplePosition(
    const Trial& trial, std::size_t marker, std::int64_t frame, const FillIndex& fills, const FillOutcome* preview)
{
    if (marker >= trial.markers.size() || frame < 0)
        return std::nullopt;
    if (inPreview(preview, marker, frame)) {
        const auto i = static_cast<std::size_t>(frame - preview->patch.range.begin);
        const TrajectoryPatch& p = preview->patch;
        if (i < p.x.size() && i < p.y.size() && i < p.z.size() && (i >= p.valid.size() || p.valid[i]))
            return std::make_pair(
                QVector3D(static_cast<float>(p.x[i]), static_cast<float>(p.y[i]), static_cast<float>(p.z[i])),
                SampleState::Preview);
    }
    const Trajectory& t = trial.markers[marker].traj;
    const auto f = static_cast<std::size_t>(frame);
    if (f >= t.frameCount() || !t.valid[f])
        return std::nullopt;
    const QVector3D pos(static_cast<float>(t.x[f]), static_cast<float>(t.y[f]), static_cast<float>(t.z[f]));
    return std::make_pair(pos, fills.isFilled(marker, frame) ? SampleState::Filled : SampleState::Measured);
}

void collectScenePoints(const Trial& trial, std::int64_t frame, const FillIndex& fills, const FillOutcome* preview,
    const PointFilter& filter, std::vector<ScenePoint>& out)
{
    out.clear();
    for (std::size_t m = 0; m < trial.markers.size(); ++m) {
        const PointRole role = trial.markers[m].role;
        if (!roleShown(role, filter))
            continue;
        if (const auto s = samplePosition(trial, m, frame, fills, preview))
            out.push_back({ static_cast<int>(m), s->first, s->second, role });
    }
}

void collectTrail(const Trial& trial, std::size_t marker, std::int64_t frame, std::int64_t halfWindow,
    const FillIndex& fills, const FillOutcome* preview, std::vector<TrailSegment>& out)
{
    out.clear();
    if (marker >= trial.markers.size() || halfWindow <= 0)
        return;
    const auto n = static_cast<std::int64_t>(trial.frameCount());
    const std::int64_t lo = std::max<std::int64_t>(0, frame - halfWindow);
    const std::int64_t hi = std::min<std::int64_t>(n - 1, frame + halfWindow);
    std::optional<std::pair<QVector3D, SampleState>> prev;
    for (std::int64_t f = lo; f <= hi; ++f) {
        const auto cur = samplePosition(trial, marker, f, fills, preview);
        if (prev && cur) {
            SampleState s = SampleState::Measured;
            if (prev->second == SampleState::Preview || cur->second == SampleState::Preview)
                s = SampleState::Preview;
            else if (prev->second == SampleState::Filled || cur->second == SampleState::Filled)
                s = SampleState::Filled;
            out.push_back({ prev->first, cur->first, s });
        }
        prev = cur;
    }
}

void Bounds::add(const QVector3D& p)
{
    if (empty) {
        lo = hi = p;
        empty = false;
        return;
    }
    for (int i = 0; i < 3; ++i) {
        lo[i] = std::min(lo[i], p[i]);
        hi[i] = std::max(hi[i], p[i]);
    }
}

Bounds trialBounds(const Trial& trial, const PointFilter& filter, const FillOutcome* preview, std::size_t maxFrames)
{
    Bounds b;
    const std::size_t n = trial.frameCount();
    if (n == 0)
        return b;
    const std::size_t step = std::max<std::size_t>(1, n / std::max<std::size_t>(1, maxFrames));
    for (const Marker& mk : trial.markers) {
        if (!roleShown(mk.role, filter))
            continue;
        const Trajectory& t = mk.traj;
        for (std::size_t f = 0; f < t.frameCount(); f += step) {
            if (t.valid[f])
                b.add(QVector3D(static_cast<float>(t.x[f]), static_cast<float>(t.y[f]), static_cast<float>(t.z[f])));
        }
    }
    if (preview) {
        const TrajectoryPatch& p = preview->patch;
        for (std::size_t i = 0; i < p.x.size() && i < p.y.size() && i < p.z.size(); ++i)
            b.add(QVector3D(static_cast<float>(p.x[i]), static_cast<float>(p.y[i]), static_cast<float>(p.z[i])));
    }
    return b;
}

void projectBackToFront(
    const Projector& projector, const std::vector<ScenePoint>& points, std::vector<ProjectedPoint>& out)
{
    out.clear();
    for (std::size_t i = 0; i < points.size(); ++i) {
        const ScreenPoint s = projector.project(points[i].pos);
        if (s.visible)
            out.push_back({ static_cast<int>(i), s.pos, s.depth });
    }
    std::sort(out.begin(), out.end(), [](const ProjectedPoint& a, const ProjectedPoint& b) {
        return a.depth > b.depth || (a.depth == b.depth && a.index < b.index);
    });
}

int pickNearest(const std::vector<ProjectedPoint>& projected, const std::vector<ScenePoint>& points, QPointF pos,
    double radiusPixels)
{
    // Projections closer together than this count as one spot: the one nearest the eye (drawn
    // on top) wins.
    constexpr double kSameSpotPixels = 1.5;
    int best = -1;
    double bestD = 0.0;
    float bestDepth = 0.0F;
    for (const ProjectedPoint& p : projected) {
        const double d = std::hypot(p.pos.x() - pos.x(), p.pos.y() - pos.y());
        if (d > radiusPixels)
            continue;
        const bool better =
            best < 0 || d < bestD - kSameSpotPixels || (std::abs(d - bestD) <= kSameSpotPixels && p.depth < bestDepth);
        if (better) {
            best = p.index;
            bestD = d;
            bestDepth = p.depth;
        }
    }
    return best >= 0 && static_cast<std::size_t>(best) < points.size() ? points[static_cast<std::size_t>(best)].marker
                                                                       : -1;
}

} // namespace trajfill::ui::view3d
