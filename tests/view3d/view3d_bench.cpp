// SPDX-License-Identifier: GPL-3.0-or-later
// Frame time of the 3D view's renderer: 200 markers (the Plug-in Gait walk's markers, copied
// side by side) with sticks and a trail, drawn into a 1600x1000 image frame after frame.
// Goal: under 16.7 ms (60 frames per second).
#include "view3d/scene_frame.h"
#include "view3d/scene_renderer.h"

#include <trajfill/io/formats.h>

#include <QGuiApplication>
#include <QImage>
#include <QPainter>

#include <algorithm>
#include <benchmark/benchmark.h>
#include <cstdio>
#include <string>

using namespace trajfill;
using namespace trajfill::ui::view3d;

namespace {

constexpr std::size_t kMarkers = 200;

/// The walk's physical markers copied side by side (1 m apart) until there are 200.
struct Scene
{
    Trial trial;
    FillIndex fills;
    std::vector<Link> links;
};

Scene makeScene()
{
    Scene s;
    auto read = readTrialFile(TRAJFILL_SAMPLES_DIR "/PiG_Motion-FlatFoot-Hole.c3d");
    if (!read.ok()) {
        std::fprintf(stderr, "%s\n", read.error().message.c_str());
        std::exit(2);
    }
    const Trial& src = read->trial;
    std::vector<std::size_t> physical;
    for (std::size_t m = 0; m < src.markers.size(); ++m) {
        if (src.markers[m].role == PointRole::Marker)
            physical.push_back(m);
    }
    s.trial.frameRate = src.frameRate;
    s.trial.firstFrame = src.firstFrame;
    s.trial.units = src.units;
    for (std::size_t copy = 0; s.trial.markers.size() < kMarkers; ++copy) {
        const std::size_t base = s.trial.markers.size();
        for (std::size_t k = 0; k < physical.size() && s.trial.markers.size() < kMarkers; ++k) {
            Marker mk = src.markers[physical[k]];
            mk.label += "_" + std::to_string(copy);
            for (double& y : mk.traj.y)
                y += 1000.0 * static_cast<double>(copy);
            s.trial.markers.push_back(std::move(mk));
        }
        // Each marker linked to its two nearest neighbours of the same copy at frame 0.
        for (std::size_t a = base; a < s.trial.markers.size(); ++a) {
            std::vector<std::pair<double, std::size_t>> d;
            const Trajectory& ta = s.trial.markers[a].traj;
            for (std::size_t b = base; b < s.trial.markers.size(); ++b) {
                const Trajectory& tb = s.trial.markers[b].traj;
                if (b != a)
                    d.emplace_back(std::hypot(ta.x[0] - tb.x[0], ta.y[0] - tb.y[0], ta.z[0] - tb.z[0]), b);
            }
            std::sort(d.begin(), d.end());
            for (std::size_t i = 0; i < std::min<std::size_t>(2, d.size()); ++i)
                s.links.emplace_back(static_cast<int>(a), static_cast<int>(d[i].second));
        }
    }
    s.fills.rebuild(s.trial);
    return s;
}

void BM_RenderFrame(benchmark::State& state)
{
    static const Scene scene = makeScene();
    SceneRenderer r;
    const QSize size(1600, 1000);
    r.camera().setViewport(QSizeF(size));
    const Bounds b = trialBounds(scene.trial, {}, nullptr);
    r.camera().fitBox(b.lo, b.hi);
    r.setFloor(b, 0.0F, 500.0F);
    QImage image(size, QImage::Format_ARGB32_Premultiplied);
    SceneInput in;
    in.trial = &scene.trial;
    in.fills = &scene.fills;
    in.links = &scene.links;
    in.selected = 10;
    in.hover = 20;
    in.trailHalfWindow = state.range(0);
    const auto frames = static_cast<std::int64_t>(scene.trial.frameCount());
    std::int64_t f = 0;
    for (auto _ : state) {
        in.frame = f;
        f = (f + 1) % frames;
        QPainter p(&image);
        r.render(p, size, in);
        p.end();
        benchmark::DoNotOptimize(image.constBits());
    }
    state.counters["markers"] = static_cast<double>(scene.trial.markers.size());
    state.counters["sticks"] = static_cast<double>(scene.links.size());
    state.counters["drawn"] = static_cast<double>(r.projected().size());
}
BENCHMARK(BM_RenderFrame)->Arg(0)->Arg(80)->Unit(benchmark::kMillisecond);

} // namespace

int main(int argc, char** argv)
{
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM"))
        qputenv("QT_QPA_PLATFORM", "offscreen");
    QGuiApplication app(argc, argv);
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv))
        return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
