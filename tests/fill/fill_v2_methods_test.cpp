// SPDX-License-Identifier: GPL-3.0-or-later
// Known-answer tests of the methods-v2 fills: `woltring` (quintic GCV / MSE smoothing spline, Woltring
// 1986) and `kalman` (low-dimensional Kalman smoothing, Burke & Lasenby 2016).
#include "trial_builders.h"

#include <trajfill/fill/fill_method.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <gtest/gtest.h>

using namespace trajfill;

namespace {

Result<FillOutcome> fillWith(
    const std::string& id, const Trial& t, std::size_t marker, FrameRange gap, ParamValues params = {})
{
    const FillMethod* m = builtinFillMethods().find(id);
    EXPECT_NE(m, nullptr) << id;
    return m->fill({ &t, marker, gap, std::move(params) });
}

ParamValues params(std::map<std::string, std::string> v)
{
    return ParamValues(std::move(v));
}

/// Largest 3D distance between the fill and the truth over the gap.
double maxError(const FillOutcome& o, const Trial& truth, std::size_t marker)
{
    double e = 0;
    const auto& t = truth.markers[marker].traj;
    for (std::size_t i = 0; i < o.patch.x.size(); ++i) {
        const auto f = static_cast<std::size_t>(o.patch.range.begin) + i;
        e = std::max(e, std::hypot(o.patch.x[i] - t.x[f], o.patch.y[i] - t.y[f], o.patch.z[i] - t.z[f]));
    }
    return e;
}

double meanError(const FillOutcome& o, const Trial& truth, std::size_t marker)
{
    double e = 0;
    const auto& t = truth.markers[marker].traj;
    for (std::size_t i = 0; i < o.patch.x.size(); ++i) {
        const auto f = static_cast<std::size_t>(o.patch.range.begin) + i;
        e += std::hypot(o.patch.x[i] - t.x[f], o.patch.y[i] - t.y[f], o.patch.z[i] - t.z[f]);
    }
    return e / static_cast<double>(o.patch.x.size());
}

/// A deterministic uniform generator on [-1, 1) (a 64-bit LCG; identical on every platform).
struct Lcg
{
    std::uint64_t s;
    double next()
    {
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        return static_cast<double>(s >> 11) / 4503599627370496.0 - 1.0; // 2^52
    }
    /// Approximately normal (sum of 12 uniforms on [0, 1) minus 6: variance 1).
    double normal()
    {
        double sum = 0;
        for (int i = 0; i < 12; ++i)
            sum += 0.5 * (next() + 1.0);
        return sum - 6.0;
    }
};

// ---- woltring -------------------------------------------------------------------------------

/// One marker: x, y, z are sinusoids of ~1 Hz at 100 Hz with amplitudes of 100 mm, plus optional
/// Gaussian noise of SD `noise`.
Trial smoothTrial(std::size_t frames, double noise = 0.0, std::uint64_t seed = 1)
{
    Lcg rng { seed };
    return test::makeTrial(frames, { "P" }, [&](std::size_t, std::size_t i) {
        const double t = static_cast<double>(i) / 100.0;
        return std::array<double, 3> { 100.0 * std::sin(2 * M_PI * 0.9 * t) + noise * rng.normal(),
            80.0 * std::cos(2 * M_PI * 1.1 * t + 0.3) + noise * rng.normal(),
            900.0 + 30.0 * std::sin(2 * M_PI * 0.5 * t) + noise * rng.normal() };
    });
}

/// The natural quintic interpolating spline through (t_i, y_i) evaluated at x, from a different
/// formulation than the method's banded one: s(x) = sum c_i |x - t_i|^5 + d0 + d1 x + d2 x^2 with
/// sum c_i t_i^j = 0 (j < 3), the bordered dense system (|u|^5 solves d^6/dx^6 up to a constant;
/// the side conditions make s a quadratic outside the seeds).
double denseNaturalQuintic(const std::vector<double>& t, const std::vector<double>& y, double x)
{
    const auto n = static_cast<Eigen::Index>(t.size());
    // Map the abscissae to [-1, 1] to keep the system's condition moderate.
    const double c = 0.5 * (t.front() + t.back()), h = 0.5 * (t.back() - t.front());
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n + 3, n + 3);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + 3);
    for (Eigen::Index i = 0; i < n; ++i) {
        const double ti = (t[static_cast<std::size_t>(i)] - c) / h;
        for (Eigen::Index j = 0; j < n; ++j)
            a(i, j) = std::pow(std::abs(ti - (t[static_cast<std::size_t>(j)] - c) / h), 5);
        for (int k = 0; k < 3; ++k)
            a(i, n + k) = a(n + k, i) = std::pow(ti, k);
        rhs(i) = y[static_cast<std::size_t>(i)];
    }
    const Eigen::VectorXd sol = a.fullPivLu().solve(rhs);
    const double u = (x - c) / h;
    double s = sol(n) + sol(n + 1) * u + sol(n + 2) * u * u;
    for (Eigen::Index i = 0; i < n; ++i)
        s += sol(i) * std::pow(std::abs(u - (t[static_cast<std::size_t>(i)] - c) / h), 5);
    return s;
}

