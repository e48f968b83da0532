// SPDX-License-Identifier: GPL-3.0-or-later
// The founding paper's setting on a real Plug-in Gait walk (bundled sample, 100 Hz, physical
// markers complete) and, when the shared corpus is present, on further real trials.
#include <trajfill/eval/evaluation.h>
#include <trajfill/fill/batch.h>
#include <trajfill/fill/donors.h>
#include <trajfill/io/formats.h>

#include <gtest/gtest.h>

#include <filesystem>

using namespace trajfill;

namespace {

/// Reads a trial; skips the test only while the reader for it is not built yet.
std::optional<Trial> loadOrSkip(const std::string& path, bool& skipped)
{
    skipped = false;
    auto r = readTrialFile(path);
    if (!r) {
        if (r.error().code == ErrorCode::Unsupported && r.error().message.find("not available") != std::string::npos) {
            skipped = true;
            return std::nullopt;
        }
        ADD_FAILURE() << r.error().describe();
        return std::nullopt;
    }
    return std::move(r).value().trial;
}

std::vector<std::size_t> markersOf(const Trial& t, std::initializer_list<const char*> labels)
{
    std::vector<std::size_t> out;
    for (const char* l : labels) {
        const int m = t.findMarker(l);
        EXPECT_GE(m, 0) << l;
        if (m >= 0)
            out.push_back(static_cast<std::size_t>(m));
    }
    return out;
}

const std::string kPig = std::string(TRAJFILL_SAMPLES_DIR) + "/PiG_Motion-FlatFoot-Hole.c3d";

} // namespace

TEST(FillRealData, PigWalkLinearIsFarWorseThanLagrange5AndSplineOnLank)
{
    bool skipped = false;
    auto t = loadOrSkip(kPig, skipped);
    if (skipped)
        GTEST_SKIP() << "C3D reading is not built yet";
    ASSERT_TRUE(t);
    ASSERT_DOUBLE_EQ(t->frameRate, 100.0);
    EvalConfig c;
    c.markers = markersOf(*t, { "LBHD", "LWRA", "LANK" });
    c.gapLengths = { 10 };
    c.gapsPerLength = 50;
    c.seed = 1;
    c.methods = { { "linear", {}, "" }, { "lagrange5", {}, "" }, { "cubic-spline", {}, "" } };
    auto r = evaluateFillMethods(*t, c);
    ASSERT_TRUE(r) << r.error().message;
    const std::size_t lank = c.markers[2];
    const EvalStats* lin = r->find(lank, 0, 10);
    const EvalStats* l5 = r->find(lank, 1, 10);
    const EvalStats* cs = r->find(lank, 2, 10);
    ASSERT_TRUE(lin && l5 && cs);
    EXPECT_EQ(lin->gaps, 50);
    EXPECT_EQ(lin->failures + l5->failures + cs->failures, 0);
    EXPECT_GT(lin->meanMm, 3.0 * l5->meanMm) << lin->meanMm << " vs " << l5->meanMm;
    EXPECT_GT(lin->meanMm, 3.0 * cs->meanMm) << lin->meanMm << " vs " << cs->meanMm;
    // Plausible magnitudes for a walking ankle at 100 Hz: linear errs by millimetres, not metres.
    EXPECT_GT(lin->meanMm, 1.0);
    EXPECT_LT(lin->meanMm, 50.0);
}

TEST(FillRealData, PigWalkInterMarkerMethodsUsePhysicalDonorsOnly)
{
    bool skipped = false;
    auto t = loadOrSkip(kPig, skipped);
    if (skipped)
        GTEST_SKIP() << "C3D reading is not built yet";
    ASSERT_TRUE(t);
    const auto physical = physicalMarkers(*t);
    EXPECT_EQ(physical.size(), 35u) << "35 physical markers in this Plug-in Gait trial";
    const int lank = t->findMarker("LANK");
    ASSERT_GE(lank, 0);
    Trial gapped = *t;
    for (std::int64_t f = 150; f < 170; ++f)
        gapped.markers[static_cast<std::size_t>(lank)].traj.clear(f);
    for (const char* id : { "pattern", "rigid-body", "pca" }) {
        auto r = builtinFillMethods().find(id)->fill({ &gapped, static_cast<std::size_t>(lank), { 150, 170 }, {} });
        ASSERT_TRUE(r) << id << ": " << r.error().message;
        for (const auto d : r->donors)
            EXPECT_FALSE(isModelOutput(*t, d)) << id << " used " << t->markers[d].label;
    }
}

TEST(FillRealData, PigWalkAutoBatchFillsEveryInteriorGap)
{
    bool skipped = false;
    auto t = loadOrSkip(kPig, skipped);
    if (skipped)
        GTEST_SKIP() << "C3D reading is not built yet";
    ASSERT_TRUE(t);
    Trial gapped = *t;
    const auto ms = markersOf(gapped, { "LBHD", "LWRA", "LANK" });
    for (const auto m : ms)
        for (std::int64_t f = 100; f < 112; ++f)
            gapped.markers[m].traj.clear(f);
    BatchFillOptions o;
    o.method = "auto";
    o.markers = ms;
    auto r = planBatchFill(gapped, o);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(r->filled, 3);
    applyPatches(gapped, r->patches);
    for (const auto m : ms) {
        double worst = 0;
        for (std::size_t f = 100; f < 112; ++f)
            worst = std::max(worst, std::hypot(gapped.markers[m].traj.x[f] - t->markers[m].traj.x[f],
                                               gapped.markers[m].traj.y[f] - t->markers[m].traj.y[f],
                                               gapped.markers[m].traj.z[f] - t->markers[m].traj.z[f]));
        EXPECT_LT(worst, 10.0) << t->markers[m].label;
    }
    EXPECT_EQ(gapped.fills.size(), 3u);
}

TEST(FillRealData, SharedPigWalkGivesTheSameOrdering)
{
    const std::string path = std::string(TRAJFILL_SHARED_DATA_DIR) + "/btkdata/PiG/PiG_Motion-FlatFoot-One.c3d";
    if (!std::filesystem::exists(TRAJFILL_SHARED_DATA_DIR))
        GTEST_SKIP() << "shared data folder " << TRAJFILL_SHARED_DATA_DIR << " is not on this machine";
    bool skipped = false;
    auto t = loadOrSkip(path, skipped);
    if (skipped)
        GTEST_SKIP() << "C3D reading is not built yet";
    ASSERT_TRUE(t);
    EvalConfig c;
    c.markers = markersOf(*t, { "LANK", "LWRA" });
    c.gapLengths = { 10, 20 };
    c.gapsPerLength = 30;
    c.methods = { { "linear", {}, "" }, { "lagrange5", {}, "" }, { "cubic-spline", {}, "" } };
    auto r = evaluateFillMethods(*t, c);
    ASSERT_TRUE(r) << r.error().message;
    for (const auto m : c.markers)
        for (std::int64_t len : { 10, 20 }) {
            const EvalStats* lin = r->find(m, 0, len);
            const EvalStats* cs = r->find(m, 2, len);
            ASSERT_TRUE(lin && cs);
            EXPECT_GT(lin->meanMm, cs->meanMm) << t->markers[m].label << " " << len;
        }
}
