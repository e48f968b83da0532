// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli.h"

#include "safe_text.h"

#include <CLI/CLI.hpp>
#include <new>
#include <ostream>
#include <stdexcept>

// Set by CMake (git describe at configure time); a build outside a checkout says so.
#ifndef TRAJFILL_GIT_COMMIT
#define TRAJFILL_GIT_COMMIT "unknown"
#endif

namespace trajfill::cli {

namespace {

int runSafely(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

} // namespace

int run(const std::vector<std::string>& args, std::ostream& rawOut, std::ostream& rawErr)
{
    // Everything printed shows control characters escaped (labels and file names come from the files read).
    SafeTextBuf outBuf(rawOut.rdbuf()), errBuf(rawErr.rdbuf());
    std::ostream out(&outBuf), err(&errBuf);
    int status = kFailed;
    try {
        status = runSafely(args, out, err);
    } catch (const std::bad_alloc&) {
        // The readers bound every count by the bytes they hold; what is left is a trial or a fill
        // larger than this machine's memory.
        err << "trajfill-cli: not enough memory for this operation; nothing was written\n";
    } catch (const std::length_error&) {
        err << "trajfill-cli: not enough memory for this operation; nothing was written\n";
    }
    out.flush();
    err.flush();
    return status;
}

namespace {

int runSafely(const std::vector<std::string>& args, std::ostream& out, std::ostream& err)
{
    Context ctx;
    ctx.out = &out;
    ctx.err = &err;

    CLI::App app { "TrajFill: fill gaps in motion-capture marker trajectories (C3D, TRC, Mokka text, CSV, Qualisys "
                   "TSV, OptiTrack Motive CSV)",
        "trajfill-cli" };
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string(TRAJFILL_VERSION));
    app.footer("Exit status: 0 success, 1 bad usage, 2 unreadable input, 3 the operation failed, 4 (batch) some files "
               "failed.\n"
               "Run 'trajfill-cli COMMAND --help' for a command's options.");
    addInfoCommands(app, ctx);
    addMethodsCommand(app, ctx);
    addFillCommand(app, ctx);
    addEvaluateCommand(app, ctx);
    addPaperCommand(app, ctx);
    addCheckCommand(app, ctx);
    addEditCommand(app, ctx);
    addBatchCommands(app, ctx);

    std::vector<std::string> reversed(args.rbegin(), args.rend());
    if (!reversed.empty())
        reversed.pop_back(); // argv[0]
    try {
        app.parse(reversed);
    } catch (const CLI::CallForHelp&) {
        out << app.help();
        return kOk;
    } catch (const CLI::CallForAllHelp&) {
        out << app.help("", CLI::AppFormatMode::All);
        return kOk;
    } catch (const CLI::CallForVersion&) {
        out << TRAJFILL_VERSION << " (commit " << TRAJFILL_GIT_COMMIT << ")\n";
        return kOk;
    } catch (const CLI::ParseError& e) {
        // Subcommand help is thrown with the subcommand as the help target.
        if (e.get_exit_code() == 0) {
            for (const CLI::App* sub : app.get_subcommands())
                out << sub->help();
            return kOk;
        }
        err << "trajfill-cli: " << e.what() << "\n";
        err << "Run 'trajfill-cli --help' for usage.\n";
        return kUsage;
    }
    return ctx.exitCode;
}

} // namespace

} // namespace trajfill::cli