/// Sum of squared third differences of a coordinate over the gap and its border frames: zero for a
/// quadratic, large for a wiggly fill.
double roughness(const FillOutcome& o, const Trial& t, std::size_t marker)
{
    const auto& tr = t.markers[marker].traj;
    double sum = 0;
    const std::vector<double>* patch[3] = { &o.patch.x, &o.patch.y, &o.patch.z };
    const std::vector<double>* orig[3] = { &tr.x, &tr.y, &tr.z };
    for (int d = 0; d < 3; ++d) {
        std::vector<double> v;
        for (std::int64_t f = o.patch.range.begin - 3; f < o.patch.range.end + 3; ++f)
            v.push_back(o.patch.range.contains(f) ? (*patch[d])[static_cast<std::size_t>(f - o.patch.range.begin)]
                                                  : (*orig[d])[static_cast<std::size_t>(f)]);
        for (std::size_t i = 3; i < v.size(); ++i) {
            const double d3 = v[i] - 3 * v[i - 1] + 3 * v[i - 2] - v[i - 3];
            sum += d3 * d3;
        }
    }
    return sum;
}

} // namespace

TEST(WoltringFill, QuadraticsAreExactInEveryMode)
{
    // The natural quintic smoothing spline reproduces polynomials of degree < m = 3 for every
    // smoothing parameter (they are in the penalty's null space), so every mode is exact here.
    const Trial truth = test::makeTrial(200, { "Q" }, [](std::size_t, std::size_t i) {
        const double u = (static_cast<double>(i) - 100.0) / 20.0;
        return std::array<double, 3> { 3.0 + 2.0 * u - 1.5 * u * u, -7.0 + 0.5 * u * u, 100.0 - 4.0 * u };
    });
    for (const char* mode : { "gcv", "mse", "interpolate" }) {
        Trial t = truth;
        test::punch(t, 0, 80, 120); // 40 frames: 25 seeds each side, so gcv runs (n - 6 >= 20)
        auto r = fillWith("woltring", t, 0, { 80, 120 }, params({ { "mode", mode }, { "mse", "4" } }));
        ASSERT_TRUE(r) << mode << ": " << r.error().message;
        EXPECT_LT(maxError(*r, truth, 0), 1e-6) << mode << " " << r->note;
        EXPECT_EQ(r->contextFrames.size(), 50u);
    }
}

