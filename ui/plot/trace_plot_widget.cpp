// SPDX-License-Identifier: GPL-3.0-or-later
// The only translation unit of trajfill_ui's editor window that includes qcustomplot.h
// (it costs seconds per unit to compile).
#include "plot/trace_plot_widget.h"

#include "document.h"

#include <trajfill/fill/fill_method.h>
#include <trajfill/gaps/gaps.h>

#include <QElapsedTimer>
#include <QVBoxLayout>
#include <qcustomplot.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace trajfill::ui {

namespace {

const QColor kMeasured(0, 150, 0);
const QColor kFilled(30, 80, 200);
const QColor kPreview(220, 0, 0);
const QColor kErrorBand(220, 0, 0, 75);
const QColor kGapBand(255, 120, 120, 55);
const QColor kFilledBand(80, 130, 255, 40);
const QColor kSelectedBand(255, 200, 0, 90);
const QColor kRangeBand(40, 110, 220, 60); // the Shift+drag frame range
QVector<QCPGraphData> graphData(const SeriesCurve& s)
{
    QVector<QCPGraphData> d(static_cast<qsizetype>(s.size()));
    for (std::size_t k = 0; k < s.size(); ++k)
        d[static_cast<qsizetype>(k)] = QCPGraphData(s.keys[k], s.values[k]);
    return d;
}

void setupPosition(QCPItemPosition* p, QCPAxisRect* rect)
{
    p->setAxes(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
    p->setAxisRect(rect);
    p->setTypeX(QCPItemPosition::ptPlotCoords);
    p->setTypeY(QCPItemPosition::ptAxisRectRatio);
}

} // namespace

TracePlotWidget::TracePlotWidget(Document* document, QWidget* parent)
    : QWidget(parent)
    , m_document(document)
    , m_plot(new QCustomPlot(this))
{
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(m_plot);
    // Each of the three plots keeps about 90 pixels at least (readable ticks and curves), so a
    // panel below them (compare) cannot squash them.
    m_plot->setMinimumSize(300, kMinimumPlotHeight);
    buildLayout();
    updateAxisLabels();
    connect(document, &Document::markersReset, this, [this] {
        updateAxisLabels();
        m_marker = -1;
        m_range = {};
        m_rangeAnchor = -1;
        m_series = TraceSeries();
        m_cursor = -1;
        rebuildAll();
        fitView();
    });
    connect(document, &Document::propertiesChanged, this, [this] {
        // Frame numbers, times and units changed: every key, the time axis, the labels.
        updateAxisLabels();
        rebuildAll();
        fitView();
    });
    connect(document, &Document::trajectoryChanged, this, [this](int marker, qint64, qint64) {
        rebuildStrip();
        if (marker == m_marker) {
            rebuildTraces();
            rebuildBands();
            rebuildPreview();
            followY();
        }
        m_plot->replot(QCustomPlot::rpQueuedReplot);
    });
    m_plot->installEventFilter(this);
    connect(m_plot, &QCustomPlot::afterLayout, this, &TracePlotWidget::fitTicks);
    connect(m_plot, &QCustomPlot::mousePress, this, &TracePlotWidget::onMousePress);
    connect(m_plot, &QCustomPlot::mouseRelease, this, &TracePlotWidget::onMouseRelease);
    connect(m_plot, &QCustomPlot::mouseMove, this, &TracePlotWidget::onMouseMove);
    m_plot->setContextMenuPolicy(Qt::CustomContextMenu);
    connect(m_plot, &QWidget::customContextMenuRequested, this, [this](const QPoint& pos) {
        const std::int64_t f = m_document->hasTrial() ? frameAtX(pos.x()) : -1;
        emit contextMenuRequested(m_plot->mapToGlobal(pos), f);
    });
    rebuildAll();
}

TracePlotWidget::~TracePlotWidget() = default;

void TracePlotWidget::buildLayout()
{
    m_plot->setAutoAddPlottableToLegend(false);
    m_plot->plotLayout()->clear();
    m_plot->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
    auto* margins = new QCPMarginGroup(m_plot);

    m_stripRect = new QCPAxisRect(m_plot, true);
    m_plot->plotLayout()->addElement(0, 0, m_stripRect);
    m_stripRect->setMarginGroup(QCP::msLeft | QCP::msRight, margins);
    // A thin strip: the height goes to the three plots.
    m_stripRect->setMinimumSize(0, 14);
    m_stripRect->setMaximumSize(QWIDGETSIZE_MAX, 26);
    m_stripRect->axis(QCPAxis::atBottom)->setVisible(false);
    QCPAxis* seconds = m_stripRect->axis(QCPAxis::atTop);
    seconds->setVisible(true);
    seconds->setTickLabels(true);
    seconds->setLabel(tr("time (s)"));
    QCPAxis* stripLeft = m_stripRect->axis(QCPAxis::atLeft);
    stripLeft->setTicks(false);
    stripLeft->setTickLabels(false);
    stripLeft->setLabel(tr("missing"));
    stripLeft->setRange(0, 1);
    stripLeft->grid()->setVisible(false);
    m_stripRect->axis(QCPAxis::atBottom)->grid()->setVisible(false);
    // A drag in the strip scrubs the time cursor (the 3D view follows); the wheel zooms.
    m_stripRect->setRangeDrag(Qt::Orientations());
    m_stripRect->setRangeZoom(Qt::Horizontal);
    m_strip = new QCPColorMap(m_stripRect->axis(QCPAxis::atBottom), stripLeft);
    m_strip->setInterpolate(false);
    m_strip->setTightBoundary(true);
    QCPColorGradient gradient;
    gradient.clearColorStops();
    gradient.setColorStopAt(0.0, QColor(255, 255, 255));
    gradient.setColorStopAt(0.01, QColor(225, 225, 225));
    gradient.setColorStopAt(1.0, QColor(20, 20, 20));
    m_strip->setGradient(gradient);
    m_strip->setDataRange(QCPRange(0, 1));
    connect(m_stripRect->axis(QCPAxis::atBottom), qOverload<const QCPRange&>(&QCPAxis::rangeChanged), this,
        &TracePlotWidget::onRangeChanged);

    for (int c = 0; c < 3; ++c) {
        auto* rect = new QCPAxisRect(m_plot, true);
        m_plot->plotLayout()->addElement(c + 1, 0, rect);
        rect->setMarginGroup(QCP::msLeft | QCP::msRight, margins);
        rect->setRangeDrag(Qt::Horizontal);
        rect->setRangeZoom(Qt::Horizontal);
        // The data area keeps 80 px (the z plot's tick labels and label come on top of that).
        rect->setMinimumSize(0, 80);
        QCPAxis* bottom = rect->axis(QCPAxis::atBottom);
        QCPAxis* left = rect->axis(QCPAxis::atLeft);
        bottom->setTickLabels(c == 2);
        if (c == 2)
            bottom->setLabel(tr("frame"));
        // At least two labelled ticks inside a short plot's range (the default readability
        // strategy could leave one or none on a narrow range 80 px high).
        left->ticker()->setTickStepStrategy(QCPAxisTicker::tssMeetTickCount);
        connect(bottom, qOverload<const QCPRange&>(&QCPAxis::rangeChanged), this, &TracePlotWidget::onRangeChanged);
        m_rects[static_cast<std::size_t>(c)] = rect;

        auto i = static_cast<std::size_t>(c);
        // The error band first, so every curve is drawn over it.
        m_bandLower[i] = m_plot->addGraph(bottom, left);
        m_bandLower[i]->setPen(QPen(QColor(220, 0, 0, 90), 0.8));
        m_bandLower[i]->setName(tr("estimated error"));
        m_bandUpper[i] = m_plot->addGraph(bottom, left);
        m_bandUpper[i]->setPen(QPen(QColor(220, 0, 0, 90), 0.8));
        m_bandUpper[i]->setBrush(kErrorBand);
        m_bandUpper[i]->setChannelFillGraph(m_bandLower[i]);
        m_bandUpper[i]->setName(tr("\u00b1 estimated error"));
        m_real[i] = m_plot->addGraph(bottom, left);
        m_real[i]->setPen(QPen(kMeasured, 1.6));
        m_real[i]->setName(tr("measured"));
        m_filled[i] = m_plot->addGraph(bottom, left);
        QPen dashed(kFilled, 1.6, Qt::DashLine);
        m_filled[i]->setPen(dashed);
        m_filled[i]->setName(tr("filled"));
        m_preview[i] = m_plot->addGraph(bottom, left);
        m_preview[i]->setPen(QPen(kPreview, 2.2));
        m_preview[i]->setName(tr("preview"));
        // Measured samples without a measured neighbour: a line cannot show them, a dot does.
        m_isolated[i] = m_plot->addGraph(bottom, left);
        m_isolated[i]->setLineStyle(QCPGraph::lsNone);
        m_isolated[i]->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssDisc, kMeasured, 5));
        m_isolated[i]->setName(tr("measured"));
        m_context[i] = m_plot->addGraph(bottom, left);
        m_context[i]->setLineStyle(QCPGraph::lsNone);
        m_context[i]->setScatterStyle(
            QCPScatterStyle(QCPScatterStyle::ssCircle, QPen(QColor(0, 0, 0), 1.4), QBrush(QColor(255, 255, 255)), 7));
        m_context[i]->setName(tr("context frames"));

