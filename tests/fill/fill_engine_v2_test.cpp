// SPDX-License-Identifier: GPL-3.0-or-later
// The fill engine on long and messy trials: cost per gap independent of trial length (counted in
// frames visited, not timed), co-occurring gaps in neighbouring markers of a real walk, and auto
// filling what any method can fill.
#include "trial_builders.h"

#include <trajfill/fill/batch.h>
#include <trajfill/fill/donors.h>
#include <trajfill/fill/fill_method.h>
#include <trajfill/fill/model_averaging.h>
#include <trajfill/fill/work_count.h>
#include <trajfill/io/formats.h>

#include <cmath>
#include <gtest/gtest.h>

using namespace trajfill;

namespace {

/// Eight markers on a walking-like body: a common translation plus per-marker periodic motion.
Trial bodyTrial(std::size_t frames)
{
    std::vector<std::string> labels;
    for (int m = 0; m < 8; ++m)
        labels.push_back("M" + std::to_string(m + 1));
    return test::makeTrial(frames, labels, [](std::size_t m, std::size_t i) {
        const double t = static_cast<double>(i) / 100.0;
        const double md = static_cast<double>(m);
        return std::array<double, 3> { 1000.0 * std::sin(0.05 * t) + 80.0 * md + 30.0 * std::sin(6.0 * t + md),
            200.0 * md + 20.0 * std::cos(6.0 * t + 0.5 * md), 900.0 + 40.0 * md + 15.0 * std::sin(12.0 * t + md) };
    });
}

Trial load(const std::string& path)
{
    auto r = readTrialFile(path);
    EXPECT_TRUE(r) << path;
    return r ? std::move(r->trial) : Trial {};
}

} // namespace

TEST(FillScaling, WorkPerGapDoesNotGrowWithTrialLength)
{
    // The same 40-frame gap, at frame 15,000 of a 30,000- and of a 120,000-frame trial with the same
    // movement (so every choice a method makes from the data is the same): every method visits the
    // same number of frames.
    for (const char* id :
        { "pca", "local-pca", "rigid-body", "pattern", "kalman", "woltring", "cubic-spline", "auto" }) {
        std::uint64_t visited[2] = { 0, 0 };
        int k = 0;
        for (const std::size_t n : { std::size_t(30000), std::size_t(120000) }) {
            Trial t = bodyTrial(n);
            const std::int64_t mid = 15000;
            test::punch(t, 2, mid, mid + 40);
            const FillMethod* m = builtinFillMethods().find(id);
            ASSERT_NE(m, nullptr) << id;
            resetFillFramesVisited();
            auto r = m->fill({ &t, 2, { mid, mid + 40 }, {} });
            ASSERT_TRUE(r) << id << ": " << r.error().message;
            visited[k++] = fillFramesVisited();
        }
        EXPECT_EQ(visited[0], visited[1]) << id;
        EXPECT_LT(visited[0], 8u * 120000u) << id; // bounded: less than the long trial's samples
    }
}

TEST(FillScaling, DonorsAndWorkPerGapAreBoundedInTheMarkerCount)
{
    // The same 40-frame gap in trials of 40, 400 and 1,600 markers, all near one another (bodies
    // 15 mm apart, a dense marker set). The inter-marker methods use at most the 64 nearest donors,
    // so their decompositions stay the same size, and the frames a gap visits grow by one short
    // distance scan per marker added.
    auto denseTrial = [](std::size_t bodies) {
        const Trial one = bodyTrial(3000);
        Trial t = one;
        t.markers.clear();
        for (std::size_t b = 0; b < bodies; ++b)
            for (const Marker& m : one.markers) {
                Marker c = m;
                c.label = m.label + "_" + std::to_string(b);
                for (auto& x : c.traj.x)
                    x += 15.0 * static_cast<double>(b % 10);
                for (auto& y : c.traj.y)
                    y += 15.0 * static_cast<double>(b / 10);
                t.markers.push_back(std::move(c));
            }
        return t;
    };
    for (const char* id : { "pca", "local-pca", "kalman", "rigid-body", "auto" }) {
        std::uint64_t visited[3] = { 0, 0, 0 };
        int k = 0;
        for (const std::size_t bodies : { std::size_t(5), std::size_t(50), std::size_t(200) }) {
            Trial t = denseTrial(bodies);
            test::punch(t, 2, 1500, 1540);
            const FillMethod* m = builtinFillMethods().find(id);
            ASSERT_NE(m, nullptr) << id;
            resetFillFramesVisited();
            auto r = m->fill({ &t, 2, { 1500, 1540 }, {} });
            ASSERT_TRUE(r) << id << ": " << r.error().message;
            visited[k++] = fillFramesVisited();
            EXPECT_LE(r->donors.size(), 64u) << id << " with " << t.markers.size() << " markers";
            for (const std::size_t d : r->donors) {
                EXPECT_LT(d, t.markers.size()) << id << ": donors are indexes of the trial";
                EXPECT_NE(d, 2u) << id;
            }
        }
        // Frames visited per marker added: a short distance scan (at most 100 frames), not a copy or a
        // statistic over the whole window (thousands of frames).
        EXPECT_LT(visited[2] - visited[1], 100u * 1200u) << id << ": 1,600 against 400 markers";
        EXPECT_LT(visited[1], visited[2]) << id;
    }
}

