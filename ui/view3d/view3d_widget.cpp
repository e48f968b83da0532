// SPDX-License-Identifier: GPL-3.0-or-later
#include "view3d/view3d_widget.h"

#include "document.h"
#include "fill/fill_controller.h"
#include "plot/trace_series.h"

#include <trajfill/model/trial.h>

#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>
#include <limits>

namespace trajfill::ui {

using namespace view3d;

namespace {

constexpr int kClickSlopPixels = 4;
constexpr float kWheelZoomPerStep = 1.15F;
constexpr float kMarkerRadiusMm = 8.0F;
constexpr float kGridSpacingMm = 500.0F;

} // namespace

View3DWidget::View3DWidget(Document* document, FillController* fill, QWidget* parent)
    : QWidget(parent)
    , m_document(document)
    , m_fill(fill)
{
    setObjectName(QStringLiteral("view3d"));
    setFocusPolicy(Qt::StrongFocus);
    setMouseTracking(true);
    setAttribute(Qt::WA_OpaquePaintEvent);
    if (m_document) {
        connect(m_document, &Document::markersReset, this, &View3DWidget::onMarkersReset);
        connect(m_document, &Document::trajectoryChanged, this, &View3DWidget::onTrajectoryChanged);
        connect(m_document, &Document::propertiesChanged, this, &View3DWidget::onPropertiesChanged);
    }
    if (m_fill)
        connect(m_fill, &FillController::previewChanged, this, qOverload<>(&QWidget::update));
    onMarkersReset();
}

OrbitCamera& View3DWidget::cam() const
{
    // A hidden widget gets its resize event only when shown: take the size from the widget.
    OrbitCamera& c = m_renderer.camera();
    c.setViewport(QSizeF(size()));
    return c;
}

void View3DWidget::onMarkersReset()
{
    m_hover = -1;
    const bool moved = m_frame != 0;
    m_frame = 0;
    if (!m_document || !m_document->hasTrial()) {
        m_fills.clear();
        m_selected = -1;
        update();
        return;
    }
    const Trial& t = m_document->trial();
    m_fills.rebuild(t);
    if (m_selected >= static_cast<int>(t.markers.size()))
        m_selected = -1;
    m_links.erase(std::remove_if(m_links.begin(), m_links.end(),
                      [n = static_cast<int>(t.markers.size())](
                          const Link& l) { return l.first < 0 || l.second < 0 || l.first >= n || l.second >= n; }),
        m_links.end());
    m_renderer.setMarkerRadius(static_cast<float>(TraceSeries::mmToUnits(kMarkerRadiusMm, t.units)));
    updateFloor();
    fitAll();
    m_autoFit = true;
    if (moved)
        emit currentFrameChanged(m_frame);
}

void View3DWidget::onPropertiesChanged()
{
    if (!m_document || !m_document->hasTrial())
        return;
    m_renderer.setMarkerRadius(static_cast<float>(TraceSeries::mmToUnits(kMarkerRadiusMm, m_document->trial().units)));
    updateFloor();
    update();
}

void View3DWidget::onTrajectoryChanged()
{
    if (m_document && m_document->hasTrial())
        m_fills.rebuild(m_document->trial());
    update();
}

const FillOutcome* View3DWidget::preview() const
{
    return m_fill ? m_fill->preview() : nullptr;
}

SceneInput View3DWidget::sceneInput() const
{
    SceneInput in;
    if (m_document && m_document->hasTrial()) {
        in.trial = &m_document->trial();
        in.frame = m_frame;
        in.fills = &m_fills;
        in.preview = preview();
    }
    in.links = &m_links;
    in.filter = m_filter;
    in.selected = m_selected;
    in.hover = m_hover;
    in.trailHalfWindow = m_trailHalfWindow;
    return in;
}

void View3DWidget::updateFloor()
{
    if (!m_document || !m_document->hasTrial())
        return;
    const Trial& t = m_document->trial();
    const Bounds b = trialBounds(t, m_filter, preview());
    if (b.empty)
        return;
    const QVector3D up = upVector(upAxis());
    // The floor at 0 along the up axis unless the data go below it.
    float lowest = 1e30F;
    for (int c = 0; c < 8; ++c) {
        const QVector3D p((c & 1) ? b.hi.x() : b.lo.x(), (c & 2) ? b.hi.y() : b.lo.y(), (c & 4) ? b.hi.z() : b.lo.z());
        lowest = std::min(lowest, QVector3D::dotProduct(p, up));
    }
    m_renderer.setFloor(b, std::min(0.0F, lowest), static_cast<float>(TraceSeries::mmToUnits(kGridSpacingMm, t.units)));
}

void View3DWidget::setLinks(std::vector<Link> links)
{
    m_links = std::move(links);
    update();
}

void View3DWidget::setUpAxis(UpAxis axis)
{
    if (axis == upAxis())
        return;
    cam().setUpAxis(axis);
    updateFloor();
    fitAll();
}

void View3DWidget::setShowComputed(bool show)
{
    if (m_filter.showComputed == show)
        return;
    m_filter.showComputed = show;
    if (m_hover >= 0)
        setHover(-1);
    update();
}

void View3DWidget::setTrailHalfWindow(qint64 frames)
{
    m_trailHalfWindow = std::max<qint64>(0, frames);
    update();
}

void View3DWidget::setFollowSelected(bool follow)
{
    m_follow = follow;
    followNow();
    update();
}

void View3DWidget::followNow()
{
    if (!m_follow || m_selected < 0 || !m_document || !m_document->hasTrial())
        return;
    if (const auto s =
            samplePosition(m_document->trial(), static_cast<std::size_t>(m_selected), m_frame, m_fills, preview()))
        cam().follow(s->first);
}

void View3DWidget::fitAll()
{
    if (m_document && m_document->hasTrial()) {
        const Bounds b = trialBounds(m_document->trial(), m_filter, preview());
        if (!b.empty)
            cam().fitBox(b.lo, b.hi);
    }
    update();
}

void View3DWidget::fitFrame()
{
    m_autoFit = false;
    if (m_document && m_document->hasTrial()) {
        std::vector<ScenePoint> pts;
        collectScenePoints(m_document->trial(), m_frame, m_fills, preview(), m_filter, pts);
        Bounds b;
        for (const ScenePoint& p : pts)
            b.add(p.pos);
        // And the selected marker's trail, as drawn.
        if (m_selected >= 0 && m_trailHalfWindow > 0) {
            std::vector<TrailSegment> trail;
            collectTrail(m_document->trial(), static_cast<std::size_t>(m_selected), m_frame, m_trailHalfWindow, m_fills,
                preview(), trail);
            for (const TrailSegment& s : trail) {
                b.add(s.a);
                b.add(s.b);
            }
        }
        if (!b.empty)
            cam().fitBox(b.lo, b.hi);
    }
    update();
}

void View3DWidget::setPreset(PresetView view)
{
    m_autoFit = false;
    cam().setPreset(view);
    update();
}

void View3DWidget::setCurrentFrame(qint64 frame)
{
    const qint64 n = m_document && m_document->hasTrial() ? static_cast<qint64>(m_document->trial().frameCount()) : 0;
    frame = n > 0 ? std::clamp<qint64>(frame, 0, n - 1) : 0;
    if (frame == m_frame)
        return;
    m_frame = frame;
    followNow();
    update();
    emit currentFrameChanged(m_frame);
}

void View3DWidget::setSelectedMarker(int marker)
{
    if (marker == m_selected)
        return;
    m_selected = marker;
    followNow();
    update();
}

std::optional<QPointF> View3DWidget::projectedPosition(int marker) const
{
    if (marker < 0 || !m_document || !m_document->hasTrial())
        return std::nullopt;
    const Trial& t = m_document->trial();
    if (static_cast<std::size_t>(marker) >= t.markers.size()
        || !roleShown(t.markers[static_cast<std::size_t>(marker)].role, m_filter))
        return std::nullopt;
    const auto s = samplePosition(t, static_cast<std::size_t>(marker), m_frame, m_fills, preview());
    if (!s)
        return std::nullopt;
    const ScreenPoint sp = cam().project(s->first);
    if (!sp.visible)
        return std::nullopt;
    return sp.pos;
}

int View3DWidget::markerAt(QPointF pos) const
{
    if (!m_document || !m_document->hasTrial())
        return -1;
    // From the current state (not the last paint), so a click before any paint still picks.
    std::vector<ScenePoint> pts;
    collectScenePoints(m_document->trial(), m_frame, m_fills, preview(), m_filter, pts);
    std::vector<ProjectedPoint> proj;
    projectBackToFront(Projector(cam()), pts, proj);
    return pickNearest(proj, pts, pos, kPickRadius);
}

void View3DWidget::renderTo(QPainter& painter, QSize size)
{
    m_renderer.render(painter, size, sceneInput());
}

QImage View3DWidget::renderImage(QSize size)
{
    QImage image(size, QImage::Format_ARGB32_Premultiplied);
    {
        QPainter p(&image);
        renderTo(p, size);
    }
    cam(); // back to the widget's size
    return image;
}

void View3DWidget::paintEvent(QPaintEvent*)
{
    QPainter p(this);
    renderTo(p, size());
}

void View3DWidget::resizeEvent(QResizeEvent* event)
{
    QWidget::resizeEvent(event);
    cam().setViewport(QSizeF(size()));
    if (m_autoFit)
        fitAll();
}

void View3DWidget::setHover(int marker)
{
    if (marker == m_hover)
        return;
    m_hover = marker;
    if (marker >= 0 && m_document && m_document->hasTrial())
        setToolTip(QString::fromStdString(m_document->trial().markers[static_cast<std::size_t>(marker)].label));
    else
        setToolTip({});
    update();
    emit hoveredMarkerChanged(marker);
}

void View3DWidget::mousePressEvent(QMouseEvent* event)
{
    setFocus(Qt::MouseFocusReason);
    m_dragButton = event->button();
    m_pressPos = m_lastPos = event->position().toPoint();
    m_dragged = false;
    event->accept();
}

void View3DWidget::mouseMoveEvent(QMouseEvent* event)
{
    const QPoint pos = event->position().toPoint();
    if (m_dragButton == Qt::NoButton) {
        setHover(markerAt(pos));
        return;
    }
    if (!m_dragged && (pos - m_pressPos).manhattanLength() < kClickSlopPixels)
        return;
    m_dragged = true;
    m_autoFit = false;
    const QPoint d = pos - m_lastPos;
    m_lastPos = pos;
    OrbitCamera& c = cam();
    if (m_dragButton == Qt::LeftButton)
        c.orbit(static_cast<float>(d.x()), static_cast<float>(d.y()));
    else
        c.pan(static_cast<float>(d.x()), static_cast<float>(d.y()));
    update();
}

void View3DWidget::mouseReleaseEvent(QMouseEvent* event)
{
    const bool click = m_dragButton == Qt::LeftButton && event->button() == Qt::LeftButton && !m_dragged;
    m_dragButton = Qt::NoButton;
    if (!click)
        return;
    const int m = markerAt(event->position());
    if (m < 0)
        return;
    if (event->modifiers().testFlag(Qt::ControlModifier) && m_selected >= 0 && m_selected != m) {
        emit linkToggleRequested(m_selected, m);
        return;
    }
    setSelectedMarker(m);
    emit markerClicked(m);
}

void View3DWidget::wheelEvent(QWheelEvent* event)
{
    const double steps = event->angleDelta().y() / 120.0;
    if (steps != 0.0) {
        m_autoFit = false;
        cam().zoom(std::pow(kWheelZoomPerStep, static_cast<float>(steps)));
        update();
    }
    event->accept();
}

bool View3DWidget::event(QEvent* event)
{
    // The view's keys win over the window's shortcuts (Space applies a fill there, F fits the
    // traces) while the view has the focus.
    if (event->type() == QEvent::ShortcutOverride) {
        auto* key = static_cast<QKeyEvent*>(event);
        const auto mods = key->modifiers() & ~(Qt::ShiftModifier | Qt::KeypadModifier);
        switch (key->key()) {
        case Qt::Key_F:
        case Qt::Key_1:
        case Qt::Key_2:
        case Qt::Key_3:
        case Qt::Key_Left:
        case Qt::Key_Right:
        case Qt::Key_Home:
        case Qt::Key_End:
        case Qt::Key_Space:
            if (mods == Qt::NoModifier) {
                event->accept();
                return true;
            }
            break;
        default: break;
        }
    }
    return QWidget::event(event);
}

void View3DWidget::keyPressEvent(QKeyEvent* event)
{
    const bool shift = event->modifiers().testFlag(Qt::ShiftModifier);
    switch (event->key()) {
    case Qt::Key_F: shift ? fitFrame() : fitAll(); break;
    case Qt::Key_1: setPreset(PresetView::Front); break;
    case Qt::Key_2: setPreset(PresetView::Side); break;
    case Qt::Key_3: setPreset(PresetView::Top); break;
    case Qt::Key_Left: setCurrentFrame(m_frame - (shift ? 10 : 1)); break;
    case Qt::Key_Right: setCurrentFrame(m_frame + (shift ? 10 : 1)); break;
    case Qt::Key_Home: setCurrentFrame(0); break;
    case Qt::Key_End: setCurrentFrame(std::numeric_limits<qint64>::max()); break;
    case Qt::Key_Space: emit playPauseRequested(); break;
    default: QWidget::keyPressEvent(event); return;
    }
    event->accept();
}

void View3DWidget::leaveEvent(QEvent* event)
{
    setHover(-1);
    QWidget::leaveEvent(event);
}

} // namespace trajfill::ui
