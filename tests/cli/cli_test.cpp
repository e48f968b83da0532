// SPDX-License-Identifier: GPL-3.0-or-later
// trajfill-cli in-process: exit statuses (0 ok, 1 usage, 2 unreadable input, 3 failed) and what
// fill / evaluate / paper print and write, on the bundled Plug-in Gait walk and a real TRC with gaps.
#include "cli.h"
#include "cli_run.h"

#include <trajfill/eval/evaluation.h>
#include <trajfill/fill/fill_method.h>
#include <trajfill/gaps/gaps.h>
#include <trajfill/io/formats.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <sys/stat.h>
#include <sys/wait.h>
#include <thread>
#include <trial_builders.h>
#include <unistd.h>

using namespace trajfill;
namespace fs = std::filesystem;

namespace {

using test::CliRun;
using test::runCli;

const std::string kPig = std::string(TRAJFILL_SAMPLES_DIR) + "/PiG_Motion-FlatFoot-Hole.c3d";
const std::string kGaitTrc = std::string(TRAJFILL_TEST_DATA_DIR) + "/text/Gait.trc";
const std::string kTruncatedTrc = std::string(TRAJFILL_TEST_DATA_DIR) + "/text/Truncated.trc";

class CliTest : public ::testing::Test
{
protected:
    void SetUp() override
    {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        m_dir = fs::temp_directory_path() / ("trajfill-cli-test-" + std::to_string(::getpid()) + "-" + info->name());
        fs::create_directories(m_dir);
    }
    void TearDown() override
    {
        std::error_code ec;
        fs::remove_all(m_dir, ec);
    }
    std::string path(const std::string& name) const { return (m_dir / name).string(); }

    fs::path m_dir;
};

Trial readOrFail(const std::string& path)
{
    auto r = readTrialFile(path);
    EXPECT_TRUE(r) << (r ? "" : r.error().describe());
    return r ? std::move(r).value().trial : Trial {};
}

} // namespace

TEST_F(CliTest, InfoGapsConvertExitStatuses)
{
    EXPECT_EQ(runCli({ "info", kPig }).status, 0);
    const CliRun g = runCli({ "gaps", kGaitTrc });
    EXPECT_EQ(g.status, 0) << g.err;
    EXPECT_NE(g.out.find(" gaps\n"), std::string::npos);
    // Unreadable input: 2, with the file named.
    const CliRun missing = runCli({ "info", path("nope.c3d") });
    EXPECT_EQ(missing.status, 2);
    EXPECT_NE(missing.err.find("nope.c3d"), std::string::npos) << missing.err;
    EXPECT_EQ(runCli({ "gaps", kTruncatedTrc }).status, 2);
    {
        std::ofstream(path("garbage.c3d"), std::ios::binary) << std::string(700, '\x50');
    }
    EXPECT_EQ(runCli({ "info", path("garbage.c3d") }).status, 2);
    EXPECT_EQ(runCli({ "convert", kTruncatedTrc, path("out.trc") }).status, 2);
    // Usage: 1.
    EXPECT_EQ(runCli({ "info" }).status, 1);
    EXPECT_EQ(runCli({ "info", kPig, "--bogus" }).status, 1);
    EXPECT_EQ(runCli({ "gaps", kPig, "--marker", "NOPE" }).status, 1);
    EXPECT_EQ(runCli({ "frobnicate" }).status, 1);
    // Convert works and writes a readable file.
    const CliRun c = runCli({ "convert", kPig, path("pig.trc") });
    EXPECT_EQ(c.status, 0) << c.err;
    const Trial back = readOrFail(path("pig.trc"));
    EXPECT_EQ(back.frameCount(), 320u);
}

