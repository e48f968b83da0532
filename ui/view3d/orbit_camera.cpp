// SPDX-License-Identifier: GPL-3.0-or-later
#include "view3d/orbit_camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace trajfill::ui::view3d {

namespace {

constexpr float kDegToRad = std::numbers::pi_v<float> / 180.0F;
constexpr float kOrbitDegPerPixel = 0.4F;
constexpr float kMinDistance = 1e-3F;
constexpr float kMaxDistance = 1e9F;
constexpr float kFitMargin = 1.08F;

} // namespace

QVector3D upVector(UpAxis axis)
{
    return groundBasis(axis).up;
}

GroundBasis groundBasis(UpAxis axis)
{
    const QVector3D x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
    switch (axis) {
    case UpAxis::PlusX: return { y, z, x };
    case UpAxis::MinusX: return { y, -z, -x };
    case UpAxis::PlusY: return { z, x, y };
    case UpAxis::MinusY: return { z, -x, -y };
    case UpAxis::PlusZ: return { x, y, z };
    case UpAxis::MinusZ: return { x, -y, -z };
    }
    return { x, y, z };
}

void OrbitCamera::setDistance(float d)
{
    m_distance = std::clamp(d, kMinDistance, kMaxDistance);
}

void OrbitCamera::setAngles(float yawDeg, float pitchDeg)
{
    m_yaw = std::remainder(yawDeg, 360.0F);
    m_pitch = std::clamp(pitchDeg, -kMaxPitchDeg, kMaxPitchDeg);
}

void OrbitCamera::orbit(float dxPixels, float dyPixels)
{
    // Dragging right turns the scene to the right (the eye moves left), dragging down tilts
    // the scene towards the viewer (the eye rises).
    setAngles(m_yaw - dxPixels * kOrbitDegPerPixel, m_pitch + dyPixels * kOrbitDegPerPixel);
}

void OrbitCamera::pan(float dxPixels, float dyPixels)
{
    const float unitsPerPixel = m_distance / std::max(1.0F, focalPixels());
    m_target += (-dxPixels * unitsPerPixel) * right() + (dyPixels * unitsPerPixel) * screenUp();
}

void OrbitCamera::zoom(float factor)
{
    if (factor > 0.0F)
        setDistance(m_distance / factor);
}

void OrbitCamera::setPreset(PresetView view)
{
    switch (view) {
    case PresetView::Front: setAngles(-90.0F, 0.0F); break;
    case PresetView::Side: setAngles(0.0F, 0.0F); break;
    case PresetView::Top: setAngles(-90.0F, 90.0F); break;
    }
}

void OrbitCamera::fitBox(const QVector3D& lo, const QVector3D& hi)
{
    m_target = 0.5F * (lo + hi);
    const float halfV = 0.5F * m_fov * kDegToRad;
    const double aspect = m_viewport.height() > 0 ? m_viewport.width() / m_viewport.height() : 1.0;
    const float tanV = std::tan(halfV);
    const float tanH = tanV * static_cast<float>(aspect);
    // The nearest distance at which every corner of the box projects inside the viewport:
    // a corner at (x, y, z) from the target in camera axes needs |x| <= (d + z) tanH and
    // |y| <= (d + z) tanV.
    const QVector3D r = right(), u = screenUp(), f = forward();
    float d = 1e-3F;
    for (int k = 0; k < 8; ++k) {
        const QVector3D c((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(), (k & 4) ? hi.z() : lo.z());
        const QVector3D v = c - m_target;
        const float x = std::abs(QVector3D::dotProduct(v, r)), y = std::abs(QVector3D::dotProduct(v, u));
        const float z = QVector3D::dotProduct(v, f);
        d = std::max({ d, x / tanH - z, y / tanV - z, 1e-3F - z });
    }
    setDistance(kFitMargin * d);
}

QVector3D OrbitCamera::eye() const
{
    const GroundBasis b = groundBasis(m_axis);
    const float y = m_yaw * kDegToRad, p = m_pitch * kDegToRad;
    const QVector3D dir = std::cos(p) * (std::cos(y) * b.e1 + std::sin(y) * b.e2) + std::sin(p) * b.up;
    return m_target + m_distance * dir;
}

QVector3D OrbitCamera::forward() const
{
    return (m_target - eye()).normalized();
}

QVector3D OrbitCamera::right() const
{
    // From the yaw alone, so it stays defined looking straight down or up.
    const GroundBasis b = groundBasis(m_axis);
    const float y = m_yaw * kDegToRad;
    return -std::sin(y) * b.e1 + std::cos(y) * b.e2;
}

QVector3D OrbitCamera::screenUp() const
{
    return QVector3D::crossProduct(right(), forward()).normalized();
}

float OrbitCamera::focalPixels() const
{
    return 0.5F * static_cast<float>(m_viewport.height()) / std::tan(0.5F * m_fov * kDegToRad);
}

ScreenPoint OrbitCamera::project(const QVector3D& world) const
{
    return Projector(*this).project(world);
}

QVector3D OrbitCamera::unproject(QPointF pos, float depth) const
{
    const float k = depth / focalPixels();
    const auto cx = static_cast<float>(pos.x() - 0.5 * m_viewport.width()) * k;
    const auto cy = static_cast<float>(0.5 * m_viewport.height() - pos.y()) * k;
    return eye() + depth * forward() + cx * right() + cy * screenUp();
}

Projector::Projector(const OrbitCamera& camera)
{
    const QVector3D e = camera.eye(), r = camera.right(), u = camera.screenUp(), f = camera.forward();
    for (int i = 0; i < 3; ++i) {
        m_eye[i] = e[i];
        m_r[i] = r[i];
        m_u[i] = u[i];
        m_f[i] = f[i];
    }
    m_focal = camera.focalPixels();
    m_cx = 0.5F * static_cast<float>(camera.viewport().width());
    m_cy = 0.5F * static_cast<float>(camera.viewport().height());
    m_near = std::max(1e-4F, 1e-3F * camera.distance());
}

bool Projector::projectSegment(const QVector3D& a, const QVector3D& b, QPointF& pa, QPointF& pb) const
{
    const float near = 2.0F * m_near;
    const float da = depthOf(a), db = depthOf(b);
    if (da < near && db < near)
        return false;
    QVector3D ca = a, cb = b;
    if (da < near)
        ca = a + (b - a) * ((near - da) / (db - da));
    else if (db < near)
        cb = b + (a - b) * ((near - db) / (da - db));
    pa = project(ca).pos;
    pb = project(cb).pos;
    return true;
}

} // namespace trajfill::ui::view3d
