// SPDX-License-Identifier: GPL-3.0-or-later
#include "fill/interp.h"

#include <cassert>
#include <cmath>

namespace trajfill::interp {

std::vector<double> barycentricWeights(const std::vector<double>& xs)
{
    const std::size_t n = xs.size();
    std::vector<double> w(n, 1.0);
    for (std::size_t j = 0; j < n; ++j)
        for (std::size_t k = 0; k < n; ++k)
            if (k != j)
                w[j] /= (xs[j] - xs[k]);
    return w;
}

double barycentricEval(
    const std::vector<double>& xs, const std::vector<double>& ws, const std::vector<double>& ys, double x)
{
    double num = 0.0, den = 0.0;
    for (std::size_t j = 0; j < xs.size(); ++j) {
        const double t = ws[j] / (x - xs[j]);
        num += t * ys[j];
        den += t;
    }
    return num / den;
}

namespace {

std::vector<double> secants(const std::vector<double>& xs, const std::vector<double>& ys, std::vector<double>& h)
{
    const std::size_t n = xs.size();
    h.resize(n - 1);
    std::vector<double> d(n - 1);
    for (std::size_t i = 0; i + 1 < n; ++i) {
        h[i] = xs[i + 1] - xs[i];
        d[i] = (ys[i + 1] - ys[i]) / h[i];
    }
    return d;
}

int sign(double v)
{
    return (v > 0) - (v < 0);
}

} // namespace

std::vector<double> notAKnotSlopes(const std::vector<double>& xs, const std::vector<double>& ys)
{
    const std::size_t n = xs.size();
    assert(n >= 2);
    std::vector<double> h;
    const std::vector<double> del = secants(xs, ys, h);
    if (n == 2)
        return { del[0], del[0] };
    if (n == 3) {
        // The parabola through the three points.
        const double c = (del[1] - del[0]) / (xs[2] - xs[0]);
        return { del[0] - c * h[0], del[0] + c * h[0], del[1] + c * h[1] };
    }
    // Tridiagonal system in the slopes (de Boor, "A Practical Guide to Splines", not-a-knot ends).
    std::vector<double> a(n, 0.0), b(n, 0.0), c(n, 0.0), r(n, 0.0);
    b[0] = h[1];
    c[0] = h[0] + h[1];
    r[0] = ((h[0] + 2.0 * c[0]) * h[1] * del[0] + h[0] * h[0] * del[1]) / c[0];
    for (std::size_t i = 1; i + 1 < n; ++i) {
        a[i] = h[i];
        b[i] = 2.0 * (h[i - 1] + h[i]);
        c[i] = h[i - 1];
        r[i] = 3.0 * (h[i] * del[i - 1] + h[i - 1] * del[i]);
    }
    const double hl = h[n - 2], hp = h[n - 3];
    a[n - 1] = hl + hp;
    b[n - 1] = hp;
    r[n - 1] = (hl * hl * del[n - 3] + (2.0 * a[n - 1] + hl) * hp * del[n - 2]) / a[n - 1];
    // Thomas algorithm.
    for (std::size_t i = 1; i < n; ++i) {
        const double m = a[i] / b[i - 1];
        b[i] -= m * c[i - 1];
        r[i] -= m * r[i - 1];
    }
    std::vector<double> s(n);
    s[n - 1] = r[n - 1] / b[n - 1];
    for (std::size_t i = n - 1; i-- > 0;)
        s[i] = (r[i] - c[i] * s[i + 1]) / b[i];
    return s;
}

std::vector<double> pchipSlopes(const std::vector<double>& xs, const std::vector<double>& ys)
{
    const std::size_t n = xs.size();
    assert(n >= 2);
    std::vector<double> h;
    const std::vector<double> del = secants(xs, ys, h);
    std::vector<double> d(n, 0.0);
    if (n == 2) {
        d[0] = d[1] = del[0];
        return d;
    }
    for (std::size_t k = 1; k + 1 < n; ++k) {
        if (sign(del[k - 1]) * sign(del[k]) > 0) {
            const double w1 = 2.0 * h[k] + h[k - 1];
            const double w2 = h[k] + 2.0 * h[k - 1];
            d[k] = (w1 + w2) / (w1 / del[k - 1] + w2 / del[k]);
        }
    }
    auto endSlope = [](double h0, double h1, double d0, double d1) {
        double s = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
        if (sign(s) != sign(d0))
            s = 0.0;
        else if (sign(d0) != sign(d1) && std::abs(s) > std::abs(3.0 * d0))
            s = 3.0 * d0;
        return s;
    };
    d[0] = endSlope(h[0], h[1], del[0], del[1]);
    d[n - 1] = endSlope(h[n - 2], h[n - 3], del[n - 2], del[n - 3]);
    return d;
}

std::vector<double> makimaSlopes(const std::vector<double>& xs, const std::vector<double>& ys)
{
    const std::size_t n = xs.size();
    assert(n >= 2);
    std::vector<double> h;
    const std::vector<double> del = secants(xs, ys, h);
    if (n == 2)
        return { del[0], del[0] };
    // m[k + 2] = del[k]; two secants padded at each end by parabolic (linear-in-secant) extrapolation.
    const std::size_t ns = del.size();
    std::vector<double> m(ns + 4);
    for (std::size_t k = 0; k < ns; ++k)
        m[k + 2] = del[k];
    m[1] = 2.0 * m[2] - m[3];
    m[0] = 2.0 * m[1] - m[2];
    m[ns + 2] = 2.0 * m[ns + 1] - m[ns];
    m[ns + 3] = 2.0 * m[ns + 2] - m[ns + 1];
    std::vector<double> d(n);
    for (std::size_t i = 0; i < n; ++i) {
        // Node i lies between secants m[i+1] (left) and m[i+2] (right).
        const double mm2 = m[i], mm1 = m[i + 1], m0 = m[i + 2], mp1 = m[i + 3];
        const double w1 = std::abs(mp1 - m0) + 0.5 * std::abs(mp1 + m0);
        const double w2 = std::abs(mm1 - mm2) + 0.5 * std::abs(mm1 + mm2);
        d[i] = (w1 + w2) > 0.0 ? (w1 * mm1 + w2 * m0) / (w1 + w2) : 0.5 * (mm1 + m0);
    }
    return d;
}

double hermite(double x0, double x1, double y0, double y1, double d0, double d1, double x)
{
    const double h = x1 - x0;
    const double t = (x - x0) / h;
    const double t2 = t * t, t3 = t2 * t;
    const double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + t, h01 = -2 * t3 + 3 * t2, h11 = t3 - t2;
    return h00 * y0 + h10 * h * d0 + h01 * y1 + h11 * h * d1;
}

} // namespace trajfill::interp
