// SPDX-License-Identifier: GPL-3.0-or-later
// The Woltring fill: a quintic (half-order m = 3) natural smoothing spline through a seed window of
// valid frames around the gap, per coordinate, evaluated at the gap frames. The criteria are those of
// Woltring's GCVSPL package, written here from the equations (no code taken from GCVSPL or its ports):
//   Woltring H.J. (1986). A Fortran package for generalized, cross-validatory spline smoothing and
//   differentiation. Adv Eng Software 8(2):104-113. doi:10.1016/0141-1195(86)90098-7
//   Craven P., Wahba G. (1979). Smoothing noisy data with spline functions. Numer Math 31:377-403.
//   Hutchinson M.F., de Hoog F.R. (1985). Smoothing noisy data with spline functions. Numer Math
//   47:99-106 (the band of the inverse used for the trace).
// Seed window as Vicon Nexus' "Woltring" pipeline fill: floor(g/2)+5 nearest valid frames each side of
// a g-frame gap, at least 5 each side.
//
// The spline. With seeds t_1 < ... < t_n (frame index) and values y_i, s minimises
//     sum_i (y_i - s(t_i))^2 + p * integral (s'''(t))^2 dt;
// s is a natural spline of degree 2m-1 = 5 (quadratic outside [t_1, t_n]). Its m-th derivative is a
// quadratic spline that vanishes outside [t_1, t_n], so s''' = m! sum_j u_j M_j with M_j the quadratic
// B-spline on knots t_j..t_{j+3}, normalised to integral 1 (j = 1..n-m). By Peano's theorem the m-th
// divided difference of any function is [t_i..t_{i+m}] f = (1/m!) integral M_i f^(m), so with the
// fitted values f = s(t_i):
//     G u = D f,   G_ij = integral M_i M_j (band 2),   (D f)_i = [t_i..t_{i+m}] f (4 entries a row),
//     integral (s''')^2 = (m!)^2 (D f)' G^-1 (D f).
// Minimising over f gives the Reinsch-type banded system (lambda = p (m!)^2)
//     (G + lambda D D') u = D y,   f = y - lambda D' u,
// an (n-m) x (n-m) symmetric positive-definite band matrix of half-width m, solved by LDL' in O(n).
// Influence matrix A (f = A y): I - A = lambda D' (G + lambda D D')^-1 D, so
//     tr(I - A) = lambda tr(B^-1 C),  B = G + lambda C,  C = D D',
// which needs only the band of B^-1 (Hutchinson & de Hoog's recursion on the LDL' factors).
// Criteria (e = RSS/n, tau = tr(I - A)):  GCV(p) = e / (tau/n)^2 (Craven & Wahba);
//     MSE mode with known noise variance s2: R(p) = e - s2 + 2 s2 tr(A)/n (GCVSPL mode 3).
// The minimum is searched on log10(lambda) as GCVSPL does: from the lambda keeping n/2 degrees of
// freedom, factors of 2 downhill until the criterion rises, then golden section. GCV needs n - 2m >= 20 seeds (GCVSPL's
// advice); below that the fill interpolates and says so. Evaluating s between seeds: with three seeds x_0..x_2 near t,
// Newton's form gives
//     s(t) = P(t) + (t - x_0)(t - x_1)(t - x_2) [x_0, x_1, x_2, t] s,
// P the quadratic through the fitted values, and [x_0, x_1, x_2, t] s = sum_j u_j integral M_e M_j,
// M_e the quadratic B-spline on the knots {x_0, x_1, x_2, t}; the integrals are exact (3-point Gauss
// on each knot interval of the degree-4 product).
// When smoothing, the fill would not meet the measured border samples; the edge correction (on by
// default) subtracts the straight line through the border residuals s(t_k) - y_k (Tits et al. 2018).
// Cost: O(n) per criterion evaluation, about 60-100 evaluations per coordinate; n = g + 10.
#include "fill/fill_util.h"
#include "fill/methods.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace trajfill {
namespace {

using namespace fillutil;

constexpr int kM = 3; // half-order: quintic spline
constexpr int kMinSide = 5; // fewest seed frames accepted per side
constexpr int kMaxSide = 500;

/// Quadratic B-spline on knots k[0] < k[1] < k[2] < k[3], normalised so its integral is 1.
double bspline3(const double* k, double x)
{
    if (x <= k[0] || x >= k[3])
        return 0.0;
    double n;
    if (x < k[1])
        n = (x - k[0]) * (x - k[0]) / ((k[2] - k[0]) * (k[1] - k[0]));
    else if (x < k[2])
        n = (x - k[0]) * (k[2] - x) / ((k[2] - k[0]) * (k[2] - k[1]))
            + (k[3] - x) * (x - k[1]) / ((k[3] - k[1]) * (k[2] - k[1]));
    else
        n = (k[3] - x) * (k[3] - x) / ((k[3] - k[1]) * (k[3] - k[2]));
    return 3.0 * n / (k[3] - k[0]);
}

/// Integral of the product of two quadratic B-splines (knots ka, kb): exact, since on every interval
/// between their knots the product is a polynomial of degree 4 (3-point Gauss-Legendre).
double productIntegral(const double* ka, const double* kb)
{
    const double lo = std::max(ka[0], kb[0]), hi = std::min(ka[3], kb[3]);
    if (!(lo < hi))
        return 0.0;
    double br[10];
    int nb = 0;
    br[nb++] = lo;
    br[nb++] = hi;
    for (int i = 0; i < 4; ++i) {
        if (ka[i] > lo && ka[i] < hi)
            br[nb++] = ka[i];
        if (kb[i] > lo && kb[i] < hi)
            br[nb++] = kb[i];
    }
    // Insertion sort (at most 10 values; std::sort on a small array trips GCC's -Warray-bounds).
    for (int i = 1; i < nb; ++i)
        for (int j = i; j > 0 && br[j - 1] > br[j]; --j)
            std::swap(br[j - 1], br[j]);
    static const double gx = std::sqrt(0.6);
    double sum = 0.0;
    for (int i = 0; i + 1 < nb; ++i) {
        const double h = 0.5 * (br[i + 1] - br[i]);
        if (!(h > 0))
            continue;
        const double c = 0.5 * (br[i + 1] + br[i]);
        sum += h
            * (5.0 / 9.0 * bspline3(ka, c - gx * h) * bspline3(kb, c - gx * h)
                + 8.0 / 9.0 * bspline3(ka, c) * bspline3(kb, c)
                + 5.0 / 9.0 * bspline3(ka, c + gx * h) * bspline3(kb, c + gx * h));
    }
    return sum;
}

/// The natural quintic smoothing spline on fixed seeds (unit weights).
class QuinticSmoother
{
public:
    struct Fit
    {
        double lambda = 0.0;
        std::vector<double> u; ///< s''' = m! sum u_j M_j
        std::vector<double> f; ///< fitted values at the seeds
        double rss = 0.0; ///< sum (y - f)^2
        double residualDof = 0.0; ///< tr(I - A), when asked for
    };

