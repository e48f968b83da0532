// SPDX-License-Identifier: GPL-3.0-or-later
// trajfill-cli batch and batch-report in-process, on a small study folder made of real trials (the bundled
// Plug-in Gait walk, BTK's Gait.trc) plus damaged and empty files: every file gets an outcome, nothing stops at a
// bad file, --dry-run writes nothing, --resume skips what is done, shards partition the study and merge back.
#include "batch_report.h"
#include "cli.h"
#include "cli_run.h"
#include "fill_policy.h"

#include <trajfill/io/formats.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <set>
#include <sstream>
#include <thread>
#include <unistd.h>

using namespace trajfill;
namespace fs = std::filesystem;

namespace {

using test::CliRun;
using test::runCli;

const std::string kPig = std::string(TRAJFILL_SAMPLES_DIR) + "/PiG_Motion-FlatFoot-Hole.c3d";
const std::string kGaitTrc = std::string(TRAJFILL_TEST_DATA_DIR) + "/text/Gait.trc";
const std::string kTruncatedTrc = std::string(TRAJFILL_TEST_DATA_DIR) + "/text/Truncated.trc";

std::size_t missingSamples(const Trial& t)
{
    std::size_t n = 0;
    for (const auto& m : t.markers)
        n += m.traj.frameCount() - m.traj.validCount();
    return n;
}

std::string slurp(const fs::path& p)
{
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

const cli::FileReport* entry(const std::vector<cli::FileReport>& files, const std::string& input)
{
    for (const auto& f : files)
        if (f.input == input)
            return &f;
    return nullptr;
}

class BatchCli : public ::testing::Test
{
protected:
    void SetUp() override
    {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        m_dir = fs::temp_directory_path() / ("trajfill-batch-test-" + std::to_string(::getpid()) + "-" + info->name());
        fs::remove_all(m_dir);
        fs::create_directories(study() / "subject1");
        fs::create_directories(study() / "subject2");
        fs::copy_file(kPig, study() / "subject1" / "walk.c3d");
        fs::copy_file(kGaitTrc, study() / "subject2" / "gait.trc");
        fs::copy_file(kTruncatedTrc, study() / "subject2" / "broken.trc");
        std::ofstream(study() / "subject2" / "empty.c3d").close();
        std::ofstream(study() / "subject1" / "notes.txt") << "Subject 1 walked barefoot.\n";
        std::ofstream(study() / "README.md") << "# A study\n";
    }
    void TearDown() override { fs::remove_all(m_dir); }
    fs::path study() const { return m_dir / "study"; }
    fs::path out() const { return m_dir / "out"; }
    std::string in(const std::string& rel) const { return (study() / rel).string(); }

    fs::path m_dir;
};

} // namespace

TEST_F(BatchCli, FillsAStudyFolderAndSaysWhatHappenedToEveryFileBadOnesIncluded)
{
    const CliRun r = runCli({ "batch", study().string(), "--out", out().string(), "--method", "cubic-spline", "-j", "2",
        "--progress", "lines" });
    EXPECT_EQ(r.status, 4) << "two files cannot be read: " << r.out << r.err;
    // Filled files keep the study's folders.
    const fs::path walk = out() / "subject1" / "walk-filled.c3d";
    const fs::path gait = out() / "subject2" / "gait-filled.trc";
    ASSERT_TRUE(fs::exists(walk)) << r.out;
    ASSERT_TRUE(fs::exists(gait)) << r.out;
    // Gait.trc's gaps are in physical markers: filled. The walk's are all in model outputs (angles, powers), which
    // batch leaves to the pipeline unless --all-points: the walk is written unchanged.
    auto gaitBefore = readTrialFile(kGaitTrc), gaitAfter = readTrialFile(gait.string());
    ASSERT_TRUE(gaitBefore && gaitAfter);
    EXPECT_LT(missingSamples(gaitAfter->trial), missingSamples(gaitBefore->trial));
    auto before = readTrialFile(kPig), after = readTrialFile(walk.string());
    ASSERT_TRUE(before && after);
    EXPECT_EQ(missingSamples(after->trial), missingSamples(before->trial));
    EXPECT_TRUE(after->trial.fills.empty());

    auto report = cli::readReportJson((out() / "report.json").string());
    ASSERT_TRUE(report) << report.error().message;
    ASSERT_EQ(report->size(), 4u) << "notes.txt and README.md are not trials";
    const auto* w = entry(*report, in("subject1/walk.c3d"));
    const auto* b = entry(*report, in("subject2/broken.trc"));
    const auto* e = entry(*report, in("subject2/empty.c3d"));
    ASSERT_TRUE(w && b && e && entry(*report, in("subject2/gait.trc")));
    EXPECT_EQ(w->outcome, "nothing to fill");
    EXPECT_EQ(w->output, walk.string());
    EXPECT_EQ(w->gaps, 0);
    // Gait.trc's gaps are in physical markers (the walk's are in model outputs only).
    const auto* gt = entry(*report, in("subject2/gait.trc"));
    EXPECT_GT(gt->missingBeforePercent, gt->missingAfterPercent);
    EXPECT_GT(gt->filled, 0);
    EXPECT_EQ(static_cast<std::size_t>(gt->gaps), gt->gapRows.size());
    EXPECT_EQ(b->outcome, "unreadable");
    EXPECT_NE(b->reason.find("broken.trc"), std::string::npos) << b->reason;
    EXPECT_EQ(e->outcome, "unreadable");
    EXPECT_NE(e->reason.find("empty"), std::string::npos) << e->reason;
    for (const auto& g : gt->gapRows) {
        EXPECT_LE(g.first, g.last);
        EXPECT_FALSE(g.outcome.empty());
    }
    // --all-points fills the walk's model outputs too.
    const CliRun all = runCli({ "batch", in("subject1/walk.c3d"), "--out", (m_dir / "all").string(), "--method",
        "cubic-spline", "--all-points" });
    EXPECT_EQ(all.status, 0) << all.err;
    auto allPoints = readTrialFile((m_dir / "all" / "walk-filled.c3d").string());
    ASSERT_TRUE(allPoints);
    EXPECT_LT(missingSamples(allPoints->trial), missingSamples(before->trial));
    // One CSV row per gap, one per file without gaps.
    const std::string csv = slurp(out() / "report.csv");
    EXPECT_EQ(csv.rfind("file,marker,first,last,frames,method,estimated_error_mm,outcome,message\n", 0), 0u);
    const auto rows = static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n'));
    std::size_t expected = 1;
    for (const auto& f : *report)
        expected += std::max<std::size_t>(1, f.gapRows.size());
    EXPECT_EQ(rows, expected);
    const std::string html = slurp(out() / "report.html");
    EXPECT_NE(html.find("<!DOCTYPE html>"), std::string::npos);
    for (const auto& f : *report)
        EXPECT_NE(html.find(f.input), std::string::npos) << f.input;
    EXPECT_NE(html.find("unreadable"), std::string::npos);
    // The input is never touched.
    EXPECT_EQ(slurp(in("subject1/walk.c3d")), slurp(kPig));
}

TEST_F(BatchCli, DryRunSaysWhatWouldBeFilledAndWritesNothing)
{
    const CliRun r =
        runCli({ "batch", in("subject2/gait.trc"), "--out", out().string(), "--method", "linear", "--dry-run" });
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_FALSE(fs::exists(out()));
    EXPECT_NE(r.out.find("would fill"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("filled by linear"), std::string::npos) << r.out;
}

TEST_F(BatchCli, ResumeSkipsOutputsNewerThanTheirInputAndKeepsTheirReportRows)
{
    const std::vector<std::string> args { "batch", in("subject1"), in("subject2/gait.trc"), "--out", out().string(),
        "--method", "linear", "--resume", "--progress", "lines" };
    ASSERT_EQ(runCli(args).status, 0);
    const fs::path walk = out() / "walk-filled.c3d";
    ASSERT_TRUE(fs::exists(walk));
    const auto firstTime = fs::last_write_time(walk);
    auto first = cli::readReportJson((out() / "report.json").string());
    ASSERT_TRUE(first);

    const CliRun again = runCli(args);
    EXPECT_EQ(again.status, 0);
    EXPECT_EQ(fs::last_write_time(walk), firstTime) << "an up-to-date output is not written again";
    auto second = cli::readReportJson((out() / "report.json").string());
    ASSERT_TRUE(second);
    const auto* w1 = entry(*first, in("subject1/walk.c3d"));
    const auto* w2 = entry(*second, in("subject1/walk.c3d"));
    ASSERT_TRUE(w1 && w2);
    EXPECT_EQ(w2->outcome, w1->outcome);
    EXPECT_EQ(w2->gapRows.size(), w1->gapRows.size());

    // An input changed after its output was written is filled again.
    fs::last_write_time(in("subject1/walk.c3d"), firstTime + std::chrono::seconds(5));
    ASSERT_EQ(runCli(args).status, 0);
    EXPECT_NE(fs::last_write_time(walk), firstTime);
}

TEST_F(BatchCli, ShardsSplitTheStudyAndBatchReportMergesThemIntoTheWholeReport)
{
    std::set<std::string> all, seen;
    {
        const CliRun r = runCli({ "batch", study().string(), "--out", (m_dir / "whole").string(), "--method", "linear",
            "--progress", "none" });
        EXPECT_EQ(r.status, 4);
        auto whole = cli::readReportJson((m_dir / "whole" / "report.json").string());
        ASSERT_TRUE(whole);
        for (const auto& f : *whole)
            all.insert(f.input);
    }
    for (const char* shard : { "1/3", "2/3", "3/3" }) {
        const CliRun r =
            runCli({ "batch", study().string(), "--out", out().string(), "--method", "linear", "--shard", shard });
        EXPECT_TRUE(r.status == 0 || r.status == 4) << r.err;
    }
    for (int k = 1; k <= 3; ++k) {
        auto part = cli::readReportJson((out() / ("report-" + std::to_string(k) + "-of-3.json")).string());
        ASSERT_TRUE(part) << part.error().message;
        for (const auto& f : *part)
            EXPECT_TRUE(seen.insert(f.input).second) << f.input << " is in two shards";
    }
    EXPECT_EQ(seen, all);
    const CliRun merged = runCli({ "batch-report", out().string() });
    EXPECT_EQ(merged.status, 4) << "the study has unreadable files" << merged.err;
    auto report = cli::readReportJson((out() / "report.json").string());
    ASSERT_TRUE(report);
    std::set<std::string> mergedInputs;
    for (const auto& f : *report)
        mergedInputs.insert(f.input);
    EXPECT_EQ(mergedInputs, all);
    EXPECT_TRUE(fs::exists(out() / "report.html"));
    // Merging again does not count the merged report twice.
    ASSERT_EQ(runCli({ "batch-report", out().string() }).status, 4);
    report = cli::readReportJson((out() / "report.json").string());
    ASSERT_TRUE(report);
    EXPECT_EQ(report->size(), all.size());

    EXPECT_EQ(
        runCli({ "batch", study().string(), "--out", out().string(), "--method", "linear", "--shard", "0/3" }).status,
        1);
    EXPECT_EQ(
        runCli({ "batch", study().string(), "--out", out().string(), "--method", "linear", "--shard", "4/3" }).status,
        1);
}

TEST_F(BatchCli, PolicyFileChoosesMethodsByGapLengthAndBadPoliciesAreRefusedByName)
{
    const fs::path policy = m_dir / "policy.json";
    std::ofstream(policy) << R"({
  "comment": "short gaps by spline, longer by Lagrange 5, the rest left missing",
  "rules": [
    {"max_frames": 5, "method": "cubic-spline"},
    {"min_frames": 6, "max_frames": 40, "method": "lagrange", "params": {"degree": 5}}
  ],
  "max_gap": 40,
  "hold_ends": true
})";
    const CliRun r = runCli({ "batch", in("subject2/gait.trc"), "--out", out().string(), "--policy", policy.string() });
    ASSERT_EQ(r.status, 0) << r.err;
    auto report = cli::readReportJson((out() / "report.json").string());
    ASSERT_TRUE(report);
    ASSERT_EQ(report->size(), 1u);
    int spline = 0, lagrange = 0;
    for (const auto& g : report->front().gapRows) {
        if (g.outcome != "filled")
            continue;
        if (g.frames() <= 5) {
            EXPECT_EQ(g.method, "cubic-spline") << g.marker << " " << g.first;
            ++spline;
        } else {
            EXPECT_LE(g.frames(), 40);
            EXPECT_EQ(g.method, "lagrange") << g.marker << " " << g.first;
            ++lagrange;
        }
    }
    EXPECT_GT(spline + lagrange, 0);
    for (const auto& g : report->front().gapRows) {
        if (g.frames() > 40) {
            EXPECT_EQ(g.outcome, "too long");
        }
    }

