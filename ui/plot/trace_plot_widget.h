// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "plot/trace_series.h"

#include <trajfill/model/frame_range.h>

#include <QColor>
#include <QString>
#include <QWidget>

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

class QCustomPlot;
class QCPAxisRect;
class QCPGraph;
class QCPColorMap;
class QCPItemRect;
class QCPItemStraightLine;
class QCPItemText;
class QCPAbstractItem;
class QCPRange;
class QMouseEvent;
class QResizeEvent;
class QWheelEvent;

namespace trajfill {
struct FillOutcome;
}

namespace trajfill::ui {

class Document;

/// The x, y and z traces of one marker in three stacked axis rects sharing one time axis
/// (frames below, seconds above), with a strip on top showing where any marker is missing.
/// Gaps are shaded bands, filled stretches dashed, the preview red over the measured green,
/// context frames circled, and a translucent red band of +- the estimated error around a
/// preview that carries one (auto). The widget never edits the document; clicks go out as signals.
///
/// What is drawn is computed by TraceSeries (no widget); this class only draws it. The y range
/// of each plot follows the visible frames (measured, fill, preview and overlays, with a margin)
/// as the user zooms or pans the time axis, until the user wheels over a y axis: then the y
/// ranges stay where the user put them until fitView() or zoomToFrames() (F, Z).
class TracePlotWidget : public QWidget
{
    Q_OBJECT
public:
    /// A fill drawn over the traces (the compare view): samples for frames [range).
    using Overlay = TraceOverlay;

    explicit TracePlotWidget(Document* document, QWidget* parent = nullptr);
    ~TracePlotWidget() override;

    void setMarker(int marker);
    int marker() const { return m_marker; }

    /// Draw this outcome as the preview (nullptr clears it), with a band of +- its estimated
    /// error (FillOutcome::estimate, mean) when it has one.
    void setPreview(const FillOutcome* outcome);
    void setOverlays(const std::vector<Overlay>& overlays);
    void setSelectedGap(FrameRange gap);
    void clearSelectedGap();
    /// A note drawn over the traces at this gap (a refusal's reason); empty text hides it.
    void setMessage(const QString& text, FrameRange at = {});
    QString message() const;
    void setCursorFrame(std::int64_t index);
    std::int64_t cursorFrame() const { return m_cursor; }

    /// Show frames [range) with context each side (TraceSeries::gapZoomRange), the y ranges
    /// following the data again.
    void zoomToFrames(FrameRange range);
    /// The key range (file frame numbers) zoomToFrames(range) shows.
    std::pair<double, double> gapZoomRange(FrameRange range) const;
    /// Below this many visible frames (and with at least 3 pixels per frame), every measured
    /// sample is also drawn as a dot.
    static constexpr double kDotsBelowFrames = 400.0;
    /// The plots' minimum height in pixels (the strip, three plots of ~90 px, axes and legend).
    static constexpr int kMinimumPlotHeight = 470;
    /// True while measured samples are drawn as dots (zoomed in below kDotsBelowFrames).
    bool sampleDotsShown() const { return m_sampleDots; }
    /// Measured samples of the x trace with no measured neighbour (always drawn as dots).
    int isolatedSampleCount() const;
    /// The whole trial, the y ranges following the data again.
    void fitView();
    /// The visible range as 0-based frame indexes.
    std::pair<double, double> visibleFrames() const;
    /// The y range shown by plot `axis` (0 x, 1 y, 2 z).
    std::pair<double, double> valueRange(int axis) const;
    /// True after the user zoomed a y axis (wheel over it): the y ranges no longer follow the
    /// visible frames until fitView() or zoomToFrames().
    bool yZoomedByUser() const { return m_yManual; }
    /// What the plots draw.
    const TraceSeries& series() const { return m_series; }

    QCustomPlot* plot() const { return m_plot; }
    /// The plot as a plain widget (for code that does not include qcustomplot.h).
    QWidget* plotWidget() const;
    /// Mean wall time of `count` immediate full replots, in ms (for --measure).
    double measureReplotMs(int count = 5);
    /// Where frame `index` (0-based) of coordinate `axis` (0 x, 1 y, 2 z) is drawn, in the
    /// plot widget's pixels, at mid height of that plot (for tests that click).
    QPoint pixelOf(std::int64_t index, int axis) const;
    /// The data area of plot `axis` (0 x, 1 y, 2 z) in the plot widget's pixels; its y axis
    /// and tick labels are just left of it.
    QRect plotRectOf(int axis) const;
    /// The frame range the user selected with Shift+drag over the plots (0-based, half-open;
    /// empty when none): what Delete, Swap, Smooth and Crop act on.
    FrameRange selectedRange() const { return m_range; }
    void setSelectedRange(FrameRange range);
    void clearSelectedRange() { setSelectedRange({}); }
    /// The missing-marker strip (plotWidget() coordinates): a drag in it scrubs the cursor.
    QRect stripRect() const;
    // Counts of what is drawn, read from series() (older tests use them).
    int eventLineCount() const;
    int previewPointCount() const;
    /// Samples of the error band drawn on the x plot (0 when no band is shown).
    int errorBandPointCount() const;
    /// Half-width of the error band in the trial's units (0 when no band is shown).
    double errorBandHalfWidth() const;
    /// The estimated error in mm converted to the trial's units ("m", "cm", else mm).
    static double mmToUnits(double mm, const std::string& units);
    int contextPointCount() const;
    /// Fraction of markers missing in the strip's cell holding this frame (0..1).
    double stripValueAt(std::int64_t index) const;

