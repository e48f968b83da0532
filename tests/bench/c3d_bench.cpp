// SPDX-License-Identifier: GPL-3.0-or-later
// C3D read and write speed on files of several sizes, made by our writer from a real trial
// (resources/samples/PiG_Motion-FlatFoot-Hole.c3d, its 35 physical markers, 320 frames) tiled to
// 3,600 / 36,000 / 360,000 frames (360,000 x 35 float = ~200 MB). Files go to the temp folder.
//
//   c3d_bench                          run the benchmarks (MB/s as bytes_per_second)
//   c3d_bench --peak-read FILE         read FILE once, print the peak resident memory (ru_maxrss)
//   c3d_bench --make FRAMES FILE       write a tiled file of FRAMES frames (for --peak-read)
#include <trajfill/io/formats.h>

#include <benchmark/benchmark.h>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <sys/resource.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace trajfill;

namespace {

constexpr std::size_t kPhysicalMarkers = 35;

const Trial& sourceTrial()
{
    static const Trial t = [] {
        auto r = readTrialFile(std::string(TRAJFILL_SAMPLES_DIR) + "/PiG_Motion-FlatFoot-Hole.c3d");
        if (!r) {
            std::fprintf(stderr, "cannot read the bundled sample: %s\n", r.error().describe().c_str());
            std::exit(1);
        }
        return std::move(r->trial);
    }();
    return t;
}

/// The sample's physical markers repeated to `frames` frames, as a trial of its own (no analog).
Trial tiled(std::size_t frames)
{
    const Trial& src = sourceTrial();
    Trial t;
    t.frameRate = src.frameRate;
    t.firstFrame = 1;
    t.units = src.units;
    const std::size_t n = src.frameCount();
    for (std::size_t m = 0; m < kPhysicalMarkers && m < src.markers.size(); ++m) {
        Marker mk;
        mk.label = src.markers[m].label;
        const Trajectory& s = src.markers[m].traj;
        Trajectory& d = mk.traj;
        d.x.resize(frames);
        d.y.resize(frames);
        d.z.resize(frames);
        d.valid.resize(frames);
        d.residual.resize(frames);
        d.cameraMask.resize(frames);
        for (std::size_t f = 0; f < frames; ++f) {
            const std::size_t k = f % n;
            d.x[f] = s.x[k];
            d.y[f] = s.y[k];
            d.z[f] = s.z[k];
            d.valid[f] = s.valid[k];
            d.residual[f] = s.residual.empty() ? 0.0f : s.residual[k];
            d.cameraMask[f] = s.cameraMask.empty() ? 0 : s.cameraMask[k];
        }
        t.markers.push_back(std::move(mk));
    }
    return t;
}

std::string benchFile(std::size_t frames)
{
    return (fs::temp_directory_path() / ("trajfill-bench-" + std::to_string(frames) + ".c3d")).string();
}

const std::string& ensureFile(std::size_t frames)
{
    static std::map<std::size_t, std::string> made;
    auto it = made.find(frames);
    if (it != made.end())
        return it->second;
    const std::string path = benchFile(frames);
    const auto st = writeTrialFile(tiled(frames), path);
    if (!st) {
        std::fprintf(stderr, "%s\n", st.error().describe().c_str());
        std::exit(1);
    }
    return made.emplace(frames, path).first->second;
}

void BM_ReadC3d(benchmark::State& state)
{
    const auto frames = static_cast<std::size_t>(state.range(0));
    const std::string& path = ensureFile(frames);
    const auto size = static_cast<std::int64_t>(fs::file_size(path));
    for (auto _ : state) {
        auto r = readTrialFile(path);
        if (!r) {
            state.SkipWithError(r.error().describe().c_str());
            break;
        }
        benchmark::DoNotOptimize(r->trial.markers.data());
    }
    state.SetBytesProcessed(state.iterations() * size);
    state.counters["file_MB"] = static_cast<double>(size) / 1e6;
}

void BM_WriteC3dToMemory(benchmark::State& state)
{
    const auto frames = static_cast<std::size_t>(state.range(0));
    const Trial t = tiled(frames);
    const TrialFormat* c3d = builtinFormats().find("c3d");
    std::int64_t size = 0;
    for (auto _ : state) {
        std::vector<std::byte> out;
        const auto st = c3d->write(t, out, {});
        if (!st) {
            state.SkipWithError(st.error().describe().c_str());
            break;
        }
        size = static_cast<std::int64_t>(out.size());
        benchmark::DoNotOptimize(out.data());
    }
    state.SetBytesProcessed(state.iterations() * size);
}

void BM_WriteC3dFile(benchmark::State& state)
{
    const auto frames = static_cast<std::size_t>(state.range(0));
    const Trial t = tiled(frames);
    const std::string path = benchFile(frames) + ".out.c3d";
    for (auto _ : state) {
        const auto st = writeTrialFile(t, path);
        if (!st) {
            state.SkipWithError(st.error().describe().c_str());
            break;
        }
    }
    const auto size = static_cast<std::int64_t>(fs::file_size(path));
    state.SetBytesProcessed(state.iterations() * size);
    fs::remove(path);
}

} // namespace

BENCHMARK(BM_ReadC3d)->Arg(3600)->Arg(36000)->Arg(360000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WriteC3dToMemory)->Arg(3600)->Arg(36000)->Arg(360000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WriteC3dFile)->Arg(3600)->Arg(36000)->Arg(360000)->Unit(benchmark::kMillisecond)->UseRealTime();

int main(int argc, char** argv)
{
    if (argc == 3 && std::strcmp(argv[1], "--peak-read") == 0) {
        auto r = readTrialFile(argv[2]);
        if (!r) {
            std::fprintf(stderr, "%s\n", r.error().describe().c_str());
            return 1;
        }
        std::size_t decoded = 0;
        for (const auto& m : r->trial.markers) {
            const auto& t = m.traj;
            decoded += (t.x.size() + t.y.size() + t.z.size()) * sizeof(double) + t.valid.size()
                + t.residual.size() * sizeof(float) + t.cameraMask.size();
        }
        struct rusage ru
        {
        };
        ::getrusage(RUSAGE_SELF, &ru);
        std::printf("frames %zu markers %zu decoded_MB %.1f file_MB %.1f peak_rss_MB %.1f\n", r->trial.frameCount(),
            r->trial.markers.size(), static_cast<double>(decoded) / 1e6,
            static_cast<double>(fs::file_size(argv[2])) / 1e6, static_cast<double>(ru.ru_maxrss) / 1024.0);
        return 0;
    }
    if (argc == 4 && std::strcmp(argv[1], "--make") == 0) {
        const auto st = writeTrialFile(tiled(std::stoul(argv[2])), argv[3]);
        if (!st) {
            std::fprintf(stderr, "%s\n", st.error().describe().c_str());
            return 1;
        }
        return 0;
    }
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv))
        return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
