// SPDX-License-Identifier: GPL-3.0-or-later
#include "plot/trace_series.h"

#include <trajfill/fill/fill_method.h>
#include <trajfill/gaps/gaps.h>
#include <trajfill/model/trial.h>

#include <QStringList>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace trajfill::ui {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const std::vector<double>& coord(const Trajectory& t, int c)
{
    return c == 0 ? t.x : (c == 1 ? t.y : t.z);
}

} // namespace

std::size_t SeriesCurve::finiteCount() const
{
    return static_cast<std::size_t>(
        std::count_if(values.begin(), values.end(), [](double v) { return !std::isnan(v); }));
}

bool TraceSeries::hasMarker() const
{
    return m_trial && m_marker >= 0 && static_cast<std::size_t>(m_marker) < m_trial->markers.size();
}

void TraceSeries::setTrace(const Trial* trial, int marker)
{
    m_trial = trial;
    m_marker = marker;
    rebuildTraces();
    rebuildPreview();
}

void TraceSeries::rebuildTraces()
{
    for (auto* set : { &m_measured, &m_filled, &m_isolated })
        for (SeriesCurve& s : *set)
            s = {};
    m_gapBands.clear();
    m_fillBands.clear();
    if (!hasMarker())
        return;
    const Trial& t = *m_trial;
    const Marker& mk = t.markers[static_cast<std::size_t>(m_marker)];
    const Trajectory& tr = mk.traj;
    const std::size_t n = tr.frameCount();
    std::vector<std::uint8_t> filled(n, 0);
    for (const FillRecord& rec : t.fills) {
        if (rec.marker != mk.label || rec.isEdit())
            continue;
        m_fillBands.push_back(rec.range);
        for (std::int64_t f = std::max<std::int64_t>(0, rec.range.begin);
             f < std::min<std::int64_t>(static_cast<std::int64_t>(n), rec.range.end); ++f)
            filled[static_cast<std::size_t>(f)] = 1;
    }
    for (const Gap& g : findGaps(tr, static_cast<std::size_t>(m_marker)))
        m_gapBands.push_back(g.range);
    const bool anyFilled = std::find(filled.begin(), filled.end(), 1) != filled.end();
    std::vector<double> keys(n);
    for (std::size_t f = 0; f < n; ++f)
        keys[f] = static_cast<double>(t.toFileFrame(static_cast<std::int64_t>(f)));
    for (int c = 0; c < 3; ++c) {
        const auto i = static_cast<std::size_t>(c);
        const auto& v = coord(tr, c);
        SeriesCurve& real = m_measured[i];
        real.keys = keys;
        real.values.resize(n);
        for (std::size_t f = 0; f < n; ++f)
            real.values[f] = tr.valid[f] && !filled[f] ? v[f] : kNaN;
        if (anyFilled) {
            // Each filled stretch joins the measured samples either side, so the dashes connect.
            SeriesCurve& fill = m_filled[i];
            fill.keys = keys;
            fill.values.resize(n);
            for (std::size_t f = 0; f < n; ++f) {
                const bool near = filled[f] || (f > 0 && filled[f - 1]) || (f + 1 < n && filled[f + 1]);
                fill.values[f] = near && tr.valid[f] ? v[f] : kNaN;
            }
        }
        SeriesCurve& iso = m_isolated[i];
        for (std::size_t f = 0; f < n; ++f) {
            if (std::isnan(real.values[f]))
                continue;
            const bool before = f > 0 && !std::isnan(real.values[f - 1]);
            const bool after = f + 1 < n && !std::isnan(real.values[f + 1]);
            if (!before && !after) {
                iso.keys.push_back(keys[f]);
                iso.values.push_back(real.values[f]);
            }
        }
    }
}

void TraceSeries::setPreview(const FillOutcome* outcome)
{
    m_hasPreview = outcome != nullptr;
    m_contextFrames.clear();
    m_bandMm = outcome && outcome->estimate && std::isfinite(outcome->estimate->meanMm)
        ? std::max(0.0, outcome->estimate->meanMm)
        : 0.0;
    if (outcome) {
        m_previewMarker = outcome->patch.marker;
        m_previewRange = outcome->patch.range;
        m_previewValues = { outcome->patch.x, outcome->patch.y, outcome->patch.z };
        m_contextFrames = outcome->contextFrames;
    } else {
        m_previewValues = {};
    }
    rebuildPreview();
}

void TraceSeries::setOverlays(std::vector<TraceOverlay> overlays)
{
    m_overlays = std::move(overlays);
    rebuildPreview();
}

