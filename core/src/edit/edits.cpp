// SPDX-License-Identifier: GPL-3.0-or-later
// Trajectory repair edits: sample edits as TrajectoryPatch values, structural edits in place,
// and the zero-lag Butterworth low-pass of the smoothing edit (docs/edit.md).
#include "io/c3d/c3d_params.h"

#include <trajfill/edit/edits.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <utility>

namespace trajfill::edit {

namespace {

Error invalid(std::string message)
{
    return makeError(ErrorCode::InvalidArgument, std::move(message));
}

/// "frames 120-130" / "frame 120", in the file's numbering.
std::string framesText(const Trial& trial, FrameRange r)
{
    const std::int64_t a = trial.toFileFrame(r.begin), b = trial.toFileFrame(r.end - 1);
    return a == b ? "frame " + std::to_string(a) : "frames " + std::to_string(a) + "-" + std::to_string(b);
}

Status checkMarker(const Trial& trial, std::size_t marker)
{
    if (marker >= trial.markers.size())
        return invalid("marker index " + std::to_string(marker) + " is out of range (the trial has "
            + std::to_string(trial.markers.size()) + " points)");
    return Ok {};
}

Status checkRange(const Trial& trial, FrameRange r)
{
    const auto n = static_cast<std::int64_t>(trial.frameCount());
    if (r.empty())
        return invalid("the frame range is empty");
    if (r.begin < 0 || r.end > n)
        return invalid("frames " + std::to_string(trial.toFileFrame(r.begin)) + "-"
            + std::to_string(trial.toFileFrame(r.end - 1)) + " are not all in the trial (frames "
            + std::to_string(trial.toFileFrame(0)) + "-" + std::to_string(trial.toFileFrame(n - 1)) + ")");
    return Ok {};
}

Status checkMarkerRange(const Trial& trial, std::size_t marker, FrameRange r)
{
    if (auto st = checkMarker(trial, marker); !st)
        return st;
    return checkRange(trial, r);
}

/// A patch that gives `marker` over [r) the samples `src` has there (residuals and camera masks included, so a
/// second swapWith restores both trajectories exactly).
TrajectoryPatch copyOf(const Trajectory& src, std::size_t marker, FrameRange r)
{
    const auto b = static_cast<std::ptrdiff_t>(r.begin), e = static_cast<std::ptrdiff_t>(r.end);
    TrajectoryPatch p = TrajectoryPatch::filled(marker, r, std::vector<double>(src.x.begin() + b, src.x.begin() + e),
        std::vector<double>(src.y.begin() + b, src.y.begin() + e),
        std::vector<double>(src.z.begin() + b, src.z.begin() + e));
    p.valid.assign(src.valid.begin() + b, src.valid.begin() + e);
    if (src.hasResidual())
        p.residual.assign(src.residual.begin() + b, src.residual.begin() + e);
    if (!src.cameraMask.empty())
        p.cameraMask.assign(src.cameraMask.begin() + b, src.cameraMask.begin() + e);
    return p;
}

/// A patch that makes `marker` missing over [r) (as Trajectory::clear: 0,0,0, residual -1, camera mask 0).
TrajectoryPatch missing(std::size_t marker, FrameRange r)
{
    const auto n = static_cast<std::size_t>(r.size());
    TrajectoryPatch p = TrajectoryPatch::filled(
        marker, r, std::vector<double>(n, 0.0), std::vector<double>(n, 0.0), std::vector<double>(n, 0.0));
    p.valid.assign(n, 0);
    return p;
}

/// Two markers of the trial, different, and a range in it; `what` says what cannot be done with one marker.
Status checkPair(const Trial& trial, std::size_t a, std::size_t b, FrameRange r, const char* what)
{
    if (auto st = checkMarkerRange(trial, a, r); !st)
        return st;
    if (auto st = checkMarker(trial, b); !st)
        return st;
    if (a == b)
        return invalid(std::string("a marker cannot be ") + what + " itself (" + trial.markers[a].label + ")");
    return Ok {};
}

template <typename... Patches>
std::vector<TrajectoryPatch> patchList(Patches&&... patches)
{
    std::vector<TrajectoryPatch> out;
    (out.push_back(std::forward<Patches>(patches)), ...);
    return out;
}

FillRecord record(const Trial& trial, std::size_t marker, FrameRange r, std::string method,
    std::map<std::string, std::string> params = {}, std::string note = {})
{
    FillRecord rec;
    rec.marker = trial.markers[marker].label;
    rec.range = r;
    rec.method = std::move(method);
    rec.params = std::move(params);
    rec.note = std::move(note);
    return rec;
}

FrameRange wholeTrial(const Trial& trial)
{
    return { 0, static_cast<std::int64_t>(trial.frameCount()) };
}

std::string number(double v)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

// --- Butterworth design (docs/edit.md)

/// One second-order (or, with b2 = a2 = 0, first-order) section, a0 = 1, direct form II transposed.
struct Section
{
    double b0 = 1, b1 = 0, b2 = 0, a1 = 0, a2 = 0;
};

/// The sections of a digital low-pass Butterworth of order m whose prewarped analog cutoff is `omega`
/// (s = (1 - z^-1) / (1 + z^-1), so a digital frequency f maps to tan(pi f / fs)). The analog prototype is
/// prod_k (s^2 + 2 sin((2k-1) pi / (2m)) s + 1), times (s + 1) for odd m, scaled to the cutoff.
std::vector<Section> designLowPass(int m, double omega)
{
    std::vector<Section> out;
    const double w2 = omega * omega;
    for (int k = 1; k <= m / 2; ++k) {
        const double q = 2.0 * std::sin((2.0 * k - 1.0) * std::numbers::pi / (2.0 * m));
        const double a0 = 1.0 + q * omega + w2;
        Section s;
        s.b0 = w2 / a0;
        s.b1 = 2.0 * w2 / a0;
        s.b2 = w2 / a0;
        s.a1 = (2.0 * w2 - 2.0) / a0;
        s.a2 = (1.0 - q * omega + w2) / a0;
        out.push_back(s);
    }
    if (m % 2 == 1) {
        const double a0 = 1.0 + omega;
        Section s;
        s.b0 = omega / a0;
        s.b1 = omega / a0;
        s.a1 = (omega - 1.0) / a0;
        out.push_back(s);
    }
    return out;
}

/// One causal pass through the cascade, each section started in its steady state for the line through the
/// signal's first samples (value and slope), so a constant or a line passes without a transient. Every section
/// has unit gain at 0 Hz; its steady response to a line x0 + d n is x0 + d (n - tau), tau its delay at 0 Hz.
void filterPass(const std::vector<Section>& sections, std::vector<double>& v)
{
    if (v.size() < 2)
        return;
    const std::size_t span = std::min<std::size_t>(v.size() - 1, 10);
    for (const Section& s : sections) {
        const double x0 = v.front();
        const double d = (v[span] - v[0]) / static_cast<double>(span);
        const double tau = (s.b1 + 2.0 * s.b2) / (s.b0 + s.b1 + s.b2) - (s.a1 + 2.0 * s.a2) / (1.0 + s.a1 + s.a2);
        const double y0 = x0 - d * tau, y1 = x0 + d * (1.0 - tau);
        double z1 = y0 - s.b0 * x0;
        double z2 = (y1 - s.b0 * (x0 + d)) - s.b1 * x0 + s.a1 * y0;
        for (double& x : v) {
            const double in = x;
            const double y = s.b0 * in + z1;
            z1 = s.b1 * in - s.a1 * y + z2;
            z2 = s.b2 * in - s.a2 * y;
            x = y;
        }
    }
}

} // namespace

bool isEditRecord(const FillRecord& record)
{
    return record.isEdit();
}

std::size_t butterworthPadding(std::size_t samples, double rateHz, ButterworthOptions options)
{
    if (samples < 2)
        return 0;
    // Three times the filter length (scipy's filtfilt default), or two periods of the cutoff when that is
    // longer: the transient of the pad's start has died out before the signal begins.
    const auto byOrder = static_cast<std::size_t>(3 * (options.order / 2 + 1));
    const double periods = options.cutoffHz > 0 ? 2.0 * rateHz / options.cutoffHz : 0.0;
    const auto byCutoff = std::isfinite(periods) && periods > 0 ? static_cast<std::size_t>(std::ceil(periods)) : 0;
    return std::max(byOrder, byCutoff);
}

double butterworthPassCutoffHz(double rateHz, ButterworthOptions options)
{
    const int m = options.order / 2;
    const double c = std::pow(std::sqrt(2.0) - 1.0, 1.0 / (2.0 * m));
    return rateHz / std::numbers::pi * std::atan(std::tan(std::numbers::pi * options.cutoffHz / rateHz) / c);
}

Result<std::vector<double>> butterworthFiltFilt(
    const std::vector<double>& signal, double rateHz, ButterworthOptions options)
{
    if (!(rateHz > 0) || !std::isfinite(rateHz))
        return invalid("smoothing needs a positive frame rate (the trial has " + number(rateHz) + " Hz)");
    if (options.order != 2 && options.order != 4 && options.order != 6 && options.order != 8)
        return invalid("the Butterworth order must be 2, 4, 6 or 8 (the order of the zero-lag result), not "
            + std::to_string(options.order));
    if (!(options.cutoffHz > 0) || !std::isfinite(options.cutoffHz) || options.cutoffHz >= rateHz / 2.0)
        return invalid("the cutoff must be above 0 and below half the frame rate (" + number(rateHz / 2.0)
            + " Hz), not " + number(options.cutoffHz) + " Hz");
    const std::size_t n = signal.size();
    if (n < 2)
        return signal;

    // Each pass has order m = order / 2. The two passes square its magnitude, |H|^2 = 1 / (1 + (W / Wc)^2m)
    // becomes its square; it is 1/2 where (W / Wc)^2m = sqrt(2) - 1. So that the result's -3 dB point is the
    // cutoff asked for, each pass is designed at the prewarped W = tan(pi fc / fs) divided by
    // C = (sqrt(2) - 1)^(1/2m) (Winter's correction, (2^(1/n) - 1)^(1/4) for n = 2 passes of order 2).
    const int m = options.order / 2;
    const double c = std::pow(std::sqrt(2.0) - 1.0, 1.0 / (2.0 * m));
    const double omega = std::tan(std::numbers::pi * options.cutoffHz / rateHz) / c;
    const std::vector<Section> sections = designLowPass(m, omega);

    // Odd reflection about each end: the signal continued by its own mirror image turned upside down keeps its
    // value and slope at the end, so the ends do not ring. A signal shorter than the padding is reflected again
    // (the reflection of the reflection), so a short run gets the whole padding too and a line stays a line.
    const std::size_t pad = butterworthPadding(n, rateHz, options);
    std::vector<double> v = signal;
    for (std::size_t have = 0; have < pad;) {
        const std::size_t k = std::min(pad - have, v.size() - 1);
        std::vector<double> left(k), right(k);
        for (std::size_t i = 1; i <= k; ++i) {
            left[k - i] = 2.0 * v.front() - v[i];
            right[i - 1] = 2.0 * v.back() - v[v.size() - 1 - i];
        }
        v.insert(v.begin(), left.begin(), left.end());
        v.insert(v.end(), right.begin(), right.end());
        have += k;
    }

    filterPass(sections, v);
    std::reverse(v.begin(), v.end());
    filterPass(sections, v);
    std::reverse(v.begin(), v.end());
    return std::vector<double>(
        v.begin() + static_cast<std::ptrdiff_t>(pad), v.begin() + static_cast<std::ptrdiff_t>(pad + n));
}

Result<std::vector<TrajectoryPatch>> deleteRange(const Trial& trial, std::size_t marker, FrameRange range)
{
    if (auto st = checkMarkerRange(trial, marker, range); !st)
        return st.error();
    TrajectoryPatch p = missing(marker, range);
    p.records.push_back(record(trial, marker, range, "edit-delete"));
    return patchList(std::move(p));
}

Result<std::vector<TrajectoryPatch>> swapRange(const Trial& trial, std::size_t a, std::size_t b, FrameRange range)
{
    if (auto st = checkPair(trial, a, b, range, "swapped with"); !st)
        return st.error();
    TrajectoryPatch pa = copyOf(trial.markers[b].traj, a, range);
    TrajectoryPatch pb = copyOf(trial.markers[a].traj, b, range);
    pa.records.push_back(record(trial, a, range, "edit-swap", { { "with", trial.markers[b].label } }));
    pb.records.push_back(record(trial, b, range, "edit-swap", { { "with", trial.markers[a].label } }));
    return patchList(std::move(pa), std::move(pb));
}

Result<std::vector<TrajectoryPatch>> assignRange(const Trial& trial, std::size_t from, std::size_t to, FrameRange range)
{
    if (auto st = checkPair(trial, from, to, range, "assigned to"); !st)
        return st.error();
    const Trajectory& src = trial.markers[from].traj;
    const Trajectory& dst = trial.markers[to].traj;
    bool any = false;
    for (std::int64_t f = range.begin; f < range.end; ++f) {
        if (dst.isValid(f))
            return invalid(trial.markers[to].label + " already has a sample at frame "
                + std::to_string(trial.toFileFrame(f)) + "; delete it first or choose frames where it is missing");
        any = any || src.isValid(f);
    }
    if (!any)
        return invalid(trial.markers[from].label + " has no sample in " + framesText(trial, range) + " to assign");
    TrajectoryPatch pt = copyOf(src, to, range);
    TrajectoryPatch pf = missing(from, range);
    pt.records.push_back(record(trial, to, range, "edit-assign", { { "from", trial.markers[from].label } }));
    pf.records.push_back(record(trial, from, range, "edit-assign", { { "to", trial.markers[to].label } }));
    return patchList(std::move(pt), std::move(pf));
}

Result<std::vector<TrajectoryPatch>> smoothRange(
    const Trial& trial, std::size_t marker, FrameRange range, ButterworthOptions options)
{
    if (auto st = checkMarkerRange(trial, marker, range); !st)
        return st.error();
    if (auto probe = butterworthFiltFilt({}, trial.frameRate, options); !probe)
        return probe.error();
    const Trajectory& t = trial.markers[marker].traj;
    TrajectoryPatch p = copyOf(t, marker, range);
    int filtered = 0, left = 0;
    std::int64_t f = range.begin;
    while (f < range.end) {
        if (!t.isValid(f)) {
            ++f;
            continue;
        }
        std::int64_t e = f;
        while (e < range.end && t.isValid(e))
            ++e;
        const auto len = static_cast<std::size_t>(e - f);
        if (len < kMinSmoothRun) {
            ++left;
        } else {
            const auto off = static_cast<std::size_t>(f - range.begin);
            for (std::vector<double>* axis : { &p.x, &p.y, &p.z }) {
                std::vector<double>& dst = *axis;
                std::vector<double> run(dst.begin() + static_cast<std::ptrdiff_t>(off),
                    dst.begin() + static_cast<std::ptrdiff_t>(off + len));
                auto r = butterworthFiltFilt(run, trial.frameRate, options);
                if (!r)
                    return r.error();
                std::copy(r->begin(), r->end(), dst.begin() + static_cast<std::ptrdiff_t>(off));
            }
            ++filtered;
        }
        f = e;
    }
    if (filtered == 0)
        return invalid(trial.markers[marker].label + " has no run of at least " + std::to_string(kMinSmoothRun)
            + " samples in " + framesText(trial, range) + " to smooth");
    std::string note = std::to_string(filtered) + (filtered == 1 ? " run" : " runs") + " smoothed";
    if (left > 0)
        note += "; " + std::to_string(left) + (left == 1 ? " run" : " runs") + " shorter than "
            + std::to_string(kMinSmoothRun) + " samples left as measured";
    p.records.push_back(record(trial, marker, range, "edit-smooth",
        { { "order", std::to_string(options.order) }, { "cutoff_hz", number(options.cutoffHz) } }, note));
    return patchList(std::move(p));
}

Status renameMarker(Trial& trial, std::size_t marker, const std::string& label)
{
    if (auto st = checkMarker(trial, marker); !st)
        return st;
    if (label.empty())
        return invalid("a marker's label cannot be empty");
    const std::string old = trial.markers[marker].label;
    if (label == old)
        return Ok {};
    if (trial.findMarker(label) >= 0)
        return invalid("another point is already labelled " + label);
    trial.markers[marker].label = label;
    // The fill and edit records of the marker follow it; an undo (renaming back) takes back its record.
    for (FillRecord& r : trial.fills)
        if (r.marker == old)
            r.marker = label;
    if (!trial.fills.empty() && trial.fills.back().method == "edit-rename" && trial.fills.back().marker == label
        && trial.fills.back().params.count("from") && trial.fills.back().params.at("from") == label) {
        trial.fills.pop_back();
    } else if (trial.frameCount() > 0) {
        trial.fills.push_back(record(trial, marker, wholeTrial(trial), "edit-rename", { { "from", old } }));
    }
    return Ok {};
}

namespace {

/// The POINT lists that name points: by position (LABELS, DESCRIPTIONS and their LABELS2... continuations) and
/// by label (the model-output lists the reader takes roles from).
void removePointFromParameters(C3dMeta& meta, std::size_t index, const std::string& label)
{
    using namespace io::c3d;
    ParamEditor ed(meta.items);
    for (const char* base : { "LABELS", "DESCRIPTIONS" }) {
        if (!findParam(meta.items, "POINT", base))
            continue;
        auto list = stringList(meta.items, "POINT", base);
        if (index < list.size()) {
            list.erase(list.begin() + static_cast<std::ptrdiff_t>(index));
            ed.setStringList("POINT", base, list);
        }
    }
    for (const char* base : { "ANGLES", "FORCES", "MOMENTS", "POWERS", "SCALARS", "REACTIONS" }) {
        if (!findParam(meta.items, "POINT", base))
            continue;
        auto list = stringList(meta.items, "POINT", base);
        const auto end = std::remove(list.begin(), list.end(), label);
        if (end == list.end())
            continue;
        list.erase(end, list.end());
        ed.setStringList("POINT", base, list);
    }
}

} // namespace

Result<Marker> deleteMarker(Trial& trial, std::size_t marker)
{
    if (auto st = checkMarker(trial, marker); !st)
        return st.error();
    const std::size_t frames = trial.frameCount();
    if (trial.markers.size() == 1)
        trial.setFrameCountHint(frames);
    if (trial.c3d)
        removePointFromParameters(*trial.c3d, marker, trial.markers[marker].label);
    if (frames > 0)
        trial.fills.push_back(record(trial, marker, wholeTrial(trial), "edit-delete-marker"));
    Marker out = std::move(trial.markers[marker]);
    trial.markers.erase(trial.markers.begin() + static_cast<std::ptrdiff_t>(marker));
    return out;
}

void insertMarker(Trial& trial, std::size_t at, Marker marker)
{
    at = std::min(at, trial.markers.size());
    // The undo of deleteMarker: its record goes with it.
    if (!trial.fills.empty() && trial.fills.back().method == "edit-delete-marker"
        && trial.fills.back().marker == marker.label)
        trial.fills.pop_back();
    trial.markers.insert(trial.markers.begin() + static_cast<std::ptrdiff_t>(at), std::move(marker));
}

Result<MarkerDeletion> deleteMarkerForUndo(Trial& trial, std::size_t marker)
{
    MarkerDeletion d;
    d.index = marker;
    if (trial.c3d)
        d.parametersBefore = trial.c3d->items;
    auto removed = deleteMarker(trial, marker);
    if (!removed)
        return removed.error();
    d.marker = std::move(*removed);
    return d;
}

void restoreMarker(Trial& trial, MarkerDeletion deletion)
{
    if (trial.c3d)
        trial.c3d->items = std::move(deletion.parametersBefore);
    insertMarker(trial, deletion.index, std::move(deletion.marker));
}

Status cropTrial(Trial& trial, FrameRange range)
{
    if (auto st = checkRange(trial, range); !st)
        return makeError(st.error().code, "cannot crop: " + st.error().message);
    const std::size_t n = trial.frameCount();
    const auto b = static_cast<std::size_t>(range.begin), e = static_cast<std::size_t>(range.end);
    const std::size_t kept = e - b;
    const auto slice = [b, e](auto& v, std::size_t per) {
        if (v.empty())
            return;
        v.erase(v.begin() + static_cast<std::ptrdiff_t>(e * per), v.end());
        v.erase(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(b * per));
    };
    for (Marker& m : trial.markers) {
        Trajectory& t = m.traj;
        slice(t.x, 1);
        slice(t.y, 1);
        slice(t.z, 1);
        slice(t.valid, 1);
        slice(t.residual, 1);
        slice(t.cameraMask, 1);
    }
    trial.setFrameCountHint(kept);
    // A text file's Time column stays with its frames.
    if (trial.text && trial.text->times.size() == n)
        slice(trial.text->times, 1);
    else if (trial.text)
        trial.text->times.clear();

    // Analog samples: samplesPerFrame per point frame, the decoded channels and the C3D's raw words alike.
    const auto spf = static_cast<std::size_t>(std::max(0, trial.analog.samplesPerFrame));
    for (auto& ch : trial.analog.channels)
        if (ch.size() == n * spf)
            slice(ch, spf);
    if (trial.c3d) {
        C3dMeta& meta = *trial.c3d;
        const std::size_t perFrame = static_cast<std::size_t>(std::max(0, meta.analogChannels))
            * static_cast<std::size_t>(std::max(0, meta.analogSamplesPerFrame))
            * static_cast<std::size_t>(std::max(0, meta.analogWordSize));
        if (meta.frames == static_cast<std::int64_t>(n) && meta.analogRaw.size() == n * perFrame) {
            slice(meta.analogRaw, perFrame);
            meta.frames = static_cast<std::int64_t>(kept);
        }
    }

    // Events: C3D event times count from the file's frame 1 (time 0 = frame 1), so with the kept frames keeping
    // their numbers an event keeps its time; those more than half a frame outside the kept frames are dropped.
    if (trial.frameRate > 0) {
        const double lo = static_cast<double>(trial.toFileFrame(range.begin)) - 0.5;
        const double hi = static_cast<double>(trial.toFileFrame(range.end - 1)) + 0.5;
        std::erase_if(trial.events, [&](const Event& ev) {
            const double frame = ev.time * trial.frameRate + 1.0;
            return !(frame >= lo && frame < hi);
        });
    }

    // Fill and edit records: clipped to the kept frames, shifted with them; those outside dropped.
    std::vector<FillRecord> fills;
    for (FillRecord r : trial.fills) {
        const FrameRange k = r.range.intersect(range);
        if (k.empty())
            continue;
        r.range = { k.begin - range.begin, k.end - range.begin };
        fills.push_back(std::move(r));
    }
    trial.fills = std::move(fills);
    const std::int64_t firstKept = trial.toFileFrame(range.begin), lastKept = trial.toFileFrame(range.end - 1);
    trial.firstFrame += range.begin;
    if (kept > 0) {
        FillRecord r; // of the trial, not of a marker: no label
        r.range = wholeTrial(trial);
        r.method = "edit-crop";
        r.params = { { "first", std::to_string(firstKept) }, { "last", std::to_string(lastKept) },
            { "frames_before", std::to_string(n) } };
        trial.fills.push_back(std::move(r));
    }
    return Ok {};
}

} // namespace trajfill::edit
