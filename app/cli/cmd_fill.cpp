// SPDX-License-Identifier: GPL-3.0-or-later
// trajfill-cli fill | evaluate | paper
#include "cli.h"
#include "cli_common.h"

#include <trajfill/eval/evaluation.h>
#include <trajfill/eval/evaluation_csv.h>
#include <trajfill/fill/batch.h>
#include <trajfill/fill/donors.h>
#include <trajfill/io/formats.h>
#include <trajfill/model/roles.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>

namespace trajfill::cli {

namespace {

std::string fmt(double v, int decimals)
{
    if (!std::isfinite(v))
        return "-";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return buf;
}

std::vector<std::string> splitList(const std::string& s, char sep = ',')
{
    std::vector<std::string> out;
    std::string cur;
    std::istringstream in(s);
    while (std::getline(in, cur, sep))
        if (!cur.empty())
            out.push_back(cur);
    return out;
}

std::optional<Trial> loadTrial(const std::string& path, Context& ctx)
{
    auto r = readTrialFile(path);
    if (!r) {
        *ctx.err << "trajfill-cli: " << r.error().describe() << "\n";
        ctx.exitCode = kBadInput;
        return std::nullopt;
    }
    for (const auto& w : r->warnings)
        *ctx.err << "warning: " << path << ": " << w << "\n";
    return std::move(r).value().trial;
}

bool usageError(Context& ctx, const std::string& message)
{
    *ctx.err << "trajfill-cli: " << message << "\n";
    ctx.exitCode = kUsage;
    return false;
}

/// Resolve comma-separated labels to marker indexes; false (exit 1) on an unknown label.
bool resolveMarkers(
    const Trial& t, const std::string& list, const std::string& file, std::vector<std::size_t>& out, Context& ctx)
{
    for (const auto& label : splitList(list)) {
        const int m = t.findMarkerByName(label);
        if (m < 0)
            return usageError(ctx, file + ": no marker named '" + label + "'");
        out.push_back(static_cast<std::size_t>(m));
    }
    return true;
}

/// --include-donors / --exclude-donors: the user's override of the donor rule (roles).
bool applyDonorOverrides(
    Trial& t, const std::string& include, const std::string& exclude, const std::string& file, Context& ctx)
{
    for (const auto& [list, use] :
        { std::pair { include, DonorUse::Always }, std::pair { exclude, DonorUse::Never } }) {
        const auto unknown = setDonorUse(t, splitList(list), use);
        if (!unknown.empty())
            return usageError(ctx, file + ": no marker named '" + unknown.front() + "'");
    }
    return true;
}

/// key=value items checked by validateParam (core) and stored in `out`; false (exit 1) on the first bad one.
bool parseParams(const FillMethod& method, const std::vector<std::string>& items, ParamValues& out, Context& ctx)
{
    for (const auto& item : items) {
        const auto eq = item.find('=');
        if (eq == std::string::npos || eq == 0)
            return usageError(ctx, "parameter '" + item + "' is not key=value");
        const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
        if (auto st = validateParam(method, key, value); !st)
            return usageError(ctx, st.error().message);
        out.set(key, value);
    }
    return true;
}

/// Marker-valued parameters name markers of the trial (validateMarkerParams); false (exit 1) otherwise.
bool checkMarkerParams(
    const FillMethod& method, const ParamValues& values, const Trial& t, const std::string& file, Context& ctx)
{
    if (auto st = validateMarkerParams(method, values, t); !st)
        return usageError(ctx, file + ": " + st.error().message);
    return true;
}

/// "lagrange:degree=3:stride=2" -> method with parameters.
bool parseMethodSpec(const std::string& spec, EvalMethod& out, Context& ctx)
{
    auto parts = splitList(spec, ':');
    if (parts.empty())
        return usageError(ctx, "empty method in --methods");
    const FillMethod* m = builtinFillMethods().find(parts[0]);
    if (!m) {
        std::string known;
        for (const auto& id : builtinFillMethods().ids())
            known += (known.empty() ? "" : ", ") + id;
        return usageError(ctx, "unknown method '" + parts[0] + "' (known: " + known + ")");
    }
    out.id = parts[0];
    // Lists inside a --methods item use '+' ("rigid-body:donors=LASI+RASI+LPSI"), since ',' separates methods.
    std::vector<std::string> items(parts.begin() + 1, parts.end());
    for (auto& item : items)
        std::replace(item.begin(), item.end(), '+', ',');
    return parseParams(*m, items, out.params, ctx);
}

/// The paper's Table 1 layout: one block per gap length, markers down, methods across.
void printTable(const Trial& t, const EvalReport& r, std::ostream& out)
{
    const auto& cfg = r.config;
    std::size_t w = 6;
    for (const auto m : cfg.markers)
        w = std::max(w, t.markers[m].label.size());
    std::vector<std::size_t> cw;
    for (const auto& m : cfg.methods)
        cw.push_back(std::max<std::size_t>(9, m.displayLabel().size() + 2));
    bool anyFailure = false;
    for (const auto len : cfg.gapLengths) {
        out << "\nGap " << len << " frames";
        if (r.frameRate > 0)
            out << " (" << fmt(1000.0 * static_cast<double>(len) / r.frameRate, 0) << " ms)";
        out << ": mean 3D error, mm\n";
        out << std::left << std::setw(static_cast<int>(w)) << "marker" << std::right;
        for (std::size_t k = 0; k < cfg.methods.size(); ++k)
            out << std::setw(static_cast<int>(cw[k])) << cfg.methods[k].displayLabel();
        out << "\n";
        for (const auto m : cfg.markers) {
            out << std::left << std::setw(static_cast<int>(w)) << t.markers[m].label << std::right;
            for (std::size_t k = 0; k < cfg.methods.size(); ++k) {
                const EvalStats* s = r.find(m, k, len);
                std::string cell = s ? fmt(s->meanMm, 2) : "-";
                if (s && s->failures > 0) {
                    cell += "*";
                    anyFailure = true;
                }
                out << std::setw(static_cast<int>(cw[k])) << cell;
            }
            out << "\n";
        }
    }
    if (anyFailure) {
        out << "\n* some gaps were refused (counted as failures, not in the mean):\n";
        for (const auto& s : r.stats)
            if (s.failures > 0)
                out << "  " << s.markerLabel << " " << s.method << " " << s.gapFrames << " frames: " << s.failures
                    << " of " << s.gaps << " (" << s.firstRefusal << ")\n";
    }
    for (const auto& wmsg : r.warnings)
        out << "warning: " << wmsg << "\n";
}

bool writeCsv(const EvalReport& r, const std::string& path, Context& ctx)
{
    const std::string text = evaluationCsv(r);
    auto st = writeFileAtomic(path, std::as_bytes(std::span(text.data(), text.size())));
    if (!st) {
        *ctx.err << "trajfill-cli: " << st.error().describe() << "\n";
        ctx.exitCode = kFailed;
        return false;
    }
    *ctx.out << "wrote " << path << "\n";
    return true;
}

std::string describeConfig(const Trial& t, const EvalReport& r)
{
    const EvalConfig& c = r.config;
    std::ostringstream o;
    o << "Trial: " << t.source.path << " (" << fmt(t.frameRate, 0) << " Hz, " << t.frameCount() << " frames)\n";
    o << "Punched gaps: " << c.gapsPerLength << " per marker and length, seed " << c.seed
      << ", uniform positions in complete stretches with max(floor(L/2)+5, 3) valid frames each side"
      << " (or more when a method needs it); the same gaps for every method.\n";
    if (c.simultaneous > 1) {
        o << "Simultaneous: " << c.simultaneous << " markers missing at once: each gap also blanks the "
          << c.simultaneous - 1 << " physical markers nearest to the target (mean distance over the trial) over the"
          << " same frames, where they are valid; the error is measured on the target.\n";
        for (const auto& cb : r.coBlanked) {
            o << "  " << cb.markerLabel << " with";
            if (cb.labels.empty())
                o << " none";
            for (std::size_t i = 0; i < cb.labels.size(); ++i)
                o << (i ? ", " : " ") << cb.labels[i] << " (" << fmt(cb.meanDistanceMm[i], 0) << " mm)";
            o << "\n";
        }
    }
    o << "Node rule: nearest valid frames, split evenly (Lagrange 5: 3+3; Lagrange 2: average of 2+1 and 1+2);"
         " cubic spline: not-a-knot, floor(L/2)+5 seed frames each side.\n";
    return o.str();
}

/// Gap length (frames, by linear interpolation between measured lengths) at which a method's
/// mean error reaches `target`; nullopt if it never does in the measured range.
std::optional<double> lengthReaching(const EvalReport& r, std::size_t marker, std::size_t method, double target)
{
    std::vector<std::pair<double, double>> pts;
    for (const auto len : r.config.gapLengths)
        if (const EvalStats* s = r.find(marker, method, len); s && std::isfinite(s->meanMm))
            pts.push_back({ static_cast<double>(len), s->meanMm });
    std::sort(pts.begin(), pts.end());
    for (std::size_t i = 1; i < pts.size(); ++i) {
        const auto [l0, e0] = pts[i - 1];
        const auto [l1, e1] = pts[i];
        if ((e0 - target) * (e1 - target) <= 0 && e0 != e1)
            return l0 + (target - e0) * (l1 - l0) / (e1 - e0);
    }
    return std::nullopt;
}

/// A method's mean error at a (fractional) gap length, interpolated between measured lengths.
std::optional<double> errorAt(const EvalReport& r, std::size_t marker, std::size_t method, double len)
{
    std::vector<std::pair<double, double>> pts;
    for (const auto l : r.config.gapLengths)
        if (const EvalStats* s = r.find(marker, method, l); s && std::isfinite(s->meanMm))
            pts.push_back({ static_cast<double>(l), s->meanMm });
    std::sort(pts.begin(), pts.end());
    for (std::size_t i = 1; i < pts.size(); ++i)
        if (len >= pts[i - 1].first && len <= pts[i].first)
            return pts[i - 1].second
                + (len - pts[i - 1].first) * (pts[i].second - pts[i - 1].second) / (pts[i].first - pts[i - 1].first);
    return std::nullopt;
}

} // namespace

void addFillCommands(CLI::App& app, Context& ctx)
{
    {
        auto* cmd = app.add_subcommand("methods", "List the fill methods with their parameters");
        cmd->callback([&ctx] {
            std::ostream& out = *ctx.out;
            for (const auto& m : builtinFillMethods().methods()) {
                out << m->id() << "  " << m->displayName() << "\n    " << m->description() << "\n";
                for (const auto& p : m->parameters()) {
                    out << "    --param " << p.key << "=";
                    switch (p.kind) {
                    case ParamSpec::Kind::Int: out << "N (" << fmt(p.min, 0) << ".." << fmt(p.max, 0) << ")"; break;
                    case ParamSpec::Kind::Double: out << "X (" << p.min << ".." << p.max << ")"; break;
                    case ParamSpec::Kind::Bool: out << "true|false"; break;
                    case ParamSpec::Kind::Choice: {
                        std::string c;
                        for (const auto& ch : p.choices)
                            c += (c.empty() ? "" : "|") + ch;
                        out << c;
                        break;
                    }
                    case ParamSpec::Kind::Marker: out << "LABEL|auto"; break;
                    case ParamSpec::Kind::MarkerList: out << "LABEL,LABEL,..."; break;
                    }
                    out << "  default " << (p.defaultValue.empty() ? "(automatic)" : p.defaultValue) << ": " << p.help
                        << "\n";
                }
            }
        });
    }
    {
        auto* cmd = app.add_subcommand("fill", "Fill the gaps of a trial with one method and write the result");
        struct Opts
        {
            std::string in, out, method, markers, includeDonors, excludeDonors;
            std::int64_t maxGap = 0;
            std::vector<std::string> params;
            bool holdEnds = false;
            bool fillSuspect = false;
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
            "also fill gaps whose edges look discontinuous (a label swap, a fragment of another marker); "
            "they are listed as suspect and left missing otherwise");
        cmd->callback([o, &ctx] {
            const FillMethod* method = builtinFillMethods().find(o->method);
            if (!method) {
                std::string known;
                for (const auto& id : builtinFillMethods().ids())
                    known += (known.empty() ? "" : ", ") + id;
                usageError(ctx, "unknown method '" + o->method + "' (known: " + known + ")");
                return;
            }
            BatchFillOptions opt;
            opt.method = o->method;
            opt.maxGapFrames = o->maxGap;
            opt.holdEnds = o->holdEnds;
            opt.fillSuspect = o->fillSuspect;
            if (!parseParams(*method, o->params, opt.params, ctx))
                return;
            auto trial = loadTrial(o->in, ctx);
            if (!trial)
                return;
            if (!resolveMarkers(*trial, o->markers, o->in, opt.markers, ctx))
                return;
            if (!applyDonorOverrides(*trial, o->includeDonors, o->excludeDonors, o->in, ctx))
                return;
            if (!checkMarkerParams(*method, opt.params, *trial, o->in, ctx))
                return;
            auto plan = planBatchFill(*trial, opt);
            if (!plan) {
                *ctx.err << "trajfill-cli: " << plan.error().describe() << "\n";
                ctx.exitCode = plan.error().code == ErrorCode::InvalidArgument ? kUsage : kFailed;
                return;
            }
            std::ostream& out = *ctx.out;
            std::size_t w = 6;
            for (const auto& g : plan->gaps)
                w = std::max(w, g.markerLabel.size());
            for (const auto& g : plan->gaps) {
                out << std::left << std::setw(static_cast<int>(w)) << g.markerLabel << "  " << std::setw(26)
                    << describeFrames(*trial, g.range, true) << std::right << "  ";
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
            applyPatches(*trial, plan->patches);
            out << plan->gaps.size() << " gaps: " << plan->filled << " filled, " << plan->held << " held, "
                << plan->refused << " refused, " << plan->tooLong << " too long, " << plan->atEdge
                << " at the trial's start or end, " << plan->neverSeen << " never seen, " << plan->suspect
                << " suspect (not filled)";
            if (plan->suspectFilled > 0)
                out << "; " << plan->suspectFilled << " suspect filled as asked";
            out << "\n";
            if (auto st = writeTrialFile(*trial, o->out, {}, cliWriteOptions(o->out)); !st) {
                *ctx.err << "trajfill-cli: " << st.error().describe() << "\n";
                ctx.exitCode = st.error().code == ErrorCode::InvalidArgument ? kUsage : kFailed;
                return;
            }
            out << "wrote " << o->out << "\n";
        });
    }
    {
        auto* cmd = app.add_subcommand("evaluate",
            "Punch gaps into complete stretches and measure every method "
            "against the removed samples");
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
        cmd->add_option("--seed", o->seed, "random seed of the gap positions (default 1)");
        cmd->add_option("--simultaneous", o->simultaneous,
               "markers missing at once: each gap also blanks the K-1 physical markers nearest to the "
               "target over the same frames (Gloersen & Federolf 2016; default 1 = the target only)")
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
            auto trial = loadTrial(o->file, ctx);
            if (!trial)
                return;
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
                *ctx.err << "trajfill-cli: " << r.error().describe() << "\n";
                ctx.exitCode = r.error().code == ErrorCode::InvalidArgument ? kUsage : kFailed;
                return;
            }
            *ctx.out << describeConfig(*trial, *r);
            printTable(*trial, *r, *ctx.out);
            if (!o->csv.empty())
                writeCsv(*r, o->csv, ctx);
        });
    }
    {
        auto* cmd = app.add_subcommand("paper",
            "The founding paper's experiment (Pedziol & Skublewska-Paszkowska 2016) "
            "on the bundled Plug-in Gait walk, with our methods beside theirs");
        struct Opts
        {
            std::string file, csv;
            std::uint64_t seed = 1;
        };
        auto o = std::make_shared<Opts>();
        cmd->add_option("FILE", o->file, "another trial with LBHD, LWRA and LANK (default: the bundled walk)");
        cmd->add_option("--seed", o->seed, "random seed of the gap positions (default 1)");
        cmd->add_option("--csv", o->csv, "also write the statistics as CSV");
        cmd->callback([o, &ctx] {
            const std::string path =
                o->file.empty() ? std::string(TRAJFILL_SAMPLES_DIR) + "/PiG_Motion-FlatFoot-Hole.c3d" : o->file;
            auto trial = loadTrial(path, ctx);
            if (!trial)
                return;
            EvalConfig cfg;
            if (!resolveMarkers(*trial, "LBHD,LWRA,LANK", path, cfg.markers, ctx))
                return;
            cfg.gapLengths = { 5, 10, 20, 30, 50 };
            cfg.gapsPerLength = 50;
            cfg.keepGapDetails = false;
            cfg.seed = o->seed;
            for (const char* id : { "linear", "lagrange2", "lagrange5", "polynomial", "cubic-spline", "pchip", "makima",
                     "pattern", "rigid-body", "pca" })
                cfg.methods.push_back({ id, {}, "" });
            const auto t0 = std::chrono::steady_clock::now();
            auto r = evaluateFillMethods(*trial, cfg);
            const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            if (!r) {
                *ctx.err << "trajfill-cli: " << r.error().describe() << "\n";
                ctx.exitCode = kFailed;
                return;
            }
            std::ostream& out = *ctx.out;
            out << "The founding paper's experiment: linear, Lagrange 2 and Lagrange 5 on LBHD, LWRA, LANK,\n"
                   "with TrajFill's other methods beside them.\n";
            out << describeConfig(*trial, *r);
            printTable(*trial, *r, out);
            // Where our linear error equals the paper's Table 1 value.
            const double paperLinear[3] = { 3.18, 3.27, 6.45 };
            const double paperL2[3] = { 0.53, 0.56, 1.15 };
            const double paperL5[3] = { 0.71, 0.35, 0.36 };
            out << "\nPaper's Table 1 (gap length not stated) against ours at the gap length where our linear "
                   "error matches theirs:\n";
            for (std::size_t i = 0; i < 3; ++i) {
                const std::size_t m = cfg.markers[i];
                out << "  " << trial->markers[m].label << ": paper linear " << fmt(paperLinear[i], 2) << ", L2 "
                    << fmt(paperL2[i], 2) << ", L5 " << fmt(paperL5[i], 2) << " mm; ";
                if (auto len = lengthReaching(*r, m, 0, paperLinear[i])) {
                    out << "ours reach " << fmt(paperLinear[i], 2) << " mm linear at " << fmt(*len, 1) << " frames";
                    if (trial->frameRate > 0)
                        out << " (" << fmt(1000.0 * *len / trial->frameRate, 0) << " ms)";
                    const auto l2 = errorAt(*r, m, 1, *len), l5 = errorAt(*r, m, 2, *len);
                    out << ", where L2 " << (l2 ? fmt(*l2, 2) : "-") << ", L5 " << (l5 ? fmt(*l5, 2) : "-") << " mm\n";
                } else {
                    out << "our linear error does not reach " << fmt(paperLinear[i], 2) << " mm between "
                        << cfg.gapLengths.front() << " and " << cfg.gapLengths.back() << " frames\n";
                }
            }
            out << "\n" << r->gaps.size() * cfg.methods.size() << " fills evaluated in " << fmt(secs, 2) << " s\n";
            if (!o->csv.empty())
                writeCsv(*r, o->csv, ctx);
        });
    }
}

} // namespace trajfill::cli
