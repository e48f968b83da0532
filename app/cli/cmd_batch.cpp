// SPDX-License-Identifier: GPL-3.0-or-later
// trajfill-cli batch, batch-report
#include "batch_inputs.h"
#include "batch_job.h"
#include "batch_report.h"
#include "cli.h"
#include "cli_common.h"

#include <trajfill/io/formats.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <ostream>
#include <set>
#include <sstream>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;

namespace trajfill::cli {

namespace {

/// The format a file would be read with, from its first bytes ("" when none recognises it).
std::string sniffFormat(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    std::string head(4096, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(in.gcount()));
    const TrialFormat* f = builtinFormats().detect(std::as_bytes(std::span(head.data(), head.size())), path);
    return f ? f->id() : std::string();
}

/// The output name from the --name pattern: {stem}, {name}, {ext}, {format}.
Result<std::string> outputName(const std::string& pattern, const fs::path& input, const TrialFormat& format)
{
    const std::map<std::string, std::string> values { { "stem", input.stem().string() },
        { "name", input.filename().string() }, { "ext", format.extensions().front() }, { "format", format.id() } };
    std::string out;
    for (std::size_t i = 0; i < pattern.size(); ++i) {
        if (pattern[i] != '{') {
            out += pattern[i];
            continue;
        }
        const auto close = pattern.find('}', i);
        const std::string key = close == std::string::npos ? std::string() : pattern.substr(i + 1, close - i - 1);
        const auto it = values.find(key);
        if (it == values.end())
            return makeError(ErrorCode::InvalidArgument,
                "--name '" + pattern + "': unknown placeholder at '" + pattern.substr(i)
                    + "' (known: {stem}, {name}, {ext}, {format})");
        out += it->second;
        i = close;
    }
    if (out.empty() || fs::path(out).is_absolute())
        return makeError(ErrorCode::InvalidArgument, "--name '" + pattern + "': must give a relative file name");
    return out;
}

/// Last-modified times: is `output` at least as new as `input`?
bool upToDate(const std::string& input, const std::string& output)
{
    std::error_code e1, e2;
    const auto ti = fs::last_write_time(input, e1), to = fs::last_write_time(output, e2);
    return !e1 && !e2 && to >= ti;
}

std::string duration(double seconds)
{
    const auto s = static_cast<long>(seconds + 0.5);
    char buf[32];
    if (s >= 3600)
        std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
    else
        std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
    return buf;
}

std::string outcomeLine(const FileReport& r)
{
    std::string s = r.outcome;
    if (r.failed())
        return s + ": " + r.reason;
    if (r.gaps > 0)
        s += " (" + std::to_string(r.filled + r.held) + " of " + std::to_string(r.gaps) + " gaps"
            + (r.suspect > 0 ? ", " + std::to_string(r.suspect) + " suspect" : std::string()) + ")";
    if (!r.output.empty())
        s += " -> " + r.output;
    return s;
}

constexpr const char* kDefaultName = "{stem}-filled.{ext}";

struct BatchOpts
{
    std::vector<std::string> inputs, lists, include, exclude;
    std::string outDir, format, name = kDefaultName, shard;
    FillFlags fill;
    bool dryRun = false, resume = false, force = false, allPoints = false;
    int jobs = 0;
    std::string progress = "auto";
};

void runBatch(const BatchOpts& o, Context& ctx)
{
    FillPolicy policy;
    if (!resolvePolicy(o.fill, policy, ctx))
        return;
    if (!o.format.empty()) {
        const TrialFormat* f = builtinFormats().find(o.format);
        if (!f || !f->canWrite()) {
            std::string known;
            for (const auto& g : builtinFormats().formats())
                if (g->canWrite())
                    known += (known.empty() ? "" : ", ") + g->id();
            usageError(ctx, "--format '" + o.format + "': not a format TrajFill writes (" + known + ")");
            return;
        }
    }
    if (o.inputs.empty() && o.lists.empty()) {
        usageError(ctx, "no inputs: name files, folders or a --list file");
        return;
    }
    int shardK = 1, shardN = 1;
    if (!o.shard.empty()) {
        auto s = parseShard(o.shard);
        if (!s) {
            usageError(ctx, s.error().message);
            return;
        }
        std::tie(shardK, shardN) = *s;
    }
    auto expanded = expandInputs(o.inputs, o.lists, { o.include, o.exclude }, o.outDir);
    if (!expanded) {
        usageError(ctx, expanded.error().message);
        return;
    }
    std::vector<BatchInput> inputs =
        shardN > 1 ? selectShard(std::move(*expanded), shardK, shardN) : std::move(*expanded);
    const std::string stem =
        shardN > 1 ? "report-" + std::to_string(shardK) + "-of-" + std::to_string(shardN) : std::string("report");

    // Outputs are named before anything runs, so two inputs that would write the same file are caught first.
    struct Planned
    {
        FileJob job;
        std::string collision;
    };
    std::vector<Planned> planned(inputs.size());
    std::map<std::string, std::string> outputOwner;
    for (std::size_t i = 0; i < inputs.size(); ++i) {
        FileJob& j = planned[i].job;
        j.input = inputs[i].path;
        j.policy = &policy;
        j.dryRun = o.dryRun;
        j.force = o.force;
        j.strictDonors = false;
        j.createFolders = true;
        j.markersOnly = !o.allPoints;
        std::string formatId = o.format;
        if (formatId.empty()) {
            formatId = sniffFormat(j.input);
            const TrialFormat* f = builtinFormats().find(formatId);
            if (!f || !f->canWrite())
                formatId = "c3d";
        }
        j.formatId = formatId;
        auto pathFor = [&](const std::string& pattern) -> Result<std::string> {
            auto name = outputName(pattern, j.input, *builtinFormats().find(formatId));
            if (!name)
                return name.error();
            return (fs::path(o.outDir) / inputs[i].relativeDir / *name).lexically_normal().string();
        };
        auto path = pathFor(o.name);
        if (!path) {
            usageError(ctx, path.error().message);
            return;
        }
        // With the default name, walk.c3d and walk.csv of one folder would both write walk-filled.c3d: the
        // second one keeps its whole name instead (walk.csv-filled.c3d).
        if (outputOwner.count(*path) && o.name == kDefaultName)
            path = pathFor("{name}-filled.{ext}");
        j.output = *path;
        const auto [it, fresh] = outputOwner.emplace(j.output, j.input);
        if (!fresh)
            planned[i].collision = j.output + " is also the output of " + it->second
                + "; name outputs apart with --name (e.g. {name}-filled.{ext}) or keep folders apart";
    }

    std::map<std::string, FileReport> previous;
    if (o.resume) {
        const std::string path = o.outDir + "/" + stem + ".json";
        if (fs::exists(path)) {
            auto prev = readReportJson(path);
            if (!prev) {
                *ctx.err << "warning: " << prev.error().message << "; the files it lists are filled again\n";
            } else {
                for (auto& r : *prev)
                    previous[r.input] = std::move(r);
            }
        }
    }

    std::error_code ec;
    if (!o.dryRun && (fs::create_directories(o.outDir, ec), ec)) {
        reportError(ctx,
            makeError(ErrorCode::Io, o.outDir + ": cannot create the output folder (" + ec.message() + ")"), kFailed);
        return;
    }

    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    const unsigned workers = std::max(1u,
        std::min<unsigned>(o.jobs > 0 ? static_cast<unsigned>(o.jobs) : cores,
            static_cast<unsigned>(std::max<std::size_t>(1, planned.size()))));
    const int fillThreads = static_cast<int>(std::max(1u, cores / workers));
    const bool bar = o.progress == "bar" || (o.progress == "auto" && ::isatty(STDERR_FILENO) != 0);
    const bool lines = o.progress == "lines" || (o.progress == "auto" && !bar);

    std::vector<FileReport> reports(planned.size());
    std::vector<std::string> plans(planned.size());
    std::atomic<std::size_t> next { 0 };
    std::mutex printing;
    std::size_t done = 0;
    long gapsFilled = 0;
    const auto start = std::chrono::steady_clock::now();
    auto finished = [&](std::size_t i) {
        const std::lock_guard lock(printing);
        ++done;
        gapsFilled += reports[i].filled + reports[i].held;
        if (bar)
            *ctx.err << "\r\033[K";
        if (o.dryRun) {
            *ctx.out << reports[i].input << ": " << outcomeLine(reports[i]) << "\n" << plans[i];
        } else if (lines || reports[i].failed()) {
            *ctx.out << "[" << done << "/" << planned.size() << "] " << reports[i].input << ": "
                     << outcomeLine(reports[i]) << " (" << fmt(reports[i].seconds, 1) << " s)\n";
        }
        ctx.out->flush();
        if (bar) {
            const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            const double eta = elapsed / static_cast<double>(done) * static_cast<double>(planned.size() - done);
            const int width = 30;
            const auto filledWidth = static_cast<int>(width * done / std::max<std::size_t>(1, planned.size()));
            *ctx.err << "[" << std::string(static_cast<std::size_t>(filledWidth), '#')
                     << std::string(static_cast<std::size_t>(width - filledWidth), '.') << "] " << done << "/"
                     << planned.size() << " files, " << gapsFilled << " gaps filled, ETA " << duration(eta);
            ctx.err->flush();
        }
    };
    auto worker = [&] {
        for (std::size_t i; (i = next++) < planned.size();) {
            Planned& p = planned[i];
            if (!p.collision.empty()) {
                reports[i].input = p.job.input;
                reports[i].outcome = "failed";
                reports[i].reason = p.collision;
            } else if (o.resume && !o.dryRun && upToDate(p.job.input, p.job.output)) {
                const auto prev = previous.find(p.job.input);
                if (prev != previous.end() && prev->second.output == p.job.output && !prev->second.failed()) {
                    reports[i] = prev->second;
                } else {
                    reports[i].input = p.job.input;
                    reports[i].output = p.job.output;
                    reports[i].outcome = "up to date";
                    reports[i].reason = "the output is newer than the input (--resume)";
                }
            } else {
                p.job.fillThreads = fillThreads;
                if (o.dryRun)
                    p.job.onPlan = [&plans, i](const Trial& t, const BatchFillResult& plan) {
                        std::ostringstream s;
                        printFillPlan(t, plan, s);
                        plans[i] = s.str();
                    };
                reports[i] = runFileJob(p.job);
            }
            finished(i);
        }
    };
    std::vector<std::thread> pool;
    for (unsigned k = 1; k < workers; ++k)
        pool.emplace_back(worker);
    worker();
    for (auto& t : pool)
        t.join();
    if (bar)
        *ctx.err << "\n";

    int failed = 0, gaps = 0, filled = 0, left = 0, suspect = 0;
    for (const FileReport& r : reports) {
        failed += r.failed() ? 1 : 0;
        gaps += r.gaps;
        filled += r.filled + r.held;
        left += r.leftMissing;
        suspect += r.suspect;
    }
    *ctx.out << reports.size() << " file" << (reports.size() == 1 ? "" : "s");
    if (shardN > 1)
        *ctx.out << " (shard " << shardK << " of " << shardN << ")";
    *ctx.out << ": " << reports.size() - static_cast<std::size_t>(failed) << " done, " << failed << " failed; " << gaps
             << " gaps: " << filled << " " << (o.dryRun ? "would be " : "") << "filled, " << left << " left missing, "
             << suspect << " suspect\n";
    if (!o.dryRun) {
        if (auto st = writeReports(o.outDir, stem, reports); !st) {
            reportError(ctx, st.error(), kFailed);
            return;
        }
        *ctx.out << "report: " << o.outDir << "/" << stem << ".html (.json, .csv)\n";
    }
    if (failed > 0)
        ctx.exitCode = kSomeFilesFailed;
}

/// The report files in a folder: report*.json and *.report.json.
bool isReportName(const std::string& name)
{
    const bool json = name.size() > 5 && name.compare(name.size() - 5, 5, ".json") == 0;
    return json && (name.rfind("report", 0) == 0 || name.find(".report.json") != std::string::npos);
}

void runBatchReport(const std::vector<std::string>& dirs, std::string outDir, Context& ctx)
{
    if (outDir.empty())
        outDir = fs::is_directory(dirs.front()) ? dirs.front() : fs::path(dirs.front()).parent_path().string();
    std::error_code ec;
    const fs::path merged = fs::path(outDir) / "report.json";
    std::vector<std::string> files;
    for (const auto& d : dirs) {
        if (fs::is_regular_file(d)) {
            files.push_back(d);
            continue;
        }
        if (!fs::is_directory(d)) {
            usageError(ctx, d + ": no such folder or report file");
            return;
        }
        std::vector<std::string> found;
        for (const auto& e : fs::directory_iterator(d, ec))
            if (e.is_regular_file() && isReportName(e.path().filename().string())
                && !fs::equivalent(e.path(), merged, ec))
                found.push_back(e.path().string());
        std::sort(found.begin(), found.end());
        files.insert(files.end(), found.begin(), found.end());
    }
    if (files.empty()) {
        usageError(ctx, "no reports found (report*.json or *.report.json) in " + dirs.front());
        return;
    }
    std::vector<FileReport> all;
    std::map<std::string, std::size_t> byInput;
    for (const auto& f : files) {
        auto r = readReportJson(f);
        if (!r) {
            reportError(ctx, r.error(), kBadInput);
            return;
        }
        for (auto& fr : *r) {
            const auto [it, fresh] = byInput.emplace(fr.input, all.size());
            if (fresh) {
                all.push_back(std::move(fr));
            } else {
                *ctx.err << "warning: " << fr.input << " is in more than one report; " << f << " is kept\n";
                all[it->second] = std::move(fr);
            }
        }
    }
    if (fs::create_directories(outDir, ec), ec) {
        reportError(
            ctx, makeError(ErrorCode::Io, outDir + ": cannot create the folder (" + ec.message() + ")"), kFailed);
        return;
    }
    if (auto st = writeReports(outDir, "report", all); !st) {
        reportError(ctx, st.error(), kFailed);
        return;
    }
    const auto failed = std::count_if(all.begin(), all.end(), [](const FileReport& r) { return r.failed(); });
    *ctx.out << "merged " << files.size() << " report" << (files.size() == 1 ? "" : "s") << ": " << all.size()
             << " files, " << failed << " failed\nreport: " << outDir << "/report.html (.json, .csv)\n";
    if (failed > 0)
        ctx.exitCode = kSomeFilesFailed;
}

} // namespace

void addBatchCommands(CLI::App& app, Context& ctx)
{
    auto o = std::make_shared<BatchOpts>();
    auto* cmd = app.add_subcommand("batch",
        "Fill every trial of a study: files, folders (searched recursively, trials recognised by content) or list "
        "files; writes the filled files and report.json, report.csv and report.html into --out");
    cmd->add_option("INPUTS", o->inputs, "trial files, folders, or @LIST (a file naming one input per line)");
    cmd->add_option("--list", o->lists, "a file naming one input per line (# comments; repeatable)");
    cmd->add_option("--out", o->outDir,
           "output folder: the filled files (keeping the folders below each input "
           "folder) and the reports")
        ->required();
    cmd->add_option("--include", o->include,
        "only files whose name or path below the folder matches this glob "
        "(repeatable, e.g. '*.c3d')");
    cmd->add_option("--exclude", o->exclude, "leave out files whose name or path matches this glob (repeatable)");
    addFillFlags(cmd, o->fill);
    cmd->add_option("--format", o->format,
        "format of the filled files (c3d, trc, mokka, csv, ...); default: the input's, or c3d when it cannot be "
        "written");
    cmd->add_option("--name", o->name, "output file name pattern: {stem}, {name}, {ext}, {format}")
        ->capture_default_str();
    cmd->add_flag("--dry-run", o->dryRun, "show what would be filled and by what; write nothing");
    cmd->add_flag("--resume", o->resume, "skip files whose output is already newer than the input");
    cmd->add_option("-j,--jobs", o->jobs, "files filled at a time (default: one per core)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--shard", o->shard,
        "only the K-th of N equal shares of the inputs (K/N, 1 <= K <= N), for job arrays; the report is "
        "report-K-of-N.*, merged by batch-report");
    cmd->add_option("--progress", o->progress, "auto (a bar on a terminal, else a line per file), bar, lines, none")
        ->capture_default_str()
        ->check(CLI::IsMember({ "auto", "bar", "lines", "none" }));
    cmd->add_flag("--all-points", o->allPoints,
        "fill every point with gaps, model outputs and virtual points too (default: the physical markers only)");
    cmd->add_flag("--force", o->force, "write over outputs that are symbolic links, FIFOs or device nodes");
    cmd->callback([o, &ctx] { runBatch(*o, ctx); });

    auto dirs = std::make_shared<std::vector<std::string>>();
    auto out = std::make_shared<std::string>();
    auto* rep = app.add_subcommand("batch-report",
        "Merge batch reports (the shards of a job array, or fill --report files) into one report.json, report.csv and "
        "report.html");
    rep->add_option("DIRS", *dirs, "folders holding report*.json or *.report.json files, or report files")->required();
    rep->add_option("--out", *out, "folder of the merged report (default: the first folder)");
    rep->callback([dirs, out, &ctx] { runBatchReport(*dirs, *out, ctx); });
}

} // namespace trajfill::cli