        auto* line = new QCPItemStraightLine(m_plot);
        line->setClipAxisRect(rect);
        line->point1->setAxes(bottom, left);
        line->point2->setAxes(bottom, left);
        line->point1->setAxisRect(rect);
        line->point2->setAxisRect(rect);
        line->point1->setTypeY(QCPItemPosition::ptAxisRectRatio);
        line->point2->setTypeY(QCPItemPosition::ptAxisRectRatio);
        line->setPen(QPen(QColor(90, 90, 90), 1, Qt::DotLine));
        line->setVisible(false);
        m_cursorLines[i] = line;
    }
    m_message = new QCPItemText(m_plot);
    m_message->setClipAxisRect(m_rects[1]);
    m_message->position->setAxes(m_rects[1]->axis(QCPAxis::atBottom), m_rects[1]->axis(QCPAxis::atLeft));
    m_message->position->setAxisRect(m_rects[1]);
    m_message->position->setType(QCPItemPosition::ptAxisRectRatio);
    m_message->setPositionAlignment(Qt::AlignCenter);
    m_message->setColor(QColor(160, 0, 0));
    m_message->setBrush(QColor(255, 255, 255, 235));
    m_message->setPen(QPen(QColor(160, 0, 0)));
    m_message->setPadding(QMargins(6, 4, 6, 4));
    m_message->setClipToAxisRect(false);
    m_message->setVisible(false);
    m_plot->plotLayout()->setRowStretchFactor(0, 0.12);
    m_plot->plotLayout()->setRowSpacing(2);

    // The legend runs in one row under the plots, so it never hides a curve.
    auto* legend = new QCPLegend;
    m_plot->plotLayout()->addElement(4, 0, legend);
    m_plot->plotLayout()->setRowStretchFactor(4, 0.001);
    legend->setLayer(QStringLiteral("legend"));
    legend->setFillOrder(QCPLayoutGrid::foColumnsFirst);
    legend->setWrap(5); // then as many columns as fit (fitLegend)
    legend->setBorderPen(Qt::NoPen);
    legend->setMargins(QMargins(0, 0, 0, 0));
    // Compact entries, so the legend takes one row in most windows.
    legend->setIconSize(24, 12);
    QFont legendFont = font();
    legendFont.setPointSizeF(std::max(7.0, legendFont.pointSizeF() - 1.0));
    legend->setFont(legendFont);
    m_plot->legend = legend;
    m_real[0]->addToLegend(legend);
    m_filled[0]->addToLegend(legend);
    m_preview[0]->addToLegend(legend);
    m_context[0]->addToLegend(legend);
}