    /// Pixel rows of the y tick labels of plot `axis` as last drawn (top to bottom).
    std::vector<int> yTickPixels(int axis) const;
    /// Columns the legend is laid out in (as many as fit the plot's width).
    int legendColumns() const;
    /// True when every legend entry got at least the width its name needs (as last drawn).
    bool legendEntriesFit() const;

protected:
    bool eventFilter(QObject* watched, QEvent* event) override;
    void resizeEvent(QResizeEvent* event) override;

signals:
    void gapClicked(int marker, qint64 begin, qint64 end);
    /// The Shift+drag range selection changed (empty range: cleared).
    void rangeSelected(trajfill::FrameRange range);
    /// A right click over the plots, at this frame (0-based; -1 outside the trial).
    void contextMenuRequested(const QPoint& globalPos, qint64 frame);
    void hoverFrame(qint64 index);
    void cursorFrameChanged(qint64 index);

private:
    void buildLayout();
    void rebuildAll();
    void rebuildTraces();
    void rebuildBands();
    void rebuildStrip();
    void rebuildPreview();
    void rebuildEvents();
    void onRangeChanged(const QCPRange& range);
    void onMousePress(QMouseEvent* event);
    void onMouseRelease(QMouseEvent* event);
    void onMouseMove(QMouseEvent* event);
    /// Fit each y axis to the visible frames, unless the user zoomed y.
    void followY();
    void rescaleY();
    bool wheelOverYAxis(QWheelEvent* event);
    /// Fewer y ticks on short plots, so their labels never overlap.
    void fitTicks();
    /// Move the time cursor to the frame under x (a drag in the strip).
    void scrubTo(int x);
    /// The frame under widget column x, clamped to the trial.
    std::int64_t frameAtX(int x) const;
    void rebuildRangeBands();
    /// "x (mm)": the trial's units on the y axes.
    void updateAxisLabels();
    /// As many legend columns as the widest entry allows, so no name is clipped.
    void fitLegend();
    void updateSampleDots(double visibleFrames);
    double keyOf(std::int64_t index) const;
    std::int64_t indexAt(double key) const;
    QCPItemRect* addBand(QCPAxisRect* rect, FrameRange range, const QColor& color);

    Document* m_document;
    QCustomPlot* m_plot;
    QCPAxisRect* m_stripRect = nullptr;
    std::array<QCPAxisRect*, 3> m_rects {};
    std::array<QCPGraph*, 3> m_real {};
    std::array<QCPGraph*, 3> m_filled {};
    std::array<QCPGraph*, 3> m_preview {};
    std::array<QCPGraph*, 3> m_bandUpper {}; ///< filled down to m_bandLower (setChannelFillGraph)
    std::array<QCPGraph*, 3> m_bandLower {};
    std::array<QCPGraph*, 3> m_context {};
    std::array<QCPGraph*, 3> m_isolated {};
    std::array<QCPItemStraightLine*, 3> m_cursorLines {};
    std::vector<QCPGraph*> m_overlayGraphs;
    std::vector<QCPItemRect*> m_bands;
    std::vector<QCPAbstractItem*> m_eventItems;
    QCPColorMap* m_strip = nullptr;
    QCPItemText* m_message = nullptr;
    std::vector<double> m_stripValues;

    TraceSeries m_series;
    int m_marker = -1;
    std::int64_t m_cursor = -1;
    bool m_syncing = false;
    bool m_sampleDots = false;
    bool m_yManual = false;
    QPoint m_pressPos;
    bool m_scrubbing = false; ///< a left drag that began in the missing strip moves the cursor
    FrameRange m_range; ///< the Shift+drag selection
    std::int64_t m_rangeAnchor = -1; ///< >= 0 while a Shift+drag selects: the frame it began at
    std::vector<QCPItemRect*> m_rangeBands;
};

} // namespace trajfill::ui