TEST(WoltringFill, InterpolationIsTheNaturalQuinticSpline)
{
    // Cross-check against the dense representer form of the same spline, on a non-polynomial curve
    // with an unevenly spaced seed window (an earlier gap inside it).
    const Trial truth = smoothTrial(300);
    Trial t = truth;
    test::punch(t, 0, 128, 131); // skipped by the seed window
    test::punch(t, 0, 140, 160);
    auto r = fillWith("woltring", t, 0, { 140, 160 }, params({ { "mode", "interpolate" } }));
    ASSERT_TRUE(r) << r.error().message;
    ASSERT_EQ(r->contextFrames.size(), 30u); // floor(20/2) + 5 = 15 each side
    EXPECT_EQ(r->contextFrames.front(), 122); // 15 valid frames back from 139, skipping 128-130
    std::vector<double> ts;
    for (const auto f : r->contextFrames)
        ts.push_back(static_cast<double>(f));
    const std::vector<double>* coord[3] = { &t.markers[0].traj.x, &t.markers[0].traj.y, &t.markers[0].traj.z };
    const std::vector<double>* out[3] = { &r->patch.x, &r->patch.y, &r->patch.z };
    for (int d = 0; d < 3; ++d) {
        std::vector<double> ys;
        for (const auto f : r->contextFrames)
            ys.push_back((*coord[d])[static_cast<std::size_t>(f)]);
        for (std::int64_t f = 140; f < 160; ++f)
            EXPECT_NEAR(
                (*out[d])[static_cast<std::size_t>(f - 140)], denseNaturalQuintic(ts, ys, static_cast<double>(f)), 1e-6)
                << "axis " << d << " frame " << f;
    }
    // And it is close to the smooth truth (a 20-frame gap in ~1 Hz motion).
    EXPECT_LT(maxError(*r, truth, 0), 0.05);
}

TEST(WoltringFill, QuinticPolynomialsAreNearlyButNotExactlyReproduced)
{
    // A natural spline is a quadratic beyond its end seeds, so it cannot be exact on a quintic (nor on
    // a cubic): the end conditions' error decays geometrically into the window, and what reaches the
    // gap is small but not round-off. This pins the behaviour (cf. methods-v2 section 4, test 6).
    const Trial truth = test::makeTrial(200, { "P" }, [](std::size_t, std::size_t i) {
        const double u = (static_cast<double>(i) - 100.0) / 20.0;
        const double q = u * u * u * u * u - 2 * u * u * u + u;
        return std::array<double, 3> { q, 0.5 * q + u * u, -q };
    });
    Trial t = truth;
    test::punch(t, 0, 90, 110);
    auto r = fillWith("woltring", t, 0, { 90, 110 }, params({ { "mode", "interpolate" } }));
    ASSERT_TRUE(r) << r.error().message;
    const double err = maxError(*r, truth, 0);
    // The data span about +-8 over the 50-frame window.
    EXPECT_GT(err, 1e-9);
    EXPECT_LT(err, 1e-3);
}

TEST(WoltringFill, GcvOnNoiseFreeSmoothDataIsAccurate)
{
    const Trial truth = smoothTrial(300);
    Trial t = truth;
    test::punch(t, 0, 130, 170); // 40 frames (0.4 s), 25 seeds each side
    auto r = fillWith("woltring", t, 0, { 130, 170 });
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_NE(r->note.find("gcv"), std::string::npos) << r->note;
    // Noise-free data: GCV chooses (almost) no smoothing, so the error is the spline's interpolation
    // error over 0.4 s of ~1 Hz motion (interpolate mode: the same order).
    auto ri = fillWith("woltring", t, 0, { 130, 170 }, params({ { "mode", "interpolate" } }));
    ASSERT_TRUE(ri);
    EXPECT_LT(maxError(*r, truth, 0), 0.5) << r->note;
    EXPECT_LT(maxError(*r, truth, 0), 2.0 * maxError(*ri, truth, 0) + 1e-3) << r->note;
}

