// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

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
class TracePlotWidget : public QWidget
{
    Q_OBJECT
public:
    /// A fill drawn over the traces (the compare view): samples for frames [range).
    struct Overlay
    {
        QString name;
        QColor color;
        FrameRange range;
        std::vector<double> x, y, z;
    };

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

    /// Show frames [range) with context each side: max(3 x its length, 1 s of frames),
    /// clamped to the trial.
    void zoomToFrames(FrameRange range);
    /// The key range (file frame numbers) zoomToFrames(range) shows.
    std::pair<double, double> gapZoomRange(FrameRange range) const;
    /// Below this many visible frames (and with at least 3 pixels per frame), every measured
    /// sample is also drawn as a dot.
    static constexpr double kDotsBelowFrames = 400.0;
    /// True while measured samples are drawn as dots (zoomed in below kDotsBelowFrames).
    bool sampleDotsShown() const { return m_sampleDots; }
    /// Measured samples of the x trace with no measured neighbour (always drawn as dots).
    int isolatedSampleCount() const;
    void fitView();
    /// The visible range as 0-based frame indexes.
    std::pair<double, double> visibleFrames() const;

    QCustomPlot* plot() const { return m_plot; }
    /// The plot as a plain widget (for code that does not include qcustomplot.h).
    QWidget* plotWidget() const;
    /// Mean wall time of `count` immediate full replots, in ms (for --measure).
    double measureReplotMs(int count = 5);
    /// Where frame `index` (0-based) of coordinate `axis` (0 x, 1 y, 2 z) is drawn, in the
    /// plot widget's pixels, at mid height of that plot (for tests that click).
    QPoint pixelOf(std::int64_t index, int axis) const;
    int gapBandCount() const;
    int eventLineCount() const;
    int previewPointCount() const;
    /// Samples of the error band drawn on the x plot (0 when no band is shown).
    int errorBandPointCount() const;
    /// Half-width of the error band in the trial's units (0 when no band is shown).
    double errorBandHalfWidth() const;
    /// The estimated error in mm converted to the trial's units ("m", "cm", else mm).
    static double mmToUnits(double mm, const std::string& units);
    int overlayGraphCount() const { return static_cast<int>(m_overlayGraphs.size()); }
    int contextPointCount() const;
    /// Fraction of markers missing in the strip's cell holding this frame (0..1).
    double stripValueAt(std::int64_t index) const;

signals:
    void gapClicked(int marker, qint64 begin, qint64 end);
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
    void rescaleY();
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
    std::vector<QCPItemRect*> m_selectionBands;
    std::vector<QCPAbstractItem*> m_eventItems;
    QCPColorMap* m_strip = nullptr;
    QCPItemText* m_message = nullptr;
    std::vector<double> m_stripValues;

    int m_marker = -1;
    std::int64_t m_cursor = -1;
    FrameRange m_selected;
    bool m_hasSelection = false;
    bool m_syncing = false;
    bool m_sampleDots = false;
    QPoint m_pressPos;

    // The preview as drawn (a copy: the controller may drop its outcome at any time).
    bool m_hasPreview = false;
    std::size_t m_previewMarker = 0;
    FrameRange m_previewRange;
    std::vector<double> m_px, m_py, m_pz;
    double m_bandMm = 0.0; ///< the preview's estimated error (mean, mm); 0 = no band
    std::vector<std::int64_t> m_contextFrames;
    std::vector<Overlay> m_overlays;
};

} // namespace trajfill::ui
