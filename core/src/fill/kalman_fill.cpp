// SPDX-License-Identifier: GPL-3.0-or-later
// Low-dimensional Kalman smoothing over all markers, after
//   Burke M., Lasenby J. (2016). Estimating missing marker positions using low dimensional Kalman
//   smoothing. J Biomech 49(9):1854-1858. doi:10.1016/j.jbiomech.2016.04.016
// written from the model's equations (standard Kalman / Rauch-Tung-Striebel form; no code taken from
// the authors' MoGapFill or its copies).
//   Rauch H.E., Tung F., Striebel C.T. (1965). Maximum likelihood estimates of linear dynamic systems.
//   AIAA J 3(8):1445-1450.
//
// Model, on a window of frames around the gap (`window` frames each side, clipped to the trial):
//  1. Markers: the target plus the physical markers (donors.h) seen somewhere in the window. Training
//     frames X_c = frames of the window where all of them are seen; if that leaves fewer than
//     max(30, min(2p, half the target's frames)) (p = 3 x markers), the donor missing most often is
//     dropped, and again, until enough remain.
//  2. PCA: mu = mean of X_c; eigenvectors of the scatter matrix (from the frames' Gram matrix when
//     there are fewer training frames than coordinates); d = the smallest count whose
//     singular values (square roots of the eigenvalues) reach (1 - tol) of their sum, or `components`.
//     A frame is x_t = mu + V s_t, V (p x d) orthonormal, s_t the state.
//  3. Dynamics: random walk s_t = s_{t-1} + w_t, w_t ~ N(0, Q), Q = V' diag(q) V with q_j the mean of
//     (x_j(b) - x_j(a))^2 / (b - a) over consecutive training frames a < b (a random walk's increment
//     variance per frame; consecutive complete frames give the plain squared difference).
//  4. Observation at frame t: the seen coordinates, z_t = H_t x_t + v_t, v_t ~ N(0, r I), so
//     z_t - H_t mu = C_t s_t + v_t with C_t = H_t V. Unseen markers are dropped from the row; the target
//     is unseen throughout the gap being filled.
//  5. Forward filter, information form: prediction s- = s_{t-1}, P- = P_{t-1} + Q (at the window's
//     first frame s- = 0, P- = 1e4 x the first component's variance, i.e. diffuse);
//     P_t^-1 = P-^-1 + C_t'C_t / r,  s_t = P_t (P-^-1 s- + C_t'(z_t - H_t mu) / r),
//     with C_t'C_t = I - V_m'V_m (V_m = the unseen rows of V) when few are unseen. A frame with nothing
//     seen keeps the prediction (s_t = s-, P_t = P-).
//  6. RTS smoother: J_t = P_t (P-_{t+1})^-1, s^_t = s_t + J_t (s^_{t+1} - s_t) (s-_{t+1} = s_t).
//  7. Read-out x^_t = mu + V s^_t for the target's gap frames.
//  8. Continuity correction (Tits et al. 2018, not in Burke & Lasenby; `edge-correction`, on by
//     default): the offsets measured - x^ at the frames next to the gap are blended linearly across it
//     and added, so the fill meets the measured data at both edges (one side only: added unchanged).
// Observation noise r = `sigma-r` mm^2, converted to the trial's units. The window bounds the cost:
// the complete frames around a gap pin the state (r << Q), so frames farther out do not change the
// fill; they only feed the PCA. Cost O(n_c p^2 + p^3) for the PCA (n_c <= 2 x window) and
// O((g + 2 window) (d^3 + p d)) for the filter and smoother, whatever the trial's length.
#include "fill/fill_util.h"
#include "fill/methods.h"

#include <trajfill/fill/donors.h>
#include <trajfill/fill/work_count.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace trajfill {
namespace {

using namespace fillutil;

constexpr std::size_t kMinTrain = 30; // fewest complete frames the PCA is trained on

class KalmanFill final : public FillMethod
{
public:
    std::string id() const override { return "kalman"; }
    std::string displayName() const override { return "Kalman smoother (Burke & Lasenby 2016)"; }
    std::string description() const override
    {
        return "Low-dimensional Kalman smoothing: all markers move in a few principal components learnt from "
               "the frames near the gap where all are seen; a random-walk smoother follows them through the gap, "
               "even where other markers are missing too.";
    }
    std::vector<ParamSpec> parameters() const override
    {
        return { { "window", "Window (frames each side)", ParamSpec::Kind::Int, "300", 20, 100000, {},
                     "Frames on each side of the gap the model learns from and smooths over." },
            { "tol", "Tolerance", ParamSpec::Kind::Double, "0.01", 1e-6, 0.5, {},
                "Components are kept until their singular values reach 1 - tol of the sum." },
            { "components", "Components", ParamSpec::Kind::Int, "0", 0, 300, {},
                "Number of principal components; 0 = chosen by tol." },
            { "sigma-r", "Observation noise (mm^2)", ParamSpec::Kind::Double, "0.001", 1e-9, 10000, {},
                "Variance of the measured coordinates; small pins the model to the markers that are seen." },
            { "edge-correction", "Edge correction", ParamSpec::Kind::Bool, "true", 0, 0, {},
                "Add a linear ramp so the fill meets the measured data at both gap edges (Tits et al. "
                "2018)." } };
    }
    FillRequirements requirements(const ParamValues&, std::int64_t) const override { return { 0, 0, 1 }; }