TEST(WoltringFill, GcvOnNoisyDataSmoothsAndBeatsInterpolation)
{
    const Trial truth = smoothTrial(300);
    const Trial noisy = smoothTrial(300, 0.5, 7); // 0.5 mm measurement noise
    Trial t = noisy;
    test::punch(t, 0, 130, 170);
    auto rg = fillWith("woltring", t, 0, { 130, 170 });
    auto ri = fillWith("woltring", t, 0, { 130, 170 }, params({ { "mode", "interpolate" } }));
    ASSERT_TRUE(rg && ri);
    // Interpolating the noisy seeds next to the gap swings the quintic far off (about 60 mm mean here);
    // GCV smooths the seeds (about 8 of 50 degrees of freedom) and stays within a few mm.
    EXPECT_NE(rg->note.find("gcv"), std::string::npos) << rg->note;
    EXPECT_LT(meanError(*rg, truth, 0), 5.0) << rg->note;
    EXPECT_LT(meanError(*rg, truth, 0), 0.1 * meanError(*ri, truth, 0)) << rg->note;
}

TEST(WoltringFill, LargerMseGivesASmootherFill)
{
    const Trial noisy = smoothTrial(300, 1.0, 3);
    Trial t = noisy;
    test::punch(t, 0, 140, 160);
    auto small = fillWith("woltring", t, 0, { 140, 160 }, params({ { "mode", "mse" }, { "mse", "0.01" } }));
    auto large = fillWith("woltring", t, 0, { 140, 160 }, params({ { "mode", "mse" }, { "mse", "100" } }));
    ASSERT_TRUE(small && large);
    EXPECT_LT(roughness(*large, t, 0), roughness(*small, t, 0)) << small->note << " / " << large->note;
    // The notes report the fitted degrees of freedom, fewer for the larger variance.
    EXPECT_NE(large->note.find("mse"), std::string::npos);
    // With the edge correction the fill still meets the frames next to the gap smoothly: the first
    // filled frame is within the noise of the measured frame before it.
    EXPECT_LT(std::abs(large->patch.x.front() - t.markers[0].traj.x[139]), 5.0);
}

TEST(WoltringFill, GcvOnAShortWindowInterpolatesAndSaysSo)
{
    Trial t = smoothTrial(200);
    test::punch(t, 0, 100, 110); // 10 frames: 10 seeds each side, n - 6 = 14 < 20
    auto g = fillWith("woltring", t, 0, { 100, 110 });
    auto i = fillWith("woltring", t, 0, { 100, 110 }, params({ { "mode", "interpolate" } }));
    ASSERT_TRUE(g && i);
    EXPECT_NE(g->note.find("gcv needs 26 seed frames"), std::string::npos) << g->note;
    EXPECT_EQ(std::memcmp(g->patch.x.data(), i->patch.x.data(), 10 * sizeof(double)), 0);
}

TEST(WoltringFill, RefusesWithFewerThanFiveSeedFramesASide)
{
    Trial t = smoothTrial(200);
    test::punch(t, 0, 0, 96); // frames 97-100 (file numbering: first frame 1) are the only ones before
    test::punch(t, 0, 100, 120);
    auto r = fillWith("woltring", t, 0, { 100, 120 });
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::NotEnoughContext);
    EXPECT_EQ(r.error().message, "needs 5 valid frames before frames 101-120; there are 4 in frames 56-100");
    // Five are enough.
    Trial t5 = smoothTrial(200);
    test::punch(t5, 0, 0, 95);
    test::punch(t5, 0, 100, 120);
    EXPECT_TRUE(fillWith("woltring", t5, 0, { 100, 120 }));
}

TEST(WoltringFill, MseIsInMillimetresWhateverTheUnits)
{
    // The same motion in metres with mse given in mm^2 gives the same fill, scaled.
    const Trial mm = smoothTrial(300, 1.0, 5);
    Trial m = mm;
    m.units = "m";
    for (auto& p : m.markers[0].traj.x)
        p *= 1e-3;
    for (auto& p : m.markers[0].traj.y)
        p *= 1e-3;
    for (auto& p : m.markers[0].traj.z)
        p *= 1e-3;
    Trial a = mm, b = m;
    test::punch(a, 0, 140, 160);
    test::punch(b, 0, 140, 160);
    const ParamValues p = params({ { "mode", "mse" }, { "mse", "2" } });
    auto ra = fillWith("woltring", a, 0, { 140, 160 }, p);
    auto rb = fillWith("woltring", b, 0, { 140, 160 }, p);
    ASSERT_TRUE(ra && rb);
    for (std::size_t i = 0; i < 20; ++i)
        EXPECT_NEAR(rb->patch.x[i] * 1e3, ra->patch.x[i], 1e-6);
}

