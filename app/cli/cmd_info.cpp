// SPDX-License-Identifier: GPL-3.0-or-later
// trajfill-cli info | gaps | convert
#include "cli.h"
#include "cli_common.h"
#include "json.h"

#include <trajfill/fill/donors.h>
#include <trajfill/fill/suspect.h>
#include <trajfill/gaps/gaps.h>
#include <trajfill/io/formats.h>
#include <trajfill/model/roles.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <iomanip>
#include <map>
#include <memory>
#include <ostream>

namespace trajfill::cli {

namespace {

std::string storageText(const Trial& t)
{
    if (t.c3d)
        return t.c3d->processorName() + (t.c3d->floatStorage ? " float" : " int16");
    return t.source.detail;
}

void printInfo(const ReadOutcome& ro, bool json, Context& ctx)
{
    const Trial& t = ro.trial;
    const auto summaries = summarizeGaps(t);
    std::ostream& out = *ctx.out;
    const auto frames = static_cast<std::int64_t>(t.frameCount());
    if (json) {
        JsonWriter j(out);
        j.beginObject();
        j.key("file").str(t.source.path);
        j.key("format").str(t.source.format);
        if (t.c3d) {
            j.key("processor").str(t.c3d->processorName());
            j.key("storage").str(t.c3d->floatStorage ? "float" : "int16");
            j.key("point_scale").num(t.c3d->pointScale);
        } else {
            j.key("processor").null();
            j.key("storage").null();
            j.key("point_scale").null();
        }
        j.key("frame_rate").num(t.frameRate);
        j.key("first_frame").integer(t.firstFrame);
        j.key("last_frame").integer(t.firstFrame + frames - 1);
        j.key("frames").integer(frames);
        j.key("units").str(t.units);
        j.key("analog").beginObject();
        j.key("channels").integer(static_cast<std::int64_t>(t.analog.channelCount()));
        j.key("rate").num(t.analog.rate);
        j.key("samples_per_frame").integer(t.analog.samplesPerFrame);
        j.key("labels").beginArray();
        for (const auto& l : t.analog.labels)
            j.str(l);
        j.endArray();
        j.endObject();
        j.key("events").beginArray();
        for (const auto& e : t.events) {
            j.beginObject();
            j.key("label").str(e.label);
            j.key("context").str(e.context);
            j.key("subject").str(e.subject);
            j.key("time").num(e.time);
            j.endObject();
        }
        j.endArray();
        j.key("markers").beginArray();
        for (std::size_t m = 0; m < t.markers.size(); ++m) {
            const auto& s = summaries[m];
            j.beginObject();
            j.key("label").str(t.markers[m].label);
            j.key("description").str(t.markers[m].description);
            j.key("missing").integer(static_cast<std::int64_t>(s.missing));
            j.key("missing_percent").num(s.missingPercent());
            j.key("gaps").integer(static_cast<std::int64_t>(s.gapCount));
            j.key("longest_gap").integer(s.longestGap);
            j.key("never_seen").boolean(s.neverSeen);
            j.key("role").str(toString(t.markers[m].role));
            j.endObject();
        }
        j.endArray();
        j.key("warnings").beginArray();
        for (const auto& w : ro.warnings)
            j.str(w);
        j.endArray();
        j.endObject();
        out << "\n";
        return;
    }
    out << "File:          " << t.source.path << "\n";
    out << "Format:        " << t.source.format;
    if (const auto st = storageText(t); !st.empty())
        out << " (" << st << ")";
    out << "\n";
    out << "Frame rate:    " << fmt(t.frameRate, 3) << " Hz\n";
    out << "Frames:        " << frames << " (first " << t.firstFrame << ", last " << t.firstFrame + frames - 1 << ")\n";
    if (t.frameRate > 0)
        out << "Duration:      " << fmt(static_cast<double>(frames) / t.frameRate, 3) << " s\n";
    out << "Units:         " << t.units << "\n";
    out << "Analog:        " << t.analog.channelCount() << " channels";
    if (t.analog.channelCount())
        out << " at " << fmt(t.analog.rate, 1) << " Hz (" << t.analog.samplesPerFrame << " per frame)";
    out << "\n";
    out << "Events:        " << t.events.size() << "\n";
    std::vector<Event> events = t.events;
    std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) { return a.time < b.time; });
    for (const auto& e : events)
        out << "  " << fmt(e.time, 3) << " s  " << (e.context.empty() ? "" : e.context + " ") << e.label << "\n";
    std::size_t withGaps = 0, never = 0;
    for (const auto& s : summaries) {
        withGaps += s.gapCount > 0 && !s.neverSeen;
        never += s.neverSeen;
    }
    out << "Markers:       " << t.markers.size() << " (" << withGaps << " with gaps, " << never << " never seen)\n";
    if (!t.markers.empty()) {
        std::size_t w = 6;
        for (const auto& m : t.markers)
            w = std::max(w, m.label.size());
        out << "\n  " << std::left << std::setw(static_cast<int>(w)) << "label" << std::right << std::setw(9)
            << "missing" << std::setw(9) << "%" << std::setw(7) << "gaps" << std::setw(9) << "longest"
            << "  role\n";
        for (std::size_t m = 0; m < t.markers.size(); ++m) {
            const auto& s = summaries[m];
            out << "  " << std::left << std::setw(static_cast<int>(w)) << t.markers[m].label << std::right
                << std::setw(9) << s.missing << std::setw(9) << fmt(s.missingPercent(), 1) << std::setw(7) << s.gapCount
                << std::setw(9) << s.longestGap << "  " << toString(t.markers[m].role)
                << (s.neverSeen ? ", never seen" : "") << "\n";
        }
    }
}

