// SPDX-License-Identifier: GPL-3.0-or-later
// The checks of the fill and round-trip fuzz targets, shared with tests/fuzz/regressions_test.cpp, which
// replays their recorded inputs. Each check returns what went wrong in words (empty: nothing); the fuzz targets
// abort on it, the regression test fails.
#pragma once

#include <trajfill/fill/batch.h>
#include <trajfill/fill/fill_method.h>
#include <trajfill/io/formats.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace trajfill::fuzz {

inline constexpr double kFloatMax = 3.4028234663852886e38;

/// Fuzz inputs stay fast: trials of more samples (markers x frames) than this are skipped.
inline bool smallEnough(const Trial& t, std::size_t maxSamples)
{
    return t.markers.size() * t.frameCount() <= maxSamples && t.markers.size() <= 2000;
}

/// Every registered method but those too slow to run on each input (auto tries them all).
inline const std::vector<std::string>& fillMethods()
{
    static const std::vector<std::string> ids = [] {
        std::vector<std::string> v;
        for (const auto& id : builtinFillMethods().ids())
            if (id != "auto")
                v.push_back(id);
        return v;
    }();
    return ids;
}

/// planBatchFill: every gap filled with finite samples covering exactly its frames, or not filled with a reason.
inline std::string batchFillProblem(const Trial& trial, const BatchFillOptions& opt, BatchFillResult& result)
{
    auto plan = planBatchFill(trial, opt);
    if (!plan)
        return plan.error().message.empty() ? "planBatchFill failed without a message" : std::string();
    for (const auto& g : plan->gaps) {
        const std::string where = opt.method + " gap of marker " + std::to_string(g.marker) + " frames "
            + std::to_string(g.range.begin) + "-" + std::to_string(g.range.end);
        if (g.patchIndex < 0) {
            if (g.status == GapFillStatus::Filled || g.status == GapFillStatus::Held)
                return where + ": reported filled without a patch";
            if (g.message.empty() && g.status != GapFillStatus::TooLong && g.status != GapFillStatus::AtEdge
                && g.status != GapFillStatus::NeverSeen)
                return where + ": not filled and no reason given";
            continue;
        }
        if (static_cast<std::size_t>(g.patchIndex) >= plan->patches.size())
            return where + ": patch index out of range";
        const TrajectoryPatch& p = plan->patches[static_cast<std::size_t>(g.patchIndex)];
        if (p.marker != g.marker || p.range.begin != g.range.begin || p.range.end != g.range.end)
            return where + ": the patch covers other frames or another marker";
        for (std::size_t i = 0; i < p.valid.size(); ++i)
            if (p.valid[i] && !(std::isfinite(p.x[i]) && std::isfinite(p.y[i]) && std::isfinite(p.z[i])))
                return where + ": a filled sample is not finite";
    }
    result = std::move(plan).value();
    return {};
}

