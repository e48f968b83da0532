// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <vector>

namespace trajfill {

/// Model averaging by stacking: the weights w (w >= 0, sum 1) that minimise w'Gw, the squared error of
/// the combined fill sum_k w_k f_k, where G is the Gram matrix of the candidates' errors on the test
/// gaps (G_jk = sum over test samples of e_j e_k, e = fill - truth), n x n, row-major. A candidate
/// whose weight would be negative is dropped and the rest solved again, so the result never
/// extrapolates beyond the candidates. Independent errors of variances a and b give b/(a+b) and
/// a/(a+b), the inverse-variance weights of Tits et al. 2018; correlated errors shift the weight
/// to the candidate whose errors the others do not share. Returns {} for n == 0.
std::vector<double> stackingWeights(const std::vector<double>& gram, std::size_t n);

} // namespace trajfill
