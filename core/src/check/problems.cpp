// SPDX-License-Identifier: GPL-3.0-or-later
#include <trajfill/check/problems.h>
#include <trajfill/fill/donors.h>
#include <trajfill/fill/suspect.h>
#include <trajfill/gaps/gaps.h>
#include <trajfill/model/roles.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <tuple>
#include <utility>

namespace trajfill {

namespace {

using Vec3 = std::array<double, 3>;

double dist(const Vec3& a, const Vec3& b)
{
    return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

double unitToMm(const std::string& units)
{
    if (units == "m")
        return 1000.0;
    if (units == "cm")
        return 10.0;
    return 1.0;
}

/// One marker's samples in mm.
struct Track
{
    std::vector<Vec3> p;
    std::vector<std::uint8_t> valid;
    bool ok(std::int64_t f) const
    {
        return f >= 0 && f < static_cast<std::int64_t>(valid.size()) && valid[static_cast<std::size_t>(f)] != 0;
    }
    const Vec3& at(std::int64_t f) const { return p[static_cast<std::size_t>(f)]; }
};

Track makeTrack(const Trajectory& t, double toMm)
{
    Track r;
    const std::size_t n = t.frameCount();
    r.p.resize(n);
    r.valid = t.valid;
    for (std::size_t i = 0; i < n; ++i) {
        if (!r.valid[i])
            continue;
        r.p[i] = { t.x[i] * toMm, t.y[i] * toMm, t.z[i] * toMm };
        if (!std::isfinite(r.p[i][0]) || !std::isfinite(r.p[i][1]) || !std::isfinite(r.p[i][2]))
            r.valid[i] = 0;
    }
    return r;
}

double median(std::vector<double> v)
{
    if (v.empty())
        return 0.0;
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
}

/// Median and 1.4826 x MAD.
std::pair<double, double> robust(const std::vector<double>& v)
{
    const double m = median(v);
    std::vector<double> d(v.size());
    for (std::size_t i = 0; i < v.size(); ++i)
        d[i] = std::abs(v[i] - m);
    return { m, 1.4826 * median(std::move(d)) };
}

std::string fmt1(double v)
{
    char b[64];
    std::snprintf(b, sizeof b, "%.1f", v);
    return b;
}

struct Ctx
{
    const Trial& trial;
    const CheckOptions& opt;
    std::int64_t n = 0;
    std::vector<std::size_t> physical;
    std::vector<Track> tracks; ///< per marker index (empty for points that are not judged)
    std::vector<std::vector<std::size_t>> neighbours; ///< per marker index: nearest physical markers
    std::vector<std::vector<std::size_t>> swapCandidates; ///< per marker index: the nearest swapCandidates
    std::vector<int> counterpart; ///< per marker index: left/right counterpart or -1

    std::string frames(FrameRange r) const
    {
        const auto a = trial.toFileFrame(r.begin), b = trial.toFileFrame(r.end - 1);
        return a == b ? "frame " + std::to_string(a) : "frames " + std::to_string(a) + "-" + std::to_string(b);
    }
    std::string span(FrameRange r) const
    {
        const auto a = trial.toFileFrame(r.begin), b = trial.toFileFrame(r.end - 1);
        return a == b ? std::to_string(a) : std::to_string(a) + "-" + std::to_string(b);
    }
    const std::string& label(std::size_t m) const { return trial.markers[m].label; }
};

Problem makeProblem(const Ctx& c, ProblemKind kind, std::vector<std::size_t> markers, FrameRange r)
{
    Problem p;
    p.kind = kind;
    for (auto m : markers)
        p.labels.push_back(c.label(m));
    p.markers = std::move(markers);
    p.frames = r;
    p.firstFileFrame = c.trial.toFileFrame(r.begin);
    p.lastFileFrame = c.trial.toFileFrame(r.end - 1);
    return p;
}

bool wanted(const CheckOptions& o, ProblemKind k)
{
    return o.kinds.empty() || std::find(o.kinds.begin(), o.kinds.end(), k) != o.kinds.end();
}

// ---- neighbours --------------------------------------------------------------------------

void findNeighbours(Ctx& c)
{
    const std::size_t count = c.trial.markers.size();
    c.neighbours.assign(count, {});
    c.swapCandidates.assign(count, {});
    c.counterpart.assign(count, -1);
    // Median distance over at most 200 frames spread over the trial: the cost does not grow with its length.
    std::vector<std::int64_t> sample;
    const std::int64_t step = std::max<std::int64_t>(1, c.n / 200);
    for (std::int64_t f = 0; f < c.n; f += step)
        sample.push_back(f);
    const std::set<std::size_t> phys(c.physical.begin(), c.physical.end());
    for (std::size_t a : c.physical) {
        std::vector<std::pair<double, std::size_t>> ds;
        for (std::size_t b : c.physical) {
            if (b == a)
                continue;
            std::vector<double> d;
            for (auto f : sample)
                if (c.tracks[a].ok(f) && c.tracks[b].ok(f))
                    d.push_back(dist(c.tracks[a].at(f), c.tracks[b].at(f)));
            if (d.size() >= std::max<std::size_t>(3, sample.size() / 10))
                ds.emplace_back(median(std::move(d)), b);
        }
        std::sort(ds.begin(), ds.end());
        for (std::size_t i = 0; i < ds.size() && i < c.opt.neighbours; ++i)
            c.neighbours[a].push_back(ds[i].second);
        for (std::size_t i = 0; i < ds.size() && i < c.opt.swapCandidates; ++i)
            c.swapCandidates[a].push_back(ds[i].second);
        const int lr = leftRightCounterpart(c.trial, a);
        if (lr >= 0 && phys.count(static_cast<std::size_t>(lr)))
            c.counterpart[a] = lr;
    }
}

// ---- spike -------------------------------------------------------------------------------

Vec3 hermite(const Vec3& p0, const Vec3& m0, const Vec3& p1, const Vec3& m1, double t)
{
    const double t2 = t * t, t3 = t2 * t;
    const double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + t, h01 = -2 * t3 + 3 * t2, h11 = t3 - t2;
    Vec3 r {};
    for (int k = 0; k < 3; ++k)
        r[static_cast<std::size_t>(k)] = h00 * p0[static_cast<std::size_t>(k)] + h10 * m0[static_cast<std::size_t>(k)]
            + h01 * p1[static_cast<std::size_t>(k)] + h11 * m1[static_cast<std::size_t>(k)];
    return r;
}

double accel(const Vec3& a, const Vec3& b, const Vec3& c)
{
    return std::hypot(a[0] - 2 * b[0] + c[0], a[1] - 2 * b[1] + c[1], a[2] - 2 * b[2] + c[2]);
}

/// The largest distance over [s, e) of pos(k) from the Hermite bridge of pos between s-1 and e (tangents from
/// s-2, s-1 and e, e+1): the same bridge as the spike test.
template <typename Pos>
double bridgeExcursion(Pos pos, std::int64_t s, std::int64_t e)
{
    const double span = static_cast<double>(e - s + 1);
    const Vec3 p0 = pos(s - 1), p1 = pos(e);
    const Vec3 b0 = pos(s - 2), b1 = pos(e + 1);
    Vec3 m0 {}, m1 {};
    for (std::size_t i = 0; i < 3; ++i) {
        m0[i] = (p0[i] - b0[i]) * span;
        m1[i] = (b1[i] - p1[i]) * span;
    }
    double dev = 0.0;
    for (std::int64_t k = s; k < e; ++k)
        dev = std::max(dev, dist(pos(k), hermite(p0, m0, p1, m1, static_cast<double>(k - s + 1) / span)));
    return dev;
}

/// The excursion of `t` over [s, e) bridged in its position relative to `u`: the part of the excursion the
/// neighbour does not share.
double relativeExcursion(const Track& t, const Track& u, std::int64_t s, std::int64_t e)
{
    return bridgeExcursion(
        [&](std::int64_t k) {
            Vec3 r {};
            for (std::size_t i = 0; i < 3; ++i)
                r[i] = t.at(k)[i] - u.at(k)[i];
            return r;
        },
        s, e);
}

/// The excursion of `u` itself over [s, e).
double ownExcursion(const Track& u, std::int64_t s, std::int64_t e)
{
    return bridgeExcursion([&](std::int64_t k) { return u.at(k); }, s, e);
}

/// Movement, not a spike of one marker, judged against the nearest 3 neighbours seen over the window:
/// - one of them shares the excursion: the marker's position relative to it leaves the bridge by less than
///   half the excursion, or by less than spikeMinRelativeMm (a marker that only jitters against it);
/// - or at least spikeSharedNeighbours of them make an excursion of their own of at least spikeSharedRatio of
///   the marker's over the same frames (a whole cluster that jolts: a foot landing from a jump, a hand
///   hitting something; their positions relative to each other change too when the segment rotates).
bool commonToNeighbours(const Ctx& c, std::size_t m, std::int64_t s, std::int64_t e, double dev)
{
    int looked = 0, shared = 0;
    for (auto nb : c.neighbours[m]) {
        if (looked == 3)
            break;
        const Track& u = c.tracks[nb];
        bool seen = true;
        for (std::int64_t k = s - 2; k <= e + 1 && seen; ++k)
            seen = u.ok(k);
        if (!seen)
            continue;
        ++looked;
        if (relativeExcursion(c.tracks[m], u, s, e) < std::max(0.5 * dev, c.opt.spikeMinRelativeMm))
            return true;
        if (ownExcursion(u, s, e) >= c.opt.spikeSharedRatio * dev)
            ++shared;
    }
    return c.opt.spikeSharedNeighbours > 0 && shared >= c.opt.spikeSharedNeighbours;
}

/// A marker's acceleration limit and where it comes from.
struct AccelLimit
{
    double med = 0.0, sd = 0.0; ///< median and robust SD of the accelerations
    double q90 = 0.0; ///< their 90th percentile
    double value = 0.0;
    bool capped = false; ///< spikeQuantileRatio x q90 set it (below the robust-SD limit)
    bool floored = false; ///< spikeMinAccelMm set it
};

/// spikeMadRatio robust SDs above the median, at most spikeQuantileRatio x the 90th percentile, at least
/// spikeMinAccelMm.
AccelLimit makeAccelLimit(const CheckOptions& o, const std::vector<double>& all)
{
    AccelLimit l;
    std::tie(l.med, l.sd) = robust(all);
    std::vector<double> v = all;
    const auto at = v.begin() + static_cast<std::ptrdiff_t>(static_cast<double>(v.size() - 1) * 0.9);
    std::nth_element(v.begin(), at, v.end());
    l.q90 = *at;
    l.value = l.med + o.spikeMadRatio * l.sd;
    if (o.spikeQuantileRatio > 0 && o.spikeQuantileRatio * l.q90 < l.value) {
        l.value = o.spikeQuantileRatio * l.q90;
        l.capped = true;
    }
    l.floored = l.value < o.spikeMinAccelMm;
    l.value = std::max(o.spikeMinAccelMm, l.value);
    return l;
}

/// The marker's acceleration limit (makeAccelLimit); nullopt with fewer than 20 accelerations.
std::optional<double> accelLimit(const Ctx& c, const Track& t)
{
    std::vector<double> all;
    for (std::int64_t f = 1; f + 1 < c.n; ++f)
        if (t.ok(f - 1) && t.ok(f) && t.ok(f + 1))
            all.push_back(accel(t.at(f - 1), t.at(f), t.at(f + 1)));
    if (all.size() < 20)
        return std::nullopt;
    return makeAccelLimit(c.opt, all).value;
}

/// A fragment of another marker on one edge of a gap that checkGapEdges let pass: the first (or last) 1-3
/// samples next to the gap leave the line extrapolated from the samples beyond them by spikeMinMm or more,
/// and the acceleration where they meet those samples is beyond the marker's limit.
std::optional<Problem> edgeFragment(const Ctx& c, std::size_t m, const Gap& g, int edgeFrames, double limit)
{
    const Track& t = c.tracks[m];
    double bestAcc = limit, bestDev = 0.0;
    FrameRange best;
    for (int side = 0; side < 2; ++side) {
        for (int len = 1; len <= edgeFrames; ++len) {
            // after the gap: [q, q+len) against q+len.. ; before it: [p-len+1, p] against ..p-len
            const std::int64_t b = side == 0 ? g.range.end : g.range.begin - len;
            const std::int64_t e = b + len;
            const std::int64_t dir = side == 0 ? 1 : -1; // where the reference samples lie
            const std::int64_t r0 = side == 0 ? e : b - 1; // first reference sample
            if (!t.ok(r0) || !t.ok(r0 + dir) || !t.ok(r0 + 2 * dir))
                continue;
            bool inside = true;
            for (std::int64_t k = b; k < e; ++k)
                inside = inside && t.ok(k);
            if (!inside)
                continue;
            const Vec3& a0 = t.at(r0);
            const Vec3& a1 = t.at(r0 + dir);
            double dev = 0.0;
            for (std::int64_t k = b; k < e; ++k) {
                const double steps = static_cast<double>(std::abs(k - r0));
                Vec3 x {};
                for (std::size_t i = 0; i < 3; ++i)
                    x[i] = a0[i] + (a0[i] - a1[i]) * steps;
                dev = std::max(dev, dist(t.at(k), x));
            }
            const std::int64_t inner = side == 0 ? e - 1 : b; // the fragment's sample next to the reference
            const double acc = accel(t.at(inner), a0, a1);
            if (dev >= c.opt.spikeMinMm && acc > bestAcc) {
                bestAcc = acc;
                bestDev = dev;
                best = { b, e };
            }
        }
    }
    if (best.empty())
        return std::nullopt;
    Problem p = makeProblem(c, ProblemKind::EdgeJump, { m }, best);
    p.measured = bestAcc;
    p.threshold = limit;
    p.severity = Severity::Error;
    p.reason = c.label(m) + " " + c.frames(best) + (best.begin >= g.range.end ? " after" : " before") + " the gap "
        + c.span(g.range) + " leave its path by " + fmt1(bestDev) + " mm: acceleration " + fmt1(bestAcc)
        + " mm/frame^2, limit " + fmt1(limit) + " (a fragment of another marker)";
    p.fix = FixKind::DeleteAndFill;
    const FrameRange whole { std::min(best.begin, g.range.begin), std::max(best.end, g.range.end) };
    p.fixText = "delete " + c.label(m) + " " + c.span(best) + " and fill " + c.span(whole);
    return p;
}

void findSpikes(const Ctx& c, std::size_t m, std::vector<Problem>& out)
{
    const Track& t = c.tracks[m];
    const std::int64_t n = c.n;
    std::vector<double> acc(static_cast<std::size_t>(n), -1.0);
    std::vector<double> all;
    for (std::int64_t f = 1; f + 1 < n; ++f)
        if (t.ok(f - 1) && t.ok(f) && t.ok(f + 1)) {
            acc[static_cast<std::size_t>(f)] = accel(t.at(f - 1), t.at(f), t.at(f + 1));
            all.push_back(acc[static_cast<std::size_t>(f)]);
        }
    if (all.size() < 20)
        return;
    const AccelLimit lim = makeAccelLimit(c.opt, all);
    const double limit = lim.value, med = lim.med, sd = lim.sd;
    const int maxLen = std::max(1, c.opt.spikeMaxFrames);
    for (std::int64_t f = 1; f + 1 < n; ++f) {
        if (acc[static_cast<std::size_t>(f)] <= limit)
            continue;
        // The window [s, e) around f that, replaced by a bridge from its outside samples, brings the
        // accelerations near it lowest (and under the limit): the excursion's own frames.
        struct Window
        {
            std::int64_t s, e;
            double worst, dev;
            double ends; ///< the smaller deviation of the window's first and last sample
        };
        std::vector<Window> windows;
        for (int len = 1; len <= maxLen; ++len) {
            for (std::int64_t s = f - len; s <= f + 1; ++s) {
                const std::int64_t e = s + len;
                if (!t.ok(s - 2) || !t.ok(s - 1) || !t.ok(e) || !t.ok(e + 1))
                    continue;
                bool inside = true;
                for (std::int64_t k = s; k < e; ++k)
                    inside = inside && t.ok(k);
                if (!inside)
                    continue;
                const Vec3 p0 = t.at(s - 1), p1 = t.at(e);
                const double span = static_cast<double>(len + 1);
                Vec3 m0 {}, m1 {};
                for (std::size_t k = 0; k < 3; ++k) {
                    m0[k] = (t.at(s - 1)[k] - t.at(s - 2)[k]) * span;
                    m1[k] = (t.at(e + 1)[k] - t.at(e)[k]) * span;
                }
                std::vector<Vec3> q;
                double dev = 0.0, first = 0.0, last = 0.0;
                for (std::int64_t k = s - 2; k <= e + 1; ++k) {
                    if (k >= s && k < e) {
                        const Vec3 b = hermite(p0, m0, p1, m1, static_cast<double>(k - s + 1) / span);
                        const double d = dist(b, t.at(k));
                        dev = std::max(dev, d);
                        if (k == s)
                            first = d;
                        if (k == e - 1)
                            last = d;
                        q.push_back(b);
                    } else {
                        q.push_back(t.at(k));
                    }
                }
                double worst = 0.0;
                for (std::size_t k = 1; k + 1 < q.size(); ++k)
                    worst = std::max(worst, accel(q[k - 1], q[k], q[k + 1]));
                // The accelerations just outside the window stay as they are.
                for (std::int64_t k : { s - 3, e + 2 })
                    if (k >= 1 && k + 1 < n && acc[static_cast<std::size_t>(k)] >= 0)
                        worst = std::max(worst, acc[static_cast<std::size_t>(k)]);
                if (worst <= limit)
                    windows.push_back({ s, e, worst, dev, std::min(first, last) });
            }
        }
        if (windows.empty())
            continue;
        // A longer window that takes normal samples too also repairs: the shortest of those that repair
        // about as well as the best one.
        double minWorst = limit;
        for (const auto& w : windows)
            minWorst = std::min(minWorst, w.worst);
        // A short window on one edge of a longer excursion also smooths that edge's step (most at 60 Hz,
        // where the limit is high) but leaves the excursion: when the shortest leaves the path by less than
        // spikeMinMm, the shortest of those that leave it by spikeMinMm with their first and last samples
        // both at least half that far off (the excursion's own frames, not a ramp into it).
        const Window* pick = nullptr;
        for (int pass = 0; pass < 2 && (!pick || pick->dev < c.opt.spikeMinMm); ++pass) {
            pick = nullptr;
            for (const auto& w : windows)
                if (w.worst <= minWorst + med + 3.0 * sd
                    && (pass == 0 || (w.dev >= c.opt.spikeMinMm && w.ends >= 0.5 * w.dev))
                    && (!pick || w.e - w.s < pick->e - pick->s
                        || (w.e - w.s == pick->e - pick->s && w.worst < pick->worst)))
                    pick = &w;
        }
        if (!pick || pick->dev < c.opt.spikeMinMm)
            continue;
        if (commonToNeighbours(c, m, pick->s, pick->e, pick->dev)) {
            f = pick->e + 1;
            continue;
        }
        const std::int64_t s = pick->s, e = pick->e;
        const auto len = e - s;
        const double dev = pick->dev;
        double peak = 0.0;
        for (std::int64_t k = std::max<std::int64_t>(1, s - 1); k <= e && k + 1 < n; ++k)
            peak = std::max(peak, acc[static_cast<std::size_t>(k)]);
        Problem p = makeProblem(c, ProblemKind::Spike, { m }, { s, e });
        p.measured = peak;
        p.threshold = limit;
        p.severity = dev >= 50.0 ? Severity::Error : Severity::Warning;
        p.reason = c.label(m) + " leaves its path by " + fmt1(dev) + " mm over " + std::to_string(len)
            + (len == 1 ? " frame" : " frames") + ": acceleration " + fmt1(peak) + " mm/frame^2, limit " + fmt1(limit)
            + (lim.floored ? " (the least limit; median " : " (median ") + fmt1(med) + " + " + fmt1(c.opt.spikeMadRatio)
            + " x robust SD " + fmt1(sd)
            + (lim.capped ? ", at most " + fmt1(c.opt.spikeQuantileRatio) + " x the 90th percentile " + fmt1(lim.q90)
                          : std::string {})
            + ")";
        p.fix = FixKind::DeleteAndFill;
        p.fixText = "delete " + c.label(m) + " " + c.span({ s, e }) + " and fill";
        out.push_back(std::move(p));
        f = e + 1;
    }
}

// ---- swap --------------------------------------------------------------------------------

/// The sums of the two markers' jumps at f as they are (keep) and exchanged from f on (swapped); false when
/// a sample is missing.
/// The markers are taken as already exchanged from frame `from` on (by default never), so that the swap
/// back of a one-frame exchange is judged on the repaired history.
bool jumps(const Track& ta, const Track& tb, std::int64_t f, double& keep, double& swapped, double& ja, double& jb,
    std::int64_t from = std::numeric_limits<std::int64_t>::max())
{
    if (!ta.ok(f - 2) || !ta.ok(f - 1) || !ta.ok(f) || !tb.ok(f - 2) || !tb.ok(f - 1) || !tb.ok(f))
        return false;
    const auto a = [&](std::int64_t k) -> const Vec3& { return k >= from ? tb.at(k) : ta.at(k); };
    const auto b = [&](std::int64_t k) -> const Vec3& { return k >= from ? ta.at(k) : tb.at(k); };
    Vec3 pa {}, pb {};
    for (std::size_t k = 0; k < 3; ++k) {
        pa[k] = 2 * a(f - 1)[k] - a(f - 2)[k];
        pb[k] = 2 * b(f - 1)[k] - b(f - 2)[k];
    }
    ja = dist(a(f), pa);
    jb = dist(b(f), pb);
    keep = ja + jb;
    swapped = dist(b(f), pa) + dist(a(f), pb);
    return true;
}

bool swapAt(const Ctx& c, const Track& a, const Track& b, std::int64_t f, double& keep, double& swapped,
    std::int64_t from = std::numeric_limits<std::int64_t>::max())
{
    double ja = 0, jb = 0;
    if (!jumps(a, b, f, keep, swapped, ja, jb, from))
        return false;
    return swapped <= c.opt.swapRatio * keep && keep - swapped >= c.opt.swapMinMm && ja >= c.opt.swapMinMm / 2
        && jb >= c.opt.swapMinMm / 2;
}

void findSwaps(const Ctx& c, std::vector<Problem>& out)
{
    std::set<std::pair<std::size_t, std::size_t>> pairs;
    for (std::size_t a : c.physical) {
        for (auto b : c.neighbours[a])
            pairs.insert({ std::min(a, b), std::max(a, b) });
        if (c.counterpart[a] >= 0) {
            const auto b = static_cast<std::size_t>(c.counterpart[a]);
            pairs.insert({ std::min(a, b), std::max(a, b) });
        }
    }
    // In a dense cluster (a hand of 20 markers) the partner may be farther than the nearest few: at each frame
    // where a marker jumps, the nearer swapCandidates markers are tried too.
    for (std::size_t ia : c.physical) {
        const Track& a = c.tracks[ia];
        for (std::int64_t f = 2; f < c.n; ++f) {
            if (!a.ok(f - 2) || !a.ok(f - 1) || !a.ok(f))
                continue;
            Vec3 pa {};
            for (std::size_t k = 0; k < 3; ++k)
                pa[k] = 2 * a.at(f - 1)[k] - a.at(f - 2)[k];
            if (dist(a.at(f), pa) < c.opt.swapMinMm / 2)
                continue;
            for (auto ib : c.swapCandidates[ia]) {
                const std::pair<std::size_t, std::size_t> key { std::min(ia, ib), std::max(ia, ib) };
                double keep = 0, swapped = 0;
                if (!pairs.count(key) && swapAt(c, a, c.tracks[ib], f, keep, swapped))
                    pairs.insert(key);
            }
        }
    }
    for (const auto& [ia, ib] : pairs) {
        const Track& a = c.tracks[ia];
        const Track& b = c.tracks[ib];
        for (std::int64_t f = 2; f < c.n; ++f) {
            double keep = 0, swapped = 0;
            if (!swapAt(c, a, b, f, keep, swapped))
                continue;
            // The swap back: the next frame where exchanging them again removes both jumps; else the end of
            // the stretch where both are seen.
            std::int64_t g = f + 1;
            bool back = false;
            for (; g < c.n && g - f <= c.opt.swapMaxFrames; ++g) {
                if (!a.ok(g) || !b.ok(g))
                    break;
                double k2 = 0, s2 = 0;
                if (swapAt(c, a, b, g, k2, s2, f)) {
                    back = true;
                    break;
                }
            }
            Problem p = makeProblem(c, ProblemKind::Swap, { ia, ib }, { f, g });
            p.measured = keep;
            p.threshold = swapped;
            p.severity = Severity::Error;
            p.reason = c.label(ia) + " and " + c.label(ib) + " exchange at frame "
                + std::to_string(c.trial.toFileFrame(f))
                + (back ? " and back at frame " + std::to_string(c.trial.toFileFrame(g)) : "")
                + ": their jumps add up to " + fmt1(keep) + " mm, " + fmt1(swapped) + " mm when exchanged";
            p.fix = FixKind::SwapRange;
            p.fixText = "swap " + c.label(ia) + "," + c.label(ib) + " over " + c.span({ f, g });
            out.push_back(std::move(p));
            f = back ? g : g - 1;
        }
    }
}

// ---- edge jumps (checkGapEdges) ----------------------------------------------------------

void findEdgeProblems(const Ctx& c, std::vector<Problem>& out)
{
    SuspectOptions so;
    so.partners = c.physical;
    so.minJumpMm = c.opt.edgeMinJumpMm;
    for (std::size_t m : c.physical) {
        const auto gaps = findGaps(c.trial.markers[m].traj, m);
        const bool anyInterior = std::any_of(gaps.begin(), gaps.end(), [](const Gap& g) { return g.interior(); });
        const auto limit = anyInterior ? accelLimit(c, c.tracks[m]) : std::nullopt;
        for (const Gap& g : gaps) {
            if (!g.interior())
                continue;
            const auto s = checkGapEdges(c.trial, m, g.range, so);
            if (!s) {
                if (limit)
                    if (auto p = edgeFragment(c, m, g, so.edgeFrames, *limit))
                        out.push_back(std::move(*p));
                continue;
            }
            if (s->kind == SuspectKind::Swap && s->partner >= 0) {
                const auto b = static_cast<std::size_t>(s->partner);
                // From the gap's end to the end of the marker's valid stretch after it.
                std::int64_t e = g.range.end;
                while (e < c.n && c.tracks[m].ok(e))
                    ++e;
                Problem p = makeProblem(c, ProblemKind::Swap, { m, b }, { g.range.end, e });
                p.measured = s->measured;
                p.threshold = s->threshold;
                p.severity = Severity::Error;
                p.reason = s->reason;
                p.fix = FixKind::SwapRange;
                p.fixText = "swap " + c.label(m) + "," + c.label(b) + " over " + c.span({ g.range.end, e })
                    + ", then fill the gap " + c.span(g.range);
                out.push_back(std::move(p));
            } else {
                const std::int64_t e = static_cast<std::int64_t>(so.edgeFrames);
                const FrameRange r { std::max<std::int64_t>(0, g.range.begin - e), std::min(c.n, g.range.end + e) };
                Problem p = makeProblem(c, ProblemKind::EdgeJump, { m }, r);
                p.measured = s->measured;
                p.threshold = s->threshold;
                p.severity = Severity::Error;
                p.reason = s->reason;
                p.fix = FixKind::DeleteAndFill;
                p.fixText = "delete " + c.label(m) + " " + c.span(r) + " (the gap and " + std::to_string(e)
                    + " frames each side) and fill";
                out.push_back(std::move(p));
            }
        }
    }
}

// ---- frozen ------------------------------------------------------------------------------

void findFrozen(const Ctx& c, std::size_t m, std::vector<Problem>& out)
{
    const Track& t = c.tracks[m];
    std::int64_t f = 1;
    while (f < c.n) {
        if (!(t.ok(f - 1) && t.ok(f) && dist(t.at(f), t.at(f - 1)) < c.opt.frozenStepMm)) {
            ++f;
            continue;
        }
        const std::int64_t s = f - 1;
        while (f < c.n && t.ok(f) && dist(t.at(f), t.at(f - 1)) < c.opt.frozenStepMm)
            ++f;
        const std::int64_t e = f; // frames [s, e) hardly move
        if (e - s < c.opt.frozenMinFrames)
            continue;
        std::vector<double> paths;
        for (auto nb : c.neighbours[m]) {
            const Track& u = c.tracks[nb];
            double path = 0.0;
            bool seen = true;
            for (std::int64_t k = s + 1; k < e && seen; ++k) {
                seen = u.ok(k) && u.ok(k - 1);
                if (seen)
                    path += dist(u.at(k), u.at(k - 1));
            }
            if (seen)
                paths.push_back(path);
        }
        if (paths.empty())
            continue;
        const double moved = median(paths);
        if (moved < c.opt.frozenNeighbourMoveMm)
            continue;
        Problem p = makeProblem(c, ProblemKind::Frozen, { m }, { s, e });
        p.measured = moved;
        p.threshold = c.opt.frozenNeighbourMoveMm;
        p.severity = Severity::Warning;
        p.reason = c.label(m) + " stands still for " + std::to_string(e - s) + " frames (every step under "
            + fmt1(c.opt.frozenStepMm) + " mm) while its neighbours move " + fmt1(moved) + " mm (median, limit "
            + fmt1(c.opt.frozenNeighbourMoveMm) + " mm)";
        p.fix = FixKind::DeleteAndFill;
        p.fixText = "delete " + c.label(m) + " " + c.span({ s, e }) + " and fill";
        out.push_back(std::move(p));
    }
}

// ---- drift -------------------------------------------------------------------------------

void findDrift(const Ctx& c, std::vector<Problem>& out)
{
    std::set<std::pair<std::size_t, std::size_t>> pairs;
    for (std::size_t a : c.physical)
        for (auto b : c.neighbours[a])
            pairs.insert({ std::min(a, b), std::max(a, b) });
    std::vector<double> d(static_cast<std::size_t>(c.n));
    for (const auto& [ia, ib] : pairs) {
        const Track& a = c.tracks[ia];
        const Track& b = c.tracks[ib];
        std::vector<double> all;
        for (std::int64_t f = 0; f < c.n; ++f) {
            const bool both = a.ok(f) && b.ok(f);
            d[static_cast<std::size_t>(f)] = both ? dist(a.at(f), b.at(f)) : -1.0;
            if (both)
                all.push_back(d[static_cast<std::size_t>(f)]);
        }
        if (all.size() < 50 || static_cast<double>(all.size()) < c.opt.driftMinValidShare * static_cast<double>(c.n))
            continue;
        const auto [med, sd] = robust(all);
        if (sd >= c.opt.driftStableSdMm)
            continue;
        const double tol = std::max(c.opt.driftToleranceMm, c.opt.driftSdRatio * sd);
        std::int64_t f = 0;
        while (f < c.n) {
            const double v = d[static_cast<std::size_t>(f)];
            if (v < 0 || std::abs(v - med) <= tol) {
                ++f;
                continue;
            }
            const std::int64_t s = f;
            double worst = 0.0, at = v;
            while (f < c.n && d[static_cast<std::size_t>(f)] >= 0
                && std::abs(d[static_cast<std::size_t>(f)] - med) > tol) {
                if (std::abs(d[static_cast<std::size_t>(f)] - med) > worst) {
                    worst = std::abs(d[static_cast<std::size_t>(f)] - med);
                    at = d[static_cast<std::size_t>(f)];
                }
                ++f;
            }
            if (f - s < c.opt.driftMinFrames)
                continue;
            double step = 0.0;
            for (std::int64_t k = std::max<std::int64_t>(1, s - 2); k < f; ++k) {
                const double d0 = d[static_cast<std::size_t>(k - 1)], d1 = d[static_cast<std::size_t>(k)];
                if (d0 >= 0 && d1 >= 0)
                    step = std::max(step, std::abs(d1 - d0));
            }
            if (step < c.opt.driftMinStepMm)
                continue;
            Problem p = makeProblem(c, ProblemKind::Drift, { ia, ib }, { s, f });
            p.measured = worst;
            p.threshold = tol;
            p.severity = Severity::Warning;
            p.reason = "distance " + c.label(ia) + "-" + c.label(ib) + " reaches " + fmt1(at) + " mm, " + fmt1(worst)
                + " mm from its median " + fmt1(med) + " mm (robust SD " + fmt1(sd) + " mm, tolerance " + fmt1(tol)
                + " mm) over " + c.frames({ s, f });
            p.fix = FixKind::Inspect;
            p.fixText = "look at " + c.label(ia) + " and " + c.label(ib) + " over " + c.span({ s, f })
                + " (one of them may be a wrong marker)";
            out.push_back(std::move(p));
        }
    }
}

// ---- fragment ----------------------------------------------------------------------------

/// Position of `t` extrapolated from the edge frame `f` (valid) by `k` frames in direction dir, with the
/// edge's velocity when the next sample inward is valid.
Vec3 extrapolate(const Track& t, std::int64_t f, int dir, std::int64_t k)
{
    Vec3 p = t.at(f);
    const std::int64_t g = f - dir;
    if (t.ok(g))
        for (std::size_t i = 0; i < 3; ++i)
            p[i] += (t.at(f)[i] - t.at(g)[i]) * static_cast<double>(k);
    return p;
}

void findFragments(const Ctx& c, std::vector<Problem>& out)
{
    const double toMm = unitToMm(c.trial.units);
    std::vector<std::vector<Gap>> gaps(c.trial.markers.size());
    for (std::size_t m : c.physical)
        gaps[m] = findGaps(c.trial.markers[m].traj, m);
    for (std::size_t u = 0; u < c.trial.markers.size(); ++u) {
        if (c.trial.markers[u].role != PointRole::Unlabeled)
            continue;
        const Track ut = makeTrack(c.trial.markers[u].traj, toMm);
        // Each stretch of the unlabelled point's valid samples is one fragment.
        std::int64_t f = 0;
        while (f < c.n) {
            if (!ut.ok(f)) {
                ++f;
                continue;
            }
            const std::int64_t s = f;
            while (f < c.n && ut.ok(f))
                ++f;
            const std::int64_t e = f;
            if (e - s < c.opt.fragmentMinFrames)
                continue;
            double best = std::numeric_limits<double>::infinity();
            std::size_t bestMarker = 0;
            for (std::size_t m : c.physical) {
                const auto& gs = gaps[m];
                auto it = std::upper_bound(
                    gs.begin(), gs.end(), s, [](std::int64_t v, const Gap& g) { return v < g.range.end; });
                if (it == gs.end() || !(it->range.begin <= s && e <= it->range.end))
                    continue;
                const Gap& g = *it;
                const Track& mt = c.tracks[m];
                double err = 0.0;
                int edges = 0;
                if (!g.atStart) {
                    const double d = dist(ut.at(s), extrapolate(mt, g.range.begin - 1, +1, s - g.range.begin + 1));
                    if (d > c.opt.fragmentEdgeMm)
                        continue;
                    err += d;
                    ++edges;
                }
                if (!g.atEnd) {
                    const double d = dist(ut.at(e - 1), extrapolate(mt, g.range.end, -1, g.range.end - e + 1));
                    if (d > c.opt.fragmentEdgeMm)
                        continue;
                    err += d;
                    ++edges;
                }
                if (edges == 0)
                    continue;
                err /= edges;
                if (err < best) {
                    best = err;
                    bestMarker = m;
                }
            }
            if (!std::isfinite(best))
                continue;
            Problem p = makeProblem(c, ProblemKind::Fragment, { bestMarker, u }, { s, e });
            p.measured = best;
            p.threshold = c.opt.fragmentEdgeMm;
            p.severity = Severity::Info;
            p.reason = c.label(u) + " (" + std::to_string(e - s) + " frames) lies in a gap of " + c.label(bestMarker)
                + " and meets its edges within " + fmt1(best) + " mm (limit " + fmt1(c.opt.fragmentEdgeMm) + " mm)";
            p.fix = FixKind::AssignFragment;
            p.fixText = "assign " + c.label(u) + " " + c.span({ s, e }) + " to " + c.label(bestMarker);
            out.push_back(std::move(p));
        }
    }
}

bool overlapsNear(const FrameRange& a, const FrameRange& b, std::int64_t margin)
{
    return a.begin < b.end + margin && b.begin < a.end + margin;
}

bool shares(const Problem& a, const Problem& b)
{
    for (auto m : a.markers)
        if (std::find(b.markers.begin(), b.markers.end(), m) != b.markers.end())
            return true;
    return false;
}

} // namespace

std::vector<Problem> findProblems(const Trial& trial, const CheckOptions& options)
{
    std::vector<Problem> out;
    Ctx c { trial, options, 0, {}, {}, {}, {}, {} };
    c.n = static_cast<std::int64_t>(trial.frameCount());
    if (c.n < 3)
        return out;
    c.physical = physicalMarkers(trial);
    const double toMm = unitToMm(trial.units);
    c.tracks.resize(trial.markers.size());
    for (auto m : c.physical)
        c.tracks[m] = makeTrack(trial.markers[m].traj, toMm);
    findNeighbours(c);

    std::vector<Problem> primary; // swaps, edge problems, frozen: their jumps also look like spikes and drift
    if (wanted(options, ProblemKind::Swap) || wanted(options, ProblemKind::EdgeJump)) {
        findEdgeProblems(c, primary);
        std::erase_if(primary, [&](const Problem& p) { return !wanted(options, p.kind); });
    }
    if (wanted(options, ProblemKind::Swap))
        findSwaps(c, primary);
    if (wanted(options, ProblemKind::Frozen))
        for (auto m : c.physical)
            findFrozen(c, m, primary);
    std::vector<Problem> secondary;
    if (wanted(options, ProblemKind::Spike))
        for (auto m : c.physical)
            findSpikes(c, m, secondary);
    const std::size_t spikes = secondary.size();
    if (wanted(options, ProblemKind::Drift))
        findDrift(c, secondary);
    // A spike, swap or frozen stretch also changes segment lengths; a swap's or a frozen stretch's edges
    // also look like spikes. Keep the problem that explains them.
    for (std::size_t i = 0; i < secondary.size(); ++i) {
        const Problem& p = secondary[i];
        bool explained = false;
        for (const auto& q : primary)
            explained = explained || (shares(p, q) && overlapsNear(p.frames, q.frames, 3));
        if (!explained && p.kind == ProblemKind::Drift)
            for (std::size_t k = 0; k < spikes; ++k)
                explained = explained || (shares(p, secondary[k]) && overlapsNear(p.frames, secondary[k].frames, 3));
        if (!explained)
            out.push_back(p);
    }
    out.insert(out.end(), primary.begin(), primary.end());
    if (wanted(options, ProblemKind::Fragment))
        findFragments(c, out);
    std::sort(out.begin(), out.end(), [](const Problem& a, const Problem& b) {
        if (a.frames.begin != b.frames.begin)
            return a.frames.begin < b.frames.begin;
        if (a.kind != b.kind)
            return a.kind < b.kind;
        return a.markers < b.markers;
    });
    return out;
}

const std::vector<ProblemKind>& allProblemKinds()
{
    static const std::vector<ProblemKind> kinds = { ProblemKind::Spike, ProblemKind::Swap, ProblemKind::EdgeJump,
        ProblemKind::Frozen, ProblemKind::Drift, ProblemKind::Fragment };
    return kinds;
}

const char* toString(ProblemKind kind)
{
    switch (kind) {
    case ProblemKind::Spike: return "spike";
    case ProblemKind::Swap: return "swap";
    case ProblemKind::EdgeJump: return "edge-jump";
    case ProblemKind::Frozen: return "frozen";
    case ProblemKind::Drift: return "drift";
    case ProblemKind::Fragment: return "fragment";
    }
    return "unknown";
}

std::optional<ProblemKind> problemKindFromString(std::string_view text)
{
    for (auto k : allProblemKinds())
        if (text == toString(k))
            return k;
    return std::nullopt;
}

const char* toString(Severity severity)
{
    switch (severity) {
    case Severity::Info: return "info";
    case Severity::Warning: return "warning";
    case Severity::Error: return "error";
    }
    return "unknown";
}

const char* toString(FixKind fix)
{
    switch (fix) {
    case FixKind::DeleteAndFill: return "delete-and-fill";
    case FixKind::SwapRange: return "swap-range";
    case FixKind::AssignFragment: return "assign-fragment";
    case FixKind::Inspect: return "inspect";
    }
    return "unknown";
}

int leftRightCounterpart(const Trial& trial, std::size_t marker)
{
    if (marker >= trial.markers.size())
        return -1;
    const std::string& label = trial.markers[marker].label;
    const std::string bare = bareLabel(label);
    const std::string prefix = label.substr(0, label.size() - bare.size());
    static const std::pair<const char*, const char*> sides[] = { { "Left", "Right" }, { "left", "right" },
        { "LEFT", "RIGHT" }, { "L", "R" }, { "l", "r" } };
    std::vector<std::string> candidates;
    for (const auto& [l, r] : sides) {
        for (int dir = 0; dir < 2; ++dir) {
            const std::string from = dir == 0 ? l : r, to = dir == 0 ? r : l;
            if (bare.size() > from.size() && bare.compare(0, from.size(), from) == 0)
                candidates.push_back(to + bare.substr(from.size()));
            if (bare.size() > from.size() + 1 && bare.compare(bare.size() - from.size(), from.size(), from) == 0
                && (bare[bare.size() - from.size() - 1] == '_' || bare[bare.size() - from.size() - 1] == '.'))
                candidates.push_back(bare.substr(0, bare.size() - from.size()) + to);
        }
    }
    for (const auto& cand : candidates) {
        const int i = trial.findMarker(prefix + cand);
        if (i >= 0 && static_cast<std::size_t>(i) != marker)
            return i;
    }
    return -1;
}

} // namespace trajfill
