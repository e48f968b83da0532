// SPDX-License-Identifier: GPL-3.0-or-later
// The zero-lag Butterworth of the smoothing edit against the filter's own equations (docs/edit.md): pass band,
// the -3 dB point at the cutoff (Winter's correction for the double pass), the stop band, zero phase, constants
// and lines. Amplitudes and phases are measured by a least-squares fit of a sine and a cosine at the known
// frequency over whole periods away from the ends.
#include <trajfill/edit/edits.h>

#include <cmath>
#include <gtest/gtest.h>
#include <numbers>
#include <vector>

using namespace trajfill;
using namespace trajfill::edit;

namespace {

constexpr double kPi = std::numbers::pi;

std::vector<double> sine(std::size_t n, double f, double rate, double amplitude = 1.0, double phase = 0.0)
{
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i)
        v[i] = amplitude * std::sin(2.0 * kPi * f * static_cast<double>(i) / rate + phase);
    return v;
}

struct Fit
{
    double amplitude = 0.0;
    double phase = 0.0; ///< of a*sin(wt + phase)
};

/// Least-squares a*sin + b*cos at frequency f over samples [from, to).
Fit fitSine(const std::vector<double>& v, double f, double rate, std::size_t from, std::size_t to)
{
    double ss = 0, cc = 0, sc = 0, vs = 0, vc = 0;
    for (std::size_t i = from; i < to; ++i) {
        const double w = 2.0 * kPi * f * static_cast<double>(i) / rate;
        const double s = std::sin(w), c = std::cos(w);
        ss += s * s;
        cc += c * c;
        sc += s * c;
        vs += v[i] * s;
        vc += v[i] * c;
    }
    const double det = ss * cc - sc * sc;
    const double a = (vs * cc - vc * sc) / det;
    const double b = (vc * ss - vs * sc) / det;
    return { std::hypot(a, b), std::atan2(b, a) };
}

/// The amplitude gain of the forward-backward result, from the Butterworth equations (not from the code under
/// test): each pass is an order-m Butterworth made digital by the bilinear transform, |H(f)|^2 = 1 / (1 +
/// (tan(pi f / fs) / Wc)^2m), with Wc the prewarped cutoff tan(pi fc / fs) divided by Winter's C = (2^(1/2) -
/// 1)^(1/2m) for n = 2 passes; the two passes multiply the amplitude by |H|, twice: the gain is |H|^2.
double referenceGain(double f, double fc, double rate, int order)
{
    const double m = order / 2.0;
    const double c = std::pow(std::pow(2.0, 1.0 / 2.0) - 1.0, 1.0 / (2.0 * m));
    const double wc = std::tan(kPi * fc / rate) / c;
    const double ratio = std::tan(kPi * f / rate) / wc;
    return 1.0 / (1.0 + std::pow(ratio, 2.0 * m));
}

/// Samples [from, to) covering whole periods of f, 200 samples in from each end.
std::pair<std::size_t, std::size_t> middle(std::size_t n, double f, double rate)
{
    const double period = rate / f;
    const std::size_t from = 200;
    const auto periods = std::floor(static_cast<double>(n - 400) / period);
    return { from, from + static_cast<std::size_t>(std::llround(periods * period)) };
}

} // namespace

TEST(Butterworth, SineFarBelowTheCutoffPassesUnchanged)
{
    for (int order : { 2, 4, 6, 8 }) {
        const double rate = 100.0, fc = 6.0, f = 0.1;
        const auto in = sine(4000, f, rate);
        const auto out = butterworthFiltFilt(in, rate, { order, fc });
        ASSERT_TRUE(out.ok()) << out.error().message;
        const auto [a, b] = middle(in.size(), f, rate);
        const Fit fit = fitSine(*out, f, rate, a, b);
        EXPECT_NEAR(fit.amplitude, 1.0, 1e-3) << "order " << order;
    }
}