    explicit QuinticSmoother(std::vector<double> t)
        : m_t(std::move(t))
    {
        const auto n = static_cast<Eigen::Index>(m_t.size());
        const Eigen::Index r = n - kM;
        // D: row i holds the divided-difference weights 1 / prod_{l != j} (t_{i+j} - t_{i+l}).
        m_d.resize(r, kM + 1);
        for (Eigen::Index i = 0; i < r; ++i)
            for (int j = 0; j <= kM; ++j) {
                double den = 1.0;
                for (int l = 0; l <= kM; ++l)
                    if (l != j)
                        den *= m_t[static_cast<std::size_t>(i + j)] - m_t[static_cast<std::size_t>(i + l)];
                m_d(i, j) = 1.0 / den;
            }
        // Lower bands: g(i, k) = G(i, i-k) (k < m), c(i, k) = (D D')(i, i-k) (k <= m).
        m_g.setZero(r, kM + 1);
        m_c.setZero(r, kM + 1);
        for (Eigen::Index i = 0; i < r; ++i)
            for (int k = 0; k <= kM && k <= i; ++k) {
                const Eigen::Index j = i - k;
                if (k < kM)
                    m_g(i, k) = productIntegral(&m_t[static_cast<std::size_t>(i)], &m_t[static_cast<std::size_t>(j)]);
                // Rows i and j overlap in columns i..j+m.
                double s = 0.0;
                for (Eigen::Index col = i; col <= j + kM; ++col)
                    s += m_d(i, col - i) * m_d(j, col - j);
                m_c(i, k) = s;
            }
    }