bool TraceSeries::previewShown() const
{
    return m_hasPreview && hasMarker() && m_previewMarker == static_cast<std::size_t>(m_marker);
}

double TraceSeries::bandHalfWidth() const
{
    return previewShown() && m_bandMm > 0.0 ? mmToUnits(m_bandMm, m_trial->units) : 0.0;
}

SeriesCurve TraceSeries::joined(FrameRange r, const std::vector<double>& v, int c) const
{
    SeriesCurve d;
    if (!hasMarker())
        return d;
    const Trial& t = *m_trial;
    const Trajectory& tr = t.markers[static_cast<std::size_t>(m_marker)].traj;
    const auto& orig = coord(tr, c);
    auto add = [&](std::int64_t f, double value) {
        d.keys.push_back(static_cast<double>(t.toFileFrame(f)));
        d.values.push_back(value);
    };
    d.keys.reserve(v.size() + 2);
    d.values.reserve(v.size() + 2);
    if (r.begin > 0 && r.begin - 1 < static_cast<std::int64_t>(tr.frameCount()) && tr.isValid(r.begin - 1))
        add(r.begin - 1, orig[static_cast<std::size_t>(r.begin - 1)]);
    for (std::size_t k = 0; k < v.size(); ++k)
        add(r.begin + static_cast<std::int64_t>(k), v[k]);
    if (r.end >= 0 && r.end < static_cast<std::int64_t>(tr.frameCount()) && tr.isValid(r.end))
        add(r.end, orig[static_cast<std::size_t>(r.end)]);
    return d;
}

void TraceSeries::rebuildPreview()
{
    for (auto* set : { &m_preview, &m_bandUpper, &m_bandLower, &m_context })
        for (SeriesCurve& s : *set)
            s = {};
    m_overlayCurves.assign(m_overlays.size(), {});
    if (!hasMarker())
        return;
    const Trial& t = *m_trial;
    const Trajectory& tr = t.markers[static_cast<std::size_t>(m_marker)].traj;
    const bool show = previewShown();
    // The band: +- the estimated mean error around the filled frames (not the frames it joins).
    const double half = bandHalfWidth();
    for (int c = 0; c < 3; ++c) {
        const auto i = static_cast<std::size_t>(c);
        const std::vector<double>& v = m_previewValues[i];
        if (show) {
            m_preview[i] = joined(m_previewRange, v, c);
            if (half > 0.0) {
                for (std::size_t k = 0; k < v.size(); ++k) {
                    const auto key =
                        static_cast<double>(t.toFileFrame(m_previewRange.begin + static_cast<std::int64_t>(k)));
                    m_bandUpper[i].keys.push_back(key);
                    m_bandUpper[i].values.push_back(v[k] + half);
                    m_bandLower[i].keys.push_back(key);
                    m_bandLower[i].values.push_back(v[k] - half);
                }
            }
            std::vector<std::int64_t> ctx;
            for (std::int64_t f : m_contextFrames)
                if (f >= 0 && f < static_cast<std::int64_t>(tr.frameCount()) && tr.isValid(f))
                    ctx.push_back(f);
            std::sort(ctx.begin(), ctx.end());
            for (std::int64_t f : ctx) {
                m_context[i].keys.push_back(static_cast<double>(t.toFileFrame(f)));
                m_context[i].values.push_back(coord(tr, c)[static_cast<std::size_t>(f)]);
            }
        }
        for (std::size_t k = 0; k < m_overlays.size(); ++k) {
            const TraceOverlay& o = m_overlays[k];
            m_overlayCurves[k][i] = joined(o.range, c == 0 ? o.x : (c == 1 ? o.y : o.z), c);
        }
    }
}

std::optional<std::pair<double, double>> TraceSeries::yRange(int c, double lo, double hi) const
{
    if (!hasMarker())
        return std::nullopt;
    const Trajectory& tr = m_trial->markers[static_cast<std::size_t>(m_marker)].traj;
    const auto n = static_cast<std::int64_t>(tr.frameCount());
    // Every frame with any part of it in view: [floor(lo), ceil(hi)].
    const std::int64_t a = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(lo)), 0, n);
    const std::int64_t b = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::ceil(hi)) + 1, 0, n);
    double mn = std::numeric_limits<double>::infinity(), mx = -mn;
    auto take = [&](double v, double margin) {
        if (std::isfinite(v)) {
            mn = std::min(mn, v - margin);
            mx = std::max(mx, v + margin);
        }
    };
    const auto& v = coord(tr, c);
    for (std::int64_t f = a; f < b; ++f)
        if (tr.isValid(f))
            take(v[static_cast<std::size_t>(f)], 0.0); // measured and filled alike
    auto include = [&](FrameRange r, const std::vector<double>& p, double margin) {
        for (std::size_t k = 0; k < p.size(); ++k) {
            const std::int64_t f = r.begin + static_cast<std::int64_t>(k);
            if (f >= a && f < b)
                take(p[k], margin);
        }
    };
    if (previewShown())
        include(m_previewRange, m_previewValues[idx(c)], bandHalfWidth());
    for (const TraceOverlay& o : m_overlays)
        include(o.range, c == 0 ? o.x : (c == 1 ? o.y : o.z), 0.0);
    if (!std::isfinite(mn))
        return std::nullopt;
    const double span = mx - mn;
    const double minSpan = mmToUnits(1.0, m_trial->units);
    const double pad = std::max(span * kYMargin, (minSpan - span) / 2.0);
    return std::make_pair(mn - pad, mx + pad);
}

