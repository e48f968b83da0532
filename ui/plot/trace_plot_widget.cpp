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

namespace trajfill::ui {

namespace {

const QColor kMeasured(0, 150, 0);
const QColor kFilled(30, 80, 200);
const QColor kPreview(220, 0, 0);
const QColor kErrorBand(220, 0, 0, 75);
const QColor kGapBand(255, 120, 120, 55);
const QColor kFilledBand(80, 130, 255, 40);
const QColor kSelectedBand(255, 200, 0, 90);
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const std::vector<double>& coord(const Trajectory& t, int c)
{
    return c == 0 ? t.x : (c == 1 ? t.y : t.z);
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
    m_plot->setMinimumSize(300, 300);
    buildLayout();
    connect(document, &Document::markersReset, this, [this] {
        m_marker = -1;
        m_hasPreview = false;
        m_hasSelection = false;
        m_overlays.clear();
        m_cursor = -1;
        rebuildAll();
        fitView();
    });
    connect(document, &Document::trajectoryChanged, this, [this](int marker, qint64, qint64) {
        rebuildStrip();
        if (marker == m_marker) {
            rebuildTraces();
            rebuildBands();
        }
        m_plot->replot(QCustomPlot::rpQueuedReplot);
    });
    connect(m_plot, &QCustomPlot::mousePress, this, &TracePlotWidget::onMousePress);
    connect(m_plot, &QCustomPlot::mouseRelease, this, &TracePlotWidget::onMouseRelease);
    connect(m_plot, &QCustomPlot::mouseMove, this, &TracePlotWidget::onMouseMove);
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
    m_stripRect->setRangeDrag(Qt::Horizontal);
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

    static const char* names[3] = { "x", "y", "z" };
    for (int c = 0; c < 3; ++c) {
        auto* rect = new QCPAxisRect(m_plot, true);
        m_plot->plotLayout()->addElement(c + 1, 0, rect);
        rect->setMarginGroup(QCP::msLeft | QCP::msRight, margins);
        rect->setRangeDrag(Qt::Horizontal);
        rect->setRangeZoom(Qt::Horizontal);
        QCPAxis* bottom = rect->axis(QCPAxis::atBottom);
        QCPAxis* left = rect->axis(QCPAxis::atLeft);
        bottom->setTickLabels(c == 2);
        if (c == 2)
            bottom->setLabel(tr("frame"));
        left->setLabel(QStringLiteral("%1 (%2)").arg(QLatin1String(names[c]), QStringLiteral("mm")));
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
    legend->setWrap(5); // wide enough for method names when the compare view adds its fills
    legend->setBorderPen(Qt::NoPen);
    legend->setMargins(QMargins(0, 0, 0, 0));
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
    m_hasPreview = false;
    m_hasSelection = false;
    m_overlays.clear();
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
    const Trial& t = m_document->trial();
    const bool ok = m_document->hasTrial() && m_marker >= 0 && static_cast<std::size_t>(m_marker) < t.markers.size();
    for (int c = 0; c < 3; ++c) {
        const auto i = static_cast<std::size_t>(c);
        if (!ok) {
            m_real[i]->data()->clear();
            m_filled[i]->data()->clear();
            m_isolated[i]->data()->clear();
            continue;
        }
        const Marker& mk = t.markers[static_cast<std::size_t>(m_marker)];
        const Trajectory& tr = mk.traj;
        const std::size_t n = tr.frameCount();
        std::vector<std::uint8_t> filled(n, 0);
        for (const FillRecord& rec : t.fills) {
            if (rec.marker != mk.label)
                continue;
            for (std::int64_t f = std::max<std::int64_t>(0, rec.range.begin);
                 f < std::min<std::int64_t>(static_cast<std::int64_t>(n), rec.range.end); ++f)
                filled[static_cast<std::size_t>(f)] = 1;
        }
        const auto& v = coord(tr, c);
        QVector<QCPGraphData> real(static_cast<qsizetype>(n));
        QVector<QCPGraphData> fill;
        bool anyFilled = false;
        for (std::size_t f = 0; f < n; ++f) {
            const double key = keyOf(static_cast<std::int64_t>(f));
            const bool valid = tr.valid[f] != 0;
            real[static_cast<qsizetype>(f)] = QCPGraphData(key, valid && !filled[f] ? v[f] : kNaN);
            anyFilled = anyFilled || filled[f];
        }
        if (anyFilled) {
            // Each filled stretch joins the measured samples either side, so the dashes connect.
            fill.resize(static_cast<qsizetype>(n));
            for (std::size_t f = 0; f < n; ++f) {
                const bool near = filled[f] || (f > 0 && filled[f - 1]) || (f + 1 < n && filled[f + 1]);
                fill[static_cast<qsizetype>(f)] =
                    QCPGraphData(keyOf(static_cast<std::int64_t>(f)), near && tr.valid[f] ? v[f] : kNaN);
            }
        }
        // Long trials: thin, aliased lines (wide antialiased strokes of dense curves are slow).
        const bool big = n > 50000;
        m_real[i]->setPen(QPen(kMeasured, big ? 1.0 : 1.6));
        m_real[i]->setAntialiased(!big);
        m_filled[i]->setAntialiased(!big);
        QVector<QCPGraphData> isolated;
        for (std::size_t f = 0; f < n; ++f) {
            const auto k = static_cast<qsizetype>(f);
            if (std::isnan(real[k].value))
                continue;
            const bool before = f > 0 && !std::isnan(real[k - 1].value);
            const bool after = f + 1 < n && !std::isnan(real[k + 1].value);
            if (!before && !after)
                isolated.append(real[k]);
        }
        m_isolated[i]->data()->set(isolated, true);
        m_real[i]->data()->set(real, true);
        m_filled[i]->data()->set(fill, true);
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
    for (auto* b : m_selectionBands)
        m_plot->removeItem(b);
    m_selectionBands.clear();
    const Trial& t = m_document->trial();
    if (!m_document->hasTrial() || m_marker < 0 || static_cast<std::size_t>(m_marker) >= t.markers.size())
        return;
    const Marker& mk = t.markers[static_cast<std::size_t>(m_marker)];
    const auto gaps = findGaps(mk.traj, static_cast<std::size_t>(m_marker));
    for (QCPAxisRect* rect : m_rects) {
        for (const Gap& g : gaps)
            m_bands.push_back(addBand(rect, g.range, kGapBand));
        for (const FillRecord& rec : t.fills)
            if (rec.marker == mk.label)
                m_bands.push_back(addBand(rect, rec.range, kFilledBand));
        if (m_hasSelection)
            m_selectionBands.push_back(addBand(rect, m_selected, kSelectedBand));
    }
}

void TracePlotWidget::rebuildStrip()
{
    const Trial& t = m_document->trial();
    const std::size_t n = m_document->hasTrial() ? t.frameCount() : 0;
    if (n == 0 || t.markers.empty()) {
        m_strip->data()->setSize(1, 1);
        m_strip->data()->setCell(0, 0, 0);
        m_stripValues.assign(1, 0.0);
        return;
    }
    const std::size_t bins = std::min<std::size_t>(n, 2000);
    std::vector<double> missing(n, 0.0);
    for (const Marker& mk : t.markers) {
        const auto& valid = mk.traj.valid;
        for (std::size_t f = 0; f < n && f < valid.size(); ++f)
            missing[f] += valid[f] ? 0.0 : 1.0;
    }
    m_stripValues.assign(bins, 0.0);
    const double markers = static_cast<double>(t.markers.size());
    for (std::size_t f = 0; f < n; ++f) {
        const std::size_t b = f * bins / n;
        m_stripValues[b] = std::max(m_stripValues[b], missing[f] / markers);
    }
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
    if (n == 0 || index < 0 || static_cast<std::size_t>(index) >= n || m_stripValues.empty())
        return 0.0;
    return m_stripValues[static_cast<std::size_t>(index) * m_stripValues.size() / n];
}

double TracePlotWidget::mmToUnits(double mm, const std::string& units)
{
    if (units == "m")
        return mm / 1000.0;
    if (units == "cm")
        return mm / 10.0;
    return mm;
}

void TracePlotWidget::setPreview(const FillOutcome* outcome)
{
    m_hasPreview = outcome != nullptr;
    m_contextFrames.clear();
    m_bandMm = outcome && outcome->estimate && std::isfinite(outcome->estimate->meanMm)
        ? std::max(0.0, outcome->estimate->meanMm)
        : 0.0;
    if (outcome) {
        m_previewMarker = outcome->patch.marker;
        m_previewRange = outcome->patch.range;
        m_px = outcome->patch.x;
        m_py = outcome->patch.y;
        m_pz = outcome->patch.z;
        m_contextFrames = outcome->contextFrames;
    }
    rebuildPreview();
    // A preview that arrives after the zoom (auto, from its worker) must not leave the plots.
    if (outcome)
        rescaleY();
    m_plot->replot(QCustomPlot::rpQueuedReplot);
}

void TracePlotWidget::setOverlays(const std::vector<Overlay>& overlays)
{
    m_overlays = overlays;
    rebuildPreview();
    m_plot->replot(QCustomPlot::rpQueuedReplot);
}

void TracePlotWidget::rebuildPreview()
{
    for (auto* g : m_overlayGraphs)
        m_plot->removeGraph(g);
    m_overlayGraphs.clear();
    const Trial& t = m_document->trial();
    const bool markerOk =
        m_document->hasTrial() && m_marker >= 0 && static_cast<std::size_t>(m_marker) < t.markers.size();
    // A fill curve joined to the measured samples just before and after it.
    auto curve = [&](FrameRange r, const std::vector<double>& v, int c) {
        QVector<QCPGraphData> d;
        if (!markerOk)
            return d;
        const Trajectory& tr = t.markers[static_cast<std::size_t>(m_marker)].traj;
        const auto& orig = coord(tr, c);
        d.reserve(static_cast<qsizetype>(v.size() + 2));
        if (r.begin > 0 && tr.isValid(r.begin - 1))
            d.append(QCPGraphData(keyOf(r.begin - 1), orig[static_cast<std::size_t>(r.begin - 1)]));
        for (std::size_t k = 0; k < v.size(); ++k)
            d.append(QCPGraphData(keyOf(r.begin + static_cast<std::int64_t>(k)), v[k]));
        if (r.end < static_cast<std::int64_t>(tr.frameCount()) && tr.isValid(r.end))
            d.append(QCPGraphData(keyOf(r.end), orig[static_cast<std::size_t>(r.end)]));
        return d;
    };
    const bool show = m_hasPreview && markerOk && m_previewMarker == static_cast<std::size_t>(m_marker);
    // The band: +- the estimated mean error around the filled frames (not the frames it joins).
    const double half = errorBandHalfWidth();
    if (half > 0.0)
        m_bandUpper[0]->addToLegend(m_plot->legend);
    else
        m_bandUpper[0]->removeFromLegend(m_plot->legend);
    for (int c = 0; c < 3; ++c) {
        const auto i = static_cast<std::size_t>(c);
        const std::vector<double>& v = c == 0 ? m_px : (c == 1 ? m_py : m_pz);
        m_preview[i]->data()->set(show ? curve(m_previewRange, v, c) : QVector<QCPGraphData>(), true);
        QVector<QCPGraphData> upper, lower;
        if (half > 0.0) {
            upper.reserve(static_cast<qsizetype>(v.size()));
            lower.reserve(static_cast<qsizetype>(v.size()));
            for (std::size_t k = 0; k < v.size(); ++k) {
                const double key = keyOf(m_previewRange.begin + static_cast<std::int64_t>(k));
                upper.append(QCPGraphData(key, v[k] + half));
                lower.append(QCPGraphData(key, v[k] - half));
            }
        }
        m_bandUpper[i]->data()->set(upper, true);
        m_bandLower[i]->data()->set(lower, true);
        QVector<QCPGraphData> ctx;
        if (show) {
            const Trajectory& tr = t.markers[static_cast<std::size_t>(m_marker)].traj;
            for (std::int64_t f : m_contextFrames)
                if (f >= 0 && f < static_cast<std::int64_t>(tr.frameCount()) && tr.isValid(f))
                    ctx.append(QCPGraphData(keyOf(f), coord(tr, c)[static_cast<std::size_t>(f)]));
            std::sort(
                ctx.begin(), ctx.end(), [](const QCPGraphData& a, const QCPGraphData& b) { return a.key < b.key; });
        }
        m_context[i]->data()->set(ctx, true);
        for (const Overlay& o : m_overlays) {
            auto* g = m_plot->addGraph(m_rects[i]->axis(QCPAxis::atBottom), m_rects[i]->axis(QCPAxis::atLeft));
            g->setPen(QPen(o.color, 1.8));
            g->setName(o.name);
            g->data()->set(curve(o.range, c == 0 ? o.x : (c == 1 ? o.y : o.z), c), true);
            if (c == 0)
                g->addToLegend(m_plot->legend);
            m_overlayGraphs.push_back(g);
        }
    }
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

void TracePlotWidget::rebuildEvents()
{
    for (auto* item : m_eventItems)
        m_plot->removeItem(item);
    m_eventItems.clear();
    if (!m_document->hasTrial())
        return;
    const Trial& t = m_document->trial();
    if (t.frameRate <= 0)
        return;
    for (const Event& e : t.events) {
        // C3D event times count from the file's frame 1.
        const double key = e.time * t.frameRate + 1.0;
        if (key < static_cast<double>(t.firstFrame)
            || key > static_cast<double>(t.firstFrame + static_cast<std::int64_t>(t.frameCount())))
            continue;
        const bool left = !e.context.empty() && (e.context[0] == 'L' || e.context[0] == 'l');
        const QColor color = left ? QColor(150, 40, 150) : QColor(40, 110, 150);
        for (QCPAxisRect* rect : m_rects) {
            auto* line = new QCPItemStraightLine(m_plot);
            line->setClipAxisRect(rect);
            for (QCPItemPosition* p : { line->point1, line->point2 }) {
                p->setAxes(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
                p->setAxisRect(rect);
                p->setTypeY(QCPItemPosition::ptAxisRectRatio);
            }
            line->point1->setCoords(key, 0.0);
            line->point2->setCoords(key, 1.0);
            line->setPen(QPen(color, 1, Qt::DashDotLine));
            line->setLayer(QStringLiteral("background"));
            line->setSelectable(false);
            m_eventItems.push_back(line);
        }
        // A short tag on the top plot: "L Foot Strike" -> "LFS".
        QString tag = QString::fromStdString(e.context.substr(0, 1));
        for (const QString& word : QString::fromStdString(e.label).split(QLatin1Char(' '), Qt::SkipEmptyParts))
            tag += word.at(0).toUpper();
        auto* text = new QCPItemText(m_plot);
        text->setClipAxisRect(m_rects[0]);
        text->position->setAxes(m_rects[0]->axis(QCPAxis::atBottom), m_rects[0]->axis(QCPAxis::atLeft));
        text->position->setAxisRect(m_rects[0]);
        text->position->setTypeY(QCPItemPosition::ptAxisRectRatio);
        text->position->setCoords(key, 0.0);
        text->setPositionAlignment(Qt::AlignHCenter | Qt::AlignTop);
        text->setText(tag);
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
    return m_isolated[0]->dataCount();
}

int TracePlotWidget::eventLineCount() const
{
    int n = 0;
    for (auto* item : m_eventItems)
        n += qobject_cast<QCPItemStraightLine*>(item) ? 1 : 0;
    return n;
}

int TracePlotWidget::gapBandCount() const
{
    return static_cast<int>(m_bands.size());
}

int TracePlotWidget::previewPointCount() const
{
    return m_preview[0]->dataCount();
}

int TracePlotWidget::errorBandPointCount() const
{
    return m_bandUpper[0]->dataCount();
}

double TracePlotWidget::errorBandHalfWidth() const
{
    const Trial& t = m_document->trial();
    const bool show = m_hasPreview && m_bandMm > 0.0 && m_document->hasTrial() && m_marker >= 0
        && static_cast<std::size_t>(m_marker) < t.markers.size()
        && m_previewMarker == static_cast<std::size_t>(m_marker);
    return show ? mmToUnits(m_bandMm, t.units) : 0.0;
}

int TracePlotWidget::contextPointCount() const
{
    return m_context[0]->dataCount();
}

void TracePlotWidget::setSelectedGap(FrameRange gap)
{
    m_selected = gap;
    m_hasSelection = true;
    rebuildBands();
    m_plot->replot(QCustomPlot::rpQueuedReplot);
}

void TracePlotWidget::clearSelectedGap()
{
    m_hasSelection = false;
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
    m_syncing = false;
}

std::pair<double, double> TracePlotWidget::gapZoomRange(FrameRange range) const
{
    // The gap plus at least max(3 x its length, 1 s of frames) each side, so the shape of the
    // trajectory around it shows; clamped to the trial.
    const Trial& t = m_document->trial();
    const double len = std::max<double>(1.0, static_cast<double>(range.size()));
    const double second = t.frameRate > 0 ? t.frameRate : 100.0;
    const double margin = std::max(3.0 * len, second);
    double lo = keyOf(range.begin) - 0.5 - margin;
    double hi = keyOf(range.end) - 0.5 + margin;
    const std::size_t n = m_document->hasTrial() ? t.frameCount() : 0;
    if (n > 0) {
        lo = std::max(lo, keyOf(0) - 0.5);
        hi = std::min(hi, keyOf(static_cast<std::int64_t>(n) - 1) + 0.5);
    }
    return { lo, hi };
}

void TracePlotWidget::zoomToFrames(FrameRange range)
{
    const auto [lo, hi] = gapZoomRange(range);
    m_rects[0]->axis(QCPAxis::atBottom)->setRange(lo, hi);
    rescaleY();
    m_plot->replot(QCustomPlot::rpQueuedReplot);
}

void TracePlotWidget::fitView()
{
    const std::size_t n = m_document->hasTrial() ? m_document->trial().frameCount() : 0;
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

void TracePlotWidget::rescaleY()
{
    const Trial& t = m_document->trial();
    if (!m_document->hasTrial() || m_marker < 0 || static_cast<std::size_t>(m_marker) >= t.markers.size())
        return;
    const Trajectory& tr = t.markers[static_cast<std::size_t>(m_marker)].traj;
    const auto [lo, hi] = visibleFrames();
    const auto n = static_cast<std::int64_t>(tr.frameCount());
    const std::int64_t a = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(lo)), 0, n);
    const std::int64_t b = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::ceil(hi)) + 1, 0, n);
    for (int c = 0; c < 3; ++c) {
        double mn = std::numeric_limits<double>::infinity(), mx = -mn;
        const auto& v = coord(tr, c);
        for (std::int64_t f = a; f < b; ++f) {
            if (tr.isValid(f)) {
                mn = std::min(mn, v[static_cast<std::size_t>(f)]);
                mx = std::max(mx, v[static_cast<std::size_t>(f)]);
            }
        }
        auto include = [&](FrameRange r, const std::vector<double>& p, double margin) {
            for (std::size_t k = 0; k < p.size(); ++k) {
                const std::int64_t f = r.begin + static_cast<std::int64_t>(k);
                if (f >= a && f < b) {
                    mn = std::min(mn, p[k] - margin);
                    mx = std::max(mx, p[k] + margin);
                }
            }
        };
        if (m_hasPreview && m_previewMarker == static_cast<std::size_t>(m_marker))
            include(m_previewRange, c == 0 ? m_px : (c == 1 ? m_py : m_pz), errorBandHalfWidth());
        for (const Overlay& o : m_overlays)
            include(o.range, c == 0 ? o.x : (c == 1 ? o.y : o.z), 0.0);
        if (!std::isfinite(mn))
            continue;
        const double pad = std::max(1.0, (mx - mn) * 0.08);
        m_rects[static_cast<std::size_t>(c)]->axis(QCPAxis::atLeft)->setRange(mn - pad, mx + pad);
    }
}

void TracePlotWidget::onMousePress(QMouseEvent* event)
{
    m_pressPos = event->pos();
}

void TracePlotWidget::onMouseRelease(QMouseEvent* event)
{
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
            for (const Gap& g : findGaps(m_document->trial().markers[static_cast<std::size_t>(m_marker)].traj,
                     static_cast<std::size_t>(m_marker))) {
                if (g.range.contains(f)) {
                    emit gapClicked(m_marker, g.range.begin, g.range.end);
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
    const double key = m_rects[0]->axis(QCPAxis::atBottom)->pixelToCoord(event->pos().x());
    emit hoverFrame(indexAt(key));
}

} // namespace trajfill::ui
