// SPDX-License-Identifier: GPL-3.0-or-later
#include "selection_sync.h"

#include "compare/compare_view.h"
#include "docks/gap_dock.h"
#include "docks/marker_dock.h"
#include "document.h"
#include "fill/fill_controller.h"
#include "models/gap_table_model.h"
#include "plot/trace_plot_widget.h"
#include "view3d/view3d_dock.h"
#include "view3d/view3d_widget.h"

#include <trajfill/gaps/gap_navigation.h>
#include <trajfill/gaps/gaps.h>

#include <QSettings>

#include <algorithm>

namespace trajfill::ui {

namespace {
/// Setting: N and P skip gaps at the trial's start or end.
const QString kSkipEndGaps = QStringLiteral("navigation/skipEndGaps");

/// Sets a flag for the lifetime of the guard.
struct Guard
{
    explicit Guard(bool& flag)
        : m_flag(flag)
    {
        m_flag = true;
    }
    ~Guard() { m_flag = false; }
    Guard(const Guard&) = delete;
    Guard& operator=(const Guard&) = delete;
    bool& m_flag;
};
} // namespace

SelectionSync::SelectionSync(Document* document, FillController* fill, MarkerDock* markers, GapDock* gaps,
    GapTableModel* gapModel, TracePlotWidget* plot, CompareView* compare, QObject* parent)
    : QObject(parent)
    , m_document(document)
    , m_fill(fill)
    , m_markers(markers)
    , m_gaps(gaps)
    , m_plot(plot)
    , m_compare(compare)
{
    connect(m_markers, &MarkerDock::currentMarkerChanged, this, &SelectionSync::onMarkerSelected);
    connect(m_gaps, &GapDock::gapSelected, this, [this](std::size_t marker, FrameRange range) {
        if (!m_selecting)
            selectGap(marker, range);
    });
    connect(
        m_gaps, &GapDock::gapActivated, this, [this](std::size_t, FrameRange range) { m_plot->zoomToFrames(range); });
    connect(m_plot, &TracePlotWidget::gapClicked, this, [this](int marker, qint64 b, qint64 e) {
        selectGap(static_cast<std::size_t>(marker), FrameRange { b, e });
    });
    connect(gapModel, &GapTableModel::rebuilt, this, [this] {
        // Rows move when the table is rebuilt: keep the selected gap selected.
        if (m_fill->hasGap())
            keepSelected(m_fill->gapMarker(), m_fill->gap());
    });
}

void SelectionSync::reset()
{
    m_currentMarker = -1;
    if (!m_document->hasTrial())
        return;
    const Trial& t = m_document->trial();
    selectMarker(static_cast<int>(startMarker(t, findGaps(t))));
}

void SelectionSync::addView3d(View3DDock* view3d)
{
    connect(view3d, &View3DDock::markerClicked, this, &SelectionSync::selectMarker);
    connect(this, &SelectionSync::markerChanged, view3d, &View3DDock::setSelectedMarker);
    connect(this, &SelectionSync::gapSelected, view3d, [view3d](std::size_t marker, FrameRange gap) {
        view3d->setSelectedGap(marker, gap);
        view3d->view()->fitFrame(); // the gap in space, as the traces zoom to it
    });
    // Each side forwards only a real change, so the two never echo each other.
    connect(m_plot, &TracePlotWidget::cursorFrameChanged, view3d, [view3d](qint64 f) {
        if (f >= 0 && f != view3d->currentFrame())
            view3d->setCurrentFrame(f);
    });
    connect(view3d, &View3DDock::currentFrameChanged, m_plot, [this](qint64 f) {
        if (m_plot->cursorFrame() != f)
            m_plot->setCursorFrame(f);
    });
}

void SelectionSync::selectMarker(int marker)
{
    if (!m_document->hasTrial() || marker < 0 || marker >= static_cast<int>(m_document->trial().markers.size()))
        return;
    m_markers->selectMarker(marker);
    if (m_currentMarker != marker)
        onMarkerSelected();
}

void SelectionSync::onMarkerSelected()
{
    const int marker = m_markers->currentMarker();
    if (marker == m_currentMarker)
        return;
    m_currentMarker = marker;
    m_plot->setMarker(marker);
    m_gaps->setMarker(marker);
    if (!m_selecting && m_fill->hasGap() && static_cast<int>(m_fill->gapMarker()) != marker)
        m_fill->clearGap();
    m_compare->setGap(marker, {});
    emit markerChanged(marker);
}

void SelectionSync::selectGap(std::size_t marker, FrameRange range)
{
    if (!m_document->hasTrial() || marker >= m_document->trial().markers.size())
        return;
    {
        Guard g(m_selecting);
        selectMarker(static_cast<int>(marker));
        m_gaps->selectGap(marker, range, true);
    }
    m_plot->setSelectedGap(range);
    // Zoom when the gap is out of view or lost in a view much wider than the gap with its context.
    const auto [lo, hi] = m_plot->visibleFrames();
    const auto [zlo, zhi] = m_plot->gapZoomRange(range);
    if (static_cast<double>(range.begin) < lo || static_cast<double>(range.end) > hi || (hi - lo) > 3.0 * (zhi - zlo))
        m_plot->zoomToFrames(range);
    m_plot->setCursorFrame(range.begin);
    m_fill->setGap(marker, range);
    m_compare->setGap(static_cast<int>(marker), range);
    emit gapSelected(marker, range);
}

void SelectionSync::keepSelected(std::size_t marker, FrameRange range)
{
    m_plot->setSelectedGap(range);
    Guard g(m_selecting);
    m_gaps->selectGap(marker, range, false);
}

bool SelectionSync::selectFirstGap()
{
    if (!m_document->hasTrial())
        return false;
    const auto gaps = findGaps(m_document->trial());
    if (gaps.empty())
        return false;
    // The first interior gap of a physical marker (not a model output's or a virtual point's);
    // else the first interior gap; else the first gap.
    const Trial& t = m_document->trial();
    const auto physical = std::find_if(gaps.begin(), gaps.end(),
        [&](const Gap& g) { return g.interior() && t.markers[g.marker].role == PointRole::Marker; });
    const auto interior = neighbourGap(gaps, {}, GapDirection::Next);
    const Gap& g = physical != gaps.end() ? *physical : interior ? *interior : gaps.front();
    selectGap(g.marker, g.range);
    return true;
}

void SelectionSync::nextGap(int direction)
{
    if (!m_document->hasTrial())
        return;
    const auto gaps = findGaps(m_document->trial());
    if (gaps.empty()) {
        emit reported(tr("The trial has no gaps."));
        return;
    }
    GapPosition here;
    here.marker = m_fill->hasGap() ? m_fill->gapMarker() : static_cast<std::size_t>(std::max(0, m_currentMarker));
    here.frame = m_fill->hasGap() ? m_fill->gap().begin : std::max<std::int64_t>(-1, m_plot->cursorFrame());
    GapNavigationOptions options;
    options.skipEndGaps = QSettings().value(kSkipEndGaps, true).toBool();
    const auto pick = neighbourGap(gaps, here, direction > 0 ? GapDirection::Next : GapDirection::Previous, options);
    if (!pick)
        return;
    selectGap(pick->marker, pick->range);
    m_plot->zoomToFrames(pick->range);
}

} // namespace trajfill::ui