// docs/edit.md: "the cutoff is corrected for the forward-backward double pass (Winter's correction): the result is
// 3 dB down (amplitude 1/sqrt(2)) at the cutoff asked for". Checked at several orders, rates and cutoffs.
TEST(Butterworth, AmplitudeAtTheCutoffIsOneOverSqrtTwo)
{
    struct Case
    {
        double rate, fc;
    };
    for (const Case c : { Case { 100.0, 6.0 }, Case { 100.0, 10.0 }, Case { 160.0, 6.0 }, Case { 1000.0, 20.0 },
             Case { 100.0, 30.0 } }) {
        for (int order : { 2, 4, 6, 8 }) {
            const auto in = sine(4000, c.fc, c.rate);
            const auto out = butterworthFiltFilt(in, c.rate, { order, c.fc });
            ASSERT_TRUE(out.ok()) << out.error().message;
            const auto [a, b] = middle(in.size(), c.fc, c.rate);
            const Fit fit = fitSine(*out, c.fc, c.rate, a, b);
            EXPECT_NEAR(fit.amplitude, 1.0 / std::sqrt(2.0), 0.02 / std::sqrt(2.0))
                << "order " << order << ", " << c.fc << " Hz at " << c.rate << " Hz";
            // Measured: the correction is exact for the bilinear-transformed filter, so it is far closer.
            EXPECT_NEAR(fit.amplitude, 1.0 / std::sqrt(2.0), 1e-6)
                << "order " << order << ", " << c.fc << " Hz at " << c.rate << " Hz";
        }
    }
}

TEST(Butterworth, StopBandFollowsTheButterworthMagnitude)
{
    for (int order : { 2, 4, 6, 8 }) {
        for (double fc : { 6.0, 10.0 }) {
            const double rate = 100.0, f = 4.0 * fc;
            const auto in = sine(4000, f, rate);
            const auto out = butterworthFiltFilt(in, rate, { order, fc });
            ASSERT_TRUE(out.ok()) << out.error().message;
            const auto [a, b] = middle(in.size(), f, rate);
            const Fit fit = fitSine(*out, f, rate, a, b);
            const double ref = referenceGain(f, fc, rate, order);
            EXPECT_NEAR(fit.amplitude, ref, 1e-3 * ref) << "order " << order << ", fc " << fc;
            EXPECT_LT(fit.amplitude, 0.2) << "order " << order << ", fc " << fc;
        }
    }
    // And at frequencies in between, the same equations.
    for (double f : { 1.0, 3.0, 5.0, 7.0, 9.0, 15.0 }) {
        const auto in = sine(4000, f, 100.0);
        const auto out = butterworthFiltFilt(in, 100.0, { 4, 6.0 });
        ASSERT_TRUE(out.ok());
        const auto [a, b] = middle(in.size(), f, 100.0);
        EXPECT_NEAR(fitSine(*out, f, 100.0, a, b).amplitude, referenceGain(f, 6.0, 100.0, 4), 1e-5) << f << " Hz";
    }
}

TEST(Butterworth, ZeroPhasePeaksDoNotMove)
{
    const double rate = 100.0, f = 2.0;
    const auto in = sine(1000, f, rate, 10.0, 0.3);
    const auto out = butterworthFiltFilt(in, rate, { 4, 6.0 });
    ASSERT_TRUE(out.ok());
    const auto [a, b] = middle(in.size(), f, rate);
    EXPECT_NEAR(fitSine(*out, f, rate, a, b).phase, fitSine(in, f, rate, a, b).phase, 1e-9);
    // Each local maximum of the input is one of the output, at the same sample.
    int peaks = 0;
    for (std::size_t i = a; i < b; ++i) {
        const bool inPeak = in[i] > in[i - 1] && in[i] >= in[i + 1];
        const bool outPeak = (*out)[i] > (*out)[i - 1] && (*out)[i] >= (*out)[i + 1];
        EXPECT_EQ(inPeak, outPeak) << "sample " << i;
        peaks += inPeak ? 1 : 0;
    }
    EXPECT_GE(peaks, 10);
    // A causal filter would have moved them: one pass lags by several samples at 2 Hz.
}

