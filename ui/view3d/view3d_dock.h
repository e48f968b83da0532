// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "view3d/orbit_camera.h"
#include "view3d/playback_clock.h"
#include "view3d/scene_frame.h"

#include <trajfill/model/frame_range.h>
#include <trajfill/scene/marker_set.h>

#include <QDockWidget>
#include <QElapsedTimer>
#include <QPointer>
#include <QTimer>

#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

class QAction;
class QComboBox;
class QLabel;
class QSlider;
class QSpinBox;
class QToolBar;

namespace trajfill::ui {

class Document;
class FillController;
class View3DWidget;

/// The 3D view dock (objectName "view3dDock"): the view, and a compact tool bar for time
/// (play/pause, speed 0.1x-4x in real time from Trial::frameRate, loop, frame steps, jump to the
/// selected gap, a frame slider and spin box in the file's numbering) and for what is shown
/// (follow the selected marker, virtual points, trail length).
///
/// Frames are 0-based indices into the trial (as FrameRange). currentFrameChanged is emitted
/// whenever the frame changes (keys, slider, setCurrentFrame), never for the same frame again,
/// so connecting it both ways with another view cannot loop. During playback it is emitted at
/// most kPlaybackReportHz times a second (the view itself shows every frame it can), and the
/// frame playback stopped on is always emitted.
class View3DDock : public QDockWidget
{
    Q_OBJECT
public:
    static constexpr int kPlaybackReportHz = 30;

    View3DDock(Document* document, FillController* fill, QWidget* parent = nullptr);
    ~View3DDock() override;

    View3DWidget* view() const { return m_view; }
    qint64 currentFrame() const;
    int selectedMarker() const;
    bool isPlaying() const { return m_clock.isRunning(); }
    double speed() const { return m_clock.speed(); }
    bool loop() const { return m_clock.loop(); }
    std::optional<std::pair<std::size_t, FrameRange>> selectedGap() const { return m_gap; }

    /// Sticks between markers. On a new trial the dock takes them from the best-matching
    /// built-in marker set (trajfill::matchMarkerSet) with the user's link edits applied.
    void setLinks(std::vector<view3d::Link> links);
    /// Name of the marker set matched to the trial (empty: none, points only).
    QString markerSetName() const { return m_setName; }
    /// Add the stick a-b if absent, else remove it; saved in the settings for the matched set
    /// (Ctrl+click on a marker in the view toggles the stick from the selected marker).
    void toggleLink(int a, int b);
    /// The lab's vertical axis: nullopt = found from the trial ("Auto"), else the user's
    /// choice, remembered for this trial's file in the settings.
    void setUpAxisOverride(std::optional<view3d::UpAxis> axis);
    std::optional<view3d::UpAxis> upAxisOverride() const;
    /// The axis "Auto" stands for on the current trial.
    view3d::UpAxis detectedUpAxis() const { return m_detectedUp; }

public slots:
    void setCurrentFrame(qint64 frame);
    /// Highlight a marker (the marker list's selection); emits nothing.
    void setSelectedMarker(int marker);
    /// The gap selected elsewhere (gap table, trace plot): "Go to gap" jumps to its first frame.
    /// Selects its marker too.
    void setSelectedGap(std::size_t marker, trajfill::FrameRange gap);
    void clearSelectedGap();
    void jumpToSelectedGap();
    void play();
    void pause();
    void togglePlay();
    void stepFrames(int frames);
    /// Clamped to 0.1x-4x.
    void setSpeed(double speed);
    void setLoop(bool loop);

signals:
    void currentFrameChanged(qint64 frame);
    void markerClicked(int marker);
    void playingChanged(bool playing);

private:
    /// The trial's frame rate or first frame changed: the clock and the frame box follow.
    void onPropertiesChanged();
    void buildUi();
    void onMarkersReset();
    void onViewFrameChanged(qint64 frame);
    void onTick();
    void updateTimeControls();
    void updateFrameControls();
    void updatePlayAction();
    void applyUpAxis();
    QString upAxisSettingsKey() const;
    QString linkEditsKey() const;
    void refreshLinks();
    double nowMs() const;

    // Guarded: a view outliving its document (window teardown order) draws nothing.
    QPointer<Document> m_document;
    QPointer<FillController> m_fill;
    View3DWidget* m_view = nullptr;
    QToolBar* m_toolBar = nullptr;
    QAction* m_playAction = nullptr;
    QAction* m_loopAction = nullptr;
    QAction* m_gapAction = nullptr;
    QAction* m_followAction = nullptr;
    QAction* m_computedAction = nullptr;
    QComboBox* m_speedBox = nullptr;
    QComboBox* m_upBox = nullptr;
    QSpinBox* m_trailBox = nullptr;
    QSlider* m_slider = nullptr;
    QSpinBox* m_frameBox = nullptr;
    QLabel* m_timeLabel = nullptr;

    view3d::PlaybackClock m_clock;
    QElapsedTimer m_elapsed;
    QTimer m_timer;
    bool m_ticking = false;
    bool m_syncing = false;
    QElapsedTimer m_reported; ///< since currentFrameChanged was last emitted during playback
    bool m_reportPending = false;
    std::optional<std::pair<std::size_t, FrameRange>> m_gap;
    view3d::UpAxis m_detectedUp = view3d::UpAxis::PlusZ;
    QString m_setId, m_setName;
    std::optional<MarkerSetMatch> m_match;
};

} // namespace trajfill::ui