TEST(FillCoGaps, ThreeNeighbouringMarkersBlankedTogetherOnARealWalkAreAllFilled)
{
    // LKNE, LTHI and LTIB hidden together for 40 frames (a hand over the thigh): PCA, local PCA,
    // rigid body and auto fill each of them from what is still seen; the PCA family and auto close
    // to the truth.
    const Trial truth = load(std::string(TRAJFILL_SAMPLES_DIR) + "/PiG_Motion-FlatFoot-Hole.c3d");
    Trial t = truth;
    std::vector<std::size_t> blanked;
    for (const char* l : { "LKNE", "LTHI", "LTIB" }) {
        const int m = t.findMarkerByName(l);
        ASSERT_GE(m, 0) << l;
        blanked.push_back(static_cast<std::size_t>(m));
    }
    const FrameRange gap { 150, 190 };
    for (const std::size_t m : blanked)
        for (std::int64_t f = gap.begin; f < gap.end; ++f)
            ASSERT_TRUE(t.markers[m].traj.isValid(f)) << "the real trial must hold the truth";
    for (const std::size_t m : blanked)
        test::punch(t, m, gap.begin, gap.end);
    for (const char* id : { "pca", "local-pca", "rigid-body", "auto" }) {
        const FillMethod* method = builtinFillMethods().find(id);
        for (const std::size_t m : blanked) {
            auto r = method->fill({ &t, m, gap, {} });
            ASSERT_TRUE(r) << id << " " << t.markers[m].label << ": " << r.error().message;
            double sum = 0.0;
            for (std::size_t i = 0; i < r->patch.x.size(); ++i) {
                const auto f = static_cast<std::size_t>(gap.begin) + i;
                const auto& tr = truth.markers[m].traj;
                sum += std::sqrt(std::pow(r->patch.x[i] - tr.x[f], 2) + std::pow(r->patch.y[i] - tr.y[f], 2)
                    + std::pow(r->patch.z[i] - tr.z[f], 2));
            }
            const double mean = sum / static_cast<double>(r->patch.x.size());
            if (id == std::string("rigid-body"))
                continue; // fills, but no rigid segment is left seen around the knee: only PCA-like methods are judged
            // Linear interpolation errs by ~50-100 mm over 400 ms of a knee in swing; the donors
            // still seen (hip, shank and foot markers) must do far better.
            EXPECT_LT(mean, 25.0) << id << " " << t.markers[m].label << " (" << r->note << ")";
        }
    }
}

TEST(FillCoGaps, BatchPcaRefusesNoGapOfTheGeneratedCoGapPattern)
{
    // Many markers with overlapping gaps: every interior gap of every marker is filled by pca.
    Trial t = bodyTrial(3000);
    for (std::size_t m = 0; m < 8; ++m)
        for (std::int64_t s = 100 + 37 * static_cast<std::int64_t>(m); s + 60 < 2900; s += 400)
            test::punch(t, m, s, s + 30 + 5 * static_cast<std::int64_t>(m));
    BatchFillOptions o;
    o.method = "pca";
    auto r = planBatchFill(t, o);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_GT(r->filled, 40);
    for (const auto& g : r->gaps)
        EXPECT_NE(g.status, GapFillStatus::Refused) << g.markerLabel << " " << g.message;
    // The thread count does not change the result.
    o.threads = 1;
    auto one = planBatchFill(t, o);
    ASSERT_TRUE(one);
    ASSERT_EQ(one->patches.size(), r->patches.size());
    for (std::size_t i = 0; i < r->patches.size(); ++i)
        EXPECT_EQ(one->patches[i].x, r->patches[i].x) << i;
}

