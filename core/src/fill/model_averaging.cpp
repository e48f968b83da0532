// SPDX-License-Identifier: GPL-3.0-or-later
#include <trajfill/fill/model_averaging.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace trajfill {

std::vector<double> stackingWeights(const std::vector<double>& gram, std::size_t n)
{
    std::vector<double> w(n, 0.0);
    if (n == 0 || gram.size() != n * n)
        return {};
    std::vector<bool> in(n, true);
    for (;;) {
        std::vector<std::size_t> idx;
        for (std::size_t k = 0; k < n; ++k)
            if (in[k])
                idx.push_back(k);
        const auto q = static_cast<Eigen::Index>(idx.size());
        Eigen::MatrixXd sub(q, q);
        for (Eigen::Index a = 0; a < q; ++a)
            for (Eigen::Index b = 0; b < q; ++b)
                sub(a, b) = gram[idx[static_cast<std::size_t>(a)] * n + idx[static_cast<std::size_t>(b)]];
        // A relative ridge keeps candidates that fill almost alike from an ill-conditioned solve.
        sub.diagonal() *= 1.0 + 1e-6;
        // Lagrange multiplier solution of min w'Gw with sum(w) = 1: w = G^-1 1 / (1' G^-1 1).
        const Eigen::VectorXd u = sub.ldlt().solve(Eigen::VectorXd::Ones(q));
        const double total = u.sum();
        std::fill(w.begin(), w.end(), 0.0);
        std::size_t worst = n;
        for (Eigen::Index a = 0; a < q; ++a) {
            const double v = u(a) / total;
            const std::size_t k = idx[static_cast<std::size_t>(a)];
            w[k] = std::isfinite(v) ? v : -1.0;
            if (w[k] < 0.0 && (worst == n || w[k] < w[worst]))
                worst = k;
        }
        if (worst == n)
            return w;
        if (q == 1) { // only a degenerate Gram gets here: keep that candidate alone
            std::fill(w.begin(), w.end(), 0.0);
            w[idx.front()] = 1.0;
            return w;
        }
        in[worst] = false;
    }
}

} // namespace trajfill