    std::size_t size() const { return m_t.size(); }

    /// The smoothing spline for lambda (0 = interpolation), with tr(I - A) if `trace`.
    Fit fit(const std::vector<double>& y, double lambda, bool trace) const
    {
        const auto r = m_d.rows();
        const auto n = static_cast<Eigen::Index>(m_t.size());
        // B = G + lambda C, factored B = L diag(dg) L' (unit lower L of half-width m).
        Eigen::MatrixXd l = Eigen::MatrixXd::Zero(r, kM + 1); // l(i, k) = L(i, i-k)
        Eigen::VectorXd dg(r);
        for (Eigen::Index i = 0; i < r; ++i) {
            for (int k = kM; k >= 1; --k) {
                if (k > i)
                    continue;
                const Eigen::Index j = i - k;
                double v = m_g(i, k) + lambda * m_c(i, k);
                for (Eigen::Index q = std::max<Eigen::Index>(0, i - kM); q < j; ++q)
                    v -= l(i, i - q) * l(j, j - q) * dg(q);
                l(i, k) = v / dg(j);
            }
            double v = m_g(i, 0) + lambda * m_c(i, 0);
            for (Eigen::Index q = std::max<Eigen::Index>(0, i - kM); q < i; ++q)
                v -= l(i, i - q) * l(i, i - q) * dg(q);
            dg(i) = v;
        }
        // Solve B u = D y.
        Fit out;
        out.lambda = lambda;
        Eigen::VectorXd u(r);
        for (Eigen::Index i = 0; i < r; ++i) {
            double v = 0.0;
            for (int j = 0; j <= kM; ++j)
                v += m_d(i, j) * y[static_cast<std::size_t>(i + j)];
            for (int k = 1; k <= kM && k <= i; ++k)
                v -= l(i, k) * u(i - k);
            u(i) = v;
        }
        for (Eigen::Index i = 0; i < r; ++i)
            u(i) /= dg(i);
        for (Eigen::Index i = r - 1; i >= 0; --i)
            for (int k = 1; k <= kM && i + k < r; ++k)
                u(i) -= l(i + k, k) * u(i + k);
        // f = y - lambda D' u.
        out.u.assign(u.data(), u.data() + r);
        out.f = y;
        for (Eigen::Index i = 0; i < r; ++i)
            for (int j = 0; j <= kM; ++j)
                out.f[static_cast<std::size_t>(i + j)] -= lambda * m_d(i, j) * u(i);
        for (Eigen::Index i = 0; i < n; ++i) {
            const double e = y[static_cast<std::size_t>(i)] - out.f[static_cast<std::size_t>(i)];
            out.rss += e * e;
        }
        if (trace) {
            // Band of S = B^-1 from L' S = diag(dg)^-1 L^-1 (upper triangle): for j >= i,
            // S_ij = delta_ij / dg_i - sum_{q = i+1..i+m} L_qi S_qj, rows from the last up.
            Eigen::MatrixXd s = Eigen::MatrixXd::Zero(r, kM + 1); // s(i, k) = S(i, i+k)
            auto band = [&](Eigen::Index a, Eigen::Index b) { return a <= b ? s(a, b - a) : s(b, a - b); };
            for (Eigen::Index i = r - 1; i >= 0; --i)
                for (int k = kM; k >= 0; --k) {
                    const Eigen::Index j = i + k;
                    if (j >= r)
                        continue;
                    double v = k == 0 ? 1.0 / dg(i) : 0.0;
                    for (int q = 1; q <= kM && i + q < r; ++q)
                        v -= l(i + q, q) * band(i + q, j);
                    s(i, k) = v;
                }
            // tr(S C) over the band of C.
            double tr = 0.0;
            for (Eigen::Index i = 0; i < r; ++i) {
                tr += s(i, 0) * m_c(i, 0);
                for (int k = 1; k <= kM && k <= i; ++k)
                    tr += 2.0 * s(i - k, k) * m_c(i, k);
            }
            out.residualDof = lambda * tr;
        }
        return out;
    }

