// SPDX-License-Identifier: GPL-3.0-or-later
// trajfill-cli edit, run as the real executable: the issue's syntax, edits in command-line order, the exit statuses
// (0 written, 1 bad usage naming the op, 2 unreadable input, 3 an edit failed) and what the written file holds.
#include <trajfill/edit/edits.h>
#include <trajfill/io/formats.h>

#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

using namespace trajfill;
namespace fs = std::filesystem;

namespace {

const std::string kPig = std::string(TRAJFILL_SAMPLES_DIR) + "/PiG_Motion-FlatFoot-Hole.c3d";

struct CliRun
{
    int status = -1;
    std::string out, err;
};

std::string slurp(const fs::path& p)
{
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

class EditCli : public ::testing::Test
{
protected:
    void SetUp() override
    {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        m_dir = fs::temp_directory_path() / ("trajfill-edit-cli-" + std::to_string(::getpid()) + "-" + info->name());
        fs::create_directories(m_dir);
    }
    void TearDown() override
    {
        std::error_code ec;
        fs::remove_all(m_dir, ec);
    }
    std::string path(const std::string& name) const { return (m_dir / name).string(); }

    /// trajfill-cli edit ARGS..., the executable in a child process; its stdout and stderr.
    CliRun edit(const std::vector<std::string>& args) const
    {
        std::vector<std::string> all { TRAJFILL_CLI_EXE, "edit" };
        all.insert(all.end(), args.begin(), args.end());
        std::vector<char*> argv;
        for (auto& a : all)
            argv.push_back(a.data());
        argv.push_back(nullptr);
        const fs::path out = m_dir / "stdout.txt", err = m_dir / "stderr.txt";
        const pid_t pid = ::fork();
        if (pid == 0) {
            const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
            const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
            ::dup2(o, 1);
            ::dup2(e, 2);
            ::execv(argv[0], argv.data());
            ::_exit(127);
        }
        CliRun r;
        int st = 0;
        ::waitpid(pid, &st, 0);
        r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
        r.out = slurp(out);
        r.err = slurp(err);
        return r;
    }

    fs::path m_dir;
};

Trial readOrFail(const std::string& p)
{
    auto r = readTrialFile(p);
    EXPECT_TRUE(r.ok()) << (r ? "" : r.error().describe());
    return r ? std::move(r->trial) : Trial {};
}

} // namespace

// The issue's example, on the bundled Plug-in Gait walk (320 frames from 143): every edit lands in the file written,
// with its record in the TRAJFILL group.
TEST_F(EditCli, TheIssuesSyntaxEditsAndRecords)
{
    const std::string out = path("edited.c3d");
    const CliRun r =
        edit({ kPig, out, "--delete", "LANK:200-210", "--swap", "LKNE,RKNE:250-260", "--rename", "LANK=LANK2", "--crop",
            "180-420", "--smooth", "LASI:cutoff=6", "--assign", "RANK,LANK2:200-210", "--delete-marker", "LBHD" });
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("wrote " + out), std::string::npos) << r.out;
    const Trial orig = readOrFail(kPig);
    const Trial t = readOrFail(out);
    EXPECT_EQ(t.firstFrame, 180);
    ASSERT_EQ(t.frameCount(), 241u);
    EXPECT_EQ(t.markers.size(), orig.markers.size() - 1);
    EXPECT_LT(t.findMarker("LBHD"), 0);
    EXPECT_LT(t.findMarker("LANK"), 0);
    const int lank2 = t.findMarker("LANK2"), rank = t.findMarker("RANK"), lkne = t.findMarker("LKNE");
    ASSERT_GE(lank2, 0);
    ASSERT_GE(rank, 0);
    ASSERT_GE(lkne, 0);
    // LANK2 200-210 holds RANK's original samples (assigned onto the deleted frames); RANK is missing there.
    const int origRank = orig.findMarker("RANK"), origRkne = orig.findMarker("RKNE");
    for (std::int64_t f = 200; f <= 210; ++f) {
        const auto i = static_cast<std::size_t>(t.toIndex(f)), o = static_cast<std::size_t>(orig.toIndex(f));
        EXPECT_TRUE(t.markers[static_cast<std::size_t>(lank2)].traj.valid[i]);
        EXPECT_FLOAT_EQ(static_cast<float>(t.markers[static_cast<std::size_t>(lank2)].traj.x[i]),
            static_cast<float>(orig.markers[static_cast<std::size_t>(origRank)].traj.x[o]));
        EXPECT_FALSE(t.markers[static_cast<std::size_t>(rank)].traj.valid[i]);
    }
    const auto i255 = static_cast<std::size_t>(t.toIndex(255)), o255 = static_cast<std::size_t>(orig.toIndex(255));
    EXPECT_FLOAT_EQ(static_cast<float>(t.markers[static_cast<std::size_t>(lkne)].traj.y[i255]),
        static_cast<float>(orig.markers[static_cast<std::size_t>(origRkne)].traj.y[o255]));
    std::vector<std::string> methods;
    for (const auto& rec : t.fills) {
        methods.push_back(rec.method);
        EXPECT_TRUE(edit::isEditRecord(rec)) << rec.method;
    }
    for (const char* m :
        { "edit-delete", "edit-swap", "edit-rename", "edit-crop", "edit-smooth", "edit-assign", "edit-delete-marker" })
        EXPECT_NE(std::find(methods.begin(), methods.end(), m), methods.end()) << m;
}