    auto bad = [&](const std::string& text, const std::string& expected) {
        std::ofstream(policy, std::ios::trunc) << text;
        const CliRun b =
            runCli({ "batch", in("subject1/walk.c3d"), "--out", out().string(), "--policy", policy.string() });
        EXPECT_EQ(b.status, 1) << text;
        EXPECT_NE(b.err.find(policy.string()), std::string::npos) << b.err;
        EXPECT_NE(b.err.find(expected), std::string::npos) << b.err;
    };
    bad(R"({"method": "linear", "maxgap": 10})", "unknown field \"maxgap\"");
    bad(R"({"method": "no-such"})", "unknown method \"no-such\"");
    bad(R"({"rules": [{"max_frames": 5, "method": "lagrange", "params": {"degree": 12}}]})", "degree");
    bad(R"({"rules": [{"min_frames": 9, "max_frames": 5, "method": "linear"}]})", "matches no gap");
    bad(R"({"method": "linear", "suspect": "maybe"})", "suspect");
    bad("{\"method\": \"linear\",", "not valid JSON");
    EXPECT_EQ(
        runCli({ "batch", in("subject1"), "--out", out().string(), "--policy", policy.string(), "--method", "linear" })
            .status,
        1)
        << "--method and --policy together";
}

TEST_F(BatchCli, FillReportsAreMergedByBatchReportAsTheParallelRecipeDoes)
{
    fs::create_directories(out());
    const CliRun ok = runCli({ "fill", in("subject2/gait.trc"), (out() / "gait-filled.trc").string(), "--method",
        "linear", "--report", (out() / "gait.report.json").string() });
    EXPECT_EQ(ok.status, 0) << ok.err;
    const CliRun bad = runCli({ "fill", in("subject2/broken.trc"), (out() / "broken-filled.trc").string(), "--method",
        "linear", "--report", (out() / "broken.report.json").string() });
    EXPECT_EQ(bad.status, 2);
    ASSERT_TRUE(fs::exists(out() / "broken.report.json")) << "an unreadable input still gets its report";
    const CliRun merged = runCli({ "batch-report", out().string() });
    EXPECT_EQ(merged.status, 4);
    auto report = cli::readReportJson((out() / "report.json").string());
    ASSERT_TRUE(report);
    ASSERT_EQ(report->size(), 2u);
    EXPECT_EQ(entry(*report, in("subject2/broken.trc"))->outcome, "unreadable");
    EXPECT_FALSE(entry(*report, in("subject2/gait.trc"))->failed());
}