// ---- kalman ---------------------------------------------------------------------------------

namespace {

/// methods-v2 section 1, test 1: K = 12 markers, N = 600 frames at 100 Hz, X = S(t) A + offsets with S
/// three sinusoids (1.0, 1.3, 0.7 Hz, amplitude 100 mm) and A (3 x 36) random: exactly rank 3.
Trial lowRankTrial(std::size_t frames = 600)
{
    Lcg rng { 42 };
    double a[3][36], off[36];
    for (auto& r : a)
        for (auto& v : r)
            v = rng.next();
    for (auto& v : off)
        v = 500.0 * rng.next();
    std::vector<std::string> labels;
    for (int k = 0; k < 12; ++k)
        labels.push_back("M" + std::to_string(k + 1));
    return test::makeTrial(frames, labels, [&](std::size_t m, std::size_t i) {
        const double t = static_cast<double>(i) / 100.0;
        const double s[3] = { 100.0 * std::sin(2 * M_PI * 1.0 * t), 100.0 * std::sin(2 * M_PI * 1.3 * t + 0.4),
            100.0 * std::sin(2 * M_PI * 0.7 * t + 1.1) };
        std::array<double, 3> p {};
        for (int d = 0; d < 3; ++d) {
            const std::size_t c = 3 * m + static_cast<std::size_t>(d);
            p[static_cast<std::size_t>(d)] = off[c] + s[0] * a[0][c] + s[1] * a[1][c] + s[2] * a[2][c];
        }
        return p;
    });
}

/// The frame vector (all 36 coordinates) of a trial.
Eigen::VectorXd frameVector(const Trial& t, std::size_t f)
{
    Eigen::VectorXd v(static_cast<Eigen::Index>(3 * t.markers.size()));
    for (std::size_t m = 0; m < t.markers.size(); ++m) {
        v(static_cast<Eigen::Index>(3 * m)) = t.markers[m].traj.x[f];
        v(static_cast<Eigen::Index>(3 * m + 1)) = t.markers[m].traj.y[f];
        v(static_cast<Eigen::Index>(3 * m + 2)) = t.markers[m].traj.z[f];
    }
    return v;
}

/// Error bound of the smoother on exactly low-rank, noise-free data with the missing markers `gapped`.
/// Per frame the filter's state error is e_t = (L + C'C/r)^-1 L (e_{t-1} - ds_t), with L = (P-)^-1 the
/// prior's information, C'C = I - V_m'V_m (V: the data's principal axes, V_m the missing rows) and ds_t
/// the true state step (|ds_t| = |dx_t|, V orthonormal). P- >= Q >= min_j q_j I (Q = V' diag(q) V), so
/// |L| <= 1/q_min and the contraction is rho <= r / (q_min lambda_min(C'C)); hence |e_t| <= rho/(1-rho)
/// max|dx|. The smoother blends two such estimates and the edge ramp adds at most the border errors,
/// so the fill error is below 2 rho/(1-rho) max|dx|.
double lowRankBound(const Trial& truth, const std::vector<std::size_t>& gapped, double r)
{
    const std::size_t n = truth.markers[0].traj.frameCount();
    const auto p = static_cast<Eigen::Index>(3 * truth.markers.size());
    Eigen::MatrixXd x(p, static_cast<Eigen::Index>(n));
    for (std::size_t f = 0; f < n; ++f)
        x.col(static_cast<Eigen::Index>(f)) = frameVector(truth, f);
    const Eigen::VectorXd mu = x.rowwise().mean();
    Eigen::MatrixXd xc = x.colwise() - mu;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(xc * xc.transpose());
    const Eigen::MatrixXd v = es.eigenvectors().rightCols(3);
    Eigen::MatrixXd ctc = Eigen::MatrixXd::Identity(3, 3);
    for (const std::size_t m : gapped)
        for (int d = 0; d < 3; ++d)
            ctc -=
                v.row(static_cast<Eigen::Index>(3 * m) + d).transpose() * v.row(static_cast<Eigen::Index>(3 * m) + d);
    const double lmin = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(ctc).eigenvalues()(0);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(p);
    double stepMax = 0;
    for (std::size_t f = 1; f < n; ++f) {
        const Eigen::VectorXd dx = x.col(static_cast<Eigen::Index>(f)) - x.col(static_cast<Eigen::Index>(f - 1));
        q += dx.array().square().matrix();
        stepMax = std::max(stepMax, dx.norm());
    }
    q /= static_cast<double>(n - 1);
    const double rho = r / (q.minCoeff() * lmin);
    EXPECT_LT(rho, 0.5);
    return 2.0 * rho / (1.0 - rho) * stepMax;
}

} // namespace

