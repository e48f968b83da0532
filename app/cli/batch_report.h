// SPDX-License-Identifier: GPL-3.0-or-later
// What happened to each file of a batch (trajfill-cli batch, fill --report, batch-report): the report's model
// and its three forms, report.json (read back by batch-report and --resume), report.csv (one row per gap) and
// report.html (a summary page a person reads).
#pragma once

#include <trajfill/fill/batch.h>
#include <trajfill/model/trial.h>
#include <trajfill/util/result.h>

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace trajfill::cli {

/// One gap of a file, in the file's own frame numbering.
struct GapRow
{
    std::string marker;
    std::int64_t first = 0, last = 0; ///< file frame numbers, inclusive
    std::string method; ///< the method that filled it (auto: the winner), or the one that was asked
    std::optional<double> estimatedErrorMm; ///< auto's error on its test gaps
    std::optional<double> estimatedErrorSdMm;
    int estimateTests = 0;
    std::string outcome; ///< toString(GapFillStatus): "filled", "held", "refused", "too long", ...
    std::string message;
    std::int64_t frames() const { return last - first + 1; }
};

/// What happened to one input file.
struct FileReport
{
    std::string input;
    std::string output; ///< empty when nothing was (or would be) written
    std::string format; ///< the input's format id
    /// "filled" (every gap filled or held), "partly filled" (some left missing, see the rows), "nothing to fill",
    /// "would fill" (--dry-run), "up to date" (--resume: the output is newer than the input), "unreadable" (the
    /// reason says why), "failed" (read but not written: the reason says why).
    std::string outcome;
    std::string reason;
    std::int64_t frames = 0;
    std::int64_t markers = 0; ///< physical markers (role marker)
    double rate = 0.0;
    double missingBeforePercent = 0.0; ///< of the physical markers' samples
    double missingAfterPercent = 0.0;
    int gaps = 0, filled = 0, held = 0, leftMissing = 0, suspect = 0;
    double seconds = 0.0;
    std::vector<std::string> warnings; ///< the reader's and the writer's, each "FILE: what"
    std::vector<GapRow> gapRows;
    /// Not in the report files: the exit status of `fill` for this outcome (0, or cli::Exit's 1, 2, 3).
    int exitCode = 0;
    bool failed() const { return outcome == "unreadable" || outcome == "failed"; }
};

/// Percent of the physical markers' samples that are missing (0 for a trial without markers or frames).
double missingPercent(const Trial& trial);

/// Fills a report's counts and rows from a batch plan of `trial` (as read, before the patches are applied).
void describePlan(const Trial& trial, const BatchFillResult& plan, FileReport& report);

/// The report file: {"trajfill_batch_report": 1, "files": [...]}.
void writeReportJson(std::ostream& out, const std::vector<FileReport>& files);
/// Reads a report written by writeReportJson; errors name the file and what is wrong.
Result<std::vector<FileReport>> readReportJson(const std::string& path);
/// One row per gap (file,marker,first,last,frames,method,estimated_error_mm,outcome,message); a file without
/// gap rows (unreadable, nothing to fill) has one row with an empty marker and the file's outcome and reason.
void writeReportCsv(std::ostream& out, const std::vector<FileReport>& files);
/// A self-contained HTML page: totals, a row per file with its missing percentage before and after, and the worst
/// gaps of the study (the longest left missing, the largest estimated errors).
void writeReportHtml(std::ostream& out, const std::vector<FileReport>& files);

/// Writes DIR/<stem>.json, .csv and .html, each atomically. `stem` is "report" (or "report-2-of-8" for a shard).
Status writeReports(const std::string& dir, const std::string& stem, const std::vector<FileReport>& files);

} // namespace trajfill::cli