TEST_F(CliTest, FillWritesFilledSamplesAndKeepsTheRest)
{
    // Punch two gaps into the complete PiG walk, save, fill from the command line, compare.
    Trial truth = readOrFail(kPig);
    ASSERT_EQ(truth.frameCount(), 320u);
    const int lank = truth.findMarker("LANK"), lwra = truth.findMarker("LWRA");
    ASSERT_GE(lank, 0);
    ASSERT_GE(lwra, 0);
    Trial gapped = truth;
    for (std::int64_t f = 100; f < 110; ++f)
        gapped.markers[static_cast<std::size_t>(lank)].traj.clear(f);
    for (std::int64_t f = 200; f < 260; ++f)
        gapped.markers[static_cast<std::size_t>(lwra)].traj.clear(f);
    ASSERT_TRUE(writeTrialFile(gapped, path("gapped.c3d")));
    const Trial reread = readOrFail(path("gapped.c3d"));

    const CliRun r = runCli({ "fill", path("gapped.c3d"), path("filled.c3d"), "--method", "cubic-spline", "--max-gap",
        "20", "--markers", "LANK,LWRA" });
    ASSERT_EQ(r.status, 0) << r.err;
    // LANK 100..109 is frames 243-252 in the file's numbering (first frame 143).
    EXPECT_NE(r.out.find("LANK    frames 243-252 (100 ms)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("filled by cubic-spline"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("gap of 60 frames (600 ms) is longer than the maximum 20 frames (200 ms)"), std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("2 gaps: 1 filled"), std::string::npos) << r.out;

    const Trial filled = readOrFail(path("filled.c3d"));
    ASSERT_EQ(filled.markers.size(), reread.markers.size());
    const auto& ft = filled.markers[static_cast<std::size_t>(lank)].traj;
    const auto& tt = truth.markers[static_cast<std::size_t>(lank)].traj;
    for (std::size_t f = 100; f < 110; ++f) {
        ASSERT_TRUE(ft.isValid(static_cast<std::int64_t>(f)));
        EXPECT_LT(std::hypot(ft.x[f] - tt.x[f], ft.y[f] - tt.y[f], ft.z[f] - tt.z[f]), 5.0);
    }
    // Too long: still missing. Everything else as read.
    EXPECT_FALSE(filled.markers[static_cast<std::size_t>(lwra)].traj.isValid(230));
    for (std::size_t m = 0; m < filled.markers.size(); ++m) {
        const auto& a = filled.markers[m].traj;
        const auto& b = reread.markers[m].traj;
        for (std::size_t f = 0; f < a.frameCount(); ++f) {
            if (static_cast<int>(m) == lank && f >= 100 && f < 110)
                continue;
            ASSERT_EQ(a.valid[f], b.valid[f]) << filled.markers[m].label << " " << f;
            if (a.valid[f]) {
                ASSERT_EQ(a.x[f], b.x[f]);
                ASSERT_EQ(a.z[f], b.z[f]);
            }
        }
    }
    // Provenance survives in the file.
    ASSERT_EQ(filled.fills.size(), 1u);
    EXPECT_EQ(filled.fills[0].marker, "LANK");
    EXPECT_EQ(filled.fills[0].method, "cubic-spline");
    EXPECT_EQ(filled.fills[0].range, (FrameRange { 100, 110 }));
}

TEST_F(CliTest, FillOnARealTrcWithGapsReportsEveryGap)
{
    const Trial in = readOrFail(kGaitTrc);
    const auto gaps = findGaps(in);
    ASSERT_FALSE(gaps.empty());
    const CliRun r = runCli({ "fill", kGaitTrc, path("gait-filled.trc"), "--method", "lagrange5", "--hold-ends" });
    ASSERT_EQ(r.status, 0) << r.err;
    std::size_t lines = 0;
    std::istringstream s(r.out);
    for (std::string line; std::getline(s, line);)
        lines += line.find("frame") != std::string::npos && line.find("gaps:") == std::string::npos;
    EXPECT_EQ(lines, gaps.size()) << "one line per gap";
    const Trial out = readOrFail(path("gait-filled.trc"));
    std::size_t before = 0, after = 0;
    for (std::size_t m = 0; m < in.markers.size(); ++m) {
        before += in.markers[m].traj.validCount();
        after += out.markers[m].traj.validCount();
    }
    EXPECT_GT(after, before);
}

TEST_F(CliTest, FillUsageAndInputErrors)
{
    EXPECT_EQ(runCli({ "fill", kPig, path("o.c3d"), "--method", "magic" }).status, 1);
    const CliRun p = runCli({ "fill", kPig, path("o.c3d"), "--method", "lagrange", "--param", "degree=12" });
    EXPECT_EQ(p.status, 1);
    EXPECT_NE(p.err.find("degree"), std::string::npos) << p.err;
    EXPECT_EQ(runCli({ "fill", kPig, path("o.c3d"), "--method", "linear", "--param", "stride=2" }).status, 1);
    EXPECT_EQ(runCli({ "fill", kPig, path("o.c3d"), "--method", "lagrange2", "--param", "split=sideways" }).status, 1);
    EXPECT_EQ(runCli({ "fill", kPig, path("o.c3d"), "--method", "linear", "--markers", "NOPE" }).status, 1);
    const CliRun d = runCli({ "fill", kPig, path("o.c3d"), "--method", "pattern", "--param", "donor=NOPE" });
    EXPECT_EQ(d.status, 1);
    EXPECT_NE(d.err.find("no marker named 'NOPE'"), std::string::npos) << d.err;
    EXPECT_EQ(runCli({ "fill", kPig, path("o.c3d") }).status, 1) << "--method is required";
    EXPECT_EQ(runCli({ "fill", path("none.c3d"), path("o.c3d"), "--method", "linear" }).status, 2);
    EXPECT_EQ(runCli({ "fill", kTruncatedTrc, path("o.c3d"), "--method", "linear" }).status, 2);
    // Writing into a folder that does not exist fails: 3, and nothing is left behind.
    const CliRun w = runCli({ "fill", kPig, path("no/such/dir/o.c3d"), "--method", "linear" });
    EXPECT_EQ(w.status, 3) << w.err;
    EXPECT_FALSE(fs::exists(path("no")));
}

TEST_F(CliTest, EvaluatePrintsTable1LayoutAndWritesCsv)
{
    const CliRun r =
        runCli({ "evaluate", kPig, "--markers", "LBHD,LWRA,LANK", "--gap-lengths", "5,10", "--gaps-per-length", "20",
            "--seed", "3", "--methods", "linear,lagrange2,lagrange:degree=3", "--csv", path("e.csv") });
    const CliRun rb = runCli({ "evaluate", kPig, "--markers", "LANK", "--gap-lengths", "20", "--gaps-per-length", "5",
        "--methods", "rigid-body:donors=LTIB+LHEE+LTOE" });
    EXPECT_EQ(rb.status, 0) << rb.err;
    EXPECT_NE(rb.out.find("rigid-body(donors=LTIB,LHEE,LTOE)"), std::string::npos) << rb.out;
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("Gap 5 frames (50 ms): mean 3D error, mm"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("Gap 10 frames (100 ms)"), std::string::npos);
    EXPECT_NE(r.out.find("lagrange(degree=3)"), std::string::npos);
    EXPECT_NE(r.out.find("seed 3"), std::string::npos);
    std::ifstream csv(path("e.csv"));
    std::string header;
    std::getline(csv, header);
    EXPECT_EQ(
        header, "marker,method,gap_frames,gap_ms,gaps,failures,mean_mm,rmse_mm,median_mm,p95_mm,max_mm,simultaneous");
    std::vector<std::vector<std::string>> rows;
    for (std::string line; std::getline(csv, line);) {
        std::vector<std::string> cells;
        std::istringstream ls(line);
        for (std::string c; std::getline(ls, c, ',');)
            cells.push_back(c);
        rows.push_back(cells);
    }
    ASSERT_EQ(rows.size(), 3u * 3u * 2u);
    // The CSV holds what the core evaluation computes for the same configuration.
    const Trial t = readOrFail(kPig);
    EvalConfig cfg;
    cfg.markers = { static_cast<std::size_t>(t.findMarker("LBHD")), static_cast<std::size_t>(t.findMarker("LWRA")),
        static_cast<std::size_t>(t.findMarker("LANK")) };
    cfg.gapLengths = { 5, 10 };
    cfg.gapsPerLength = 20;
    cfg.seed = 3;
    cfg.methods = { { "linear", {}, "" } };
    auto rep = evaluateFillMethods(t, cfg);
    ASSERT_TRUE(rep);
    const EvalStats* lank10 = rep->find(cfg.markers[2], 0, 10);
    ASSERT_NE(lank10, nullptr);
    bool found = false;
    for (const auto& row : rows) {
        ASSERT_EQ(row.size(), 12u);
        EXPECT_EQ(row[4], "20");
        EXPECT_EQ(row[11], "1");
        if (row[0] == "LANK" && row[1] == "linear" && row[2] == "10") {
            found = true;
            EXPECT_EQ(row[3], "100");
            EXPECT_NEAR(std::stod(row[6]), lank10->meanMm, 1e-5 * lank10->meanMm);
            EXPECT_LE(std::stod(row[6]), std::stod(row[7])); // mean <= rmse
            EXPECT_LE(std::stod(row[8]), std::stod(row[9])); // median <= p95
            EXPECT_LE(std::stod(row[9]), std::stod(row[10])); // p95 <= max
        }
    }
    EXPECT_TRUE(found);
}

TEST_F(CliTest, EvaluateSimultaneousBlanksTheNearestMarkersAndSaysSo)
{
    const CliRun r = runCli({ "evaluate", kPig, "--markers", "LANK,LWRA", "--gap-lengths", "10,20", "--gaps-per-length",
        "8", "--seed", "5", "--simultaneous", "3", "--methods", "linear,pattern,pca", "--csv", path("s.csv") });
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("Simultaneous: 3 markers missing at once"), std::string::npos) << r.out;
    // The co-blanked markers are named per target: the core's nearest physical markers.
    const Trial t = readOrFail(kPig);
    for (const char* target : { "LANK", "LWRA" }) {
        const auto near = nearestMarkers(t, static_cast<std::size_t>(t.findMarker(target)), 2);
        ASSERT_EQ(near.size(), 2u);
        const std::string line = std::string("  ") + target + " with " + t.markers[near[0]].label + " (";
        EXPECT_NE(r.out.find(line), std::string::npos) << line << "\n" << r.out;
        EXPECT_NE(r.out.find(", " + t.markers[near[1]].label + " ("), std::string::npos) << r.out;
    }
    std::ifstream csv(path("s.csv"));
    std::string header;
    std::getline(csv, header);
    EXPECT_EQ(
        header, "marker,method,gap_frames,gap_ms,gaps,failures,mean_mm,rmse_mm,median_mm,p95_mm,max_mm,simultaneous");
    int rows = 0;
    for (std::string line; std::getline(csv, line); ++rows) {
        ASSERT_GE(line.size(), 2u);
        EXPECT_EQ(line.substr(line.rfind(',') + 1), "3") << line;
    }
    EXPECT_EQ(rows, 2 * 2 * 3);
    // The CSV's numbers are the core's for the same configuration.
    EvalConfig cfg;
    cfg.markers = { static_cast<std::size_t>(t.findMarker("LANK")) };
    cfg.gapLengths = { 20 };
    cfg.gapsPerLength = 8;
    cfg.seed = 5;
    cfg.simultaneous = 3;
    cfg.methods = { { "linear", {}, "" }, { "pattern", {}, "" }, { "pca", {}, "" } };
    auto rep = evaluateFillMethods(t, cfg);
    ASSERT_TRUE(rep);
    std::ifstream again(path("s.csv"));
    bool found = false;
    for (std::string line; std::getline(again, line);)
        if (line.rfind("LANK,pca,20,", 0) == 0) {
            found = true;
            std::vector<std::string> cells;
            std::istringstream ls(line);
            for (std::string c; std::getline(ls, c, ',');)
                cells.push_back(c);
            ASSERT_EQ(cells.size(), 12u);
            const EvalStats* s = rep->find(cfg.markers[0], 2, 20);
            ASSERT_NE(s, nullptr);
            if (std::isfinite(s->meanMm)) {
                EXPECT_NEAR(std::stod(cells[6]), s->meanMm, 1e-5 * s->meanMm);
            }
            EXPECT_EQ(cells[5], std::to_string(s->failures));
        }
    EXPECT_TRUE(found);
    EXPECT_EQ(runCli({ "evaluate", kPig, "--simultaneous", "0" }).status, 1);
    EXPECT_EQ(runCli({ "evaluate", kPig, "--simultaneous", "x" }).status, 1);
}

TEST_F(CliTest, EvaluateUsageErrors)
{
    EXPECT_EQ(runCli({ "evaluate", kPig, "--methods", "nope" }).status, 1);
    EXPECT_EQ(runCli({ "evaluate", kPig, "--methods", "lagrange:colour=red" }).status, 1);
    EXPECT_EQ(runCli({ "evaluate", kPig, "--gap-lengths", "5,x" }).status, 1);
    EXPECT_EQ(runCli({ "evaluate", kPig, "--gap-lengths", "999" }).status, 1);
    EXPECT_EQ(runCli({ "evaluate", kPig, "--markers", "NOPE" }).status, 1);
    EXPECT_EQ(runCli({ "evaluate", kPig, "--gaps-per-length", "0" }).status, 1);
    EXPECT_EQ(runCli({ "evaluate", kPig, "--methods", "rigid-body:donors=LASI+NOPE+RASI" }).status, 1);
    EXPECT_EQ(runCli({ "evaluate", path("none.c3d") }).status, 2);
}

TEST_F(CliTest, PaperRunsTheFoundingExperimentOnTheBundledWalk)
{
    const CliRun r = runCli({ "paper", "--csv", path("paper.csv") });
    ASSERT_EQ(r.status, 0) << r.err;
    for (const char* s : { "LBHD", "LWRA", "LANK", "lagrange2", "lagrange5", "cubic-spline", "rigid-body", "pca",
             "Gap 10 frames (100 ms)", "100 Hz", "seed 1", "paper linear 6.45" })
        EXPECT_NE(r.out.find(s), std::string::npos) << s;
    EXPECT_TRUE(fs::exists(path("paper.csv")));
    // A trial without the paper's markers is a usage error; an unreadable one is 2.
    EXPECT_EQ(runCli({ "paper", kGaitTrc }).status, 1);
    EXPECT_EQ(runCli({ "paper", path("none.c3d") }).status, 2);
}

TEST_F(CliTest, EvaluateOnASharedCmuWalkWithSubjectPrefixes)
{
    const std::string cmu = std::string(TRAJFILL_SHARED_DATA_DIR) + "/cmu-walk/07_01.c3d";
    if (!fs::exists(TRAJFILL_SHARED_DATA_DIR))
        GTEST_SKIP() << "shared data folder " << TRAJFILL_SHARED_DATA_DIR << " is not on this machine";
    // CMU labels carry a subject prefix ("liu:LANK"); the bare names still find them. 120 Hz.
    // (The full `paper` run on this file is the same code path as on the bundled walk; a small
    // evaluation keeps the test quick in sanitizer builds.)
    const CliRun r = runCli({ "evaluate", cmu, "--markers", "LBHD,LWRA,LANK", "--gap-lengths", "10",
        "--gaps-per-length", "10", "--methods", "linear,cubic-spline" });
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("120 Hz"), std::string::npos);
    EXPECT_NE(r.out.find("Gap 10 frames (83 ms)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("liu:LANK"), std::string::npos);
}

TEST_F(CliTest, MethodsListsEveryMethodWithItsParameters)
{
    const CliRun r = runCli({ "methods" });
    ASSERT_EQ(r.status, 0) << r.err;
    for (const auto& id : builtinFillMethods().ids())
        EXPECT_NE(("\n" + r.out).find("\n" + id + "  "), std::string::npos) << id;
    EXPECT_NE(r.out.find("--param degree=N (1..9)  default 5"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("--param split=average|more-before|more-after"), std::string::npos);
    EXPECT_NE(r.out.find("--param donor=LABEL|auto  default auto"), std::string::npos);
}

TEST_F(CliTest, FillListsSuspectGapsWithTheirReasonAndFillsThemOnlyWhenAsked)
{
    // The raw gait trial (C3D.ORG sample03, 50 Hz) with RANK and RTIB exchanged over frames
    // 61-90 (file numbering) and RANK missing at the swap boundary, 59-62.
    Trial t = readOrFail(std::string(TRAJFILL_TEST_DATA_DIR) + "/c3d/gait-raw.c3d");
    const int rank = t.findMarker("RANK"), rtib = t.findMarker("RTIB");
    ASSERT_GE(rank, 0);
    ASSERT_GE(rtib, 0);
    auto& a = t.markers[static_cast<std::size_t>(rank)].traj;
    auto& b = t.markers[static_cast<std::size_t>(rtib)].traj;
    for (std::size_t f = 60; f < 90; ++f) {
        std::swap(a.x[f], b.x[f]);
        std::swap(a.y[f], b.y[f]);
        std::swap(a.z[f], b.z[f]);
    }
    for (std::int64_t f = 58; f < 62; ++f)
        a.clear(f);
    ASSERT_TRUE(writeTrialFile(t, path("swapped.c3d")));

    const CliRun g = runCli({ "gaps", path("swapped.c3d"), "--marker", "RANK" });
    ASSERT_EQ(g.status, 0) << g.err;
    EXPECT_NE(g.out.find("suspect: swap with RTIB after the gap"), std::string::npos) << g.out;
    EXPECT_NE(g.out.find("1 gap\n1 suspect"), std::string::npos) << g.out;
    const CliRun j = runCli({ "gaps", path("swapped.c3d"), "--marker", "RANK", "--json" });
    ASSERT_EQ(j.status, 0) << j.err;
    EXPECT_NE(j.out.find("\"at_end\":false,\"suspect\":true,\"suspect_reason\":\"swap with RTIB"), std::string::npos)
        << j.out;

    const CliRun r =
        runCli({ "fill", path("swapped.c3d"), path("out.c3d"), "--method", "cubic-spline", "--markers", "RANK" });
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("frames 59-62 (80 ms)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("suspect, not filled: swap with RTIB after the gap: exchanging them removes the jump"),
        std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("1 gaps: 0 filled"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(", 1 suspect (not filled)\n"), std::string::npos) << r.out;
    EXPECT_FALSE(readOrFail(path("out.c3d")).markers[static_cast<std::size_t>(rank)].traj.isValid(59));

    const CliRun f = runCli({ "fill", path("swapped.c3d"), path("out2.c3d"), "--method", "cubic-spline", "--markers",
        "RANK", "--fill-suspect" });
    ASSERT_EQ(f.status, 0) << f.err;
    EXPECT_NE(f.out.find("filled by cubic-spline (suspect: swap with RTIB"), std::string::npos) << f.out;
    EXPECT_NE(f.out.find("1 gaps: 1 filled"), std::string::npos) << f.out;
    EXPECT_NE(f.out.find("0 suspect (not filled); 1 suspect filled as asked"), std::string::npos) << f.out;
    const Trial filled = readOrFail(path("out2.c3d"));
    EXPECT_TRUE(filled.markers[static_cast<std::size_t>(rank)].traj.isValid(59));
    ASSERT_EQ(filled.fills.size(), 1u);
    EXPECT_EQ(filled.fills[0].note.rfind("suspect: ", 0), 0u) << filled.fills[0].note;
}

TEST_F(CliTest, InfoJsonGivesEachPointItsRole)
{
    const auto r = runCli({ "info", "--json", kPig });
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("\"label\":\"LFEO\""), std::string::npos);
    // Each marker object carries a role; LFEO's is virtual, LANK's marker, LKneeAngles' model-output.
    auto roleOf = [&](const std::string& label) {
        const auto at = r.out.find("\"label\":\"" + label + "\"");
        if (at == std::string::npos)
            return std::string("?");
        const auto key = r.out.find("\"role\":\"", at);
        const auto end = r.out.find('"', key + 8);
        return r.out.substr(key + 8, end - key - 8);
    };
    EXPECT_EQ(roleOf("LFEO"), "virtual");
    EXPECT_EQ(roleOf("LANK"), "marker");
    EXPECT_EQ(roleOf("LKneeAngles"), "model-output");
    EXPECT_EQ(roleOf("CentreOfMass"), "virtual");
}

TEST_F(CliTest, DonorOverridesReachTheFill)
{
    // Blank RKNE's neighbours one by one is not needed: excluding donors shows in the fill note.
    const std::string out = path("out.c3d");
    const auto base = runCli({ "evaluate", kPig, "--markers", "LKNE", "--gap-lengths", "20", "--gaps-per-length", "3",
        "--methods", "rigid-body" });
    ASSERT_EQ(base.status, 0) << base.err;
    const auto excl = runCli({ "evaluate", kPig, "--markers", "LKNE", "--gap-lengths", "20", "--gaps-per-length", "3",
        "--methods", "rigid-body", "--exclude-donors", "LTHI,LTIB,LASI,LPSI" });
    ASSERT_EQ(excl.status, 0) << excl.err;
    EXPECT_NE(base.out, excl.out); // other donors, other errors
    const auto bad = runCli({ "evaluate", kPig, "--exclude-donors", "NOPE", "--gap-lengths", "20" });
    EXPECT_EQ(bad.status, 1);
    EXPECT_NE(bad.err.find("NOPE"), std::string::npos) << bad.err;
    const auto badFill = runCli({ "fill", kPig, out, "--method", "pca", "--include-donors", "NOPE" });
    EXPECT_EQ(badFill.status, 1);
}

namespace {

/// Files in `dir` whose name holds writeFileAtomic's temporary-file marker.
std::vector<std::string> tempFilesIn(const fs::path& dir)
{
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path().filename().string().find(kTempFileMarker) != std::string::npos)
            out.push_back(e.path().filename().string());
    return out;
}

std::string slurp(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    return { std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>() };
}

/// Every byte sequence is well-formed UTF-8 (an independent check of the JSON writer).
bool validUtf8(const std::string& s)
{
    for (std::size_t i = 0; i < s.size();) {
        const auto b = static_cast<unsigned char>(s[i]);
        const std::size_t len = b < 0x80 ? 1 : (b >> 5) == 0x6 ? 2 : (b >> 4) == 0xe ? 3 : (b >> 3) == 0x1e ? 4 : 0;
        if (len == 0 || i + len > s.size())
            return false;
        for (std::size_t k = 1; k < len; ++k)
            if ((static_cast<unsigned char>(s[i + k]) & 0xc0) != 0x80)
                return false;
        if (len == 2 && b < 0xc2)
            return false;
        i += len;
    }
    return true;
}

} // namespace

TEST_F(CliTest, ASignalDuringALargeWriteLeavesNoTemporaryFile)
{
    // A real long trial (60 markers x 60,000 frames, 58 MB as C3D): the temporary file is caught while it is
    // being written and the process gets SIGTERM or SIGINT (Ctrl-C), as a user's kill would.
    const std::string in = path("long.c3d");
    ASSERT_TRUE(writeTrialFile(test::makeHelix(60000, 60), in));
    for (const auto& [sig, out] :
        { std::pair { SIGTERM, std::string("out.c3d") }, std::pair { SIGINT, std::string("out.trc") } }) {
        const std::string target = path(out);
        const pid_t pid = ::fork();
        ASSERT_GE(pid, 0);
        if (pid == 0) {
            const int devnull = ::open("/dev/null", O_WRONLY);
            ::dup2(devnull, 1);
            ::execl(
                TRAJFILL_CLI_EXE, TRAJFILL_CLI_EXE, "convert", in.c_str(), target.c_str(), static_cast<char*>(nullptr));
            ::_exit(127);
        }
        // Wait for the temporary file to hold data (C3D streams its blocks) or, for TRC (encoded whole before
        // it is written), just to exist; then signal the writer.
        bool caught = false;
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
        while (!caught && std::chrono::steady_clock::now() < deadline) {
            for (const auto& name : tempFilesIn(m_dir)) {
                std::error_code ec;
                const auto size = fs::file_size(m_dir / name, ec);
                if (!ec && (size > 0 || out.ends_with(".trc")))
                    caught = true;
            }
            if (!caught) {
                int status = 0;
                if (::waitpid(pid, &status, WNOHANG) == pid)
                    FAIL() << out << ": the write ended before it could be interrupted";
                std::this_thread::sleep_for(std::chrono::microseconds(200));
            }
        }
        ASSERT_TRUE(caught) << out << ": no temporary file appeared";
        ASSERT_EQ(::kill(pid, sig), 0);
        int status = 0;
        ASSERT_EQ(::waitpid(pid, &status, 0), pid);
        EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << out << ": status " << status;
        EXPECT_TRUE(tempFilesIn(m_dir).empty()) << out << ": " << tempFilesIn(m_dir).front();
        EXPECT_FALSE(fs::exists(target)) << out;
    }
}

TEST_F(CliTest, StaleTemporaryFilesOfOursAreRemovedOnTheNextWriteToTheFolder)
{
    // What a kill -9 leaves: our pattern, unchanged for over a minute. A fresh one may be another process's
    // write under way and stays; so do files of other names.
    const auto old = fs::file_time_type::clock::now() - std::chrono::minutes(5);
    for (const char* name : { ".walk.c3d.trajfill-123456.tmp", ".other.trc.trajfill-7.tmp", ".walk.c3d.trajfill-99.tmp",
             ".walk.c3d.trajfill-x.tmp", "notes.tmp" }) {
        std::ofstream(path(name)) << "partial";
        if (std::string(name) != ".walk.c3d.trajfill-99.tmp")
            fs::last_write_time(path(name), old);
    }
    const CliRun r = runCli({ "convert", kGaitTrc, path("out.c3d") });
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_FALSE(fs::exists(path(".walk.c3d.trajfill-123456.tmp")));
    EXPECT_FALSE(fs::exists(path(".other.trc.trajfill-7.tmp")));
    EXPECT_TRUE(fs::exists(path(".walk.c3d.trajfill-99.tmp"))); // fresh
    EXPECT_TRUE(fs::exists(path(".walk.c3d.trajfill-x.tmp"))); // not our pattern
    EXPECT_TRUE(fs::exists(path("notes.tmp")));
    EXPECT_TRUE(fs::exists(path("out.c3d")));
}

TEST_F(CliTest, WritingOverASymlinkOrFifoIsRefusedUnlessForced)
{
    const std::string real = path("real.trc");
    std::ofstream(real) << "keep me";
    fs::create_symlink(real, path("link.trc"));
    CliRun r = runCli({ "convert", kGaitTrc, path("link.trc") });
    EXPECT_EQ(r.status, 3);
    EXPECT_NE(r.err.find("link.trc: is a symbolic link"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::is_symlink(path("link.trc")));
    EXPECT_EQ(slurp(real), "keep me");
    // --force writes the file the link names; the link stays a link.
    r = runCli({ "convert", kGaitTrc, path("link.trc"), "--force" });
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(fs::is_symlink(path("link.trc")));
    EXPECT_EQ(readOrFail(real).frameCount(), readOrFail(kGaitTrc).frameCount());

    const std::string fifo = path("pipe.trc");
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    r = runCli({ "fill", kGaitTrc, fifo, "--method", "linear" });
    EXPECT_EQ(r.status, 3);
    EXPECT_NE(r.err.find("pipe.trc: is a FIFO"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::is_fifo(fifo));
    // --force streams into the FIFO, as `cat > pipe` would.
    std::string received;
    std::thread reader([&] { received = slurp(fifo); });
    r = runCli({ "convert", kGaitTrc, fifo, "--force" });
    reader.join();
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(fs::is_fifo(fifo));
    EXPECT_NE(received.find("PathFileType"), std::string::npos);
    EXPECT_TRUE(tempFilesIn(m_dir).empty());
}

TEST_F(CliTest, LabelsAreValidUtf8InJsonAndControlCharactersEscapedInText)
{
    // A Latin-1 label (0xfc) and one carrying a terminal escape sequence (ESC [ 2 J clears the screen).
    Trial t = test::makeHelix(20, 2);
    t.markers[0].label = "M\xfcller";
    t.markers[1].label = "EVIL\x1b[2J\x9b";
    t.markers[1].description = "bell\x07";
    const std::string file = path("labels.c3d");
    ASSERT_TRUE(writeTrialFile(t, file));

    const CliRun j = runCli({ "info", "--json", file });
    ASSERT_EQ(j.status, 0) << j.err;
    EXPECT_TRUE(validUtf8(j.out)) << j.out;
    EXPECT_NE(j.out.find("\"label\":\"M\xc3\xbcller\""), std::string::npos) << j.out; // transcoded from Latin-1
    EXPECT_NE(j.out.find("EVIL\\u001b[2J\\u009b"), std::string::npos) << j.out;
    EXPECT_NE(j.out.find("bell\\u0007"), std::string::npos) << j.out;

    for (const auto& cmd : { std::vector<std::string> { "info", file }, std::vector<std::string> { "gaps", file } }) {
        const CliRun r = runCli(cmd);
        ASSERT_EQ(r.status, 0) << r.err;
        EXPECT_EQ(r.out.find('\x1b'), std::string::npos) << r.out;
        EXPECT_EQ(r.out.find('\x9b'), std::string::npos) << r.out;
    }
    const CliRun r = runCli({ "info", file });
    EXPECT_NE(r.out.find("EVIL\\x1b[2J\\x9b"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("M\\xfcller"), std::string::npos) << r.out;
    // The same in messages on stderr.
    const CliRun g = runCli({ "gaps", file, "--marker", "no\x1b]0;title\x07" });
    EXPECT_EQ(g.status, 1);
    EXPECT_EQ(g.err.find('\x1b'), std::string::npos) << g.err;
    EXPECT_NE(g.err.find("no\\x1b]0;title\\x07"), std::string::npos) << g.err;
}

TEST_F(CliTest, ATrialThatReadsButCannotBeSavedExitsThree)
{
    // 65,536 points: more than a C3D's POINT:USED can hold.
    std::vector<std::string> labels;
    for (int m = 0; m < 65536; ++m)
        labels.push_back("P" + std::to_string(m));
    const Trial t = test::makeTrial(2, labels, [](std::size_t m, std::size_t i) {
        return std::array<double, 3> { static_cast<double>(m), static_cast<double>(i), 1.0 };
    });
    const std::string wide = path("wide.csv");
    ASSERT_TRUE(writeTrialFile(t, wide, "csv"));
    const CliRun r = runCli({ "convert", wide, path("wide.c3d") });
    EXPECT_EQ(r.status, 3) << r.err;
    EXPECT_NE(r.err.find("wide.c3d"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("wide.c3d")));
}

TEST_F(CliTest, FillChecksTheOutputFormatBeforeFilling)
{
    const CliRun r = runCli({ "fill", kGaitTrc, path("out.xyz"), "--method", "linear" });
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("out.xyz: cannot tell which format"), std::string::npos) << r.err;
    EXPECT_EQ(r.out.find("filled"), std::string::npos) << r.out; // nothing was filled first
    const CliRun c = runCli({ "convert", path("nope.c3d"), path("out.xyz") });
    EXPECT_EQ(c.status, 1) << c.err; // the output is checked before the input is read
}

TEST_F(CliTest, ReadingFromAPipeSaysSo)
{
    const std::string fifo = path("in.c3d");
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    const CliRun r = runCli({ "info", fifo });
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("in.c3d: is a pipe"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("empty"), std::string::npos) << r.err;
}

TEST_F(CliTest, BadParameterValuesAreRefusedWithExitOne)
{
    const std::string out = path("out.trc");
    for (const std::vector<std::string>& args : {
             std::vector<std::string> { "fill", kGaitTrc, out, "--method", "pca", "--param", "edge-correction=maybe" },
             { "fill", kGaitTrc, out, "--method", "woltring", "--param", "edge-correction=maybe" },
             { "fill", kGaitTrc, out, "--method", "lagrange", "--param", "degree=nan" },
             { "fill", kGaitTrc, out, "--method", "lagrange", "--param", "degree=1e999" },
             { "fill", kGaitTrc, out, "--method", "lagrange", "--param", "degree=-3" },
             { "fill", kGaitTrc, out, "--method", "kalman", "--param", "tol=nan" },
             { "fill", kGaitTrc, out, "--method", "kalman", "--param", "tol=inf" },
             { "fill", kGaitTrc, out, "--method", "kalman", "--param", "tol=0.6" },
             { "fill", kGaitTrc, out, "--method", "pca", "--param", "weight-scale=1e999" },
             { "fill", kGaitTrc, out, "--method", "linear", "--max-gap", "-1" },
             { "fill", kGaitTrc, out, "--method", "linear", "--max-gap", "nan" },
             { "evaluate", kGaitTrc, "--seed", "-1" },
             { "evaluate", kGaitTrc, "--seed", "nan" },
             { "paper", "--seed", "-1" },
             { "evaluate", kGaitTrc, "--gaps-per-length", "nan" },
             { "gaps", kGaitTrc, "--marker", "" },
         }) {
        const CliRun r = runCli(args);
        std::string joined;
        for (const auto& a : args)
            joined += a + " ";
        EXPECT_EQ(r.status, 1) << joined << "\n" << r.out << r.err;
        EXPECT_FALSE(fs::exists(out)) << joined;
    }
}

TEST(CliVersion, NamesTheVersionAndTheCommitItWasBuiltFrom)
{
    const CliRun r = runCli({ "--version" });
    EXPECT_EQ(r.status, 0);
    // "0.1.0 (commit 047cf5d)" in a checkout, "(commit unknown)" without git.
    ASSERT_NE(r.out.find(" (commit "), std::string::npos) << r.out;
    EXPECT_GT(r.out.find(" (commit "), 0u) << "the version comes first";
    EXPECT_EQ(r.out.substr(r.out.size() - 2), ")\n");
    EXPECT_EQ(r.out.find("(commit )"), std::string::npos) << "never an empty commit";
}
