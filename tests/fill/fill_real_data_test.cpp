// SPDX-License-Identifier: GPL-3.0-or-later
// The founding paper's setting on a real Plug-in Gait walk (bundled sample, 100 Hz, physical
// markers complete) and, when the shared corpus is present, on further real trials.
#include <trajfill/eval/evaluation.h>
#include <trajfill/fill/batch.h>
#include <trajfill/fill/donors.h>
#include <trajfill/gaps/gaps.h>
#include <trajfill/io/formats.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <gtest/gtest.h>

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

/// Punched gaps filled by `method` with the boolean parameter `flag` off (method index 0 of the
/// report) and with its defaults (index 1).
Result<EvalReport> evaluateWithoutAndWith(const Trial& t, const std::string& method, const std::string& flag,
    std::vector<std::size_t> markers, std::vector<std::int64_t> lengths, int gaps, std::uint64_t seed)
{
    EvalConfig c;
    c.markers = std::move(markers);
    c.gapLengths = std::move(lengths);
    c.gapsPerLength = gaps;
    c.seed = seed;
    ParamValues off;
    off.set(flag, "false");
    c.methods = { { method, off, method + "-without-" + flag }, { method, {}, "" } };
    return evaluateFillMethods(t, c);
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
            worst = std::max(worst,
                std::hypot(gapped.markers[m].traj.x[f] - t->markers[m].traj.x[f],
                    gapped.markers[m].traj.y[f] - t->markers[m].traj.y[f],
                    gapped.markers[m].traj.z[f] - t->markers[m].traj.z[f]));
        EXPECT_LT(worst, 10.0) << t->markers[m].label;
    }
    EXPECT_EQ(gapped.fills.size(), 3u);
}

TEST(FillRealData, EliteGaitWithRealGapsEveryMethodKeepsTheContract)
{
    // Bundled Elite (BTS) trial: 20 markers with real gaps (up to 119 frames).
    bool skipped = false;
    auto t = loadOrSkip(std::string(TRAJFILL_SAMPLES_DIR) + "/561xxa01_anonym.C3D", skipped);
    if (skipped)
        GTEST_SKIP() << "C3D reading is not built yet";
    ASSERT_TRUE(t);
    const auto gaps = findGaps(*t);
    ASSERT_FALSE(gaps.empty());
    for (const auto& method : builtinFillMethods().methods()) {
        if (method->id() == "auto")
            continue; // covered below through the batch; slow to run per gap here
        BatchFillOptions o;
        o.method = method->id();
        auto r = planBatchFill(*t, o);
        ASSERT_TRUE(r) << method->id();
        ASSERT_EQ(r->gaps.size(), gaps.size()) << method->id();
        EXPECT_EQ(
            r->filled + r->held + r->refused + r->tooLong + r->atEdge + r->neverSeen, static_cast<int>(gaps.size()));
        for (const auto& g : r->gaps) {
            if (g.status == GapFillStatus::Refused) {
                EXPECT_FALSE(g.message.empty()) << method->id();
            }
            if (g.patchIndex < 0)
                continue;
            const TrajectoryPatch& p = r->patches[static_cast<std::size_t>(g.patchIndex)];
            EXPECT_EQ(p.range, g.range);
            for (std::size_t i = 0; i < p.x.size(); ++i)
                ASSERT_TRUE(std::isfinite(p.x[i]) && std::isfinite(p.y[i]) && std::isfinite(p.z[i])) << method->id();
        }
        // Apply and undo: bit-for-bit back.
        Trial work = *t;
        applyPatches(work, r->patches);
        std::reverse(r->patches.begin(), r->patches.end());
        applyPatches(work, r->patches);
        for (std::size_t m = 0; m < t->markers.size(); ++m) {
            ASSERT_EQ(work.markers[m].traj.valid, t->markers[m].traj.valid);
            ASSERT_EQ(work.markers[m].traj.x, t->markers[m].traj.x);
        }
    }
    // Every real gap of this trial touches its start or end (PROVENANCE: 982 missing samples):
    // left missing by default, held at the nearest value only when asked.
    std::int64_t missing = 0, edge = 0;
    for (const auto& g : gaps) {
        missing += g.length();
        edge += !g.interior();
    }
    EXPECT_EQ(missing, 982);
    BatchFillOptions o;
    o.method = "cubic-spline";
    auto r = planBatchFill(*t, o);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->atEdge, edge);
    EXPECT_TRUE(r->patches.empty() || edge < static_cast<std::int64_t>(gaps.size()));
    o.holdEnds = true;
    auto h = planBatchFill(*t, o);
    ASSERT_TRUE(h);
    EXPECT_EQ(h->held, edge);
    EXPECT_EQ(h->atEdge, 0);
    Trial held = *t;
    applyPatches(held, h->patches);
    for (const auto& g : gaps) {
        if (g.interior())
            continue;
        const auto& traj = held.markers[g.marker].traj;
        const auto src = static_cast<std::size_t>(g.atStart ? g.range.end : g.range.begin - 1);
        for (std::int64_t f = g.range.begin; f < g.range.end; ++f)
            ASSERT_EQ(traj.x[static_cast<std::size_t>(f)], t->markers[g.marker].traj.x[src]);
    }
}