double TracePlotWidget::keyOf(std::int64_t index) const
{
    return static_cast<double>(m_document->trial().toFileFrame(index));
}

std::int64_t TracePlotWidget::indexAt(double key) const
{
    return m_document->trial().toIndex(static_cast<std::int64_t>(std::llround(key)));
}

void TracePlotWidget::setMarker(int marker)
{
    if (marker == m_marker)
        return;
    m_marker = marker;
    m_series.setPreview(nullptr);
    m_series.setOverlays({});
    m_series.setSelection(std::nullopt);
    m_yManual = false; // another marker's values: the user's y zoom means nothing there
    rebuildTraces();
    rebuildBands();
    rebuildPreview();
    rescaleY();
    m_plot->replot(QCustomPlot::rpQueuedReplot);
}

void TracePlotWidget::rebuildAll()
{
    rebuildEvents();
    rebuildStrip();
    rebuildTraces();
    rebuildBands();
    rebuildPreview();
    m_plot->replot(QCustomPlot::rpQueuedReplot);
}

void TracePlotWidget::rebuildTraces()
{
    m_series.setTrace(m_document->hasTrial() ? &m_document->trial() : nullptr, m_marker);
    // Long trials: thin, aliased lines (wide antialiased strokes of dense curves are slow).
    const bool big = m_series.measured(0).size() > 50000;
    for (int c = 0; c < 3; ++c) {
        const auto i = static_cast<std::size_t>(c);
        m_real[i]->setPen(QPen(kMeasured, big ? 1.0 : 1.6));
        m_real[i]->setAntialiased(!big);
        m_filled[i]->setAntialiased(!big);
        m_real[i]->data()->set(graphData(m_series.measured(c)), true);
        m_filled[i]->data()->set(graphData(m_series.filled(c)), true);
        m_isolated[i]->data()->set(graphData(m_series.isolated(c)), true);
    }
}

