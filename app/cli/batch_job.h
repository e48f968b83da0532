// SPDX-License-Identifier: GPL-3.0-or-later
// Filling one file as `fill` and `batch` both do: the fill options from the command line or a policy file, and the
// read - plan - write of one file into a FileReport that says what happened, whatever happened.
#pragma once

#include "batch_report.h"
#include "cli.h"
#include "fill_policy.h"

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace trajfill::cli {

/// A line per gap: marker, frames, what was done ("filled by pca (...)", "not filled (auto): ...").
void printFillPlan(const Trial& trial, const BatchFillResult& plan, std::ostream& out);
/// "12 gaps: 10 filled, 1 held, ...".
void printFillSummary(const BatchFillResult& plan, std::ostream& out);

/// The fill options a command takes (fill, batch).
struct FillFlags
{
    std::string method, policyFile, includeDonors, excludeDonors;
    std::vector<std::string> params;
    std::int64_t maxGap = -1; ///< -1: not given (the policy's, else no limit)
    bool holdEnds = false, fillSuspect = false;
};

/// Adds --method, --policy, --param, --max-gap, --hold-ends, --fill-suspect, --include-donors, --exclude-donors.
void addFillFlags(CLI::App* cmd, FillFlags& flags);

/// The policy the flags describe: --policy's file, else --method with --param; the other flags override the
/// policy's fields. Exactly one of --method and --policy is needed. False (exit 1) on a bad flag or policy file.
bool resolvePolicy(const FillFlags& flags, FillPolicy& policy, Context& ctx);

struct FileJob
{
    std::string input;
    std::string output; ///< the file to write
    std::string formatId; ///< the format to write; empty: from the output's extension
    const FillPolicy* policy = nullptr;
    std::string markers; ///< comma-separated labels to fill; empty: see markersOnly
    /// With no `markers`: fill only the physical markers (role marker), not model outputs, virtual points,
    /// unlabelled fragments (batch: what a pipeline recomputes after filling); false: every point (fill).
    bool markersOnly = false;
    bool dryRun = false; ///< plan only: nothing written
    bool force = false; ///< write over a symlink, FIFO or device node
    /// Donor names of the policy that a trial does not have: an error (fill, one file) or ignored (batch: the
    /// trials of a study need not all have the same markers).
    bool strictDonors = true;
    bool createFolders = false; ///< create the output's folder (batch: the study's folders below --out)
    int fillThreads = 0; ///< threads for the gaps of this file (planBatchFill)
    /// Called with the trial as read and the plan, before anything is written (fill prints the plan).
    std::function<void(const Trial&, const BatchFillResult&)> onPlan;
};

/// Reads, fills and writes one file. Never fails: what went wrong is the report's outcome ("unreadable",
/// "failed") and reason. Thread-safe: prints nothing (the reader's and writer's warnings go to the report).
FileReport runFileJob(const FileJob& job);

} // namespace trajfill::cli