TEST_F(BatchCli, GlobsListFilesNamesAndFormatsChooseTheInputsAndOutputs)
{
    // --include / --exclude on names and paths below the folder.
    CliRun r = runCli({ "batch", study().string(), "--out", out().string(), "--method", "linear", "--include", "*.c3d",
        "--exclude", "empty*", "--dry-run" });
    EXPECT_EQ(r.status, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("walk.c3d"), std::string::npos);
    EXPECT_EQ(r.out.find("gait.trc"), std::string::npos);
    EXPECT_EQ(r.out.find("empty.c3d"), std::string::npos);
    // A list file, relative to its folder; --format and --name for the outputs.
    std::ofstream(study() / "list.txt") << "# trials to fill\nsubject2/gait.trc\n\nsubject1/walk.c3d\n";
    r = runCli({ "batch", "@" + in("list.txt"), "--out", out().string(), "--method", "linear", "--format", "trc",
        "--name", "{stem}.{format}.{ext}" });
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(fs::exists(out() / "gait.trc.trc"));
    EXPECT_TRUE(fs::exists(out() / "walk.trc.trc"));
    auto back = readTrialFile((out() / "walk.trc.trc").string());
    ASSERT_TRUE(back) << back.error().message;
    EXPECT_EQ(back->trial.source.format, "trc");
    // Two inputs of one folder with one stem: the default name keeps them apart.
    fs::copy_file(kGaitTrc, study() / "subject1" / "walk.trc");
    r = runCli({ "batch", in("subject1"), "--out", (m_dir / "o2").string(), "--method", "linear", "--format", "c3d" });
    EXPECT_EQ(r.status, 0) << r.out << r.err;
    EXPECT_TRUE(fs::exists(m_dir / "o2" / "walk-filled.c3d"));
    EXPECT_TRUE(fs::exists(m_dir / "o2" / "walk.trc-filled.c3d"));
    // Usage errors.
    EXPECT_EQ(runCli({ "batch", in("nothing-here"), "--out", out().string(), "--method", "linear" }).status, 1);
    EXPECT_EQ(
        runCli({ "batch", in("subject1"), "--out", out().string(), "--method", "linear", "--name", "{bad}" }).status,
        1);
    EXPECT_EQ(
        runCli({ "batch", in("subject1"), "--out", out().string(), "--method", "linear", "--format", "xyz" }).status,
        1);
    EXPECT_EQ(runCli({ "batch", in("subject1"), "--out", out().string() }).status, 1) << "no method or policy";
}
