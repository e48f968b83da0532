// SPDX-License-Identifier: GPL-3.0-or-later
#include "view3d/scene_renderer.h"

#include <trajfill/model/trial.h>

#include <QCoreApplication>
#include <QFontMetrics>
#include <QPainter>
#include <QPainterPath>
#include <QPolygonF>

#include <algorithm>
#include <cmath>

namespace trajfill::ui::view3d {

namespace {

constexpr float kMinRadiusPx = 3.0F;
constexpr float kMaxRadiusPx = 11.0F;
constexpr int kMaxGridLines = 80;

QColor mix(const QColor& a, const QColor& b, double t)
{
    const double s = 1.0 - t;
    return QColor::fromRgbF(static_cast<float>(a.redF() * s + b.redF() * t),
        static_cast<float>(a.greenF() * s + b.greenF() * t), static_cast<float>(a.blueF() * s + b.blueF() * t));
}

QColor baseColor(PointRole role)
{
    switch (role) {
    case PointRole::Marker:
    case PointRole::Constant:
    case PointRole::Duplicate: return SceneColors::marker();
    case PointRole::Unlabeled: return SceneColors::unlabeled();
    case PointRole::ModelOutput:
    case PointRole::Virtual: return SceneColors::computed();
    }
    return SceneColors::marker();
}

QPen trailPen(SampleState s)
{
    switch (s) {
    case SampleState::Measured: return QPen(SceneColors::measured(), 2.0);
    case SampleState::Preview: return QPen(SceneColors::preview(), 2.6);
    case SampleState::Filled: return QPen(SceneColors::filled(), 2.0, Qt::DashLine);
    }
    return QPen(SceneColors::measured(), 2.0);
}

} // namespace

void SceneRenderer::setFloor(const Bounds& bounds, float level, float spacing)
{
    m_hasFloor = !bounds.empty && spacing > 0;
    if (!m_hasFloor)
        return;
    const GroundBasis b = groundBasis(m_camera.upAxis());
    // The horizontal extent of the bounds' corners, in (e1, e2).
    float lo1 = 1e30F, hi1 = -1e30F, lo2 = 1e30F, hi2 = -1e30F;
    for (int c = 0; c < 8; ++c) {
        const QVector3D p((c & 1) ? bounds.hi.x() : bounds.lo.x(), (c & 2) ? bounds.hi.y() : bounds.lo.y(),
            (c & 4) ? bounds.hi.z() : bounds.lo.z());
        lo1 = std::min(lo1, QVector3D::dotProduct(p, b.e1));
        hi1 = std::max(hi1, QVector3D::dotProduct(p, b.e1));
        lo2 = std::min(lo2, QVector3D::dotProduct(p, b.e2));
        hi2 = std::max(hi2, QVector3D::dotProduct(p, b.e2));
    }
    // At most kMaxGridLines lines each way: coarser cells for a huge extent.
    float s = spacing;
    while ((hi1 - lo1) / s > kMaxGridLines - 2 || (hi2 - lo2) / s > kMaxGridLines - 2)
        s *= 2.0F;
    m_spacing = s;
    m_gridLo1 = (std::floor(lo1 / s) - 1.0F) * s;
    m_gridHi1 = (std::ceil(hi1 / s) + 1.0F) * s;
    m_gridLo2 = (std::floor(lo2 / s) - 1.0F) * s;
    m_gridHi2 = (std::ceil(hi2 / s) + 1.0F) * s;
    m_floorLevel = level;
}

float SceneRenderer::screenRadius(float depth, float focal) const
{
    const float r = depth > 0 ? focal * m_markerRadius / depth : kMinRadiusPx;
    return std::clamp(r, kMinRadiusPx, kMaxRadiusPx);
}

void SceneRenderer::render(QPainter& p, QSize size, const SceneInput& in)
{
    m_camera.setViewport(QSizeF(size));
    p.fillRect(QRect(QPoint(0, 0), size), SceneColors::background());
    p.setRenderHint(QPainter::Antialiasing, in.antialias);
    const Projector proj(m_camera);
    m_points.clear();
    m_projected.clear();
    if (m_hasFloor)
        drawGrid(p, proj);
    if (in.trial && in.fills && in.frame >= 0 && static_cast<std::size_t>(in.frame) < in.trial->frameCount()) {
        collectScenePoints(*in.trial, in.frame, *in.fills, in.preview, in.filter, m_points);
        projectBackToFront(proj, m_points, m_projected);
        m_pointOfMarker.assign(in.trial->markers.size(), -1);
        for (std::size_t i = 0; i < m_points.size(); ++i)
            m_pointOfMarker[static_cast<std::size_t>(m_points[i].marker)] = static_cast<int>(i);
        drawSticks(p, proj, in);
        drawTrail(p, proj, in);
        drawPoints(p, proj, in);
        if (in.hover >= 0 && in.hover != in.selected)
            drawLabel(p, in, in.hover, false);
        if (in.selected >= 0)
            drawLabel(p, in, in.selected, true);
        if (in.selected >= 0 && in.trailHalfWindow > 0)
            drawLegend(p, size);
        const Trial& t = *in.trial;
        p.setPen(QColor(70, 70, 70));
        p.drawText(QPointF(8, 4 + p.fontMetrics().ascent()),
            QStringLiteral("%1 %2   %3 s")
                .arg(QCoreApplication::translate("SceneRenderer", "frame"))
                .arg(t.toFileFrame(in.frame))
                .arg(t.timeOf(in.frame), 0, 'f', 3));
    } else if (!in.trial) {
        p.setPen(QColor(130, 130, 130));
        p.drawText(
            QRect(QPoint(0, 0), size), Qt::AlignCenter, QCoreApplication::translate("SceneRenderer", "No trial open"));
    }
    drawTriad(p, size);
}

void SceneRenderer::drawGrid(QPainter& p, const Projector& proj) const
{
    const GroundBasis b = groundBasis(m_camera.upAxis());
    const QVector3D lift = m_floorLevel * b.up;
    p.setPen(QPen(SceneColors::grid(), 1.0));
    QPointF pa, pb;
    for (float u = m_gridLo1; u <= m_gridHi1 + 0.5F * m_spacing; u += m_spacing) {
        if (proj.projectSegment(u * b.e1 + m_gridLo2 * b.e2 + lift, u * b.e1 + m_gridHi2 * b.e2 + lift, pa, pb))
            p.drawLine(pa, pb);
    }
    for (float v = m_gridLo2; v <= m_gridHi2 + 0.5F * m_spacing; v += m_spacing) {
        if (proj.projectSegment(m_gridLo1 * b.e1 + v * b.e2 + lift, m_gridHi1 * b.e1 + v * b.e2 + lift, pa, pb))
            p.drawLine(pa, pb);
    }
}

void SceneRenderer::drawTriad(QPainter& p, QSize size) const
{
    // The world axes seen from the camera's direction, in the bottom-left corner.
    const QPointF origin(36, size.height() - 36);
    const float len = 24.0F;
    const QVector3D r = m_camera.right(), u = m_camera.screenUp();
    struct Axis
    {
        QVector3D dir;
        QColor color;
        QString name;
    };
    const Axis axes[3] = { { { 1, 0, 0 }, QColor(210, 40, 40), QStringLiteral("X") },
        { { 0, 1, 0 }, QColor(30, 150, 30), QStringLiteral("Y") },
        { { 0, 0, 1 }, QColor(40, 80, 220), QStringLiteral("Z") } };
    for (const Axis& a : axes) {
        const QPointF tip =
            origin + QPointF(len * QVector3D::dotProduct(a.dir, r), -len * QVector3D::dotProduct(a.dir, u));
        p.setPen(QPen(a.color, 2.0));
        p.drawLine(origin, tip);
        const QPointF d = tip - origin;
        const double n = std::max(1.0, std::hypot(d.x(), d.y()));
        p.drawText(tip + QPointF(8 * d.x() / n - 4, 8 * d.y() / n + 4), a.name);
    }
}

void SceneRenderer::drawLegend(QPainter& p, QSize size) const
{
    // What the trail's colours mean, in the bottom-right corner.
    const QFontMetrics fm = p.fontMetrics();
    struct Entry
    {
        SampleState state;
        QString text;
    };
    const Entry entries[3] = { { SampleState::Measured, QCoreApplication::translate("SceneRenderer", "measured") },
        { SampleState::Preview, QCoreApplication::translate("SceneRenderer", "preview") },
        { SampleState::Filled, QCoreApplication::translate("SceneRenderer", "filled") } };
    int textWidth = 0;
    for (const Entry& e : entries)
        textWidth = std::max(textWidth, fm.horizontalAdvance(e.text));
    const int line = 22, rowH = fm.height() + 2;
    const double x0 = size.width() - 12 - textWidth - line - 6;
    double y = size.height() - 12 - 3 * rowH + 0.5 * rowH;
    for (const Entry& e : entries) {
        p.setPen(trailPen(e.state));
        p.drawLine(QPointF(x0, y), QPointF(x0 + line, y));
        p.setPen(QColor(70, 70, 70));
        p.drawText(QPointF(x0 + line + 6, y + 0.5 * (fm.ascent() - fm.descent())), e.text);
        y += rowH;
    }
}

void SceneRenderer::drawSticks(QPainter& p, const Projector& proj, const SceneInput& in)
{
    if (!in.links || in.links->empty())
        return;
    p.setPen(QPen(SceneColors::stick(), 2.0, Qt::SolidLine, Qt::RoundCap));
    const auto n = static_cast<int>(m_pointOfMarker.size());
    QPointF pa, pb;
    for (const Link& l : *in.links) {
        if (l.first < 0 || l.second < 0 || l.first >= n || l.second >= n)
            continue;
        const int a = m_pointOfMarker[static_cast<std::size_t>(l.first)];
        const int b = m_pointOfMarker[static_cast<std::size_t>(l.second)];
        if (a < 0 || b < 0)
            continue;
        if (proj.projectSegment(
                m_points[static_cast<std::size_t>(a)].pos, m_points[static_cast<std::size_t>(b)].pos, pa, pb))
            p.drawLine(pa, pb);
    }
}

void SceneRenderer::drawTrail(QPainter& p, const Projector& proj, const SceneInput& in)
{
    if (in.selected < 0 || in.trailHalfWindow <= 0)
        return;
    collectTrail(
        *in.trial, static_cast<std::size_t>(in.selected), in.frame, in.trailHalfWindow, *in.fills, in.preview, m_trail);
    // Runs of one state as one polyline, so a dash pattern runs along the path.
    QPolygonF run;
    SampleState runState = SampleState::Measured;
    QPointF lastEnd;
    auto flush = [&] {
        if (run.size() >= 2) {
            p.setPen(trailPen(runState));
            p.drawPolyline(run);
        }
        run.clear();
    };
    for (const TrailSegment& s : m_trail) {
        QPointF a, b;
        if (!proj.projectSegment(s.a, s.b, a, b)) {
            flush();
            continue;
        }
        if (!run.isEmpty() && (s.state != runState || a != lastEnd))
            flush();
        if (run.isEmpty()) {
            runState = s.state;
            run << a;
        }
        run << b;
        lastEnd = b;
    }
    flush();
}

void SceneRenderer::drawPoints(QPainter& p, const Projector& proj, const SceneInput& in)
{
    if (m_projected.empty())
        return;
    const float focal = proj.focalPixels();
    float dmin = m_projected.back().depth, dmax = m_projected.front().depth;
    const float span = std::max(1e-3F, dmax - dmin);
    const QColor bg = SceneColors::background();
    for (const ProjectedPoint& pp : m_projected) {
        const ScenePoint& sp = m_points[static_cast<std::size_t>(pp.index)];
        float r = screenRadius(pp.depth, focal);
        const double far = 0.55 * (pp.depth - dmin) / span; // 0 nearest .. 0.55 farthest
        if (sp.role == PointRole::Unlabeled || sp.role == PointRole::ModelOutput || sp.role == PointRole::Virtual)
            r *= 0.75F;
        switch (sp.state) {
        case SampleState::Preview:
            // Always the fill colour, unshaded: the previewed position must read as the fill.
            p.setPen(QPen(SceneColors::preview().darker(140), 1.0));
            p.setBrush(SceneColors::preview());
            r = std::max(r + 1.5F, 5.0F);
            break;
        case SampleState::Filled:
            p.setPen(QPen(SceneColors::filled(), 2.0, Qt::DashLine));
            p.setBrush(Qt::NoBrush);
            r = std::max(r + 1.0F, 5.0F);
            break;
        case SampleState::Measured: {
            QColor c = mix(baseColor(sp.role), bg, far);
            if (sp.role == PointRole::Unlabeled)
                c = mix(c, bg, 0.35);
            p.setPen(QPen(c.darker(150), 1.0));
            p.setBrush(c);
            break;
        }
        }
        p.drawEllipse(pp.pos, r, r);
        if (sp.marker == in.selected || sp.marker == in.hover) {
            const bool sel = sp.marker == in.selected;
            p.setPen(QPen(sel ? SceneColors::selection() : QColor(40, 40, 40), sel ? 2.5 : 1.2));
            p.setBrush(Qt::NoBrush);
            p.drawEllipse(pp.pos, r + 3.0, r + 3.0);
        }
    }
    p.setBrush(Qt::NoBrush);
}

void SceneRenderer::drawLabel(QPainter& p, const SceneInput& in, int marker, bool strong) const
{
    if (marker < 0 || static_cast<std::size_t>(marker) >= m_pointOfMarker.size())
        return;
    const int i = m_pointOfMarker[static_cast<std::size_t>(marker)];
    if (i < 0)
        return;
    const auto it =
        std::find_if(m_projected.begin(), m_projected.end(), [i](const ProjectedPoint& pp) { return pp.index == i; });
    if (it == m_projected.end())
        return;
    const QString text = QString::fromStdString(in.trial->markers[static_cast<std::size_t>(marker)].label);
    const QFontMetrics fm = p.fontMetrics();
    const QRectF box =
        QRectF(it->pos + QPointF(10, -10 - fm.height()), QSizeF(fm.horizontalAdvance(text) + 8, fm.height() + 2));
    p.setPen(QPen(strong ? SceneColors::selection() : QColor(120, 120, 120), 1.0));
    p.setBrush(QColor(255, 255, 255, 225));
    p.drawRoundedRect(box, 3, 3);
    p.setPen(QColor(20, 20, 20));
    p.drawText(box, Qt::AlignCenter, text);
    p.setBrush(Qt::NoBrush);
}

} // namespace trajfill::ui::view3d
