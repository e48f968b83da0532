// SPDX-License-Identifier: GPL-3.0-or-later
// Read / write speed of the text formats on a large synthetic trial (100k frames x 35 markers, 2 % of
// samples missing). Bytes per second are those of the text file.
#include <trajfill/io/formats.h>

#include <array>
#include <benchmark/benchmark.h>
#include <functional>
#include <string>
#include <trial_builders.h>
#include <vector>

using namespace trajfill;

namespace {

const Trial& bigTrial()
{
    static const Trial t = [] {
        Trial tr = test::makeHelix(100000, 35, 100.0);
        for (std::size_t m = 0; m < tr.markers.size(); ++m)
            for (std::int64_t g = 0; g < 20; ++g)
                test::punch(tr, m, 4000 * g + static_cast<std::int64_t>(m) * 7,
                    4000 * g + static_cast<std::int64_t>(m) * 7 + 100);
        return tr;
    }();
    return t;
}

const TrialFormat& fmt(const char* id)
{
    return *builtinFormats().find(id);
}

const std::vector<std::byte>& written(const char* id)
{
    static std::vector<std::byte> trc, mokka, csv;
    std::vector<std::byte>& out = std::string(id) == "trc" ? trc : std::string(id) == "mokka" ? mokka : csv;
    if (out.empty())
        (void)fmt(id).write(bigTrial(), out, {});
    return out;
}

void writeBench(benchmark::State& state, const char* id)
{
    const Trial& t = bigTrial();
    std::size_t bytes = 0;
    for (auto _ : state) {
        std::vector<std::byte> out;
        auto st = fmt(id).write(t, out, {});
        if (!st.ok())
            state.SkipWithError(st.error().message.c_str());
        bytes = out.size();
        benchmark::DoNotOptimize(out.data());
    }
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes));
    state.counters["file_MB"] = static_cast<double>(bytes) / 1e6;
}

void readBench(benchmark::State& state, const char* id)
{
    const auto& bytes = written(id);
    for (auto _ : state) {
        auto r = fmt(id).read(bytes, "bench", {});
        if (!r.ok())
            state.SkipWithError(r.error().message.c_str());
        benchmark::DoNotOptimize(r);
    }
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
    state.counters["file_MB"] = static_cast<double>(bytes.size()) / 1e6;
}

} // namespace

BENCHMARK_CAPTURE(writeBench, trc, "trc")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(readBench, trc, "trc")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(writeBench, mokka, "mokka")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(readBench, mokka, "mokka")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(writeBench, csv, "csv")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(readBench, csv, "csv")->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