    /// s(x) of a fit, for t_1 < x < t_n.
    double value(const Fit& fit, double x) const
    {
        const auto n = m_t.size();
        const auto it = std::lower_bound(m_t.begin(), m_t.end(), x);
        auto k = static_cast<std::size_t>(it - m_t.begin()); // m_t[k-1] < x <= m_t[k]
        if (k < n && m_t[k] == x)
            return fit.f[k];
        // Three seeds around x: t_{k-2}, t_{k-1}, t_k where possible.
        const std::size_t a = std::min(std::max<std::size_t>(k, 2) - 2, n - 3);
        const double x0 = m_t[a], x1 = m_t[a + 1], x2 = m_t[a + 2];
        const double f0 = fit.f[a], f1 = fit.f[a + 1], f2 = fit.f[a + 2];
        const double d01 = (f1 - f0) / (x1 - x0), d12 = (f2 - f1) / (x2 - x1);
        const double d012 = (d12 - d01) / (x2 - x0);
        const double p = f0 + (x - x0) * (d01 + (x - x1) * d012);
        double knots[4] = { x0, x1, x2, x };
        for (int i = 1; i < 4; ++i)
            for (int j = i; j > 0 && knots[j - 1] > knots[j]; --j)
                std::swap(knots[j - 1], knots[j]);
        double dd = 0.0;
        const std::size_t r = n - kM;
        for (std::size_t j = a >= 3 ? a - 3 : 0; j < r && j <= a + 3; ++j)
            dd += fit.u[j] * productIntegral(knots, &m_t[j]);
        return p + (x - x0) * (x - x1) * (x - x2) * dd;
    }

private:
    std::vector<double> m_t;
    Eigen::MatrixXd m_d, m_g, m_c;
};

enum class Mode { Gcv, Mse, Interpolate };

/// Minimises a criterion of the fit over log10(lambda) as GCVSPL searches: from the lambda that keeps
/// about n/2 degrees of freedom, step by factors of 2 downhill until the criterion rises, then golden
/// section on that bracket. This finds the first local minimum from the middle, not a global one at
/// the interpolation or least-squares-quadratic end (GCVSPL's header: local optima may be the more
/// meaningful for short series).
template <typename Criterion>
QuinticSmoother::Fit minimise(const QuinticSmoother& sm, const std::vector<double>& y, Criterion crit)
{
    const double n = static_cast<double>(sm.size());
    // With seeds a frame apart the fit is an interpolation for lambda << 0.1; it is the least-squares
    // quadratic once lambda exceeds (m!)^2 over the smallest eigenvalue of D D', about (n/pi)^6.
    const double lo = -6.0;
    const double hi = std::min(16.0, std::log10(36.0) + 6.0 * std::log10(n / 3.14159) + 2.0);
    auto value = [&](double lg) {
        const double c = crit(sm.fit(y, std::pow(10.0, lg), true));
        return std::isfinite(c) ? c : std::numeric_limits<double>::infinity();
    };
    // Start: tr(A) = n - tr(I - A) falls from n to m as lambda grows; bisect for n/2.
    double a = lo, b = hi;
    for (int it = 0; it < 40 && b - a > 1e-3; ++it) {
        const double mid = 0.5 * (a + b);
        if (n - sm.fit(y, std::pow(10.0, mid), true).residualDof > 0.5 * n)
            a = mid;
        else
            b = mid;
    }
    const double step = std::log10(2.0);
    double cur = 0.5 * (a + b), cCur = value(cur);
    const double cUp = value(cur + step), cDown = value(cur - step);
    const double dir = cDown < cCur && cDown <= cUp ? -step : (cUp < cCur ? step : 0.0);
    if (dir != 0.0) {
        for (;;) {
            const double next = cur + dir;
            if (next < lo || next > hi)
                break;
            const double cNext = value(next);
            if (!(cNext < cCur))
                break;
            cur = next;
            cCur = cNext;
        }
    }
    // Golden section on [cur - step, cur + step], within the search range.
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    a = std::max(lo, cur - step);
    b = std::min(hi, cur + step);
    double x1 = b - g * (b - a), x2 = a + g * (b - a);
    double c1 = value(x1), c2 = value(x2);
    for (int it = 0; it < 60 && b - a > 1e-6; ++it) {
        if (c1 <= c2) {
            b = x2;
            x2 = x1;
            c2 = c1;
            x1 = b - g * (b - a);
            c1 = value(x1);
        } else {
            a = x1;
            x1 = x2;
            c1 = c2;
            x2 = a + g * (b - a);
            c2 = value(x2);
        }
    }
    const double best = value(0.5 * (a + b)) <= cCur ? 0.5 * (a + b) : cur;
    return sm.fit(y, std::pow(10.0, best), true);
}

class WoltringFill final : public FillMethod
{
public:
    std::string id() const override { return "woltring"; }
    std::string displayName() const override { return "Woltring (quintic spline, GCVSPL)"; }
    std::string description() const override
    {
        return "Quintic natural smoothing spline (Woltring 1986) through floor(gap/2)+5 valid frames on each "
               "side of the gap (at least 5 each side); smoothing chosen by generalised cross-validation, by a "
               "given noise variance, or none.";
    }
    std::vector<ParamSpec> parameters() const override
    {
        return { { "mode", "Smoothing", ParamSpec::Kind::Choice, "gcv", 0, 0, { "gcv", "mse", "interpolate" },
                     "gcv: generalised cross-validation (needs 26 seed frames, else interpolates); mse: the given "
                     "noise variance; interpolate: through every seed frame." },
            { "mse", "Noise variance (mm^2)", ParamSpec::Kind::Double, "1", 0, 10000, {},
                "Measurement noise variance for mode=mse, in mm^2 whatever the trial's units; larger is "
                "smoother." },
            { "edge-correction", "Edge correction", ParamSpec::Kind::Bool, "true", 0, 0, {},
                "When smoothing, add a linear ramp so the fill meets the measured frames next to the gap." } };
    }
    FillRequirements requirements(const ParamValues&, std::int64_t gapLength) const override
    {
        const int w = wanted(gapLength);
        return { w, w, 0 };
    }