QCPItemRect* TracePlotWidget::addBand(QCPAxisRect* rect, FrameRange range, const QColor& color)
{
    auto* band = new QCPItemRect(m_plot);
    band->setClipAxisRect(rect);
    setupPosition(band->topLeft, rect);
    setupPosition(band->bottomRight, rect);
    band->topLeft->setCoords(keyOf(range.begin) - 0.5, 0.0);
    band->bottomRight->setCoords(keyOf(range.end) - 0.5, 1.0);
    band->setPen(Qt::NoPen);
    band->setBrush(color);
    band->setLayer(QStringLiteral("background"));
    band->setSelectable(false);
    return band;
}

void TracePlotWidget::rebuildBands()
{
    for (auto* b : m_bands)
        m_plot->removeItem(b);
    m_bands.clear();
    if (!m_series.hasMarker())
        return;
    for (QCPAxisRect* rect : m_rects) {
        for (const FrameRange& g : m_series.gapBands())
            m_bands.push_back(addBand(rect, g, kGapBand));
        for (const FrameRange& f : m_series.fillBands())
            m_bands.push_back(addBand(rect, f, kFilledBand));
        if (m_series.selection())
            m_bands.push_back(addBand(rect, *m_series.selection(), kSelectedBand));
    }
    rebuildRangeBands();
}

void TracePlotWidget::rebuildRangeBands()
{
    for (auto* b : m_rangeBands)
        m_plot->removeItem(b);
    m_rangeBands.clear();
    if (m_range.empty() || !m_document->hasTrial())
        return;
    for (QCPAxisRect* rect : m_rects)
        m_rangeBands.push_back(addBand(rect, m_range, kRangeBand));
}

void TracePlotWidget::setSelectedRange(FrameRange range)
{
    const auto n = m_document->hasTrial() ? static_cast<std::int64_t>(m_document->trial().frameCount()) : 0;
    range = range.intersect({ 0, n });
    if (range == m_range)
        return;
    m_range = range;
    rebuildRangeBands();
    m_plot->replot(QCustomPlot::rpQueuedReplot);
    emit rangeSelected(m_range);
}

std::int64_t TracePlotWidget::frameAtX(int x) const
{
    const auto n = static_cast<std::int64_t>(m_document->trial().frameCount());
    return std::clamp<std::int64_t>(
        indexAt(m_rects[0]->axis(QCPAxis::atBottom)->pixelToCoord(x)), 0, std::max<std::int64_t>(0, n - 1));
}

void TracePlotWidget::rebuildStrip()
{
    const Trial& t = m_document->trial();
    m_stripValues = m_document->hasTrial() ? TraceSeries::missingStrip(t) : std::vector<double> {};
    if (m_stripValues.empty()) {
        m_strip->data()->setSize(1, 1);
        m_strip->data()->setCell(0, 0, 0);
        return;
    }
    const std::size_t n = t.frameCount();
    const std::size_t bins = m_stripValues.size();
    const double worst = *std::max_element(m_stripValues.begin(), m_stripValues.end());
    m_strip->data()->setSize(static_cast<int>(bins), 1);
    m_strip->data()->setRange(QCPRange(keyOf(0), keyOf(static_cast<std::int64_t>(n) - 1)), QCPRange(0.0, 1.0));
    for (std::size_t b = 0; b < bins; ++b) {
        // Any missing sample shows; the worst stretch of the trial is the darkest.
        const double v = m_stripValues[b] > 0 ? 0.15 + 0.85 * m_stripValues[b] / worst : 0.0;
        m_strip->data()->setCell(static_cast<int>(b), 0, v);
    }
}

double TracePlotWidget::stripValueAt(std::int64_t index) const
{
    const std::size_t n = m_document->hasTrial() ? m_document->trial().frameCount() : 0;
    return TraceSeries::stripValueAt(m_stripValues, n, index);
}

double TracePlotWidget::mmToUnits(double mm, const std::string& units)
{
    return TraceSeries::mmToUnits(mm, units);
}

void TracePlotWidget::setPreview(const FillOutcome* outcome)
{
    // A preview change can arrive while the document swaps its trial, before this plot hears of it
    // (markersReset reaches the fill controller first): never look at the trial that is gone.
    if (m_series.trial() && m_series.trial() != (m_document->hasTrial() ? &m_document->trial() : nullptr)) {
        m_marker = -1;
        m_series = TraceSeries();
    }
    m_series.setPreview(outcome);
    rebuildPreview();
    // A preview that arrives after the zoom (auto, from its worker) must not leave the plots.
    followY();
    m_plot->replot(QCustomPlot::rpQueuedReplot);
}

