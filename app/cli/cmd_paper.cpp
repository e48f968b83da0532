// SPDX-License-Identifier: GPL-3.0-or-later
// trajfill-cli paper
#include "cli.h"
#include "cli_common.h"
#include "eval_report.h"
#include "sample_paths.h"

#include <trajfill/eval/evaluation.h>
#include <trajfill/model/roles.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <ostream>
#include <utility>
#include <vector>

namespace trajfill::cli {

namespace {

/// (gap length, mean error) of a method on a marker at each measured length with a finite mean, by length.
std::vector<std::pair<double, double>> errorCurve(const EvalReport& r, std::size_t marker, std::size_t method)
{
    std::vector<std::pair<double, double>> pts;
    for (const auto len : r.config.gapLengths)
        if (const EvalStats* s = r.find(marker, method, len); s && std::isfinite(s->meanMm))
            pts.emplace_back(static_cast<double>(len), s->meanMm);
    std::sort(pts.begin(), pts.end());
    return pts;
}

/// Gap length (frames, by linear interpolation between measured lengths) at which a method's mean error reaches
/// `target`; nullopt if it never does in the measured range.
std::optional<double> lengthReaching(const EvalReport& r, std::size_t marker, std::size_t method, double target)
{
    const auto pts = errorCurve(r, marker, method);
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
    const auto pts = errorCurve(r, marker, method);
    for (std::size_t i = 1; i < pts.size(); ++i)
        if (len >= pts[i - 1].first && len <= pts[i].first)
            return pts[i - 1].second
                + (len - pts[i - 1].first) * (pts[i].second - pts[i - 1].second) / (pts[i].first - pts[i - 1].first);
    return std::nullopt;
}

} // namespace

void addPaperCommand(CLI::App& app, Context& ctx)
{
    auto* cmd = app.add_subcommand("paper",
        "The founding paper's experiment (Pedziol & Skublewska-Paszkowska 2016) on the bundled Plug-in Gait walk, with "
        "our methods beside theirs");
    struct Opts
    {
        std::string file, csv;
        std::uint64_t seed = 1;
    };
    auto o = std::make_shared<Opts>();
    cmd->add_option("FILE", o->file, "another trial with LBHD, LWRA and LANK (default: the bundled walk)");
    cmd->add_option("--seed", o->seed, "random seed of the gap positions (default 1)")->check(seedValidator());
    cmd->add_option("--csv", o->csv, "also write the statistics as CSV");
    cmd->callback([o, &ctx] {
        const std::string path = o->file.empty() ? findSampleFile("PiG_Motion-FlatFoot-Hole.c3d") : o->file;
        auto ro = loadTrial(path, ctx);
        if (!ro)
            return;
        const Trial* trial = &ro->trial;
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
            reportError(ctx, r.error(), kFailed);
            return;
        }
        std::ostream& out = *ctx.out;
        out << "The founding paper's experiment: linear, Lagrange 2 and Lagrange 5 on LBHD, LWRA, LANK,\nwith "
               "TrajFill's other methods beside them.\n";
        out << describeConfig(*trial, *r);
        printTable(*trial, *r, out);
        // Where our linear error equals the paper's Table 1 value.
        const double paperLinear[3] = { 3.18, 3.27, 6.45 };
        const double paperL2[3] = { 0.53, 0.56, 1.15 };
        const double paperL5[3] = { 0.71, 0.35, 0.36 };
        out << "\nPaper's Table 1 (gap length not stated) against ours at the gap length where our linear error "
               "matches theirs:\n";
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

} // namespace trajfill::cli