    Result<FillOutcome> fill(const FillRequest& req) const override
    {
        if (auto st = checkRequest(req); !st)
            return st.error();
        const Trial& trial = *req.trial;
        const std::string modeText = req.params.text("mode", "gcv");
        Mode mode;
        if (modeText == "gcv")
            mode = Mode::Gcv;
        else if (modeText == "mse")
            mode = Mode::Mse;
        else if (modeText == "interpolate")
            mode = Mode::Interpolate;
        else
            return makeError(
                ErrorCode::InvalidArgument, "mode must be gcv, mse or interpolate, not '" + modeText + "'");
        const double scale = unitScale(trial.units);
        const double mseMm = req.params.number("mse", 1.0);
        if (!(mseMm >= 0) || !std::isfinite(mseMm))
            return makeError(ErrorCode::InvalidArgument, "mse must be a variance of 0 or more (mm^2)");
        const double sigma2 = mseMm * scale * scale;
        const bool edgeCorrection = req.params.flag("edge-correction", true);

        const Trajectory& t = trial.markers[req.marker].traj;
        const int want = wanted(req.gap.size());
        const std::int64_t reach = 3 * static_cast<std::int64_t>(want);
        const auto before = validBefore(t, req.gap.begin, want, 1, reach);
        const auto after = validAfter(t, req.gap.end, want, 1, reach);
        const auto frames = static_cast<std::int64_t>(t.frameCount());
        if (static_cast<int>(before.size()) < kMinSide)
            return refusal(trial, req.gap, before.size(), "before", std::max<std::int64_t>(0, req.gap.begin - reach),
                req.gap.begin);
        if (static_cast<int>(after.size()) < kMinSide)
            return refusal(trial, req.gap, after.size(), "after", req.gap.end, std::min(frames, req.gap.end + reach));

        std::vector<std::int64_t> seeds(before.rbegin(), before.rend());
        seeds.insert(seeds.end(), after.begin(), after.end());
        std::vector<double> ts;
        for (const auto f : seeds)
            ts.push_back(static_cast<double>(f - req.gap.begin));
        const std::size_t n = ts.size();
        const std::size_t k0 = before.size() - 1; // last seed before the gap
        const QuinticSmoother sm(ts);

        // GCV's noise estimate needs n - 2m >= 20 seeds (GCVSPL's advice).
        const bool gcvFallback = mode == Mode::Gcv && n < 2 * kM + 20;
        const Mode used = gcvFallback ? Mode::Interpolate : mode;
        const auto len = static_cast<std::size_t>(req.gap.size());
        const std::vector<double>* coord[3] = { &t.x, &t.y, &t.z };
        std::vector<double> out[3];
        double dof[3] = { 0, 0, 0 };
        for (int d = 0; d < 3; ++d) {
            std::vector<double> y;
            for (const auto f : seeds)
                y.push_back((*coord[d])[static_cast<std::size_t>(f)]);
            QuinticSmoother::Fit fit;
            const double nn = static_cast<double>(n);
            switch (used) {
            case Mode::Interpolate: fit = sm.fit(y, 0.0, false); break;
            case Mode::Gcv:
                fit = minimise(sm, y, [nn](const QuinticSmoother::Fit& f) {
                    const double tau = f.residualDof / nn;
                    return tau > 1e-12 ? (f.rss / nn) / (tau * tau) : std::numeric_limits<double>::infinity();
                });
                break;
            case Mode::Mse:
                fit = minimise(sm, y, [nn, sigma2](const QuinticSmoother::Fit& f) {
                    return f.rss / nn - sigma2 + 2.0 * sigma2 * (nn - f.residualDof) / nn;
                });
                break;
            }
            dof[d] = used == Mode::Interpolate ? nn : nn - fit.residualDof;
            // Edge ramp: e(t) = e0 + (e1 - e0)(t - t0)/(t1 - t0), e = s - y at the border seeds.
            const bool ramp = edgeCorrection && fit.lambda > 0;
            const double e0 = ramp ? fit.f[k0] - y[k0] : 0.0;
            const double e1 = ramp ? fit.f[k0 + 1] - y[k0 + 1] : 0.0;
            out[d].resize(len);
            for (std::size_t i = 0; i < len; ++i) {
                const double x = static_cast<double>(i);
                const double s = (x - ts[k0]) / (ts[k0 + 1] - ts[k0]);
                out[d][i] = sm.value(fit, x) - (e0 + (e1 - e0) * s);
            }
        }
        if (!allFinite(out[0]) || !allFinite(out[1]) || !allFinite(out[2]))
            return makeError(ErrorCode::Refused, "the spline is not finite at some gap frame");
        FillOutcome o = makeOutcome(req, std::move(out[0]), std::move(out[1]), std::move(out[2]), seeds, id());
        char buf[160];
        if (used == Mode::Interpolate)
            std::snprintf(buf, sizeof buf, "%zu+%zu seed frames, interpolated%s", before.size(), after.size(),
                gcvFallback ? " (gcv needs 26 seed frames)" : "");
        else
            std::snprintf(buf, sizeof buf, "%zu+%zu seed frames, %s, %.1f/%.1f/%.1f degrees of freedom", before.size(),
                after.size(), used == Mode::Gcv ? "gcv" : "mse", dof[0], dof[1], dof[2]);
        o.note = buf;
        return o;
    }

private:
    static int wanted(std::int64_t gapLength)
    {
        return static_cast<int>(std::min<std::int64_t>(gapLength / 2 + 5, kMaxSide));
    }

    static Error refusal(
        const Trial& trial, FrameRange gap, std::size_t have, const char* side, std::int64_t from, std::int64_t to)
    {
        std::string msg = "needs " + std::to_string(kMinSide) + " valid frames " + side + " "
            + framesText(trial, gap.begin, gap.end) + "; there " + (have == 1 ? "is " : "are ") + std::to_string(have);
        if (to > from)
            msg += " in " + framesText(trial, from, to);
        return makeError(ErrorCode::NotEnoughContext, msg);
    }
};

} // namespace

std::unique_ptr<FillMethod> makeWoltringFill()
{
    return std::make_unique<WoltringFill>();
}

} // namespace trajfill
