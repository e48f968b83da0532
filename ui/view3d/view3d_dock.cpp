// SPDX-License-Identifier: GPL-3.0-or-later
#include "view3d/view3d_dock.h"

#include "document.h"
#include "fill/fill_controller.h"
#include "view3d/view3d_widget.h"

#include <trajfill/model/trial.h>
#include <trajfill/scene/marker_set.h>
#include <trajfill/scene/vertical_axis.h>

#include <QAction>
#include <QComboBox>
#include <QCryptographicHash>
#include <QHBoxLayout>
#include <QLabel>
#include <QSettings>
#include <QSignalBlocker>
#include <QSlider>
#include <QSpinBox>
#include <QStyle>
#include <QToolBar>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

namespace trajfill::ui {

using namespace view3d;

namespace {

constexpr double kSpeeds[] = { 0.1, 0.25, 0.5, 1.0, 2.0, 4.0 };
constexpr int kMinTickMs = 8;
constexpr int kMaxTickMs = 50;

struct UpChoice
{
    const char* text;
    int axis; ///< UpAxis, or -1 for Auto
};
constexpr UpChoice kUpChoices[] = { { QT_TRANSLATE_NOOP("View3DDock", "Up: auto"), -1 },
    { QT_TRANSLATE_NOOP("View3DDock", "Up: +Z"), int(UpAxis::PlusZ) },
    { QT_TRANSLATE_NOOP("View3DDock", "Up: +Y"), int(UpAxis::PlusY) },
    { QT_TRANSLATE_NOOP("View3DDock", "Up: +X"), int(UpAxis::PlusX) },
    { QT_TRANSLATE_NOOP("View3DDock", "Up: -Z"), int(UpAxis::MinusZ) },
    { QT_TRANSLATE_NOOP("View3DDock", "Up: -Y"), int(UpAxis::MinusY) },
    { QT_TRANSLATE_NOOP("View3DDock", "Up: -X"), int(UpAxis::MinusX) } };

QString settingsKey(const char* name)
{
    return QStringLiteral("view3d/") + QLatin1String(name);
}

} // namespace

View3DDock::View3DDock(Document* document, FillController* fill, QWidget* parent)
    : QDockWidget(tr("3D View"), parent)
    , m_document(document)
    , m_fill(fill)
{
    setObjectName(QStringLiteral("view3dDock"));
    m_elapsed.start();
    m_timer.setTimerType(Qt::PreciseTimer);
    connect(&m_timer, &QTimer::timeout, this, &View3DDock::onTick);
    buildUi();
    if (m_document) {
        connect(m_document, &Document::markersReset, this, &View3DDock::onMarkersReset);
        connect(m_document, &Document::propertiesChanged, this, &View3DDock::onPropertiesChanged);
    }
    onMarkersReset();
}

View3DDock::~View3DDock()
{
    QSettings s;
    s.setValue(settingsKey("speed"), m_clock.speed());
    s.setValue(settingsKey("loop"), m_clock.loop());
    s.setValue(settingsKey("trail"), m_trailBox->value());
    s.setValue(settingsKey("follow"), m_followAction->isChecked());
    s.setValue(settingsKey("showComputed"), m_computedAction->isChecked());
}

void View3DDock::buildUi()
{
    auto* body = new QWidget(this);
    auto* layout = new QVBoxLayout(body);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->setSpacing(2);

    m_view = new View3DWidget(m_document, m_fill, body);
    connect(m_view, &View3DWidget::currentFrameChanged, this, &View3DDock::onViewFrameChanged);
    connect(m_view, &View3DWidget::markerClicked, this, &View3DDock::markerClicked);
    connect(m_view, &View3DWidget::playPauseRequested, this, &View3DDock::togglePlay);
    connect(m_view, &View3DWidget::linkToggleRequested, this, &View3DDock::toggleLink);

    const QSettings settings;
    m_toolBar = new QToolBar(body);
    m_toolBar->setObjectName(QStringLiteral("view3dToolBar"));
    m_toolBar->setIconSize(QSize(16, 16));
    m_toolBar->setToolButtonStyle(Qt::ToolButtonIconOnly);
    QStyle* st = style();

    QAction* back = m_toolBar->addAction(st->standardIcon(QStyle::SP_MediaSeekBackward), tr("Previous frame"));
    back->setObjectName(QStringLiteral("view3dStepBack"));
    back->setToolTip(tr("Previous frame (Left in the view)"));
    connect(back, &QAction::triggered, this, [this] { stepFrames(-1); });

    m_playAction = m_toolBar->addAction(st->standardIcon(QStyle::SP_MediaPlay), tr("Play"));
    m_playAction->setObjectName(QStringLiteral("view3dPlay"));
    m_playAction->setCheckable(true);
    connect(m_playAction, &QAction::triggered, this, [this](bool on) { on ? play() : pause(); });

    QAction* fwd = m_toolBar->addAction(st->standardIcon(QStyle::SP_MediaSeekForward), tr("Next frame"));
    fwd->setObjectName(QStringLiteral("view3dStepForward"));
    fwd->setToolTip(tr("Next frame (Right in the view)"));
    connect(fwd, &QAction::triggered, this, [this] { stepFrames(1); });

    m_speedBox = new QComboBox(m_toolBar);
    m_speedBox->setObjectName(QStringLiteral("view3dSpeed"));
    m_speedBox->setToolTip(tr("Playback speed (real time from the trial's frame rate)"));
    for (double v : kSpeeds)
        m_speedBox->addItem(QStringLiteral("%1x").arg(v), v);
    m_toolBar->addWidget(m_speedBox);
    connect(m_speedBox, &QComboBox::currentIndexChanged, this,
        [this](int i) { setSpeed(m_speedBox->itemData(i).toDouble()); });

    m_loopAction = m_toolBar->addAction(tr("Loop"));
    m_loopAction->setObjectName(QStringLiteral("view3dLoop"));
    m_loopAction->setCheckable(true);
    m_loopAction->setToolTip(tr("Start again at the first frame after the last"));
    connect(m_loopAction, &QAction::toggled, this, &View3DDock::setLoop);

    m_toolBar->addSeparator();
    m_gapAction = m_toolBar->addAction(tr("Gap"));
    m_gapAction->setObjectName(QStringLiteral("view3dJumpToGap"));
    m_gapAction->setToolTip(tr("Go to the first frame of the selected gap"));
    connect(m_gapAction, &QAction::triggered, this, &View3DDock::jumpToSelectedGap);

    m_followAction = m_toolBar->addAction(tr("Follow"));
    m_followAction->setObjectName(QStringLiteral("view3dFollow"));
    m_followAction->setCheckable(true);
    m_followAction->setToolTip(tr("Keep the selected marker at the centre of the view"));
    connect(m_followAction, &QAction::toggled, m_view, &View3DWidget::setFollowSelected);

    m_computedAction = m_toolBar->addAction(tr("Virtual"));
    m_computedAction->setObjectName(QStringLiteral("view3dShowComputed"));
    m_computedAction->setCheckable(true);
    m_computedAction->setToolTip(tr("Show model outputs and virtual points (joint centres, ...)"));
    connect(m_computedAction, &QAction::toggled, m_view, &View3DWidget::setShowComputed);

    m_upBox = new QComboBox(m_toolBar);
    m_upBox->setObjectName(QStringLiteral("view3dUpAxis"));
    m_upBox->setToolTip(
        tr("The lab's vertical axis: found from the data (auto) or chosen; a choice is remembered for this file"));
    for (const UpChoice& c : kUpChoices)
        m_upBox->addItem(tr(c.text), c.axis);
    m_toolBar->addWidget(m_upBox);
    connect(m_upBox, &QComboBox::currentIndexChanged, this, [this](int i) {
        const int axis = m_upBox->itemData(i).toInt();
        setUpAxisOverride(axis < 0 ? std::nullopt : std::optional<UpAxis>(static_cast<UpAxis>(axis)));
    });

    auto* trailLabel = new QLabel(tr("Trail \u00b1"), m_toolBar);
    m_toolBar->addWidget(trailLabel);
    m_trailBox = new QSpinBox(m_toolBar);
    m_trailBox->setObjectName(QStringLiteral("view3dTrail"));
    m_trailBox->setRange(0, 100000);
    m_trailBox->setSingleStep(10);
    m_trailBox->setSuffix(tr(" fr"));
    m_trailBox->setToolTip(
        tr("Frames of the selected marker's path shown before and after the current frame (0: none)"));
    m_toolBar->addWidget(m_trailBox);
    connect(m_trailBox, &QSpinBox::valueChanged, m_view, [this](int v) { m_view->setTrailHalfWindow(v); });

    auto* timeRow = new QHBoxLayout;
    timeRow->setContentsMargins(4, 0, 4, 2);
    m_slider = new QSlider(Qt::Horizontal, body);
    m_slider->setObjectName(QStringLiteral("view3dFrameSlider"));
    m_slider->setFocusPolicy(Qt::ClickFocus);
    m_frameBox = new QSpinBox(body);
    m_frameBox->setObjectName(QStringLiteral("view3dFrameBox"));
    m_frameBox->setToolTip(tr("Current frame, in the file's numbering"));
    m_frameBox->setKeyboardTracking(false);
    m_timeLabel = new QLabel(body);
    m_timeLabel->setMinimumWidth(m_timeLabel->fontMetrics().horizontalAdvance(QStringLiteral("0000.000 s")));
    timeRow->addWidget(m_slider, 1);
    timeRow->addWidget(m_frameBox);
    timeRow->addWidget(m_timeLabel);
    connect(m_slider, &QSlider::valueChanged, this, [this](int v) {
        if (!m_syncing)
            setCurrentFrame(v);
    });
    connect(m_frameBox, &QSpinBox::valueChanged, this, [this](int v) {
        if (!m_syncing && m_document && m_document->hasTrial())
            setCurrentFrame(m_document->trial().toIndex(v));
    });

    layout->addWidget(m_toolBar);
    layout->addWidget(m_view, 1);
    layout->addLayout(timeRow);
    setWidget(body);

    // Remembered choices.
    const double speed = settings.value(settingsKey("speed"), 1.0).toDouble();
    const auto it = std::min_element(std::begin(kSpeeds), std::end(kSpeeds),
        [speed](double a, double b) { return std::abs(a - speed) < std::abs(b - speed); });
    m_speedBox->setCurrentIndex(static_cast<int>(it - std::begin(kSpeeds)));
    setSpeed(*it);
    m_loopAction->setChecked(settings.value(settingsKey("loop"), true).toBool());
    setLoop(m_loopAction->isChecked());
    m_trailBox->setValue(settings.value(settingsKey("trail"), 80).toInt());
    m_view->setTrailHalfWindow(m_trailBox->value());
    m_followAction->setChecked(settings.value(settingsKey("follow"), false).toBool());
    m_computedAction->setChecked(settings.value(settingsKey("showComputed"), false).toBool());
    m_gapAction->setEnabled(false);
}

double View3DDock::nowMs() const
{
    return static_cast<double>(m_elapsed.nsecsElapsed()) * 1e-6;
}

qint64 View3DDock::currentFrame() const
{
    return m_view->currentFrame();
}

int View3DDock::selectedMarker() const
{
    return m_view->selectedMarker();
}

void View3DDock::setLinks(std::vector<Link> links)
{
    m_view->setLinks(std::move(links));
}

QString View3DDock::linkEditsKey() const
{
    // Per marker set (every trial of a protocol shares the user's sticks); "none" without one.
    return QStringLiteral("view3d/links/") + (m_setId.isEmpty() ? QStringLiteral("none") : m_setId);
}

namespace {

std::vector<LabelPair> readPairs(const QStringList& list)
{
    std::vector<LabelPair> out;
    for (const QString& item : list) {
        const qsizetype bar = item.indexOf(QLatin1Char('|'));
        if (bar > 0)
            out.emplace_back(item.left(bar).toStdString(), item.mid(bar + 1).toStdString());
    }
    return out;
}

QStringList writePairs(const std::vector<LabelPair>& pairs)
{
    QStringList out;
    for (const LabelPair& p : pairs)
        out << QString::fromStdString(p.first) + QLatin1Char('|') + QString::fromStdString(p.second);
    return out;
}

bool samePair(const LabelPair& p, const std::string& a, const std::string& b)
{
    return (p.first == a && p.second == b) || (p.first == b && p.second == a);
}

} // namespace

void View3DDock::refreshLinks()
{
    if (!m_document || !m_document->hasTrial()) {
        m_view->setLinks({});
        return;
    }
    const QSettings s;
    LinkEdits edits;
    edits.added = readPairs(s.value(linkEditsKey() + QStringLiteral("/added")).toStringList());
    edits.removed = readPairs(s.value(linkEditsKey() + QStringLiteral("/removed")).toStringList());
    m_view->setLinks(applyLinkEdits(m_match, edits, m_document->trial()));
}

void View3DDock::toggleLink(int a, int b)
{
    if (!m_document || !m_document->hasTrial() || a == b || a < 0 || b < 0)
        return;
    const Trial& t = m_document->trial();
    const auto n = static_cast<int>(t.markers.size());
    if (a >= n || b >= n)
        return;
    const std::string la = t.markers[static_cast<std::size_t>(a)].label;
    const std::string lb = t.markers[static_cast<std::size_t>(b)].label;
    const auto& links = m_view->links();
    const bool present = std::any_of(links.begin(), links.end(),
        [a, b](const Link& l) { return (l.first == a && l.second == b) || (l.first == b && l.second == a); });
    QSettings s;
    std::vector<LabelPair> added = readPairs(s.value(linkEditsKey() + QStringLiteral("/added")).toStringList());
    std::vector<LabelPair> removed = readPairs(s.value(linkEditsKey() + QStringLiteral("/removed")).toStringList());
    auto drop = [&](std::vector<LabelPair>& v) {
        v.erase(std::remove_if(v.begin(), v.end(), [&](const LabelPair& p) { return samePair(p, la, lb); }), v.end());
    };
    drop(added);
    drop(removed);
    (present ? removed : added).emplace_back(la, lb);
    s.setValue(linkEditsKey() + QStringLiteral("/added"), writePairs(added));
    s.setValue(linkEditsKey() + QStringLiteral("/removed"), writePairs(removed));
    refreshLinks();
}

QString View3DDock::upAxisSettingsKey() const
{
    if (!m_document || m_document->path().isEmpty())
        return {};
    const QByteArray hash = QCryptographicHash::hash(m_document->path().toUtf8(), QCryptographicHash::Sha1).toHex();
    return QStringLiteral("view3d/upAxis/") + QString::fromLatin1(hash.left(16));
}

std::optional<UpAxis> View3DDock::upAxisOverride() const
{
    const int axis = m_upBox->currentData().toInt();
    return axis < 0 ? std::nullopt : std::optional<UpAxis>(static_cast<UpAxis>(axis));
}

void View3DDock::setUpAxisOverride(std::optional<UpAxis> axis)
{
    const int wanted = axis ? static_cast<int>(*axis) : -1;
    {
        const QSignalBlocker block(m_upBox);
        m_upBox->setCurrentIndex(std::max(0, m_upBox->findData(wanted)));
    }
    const QString key = upAxisSettingsKey();
    if (!key.isEmpty()) {
        QSettings s;
        if (axis)
            s.setValue(key, wanted);
        else
            s.remove(key);
    }
    applyUpAxis();
}

void View3DDock::applyUpAxis()
{
    m_view->setUpAxis(upAxisOverride().value_or(m_detectedUp));
}

void View3DDock::onMarkersReset()
{
    pause();
    m_gap.reset();
    m_gapAction->setEnabled(false);
    const bool has = m_document && m_document->hasTrial();
    const Trial* t = has ? &m_document->trial() : nullptr;
    m_clock.setFrameRate(t ? t->frameRate : 0.0);
    m_clock.setFrameCount(t ? static_cast<std::int64_t>(t->frameCount()) : 0);
    m_detectedUp = UpAxis::PlusZ;
    m_match.reset();
    m_setId.clear();
    m_setName.clear();
    if (t && !t->markers.empty()) {
        // Sticks from the marker set the labels match; the up axis from the data (the set's head
        // and foot markers when known). Both sample the trial; neither copies it.
        const std::vector<MarkerSet>& sets = builtinMarkerSets();
        m_match = matchMarkerSet(sets, *t);
        if (m_match) {
            m_setId = QString::fromStdString(m_match->setId);
            m_setName = QString::fromStdString(m_match->setName);
        }
        const MarkerSet* set = m_match && m_match->setIndex < sets.size() ? &sets[m_match->setIndex] : nullptr;
        const VerticalAxis v = detectVerticalAxis(*t, set);
        static constexpr UpAxis kPlus[3] = { UpAxis::PlusX, UpAxis::PlusY, UpAxis::PlusZ };
        static constexpr UpAxis kMinus[3] = { UpAxis::MinusX, UpAxis::MinusY, UpAxis::MinusZ };
        const auto a = static_cast<std::size_t>(std::clamp(v.axis, 0, 2));
        m_detectedUp = v.sign < 0 ? kMinus[a] : kPlus[a];
        m_upBox->setItemText(0, tr("Up: auto (%1)").arg(QString::fromStdString(v.toString())));
    } else {
        m_upBox->setItemText(0, tr("Up: auto"));
    }
    refreshLinks();
    // The user's choice for this file, if any.
    int saved = -1;
    if (const QString key = upAxisSettingsKey(); !key.isEmpty())
        saved = QSettings().value(key, -1).toInt();
    {
        const QSignalBlocker block(m_upBox);
        m_upBox->setCurrentIndex(std::max(0, m_upBox->findData(saved)));
    }
    applyUpAxis();
    updateTimeControls();
}

void View3DDock::onPropertiesChanged()
{
    if (!m_document || !m_document->hasTrial())
        return;
    const bool playing = m_clock.isRunning();
    m_clock.setFrameRate(m_document->trial().frameRate);
    if (playing)
        m_clock.start(m_view->currentFrame(), nowMs());
    updateTimeControls();
}

void View3DDock::updateTimeControls()
{
    const bool has = m_document && m_document->hasTrial() && m_document->trial().frameCount() > 0;
    {
        const QSignalBlocker b1(m_slider), b2(m_frameBox);
        if (has) {
            const Trial& t = m_document->trial();
            const auto last = static_cast<int>(t.frameCount() - 1);
            m_slider->setRange(0, last);
            m_frameBox->setRange(static_cast<int>(t.toFileFrame(0)), static_cast<int>(t.toFileFrame(last)));
        } else {
            m_slider->setRange(0, 0);
            m_frameBox->setRange(0, 0);
            m_timeLabel->clear();
        }
    }
    m_slider->setEnabled(has);
    m_frameBox->setEnabled(has);
    m_playAction->setEnabled(has);
    updateFrameControls();
}

void View3DDock::updateFrameControls()
{
    if (!m_document || !m_document->hasTrial() || m_document->trial().frameCount() == 0)
        return;
    const Trial& t = m_document->trial();
    const qint64 f = m_view->currentFrame();
    const QSignalBlocker b1(m_slider), b2(m_frameBox);
    m_syncing = true;
    m_slider->setValue(static_cast<int>(f));
    m_frameBox->setValue(static_cast<int>(t.toFileFrame(f)));
    m_timeLabel->setText(QStringLiteral("%1 s").arg(t.timeOf(f), 0, 'f', 3));
    m_syncing = false;
}

void View3DDock::onViewFrameChanged(qint64 frame)
{
    // A frame chosen by hand while playing: playback goes on from there.
    if (!m_ticking && m_clock.isRunning())
        m_clock.start(frame, nowMs());
    updateFrameControls();
    // During playback other views hear of the frame at most kPlaybackReportHz times a second
    // (a trace plot's replot can cost more than a frame); the last frame is told on pause.
    if (m_ticking && m_reported.isValid() && m_reported.elapsed() < 1000 / kPlaybackReportHz) {
        m_reportPending = true;
        return;
    }
    m_reportPending = false;
    m_reported.start();
    emit currentFrameChanged(frame);
}

void View3DDock::setCurrentFrame(qint64 frame)
{
    m_view->setCurrentFrame(frame);
}

void View3DDock::setSelectedMarker(int marker)
{
    m_view->setSelectedMarker(marker);
}

void View3DDock::setSelectedGap(std::size_t marker, FrameRange gap)
{
    m_gap = std::make_pair(marker, gap);
    m_gapAction->setEnabled(true);
    m_view->setSelectedMarker(static_cast<int>(marker));
}

void View3DDock::clearSelectedGap()
{
    m_gap.reset();
    m_gapAction->setEnabled(false);
}

void View3DDock::jumpToSelectedGap()
{
    if (!m_gap)
        return;
    pause();
    m_view->setSelectedMarker(static_cast<int>(m_gap->first));
    setCurrentFrame(m_gap->second.begin);
}

void View3DDock::play()
{
    if (m_clock.isRunning() || m_clock.frameCount() <= 1) {
        updatePlayAction();
        return;
    }
    m_clock.start(m_view->currentFrame(), nowMs());
    const double perFrameMs = 1000.0 / (m_clock.frameRate() * m_clock.speed());
    m_timer.start(std::clamp(static_cast<int>(perFrameMs), kMinTickMs, kMaxTickMs));
    updatePlayAction();
    emit playingChanged(true);
    onTick();
}

void View3DDock::pause()
{
    const bool was = m_clock.isRunning() || m_timer.isActive();
    m_clock.stop();
    m_timer.stop();
    if (m_reportPending) {
        m_reportPending = false;
        emit currentFrameChanged(m_view->currentFrame());
    }
    updatePlayAction();
    if (was)
        emit playingChanged(false);
}

void View3DDock::togglePlay()
{
    isPlaying() ? pause() : play();
}

void View3DDock::onTick()
{
    if (!m_clock.isRunning()) {
        pause();
        return;
    }
    const std::int64_t f = m_clock.frameAt(nowMs());
    m_ticking = true;
    m_view->setCurrentFrame(f);
    m_ticking = false;
    if (!m_clock.isRunning())
        pause();
}

void View3DDock::stepFrames(int frames)
{
    pause();
    setCurrentFrame(m_view->currentFrame() + frames);
}

void View3DDock::setSpeed(double speed)
{
    m_clock.setSpeed(speed, nowMs());
    if (m_timer.isActive()) {
        const double perFrameMs = 1000.0 / (m_clock.frameRate() * m_clock.speed());
        m_timer.setInterval(std::clamp(static_cast<int>(perFrameMs), kMinTickMs, kMaxTickMs));
    }
    const QSignalBlocker block(m_speedBox);
    for (int i = 0; i < m_speedBox->count(); ++i) {
        if (std::abs(m_speedBox->itemData(i).toDouble() - m_clock.speed()) < 1e-9)
            m_speedBox->setCurrentIndex(i);
    }
}

void View3DDock::setLoop(bool loop)
{
    m_clock.setLoop(loop);
    if (m_loopAction->isChecked() != loop)
        m_loopAction->setChecked(loop);
}

void View3DDock::updatePlayAction()
{
    const bool on = m_clock.isRunning();
    const QSignalBlocker block(m_playAction);
    m_playAction->setChecked(on);
    m_playAction->setIcon(style()->standardIcon(on ? QStyle::SP_MediaPause : QStyle::SP_MediaPlay));
    m_playAction->setText(on ? tr("Pause") : tr("Play"));
    m_playAction->setToolTip(on ? tr("Pause (Space in the view)") : tr("Play (Space in the view)"));
}

} // namespace trajfill::ui