void TracePlotWidget::setOverlays(const std::vector<Overlay>& overlays)
{
    m_series.setOverlays(overlays);
    rebuildPreview();
    followY(); // every method's fill in view, however far it strays
    m_plot->replot(QCustomPlot::rpQueuedReplot);
}

void TracePlotWidget::rebuildPreview()
{
    for (auto* g : m_overlayGraphs)
        m_plot->removeGraph(g);
    m_overlayGraphs.clear();
    if (errorBandHalfWidth() > 0.0)
        m_bandUpper[0]->addToLegend(m_plot->legend);
    else
        m_bandUpper[0]->removeFromLegend(m_plot->legend);
    for (int c = 0; c < 3; ++c) {
        const auto i = static_cast<std::size_t>(c);
        m_preview[i]->data()->set(graphData(m_series.preview(c)), true);
        m_bandUpper[i]->data()->set(graphData(m_series.bandUpper(c)), true);
        m_bandLower[i]->data()->set(graphData(m_series.bandLower(c)), true);
        m_context[i]->data()->set(graphData(m_series.context(c)), true);
        const auto& overlays = m_series.overlays();
        for (std::size_t k = 0; k < overlays.size(); ++k) {
            const Overlay& o = overlays[k];
            auto* g = m_plot->addGraph(m_rects[i]->axis(QCPAxis::atBottom), m_rects[i]->axis(QCPAxis::atLeft));
            QPen pen(o.color, 1.8);
            pen.setStyle(o.dash);
            g->setPen(pen);
            g->setName(o.name);
            g->data()->set(graphData(m_series.overlay(k, c)), true);
            // No legend entry: the compare table beside the plots shows each method's line
            // (colour and dash) by its name, and a dozen entries would take the plots' height.
            m_overlayGraphs.push_back(g);
        }
    }
    fitLegend();
}

double TracePlotWidget::measureReplotMs(int count)
{
    QElapsedTimer timer;
    timer.start();
    for (int i = 0; i < count; ++i)
        m_plot->replot(QCustomPlot::rpImmediateRefresh);
    return static_cast<double>(timer.nsecsElapsed()) / 1e6 / std::max(1, count);
}

QWidget* TracePlotWidget::plotWidget() const
{
    return m_plot;
}

QPoint TracePlotWidget::pixelOf(std::int64_t index, int axis) const
{
    QCPAxisRect* rect = m_rects[static_cast<std::size_t>(std::clamp(axis, 0, 2))];
    const double x = rect->axis(QCPAxis::atBottom)->coordToPixel(keyOf(index));
    return QPoint(static_cast<int>(std::lround(x)), rect->rect().center().y());
}

QRect TracePlotWidget::plotRectOf(int axis) const
{
    return m_rects[static_cast<std::size_t>(std::clamp(axis, 0, 2))]->rect();
}

QRect TracePlotWidget::stripRect() const
{
    return m_stripRect->rect();
}

std::pair<double, double> TracePlotWidget::valueRange(int axis) const
{
    const QCPRange r = m_rects[static_cast<std::size_t>(std::clamp(axis, 0, 2))]->axis(QCPAxis::atLeft)->range();
    return { r.lower, r.upper };
}