void printGaps(const Trial& t, const std::string& marker, bool json, Context& ctx)
{
    std::ostream& out = *ctx.out;
    std::vector<Gap> gaps;
    if (marker.empty()) {
        gaps = findGaps(t);
    } else {
        const int m = t.findMarker(marker);
        if (m < 0) {
            usageError(ctx, t.source.path + ": no marker named '" + marker + "'");
            return;
        }
        gaps = findGaps(t.markers[static_cast<std::size_t>(m)].traj, static_cast<std::size_t>(m));
    }
    // Interior gaps whose edges look discontinuous (trajfill/fill/suspect.h); fill leaves them.
    SuspectOptions so;
    so.partners = physicalMarkers(t);
    std::vector<std::string> suspect(gaps.size());
    for (std::size_t i = 0; i < gaps.size(); ++i)
        if (gaps[i].interior())
            if (auto sg = checkGapEdges(t, gaps[i].marker, gaps[i].range, so))
                suspect[i] = sg->reason;
    if (json) {
        JsonWriter j(out);
        j.beginObject();
        j.key("file").str(t.source.path);
        j.key("frame_rate").num(t.frameRate);
        j.key("first_frame").integer(t.firstFrame);
        j.key("gaps").beginArray();
        for (std::size_t i = 0; i < gaps.size(); ++i) {
            const Gap& g = gaps[i];
            j.beginObject();
            j.key("marker").str(t.markers[g.marker].label);
            j.key("first").integer(t.toFileFrame(g.range.begin));
            j.key("last").integer(t.toFileFrame(g.range.end - 1));
            j.key("frames").integer(g.length());
            j.key("ms").num(g.lengthMs(t.frameRate));
            j.key("at_start").boolean(g.atStart);
            j.key("at_end").boolean(g.atEnd);
            j.key("suspect").boolean(!suspect[i].empty());
            if (!suspect[i].empty())
                j.key("suspect_reason").str(suspect[i]);
            j.endObject();
        }
        j.endArray();
        j.endObject();
        out << "\n";
        return;
    }
    std::size_t w = 6;
    for (const auto& m : t.markers)
        w = std::max(w, m.label.size());
    out << std::left << std::setw(static_cast<int>(w)) << "marker" << std::right << std::setw(8) << "first"
        << std::setw(8) << "last" << std::setw(8) << "frames" << std::setw(10) << "ms"
        << "  edge\n";
    for (std::size_t i = 0; i < gaps.size(); ++i) {
        const Gap& g = gaps[i];
        out << std::left << std::setw(static_cast<int>(w)) << t.markers[g.marker].label << std::right << std::setw(8)
            << t.toFileFrame(g.range.begin) << std::setw(8) << t.toFileFrame(g.range.end - 1) << std::setw(8)
            << g.length() << std::setw(10) << fmt(g.lengthMs(t.frameRate), 1) << "  "
            << (g.atStart && g.atEnd ? "whole trial"
                       : g.atStart   ? "start"
                       : g.atEnd     ? "end"
                                     : "")
            << (suspect[i].empty() ? "" : "suspect: " + suspect[i]) << "\n";
    }
    const auto nSuspect = static_cast<std::size_t>(
        std::count_if(suspect.begin(), suspect.end(), [](const std::string& s) { return !s.empty(); }));
    out << gaps.size() << " gap" << (gaps.size() == 1 ? "" : "s") << "\n";
    if (nSuspect > 0)
        out << nSuspect << " suspect (the edges look discontinuous; fill leaves them unless --fill-suspect)\n";
}

