// SPDX-License-Identifier: GPL-3.0-or-later
#include "batch_report.h"

#include "cli_common.h"
#include "json.h"

#include <trajfill/fill/donors.h>
#include <trajfill/io/formats.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

namespace trajfill::cli {

double missingPercent(const Trial& trial)
{
    std::size_t total = 0, missing = 0;
    for (const std::size_t m : physicalMarkers(trial)) {
        const Trajectory& t = trial.markers[m].traj;
        total += t.frameCount();
        missing += t.frameCount() - t.validCount();
    }
    return total == 0 ? 0.0 : 100.0 * static_cast<double>(missing) / static_cast<double>(total);
}

void describePlan(const Trial& trial, const BatchFillResult& plan, FileReport& report)
{
    report.frames = static_cast<std::int64_t>(trial.frameCount());
    report.markers = static_cast<std::int64_t>(physicalMarkers(trial).size());
    report.rate = trial.frameRate;
    report.missingBeforePercent = missingPercent(trial);
    report.gaps = static_cast<int>(plan.gaps.size());
    report.filled = plan.filled;
    report.held = plan.held;
    report.suspect = plan.suspect;
    report.leftMissing = plan.refused + plan.tooLong + plan.atEdge + plan.neverSeen;
    report.gapRows.clear();
    std::size_t filledSamples = 0, physicalSamples = 0;
    const auto physical = physicalMarkers(trial);
    for (const std::size_t m : physical)
        physicalSamples += trial.markers[m].traj.frameCount();
    for (const GapFillResult& g : plan.gaps) {
        GapRow row;
        row.marker = g.markerLabel;
        row.first = trial.toFileFrame(g.range.begin);
        row.last = trial.toFileFrame(g.range.end - 1);
        row.method = g.method;
        if (g.estimate) {
            row.estimatedErrorMm = g.estimate->meanMm;
            row.estimatedErrorSdMm = g.estimate->sdMm;
            row.estimateTests = g.estimate->tests;
        }
        row.outcome = toString(g.status);
        row.message = g.message;
        report.gapRows.push_back(std::move(row));
        if ((g.status == GapFillStatus::Filled || g.status == GapFillStatus::Held)
            && std::find(physical.begin(), physical.end(), g.marker) != physical.end())
            filledSamples += static_cast<std::size_t>(g.range.size());
    }
    report.missingAfterPercent = physicalSamples == 0
        ? 0.0
        : std::max(0.0,
            report.missingBeforePercent
                - 100.0 * static_cast<double>(filledSamples) / static_cast<double>(physicalSamples));
    if (report.gaps == 0)
        report.outcome = "nothing to fill";
    else if (report.leftMissing == 0 && report.suspect == 0)
        report.outcome = "filled";
    else
        report.outcome = "partly filled";
}

// ---- JSON ----------------------------------------------------------------------------------------------------

void writeReportJson(std::ostream& out, const std::vector<FileReport>& files)
{
    JsonWriter j(out);
    j.beginObject().key("trajfill_batch_report").integer(1).key("files").beginArray();
    for (const FileReport& f : files) {
        out << "\n";
        j.beginObject();
        j.key("input").str(f.input).key("output").str(f.output).key("format").str(f.format);
        j.key("outcome").str(f.outcome).key("reason").str(f.reason);
        j.key("frames").integer(f.frames).key("markers").integer(f.markers).key("rate").num(f.rate);
        j.key("missing_before_percent").num(f.missingBeforePercent);
        j.key("missing_after_percent").num(f.missingAfterPercent);
        j.key("gaps").integer(f.gaps).key("filled").integer(f.filled).key("held").integer(f.held);
        j.key("left_missing").integer(f.leftMissing).key("suspect").integer(f.suspect);
        j.key("seconds").num(f.seconds);
        j.key("warnings").beginArray();
        for (const auto& w : f.warnings)
            j.str(w);
        j.endArray();
        j.key("gap_rows").beginArray();
        for (const GapRow& g : f.gapRows) {
            j.beginObject();
            j.key("marker").str(g.marker).key("first").integer(g.first).key("last").integer(g.last);
            j.key("method").str(g.method);
            j.key("estimated_error_mm");
            if (g.estimatedErrorMm)
                j.num(*g.estimatedErrorMm);
            else
                j.null();
            j.key("estimated_error_sd_mm");
            if (g.estimatedErrorSdMm)
                j.num(*g.estimatedErrorSdMm);
            else
                j.null();
            j.key("estimate_tests").integer(g.estimateTests);
            j.key("outcome").str(g.outcome).key("message").str(g.message);
            j.endObject();
        }
        j.endArray();
        j.endObject();
    }
    j.endArray().endObject();
    out << "\n";
}

namespace {

using nlohmann::json;

/// Reads field `key` of `o` into `v` when present; a field of the wrong type is an error.
template <typename T>
bool get(const json& o, const char* key, T& v, std::string& error)
{
    const auto it = o.find(key);
    if (it == o.end() || it->is_null())
        return true;
    try {
        v = it->get<T>();
        return true;
    } catch (const json::exception&) {
        error = std::string("field '") + key + "' has the wrong type";
        return false;
    }
}

} // namespace

Result<std::vector<FileReport>> readReportJson(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return makeError(ErrorCode::Io, path + ": cannot be opened");
    json doc;
    try {
        doc = json::parse(in);
    } catch (const json::parse_error& e) {
        return makeError(ErrorCode::Malformed, path + ": not valid JSON (" + e.what() + ")");
    }
    if (!doc.is_object() || !doc.contains("trajfill_batch_report") || !doc.contains("files")
        || !doc["files"].is_array())
        return makeError(ErrorCode::Malformed,
            path + ": not a TrajFill batch report (no \"trajfill_batch_report\" and \"files\" fields)");
    std::vector<FileReport> files;
    std::string error;
    std::size_t index = 0;
    for (const json& f : doc["files"]) {
        ++index;
        auto fail = [&](const std::string& what) {
            return makeError(ErrorCode::Malformed, path + ": file entry " + std::to_string(index) + ": " + what);
        };
        if (!f.is_object())
            return fail("not an object");
        FileReport r;
        if (!get(f, "input", r.input, error) || !get(f, "output", r.output, error) || !get(f, "format", r.format, error)
            || !get(f, "outcome", r.outcome, error) || !get(f, "reason", r.reason, error)
            || !get(f, "frames", r.frames, error) || !get(f, "markers", r.markers, error)
            || !get(f, "rate", r.rate, error) || !get(f, "missing_before_percent", r.missingBeforePercent, error)
            || !get(f, "missing_after_percent", r.missingAfterPercent, error) || !get(f, "gaps", r.gaps, error)
            || !get(f, "filled", r.filled, error) || !get(f, "held", r.held, error)
            || !get(f, "left_missing", r.leftMissing, error) || !get(f, "suspect", r.suspect, error)
            || !get(f, "seconds", r.seconds, error) || !get(f, "warnings", r.warnings, error))
            return fail(error);
        if (r.input.empty() || r.outcome.empty())
            return fail("no input or outcome");
        if (const auto rows = f.find("gap_rows"); rows != f.end() && rows->is_array()) {
            for (const json& g : *rows) {
                if (!g.is_object())
                    return fail("a gap row is not an object");
                GapRow row;
                double est = 0.0, sd = 0.0;
                const bool hasEst = g.contains("estimated_error_mm") && !g["estimated_error_mm"].is_null();
                const bool hasSd = g.contains("estimated_error_sd_mm") && !g["estimated_error_sd_mm"].is_null();
                if (!get(g, "marker", row.marker, error) || !get(g, "first", row.first, error)
                    || !get(g, "last", row.last, error) || !get(g, "method", row.method, error)
                    || !get(g, "estimated_error_mm", est, error) || !get(g, "estimated_error_sd_mm", sd, error)
                    || !get(g, "estimate_tests", row.estimateTests, error) || !get(g, "outcome", row.outcome, error)
                    || !get(g, "message", row.message, error))
                    return fail(error);
                if (hasEst)
                    row.estimatedErrorMm = est;
                if (hasSd)
                    row.estimatedErrorSdMm = sd;
                r.gapRows.push_back(std::move(row));
            }
        }
        files.push_back(std::move(r));
    }
    return files;
}

// ---- CSV -----------------------------------------------------------------------------------------------------

namespace {

std::string csvField(const std::string& s)
{
    if (s.find_first_of(",\"\n\r") == std::string::npos)
        return s;
    std::string q = "\"";
    for (const char c : s)
        q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

} // namespace

void writeReportCsv(std::ostream& out, const std::vector<FileReport>& files)
{
    out << "file,marker,first,last,frames,method,estimated_error_mm,outcome,message\n";
    for (const FileReport& f : files) {
        if (f.gapRows.empty()) {
            out << csvField(f.input) << ",,,,,,"
                << "," << csvField(f.outcome) << "," << csvField(f.reason) << "\n";
            continue;
        }
        for (const GapRow& g : f.gapRows)
            out << csvField(f.input) << "," << csvField(g.marker) << "," << g.first << "," << g.last << ","
                << g.frames() << "," << csvField(g.method) << ","
                << (g.estimatedErrorMm ? fmt(*g.estimatedErrorMm, 2) : std::string()) << "," << csvField(g.outcome)
                << "," << csvField(g.message) << "\n";
    }
}

// ---- HTML ----------------------------------------------------------------------------------------------------

namespace {

std::string html(const std::string& s)
{
    std::string o;
    for (const char c : s) {
        switch (c) {
        case '&': o += "&amp;"; break;
        case '<': o += "&lt;"; break;
        case '>': o += "&gt;"; break;
        case '"': o += "&quot;"; break;
        case '\'': o += "&#39;"; break;
        default:
            // Control characters (from labels in damaged files) would make the page invalid.
            if (static_cast<unsigned char>(c) < 0x20 && c != '\t')
                o += "&#xFFFD;";
            else
                o += c;
        }
    }
    return o;
}

struct WorstGap
{
    const FileReport* file;
    const GapRow* gap;
};

void worstGapsTable(std::ostream& out, std::vector<WorstGap> rows, const char* title, std::size_t limit)
{
    if (rows.empty())
        return;
    if (rows.size() > limit)
        rows.resize(limit);
    out << "<h2>" << title << "</h2>\n<table>\n<tr><th>File</th><th>Marker</th><th>Frames</th><th>Length</th>"
        << "<th>Method</th><th>Estimated error (mm)</th><th>Outcome</th><th>Note</th></tr>\n";
    for (const WorstGap& w : rows) {
        const GapRow& g = *w.gap;
        out << "<tr><td>" << html(w.file->input) << "</td><td>" << html(g.marker) << "</td><td>" << g.first << "-"
            << g.last << "</td><td class=n>" << g.frames() << "</td><td>" << html(g.method) << "</td><td class=n>"
            << (g.estimatedErrorMm ? fmt(*g.estimatedErrorMm, 2)
                           + (g.estimatedErrorSdMm ? " &plusmn; " + fmt(*g.estimatedErrorSdMm, 2) : std::string())
                                   : std::string("-"))
            << "</td><td>" << html(g.outcome) << "</td><td>" << html(g.message) << "</td></tr>\n";
    }
    out << "</table>\n";
}

} // namespace

void writeReportHtml(std::ostream& out, const std::vector<FileReport>& files)
{
    std::map<std::string, int> outcomes;
    long gaps = 0, filled = 0, held = 0, left = 0, suspect = 0;
    for (const FileReport& f : files) {
        ++outcomes[f.outcome];
        gaps += f.gaps;
        filled += f.filled;
        held += f.held;
        left += f.leftMissing;
        suspect += f.suspect;
    }
    out << "<!DOCTYPE html>\n<html lang=en>\n<head>\n<meta charset=utf-8>\n<title>TrajFill batch report</title>\n"
        << "<style>\nbody{font-family:sans-serif;margin:1.5em;color:#222}\n"
        << "table{border-collapse:collapse;margin-bottom:1.5em}\n"
        << "th,td{border:1px solid #ccc;padding:3px 7px;text-align:left;vertical-align:top}\n"
        << "th{background:#eee}\ntd.n{text-align:right;font-variant-numeric:tabular-nums}\n"
        << "tr.bad td{background:#fde8e8}\ntr.part td{background:#fff6dd}\n"
        << ".bar{display:inline-block;height:0.8em;background:#c33;vertical-align:middle}\n"
        << ".bar.after{background:#393}\n</style>\n</head>\n<body>\n<h1>TrajFill batch report</h1>\n";
    out << "<p>" << files.size() << " file" << (files.size() == 1 ? "" : "s") << ":";
    bool firstOutcome = true;
    for (const auto& [name, n] : outcomes) {
        out << (firstOutcome ? " " : ", ") << n << " " << html(name);
        firstOutcome = false;
    }
    out << ". " << gaps << " gaps: " << filled << " filled, " << held << " held at the trial's ends, " << left
        << " left missing, " << suspect << " suspect (left missing).</p>\n";

    out << "<h2>Files</h2>\n<table>\n<tr><th>File</th><th>Outcome</th><th>Frames</th><th>Markers</th>"
        << "<th>Missing before (%)</th><th>Missing after (%)</th><th>Gaps</th><th>Filled</th><th>Left missing</th>"
        << "<th>Suspect</th><th>Reason / output</th></tr>\n";
    for (const FileReport& f : files) {
        const char* cls = f.failed() ? " class=bad" : f.outcome == "partly filled" ? " class=part" : "";
        auto bar = [&](double pct, const char* extra) {
            const double w = std::clamp(pct, 0.0, 100.0);
            return fmt(pct, 2) + " <span class=\"bar" + std::string(extra)
                + "\" style=\"width:" + fmt(std::max(w, pct > 0 ? 0.5 : 0.0), 1) + "px\"></span>";
        };
        out << "<tr" << cls << "><td>" << html(f.input) << "</td><td>" << html(f.outcome) << "</td>";
        if (f.failed() || f.outcome == "up to date") {
            out << "<td colspan=8></td>";
        } else {
            out << "<td class=n>" << f.frames << "</td><td class=n>" << f.markers << "</td><td class=n>"
                << bar(f.missingBeforePercent, "") << "</td><td class=n>" << bar(f.missingAfterPercent, " after")
                << "</td><td class=n>" << f.gaps << "</td><td class=n>" << f.filled + f.held << "</td><td class=n>"
                << f.leftMissing << "</td><td class=n>" << f.suspect << "</td>";
        }
        out << "<td>" << html(f.reason.empty() ? f.output : f.reason) << "</td></tr>\n";
    }
    out << "</table>\n";

    std::vector<WorstGap> missing, uncertain;
    for (const FileReport& f : files)
        for (const GapRow& g : f.gapRows) {
            if (g.outcome != "filled" && g.outcome != "held")
                missing.push_back({ &f, &g });
            else if (g.estimatedErrorMm)
                uncertain.push_back({ &f, &g });
        }
    std::stable_sort(missing.begin(), missing.end(),
        [](const WorstGap& a, const WorstGap& b) { return a.gap->frames() > b.gap->frames(); });
    std::stable_sort(uncertain.begin(), uncertain.end(),
        [](const WorstGap& a, const WorstGap& b) { return *a.gap->estimatedErrorMm > *b.gap->estimatedErrorMm; });
    worstGapsTable(out, missing, "Gaps left missing, longest first", 25);
    worstGapsTable(out, uncertain, "Filled gaps with the largest estimated error", 25);
    out << "<p>Written by TrajFill. Per-gap rows of every file: report.csv; machine-readable: report.json.</p>\n"
        << "</body>\n</html>\n";
}

Status writeReports(const std::string& dir, const std::string& stem, const std::vector<FileReport>& files)
{
    auto one = [&](const std::string& ext, void (*write)(std::ostream&, const std::vector<FileReport>&)) {
        std::ostringstream s;
        write(s, files);
        const std::string text = s.str();
        return writeFileAtomic(dir + "/" + stem + ext, std::as_bytes(std::span(text.data(), text.size())));
    };
    if (auto st = one(".json", writeReportJson); !st)
        return st;
    if (auto st = one(".csv", writeReportCsv); !st)
        return st;
    return one(".html", writeReportHtml);
}

} // namespace trajfill::cli
