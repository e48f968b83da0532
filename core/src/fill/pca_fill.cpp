// SPDX-License-Identifier: GPL-3.0-or-later
// Multi-marker PCA reconstruction after Gloersen & Federolf 2016 (PredictMissingMarkers,
// one gapped marker at a time, "R2"), with its defaults (weight scale 200 mm, target weight 0.02,
// distal threshold 0.5, 99 % cumulative singular values).
//  1. Markers: the target plus every physical marker seen throughout the gap; markers that have
//     gaps elsewhere and are distal (mean distance > threshold x mean distance of all) are left out,
//     and so are markers whose weight (step 3) would be below 1e-4.
//  2. Per frame, the mean position of those markers is subtracted (a frame moving with the body).
//  3. Training frames = frames where all of them are valid. N = training data, N0 = N with the
//     target's columns zeroed; columns z-scored with N's mean/std and weighted exp(-d^2/(2 s^2))
//     (d = mean distance to the target; the target itself gets the small target weight).
//  4. Principal axes of N and N0 (eigenvectors of the covariance); k = the smallest count reaching
//     the cumulative singular-value fraction in either; T = V_N0' V_N.
//  5. Gap frames: X0 (target zeroed) -> X0 V_N0 T V_N', weights and z-scores undone, mean added back.
//  6. Continuity correction (Tits et al. 2018, on by default, `edge-correction`): the nearest
//     training frames before and after the gap (t0, t1) are reconstructed the same way; the
//     per-coordinate offsets measured(t) - reconstructed(t) there are blended linearly across the
//     gap and added, so the fill meets the measured data at both edges. With one side only, its
//     offset is added unchanged.
#include "fill/fill_util.h"
#include "fill/methods.h"

#include <trajfill/fill/donors.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace trajfill {
namespace {

using namespace fillutil;

double unitScale(const std::string& units)
{
    if (units == "m")
        return 0.001;
    if (units == "cm")
        return 0.1;
    return 1.0;
}

/// Eigen-decomposition of a covariance (of the weighted, z-scored data: its singular values are
/// the square roots of the eigenvalues) by `es` (kept per thread so repeated fills of the same size
/// reuse its storage); returns the number of axes needed to reach `fraction` of the singular-value
/// sum. The axes, by decreasing singular value, are es.eigenvectors() read from the last column.
int componentsNeeded(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>& es, const Eigen::MatrixXd& cov, double fraction)
{
    es.compute(cov);
    const Eigen::Index n = cov.cols();
    const auto& ev = es.eigenvalues();
    double total = 0.0;
    for (Eigen::Index i = 0; i < n; ++i)
        total += std::sqrt(std::max(0.0, ev(n - 1 - i)));
    double acc = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
        acc += std::sqrt(std::max(0.0, ev(n - 1 - i)));
        if (total <= 0.0 || acc >= fraction * total)
            return static_cast<int>(i + 1);
    }
    return static_cast<int>(n);
}

/// The first k principal axes (decreasing singular value) of a computed decomposition.
void leadingAxes(const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>& es, Eigen::Index k, Eigen::MatrixXd& out)
{
    const Eigen::Index n = es.eigenvectors().cols();
    out.resize(n, k);
    for (Eigen::Index i = 0; i < k; ++i)
        out.col(i) = es.eigenvectors().col(n - 1 - i);
}

class PcaFill final : public FillMethod
{
public:
    std::string id() const override { return "pca"; }
    std::string displayName() const override { return "PCA (Gloersen & Federolf 2016)"; }
    std::string description() const override
    {
        return "Reconstructs the marker from the other markers' movement patterns (weighted principal "
               "component analysis of the frames where all are seen).";
    }
    std::vector<ParamSpec> parameters() const override
    {
        return { { "weight-scale", "Weight scale (mm)", ParamSpec::Kind::Double, "200", 1, 10000, {},
                   "Markers this far from the target get weight exp(-1/2)." },
                 { "target-weight", "Target weight", ParamSpec::Kind::Double, "0.02", 0.0001, 1, {},
                   "Weight of the gapped marker's own columns." },
                 { "distal-threshold", "Distal threshold", ParamSpec::Kind::Double, "0.5", 0, 10, {},
                   "Gapped markers farther than this times the mean distance are left out." },
                 { "min-cum-sv", "Cumulative singular values", ParamSpec::Kind::Double, "0.99", 0.5, 1, {},
                   "Fraction of the singular-value sum the kept components reach." },
                 { "edge-correction", "Edge correction", ParamSpec::Kind::Bool, "true", 0, 0, {},
                   "Add a linear ramp so the fill meets the measured data at both gap edges (Tits et al. "
                   "2018); off = Gloersen & Federolf's reconstruction unchanged." } };
    }
    FillRequirements requirements(const ParamValues&, std::int64_t) const override { return { 0, 0, 3 }; }

