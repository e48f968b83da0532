// SPDX-License-Identifier: GPL-3.0-or-later
// Fill speed: gaps per second per method (10-frame gaps in LANK of the bundled Plug-in Gait walk,
// 100 Hz, 193 points), and the whole founding-paper experiment (3 markers x 5 lengths x 50 gaps).
#include <trajfill/eval/evaluation.h>
#include <trajfill/fill/batch.h>
#include <trajfill/fill/fill_method.h>
#include <trajfill/io/formats.h>
#include <trajfill/util/allocator.h>

#include <benchmark/benchmark.h>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>

using namespace trajfill;

namespace {

// The allocator settings trajfill-cli and the editor run with.
const bool g_allocatorTuned = (tuneAllocatorForFills(), true);

const Trial* pigWalk()
{
    static const std::optional<Trial> trial = []() -> std::optional<Trial> {
        auto r = readTrialFile(std::string(TRAJFILL_SAMPLES_DIR) + "/PiG_Motion-FlatFoot-Hole.c3d");
        if (!r) {
            std::fprintf(stderr, "fill_bench: %s\n", r.error().describe().c_str());
            return std::nullopt;
        }
        return std::move(r).value().trial;
    }();
    return trial ? &*trial : nullptr;
}

void fillGaps(benchmark::State& state, const std::string& id)
{
    const Trial* source = pigWalk();
    if (!source) {
        state.SkipWithError("cannot read the bundled walk");
        return;
    }
    Trial t = *source;
    const int lank = t.findMarker("LANK");
    const FillMethod* m = builtinFillMethods().find(id);
    const std::int64_t len = 10;
    // Punched gaps at 20 positions across the trial; each fill sees one gap.
    std::int64_t k = 0, filled = 0;
    auto& traj = t.markers[static_cast<std::size_t>(lank)].traj;
    for (auto _ : state) {
        const std::int64_t begin = 40 + (k++ % 20) * 12;
        for (std::int64_t f = begin; f < begin + len; ++f)
            traj.valid[static_cast<std::size_t>(f)] = 0;
        auto r = m->fill({ &t, static_cast<std::size_t>(lank), { begin, begin + len }, {} });
        filled += r.ok();
        benchmark::DoNotOptimize(r);
        for (std::int64_t f = begin; f < begin + len; ++f)
            traj.valid[static_cast<std::size_t>(f)] = 1;
    }
    if (filled != static_cast<std::int64_t>(state.iterations()))
        state.SkipWithError("the method refused a gap");
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
    state.SetLabel("gaps/s = items_per_second");
}

void paperExperiment(benchmark::State& state, bool withPca)
{
    const Trial* t = pigWalk();
    if (!t) {
        state.SkipWithError("cannot read the bundled walk");
        return;
    }
    EvalConfig c;
    for (const char* l : { "LBHD", "LWRA", "LANK" })
        c.markers.push_back(static_cast<std::size_t>(t->findMarker(l)));
    c.gapLengths = { 5, 10, 20, 30, 50 };
    c.gapsPerLength = 50;
    c.seed = 1;
    for (const char* id : { "linear", "lagrange2", "lagrange5", "polynomial", "cubic-spline", "pchip", "makima",
             "pattern", "rigid-body" })
        c.methods.push_back({ id, {}, "" });
    if (withPca)
        c.methods.push_back({ "pca", {}, "" });
    for (auto _ : state) {
        auto r = evaluateFillMethods(*t, c);
        if (!r) {
            state.SkipWithError(r.error().message.c_str());
            return;
        }
        benchmark::DoNotOptimize(r);
    }
    state.SetItemsProcessed(
        static_cast<std::int64_t>(state.iterations()) * 750 * static_cast<std::int64_t>(c.methods.size()));
}

void paperOnly(benchmark::State& state)
{
    // The paper's own three methods only.
    const Trial* t = pigWalk();
    if (!t) {
        state.SkipWithError("cannot read the bundled walk");
        return;
    }
    EvalConfig c;
    for (const char* l : { "LBHD", "LWRA", "LANK" })
        c.markers.push_back(static_cast<std::size_t>(t->findMarker(l)));
    c.gapLengths = { 5, 10, 20, 30, 50 };
    c.gapsPerLength = 50;
    c.methods = { { "linear", {}, "" }, { "lagrange2", {}, "" }, { "lagrange5", {}, "" } };
    for (auto _ : state) {
        auto r = evaluateFillMethods(*t, c);
        benchmark::DoNotOptimize(r);
    }
}

/// Long generated trials (docs/fill-methods.md, "Speed on long trials"): TRAJFILL_BENCH_LONG names
/// C3D files made by ../shared/tools/make_big_c3d.py, separated by ':'. Each is read once.
const Trial* longTrial(std::size_t index, std::string& name)
{
    static std::map<std::size_t, std::optional<Trial>> cache;
    const char* env = std::getenv("TRAJFILL_BENCH_LONG");
    if (!env)
        return nullptr;
    std::string list(env);
    std::size_t start = 0;
    for (std::size_t k = 0; k < index && start != std::string::npos; ++k) {
        start = list.find(':', start);
        if (start != std::string::npos)
            ++start;
    }
    if (start == std::string::npos || start >= list.size())
        return nullptr;
    name = list.substr(start, list.find(':', start) - start);
    auto& slot = cache[index];
    if (!slot) {
        auto r = readTrialFile(name);
        if (!r) {
            std::fprintf(stderr, "fill_bench: %s\n", r.error().describe().c_str());
            return nullptr;
        }
        slot = std::move(r).value().trial;
    }
    return &*slot;
}

/// Plan the fill of every gap of a long trial with one method (all cores), as trajfill-cli fill does.
void fillLongTrial(benchmark::State& state, const std::string& id)
{
    std::string name;
    const Trial* t = longTrial(static_cast<std::size_t>(state.range(0)), name);
    if (!t) {
        state.SkipWithError("set TRAJFILL_BENCH_LONG=a.c3d:b.c3d (python3 ../shared/tools/make_big_c3d.py SRC OUT "
                            "--frames N --markers first:35 --gaps 0.02 --gap-min 5 --gap-max 100 --seed 1)");
        return;
    }
    BatchFillOptions o;
    o.method = id;
    int gaps = 0, filled = 0;
    for (auto _ : state) {
        auto r = planBatchFill(*t, o);
        if (!r) {
            state.SkipWithError(r.error().message.c_str());
            return;
        }
        gaps = static_cast<int>(r->gaps.size());
        filled = r->filled;
        benchmark::DoNotOptimize(r);
    }
    state.counters["frames"] = static_cast<double>(t->frameCount());
    state.counters["gaps"] = gaps;
    state.counters["filled"] = filled;
    state.SetLabel(name);
}

/// The bundled walk's physical markers copied `copies` times, each copy 20 mm from the last (a
/// dense marker set: every copy is a candidate donor of every other), a 30-frame gap in every
/// fourth marker.
Trial wideTrial(std::size_t copies)
{
    const Trial* walk = pigWalk();
    Trial t = *walk;
    t.markers.clear();
    t.c3d.reset();
    for (std::size_t c = 0; c < copies; ++c)
        for (const Marker& m : walk->markers) {
            if (m.role != PointRole::Marker)
                continue;
            Marker copy = m;
            copy.label = m.label + "_" + std::to_string(c);
            for (auto& x : copy.traj.x)
                x += 20.0 * static_cast<double>(c);
            // Every fourth marker gets a 30-frame gap somewhere in the walk.
            const std::size_t k = t.markers.size();
            if (k % 4 == 0) {
                const auto begin = static_cast<std::int64_t>(40 + (k * 37) % (walk->frameCount() - 100));
                for (std::int64_t f = begin; f < begin + 30; ++f)
                    copy.traj.clear(f);
            }
            t.markers.push_back(std::move(copy));
        }
    return t;
}

/// Every gap of a wide trial with one method: the time per gap must not grow with the markers.
void fillWideTrial(benchmark::State& state, const std::string& id)
{
    if (!pigWalk()) {
        state.SkipWithError("cannot read the bundled walk");
        return;
    }
    const Trial t = wideTrial(static_cast<std::size_t>(state.range(0)));
    BatchFillOptions o;
    o.method = id;
    int gaps = 0;
    for (auto _ : state) {
        auto r = planBatchFill(t, o);
        if (!r) {
            state.SkipWithError(r.error().message.c_str());
            return;
        }
        gaps = static_cast<int>(r->gaps.size());
        benchmark::DoNotOptimize(r);
    }
    state.counters["markers"] = static_cast<double>(t.markers.size());
    state.counters["gaps"] = gaps;
    state.counters["gaps/s"] = benchmark::Counter(gaps, benchmark::Counter::kIsIterationInvariantRate);
}

} // namespace