TEST(Butterworth, ConstantStaysConstantAndLineStaysLine)
{
    for (int order : { 2, 4, 6, 8 }) {
        const std::vector<double> c(500, 1234.5);
        const auto oc = butterworthFiltFilt(c, 100.0, { order, 6.0 });
        ASSERT_TRUE(oc.ok());
        for (std::size_t i = 0; i < c.size(); ++i)
            ASSERT_NEAR((*oc)[i], c[i], 1e-9 * std::fabs(c[i])) << "order " << order << " sample " << i;
        std::vector<double> line(500);
        for (std::size_t i = 0; i < line.size(); ++i)
            line[i] = 300.0 + 2.5 * static_cast<double>(i);
        const auto ol = butterworthFiltFilt(line, 100.0, { order, 6.0 });
        ASSERT_TRUE(ol.ok());
        // Every section starts in its steady state for the line through the first samples, and odd reflection
        // continues a line as itself: the line comes out as it went in, ends included.
        for (std::size_t i = 0; i < line.size(); ++i)
            ASSERT_NEAR((*ol)[i], line[i], 1e-9 * std::fabs(line[i])) << "order " << order << " sample " << i;
    }
}

TEST(Butterworth, EndsOfAnOffsetSineDoNotRing)
{
    // A sine on a large offset, as marker coordinates are: without padding the first samples would swing.
    auto in = sine(300, 1.0, 100.0, 20.0, 1.0);
    for (double& v : in)
        v += 800.0;
    const auto out = butterworthFiltFilt(in, 100.0, { 4, 6.0 });
    ASSERT_TRUE(out.ok());
    // Measured: at most 0.1 mm at the ends (0.5% of the amplitude, from the curvature the reflection turns
    // over), under 0.01 mm inside.
    for (std::size_t i = 0; i < in.size(); ++i)
        EXPECT_NEAR((*out)[i], in[i], i < 20 || i + 20 >= in.size() ? 0.15 : 0.01) << "sample " << i;
}

TEST(Butterworth, RefusesBadParametersAndHandlesShortSignals)
{
    const std::vector<double> v(50, 1.0);
    EXPECT_FALSE(butterworthFiltFilt(v, 100.0, { 3, 6.0 }).ok());
    EXPECT_FALSE(butterworthFiltFilt(v, 100.0, { 10, 6.0 }).ok());
    EXPECT_FALSE(butterworthFiltFilt(v, 100.0, { 0, 6.0 }).ok());
    EXPECT_FALSE(butterworthFiltFilt(v, 100.0, { 4, 0.0 }).ok());
    EXPECT_FALSE(butterworthFiltFilt(v, 100.0, { 4, -1.0 }).ok());
    EXPECT_FALSE(butterworthFiltFilt(v, 100.0, { 4, 50.0 }).ok());
    EXPECT_FALSE(butterworthFiltFilt(v, 100.0, { 4, std::nan("") }).ok());
    EXPECT_FALSE(butterworthFiltFilt(v, 0.0, { 4, 6.0 }).ok());
    const auto e = butterworthFiltFilt(v, 100.0, { 4, 50.0 });
    ASSERT_FALSE(e.ok());
    EXPECT_NE(e.error().message.find("half the frame rate"), std::string::npos) << e.error().message;
    for (std::size_t n : { 0u, 1u, 2u, 3u, 5u }) {
        std::vector<double> s(n);
        for (std::size_t i = 0; i < n; ++i)
            s[i] = 10.0 + static_cast<double>(i);
        const auto r = butterworthFiltFilt(s, 100.0, { 4, 6.0 });
        ASSERT_TRUE(r.ok()) << n;
        ASSERT_EQ(r->size(), n);
        for (std::size_t i = 0; i < n; ++i)
            EXPECT_NEAR((*r)[i], s[i], 1e-9) << n; // reflected again and again, a short line is still a line
    }
}

TEST(Butterworth, PaddingAndPassCutoff)
{
    EXPECT_EQ(butterworthPadding(1000, 100.0, { 4, 6.0 }), 34u); // 2 x 100 / 6, above 3 x 3
    EXPECT_EQ(butterworthPadding(10, 100.0, { 4, 6.0 }), 34u); // a shorter signal is reflected again
    EXPECT_EQ(butterworthPadding(1, 100.0, { 4, 6.0 }), 0u);
    EXPECT_EQ(butterworthPadding(1000, 100.0, { 8, 45.0 }), 15u); // 3 x (4 + 1)
    // Winter: 6 Hz at 100 Hz, 2nd-order passes: 6 / 0.802 = 7.48 Hz before prewarping; after it a little less.
    const double pass = butterworthPassCutoffHz(100.0, { 4, 6.0 });
    EXPECT_GT(pass, 7.2);
    EXPECT_LT(pass, 7.5);
}