std::vector<double> TraceSeries::missingStrip(const Trial& t, std::size_t maxBins)
{
    const std::size_t n = t.frameCount();
    if (n == 0 || t.markers.empty() || maxBins == 0)
        return {};
    const std::size_t bins = std::min<std::size_t>(n, maxBins);
    std::vector<double> missing(n, 0.0);
    for (const Marker& mk : t.markers) {
        const auto& valid = mk.traj.valid;
        for (std::size_t f = 0; f < n && f < valid.size(); ++f)
            missing[f] += valid[f] ? 0.0 : 1.0;
    }
    std::vector<double> out(bins, 0.0);
    const double markers = static_cast<double>(t.markers.size());
    for (std::size_t f = 0; f < n; ++f) {
        const std::size_t b = f * bins / n;
        out[b] = std::max(out[b], missing[f] / markers);
    }
    return out;
}

double TraceSeries::stripValueAt(const std::vector<double>& bins, std::size_t frames, std::int64_t index)
{
    if (frames == 0 || index < 0 || static_cast<std::size_t>(index) >= frames || bins.empty())
        return 0.0;
    return bins[static_cast<std::size_t>(index) * bins.size() / frames];
}

std::pair<double, double> TraceSeries::gapZoomRange(const Trial& t, FrameRange range, std::int64_t minContext)
{
    // The gap plus max(3 x its length, kMinGapContext frames) each side: enough of the
    // trajectory around it to judge a fill, while the gap keeps a readable share of the plot
    // (a 1-frame gap is 1/21 of the view, a long one 1/7). A very long gap gets at most
    // kMaxContextSeconds each side, or its own length if longer. Clamped to the trial.
    const std::int64_t len = std::max<std::int64_t>(1, range.size());
    const auto cap = std::max(
        len, static_cast<std::int64_t>(std::llround(kMaxContextSeconds * (t.frameRate > 0 ? t.frameRate : 100.0))));
    const auto margin = static_cast<double>(std::min(std::max(3 * len, minContext), std::max(cap, minContext)));
    double lo = static_cast<double>(t.toFileFrame(range.begin)) - 0.5 - margin;
    double hi = static_cast<double>(t.toFileFrame(range.begin + len)) - 0.5 + margin;
    const std::size_t n = t.frameCount();
    if (n > 0) {
        lo = std::max(lo, static_cast<double>(t.toFileFrame(0)) - 0.5);
        hi = std::min(hi, static_cast<double>(t.toFileFrame(static_cast<std::int64_t>(n) - 1)) + 0.5);
    }
    return { lo, hi };
}

std::vector<EventMark> TraceSeries::eventMarks(const Trial& t)
{
    std::vector<EventMark> out;
    if (t.frameRate <= 0)
        return out;
    for (const Event& e : t.events) {
        // C3D event times count from the file's frame 1.
        const double key = e.time * t.frameRate + 1.0;
        if (key < static_cast<double>(t.firstFrame)
            || key > static_cast<double>(t.firstFrame + static_cast<std::int64_t>(t.frameCount())))
            continue;
        EventMark m;
        m.key = key;
        m.left = !e.context.empty() && (e.context[0] == 'L' || e.context[0] == 'l');
        // A short tag: "L Foot Strike" -> "LFS".
        m.tag = QString::fromStdString(e.context.substr(0, 1));
        for (const QString& word : QString::fromStdString(e.label).split(QLatin1Char(' '), Qt::SkipEmptyParts))
            m.tag += word.at(0).toUpper();
        out.push_back(std::move(m));
    }
    return out;
}

double TraceSeries::mmToUnits(double mm, const std::string& units)
{
    if (units == "m")
        return mm / 1000.0;
    if (units == "cm")
        return mm / 10.0;
    return mm;
}

} // namespace trajfill::ui
