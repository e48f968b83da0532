// SPDX-License-Identifier: GPL-3.0-or-later
// What the 3D view shows at one frame, computed from the trial without any widget: the points
// and how each is drawn, the selected marker's trail, their projection, depth order and picking.
#pragma once

#include "view3d/orbit_camera.h"

#include <trajfill/model/frame_range.h>
#include <trajfill/model/point_role.h>

#include <QPointF>
#include <QVector3D>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

namespace trajfill {
struct Trial;
struct FillOutcome;
} // namespace trajfill

namespace trajfill::ui::view3d {

/// Where a drawn position comes from.
enum class SampleState : std::uint8_t {
    Measured, ///< a measured sample
    Preview, ///< the fill preview's sample (not in the trial yet)
    Filled ///< a sample of an applied fill (Trial::fills)
};

/// A link between two markers (indices into Trial::markers), drawn as a stick.
using Link = std::pair<int, int>;

/// The applied fills of each marker (from Trial::fills, matched by label), for per-frame lookup.
/// Built in O(markers + fills); holds no samples.
class FillIndex
{
public:
    void rebuild(const Trial& trial);
    void clear() { m_ranges.clear(); }
    bool isFilled(std::size_t marker, std::int64_t frame) const;
    const std::vector<FrameRange>& ranges(std::size_t marker) const;

private:
    std::vector<std::vector<FrameRange>> m_ranges; ///< per marker, sorted by begin
};

/// Which points are drawn.
struct PointFilter
{
    bool showComputed = false; ///< model outputs and virtual points (hidden by default)
};

/// True when a point of this role is drawn under the filter (Marker, Unlabeled, Constant and
/// Duplicate always; ModelOutput and Virtual only with showComputed).
bool roleShown(PointRole role, const PointFilter& filter);

/// One drawn point at the current frame.
struct ScenePoint
{
    int marker = -1;
    QVector3D pos;
    SampleState state = SampleState::Measured;
    PointRole role = PointRole::Marker;
};

/// The position of `marker` at `frame` as the view draws it: the preview's sample inside the
/// preview (even where the trial has none), else the trial's sample if valid (Filled when an
/// applied fill covers it); nullopt when missing.
std::optional<std::pair<QVector3D, SampleState>> samplePosition(
    const Trial& trial, std::size_t marker, std::int64_t frame, const FillIndex& fills, const FillOutcome* preview);

/// Every point drawn at `frame` (missing ones left out), in marker order. `out` is reused.
void collectScenePoints(const Trial& trial, std::int64_t frame, const FillIndex& fills, const FillOutcome* preview,
    const PointFilter& filter, std::vector<ScenePoint>& out);

/// One segment of a trail, between the marker's positions at two consecutive frames.
struct TrailSegment
{
    QVector3D a, b;
    SampleState state = SampleState::Measured; ///< Preview or Filled when either end is
};

/// The marker's path over frames [frame - halfWindow, frame + halfWindow] (clamped to the
/// trial); a frame without a position breaks the path. `out` is reused.
void collectTrail(const Trial& trial, std::size_t marker, std::int64_t frame, std::int64_t halfWindow,
    const FillIndex& fills, const FillOutcome* preview, std::vector<TrailSegment>& out);

/// Axis-aligned bounds of points.
struct Bounds
{
    QVector3D lo, hi;
    bool empty = true;
    void add(const QVector3D& p);
};

/// Bounds of the shown points over the whole trial, looking at no more than `maxFrames`
/// evenly spaced frames (and the preview), so a 360,000-frame trial costs a few ms.
Bounds trialBounds(
    const Trial& trial, const PointFilter& filter, const FillOutcome* preview, std::size_t maxFrames = 2000);

/// A point projected to the screen, with its index into the points it came from.
struct ProjectedPoint
{
    int index = -1;
    QPointF pos;
    float depth = 0.0F;
};

/// The visible points projected, in back-to-front order (the farthest first: the painter's
/// order). `out` is reused.
void projectBackToFront(
    const Projector& projector, const std::vector<ScenePoint>& points, std::vector<ProjectedPoint>& out);

/// The marker (ScenePoint::marker) whose projection is nearest `pos` within `radiusPixels`;
/// of projections within 1.5 pixels of each other, the one nearest the eye; -1 when none.
int pickNearest(const std::vector<ProjectedPoint>& projected, const std::vector<ScenePoint>& points, QPointF pos,
    double radiusPixels);

} // namespace trajfill::ui::view3d
