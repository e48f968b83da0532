// SPDX-License-Identifier: GPL-3.0-or-later
// trajfill-cli check, called in-process through its command (app/cli/cmd_check.cpp).
#include "cli.h"

#include <CLI/CLI.hpp>
#include <gtest/gtest.h>
#include <sstream>
#include <string>

namespace trajfill::cli {
void addCheckCommand(CLI::App& app, Context& ctx);
}

using namespace trajfill::cli;

namespace {

struct CheckRun
{
    int code = 0;
    std::string out, err;
};

CheckRun runCheck(const std::string& args)
{
    std::ostringstream out, err;
    Context ctx;
    ctx.out = &out;
    ctx.err = &err;
    CLI::App app { "test" };
    addCheckCommand(app, ctx);
    try {
        app.parse("check " + args, false);
    } catch (const CLI::ParseError& e) {
        ctx.exitCode = app.exit(e, out, err) == 0 ? 0 : 1;
    }
    return { ctx.exitCode, out.str(), err.str() };
}

const std::string kSamples = TRAJFILL_SAMPLES_DIR;

} // namespace

TEST(CheckCli, CleanTrialExitsZero)
{
    const CheckRun r = runCheck(kSamples + "/PiG_Motion-FlatFoot-Hole.c3d");
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("0 problems in "), std::string::npos) << r.out;
}

// walkingOptiTrack's raw data hold one real swap (Foot_Marker3/Foot_Marker5 at frame 1952): exit 4, listed
// with its fix, and in JSON with the documented keys.
TEST(CheckCli, ProblemsExitFour)
{
    const CheckRun r = runCheck(kSamples + "/walkingOptiTrack.c3d");
    EXPECT_EQ(r.code, 4) << r.err;
    // A one-frame exchange (the two land on each other's positions at 1952 and are back at 1953): the swap back
    // is judged on the exchanged history, so the fix is that one frame, not the rest of the trial.
    EXPECT_NE(r.out.find(": error: swap: Foot_Marker3 and Foot_Marker5 exchange at frame 1952 and back at frame 1953"),
        std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("[fix: swap Foot_Marker3,Foot_Marker5 over 1952]"), std::string::npos) << r.out;
    const CheckRun j = runCheck(kSamples + "/walkingOptiTrack.c3d --json");
    EXPECT_EQ(j.code, 4);
    for (const char* key : { "\"problems\":[", "\"kind\":\"swap\"", "\"severity\":\"error\"",
             "\"markers\":[\"Foot_Marker3\",\"Foot_Marker5\"]", "\"first_frame\":1952", "\"last_frame\":1952",
             "\"fix\":\"swap-range\"" })
        EXPECT_NE(j.out.find(key), std::string::npos) << key << "\n" << j.out;
    const CheckRun k = runCheck(kSamples + "/walkingOptiTrack.c3d --kinds frozen,fragment");
    EXPECT_EQ(k.code, 0) << k.out;
}

TEST(CheckCli, UnreadableAndBadKinds)
{
    const CheckRun r = runCheck(kSamples + "/no-such-file.c3d");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("no-such-file.c3d"), std::string::npos) << r.err;
    const CheckRun k = runCheck(kSamples + "/PiG_Motion-FlatFoot-Hole.c3d --kinds spike,wobble");
    EXPECT_EQ(k.code, 1);
    EXPECT_NE(k.err.find("wobble"), std::string::npos) << k.err;
}
