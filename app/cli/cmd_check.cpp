// SPDX-License-Identifier: GPL-3.0-or-later
// trajfill-cli check: the problems of a trial (trajfill/check), listed the way a compiler lists errors.
#include "cli.h"
#include "cli_common.h"
#include "json.h"

#include <trajfill/check/problems.h>

#include <CLI/CLI.hpp>
#include <memory>
#include <ostream>

namespace trajfill::cli {

void addCheckCommand(CLI::App& app, Context& ctx); // check (declared here until cli.h lists it)

namespace {

/// Exit status of `check` when problems were found.
constexpr int kProblemsFound = 4;

void printProblems(const Trial& t, const std::vector<Problem>& problems, bool json, Context& ctx)
{
    std::ostream& out = *ctx.out;
    if (json) {
        JsonWriter j(out);
        j.beginObject();
        j.key("file").str(t.source.path);
        j.key("frames").integer(static_cast<std::int64_t>(t.frameCount()));
        j.key("first_frame").integer(t.firstFrame);
        j.key("problems").beginArray();
        for (const auto& p : problems) {
            j.beginObject();
            j.key("kind").str(toString(p.kind));
            j.key("severity").str(toString(p.severity));
            j.key("markers").beginArray();
            for (const auto& l : p.labels)
                j.str(l);
            j.endArray();
            j.key("first_frame").integer(p.firstFileFrame);
            j.key("last_frame").integer(p.lastFileFrame);
            j.key("measured").num(p.measured);
            j.key("threshold").num(p.threshold);
            j.key("reason").str(p.reason);
            j.key("fix").str(toString(p.fix));
            j.key("fix_text").str(p.fixText);
            j.endObject();
        }
        j.endArray();
        j.endObject();
        out << "\n";
        return;
    }
    for (const auto& p : problems) {
        out << t.source.path << ":" << p.firstFileFrame;
        if (p.lastFileFrame != p.firstFileFrame)
            out << "-" << p.lastFileFrame;
        out << ": " << toString(p.severity) << ": " << toString(p.kind) << ": " << p.reason << " [fix: " << p.fixText
            << "]\n";
    }
    out << problems.size() << (problems.size() == 1 ? " problem" : " problems") << " in " << t.source.path << "\n";
}

} // namespace

void addCheckCommand(CLI::App& app, Context& ctx)
{
    auto* cmd = app.add_subcommand("check",
        "List the problems of a trial's physical markers: spikes, swaps, edge jumps at gaps, frozen markers, "
        "segment-length drift, unlabelled fragments (exit 0: none, 4: problems found, 2: unreadable)");
    auto file = std::make_shared<std::string>();
    auto json = std::make_shared<bool>(false);
    auto kinds = std::make_shared<std::string>();
    cmd->add_option("FILE", *file, "C3D, TRC, Mokka text, CSV, Qualisys TSV or Motive CSV file")->required();
    cmd->add_flag("--json", *json, "machine-readable output (see README)");
    cmd->add_option("--kinds", *kinds, "only these kinds, comma-separated: spike,swap,edge-jump,frozen,drift,fragment");
    cmd->callback([file, json, kinds, &ctx] {
        CheckOptions options;
        for (const auto& k : splitList(*kinds)) {
            const auto kind = problemKindFromString(k);
            if (!kind) {
                usageError(
                    ctx, "--kinds: unknown kind '" + k + "' (known: spike, swap, edge-jump, frozen, drift, fragment)");
                return;
            }
            options.kinds.push_back(*kind);
        }
        auto ro = loadTrial(*file, ctx, *json);
        if (!ro)
            return;
        const auto problems = findProblems(ro->trial, options);
        printProblems(ro->trial, problems, *json, ctx);
        if (!problems.empty())
            ctx.exitCode = kProblemsFound;
    });
}

} // namespace trajfill::cli