TEST(KalmanFill, RecoversLowRankDataWithTwoMarkersMissingAtOnce)
{
    const Trial truth = lowRankTrial();
    Trial t = truth;
    test::punch(t, 0, 200, 300); // marker 1, frames 200-299
    test::punch(t, 3, 250, 400); // marker 4, frames 250-399, overlapping
    const double bound = lowRankBound(truth, { 0, 3 }, 1e-3);
    EXPECT_LT(bound, 1.0); // the derived tolerance is itself well under a millimetre
    auto r1 = fillWith("kalman", t, 0, { 200, 300 });
    ASSERT_TRUE(r1) << r1.error().message;
    EXPECT_NE(r1->note.find("12 markers, 3 components"), std::string::npos) << r1->note;
    EXPECT_EQ(r1->donors.size(), 11u);
    EXPECT_LT(maxError(*r1, truth, 0), bound) << r1->note;
    auto r4 = fillWith("kalman", t, 3, { 250, 400 });
    ASSERT_TRUE(r4) << r4.error().message;
    EXPECT_LT(maxError(*r4, truth, 3), bound) << r4->note;
    // For comparison: far below what a single-marker method can do over a second.
    auto lin = fillWith("linear", t, 0, { 200, 300 });
    ASSERT_TRUE(lin);
    EXPECT_GT(maxError(*lin, truth, 0), 1000 * maxError(*r1, truth, 0));
}

TEST(KalmanFill, FillsAGapAtTheTrialStart)
{
    const Trial truth = lowRankTrial();
    Trial t = truth;
    test::punch(t, 0, 0, 80);
    auto r = fillWith("kalman", t, 0, { 0, 80 });
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_LT(maxError(*r, truth, 0), lowRankBound(truth, { 0 }, 1e-3)) << r->note;
    EXPECT_EQ(r->contextFrames, (std::vector<std::int64_t> { 80 }));
}

TEST(KalmanFill, FramesWithNoMarkerSeenAreBridgedLinearly)
{
    // methods-v2 section 1, test 3: all markers missing at frames 300-304. With nothing observed the
    // random-walk smoother interpolates the state linearly between the bounding frames (up to the
    // filtered covariance there, P_299 / Q ~ rho); with the edge ramp the fill is then the straight
    // line between the measured frames 299 and 305.
    const Trial truth = lowRankTrial();
    Trial t = truth;
    for (std::size_t m = 0; m < 12; ++m)
        test::punch(t, m, 300, 305);
    auto r = fillWith("kalman", t, 2, { 300, 305 });
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_NE(r->note.find("5 frames with no marker seen"), std::string::npos) << r->note;
    const auto& tr = t.markers[2].traj;
    const double span = std::hypot(tr.x[305] - tr.x[299], tr.y[305] - tr.y[299], tr.z[305] - tr.z[299]);
    const double tol = lowRankBound(truth, {}, 1e-3) + 1e-6 * span;
    for (std::size_t i = 0; i < 5; ++i) {
        const double s = static_cast<double>(i + 1) / 6.0;
        EXPECT_NEAR(r->patch.x[i], tr.x[299] + s * (tr.x[305] - tr.x[299]), tol);
        EXPECT_NEAR(r->patch.y[i], tr.y[299] + s * (tr.y[305] - tr.y[299]), tol);
        EXPECT_NEAR(r->patch.z[i], tr.z[299] + s * (tr.z[305] - tr.z[299]), tol);
    }
}

