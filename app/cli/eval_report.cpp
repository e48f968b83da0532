// SPDX-License-Identifier: GPL-3.0-or-later
#include "eval_report.h"

#include "cli_common.h"

#include <trajfill/eval/evaluation_csv.h>
#include <trajfill/io/formats.h>

#include <algorithm>
#include <iomanip>
#include <ostream>
#include <span>
#include <sstream>

namespace trajfill::cli {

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
    o << "Node rule: nearest valid frames, split evenly (Lagrange 5: 3+3; Lagrange 2: average of 2+1 and 1+2); cubic "
         "spline: not-a-knot, floor(L/2)+5 seed frames each side.\n";
    return o.str();
}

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
    if (!st)
        return reportError(ctx, st.error(), kFailed);
    *ctx.out << "wrote " << path << "\n";
    return true;
}

} // namespace trajfill::cli
