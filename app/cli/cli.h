// SPDX-License-Identifier: GPL-3.0-or-later
// trajfill-cli: the command-line tool on the core library.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace trajfill::cli {

/// Exit statuses (documented in the README).
enum Exit { kOk = 0, kUsage = 1, kBadInput = 2, kFailed = 3, kSomeFilesFailed = 4 };

struct Context
{
    std::ostream* out = nullptr;
    std::ostream* err = nullptr;
    int exitCode = kOk;
};

/// Run the tool with these arguments (argv[0] included); output goes to out/err.
int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

// Each file cmd_<name>.cpp adds its subcommands; the callbacks set ctx.exitCode.
void addInfoCommands(CLI::App& app, Context& ctx); // info, gaps, convert
void addMethodsCommand(CLI::App& app, Context& ctx); // methods
void addFillCommand(CLI::App& app, Context& ctx); // fill
void addEvaluateCommand(CLI::App& app, Context& ctx); // evaluate
void addPaperCommand(CLI::App& app, Context& ctx); // paper
void addCheckCommand(CLI::App& app, Context& ctx); // check
void addEditCommand(CLI::App& app, Context& ctx); // edit
void addBatchCommands(CLI::App& app, Context& ctx); // batch, batch-report

} // namespace trajfill::cli