// The order on the command line is the order of the edits: a delete outside the crop fails after it, works
// before it.
TEST_F(EditCli, EditsApplyInCommandLineOrder)
{
    const CliRun after = edit({ kPig, path("a.c3d"), "--crop", "200-300", "--delete", "LANK:150-160" });
    EXPECT_EQ(after.status, 3) << after.err;
    EXPECT_NE(after.err.find("--delete LANK:150-160"), std::string::npos) << after.err;
    EXPECT_NE(after.err.find("200-300"), std::string::npos) << after.err; // the trial's frames at that point
    EXPECT_FALSE(fs::exists(path("a.c3d")));
    const CliRun before = edit({ kPig, path("b.c3d"), "--delete", "LANK:150-160", "--crop", "200-300" });
    ASSERT_EQ(before.status, 0) << before.err;
    EXPECT_LT(before.out.find("applied --delete"), before.out.find("applied --crop")) << before.out;
    // A rename then an edit by the new name; the old name no longer exists after it.
    const CliRun renamed = edit({ kPig, path("c.trc"), "--rename", "LANK=ANKLE", "--delete", "ANKLE:150-160" });
    ASSERT_EQ(renamed.status, 0) << renamed.err;
    const Trial trc = readOrFail(path("c.trc"));
    const int ankle = trc.findMarker("ANKLE");
    ASSERT_GE(ankle, 0);
    EXPECT_FALSE(trc.markers[static_cast<std::size_t>(ankle)].traj.valid[static_cast<std::size_t>(trc.toIndex(155))]);
    const CliRun gone = edit({ kPig, path("d.c3d"), "--rename", "LANK=ANKLE", "--delete", "LANK:150-160" });
    EXPECT_EQ(gone.status, 1) << gone.err;
    EXPECT_NE(gone.err.find("no marker named 'LANK'"), std::string::npos) << gone.err;
}

TEST_F(EditCli, BadUsageNamesTheOp)
{
    struct Case
    {
        std::vector<std::string> ops;
        std::string said;
    };
    for (const Case& c : { Case { { "--delete", "LANK" }, "--delete LANK" },
             Case { { "--delete", "LANK:20-10" }, "--delete LANK:20-10" },
             Case { { "--swap", "LANK:200-210" }, "two markers" }, Case { { "--rename", "LANK" }, "OLD=NEW" },
             Case { { "--crop", "abc" }, "--crop abc" }, Case { { "--smooth", "LANK" }, "--smooth LANK" },
             Case { { "--smooth", "LANK:cutoff=x" }, "cutoff must be a number" },
             Case { { "--smooth", "LANK:cutoff=6,order=5" }, "order must be 2, 4, 6 or 8" },
             Case { { "--smooth", "LANK:order=4" }, "give the cutoff" },
             Case { { "--smooth", "LANK:cutoff=6,window=3" }, "unknown smoothing parameter" },
             Case { { "--delete", "NOPE:200-210" }, "no marker named 'NOPE'" }, Case { {}, "no edit given" } }) {
        std::vector<std::string> args { kPig, path("x.c3d") };
        args.insert(args.end(), c.ops.begin(), c.ops.end());
        const CliRun r = edit(args);
        EXPECT_EQ(r.status, 1) << c.said << ": " << r.err;
        EXPECT_NE(r.err.find(c.said), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(path("x.c3d"))) << c.said;
    }
    const CliRun ext = edit({ kPig, path("x.unknown"), "--crop", "200-300" });
    EXPECT_EQ(ext.status, 1) << ext.err;
}

TEST_F(EditCli, UnreadableInputAndFailedEdits)
{
    std::ofstream(path("junk.c3d")) << "not a c3d";
    const CliRun junk = edit({ path("junk.c3d"), path("x.c3d"), "--crop", "1-2" });
    EXPECT_EQ(junk.status, 2) << junk.err;
    const CliRun missing = edit({ path("none.c3d"), path("x.c3d"), "--crop", "1-2" });
    EXPECT_EQ(missing.status, 2) << missing.err;
    // Edits that fail: the message names the op and why; nothing is written.
    struct Case
    {
        std::vector<std::string> ops;
        std::string why;
    };
    for (const Case& c : { Case { { "--delete", "LANK:100-160" }, "not all in the trial" },
             Case { { "--swap", "LANK,LANK:200-210" }, "itself" },
             Case { { "--assign", "RANK,LANK:200-210" }, "already has a sample at frame 200" },
             Case { { "--rename", "LANK=RANK" }, "already labelled RANK" },
             Case { { "--crop", "500-600" }, "cannot crop" },
             Case { { "--smooth", "LANK:cutoff=60" }, "below half the frame rate" } }) {
        std::vector<std::string> args { kPig, path("x.c3d") };
        args.insert(args.end(), c.ops.begin(), c.ops.end());
        const CliRun r = edit(args);
        EXPECT_EQ(r.status, 3) << c.why << ": " << r.err;
        EXPECT_NE(r.err.find(c.ops[0] + " " + c.ops[1]), std::string::npos) << r.err;
        EXPECT_NE(r.err.find(c.why), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(path("x.c3d")));
    }
}
