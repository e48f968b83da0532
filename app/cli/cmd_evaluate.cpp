// SPDX-License-Identifier: GPL-3.0-or-later
// trajfill-cli evaluate
#include "cli.h"
#include "cli_common.h"
#include "eval_report.h"

#include <trajfill/eval/evaluation.h>
#include <trajfill/fill/donors.h>
#include <trajfill/model/roles.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdlib>
#include <memory>
#include <ostream>

namespace trajfill::cli {

namespace {

/// "lagrange:degree=3:stride=2" -> method with parameters.
bool parseMethodSpec(const std::string& spec, EvalMethod& out, Context& ctx)
{
    auto parts = splitList(spec, ':');
    if (parts.empty())
        return usageError(ctx, "empty method in --methods");
    const FillMethod* m = findMethod(parts[0], ctx);
    if (!m)
        return false;
    out.id = parts[0];
    // Lists inside a --methods item use '+' ("rigid-body:donors=LASI+RASI+LPSI"), since ',' separates methods.
    std::vector<std::string> items(parts.begin() + 1, parts.end());
    for (auto& item : items)
        std::replace(item.begin(), item.end(), '+', ',');
    return parseParams(*m, items, out.params, ctx);
}

} // namespace

void addEvaluateCommand(CLI::App& app, Context& ctx)
{
    auto* cmd = app.add_subcommand(
        "evaluate", "Punch gaps into complete stretches and measure every method against the removed samples");
    struct Opts
    {
        std::string file, markers, lengths = "5,10,20,50", methods, csv, includeDonors, excludeDonors;
        int gaps = 50;
        int simultaneous = 1;
        std::uint64_t seed = 1;
    };
    auto o = std::make_shared<Opts>();
    cmd->add_option("FILE", o->file, "trial with complete stretches to punch")->required();
    cmd->add_option("--markers", o->markers, "markers to punch, comma-separated (default: every physical marker)");
    cmd->add_option("--gap-lengths", o->lengths, "gap lengths in frames, comma-separated (default 5,10,20,50)");
    cmd->add_option("--gaps-per-length", o->gaps, "punched gaps per marker and length (default 50)")
        ->check(CLI::Range(1, 100000));
    cmd->add_option("--seed", o->seed, "random seed of the gap positions (default 1)")->check(seedValidator());
    cmd->add_option("--simultaneous", o->simultaneous,
           "markers missing at once: each gap also blanks the K-1 physical markers nearest to the target over the same "
           "frames (Gloersen & Federolf 2016; default 1 = the target only)")
        ->check(CLI::Range(1, 1000));
    cmd->add_option("--methods", o->methods,
        "methods, comma-separated; parameters as id:key=value, e.g. lagrange:degree=3 or "
        "rigid-body:donors=LASI+RASI+LPSI (default: every method but auto)");
    cmd->add_option("--include-donors", o->includeDonors,
        "also use these points as donors though their role excludes them, comma-separated");
    cmd->add_option("--exclude-donors", o->excludeDonors, "never use these markers as donors, comma-separated");
    cmd->add_option("--csv", o->csv, "also write the statistics as CSV");
    cmd->callback([o, &ctx] {
        EvalConfig cfg;
        cfg.keepGapDetails = false; // the table and CSV need only the statistics
        cfg.gapsPerLength = o->gaps;
        cfg.seed = o->seed;
        cfg.simultaneous = o->simultaneous;
        for (const auto& l : splitList(o->lengths)) {
            char* end = nullptr;
            const long long v = std::strtoll(l.c_str(), &end, 10);
            if (*end != '\0' || v < 1) {
                usageError(ctx, "gap length '" + l + "' is not a positive whole number of frames");
                return;
            }
            cfg.gapLengths.push_back(v);
        }
        if (cfg.gapLengths.empty()) {
            usageError(ctx, "no gap lengths given");
            return;
        }
        if (o->methods.empty()) {
            for (const auto& id : builtinFillMethods().ids())
                if (id != "auto" && id != "lagrange")
                    cfg.methods.push_back({ id, {}, "" });
        } else {
            for (const auto& spec : splitList(o->methods)) {
                EvalMethod m;
                if (!parseMethodSpec(spec, m, ctx))
                    return;
                cfg.methods.push_back(std::move(m));
            }
        }
        auto ro = loadTrial(o->file, ctx);
        if (!ro)
            return;
        Trial* trial = &ro->trial;
        if (!applyDonorOverrides(*trial, o->includeDonors, o->excludeDonors, o->file, ctx))
            return;
        if (o->markers.empty()) {
            cfg.markers = physicalMarkers(*trial);
            if (cfg.markers.empty()) {
                usageError(ctx, o->file + ": has no markers to evaluate");
                return;
            }
        } else if (!resolveMarkers(*trial, o->markers, o->file, cfg.markers, ctx))
            return;
        for (const auto& m : cfg.methods)
            if (!checkMarkerParams(*builtinFillMethods().find(m.id), m.params, *trial, o->file, ctx))
                return;
        const auto frames = static_cast<std::int64_t>(trial->frameCount());
        for (const auto l : cfg.gapLengths)
            if (l > frames) {
                usageError(ctx,
                    o->file + ": gap length " + std::to_string(l) + " is longer than the trial's "
                        + std::to_string(frames) + " frames");
                return;
            }
        auto r = evaluateFillMethods(*trial, cfg);
        if (!r) {
            reportError(ctx, r.error(), exitCodeFor(r.error()));
            return;
        }
        *ctx.out << describeConfig(*trial, *r);
        printTable(*trial, *r, *ctx.out);
        if (!o->csv.empty())
            writeCsv(*r, o->csv, ctx);
    });
}

} // namespace trajfill::cli