std::optional<std::string> separatorFromName(const std::string& s)
{
    static const std::map<std::string, std::string> names {
        { "comma", "," },
        { "tab", "\t" },
        { "semicolon", ";" },
        { "space", " " },
        { "\\t", "\t" },
    };
    if (auto it = names.find(s); it != names.end())
        return it->second;
    if (s.empty())
        return std::nullopt;
    return s;
}

} // namespace

void addInfoCommands(CLI::App& app, Context& ctx)
{
    {
        auto* cmd = app.add_subcommand("info",
            "Describe a trial: format, rate, frames, analog, events, and per marker the missing samples and gaps");
        auto file = std::make_shared<std::string>();
        auto json = std::make_shared<bool>(false);
        cmd->add_option("FILE", *file, "C3D, TRC, Mokka text, CSV, Qualisys TSV or Motive CSV file")->required();
        cmd->add_flag("--json", *json, "machine-readable output (see README)");
        cmd->callback([file, json, &ctx] {
            if (auto ro = loadTrial(*file, ctx, *json))
                printInfo(*ro, *json, ctx);
        });
    }
    {
        auto* cmd = app.add_subcommand("gaps", "List every gap (frames in the file's numbering, inclusive)");
        auto file = std::make_shared<std::string>();
        auto marker = std::make_shared<std::string>();
        auto json = std::make_shared<bool>(false);
        cmd->add_option("FILE", *file, "trial file")->required();
        CLI::Option* markerOpt = cmd->add_option("--marker", *marker, "only this marker");
        cmd->add_flag("--json", *json, "machine-readable output (see README)");
        cmd->callback([file, marker, markerOpt, json, &ctx] {
            if (marker->empty() && markerOpt->count() > 0) {
                usageError(ctx, "--marker needs a marker label (it was empty)");
                return;
            }
            if (auto ro = loadTrial(*file, ctx, *json))
                printGaps(ro->trial, *marker, *json, ctx);
        });
    }
    {
        auto* cmd = app.add_subcommand("convert", "Convert a trial to C3D, TRC, Mokka-style text or CSV");
        auto in = std::make_shared<std::string>();
        auto outPath = std::make_shared<std::string>();
        auto to = std::make_shared<std::string>();
        auto sep = std::make_shared<std::string>();
        auto missing = std::make_shared<std::string>("empty");
        auto force = std::make_shared<bool>(false);
        cmd->add_option("IN", *in, "input trial")->required();
        cmd->add_option("OUT", *outPath, "output file (format from --to or the extension)")->required();
        cmd->add_option("--to", *to, "output format")->check(CLI::IsMember({ "c3d", "trc", "mokka", "csv" }));
        cmd->add_option(
            "--separator", *sep, "text separator: comma, tab, semicolon, space or any string (default comma)");
        cmd->add_option("--missing", *missing, "missing samples in text: empty cells or 0,0,0")
            ->check(CLI::IsMember({ "empty", "zero" }));
        cmd->add_flag("--force", *force,
            "write even when OUT is a symbolic link (to the file it names), a FIFO or a device node; refused "
            "otherwise");
        cmd->callback([in, outPath, to, sep, missing, force, &ctx] {
            if (!checkOutputFormat(*outPath, *to, ctx))
                return;
            auto ro = loadTrial(*in, ctx);
            if (!ro)
                return;
            WriteOptions opt = cliWriteOptions(*outPath, *to);
            if (auto s = separatorFromName(*sep))
                opt.separator = *s;
            opt.missing = *missing == "zero" ? MissingStyle::Zero : MissingStyle::Empty;
            opt.force = *force;
            if (!writeTrial(ro->trial, *outPath, *to, opt, ctx))
                return;
            *ctx.out << "wrote " << *outPath << " (" << ro->trial.markers.size() << " markers, "
                     << ro->trial.frameCount() << " frames)\n";
        });
    }
}

} // namespace trajfill::cli
