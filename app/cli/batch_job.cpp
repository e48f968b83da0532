// SPDX-License-Identifier: GPL-3.0-or-later
#include "batch_job.h"

#include "cli_common.h"

#include <trajfill/model/roles.h>

#include <chrono>
#include <filesystem>
#include <sstream>

namespace trajfill::cli {

void addFillFlags(CLI::App* cmd, FillFlags& f)
{
    cmd->add_option("--method", f.method, "fill method id for every gap (list them with 'trajfill-cli methods')");
    cmd->add_option("--policy", f.policyFile,
        "fill policy (JSON: a method per gap-length range, max gap, hold ends, donors, suspect gaps; see "
        "docs/batch.md); instead of --method");
    cmd->add_option("--param", f.params, "method parameter key=value (repeatable; with --method)");
    cmd->add_option("--max-gap", f.maxGap, "leave gaps longer than this many frames missing (0 = no limit)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_flag("--hold-ends", f.holdEnds, "fill gaps at the trial's start or end with the nearest valid value");
    cmd->add_option("--include-donors", f.includeDonors,
        "also use these points as donors though their role excludes them, comma-separated");
    cmd->add_option("--exclude-donors", f.excludeDonors, "never use these markers as donors, comma-separated");
    cmd->add_flag("--fill-suspect", f.fillSuspect,
        "also fill gaps whose edges look discontinuous (a label swap, a fragment of another marker); they are listed "
        "as suspect and left missing otherwise");
}

bool resolvePolicy(const FillFlags& f, FillPolicy& policy, Context& ctx)
{
    if (f.method.empty() == f.policyFile.empty())
        return usageError(ctx, "give either --method or --policy");
    if (!f.policyFile.empty()) {
        if (!f.params.empty())
            return usageError(ctx, "--param goes with --method; a policy file gives its methods' parameters");
        auto p = readFillPolicy(f.policyFile);
        if (!p)
            return usageError(ctx, p.error().message);
        policy = std::move(*p);
    } else {
        const FillMethod* method = findMethod(f.method, ctx);
        if (!method)
            return false;
        policy = {};
        policy.options.method = f.method;
        if (!parseParams(*method, f.params, policy.options.params, ctx))
            return false;
    }
    BatchFillOptions& o = policy.options;
    if (f.maxGap >= 0)
        o.maxGapFrames = f.maxGap;
    o.holdEnds = o.holdEnds || f.holdEnds;
    o.fillSuspect = o.fillSuspect || f.fillSuspect;
    for (const auto& l : splitList(f.includeDonors))
        policy.includeDonors.push_back(l);
    for (const auto& l : splitList(f.excludeDonors))
        policy.excludeDonors.push_back(l);
    return true;
}

namespace {

/// The message of the first "trajfill-cli: ..." line a helper printed, without the prefix.
std::string firstError(const std::ostringstream& err)
{
    std::string s = err.str();
    const std::string prefix = "trajfill-cli: ";
    const auto at = s.find(prefix);
    if (at != std::string::npos)
        s = s.substr(at + prefix.size());
    if (const auto nl = s.find('\n'); nl != std::string::npos)
        s = s.substr(0, nl);
    return s;
}

} // namespace

FileReport runFileJob(const FileJob& job)
{
    const auto start = std::chrono::steady_clock::now();
    FileReport report;
    report.input = job.input;
    std::ostringstream out, err;
    Context ctx;
    ctx.out = &out;
    ctx.err = &err;
    auto done = [&](FileReport& r) -> FileReport& {
        r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return r;
    };

    auto ro = loadTrial(job.input, ctx, true);
    if (!ro) {
        report.outcome = "unreadable";
        report.reason = firstError(err);
        report.exitCode = ctx.exitCode;
        return done(report);
    }
    Trial& trial = ro->trial;
    report.format = trial.source.format;
    for (const auto& w : ro->warnings)
        report.warnings.push_back(job.input + ": " + w);
    const FillPolicy& policy = *job.policy;
    for (const auto& [labels, use] : { std::pair { &policy.includeDonors, DonorUse::Always },
             std::pair { &policy.excludeDonors, DonorUse::Never } }) {
        const auto unknown = setDonorUse(trial, *labels, use);
        if (!unknown.empty() && job.strictDonors) {
            report.outcome = "failed";
            report.reason = job.input + ": no marker named '" + unknown.front() + "'";
            report.exitCode = kUsage;
            return done(report);
        }
    }
    auto failed = [&](FileReport& r) -> FileReport& {
        r.outcome = "failed";
        r.reason = firstError(err);
        r.exitCode = ctx.exitCode;
        return done(r);
    };
    BatchFillOptions options = policy.options;
    options.threads = job.fillThreads;
    if (!resolveMarkers(trial, job.markers, job.input, options.markers, ctx))
        return failed(report);
    if (job.markers.empty() && job.markersOnly) {
        for (std::size_t m = 0; m < trial.markers.size(); ++m)
            if (trial.markers[m].role == PointRole::Marker)
                options.markers.push_back(m);
    }
    // No physical marker (an analog-only or model-only file): nothing to fill, the file is still written.
    const bool noneToFill = job.markers.empty() && job.markersOnly && options.markers.empty();
    const FillMethod* method = builtinFillMethods().find(options.method);
    if (method && !checkMarkerParams(*method, options.params, trial, job.input, ctx))
        return failed(report);
    auto plan = noneToFill ? Result<BatchFillResult>(BatchFillResult {}) : planBatchFill(trial, options);
    if (!plan) {
        reportError(ctx, plan.error(), exitCodeFor(plan.error()));
        return failed(report);
    }
    describePlan(trial, *plan, report);
    if (job.onPlan)
        job.onPlan(trial, *plan);
    if (job.dryRun) {
        if (report.gaps > 0)
            report.outcome = "would fill";
        return done(report);
    }
    applyPatches(trial, plan->patches);

    std::error_code ec;
    const std::filesystem::path outPath(job.output);
    if (std::filesystem::equivalent(outPath, job.input, ec)) {
        reportError(ctx,
            makeError(ErrorCode::InvalidArgument,
                job.output + ": is the input file; TrajFill does not write over the trial it reads"),
            kUsage);
        return failed(report);
    }
    if (job.createFolders && outPath.has_parent_path())
        std::filesystem::create_directories(outPath.parent_path(), ec);
    WriteOptions wo = cliWriteOptions(job.output, job.formatId);
    wo.force = job.force;
    if (!writeTrial(trial, job.output, job.formatId, wo, ctx))
        return failed(report);
    // The writer's warnings ("warning: PATH: ...") are the file's too.
    std::istringstream said(err.str());
    for (std::string line; std::getline(said, line);)
        if (line.rfind("warning: ", 0) == 0)
            report.warnings.push_back(line.substr(9));
    report.output = job.output;
    return done(report);
}

} // namespace trajfill::cli