TEST(AutoFill, EveryFillCarriesItsEstimateIntoTheRecord)
{
    Trial t = bodyTrial(2000);
    test::punch(t, 3, 1000, 1030);
    BatchFillOptions o;
    o.method = "auto";
    auto r = planBatchFill(t, o);
    ASSERT_TRUE(r);
    ASSERT_EQ(r->patches.size(), 1u);
    const FillRecord& rec = r->patches[0].records.at(0);
    EXPECT_GT(rec.estimateTests, 0);
    EXPECT_GE(rec.estimatedErrorMm, 0.0);
    EXPECT_NE(rec.note.find("\u00b1"), std::string::npos) << rec.note;
}

TEST(ModelAveraging, IndependentErrorsGetInverseVarianceWeights)
{
    const auto w = stackingWeights({ 4.0, 0.0, 0.0, 1.0 }, 2);
    ASSERT_EQ(w.size(), 2u);
    EXPECT_NEAR(w[0], 0.2, 1e-6);
    EXPECT_NEAR(w[1], 0.8, 1e-6);
}

TEST(ModelAveraging, ACandidateThatOnlyAddsNoiseGetsNoWeight)
{
    // e_B = e_A + n with n independent of e_A: var(e_A) = 2, var(n) = 3.
    const auto w = stackingWeights({ 2.0, 2.0, 2.0, 5.0 }, 2);
    ASSERT_EQ(w.size(), 2u);
    EXPECT_NEAR(w[0], 1.0, 1e-5);
    EXPECT_NEAR(w[1], 0.0, 1e-5);
}

TEST(ModelAveraging, WeightsNeverGoNegativeAndSumToOne)
{
    // e_B = 2 e_A: unconstrained, 2A - B would cancel every error (weights 2 and -1), which is an
    // extrapolation no fill should make; B is dropped instead.
    const auto w = stackingWeights({ 1.0, 2.0, 2.0, 4.0 }, 2);
    ASSERT_EQ(w.size(), 2u);
    EXPECT_NEAR(w[0], 1.0, 1e-9);
    EXPECT_EQ(w[1], 0.0);
    // Three candidates with correlated errors.
    const auto w3 = stackingWeights({ 3.0, 1.0, -0.5, 1.0, 2.0, 0.2, -0.5, 0.2, 4.0 }, 3);
    ASSERT_EQ(w3.size(), 3u);
    double sum = 0.0;
    for (const double v : w3) {
        EXPECT_GE(v, 0.0);
        sum += v;
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
    EXPECT_TRUE(stackingWeights({}, 0).empty());
}

TEST(AutoFill, TestGapsAvoidFramesWhereADonorSeenInTheRealGapIsMissing)
{
    // M3 is seen throughout M2's real gap but has short holes every 45 frames elsewhere. A test
    // gap over one of them would be filled without M3, unlike the real gap, by other donors and
    // other training frames; auto places its test gaps where every such donor is seen, as long
    // as there is room.
    Trial t = bodyTrial(3000);
    const FrameRange gap { 1500, 1530 };
    test::punch(t, 1, gap.begin, gap.end);
    std::vector<FrameRange> holes;
    for (std::int64_t h = 10; h + 6 < 3000; h += 45)
        if (h + 6 <= gap.begin - 10 || h >= gap.end + 10) {
            test::punch(t, 2, h, h + 6);
            holes.push_back({ h, h + 6 });
        }
    auto r = builtinFillMethods().find("auto")->fill({ &t, 1, gap, {} });
    ASSERT_TRUE(r) << r.error().message;
    ASSERT_TRUE(r->estimate);
    ASSERT_EQ(r->estimate->testGaps.size(), 10u) << r->note;
    for (const auto& tg : r->estimate->testGaps) {
        EXPECT_EQ(tg.marker, 1u) << "room for every test gap in the marker itself";
        EXPECT_EQ(tg.frames.size(), gap.size());
        for (const auto& h : holes)
            EXPECT_FALSE(tg.frames.begin < h.end && h.begin < tg.frames.end)
                << "test gap " << tg.frames.begin << "-" << tg.frames.end << " over M3's hole " << h.begin;
    }
}