TEST(KalmanFill, FramesOutsideTheWindowDoNotMatter)
{
    // The smoother runs on `window` frames each side of the gap only, so the cost does not grow with
    // the trial: the same 600 frames embedded in a 6000-frame trial (other motion and gaps far away)
    // give the bit-identical fill.
    const Trial shortTrial = lowRankTrial(600);
    const Trial longTruth = lowRankTrial(6000);
    Trial a = shortTrial, b = longTruth;
    for (std::size_t m = 0; m < 12; ++m)
        for (std::size_t f = 1000; f < 6000; ++f)
            b.markers[m].traj.set(
                static_cast<std::int64_t>(f), 3.0 * static_cast<double>(f), -1.0 * static_cast<double>(m), 7.0);
    test::punch(b, 5, 3000, 3500);
    test::punch(a, 0, 250, 290);
    test::punch(b, 0, 250, 290);
    const ParamValues p = params({ { "window", "200" } });
    auto ra = fillWith("kalman", a, 0, { 250, 290 }, p);
    auto rb = fillWith("kalman", b, 0, { 250, 290 }, p);
    ASSERT_TRUE(ra && rb);
    EXPECT_EQ(std::memcmp(ra->patch.x.data(), rb->patch.x.data(), 40 * sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(ra->patch.z.data(), rb->patch.z.data(), 40 * sizeof(double)), 0);
    EXPECT_NE(rb->note.find("in frames 51-490"), std::string::npos) << rb->note;
}

TEST(KalmanFill, IsUnitAware)
{
    // The observation noise is given in mm^2: the same trial in metres gives the same fill, scaled.
    const Trial mm = lowRankTrial();
    Trial m = mm;
    m.units = "m";
    for (auto& mk : m.markers)
        for (std::size_t f = 0; f < 600; ++f)
            mk.traj.set(static_cast<std::int64_t>(f), mk.traj.x[f] * 1e-3, mk.traj.y[f] * 1e-3, mk.traj.z[f] * 1e-3);
    test::punch(m, 0, 200, 300);
    Trial a = mm;
    test::punch(a, 0, 200, 300);
    auto ra = fillWith("kalman", a, 0, { 200, 300 });
    auto rb = fillWith("kalman", m, 0, { 200, 300 });
    ASSERT_TRUE(ra && rb);
    for (std::size_t i = 0; i < 100; ++i)
        EXPECT_NEAR(rb->patch.y[i] * 1e3, ra->patch.y[i], 1e-6);
}

TEST(KalmanFill, RefusesWithoutDonorsOrTrainingFrames)
{
    Trial one = test::makeHelix(200, 1);
    test::punch(one, 0, 50, 60);
    auto r = fillWith("kalman", one, 0, { 50, 60 });
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::NotEnoughDonors);
    EXPECT_EQ(r.error().message, "needs at least one other marker seen in frames 1-200; there is none");

    // A donor, but it and the target are never seen together.
    Trial two = test::makeHelix(200, 2);
    test::punch(two, 0, 100, 200);
    test::punch(two, 1, 0, 100);
    auto r2 = fillWith("kalman", two, 0, { 100, 200 });
    ASSERT_FALSE(r2);
    EXPECT_EQ(r2.error().code, ErrorCode::NotEnoughContext);
    EXPECT_EQ(r2.error().message,
        "needs 30 frames in frames 1-200 where the marker and its donors are all seen; there are 0");
}