/// Writes `trial` as format `id` into memory and reads it back with the same format. A refused write needs a
/// message; a written file must read back with the same markers, frames, validity and coordinates.
inline std::string roundTripProblem(const Trial& trial, const std::string& id)
{
    const TrialFormat* f = builtinFormats().find(id);
    std::vector<std::byte> bytes;
    WriteOptions wo;
    wo.fileName = "fuzz." + id;
    const Status st = f->writeTo(
        trial,
        [&](std::span<const std::byte> piece) -> Status {
            bytes.insert(bytes.end(), piece.begin(), piece.end());
            return Ok {};
        },
        wo);
    if (!st)
        return st.error().message.empty() ? id + ": the write failed without a message" : std::string();
    auto back = f->read(bytes, wo.fileName, {});
    if (!back)
        return id + ": TrajFill's own file does not read back: " + back.error().message;
    const Trial& b = back->trial;
    if (b.markers.size() != trial.markers.size())
        return id + ": " + std::to_string(trial.markers.size()) + " markers written, "
            + std::to_string(b.markers.size()) + " read back";
    if (!trial.markers.empty() && b.frameCount() != trial.frameCount())
        return id + ": " + std::to_string(trial.frameCount()) + " frames written, " + std::to_string(b.frameCount())
            + " read back";
    // C3D stores floats (or scaled integers); text formats write every coordinate exactly, as the shortest
    // text of its float when the trial came from a C3D file (kExactPrecision).
    const bool c3d = id == "c3d";
    const bool asFloat = !c3d && (trial.c3d || trial.source.format == "c3d");
    const double scale = c3d && trial.c3d ? std::fabs(trial.c3d->pointScale) : 0.0;
    for (std::size_t m = 0; m < trial.markers.size(); ++m) {
        const Trajectory& p = trial.markers[m].traj;
        const Trajectory& q = b.markers[m].traj;
        for (std::size_t i = 0; i < p.frameCount(); ++i) {
            const std::string where = id + ": marker " + std::to_string(m) + " frame " + std::to_string(i) + ": ";
            // Known and reported, not yet fixed (issue 10): the C3D writer stores a coordinate beyond float
            // range (a fill between samples near 3.4e38) as inf, read back as missing. Skipped here so that the
            // target keeps looking for other losses; remove once the writer refuses such a trial.
            if (c3d && p.valid[i] && std::max({ std::fabs(p.x[i]), std::fabs(p.y[i]), std::fabs(p.z[i]) }) > kFloatMax)
                continue;
            // C3D may read a physical marker's sample at exactly 0,0,0 as missing (issue 10, point 7).
            if (c3d && p.valid[i] && !q.valid[i] && p.x[i] == 0.0 && p.y[i] == 0.0 && p.z[i] == 0.0)
                continue;
            if ((p.valid[i] != 0) != (q.valid[i] != 0))
                return where + (p.valid[i] ? "valid sample read back missing" : "missing sample read back valid");
            if (!p.valid[i])
                continue;
            const double a[3] = { p.x[i], p.y[i], p.z[i] };
            const double c[3] = { q.x[i], q.y[i], q.z[i] };
            for (int k = 0; k < 3; ++k) {
                const double tol = c3d ? 1e-6 * std::max(std::fabs(a[k]), 1.0) + scale : 0.0;
                if (asFloat ? static_cast<float>(a[k]) != static_cast<float>(c[k]) : !(std::fabs(a[k] - c[k]) <= tol))
                    return where + "coordinate " + std::to_string(a[k]) + " read back " + std::to_string(c[k]);
            }
        }
    }
    return {};
}

/// What fuzz_fill checks on one input: read with any reader, fill every gap with the method the last byte picks
/// (its top bit: hold the ends).
inline std::string fillInputProblem(std::span<const std::byte> bytes)
{
    if (bytes.empty())
        return {};
    auto r = readTrialBytes(bytes, "fuzz-input", {});
    if (!r)
        return r.error().message.empty() ? "a read failed without a message" : std::string();
    // Small trials only: under ASan and UBSan the slowest methods (kalman, woltring) take seconds on a few
    // thousand samples, and libFuzzer counts an input of over 30 s as a hang.
    if (!smallEnough(r->trial, 1000))
        return {};
    const auto last = static_cast<unsigned>(bytes.back());
    BatchFillOptions opt;
    opt.method = fillMethods()[last % fillMethods().size()];
    opt.holdEnds = (last & 0x80u) != 0;
    opt.threads = 1;
    BatchFillResult result;
    return batchFillProblem(r->trial, opt, result);
}

/// What fuzz_roundtrip checks on one input: read, fill with a fast method (the last byte picks it), write every
/// format TrajFill writes and read each back.
inline std::string roundTripInputProblem(std::span<const std::byte> bytes)
{
    if (bytes.empty())
        return {};
    auto r = readTrialBytes(bytes, "fuzz-input", {});
    if (!r)
        return r.error().message.empty() ? "a read failed without a message" : std::string();
    if (!smallEnough(r->trial, 200000))
        return {};
    Trial trial = std::move(r->trial);
    static const char* const fast[] = { "linear", "cubic-spline", "lagrange" };
    BatchFillOptions opt;
    opt.method = fast[static_cast<unsigned>(bytes.back()) % 3];
    opt.threads = 1;
    BatchFillResult plan;
    if (auto p = batchFillProblem(trial, opt, plan); !p.empty())
        return p;
    applyPatches(trial, plan.patches);
    for (const char* id : { "c3d", "trc", "mokka", "csv" })
        if (auto p = roundTripProblem(trial, id); !p.empty())
            return p;
    return {};
}

/// For the fuzz targets: a problem is a finding.
inline void abortOn(const std::string& problem)
{
    if (problem.empty())
        return;
    std::fprintf(stderr, "fuzz check failed: %s\n", problem.c_str());
    std::abort();
}

} // namespace trajfill::fuzz