    Result<FillOutcome> fill(const FillRequest& req) const override
    {
        if (auto st = checkRequest(req); !st)
            return st.error();
        const Trial& trial = *req.trial;
        const std::int64_t window = req.params.integer("window", 300);
        const double tol = req.params.number("tol", 0.01);
        const std::int64_t components = req.params.integer("components", 0);
        const double sigmaRmm = req.params.number("sigma-r", 1e-3);
        const bool edgeCorrection = req.params.flag("edge-correction", true);
        if (window < 20 || window > 100000)
            return makeError(ErrorCode::InvalidArgument, "window must be between 20 and 100000 frames");
        if (!(tol > 0 && tol < 1) || components < 0 || !(sigmaRmm > 0))
            return makeError(ErrorCode::InvalidArgument, "tol must be in (0, 1), components 0 or more and sigma-r > 0");
        const double scale = unitScale(trial.units);
        const double r = sigmaRmm * scale * scale;

        const Trajectory& target = trial.markers[req.marker].traj;
        const auto frames = static_cast<std::int64_t>(target.frameCount());
        const std::int64_t lo = std::max<std::int64_t>(0, req.gap.begin - window);
        const std::int64_t hi = std::min(frames, req.gap.end + window);
        countFrames(hi - lo);
        auto targetSeen = [&](std::int64_t f) { return !req.gap.contains(f) && target.isValid(f); };

        // 1. Markers and training frames.
        std::vector<std::size_t> donors;
        for (const std::size_t m : nearestDonors(trial, req.marker, req.gap)) {
            const Trajectory& d = trial.markers[m].traj;
            for (std::int64_t f = lo; f < hi; ++f)
                if (d.isValid(f)) {
                    donors.push_back(m);
                    break;
                }
        }
        if (donors.empty())
            return makeError(ErrorCode::NotEnoughDonors,
                "needs at least one other marker seen in " + framesText(trial, lo, hi) + "; there is none");
        std::vector<std::int64_t> seen;
        for (std::int64_t f = lo; f < hi; ++f)
            if (targetSeen(f))
                seen.push_back(f);
        // Donors by how often they are missing where the target is seen (most first, then by index).
        std::vector<std::size_t> misses(donors.size(), 0);
        for (std::size_t k = 0; k < donors.size(); ++k)
            for (const std::int64_t f : seen)
                if (!trial.markers[donors[k]].traj.isValid(f))
                    ++misses[k];
        auto complete = [&]() {
            std::vector<std::int64_t> out;
            for (const std::int64_t f : seen)
                if (std::all_of(
                        donors.begin(), donors.end(), [&](std::size_t m) { return trial.markers[m].traj.isValid(f); }))
                    out.push_back(f);
            return out;
        };
        std::vector<std::int64_t> train = complete();
        for (;;) {
            const std::size_t p = 3 * (donors.size() + 1);
            const std::size_t want = std::max(kMinTrain, std::min(2 * p, seen.size() / 2));
            if (train.size() >= want || donors.size() <= 1)
                break;
            const auto worst =
                static_cast<std::size_t>(std::max_element(misses.begin(), misses.end()) - misses.begin());
            if (misses[worst] == 0)
                break;
            donors.erase(donors.begin() + static_cast<std::ptrdiff_t>(worst));
            misses.erase(misses.begin() + static_cast<std::ptrdiff_t>(worst));
            train = complete();
        }
        if (train.size() < kMinTrain)
            return makeError(ErrorCode::NotEnoughContext,
                "needs " + std::to_string(kMinTrain) + " frames in " + framesText(trial, lo, hi)
                    + " where the marker and its donors are all seen; there are " + std::to_string(train.size()));

        // Columns: the target's x, y, z, then each donor's.
        std::vector<const Trajectory*> cols { &target };
        for (const std::size_t m : donors)
            cols.push_back(&trial.markers[m].traj);
        const auto p = static_cast<Eigen::Index>(3 * cols.size());
        const auto nc = static_cast<Eigen::Index>(train.size());
        auto row = [&](std::int64_t f, Eigen::Ref<Eigen::VectorXd> out) {
            for (std::size_t k = 0; k < cols.size(); ++k) {
                const Vec3 v = at(*cols[k], f);
                for (int d = 0; d < 3; ++d)
                    out(static_cast<Eigen::Index>(3 * k) + d) = v[static_cast<std::size_t>(d)];
            }
        };

        // 2. PCA of the training frames.
        Eigen::MatrixXd xc(p, nc); // one frame per column
        for (Eigen::Index i = 0; i < nc; ++i)
            row(train[static_cast<std::size_t>(i)], xc.col(i));
        const Eigen::VectorXd mu = xc.rowwise().mean();
        xc.colwise() -= mu;
        // Principal axes from the smaller Gram matrix: X X' (p x p), or with fewer training frames than
        // coordinates X'X (n_c x n_c), whose eigenvectors u give the axes X u / sqrt(eigenvalue).
        const bool byFrames = nc < p;
        const Eigen::Index gn = byFrames ? nc : p;
        Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(gn, gn);
        if (byFrames)
            gram.selfadjointView<Eigen::Lower>().rankUpdate(xc.transpose());
        else
            gram.selfadjointView<Eigen::Lower>().rankUpdate(xc);
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(gram);
        const Eigen::VectorXd& ev = es.eigenvalues(); // ascending
        Eigen::Index dim = 0;
        if (components > 0) {
            dim = std::min<Eigen::Index>({ static_cast<Eigen::Index>(components), p, nc - 1 });
        } else {
            double total = 0.0;
            for (Eigen::Index i = 0; i < gn; ++i)
                total += std::sqrt(std::max(0.0, ev(i)));
            double acc = 0.0;
            for (dim = 0; dim < gn;) {
                acc += std::sqrt(std::max(0.0, ev(gn - 1 - dim)));
                ++dim;
                if (!(total > 0) || acc >= (1.0 - tol) * total)
                    break;
            }
        }
        // Axes with (numerically) zero variance carry nothing; keep the ones the data span.
        while (dim > 1 && !(ev(gn - dim) > 1e-12 * ev(gn - 1)))
            --dim;
        Eigen::MatrixXd v(p, dim);
        for (Eigen::Index i = 0; i < dim; ++i) {
            if (byFrames)
                v.col(i) = (xc * es.eigenvectors().col(gn - 1 - i)).normalized();
            else
                v.col(i) = es.eigenvectors().col(gn - 1 - i);
        }
        const double firstVariance =
            std::max(ev(gn - 1) / static_cast<double>(std::max<Eigen::Index>(1, nc - 1)), scale * scale);

        // 3. Process noise from the training frames' increments.
        Eigen::VectorXd q = Eigen::VectorXd::Zero(p);
        for (Eigen::Index i = 1; i < nc; ++i) {
            const double dt =
                static_cast<double>(train[static_cast<std::size_t>(i)] - train[static_cast<std::size_t>(i - 1)]);
            q += (xc.col(i) - xc.col(i - 1)).array().square().matrix() / dt;
        }
        q /= static_cast<double>(nc - 1);
        q = q.cwiseMax(1e-12 * std::max(q.mean(), scale * scale));
        const Eigen::MatrixXd qs = v.transpose() * q.asDiagonal() * v;

        // 5. Forward filter over the window.
        const std::int64_t len = hi - lo;
        const Eigen::MatrixXd eye = Eigen::MatrixXd::Identity(dim, dim);
        std::vector<Eigen::VectorXd> filtered(static_cast<std::size_t>(len));
        std::vector<Eigen::MatrixXd> gain(static_cast<std::size_t>(len)); // J_t
        Eigen::MatrixXd pPrev, pPred, lambdaPred, info;
        Eigen::VectorXd sPred, x(p), z(p);
        std::vector<Eigen::Index> unseen;
        std::int64_t blind = 0; // frames with nothing seen
        for (std::int64_t i = 0; i < len; ++i) {
            const std::int64_t f = lo + i;
            if (i == 0) {
                sPred = Eigen::VectorXd::Zero(dim);
                pPred = 1e4 * firstVariance * eye;
            } else {
                sPred = filtered[static_cast<std::size_t>(i - 1)];
                pPred = pPrev + qs;
            }
            Eigen::LLT<Eigen::MatrixXd> llt(pPred);
            lambdaPred = llt.solve(eye);
            if (i > 0)
                gain[static_cast<std::size_t>(i - 1)] = pPrev * lambdaPred;
            // Observation: seen coordinates minus the mean; zeros where unseen.
            unseen.clear();
            row(f, x);
            for (std::size_t k = 0; k < cols.size(); ++k) {
                const bool ok = k == 0 ? targetSeen(f) : cols[k]->isValid(f);
                for (int d = 0; d < 3; ++d) {
                    const auto j = static_cast<Eigen::Index>(3 * k) + d;
                    if (ok) {
                        z(j) = x(j) - mu(j);
                    } else {
                        z(j) = 0.0;
                        unseen.push_back(j);
                    }
                }
            }
            if (static_cast<Eigen::Index>(unseen.size()) == p) {
                ++blind;
                filtered[static_cast<std::size_t>(i)] = sPred;
                pPrev = pPred;
                continue;
            }
            // C'C = sum over seen rows of v_j v_j' = I - sum over unseen rows (V orthonormal).
            if (2 * static_cast<Eigen::Index>(unseen.size()) <= p) {
                info = eye;
                for (const Eigen::Index j : unseen)
                    info.noalias() -= v.row(j).transpose() * v.row(j);
            } else {
                info.setZero(dim, dim);
                std::size_t u = 0;
                for (Eigen::Index j = 0; j < p; ++j) {
                    if (u < unseen.size() && unseen[u] == j) {
                        ++u;
                        continue;
                    }
                    info.noalias() += v.row(j).transpose() * v.row(j);
                }
            }
            info = lambdaPred + info / r;
            const Eigen::VectorXd b = lambdaPred * sPred + v.transpose() * z / r;
            Eigen::LLT<Eigen::MatrixXd> li(info);
            filtered[static_cast<std::size_t>(i)] = li.solve(b);
            pPrev = li.solve(eye);
        }

        // 6. RTS smoother, back to the frame before the gap.
        const std::int64_t t0 = req.gap.begin - 1, t1 = req.gap.end;
        const std::int64_t stop = std::max(lo, t0);
        std::vector<Eigen::VectorXd> smoothed(static_cast<std::size_t>(len));
        smoothed[static_cast<std::size_t>(len - 1)] = filtered[static_cast<std::size_t>(len - 1)];
        for (std::int64_t i = len - 2; i >= stop - lo; --i) {
            const auto k = static_cast<std::size_t>(i);
            smoothed[k] = filtered[k] + gain[k] * (smoothed[k + 1] - filtered[k]);
        }

        // 7. Read-out of the target's rows.
        const Eigen::MatrixXd vt = v.topRows(3);
        auto estimate = [&](std::int64_t f) -> Eigen::Vector3d {
            return mu.head<3>() + vt * smoothed[static_cast<std::size_t>(f - lo)];
        };
        const auto n = static_cast<std::size_t>(req.gap.size());
        std::vector<double> out[3];
        for (int d = 0; d < 3; ++d)
            out[d].resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            const Eigen::Vector3d e = estimate(req.gap.begin + static_cast<std::int64_t>(i));
            for (int d = 0; d < 3; ++d)
                out[d][i] = e(d);
        }
        // 8. Continuity correction.
        const bool has0 = t0 >= lo && target.isValid(t0);
        const bool has1 = t1 < hi && target.isValid(t1);
        std::vector<std::int64_t> context;
        if (has0)
            context.push_back(t0);
        if (has1)
            context.push_back(t1);
        if (edgeCorrection && (has0 || has1)) {
            Eigen::Vector3d o0 = Eigen::Vector3d::Zero(), o1 = Eigen::Vector3d::Zero();
            if (has0) {
                const Vec3 m = at(target, t0);
                o0 = Eigen::Vector3d(m[0], m[1], m[2]) - estimate(t0);
            }
            if (has1) {
                const Vec3 m = at(target, t1);
                o1 = Eigen::Vector3d(m[0], m[1], m[2]) - estimate(t1);
            }
            if (!has0)
                o0 = o1;
            if (!has1)
                o1 = o0;
            for (std::size_t i = 0; i < n; ++i) {
                const std::int64_t f = req.gap.begin + static_cast<std::int64_t>(i);
                const double s = has0 && has1 ? static_cast<double>(f - t0) / static_cast<double>(t1 - t0) : 0.0;
                for (int d = 0; d < 3; ++d)
                    out[d][i] += (1.0 - s) * o0(d) + s * o1(d);
            }
        }
        if (!allFinite(out[0]) || !allFinite(out[1]) || !allFinite(out[2]))
            return makeError(ErrorCode::Refused, "the smoothed reconstruction is not finite");
        FillOutcome o = makeOutcome(req, std::move(out[0]), std::move(out[1]), std::move(out[2]), context, id());
        o.donors = donors;
        char buf[200];
        std::snprintf(buf, sizeof buf, "%zu markers, %lld components, %lld training frames in %s%s", cols.size(),
            static_cast<long long>(dim), static_cast<long long>(nc), framesText(trial, lo, hi).c_str(),
            edgeCorrection && (has0 || has1) ? ", edge-corrected" : "");
        o.note = buf;
        if (blind > 0)
            o.note += ", " + std::to_string(blind) + " frames with no marker seen (bridged)";
        return o;
    }
};

} // namespace

std::unique_ptr<FillMethod> makeKalmanFill()
{
    return std::make_unique<KalmanFill>();
}

} // namespace trajfill
