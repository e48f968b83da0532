// SPDX-License-Identifier: GPL-3.0-or-later
// The 3D view's camera: an orbit around a target point, independent of any widget.
#pragma once

#include <QPointF>
#include <QSizeF>
#include <QVector3D>

namespace trajfill::ui::view3d {

/// The lab's vertical axis: which world axis points up (towards the ceiling).
enum class UpAxis { PlusX, MinusX, PlusY, MinusY, PlusZ, MinusZ };

/// The unit vector of an up axis.
QVector3D upVector(UpAxis axis);

/// A right-handed horizontal basis (e1, e2) with e1 x e2 = up: for +Z up, e1 = X and e2 = Y;
/// for +Y up, e1 = Z and e2 = X; for +X up, e1 = Y and e2 = Z (negated e2 for a negative axis).
struct GroundBasis
{
    QVector3D e1, e2, up;
};
GroundBasis groundBasis(UpAxis axis);

/// A point on the screen: position in pixels (y down) and its depth along the view direction
/// (world units; larger is farther). `visible` is false behind the camera's near plane.
struct ScreenPoint
{
    QPointF pos;
    float depth = 0.0F;
    bool visible = false;
};

/// Preset views, relative to the up axis: Front looks along +e2 (e1 to the right, up up),
/// Side looks along -e1 (e2 to the right), Top looks down the up axis (e1 right, e2 up the screen).
enum class PresetView { Front, Side, Top };

/// A perspective camera orbiting a target: yaw about the up axis, pitch above the ground plane,
/// distance from the target. The eye is at target + distance * (cos p (cos y e1 + sin y e2) + sin p up).
class OrbitCamera
{
public:
    static constexpr float kDefaultFovDeg = 30.0F; ///< vertical field of view
    static constexpr float kMaxPitchDeg = 90.0F;

    void setUpAxis(UpAxis axis) { m_axis = axis; }
    UpAxis upAxis() const { return m_axis; }
    void setViewport(QSizeF size) { m_viewport = size; }
    QSizeF viewport() const { return m_viewport; }

    QVector3D target() const { return m_target; }
    void setTarget(const QVector3D& target) { m_target = target; }
    float distance() const { return m_distance; }
    void setDistance(float d);
    float yawDeg() const { return m_yaw; }
    float pitchDeg() const { return m_pitch; }
    void setAngles(float yawDeg, float pitchDeg);
    float fovDeg() const { return m_fov; }

    /// Mouse gestures, in pixels: orbit (yaw with dx, pitch with dy), pan (the target follows
    /// the drag so the scene moves with the mouse), zoom (factor > 1 comes closer).
    void orbit(float dxPixels, float dyPixels);
    void pan(float dxPixels, float dyPixels);
    void zoom(float factor);

    void setPreset(PresetView view);
    /// Aim at the box's centre from the current direction, at the nearest distance where every
    /// corner of the box projects inside the viewport, plus a small margin.
    void fitBox(const QVector3D& lo, const QVector3D& hi);
    /// Keep the direction and distance, move the target (follow a marker).
    void follow(const QVector3D& point) { m_target = point; }

    QVector3D eye() const;
    QVector3D forward() const; ///< unit vector from the eye towards the target
    QVector3D right() const; ///< unit screen-right vector
    QVector3D screenUp() const; ///< unit screen-up vector
    /// Pixels per world unit at depth 1 (the focal length in pixels).
    float focalPixels() const;

    ScreenPoint project(const QVector3D& world) const;
    /// The world point on the screen position `pos` at this depth (the inverse of project()).
    QVector3D unproject(QPointF pos, float depth) const;

private:
    UpAxis m_axis = UpAxis::PlusZ;
    QSizeF m_viewport { 800, 600 };
    QVector3D m_target;
    float m_distance = 3000.0F;
    float m_yaw = -60.0F;
    float m_pitch = 20.0F;
    float m_fov = kDefaultFovDeg;
};

/// A camera's view frozen for projecting many points fast (one frame's markers).
class Projector
{
public:
    explicit Projector(const OrbitCamera& camera);
    ScreenPoint project(float x, float y, float z) const
    {
        const float vx = x - m_eye[0], vy = y - m_eye[1], vz = z - m_eye[2];
        const float cz = vx * m_f[0] + vy * m_f[1] + vz * m_f[2];
        ScreenPoint s;
        s.depth = cz;
        if (cz <= m_near)
            return s;
        const float cx = vx * m_r[0] + vy * m_r[1] + vz * m_r[2];
        const float cy = vx * m_u[0] + vy * m_u[1] + vz * m_u[2];
        const float k = m_focal / cz;
        s.pos = QPointF(m_cx + cx * k, m_cy - cy * k);
        s.visible = true;
        return s;
    }
    ScreenPoint project(const QVector3D& p) const { return project(p.x(), p.y(), p.z()); }
    /// The segment a-b clipped to the part in front of the near plane and projected; false
    /// when all of it is behind.
    bool projectSegment(const QVector3D& a, const QVector3D& b, QPointF& pa, QPointF& pb) const;
    float focalPixels() const { return m_focal; }
    /// Depth of a world point along the view direction.
    float depthOf(const QVector3D& p) const
    {
        return (p.x() - m_eye[0]) * m_f[0] + (p.y() - m_eye[1]) * m_f[1] + (p.z() - m_eye[2]) * m_f[2];
    }

private:
    float m_eye[3], m_r[3], m_u[3], m_f[3];
    float m_focal, m_cx, m_cy, m_near;
};

} // namespace trajfill::ui::view3d
