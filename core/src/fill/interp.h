// SPDX-License-Identifier: GPL-3.0-or-later
// One-dimensional interpolation kernels used by the single-marker fill methods (private to core).
// Abscissae are frame indexes (double), strictly increasing.
#pragma once

#include <cstddef>
#include <vector>

namespace trajfill::interp {

/// Barycentric weights of the nodes: w_j = 1 / prod_{k != j} (x_j - x_k).
std::vector<double> barycentricWeights(const std::vector<double>& xs);

/// Value at x of the polynomial through (xs, ys), by the second (true) barycentric formula.
/// x must not be a node.
double barycentricEval(
    const std::vector<double>& xs, const std::vector<double>& ws, const std::vector<double>& ys, double x);

/// Node slopes of the not-a-knot cubic spline (needs >= 4 nodes; 2 or 3 nodes give the
/// interpolating polynomial's slopes).
std::vector<double> notAKnotSlopes(const std::vector<double>& xs, const std::vector<double>& ys);

/// Fritsch-Carlson (PCHIP) node slopes, with the shape-preserving one-sided end slopes.
std::vector<double> pchipSlopes(const std::vector<double>& xs, const std::vector<double>& ys);

/// Modified Akima (makima) node slopes; ends padded by parabolic extrapolation of the secants.
std::vector<double> makimaSlopes(const std::vector<double>& xs, const std::vector<double>& ys);

/// Cubic Hermite on [x0, x1] with values y0, y1 and slopes d0, d1, at x.
double hermite(double x0, double x1, double y0, double y1, double d0, double d1, double x);

} // namespace trajfill::interp