void TracePlotWidget::rebuildEvents()
{
    for (auto* item : m_eventItems)
        m_plot->removeItem(item);
    m_eventItems.clear();
    if (!m_document->hasTrial())
        return;
    for (const EventMark& e : TraceSeries::eventMarks(m_document->trial())) {
        const QColor color = e.left ? QColor(150, 40, 150) : QColor(40, 110, 150);
        for (QCPAxisRect* rect : m_rects) {
            auto* line = new QCPItemStraightLine(m_plot);
            line->setClipAxisRect(rect);
            for (QCPItemPosition* p : { line->point1, line->point2 }) {
                p->setAxes(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
                p->setAxisRect(rect);
                p->setTypeY(QCPItemPosition::ptAxisRectRatio);
            }
            line->point1->setCoords(e.key, 0.0);
            line->point2->setCoords(e.key, 1.0);
            line->setPen(QPen(color, 1, Qt::DashDotLine));
            line->setLayer(QStringLiteral("background"));
            line->setSelectable(false);
            m_eventItems.push_back(line);
        }
        // The short tag on the top plot.
        auto* text = new QCPItemText(m_plot);
        text->setClipAxisRect(m_rects[0]);
        text->position->setAxes(m_rects[0]->axis(QCPAxis::atBottom), m_rects[0]->axis(QCPAxis::atLeft));
        text->position->setAxisRect(m_rects[0]);
        text->position->setTypeY(QCPItemPosition::ptAxisRectRatio);
        text->position->setCoords(e.key, 0.0);
        text->setPositionAlignment(Qt::AlignHCenter | Qt::AlignTop);
        text->setText(e.tag);
        text->setColor(color);
        text->setFont(QFont(font().family(), 7));
        m_eventItems.push_back(text);
    }
}

void TracePlotWidget::updateSampleDots(double visibleFrames)
{
    // Zoomed in, every measured sample is a dot on the line, so single samples and the exact
    // sampling show; zoomed out, dots would only blur the curve.
    // Dots also need room: at least 3 pixels per frame, or they merge into a thick line.
    const double pixels = static_cast<double>(m_rects[0]->width());
    const bool dots = visibleFrames < kDotsBelowFrames && visibleFrames * 3.0 <= pixels;
    if (dots == m_sampleDots)
        return;
    m_sampleDots = dots;
    for (QCPGraph* g : m_real)
        g->setScatterStyle(dots ? QCPScatterStyle(QCPScatterStyle::ssDisc, kMeasured, 3.5) : QCPScatterStyle());
}

int TracePlotWidget::isolatedSampleCount() const
{
    return static_cast<int>(m_series.isolated(0).size());
}

int TracePlotWidget::eventLineCount() const
{
    return m_document->hasTrial() ? 3 * static_cast<int>(TraceSeries::eventMarks(m_document->trial()).size()) : 0;
}

int TracePlotWidget::previewPointCount() const
{
    return static_cast<int>(m_series.preview(0).size());
}

int TracePlotWidget::errorBandPointCount() const
{
    return static_cast<int>(m_series.bandUpper(0).size());
}

double TracePlotWidget::errorBandHalfWidth() const
{
    return m_series.bandHalfWidth();
}

int TracePlotWidget::contextPointCount() const
{
    return static_cast<int>(m_series.context(0).size());
}

void TracePlotWidget::setSelectedGap(FrameRange gap)
{
    m_series.setSelection(gap);
    rebuildBands();
    m_plot->replot(QCustomPlot::rpQueuedReplot);
}

void TracePlotWidget::clearSelectedGap()
{
    m_series.setSelection(std::nullopt);
    rebuildBands();
    m_plot->replot(QCustomPlot::rpQueuedReplot);
}

void TracePlotWidget::setMessage(const QString& text, FrameRange at)
{
    m_message->setText(text);
    m_message->setVisible(!text.isEmpty());
    (void)at;
    m_message->position->setCoords(0.5, 0.5);
    m_plot->replot(QCustomPlot::rpQueuedReplot);
}

QString TracePlotWidget::message() const
{
    return m_message->visible() ? m_message->text() : QString();
}

void TracePlotWidget::setCursorFrame(std::int64_t index)
{
    m_cursor = index;
    for (auto* line : m_cursorLines) {
        line->setVisible(index >= 0);
        line->point1->setCoords(keyOf(index), 0.0);
        line->point2->setCoords(keyOf(index), 1.0);
    }
    m_plot->replot(QCustomPlot::rpQueuedReplot);
    emit cursorFrameChanged(index);
}

void TracePlotWidget::onRangeChanged(const QCPRange& range)
{
    if (m_syncing)
        return;
    m_syncing = true;
    m_stripRect->axis(QCPAxis::atBottom)->setRange(range);
    for (QCPAxisRect* rect : m_rects)
        rect->axis(QCPAxis::atBottom)->setRange(range);
    const Trial& t = m_document->trial();
    const double rate = t.frameRate > 0 ? t.frameRate : 1.0;
    const double first = static_cast<double>(t.firstFrame);
    m_stripRect->axis(QCPAxis::atTop)->setRange((range.lower - first) / rate, (range.upper - first) / rate);
    updateSampleDots(range.size());
    // Wheel-zoom and pan of the time axis: the y axes follow what is now in view.
    followY();
    m_syncing = false;
}

std::pair<double, double> TracePlotWidget::gapZoomRange(FrameRange range) const
{
    return TraceSeries::gapZoomRange(m_document->trial(), range);
}

void TracePlotWidget::zoomToFrames(FrameRange range)
{
    const auto [lo, hi] = gapZoomRange(range);
    m_yManual = false;
    m_rects[0]->axis(QCPAxis::atBottom)->setRange(lo, hi);
    rescaleY();
    m_plot->replot(QCustomPlot::rpQueuedReplot);
}

void TracePlotWidget::fitView()
{
    const std::size_t n = m_document->hasTrial() ? m_document->trial().frameCount() : 0;
    m_yManual = false;
    if (n == 0)
        m_rects[0]->axis(QCPAxis::atBottom)->setRange(0, 100);
    else
        m_rects[0]->axis(QCPAxis::atBottom)->setRange(keyOf(0) - 0.5, keyOf(static_cast<std::int64_t>(n) - 1) + 0.5);
    rescaleY();
    m_plot->replot(QCustomPlot::rpQueuedReplot);
}

std::pair<double, double> TracePlotWidget::visibleFrames() const
{
    const QCPRange r = m_rects[0]->axis(QCPAxis::atBottom)->range();
    const double first = static_cast<double>(m_document->trial().firstFrame);
    return { r.lower - first, r.upper - first };
}

void TracePlotWidget::followY()
{
    if (!m_yManual)
        rescaleY();
}

void TracePlotWidget::rescaleY()
{
    const auto [lo, hi] = visibleFrames();
    for (int c = 0; c < 3; ++c)
        if (const auto r = m_series.yRange(c, lo, hi))
            m_rects[static_cast<std::size_t>(c)]->axis(QCPAxis::atLeft)->setRange(r->first, r->second);
}

bool TracePlotWidget::eventFilter(QObject* watched, QEvent* event)
{
    if (watched == m_plot && event->type() == QEvent::Wheel && wheelOverYAxis(static_cast<QWheelEvent*>(event)))
        return true;
    return QWidget::eventFilter(watched, event);
}

bool TracePlotWidget::wheelOverYAxis(QWheelEvent* event)
{
    // Left of a plot's data area, level with it: its y axis and tick labels. The wheel zooms
    // that axis about the value under the pointer (the time axis stays), and from then on the
    // y ranges are the user's.
    const QPointF pos = event->position();
    for (QCPAxisRect* rect : m_rects) {
        const QRect inner = rect->rect();
        if (pos.y() < inner.top() || pos.y() > inner.bottom() || pos.x() >= inner.left()
            || pos.x() < rect->outerRect().left())
            continue;
        const double steps = event->angleDelta().y() / 120.0;
        if (steps == 0.0)
            return true;
        QCPAxis* axis = rect->axis(QCPAxis::atLeft);
        axis->scaleRange(std::pow(rect->rangeZoomFactor(Qt::Vertical), steps), axis->pixelToCoord(pos.y()));
        m_yManual = true;
        m_plot->replot(QCustomPlot::rpQueuedReplot);
        event->accept();
        return true;
    }
    return false;
}

void TracePlotWidget::updateAxisLabels()
{
    static const char* const names[3] = { "x", "y", "z" };
    const QString units = m_document->hasTrial() && !m_document->trial().units.empty()
        ? QString::fromStdString(m_document->trial().units)
        : QStringLiteral("mm");
    for (int c = 0; c < 3; ++c)
        m_rects[static_cast<std::size_t>(c)]
            ->axis(QCPAxis::atLeft)
            ->setLabel(QStringLiteral("%1 (%2)").arg(QLatin1String(names[c]), units));
}

void TracePlotWidget::fitTicks()
{
    bool changed = false;
    for (QCPAxisRect* rect : m_rects) {
        // One label per ~40 px at most (a label is ~15 px high): 2 ticks on a short plot.
        const int count = std::clamp(rect->height() / 40, 2, 6);
        const QSharedPointer<QCPAxisTicker> ticker = rect->axis(QCPAxis::atLeft)->ticker();
        if (ticker->tickCount() != count) {
            ticker->setTickCount(count);
            changed = true;
        }
    }
    if (changed)
        m_plot->replot(QCustomPlot::rpQueuedReplot);
}

void TracePlotWidget::fitLegend()
{
    QCPLegend* legend = m_plot->legend;
    const QFontMetrics fm(legend->font());
    std::vector<int> widths;
    for (int i = 0; i < legend->itemCount(); ++i) {
        auto* item = qobject_cast<QCPPlottableLegendItem*>(legend->item(i));
        if (!item)
            continue;
        const QMargins m = item->margins();
        widths.push_back(fm.horizontalAdvance(item->plottable()->name()) + legend->iconSize().width()
            + legend->iconTextPadding() + m.left() + m.right());
    }
    // The most columns whose widest entries still fit side by side (filled row by row).
    const int spacing = legend->columnSpacing();
    const int available = std::max(1, m_plot->width() - 20);
    const int n = static_cast<int>(widths.size());
    int columns = 1;
    for (int cols = std::max(1, n); cols > 1; --cols) {
        int total = (cols - 1) * spacing;
        for (int c = 0; c < cols; ++c) {
            int widest = 0;
            for (int i = c; i < n; i += cols)
                widest = std::max(widest, widths[static_cast<std::size_t>(i)]);
            total += widest;
        }
        if (total <= available) {
            columns = cols;
            break;
        }
    }
    if (columns != legend->wrap()) {
        legend->setWrap(columns);
        legend->setFillOrder(QCPLayoutGrid::foColumnsFirst, true);
    }
}

bool TracePlotWidget::legendEntriesFit() const
{
    QCPLegend* legend = m_plot->legend;
    for (int i = 0; i < legend->itemCount(); ++i) {
        QCPAbstractLegendItem* item = legend->item(i);
        if (item && item->outerRect().width() < item->minimumOuterSizeHint().width())
            return false;
    }
    return true;
}

int TracePlotWidget::legendColumns() const
{
    return m_plot->legend->wrap();
}

std::vector<int> TracePlotWidget::yTickPixels(int axis) const
{
    QCPAxis* a = m_rects[static_cast<std::size_t>(std::clamp(axis, 0, 2))]->axis(QCPAxis::atLeft);
    std::vector<int> out;
    for (double v : a->tickVector())
        if (a->range().contains(v))
            out.push_back(static_cast<int>(std::lround(a->coordToPixel(v))));
    std::sort(out.begin(), out.end());
    return out;
}

void TracePlotWidget::resizeEvent(QResizeEvent* event)
{
    QWidget::resizeEvent(event);
    fitLegend();
}

void TracePlotWidget::onMousePress(QMouseEvent* event)
{
    m_pressPos = event->pos();
    // Shift+drag over the plots selects frames (the plain drag pans).
    if (event->button() == Qt::LeftButton && (event->modifiers() & Qt::ShiftModifier) && m_document->hasTrial()
        && m_document->trial().frameCount() > 0 && std::any_of(m_rects.begin(), m_rects.end(), [&](QCPAxisRect* r) {
               return r->rect().contains(event->pos());
           })) {
        m_plot->setInteraction(QCP::iRangeDrag, false);
        m_rangeAnchor = frameAtX(event->pos().x());
        setSelectedRange({ m_rangeAnchor, m_rangeAnchor + 1 });
        return;
    }
    m_scrubbing =
        event->button() == Qt::LeftButton && m_document->hasTrial() && m_stripRect->rect().contains(event->pos());
    if (m_scrubbing)
        scrubTo(event->pos().x());
}

void TracePlotWidget::scrubTo(int x)
{
    if (m_document->trial().frameCount() == 0)
        return;
    const std::int64_t f = frameAtX(x);
    if (f != m_cursor)
        setCursorFrame(f);
}

void TracePlotWidget::onMouseRelease(QMouseEvent* event)
{
    if (std::exchange(m_scrubbing, false))
        return;
    if (m_rangeAnchor >= 0) {
        const std::int64_t f = frameAtX(event->pos().x());
        setSelectedRange({ std::min(m_rangeAnchor, f), std::max(m_rangeAnchor, f) + 1 });
        m_rangeAnchor = -1;
        m_plot->setInteraction(QCP::iRangeDrag, true);
        return;
    }
    if ((event->pos() - m_pressPos).manhattanLength() > 4 || event->button() != Qt::LeftButton)
        return;
    if (!m_document->hasTrial())
        return;
    for (QCPAxisRect* rect : m_rects) {
        if (!rect->rect().contains(event->pos()))
            continue;
        const double key = rect->axis(QCPAxis::atBottom)->pixelToCoord(event->pos().x());
        const std::int64_t f = indexAt(key);
        const auto n = static_cast<std::int64_t>(m_document->trial().frameCount());
        if (f < 0 || f >= n)
            return;
        setCursorFrame(f);
        if (m_marker >= 0) {
            for (const FrameRange& g : m_series.gapBands()) {
                if (g.contains(f)) {
                    emit gapClicked(m_marker, g.begin, g.end);
                    return;
                }
            }
        }
        return;
    }
}

void TracePlotWidget::onMouseMove(QMouseEvent* event)
{
    if (!m_document->hasTrial())
        return;
    if (m_scrubbing && (event->buttons() & Qt::LeftButton))
        scrubTo(event->pos().x());
    if (m_rangeAnchor >= 0 && (event->buttons() & Qt::LeftButton)) {
        const std::int64_t f = frameAtX(event->pos().x());
        setSelectedRange({ std::min(m_rangeAnchor, f), std::max(m_rangeAnchor, f) + 1 });
    }
    const double key = m_rects[0]->axis(QCPAxis::atBottom)->pixelToCoord(event->pos().x());
    emit hoverFrame(indexAt(key));
}

} // namespace trajfill::ui
