// SPDX-License-Identifier: GPL-3.0-or-later
// Draws one frame of the 3D view with QPainter (no OpenGL): floor grid, axis triad, sticks,
// the selected marker's trail, the points back to front, labels.
#pragma once

#include "view3d/orbit_camera.h"
#include "view3d/scene_frame.h"

#include <QColor>
#include <QSize>

#include <cstdint>
#include <vector>

class QPainter;

namespace trajfill {
struct Trial;
struct FillOutcome;
} // namespace trajfill

namespace trajfill::ui::view3d {

/// The colours of the view (the trace plots' colours for measured, preview and filled).
struct SceneColors
{
    static QColor background() { return { 250, 250, 251 }; }
    static QColor marker() { return { 62, 84, 112 }; }
    static QColor unlabeled() { return { 150, 158, 170 }; }
    static QColor computed() { return { 150, 95, 175 }; }
    static QColor measured() { return { 0, 150, 0 }; }
    static QColor preview() { return { 220, 0, 0 }; }
    static QColor filled() { return { 30, 80, 200 }; }
    static QColor stick() { return { 120, 128, 140 }; }
    static QColor selection() { return { 255, 150, 0 }; }
    static QColor grid() { return { 215, 218, 224 }; }
};

/// What one frame shows. The pointers must stay valid for the call to render().
struct SceneInput
{
    const Trial* trial = nullptr;
    std::int64_t frame = 0;
    const FillIndex* fills = nullptr;
    const FillOutcome* preview = nullptr;
    const std::vector<Link>* links = nullptr;
    PointFilter filter;
    int selected = -1;
    int hover = -1;
    std::int64_t trailHalfWindow = 0; ///< frames each side of the current one; 0 = no trail
    bool antialias = true;
};

/// Renders frames and keeps what the last one drew (for picking).
class SceneRenderer
{
public:
    OrbitCamera& camera() { return m_camera; }
    const OrbitCamera& camera() const { return m_camera; }

    /// The floor: the ground plane at `level` along the up axis, a grid of `spacing` over the
    /// horizontal extent of `bounds` (trial units).
    void setFloor(const Bounds& bounds, float level, float spacing);
    /// Marker radius in trial units (drawn size follows depth, within a few pixels' limits).
    void setMarkerRadius(float radius) { m_markerRadius = radius; }

    /// Draw the frame into a painter whose device is `size` pixels. Updates the camera's
    /// viewport, points() and projected().
    void render(QPainter& painter, QSize size, const SceneInput& input);

    /// The points the last render drew and their projection, back to front.
    const std::vector<ScenePoint>& points() const { return m_points; }
    const std::vector<ProjectedPoint>& projected() const { return m_projected; }
    /// The marker drawn nearest `pos` within `radius` pixels in the last render, or -1.
    int pick(QPointF pos, double radius) const { return pickNearest(m_projected, m_points, pos, radius); }
    /// Screen radius of a marker at this depth.
    float screenRadius(float depth, float focal) const;

private:
    void drawGrid(QPainter& p, const Projector& proj) const;
    void drawTriad(QPainter& p, QSize size) const;
    void drawLegend(QPainter& p, QSize size) const;
    void drawSticks(QPainter& p, const Projector& proj, const SceneInput& in);
    void drawTrail(QPainter& p, const Projector& proj, const SceneInput& in);
    void drawPoints(QPainter& p, const Projector& proj, const SceneInput& in);
    void drawLabel(QPainter& p, const SceneInput& in, int marker, bool strong) const;

    OrbitCamera m_camera;
    float m_markerRadius = 8.0F;
    bool m_hasFloor = false;
    float m_floorLevel = 0.0F, m_spacing = 500.0F;
    float m_gridLo1 = 0.0F, m_gridHi1 = 0.0F, m_gridLo2 = 0.0F, m_gridHi2 = 0.0F;
    std::vector<ScenePoint> m_points;
    std::vector<ProjectedPoint> m_projected;
    std::vector<int> m_pointOfMarker; ///< marker -> index into m_points, -1 when not drawn
    std::vector<TrailSegment> m_trail;
};

} // namespace trajfill::ui::view3d
