// SPDX-License-Identifier: GPL-3.0-or-later
// trajfill-cli fill
#include "batch_job.h"
#include "cli.h"
#include "cli_common.h"

#include <trajfill/fill/batch.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <iomanip>
#include <memory>
#include <ostream>
#include <span>
#include <sstream>

namespace trajfill::cli {

void printFillPlan(const Trial& trial, const BatchFillResult& plan, std::ostream& out)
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

void printFillSummary(const BatchFillResult& plan, std::ostream& out)
{
    out << plan.gaps.size() << " gaps: " << plan.filled << " filled, " << plan.held << " held, " << plan.refused
        << " refused, " << plan.tooLong << " too long, " << plan.atEdge << " at the trial's start or end, "
        << plan.neverSeen << " never seen, " << plan.suspect << " suspect (not filled)";
    if (plan.suspectFilled > 0)
        out << "; " << plan.suspectFilled << " suspect filled as asked";
    out << "\n";
}

void addFillCommand(CLI::App& app, Context& ctx)
{
    auto* cmd = app.add_subcommand("fill", "Fill the gaps of a trial with one method or a policy and write the result");
    struct Opts
    {
        std::string in, out, markers, report;
        FillFlags fill;
        bool force = false;
    };
    auto o = std::make_shared<Opts>();
    cmd->add_option("IN", o->in, "input trial")->required();
    cmd->add_option("OUT", o->out, "output file; its extension chooses the format (.c3d, .trc, .txt, .csv)")
        ->required();
    addFillFlags(cmd, o->fill);
    cmd->add_option("--markers", o->markers, "only these markers, comma-separated (default: all)");
    cmd->add_option("--report", o->report,
        "also write what happened to each gap as a batch report (JSON; 'trajfill-cli batch-report' merges them), "
        "also when the input cannot be read");
    cmd->add_flag("--force", o->force,
        "write even when OUT is a symbolic link (to the file it names), a FIFO or a device node; refused otherwise");
    cmd->callback([o, &ctx] {
        if (!checkOutputFormat(o->out, {}, ctx))
            return;
        FillPolicy policy;
        if (!resolvePolicy(o->fill, policy, ctx))
            return;
        FileJob job;
        job.input = o->in;
        job.output = o->out;
        job.policy = &policy;
        job.markers = o->markers;
        job.force = o->force;
        job.onPlan = [&](const Trial& trial, const BatchFillResult& plan) {
            printFillPlan(trial, plan, *ctx.out);
            printFillSummary(plan, *ctx.out);
        };
        FileReport r = runFileJob(job);
        for (const auto& w : r.warnings)
            *ctx.err << "warning: " << w << "\n";
        if (r.failed()) {
            *ctx.err << "trajfill-cli: " << r.reason << "\n";
            ctx.exitCode = r.exitCode != kOk ? r.exitCode : kFailed;
        } else {
            *ctx.out << "wrote " << o->out << "\n";
        }
        if (!o->report.empty()) {
            std::ostringstream s;
            writeReportJson(s, { r });
            const std::string text = s.str();
            if (auto st = writeFileAtomic(o->report, std::as_bytes(std::span(text.data(), text.size()))); !st)
                reportError(ctx, st.error(), kFailed);
        }
    });
}

} // namespace trajfill::cli
