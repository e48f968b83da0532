// SPDX-License-Identifier: GPL-3.0-or-later
// The 3D view dock alone on a real trial with a gap previewed, rendered offscreen to a PNG:
//   view3d_screenshot OUT.png [FILE [LABEL [GAP_NUMBER | FIRST:COUNT]]]
// Defaults: the bundled walkingOptiTrack.c3d, the 7th gap of Knee_Marker2 (as docs/editor.md);
// with FILE alone, its longest interior gap of 10-200 frames, or 40 frames cleared in memory.
#include "document.h"
#include "fill/fill_controller.h"
#include "view3d/view3d_dock.h"
#include "view3d/view3d_widget.h"

#include <trajfill/gaps/gaps.h>
#include <trajfill/io/formats.h>

#include <QApplication>
#include <QComboBox>
#include <QPixmap>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>

using namespace trajfill;
using namespace trajfill::ui;

namespace {

/// The gap to show: LABEL's N-th gap, or FIRST:COUNT file frames of LABEL cleared in memory;
/// without LABEL the longest interior gap of 10-200 frames of a physical marker, else 40
/// frames cleared in the middle of the first physical marker.
std::optional<Gap> chooseGap(Trial& t, const std::string& label, const std::string& which)
{
    auto punch = [&t](std::size_t m, std::int64_t begin, std::int64_t count) -> std::optional<Gap> {
        const auto n = static_cast<std::int64_t>(t.frameCount());
        begin = std::clamp<std::int64_t>(begin, 1, std::max<std::int64_t>(1, n - 2));
        const std::int64_t end = std::min(n - 1, begin + count);
        for (std::int64_t f = begin; f < end; ++f)
            t.markers[m].traj.clear(f);
        Gap g;
        g.marker = m;
        g.range = { begin, end };
        return g;
    };
    if (!label.empty()) {
        const int m = t.findMarkerByName(label);
        if (m < 0)
            return std::nullopt;
        const auto mi = static_cast<std::size_t>(m);
        if (const auto colon = which.find(':'); colon != std::string::npos)
            return punch(mi, t.toIndex(std::stoll(which.substr(0, colon))), std::stoll(which.substr(colon + 1)));
        const std::vector<Gap> gaps = findGaps(t.markers[mi].traj, mi);
        const auto k = static_cast<std::size_t>(std::max(1, std::stoi(which.empty() ? std::string("1") : which)));
        return k <= gaps.size() ? std::optional<Gap>(gaps[k - 1]) : std::nullopt;
    }
    std::optional<Gap> best;
    for (const Gap& g : findGaps(t)) {
        if (t.markers[g.marker].role == PointRole::Marker && g.interior() && g.length() >= 10 && g.length() <= 200
            && (!best || g.length() > best->length()))
            best = g;
    }
    if (best)
        return best;
    for (std::size_t m = 0; m < t.markers.size(); ++m) {
        if (t.markers[m].role == PointRole::Marker)
            return punch(m, static_cast<std::int64_t>(t.frameCount() / 2), 40);
    }
    return std::nullopt;
}

} // namespace

int main(int argc, char** argv)
{
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM"))
        qputenv("QT_QPA_PLATFORM", "offscreen");
    QApplication app(argc, argv);
    if (argc < 2) {
        std::fprintf(stderr, "usage: view3d_screenshot OUT.png [FILE [LABEL [GAP_NUMBER | FIRST:COUNT]]]\n");
        return 1;
    }
    const std::string file = argc > 2 ? argv[2] : std::string(TRAJFILL_SAMPLES_DIR) + "/walkingOptiTrack.c3d";
    const std::string label = argc > 3 ? argv[3] : (argc > 2 ? "" : "Knee_Marker2");
    const std::string which = argc > 4 ? argv[4] : (argc > 2 ? "" : "7");
    auto read = readTrialFile(file);
    if (!read.ok()) {
        std::fprintf(stderr, "%s\n", read.error().message.c_str());
        return 2;
    }
    Trial trial = std::move(read).value().trial;
    const std::optional<Gap> gap = chooseGap(trial, label, which);
    if (!gap) {
        std::fprintf(stderr, "no such marker or gap\n");
        return 1;
    }
    const Gap g = *gap;
    const int m = static_cast<int>(g.marker);
    Document doc;
    doc.setTrial(std::move(trial), QString::fromStdString(file));
    FillController fill(&doc);
    fill.setAsyncThreshold(std::numeric_limits<std::size_t>::max());
    View3DDock dock(&doc, &fill);
    dock.resize(1200, 800);
    const Trial& t = doc.trial();
    fill.setMethod(QStringLiteral("cubic-spline"));
    fill.setGap(static_cast<std::size_t>(m), g.range);
    dock.setSelectedGap(static_cast<std::size_t>(m), g.range);
    dock.jumpToSelectedGap();
    dock.setCurrentFrame((g.range.begin + g.range.end) / 2);
    dock.show();
    QApplication::processEvents();
    dock.view()->fitFrame();
    QApplication::processEvents();
    if (!dock.grab().save(QString::fromLocal8Bit(argv[1]))) {
        std::fprintf(stderr, "cannot write %s\n", argv[1]);
        return 3;
    }
    std::printf("%s: %s, gap %lld-%lld of %s previewed (%s), marker set '%s', up %s\n", argv[1], file.c_str(),
        static_cast<long long>(t.toFileFrame(g.range.begin)), static_cast<long long>(t.toFileFrame(g.range.end - 1)),
        t.markers[g.marker].label.c_str(), fill.preview() ? "ok" : "refused", dock.markerSetName().toUtf8().constData(),
        dock.findChild<QComboBox*>(QStringLiteral("view3dUpAxis"))->currentText().toUtf8().constData());
    return 0;
}
