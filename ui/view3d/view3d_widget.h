// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "view3d/orbit_camera.h"
#include "view3d/scene_frame.h"
#include "view3d/scene_renderer.h"

#include <QImage>
#include <QPoint>
#include <QPointer>
#include <QWidget>

#include <optional>
#include <vector>

namespace trajfill::ui {

class Document;
class FillController;

/// The trial's points at the current frame in 3D, drawn with QPainter (see docs/3d-view.md).
/// Reads Document::trial() at each paint (no copy), the fill preview from the FillController.
///
/// Mouse: left-drag orbits, right- or middle-drag pans, the wheel zooms, a click selects the
/// marker under it (markerClicked), Ctrl+click asks to add or remove the stick from the
/// selected marker to the one clicked (linkToggleRequested). Keys: F fits the whole trial, Shift+F the current frame,
/// 1 / 2 / 3 front / side / top view, Left / Right one frame (Shift: 10), Home / End, Space
/// asks to play or pause (playPauseRequested).
class View3DWidget : public QWidget
{
    Q_OBJECT
public:
    /// Pick radius of a click or hover, in pixels.
    static constexpr double kPickRadius = 12.0;

    View3DWidget(Document* document, FillController* fill, QWidget* parent = nullptr);

    qint64 currentFrame() const { return m_frame; }
    int selectedMarker() const { return m_selected; }
    int hoveredMarker() const { return m_hover; }

    /// Sticks between markers (indices into Trial::markers).
    void setLinks(std::vector<view3d::Link> links);
    const std::vector<view3d::Link>& links() const { return m_links; }
    void setUpAxis(view3d::UpAxis axis);
    view3d::UpAxis upAxis() const { return m_renderer.camera().upAxis(); }
    /// Model outputs and virtual points (hidden by default).
    void setShowComputed(bool show);
    bool showComputed() const { return m_filter.showComputed; }
    /// Frames of trail each side of the current frame (0 = none).
    void setTrailHalfWindow(qint64 frames);
    qint64 trailHalfWindow() const { return m_trailHalfWindow; }
    /// Keep the selected marker at the centre while the frame changes.
    void setFollowSelected(bool follow);
    bool followSelected() const { return m_follow; }

    /// Fit every shown point of the whole trial (F).
    void fitAll();
    /// Fit what the current frame draws: its points and the selected marker's trail (Shift+F).
    void fitFrame();
    void setPreset(view3d::PresetView view);
    /// The camera; its viewport is the widget's size (also before the widget is shown).
    view3d::OrbitCamera& camera() { return cam(); }
    const view3d::OrbitCamera& camera() const { return cam(); }

    /// Where `marker` is drawn at the current frame in widget pixels; nullopt when not drawn.
    std::optional<QPointF> projectedPosition(int marker) const;
    /// The marker drawn nearest `pos` within kPickRadius, or -1.
    int markerAt(QPointF pos) const;
    /// The current frame rendered offscreen at this size (the widget's camera, its viewport
    /// set to `size`).
    QImage renderImage(QSize size);
    /// Draw the current frame into any painter (benchmark, screenshots).
    void renderTo(QPainter& painter, QSize size);

    QSize sizeHint() const override { return { 640, 480 }; }
    QSize minimumSizeHint() const override { return { 160, 120 }; }

public slots:
    /// Clamped to the trial; emits currentFrameChanged when the frame changes.
    void setCurrentFrame(qint64 frame);
    void setSelectedMarker(int marker);

signals:
    void currentFrameChanged(qint64 frame);
    void markerClicked(int marker);
    void playPauseRequested();
    /// Ctrl+click on marker `b` while `a` is selected: add or remove the stick a-b.
    void linkToggleRequested(int a, int b);
    void hoveredMarkerChanged(int marker);

protected:
    bool event(QEvent* event) override;
    void paintEvent(QPaintEvent* event) override;
    void resizeEvent(QResizeEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;
    void leaveEvent(QEvent* event) override;

private:
    /// The trial's frame rate, units or first frame changed (Document::propertiesChanged).
    void onPropertiesChanged();
    void onMarkersReset();
    void onTrajectoryChanged();
    view3d::SceneInput sceneInput() const;
    const FillOutcome* preview() const;
    void updateFloor();
    void followNow();
    void setHover(int marker);
    view3d::OrbitCamera& cam() const;

    // Guarded: a view outliving its document (window teardown order) draws nothing.
    QPointer<Document> m_document;
    QPointer<FillController> m_fill;
    mutable view3d::SceneRenderer m_renderer; ///< mutable: the camera follows the widget's size
    view3d::FillIndex m_fills;
    std::vector<view3d::Link> m_links;
    view3d::PointFilter m_filter;
    qint64 m_frame = 0;
    int m_selected = -1;
    int m_hover = -1;
    qint64 m_trailHalfWindow = 80;
    bool m_follow = false;
    /// Refit when the widget is resized until the user moves the camera (a trial opened in a
    /// dock not yet laid out is fitted again at its real size).
    bool m_autoFit = true;

    // Mouse gesture in progress.
    Qt::MouseButton m_dragButton = Qt::NoButton;
    QPoint m_pressPos, m_lastPos;
    bool m_dragged = false;
};

} // namespace trajfill::ui