    Result<FillOutcome> fill(const FillRequest& req) const override
    {
        if (auto st = checkRequest(req); !st)
            return st.error();
        const Trial& trial = *req.trial;
        const double scaleMm = unitScale(trial.units);
        const double sigma = req.params.number("weight-scale", 200.0) * scaleMm;
        const double targetWeight = req.params.number("target-weight", 0.02);
        const double distal = req.params.number("distal-threshold", 0.5);
        const double minCum = req.params.number("min-cum-sv", 0.99);
        const bool edgeCorrection = req.params.flag("edge-correction", true);
        if (!(sigma > 0) || !(targetWeight > 0) || !(distal >= 0) || !(minCum > 0 && minCum <= 1))
            return makeError(ErrorCode::InvalidArgument, "weight-scale and target-weight must be > 0, "
                                                         "min-cum-sv in (0, 1]");
        const Trajectory& target = trial.markers[req.marker].traj;
        const auto frames = static_cast<std::int64_t>(target.frameCount());

        // Candidate donors: physical markers seen throughout the gap.
        std::vector<std::size_t> donors;
        for (const std::size_t m : physicalMarkers(trial))
            if (m != req.marker && validThroughout(trial.markers[m].traj, req.gap.begin, req.gap.end))
                donors.push_back(m);
        // Mean distances to the target where both are seen.
        std::vector<std::int64_t> targetFrames;
        for (std::int64_t f = 0; f < frames; ++f)
            if (target.isValid(f) && !req.gap.contains(f))
                targetFrames.push_back(f);
        std::vector<double> dist(donors.size());
        double meanDist = 0.0;
        for (std::size_t k = 0; k < donors.size(); ++k) {
            dist[k] = distanceStats(target, trial.markers[donors[k]].traj, targetFrames).mean;
            meanDist += dist[k];
        }
        if (!donors.empty())
            meanDist /= static_cast<double>(donors.size());
        {
            std::vector<std::size_t> kept;
            std::vector<double> keptDist;
            for (std::size_t k = 0; k < donors.size(); ++k) {
                const Trajectory& d = trial.markers[donors[k]].traj;
                const bool gapped = d.validCount() != d.frameCount();
                if (gapped && dist[k] > distal * meanDist)
                    continue;
                // Markers so far away that their weight is below 1e-4 (4.3 weight scales) carry no
                // information into the weighted PCA; leaving them out keeps the fill fast.
                if (std::exp(-dist[k] * dist[k] / (2.0 * sigma * sigma)) < 1e-4)
                    continue;
                kept.push_back(donors[k]);
                keptDist.push_back(dist[k]);
            }
            donors = std::move(kept);
            dist = std::move(keptDist);
        }
        if (donors.size() < 3)
            return makeError(ErrorCode::NotEnoughDonors, "needs 3 other markers seen throughout "
                                                             + framesText(trial, req.gap.begin, req.gap.end)
                                                             + "; found " + std::to_string(donors.size()));

        // Training frames: target and every donor valid.
        std::vector<std::int64_t> train;
        for (const std::int64_t f : targetFrames) {
            bool all = true;
            for (const std::size_t m : donors)
                if (!trial.markers[m].traj.isValid(f)) {
                    all = false;
                    break;
                }
            if (all)
                train.push_back(f);
        }
        const std::size_t cols = 3 * (donors.size() + 1);
        const std::size_t minTrain = std::max<std::size_t>(10, donors.size() + 1);
        if (train.size() < minTrain)
            return makeError(ErrorCode::NotEnoughContext,
                             "needs " + std::to_string(minTrain) + " frames where the marker and its "
                                 + std::to_string(donors.size()) + " donors are all seen; there are "
                                 + std::to_string(train.size()));

        // Edge frames for the continuity correction: the nearest training frames either side.
        std::int64_t edgeBefore = -1, edgeAfter = -1;
        if (edgeCorrection) {
            const auto it = std::lower_bound(train.begin(), train.end(), req.gap.begin);
            if (it != train.begin())
                edgeBefore = *(it - 1);
            if (it != train.end())
                edgeAfter = *it;
        }
        // Rows: training frames, gap frames, then the edge frames (t0, t1) if any. Column block 0
        // is the target.
        const auto nTrain = static_cast<Eigen::Index>(train.size());
        const auto nGap = static_cast<Eigen::Index>(req.gap.size());
        const Eigen::Index nEdge = (edgeBefore >= 0 ? 1 : 0) + (edgeAfter >= 0 ? 1 : 0);
        // Per-thread work matrices: repeated fills of the same shape (an evaluation) reuse them
        // instead of mapping fresh pages for every gap.
        thread_local Eigen::MatrixXd x, nn;
        x.resize(nTrain + nGap + nEdge, static_cast<Eigen::Index>(cols));
        Eigen::MatrixXd mean(x.rows(), 3);
        auto frameOf = [&](Eigen::Index r) {
            if (r < nTrain)
                return train[static_cast<std::size_t>(r)];
            if (r < nTrain + nGap)
                return req.gap.begin + (r - nTrain);
            return (r == nTrain + nGap && edgeBefore >= 0) ? edgeBefore : edgeAfter;
        };
        for (Eigen::Index r = 0; r < x.rows(); ++r) {
            const std::int64_t f = frameOf(r);
            Eigen::Vector3d c = Eigen::Vector3d::Zero();
            for (std::size_t k = 0; k < donors.size(); ++k) {
                const Vec3 p = at(trial.markers[donors[k]].traj, f);
                for (int d = 0; d < 3; ++d)
                    x(r, static_cast<Eigen::Index>(3 * (k + 1) + static_cast<std::size_t>(d))) = p[static_cast<std::size_t>(d)];
                c += Eigen::Vector3d(p[0], p[1], p[2]);
            }
            c /= static_cast<double>(donors.size());
            mean.row(r) = c.transpose();
            if (r < nTrain) {
                const Vec3 p = at(target, f);
                for (int d = 0; d < 3; ++d)
                    x(r, d) = p[static_cast<std::size_t>(d)];
            } else {
                x.row(r).head<3>().setZero();
            }
            for (std::size_t k = 0; k <= donors.size(); ++k)
                if (k > 0 || r < nTrain)
                    x.row(r).segment<3>(static_cast<Eigen::Index>(3 * k)) -= c.transpose();
        }
        const auto trainRows = x.topRows(nTrain);
        const Eigen::RowVectorXd mu = trainRows.colwise().mean();
        Eigen::RowVectorXd sd = ((trainRows.rowwise() - mu).array().square().colwise().sum()
                                 / std::max<double>(1.0, static_cast<double>(nTrain - 1)))
                                    .sqrt();
        for (Eigen::Index c = 0; c < sd.size(); ++c)
            if (!(sd(c) > 1e-12))
                sd(c) = 1.0;
        Eigen::RowVectorXd w(static_cast<Eigen::Index>(cols));
        w.head<3>().setConstant(targetWeight);
        for (std::size_t k = 0; k < donors.size(); ++k)
            w.segment<3>(static_cast<Eigen::Index>(3 * (k + 1)))
                .setConstant(std::exp(-dist[k] * dist[k] / (2.0 * sigma * sigma)));
        // N, z-scored and weighted; its covariance. N0 differs only in the target's columns, which
        // hold the constant c = (0 - mu) / sd * w, so its covariance follows from N's without a
        // second product: target-target c c' n/(n-1), target-other c_j * (column sum) / (n-1).
        nn.resize(nTrain, static_cast<Eigen::Index>(cols));
        nn = ((trainRows.rowwise() - mu).array().rowwise() / sd.array()).rowwise() * w.array();
        const double inv = 1.0 / std::max<double>(1.0, static_cast<double>(nTrain - 1));
        thread_local Eigen::MatrixXd cov, cov0;
        cov.setZero(nn.cols(), nn.cols());
        cov.selfadjointView<Eigen::Lower>().rankUpdate(nn.transpose(), inv);
        cov.triangularView<Eigen::StrictlyUpper>() = cov.transpose();
        cov0 = cov;
        const Eigen::Vector3d c0 = (-mu.head<3>().array() / sd.head<3>().array() * w.head<3>().array()).matrix().transpose();
        const Eigen::RowVectorXd colSum = nn.colwise().sum();
        for (int j = 0; j < 3; ++j) {
            for (Eigen::Index k = 0; k < cov0.cols(); ++k) {
                const double v = k < 3 ? c0(j) * c0(k) * static_cast<double>(nTrain) * inv : c0(j) * colSum(k) * inv;
                cov0(j, k) = v;
                cov0(k, j) = v;
            }
        }
        thread_local Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> esN, esN0;
        const int kN = componentsNeeded(esN, cov, minCum);
        const int kN0 = componentsNeeded(esN0, cov0, minCum);
        const Eigen::Index k = std::max(kN, kN0);
        thread_local Eigen::MatrixXd vNk, vN0k;
        leadingAxes(esN, k, vNk);
        leadingAxes(esN0, k, vN0k);
        const Eigen::MatrixXd t = vN0k.transpose() * vNk;
        Eigen::MatrixXd x0 = ((x.bottomRows(nGap + nEdge).rowwise() - mu).array().rowwise() / sd.array()).rowwise() * w.array();
        // Only the target's three columns of X0 V_N0 T V_N' are needed.
        const Eigen::MatrixXd rec = (x0 * vN0k) * (t * vNk.topRows<3>().transpose());

        const auto len = static_cast<std::size_t>(nGap);
        auto position = [&](Eigen::Index r, int d) { return rec(r, d) / w(d) * sd(d) + mu(d) + mean(nTrain + r, d); };
        std::vector<double> out[3];
        for (int d = 0; d < 3; ++d) {
            out[d].resize(len);
            for (Eigen::Index r = 0; r < nGap; ++r)
                out[d][static_cast<std::size_t>(r)] = position(r, d);
        }
        if (nEdge > 0) {
            // offset(t) = (1 - s) o0 + s o1, s = (t - t0) / (t1 - t0); o = measured - reconstructed.
            Eigen::Index r = nGap;
            double o0[3] = { 0, 0, 0 }, o1[3] = { 0, 0, 0 };
            if (edgeBefore >= 0) {
                const Vec3 p = at(target, edgeBefore);
                for (int d = 0; d < 3; ++d)
                    o0[d] = p[static_cast<std::size_t>(d)] - position(r, d);
                ++r;
            }
            if (edgeAfter >= 0) {
                const Vec3 p = at(target, edgeAfter);
                for (int d = 0; d < 3; ++d)
                    o1[d] = p[static_cast<std::size_t>(d)] - position(r, d);
            }
            if (edgeBefore < 0)
                std::copy(o1, o1 + 3, o0);
            if (edgeAfter < 0)
                std::copy(o0, o0 + 3, o1);
            for (std::size_t i = 0; i < len; ++i) {
                const std::int64_t f = req.gap.begin + static_cast<std::int64_t>(i);
                const double s = (edgeBefore >= 0 && edgeAfter >= 0)
                    ? static_cast<double>(f - edgeBefore) / static_cast<double>(edgeAfter - edgeBefore)
                    : 0.0;
                for (int d = 0; d < 3; ++d)
                    out[d][i] += (1.0 - s) * o0[d] + s * o1[d];
            }
        }
        if (!allFinite(out[0]) || !allFinite(out[1]) || !allFinite(out[2]))
            return makeError(ErrorCode::Refused, "the reconstruction is not finite");
        std::vector<std::int64_t> context;
        if (edgeCorrection) {
            if (edgeBefore >= 0)
                context.push_back(edgeBefore);
            if (edgeAfter >= 0)
                context.push_back(edgeAfter);
        } else {
            if (req.gap.begin > 0 && target.isValid(req.gap.begin - 1))
                context.push_back(req.gap.begin - 1);
            if (req.gap.end < frames && target.isValid(req.gap.end))
                context.push_back(req.gap.end);
        }
        FillOutcome o = makeOutcome(req, std::move(out[0]), std::move(out[1]), std::move(out[2]), context, id());
        o.donors = donors;
        o.note = std::to_string(donors.size()) + " markers, " + std::to_string(k) + " components, "
            + std::to_string(train.size()) + " training frames" + (nEdge > 0 ? ", edge-corrected" : "");
        return o;
    }
};

} // namespace

std::unique_ptr<FillMethod> makePcaFill()
{
    return std::make_unique<PcaFill>();
}

} // namespace trajfill
