// SPDX-License-Identifier: GPL-3.0-or-later
// trajfill-cli fill
#include "cli.h"
#include "cli_common.h"

#include <trajfill/fill/batch.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <iomanip>
#include <memory>
#include <ostream>

namespace trajfill::cli {

namespace {

void printPlan(const Trial& trial, const BatchFillResult& plan, std::ostream& out)
{
    std::size_t w = 6;
    for (const auto& g : plan.gaps)
        w = std::max(w, g.markerLabel.size());
    for (const auto& g : plan.gaps) {
        out << std::left << std::setw(static_cast<int>(w)) << g.markerLabel << "  " << std::setw(26)
            << describeFrames(trial, g.range, true) << std::right << "  ";
        switch (g.status) {
        case GapFillStatus::Filled:
            out << "filled by " << g.method << (g.message.empty() ? "" : " (" + g.message + ")");
            break;
        case GapFillStatus::Held: out << "held: " << g.message; break;
        case GapFillStatus::Refused: out << "not filled (" << g.method << "): " << g.message; break;
        case GapFillStatus::Suspect: out << "suspect, not filled: " << g.message; break;
        default: out << "not filled: " << g.message; break;
        }
        out << "\n";
    }
}

void printSummary(const BatchFillResult& plan, std::ostream& out)
{
    out << plan.gaps.size() << " gaps: " << plan.filled << " filled, " << plan.held << " held, " << plan.refused
        << " refused, " << plan.tooLong << " too long, " << plan.atEdge << " at the trial's start or end, "
        << plan.neverSeen << " never seen, " << plan.suspect << " suspect (not filled)";
    if (plan.suspectFilled > 0)
        out << "; " << plan.suspectFilled << " suspect filled as asked";
    out << "\n";
}

} // namespace

void addFillCommand(CLI::App& app, Context& ctx)
{
    auto* cmd = app.add_subcommand("fill", "Fill the gaps of a trial with one method and write the result");
    struct Opts
    {
        std::string in, out, method, markers, includeDonors, excludeDonors;
        std::int64_t maxGap = 0;
        std::vector<std::string> params;
        bool holdEnds = false;
        bool fillSuspect = false;
        bool force = false;
    };
    auto o = std::make_shared<Opts>();
    cmd->add_option("IN", o->in, "input trial")->required();
    cmd->add_option("OUT", o->out, "output file; its extension chooses the format (.c3d, .trc, .txt, .csv)")
        ->required();
    cmd->add_option("--method", o->method, "fill method id (list them with 'trajfill-cli methods')")->required();
    cmd->add_option("--max-gap", o->maxGap, "leave gaps longer than this many frames missing (0 = no limit)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--markers", o->markers, "only these markers, comma-separated (default: all)");
    cmd->add_option("--param", o->params, "method parameter key=value (repeatable)");
    cmd->add_flag("--hold-ends", o->holdEnds, "fill gaps at the trial's start or end with the nearest valid value");
    cmd->add_option("--include-donors", o->includeDonors,
        "also use these points as donors though their role excludes them, comma-separated");
    cmd->add_option("--exclude-donors", o->excludeDonors, "never use these markers as donors, comma-separated");
    cmd->add_flag("--fill-suspect", o->fillSuspect,
        "also fill gaps whose edges look discontinuous (a label swap, a fragment of another marker); they are listed "
        "as suspect and left missing otherwise");
    cmd->add_flag("--force", o->force,
        "write even when OUT is a symbolic link (to the file it names), a FIFO or a device node; refused otherwise");
    cmd->callback([o, &ctx] {
        if (!checkOutputFormat(o->out, {}, ctx))
            return;
        const FillMethod* method = findMethod(o->method, ctx);
        if (!method)
            return;
        BatchFillOptions opt;
        opt.method = o->method;
        opt.maxGapFrames = o->maxGap;
        opt.holdEnds = o->holdEnds;
        opt.fillSuspect = o->fillSuspect;
        if (!parseParams(*method, o->params, opt.params, ctx))
            return;
        auto ro = loadTrial(o->in, ctx);
        if (!ro)
            return;
        Trial& trial = ro->trial;
        if (!resolveMarkers(trial, o->markers, o->in, opt.markers, ctx))
            return;
        if (!applyDonorOverrides(trial, o->includeDonors, o->excludeDonors, o->in, ctx))
            return;
        if (!checkMarkerParams(*method, opt.params, trial, o->in, ctx))
            return;
        auto plan = planBatchFill(trial, opt);
        if (!plan) {
            reportError(ctx, plan.error(), exitCodeFor(plan.error()));
            return;
        }
        printPlan(trial, *plan, *ctx.out);
        applyPatches(trial, plan->patches);
        printSummary(*plan, *ctx.out);
        WriteOptions wo = cliWriteOptions(o->out);
        wo.force = o->force;
        if (writeTrial(trial, o->out, {}, wo, ctx))
            *ctx.out << "wrote " << o->out << "\n";
    });
}

} // namespace trajfill::cli