TEST(FillRealData, PigWalkPcaEdgeCorrectionHelpsShortGaps)
{
    bool skipped = false;
    auto t = loadOrSkip(kPig, skipped);
    if (skipped)
        GTEST_SKIP() << "C3D reading is not built yet";
    ASSERT_TRUE(t);
    const auto markers = markersOf(*t, { "LBHD", "LWRA", "LANK" });
    auto r = evaluateWithoutAndWith(*t, "pca", "edge-correction", markers, { 5, 10 }, 50, 1);
    ASSERT_TRUE(r) << r.error().message;
    for (const auto m : markers)
        for (std::int64_t len : { 5, 10 }) {
            const EvalStats* plain = r->find(m, 0, len);
            const EvalStats* corrected = r->find(m, 1, len);
            ASSERT_TRUE(plain && corrected);
            EXPECT_EQ(plain->failures + corrected->failures, 0);
            EXPECT_LT(corrected->meanMm, plain->meanMm) << t->markers[m].label << " " << len;
            EXPECT_LT(corrected->edgeJumpMm, 0.5 * plain->edgeJumpMm) << t->markers[m].label << " " << len;
        }
}

TEST(FillRealData, EliteGaitPunchedGapsAvoidRealHoles)
{
    bool skipped = false;
    auto t = loadOrSkip(std::string(TRAJFILL_SAMPLES_DIR) + "/561xxa01_anonym.C3D", skipped);
    if (skipped)
        GTEST_SKIP() << "C3D reading is not built yet";
    ASSERT_TRUE(t);
    EvalConfig c;
    for (std::size_t m = 0; m < t->markers.size(); ++m)
        if (t->markers[m].traj.validCount() < t->markers[m].traj.frameCount())
            c.markers.push_back(m);
    ASSERT_FALSE(c.markers.empty());
    c.gapLengths = { 5, 20 };
    c.gapsPerLength = 30;
    c.methods = { { "linear", {}, "" }, { "cubic-spline", {}, "" }, { "pca", {}, "" } };
    auto r = evaluateFillMethods(*t, c);
    ASSERT_TRUE(r) << r.error().message;
    std::size_t checked = 0;
    for (const auto& g : r->gaps) {
        const auto& traj = t->markers[g.marker].traj;
        const std::int64_t ctx = g.range.size() / 2 + 5;
        for (std::int64_t f = g.range.begin - ctx; f < g.range.end + ctx; ++f)
            ASSERT_TRUE(traj.isValid(f)) << t->markers[g.marker].label << " punched at " << g.range.begin;
        ++checked;
    }
    EXPECT_GT(checked, 100u);
    // Every marker/length that had room produced rows with 30 gaps; the others are warned about.
    for (const auto& s : r->stats)
        EXPECT_TRUE(s.gaps == 30 || s.gaps == 0) << s.markerLabel;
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

TEST(FillRealData, PigWalkLocalPcaDistanceConstraintsHelpLongGaps)
{
    // Every physical marker of a real walk in 50-frame gaps: the distance constraints of local-pca
    // (on by default) must lower the error against the same fill without them (geometric mean of
    // the per-marker ratios: 0.97 here; docs/fill-methods.md measures the gain on other trials).
    bool skipped = false;
    auto t = loadOrSkip(kPig, skipped);
    if (skipped)
        GTEST_SKIP() << "C3D reading is not built yet";
    ASSERT_TRUE(t);
    const auto markers = physicalMarkers(*t);
    ASSERT_GE(markers.size(), 30u);
    auto r = evaluateWithoutAndWith(*t, "local-pca", "distance-constraint", markers, { 50 }, 6, 3);
    ASSERT_TRUE(r) << r.error().message;
    double logRatio = 0.0;
    int rows = 0;
    for (const auto m : markers) {
        const EvalStats* a = r->find(m, 0, 50);
        const EvalStats* b = r->find(m, 1, 50);
        ASSERT_TRUE(a && b);
        EXPECT_EQ(a->failures, b->failures);
        if (a->failures || !(a->meanMm > 0) || !(b->meanMm > 0))
            continue;
        logRatio += std::log(b->meanMm / a->meanMm);
        ++rows;
    }
    ASSERT_GE(rows, 30);
    EXPECT_LT(std::exp(logRatio / rows), 0.985) << rows << " markers";
}

TEST(FillRealData, PigWalkAutoTestsPcaWeightVariantsOnlyWhereEveryOtherMarkerIsSeen)
{
    // auto also tests pca and local-pca with other weights, bandwidths and numbers of axes on gaps
    // of 20+ frames (docs/fill-methods.md measures what that gains), but where another marker is
    // missing in the gap only the numbers of axes: there the narrower weights can leave the fit to
    // far donors and go astray.
    bool skipped = false;
    auto t = loadOrSkip(kPig, skipped);
    if (skipped)
        GTEST_SKIP() << "C3D reading is not built yet";
    ASSERT_TRUE(t);
    const FillMethod* autoFill = builtinFillMethods().find("auto");
    ASSERT_TRUE(autoFill);
    ParamValues without;
    without.set("variants", "false");
    const auto ms = markersOf(*t, { "LTOE", "RTOE", "LHEE", "RKNE", "LWRA", "RFIN", "LKNE", "RANK" });
    const int lank = t->findMarker("LANK");
    ASSERT_GE(lank, 0);
    auto same = [](const FillOutcome& a, const FillOutcome& b) {
        return a.patch.x == b.patch.x && a.patch.y == b.patch.y && a.patch.z == b.patch.z;
    };
    int differ = 0, named = 0;
    for (const std::size_t m : ms) {
        const FrameRange gap { 200, 250 };
        Trial gapped = *t;
        for (std::int64_t f = gap.begin; f < gap.end; ++f)
            gapped.markers[m].traj.valid[static_cast<std::size_t>(f)] = 0;
        auto with = autoFill->fill({ &gapped, m, gap, {} });
        auto plain = autoFill->fill({ &gapped, m, gap, without });
        ASSERT_TRUE(with && plain) << t->markers[m].label;
        differ += same(*with, *plain) ? 0 : 1;
        named += with->note.find("(weight-scale=") != std::string::npos
                || with->note.find("(min-cum-sv=") != std::string::npos
                || with->note.find("(bandwidth=") != std::string::npos
            ? 1
            : 0;
        EXPECT_EQ(plain->note.find("(weight-scale="), std::string::npos) << plain->note;

        // Another marker missing over part of the gap: the variants are not tested.
        if (static_cast<int>(m) != lank) {
            Trial co = gapped;
            for (std::int64_t f = gap.begin + 10; f < gap.begin + 20; ++f)
                co.markers[static_cast<std::size_t>(lank)].traj.valid[static_cast<std::size_t>(f)] = 0;
            auto coWith = autoFill->fill({ &co, m, gap, {} });
            auto coPlain = autoFill->fill({ &co, m, gap, without });
            ASSERT_TRUE(coWith && coPlain);
            // Only the min-cum-sv variants (fewer or more axes of the same fit) are in the running.
            EXPECT_EQ(coWith->note.find("(weight-scale="), std::string::npos) << coWith->note;
            EXPECT_EQ(coWith->note.find("(bandwidth="), std::string::npos) << coWith->note;
            if (!same(*coWith, *coPlain)) {
                EXPECT_NE(coWith->note.find("(min-cum-sv="), std::string::npos)
                    << t->markers[m].label << ": " << coWith->note;
            }
        }
    }
    // Without co-occurring gaps the variants are in the running: some fills use one.
    EXPECT_GE(differ, 1);
    EXPECT_GE(named, 1);
}