BENCHMARK_CAPTURE(fillWideTrial, pca, std::string("pca"))
    ->Arg(1)
    ->Arg(4)
    ->Arg(16)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();
BENCHMARK_CAPTURE(fillWideTrial, auto_choice, std::string("auto"))
    ->Arg(1)
    ->Arg(4)
    ->Arg(16)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();
BENCHMARK_CAPTURE(fillLongTrial, pca, std::string("pca"))->DenseRange(0, 1)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_CAPTURE(fillLongTrial, rigid_body, std::string("rigid-body"))
    ->DenseRange(0, 1)
    ->Unit(benchmark::kSecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(fillLongTrial, auto_choice, std::string("auto"))
    ->DenseRange(0, 1)
    ->Unit(benchmark::kSecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(fillGaps, linear, std::string("linear"));
BENCHMARK_CAPTURE(fillGaps, lagrange2, std::string("lagrange2"));
BENCHMARK_CAPTURE(fillGaps, lagrange5, std::string("lagrange5"));
BENCHMARK_CAPTURE(fillGaps, polynomial, std::string("polynomial"));
BENCHMARK_CAPTURE(fillGaps, cubic_spline, std::string("cubic-spline"));
BENCHMARK_CAPTURE(fillGaps, pchip, std::string("pchip"));
BENCHMARK_CAPTURE(fillGaps, makima, std::string("makima"));
BENCHMARK_CAPTURE(fillGaps, pattern, std::string("pattern"));
BENCHMARK_CAPTURE(fillGaps, rigid_body, std::string("rigid-body"));
BENCHMARK_CAPTURE(fillGaps, pca, std::string("pca"));
BENCHMARK_CAPTURE(fillGaps, local_pca, std::string("local-pca"));
BENCHMARK_CAPTURE(fillGaps, kalman, std::string("kalman"));
BENCHMARK_CAPTURE(fillGaps, woltring, std::string("woltring"));
BENCHMARK_CAPTURE(fillGaps, auto_choice, std::string("auto"));
BENCHMARK(paperOnly)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(paperExperiment, without_pca, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(paperExperiment, with_pca, true)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
