// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/model/frame_range.h>

#include <QColor>
#include <QString>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace trajfill {
struct Trial;
struct FillOutcome;
} // namespace trajfill

namespace trajfill::ui {

/// A curve as drawn: keys are the file's frame numbers; a NaN value breaks the line.
struct SeriesCurve
{
    std::vector<double> keys, values;

    std::size_t size() const { return keys.size(); }
    bool empty() const { return keys.empty(); }
    /// Points whose value is not NaN.
    std::size_t finiteCount() const;
};

/// A fill drawn over the traces (the compare view): samples for frames [range).
struct TraceOverlay
{
    QString name;
    QColor color;
    Qt::PenStyle dash = Qt::SolidLine;
    FrameRange range;
    std::vector<double> x, y, z;
};

/// One event line (C3D events), at a key, with a short tag ("LFS").
struct EventMark
{
    double key = 0.0;
    bool left = false;
    QString tag;
};

/// What the trace plot of one marker shows, computed from the trial without any widget: the
/// measured x/y/z with NaN breaks at gaps and filled frames, the filled stretches joined to
/// their measured neighbours, isolated samples, the preview and its error band, context frames,
/// overlays, the gap and fill bands, the missing strip, and the y range of any visible stretch.
/// TracePlotWidget only draws it.
class TraceSeries
{
public:
    /// Share of the visible value span added above and below by yRange().
    static constexpr double kYMargin = 0.08;

    /// The trial (null = none) and the marker shown (-1 = none). Recomputes the traces, bands,
    /// preview and overlay curves; the trial must outlive its use here.
    void setTrace(const Trial* trial, int marker);
    /// Recompute after the marker's samples or fills changed.
    void refresh() { setTrace(m_trial, m_marker); }
    const Trial* trial() const { return m_trial; }
    int marker() const { return m_marker; }
    bool hasMarker() const;

    /// The preview (a copy); nullptr clears it. Shown only while its marker is the one shown.
    void setPreview(const FillOutcome* outcome);
    void clearPreview() { setPreview(nullptr); }
    void setOverlays(std::vector<TraceOverlay> overlays);
    void setSelection(std::optional<FrameRange> selection) { m_selection = selection; }

    // Coordinate c: 0 x, 1 y, 2 z.
    const SeriesCurve& measured(int c) const { return m_measured[idx(c)]; }
    /// Filled frames and the measured frame either side of each filled stretch; NaN elsewhere
    /// (empty when the marker has no fill).
    const SeriesCurve& filled(int c) const { return m_filled[idx(c)]; }
    /// Measured samples with no measured neighbour: a line cannot show them, a dot does.
    const SeriesCurve& isolated(int c) const { return m_isolated[idx(c)]; }
    /// The preview joined to the measured frame just before and after it.
    const SeriesCurve& preview(int c) const { return m_preview[idx(c)]; }
    const SeriesCurve& bandUpper(int c) const { return m_bandUpper[idx(c)]; }
    const SeriesCurve& bandLower(int c) const { return m_bandLower[idx(c)]; }
    const SeriesCurve& context(int c) const { return m_context[idx(c)]; }
    const std::vector<TraceOverlay>& overlays() const { return m_overlays; }
    /// Overlay k joined to the measured neighbours, coordinate c.
    const SeriesCurve& overlay(std::size_t k, int c) const { return m_overlayCurves[k][idx(c)]; }
    bool previewShown() const;
    /// Half-width of the preview's error band in the trial's units (0 = no band).
    double bandHalfWidth() const;

    const std::vector<FrameRange>& gapBands() const { return m_gapBands; }
    const std::vector<FrameRange>& fillBands() const { return m_fillBands; }
    std::optional<FrameRange> selection() const { return m_selection; }

    /// The y range that shows coordinate c over frames [lo, hi] (0-based, fractional): the
    /// measured and filled samples, the preview with its band and the overlays there, plus
    /// kYMargin of the span each side (at least 1 mm in all, in the trial's units); nullopt
    /// when nothing is drawn there.
    std::optional<std::pair<double, double>> yRange(int c, double lo, double hi) const;

    /// Share of markers missing per bin (at most maxBins bins over the trial; each bin the
    /// worst frame in it).
    static std::vector<double> missingStrip(const Trial& trial, std::size_t maxBins = 2000);
    /// The bin of missingStrip() holding frame `index` of a trial of `frames` frames.
    static double stripValueAt(const std::vector<double>& bins, std::size_t frames, std::int64_t index);
    /// The key range (file frame numbers) that shows gap `range` with context each side:
    /// max(3 x its length, minContext frames), capped at max(its length, kMaxContextSeconds of
    /// frames), clamped to the trial.
    static std::pair<double, double> gapZoomRange(
        const Trial& trial, FrameRange range, std::int64_t minContext = kMinGapContext);
    static constexpr std::int64_t kMinGapContext = 10;
    static constexpr double kMaxContextSeconds = 2.0;
    static std::vector<EventMark> eventMarks(const Trial& trial);
    /// The estimated error in mm converted to the trial's units ("m", "cm", else mm).
    static double mmToUnits(double mm, const std::string& units);

private:
    static std::size_t idx(int c) { return static_cast<std::size_t>(c < 0 ? 0 : (c > 2 ? 2 : c)); }
    void rebuildTraces();
    void rebuildPreview();
    SeriesCurve joined(FrameRange r, const std::vector<double>& v, int c) const;

    const Trial* m_trial = nullptr;
    int m_marker = -1;
    std::array<SeriesCurve, 3> m_measured, m_filled, m_isolated, m_preview, m_bandUpper, m_bandLower, m_context;
    std::vector<std::array<SeriesCurve, 3>> m_overlayCurves;
    std::vector<FrameRange> m_gapBands, m_fillBands;
    std::optional<FrameRange> m_selection;
    std::vector<TraceOverlay> m_overlays;

    // The preview as drawn (a copy: the controller may drop its outcome at any time).
    bool m_hasPreview = false;
    std::size_t m_previewMarker = 0;
    FrameRange m_previewRange;
    std::array<std::vector<double>, 3> m_previewValues;
    double m_bandMm = 0.0; ///< the preview's estimated error (mean, mm); 0 = no band
    std::vector<std::int64_t> m_contextFrames;
};

} // namespace trajfill::ui
