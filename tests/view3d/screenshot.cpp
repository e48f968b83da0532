// SPDX-License-Identifier: GPL-3.0-or-later
// The 3D view dock alone on a real trial with a gap previewed, rendered offscreen to a PNG:
//   view3d_screenshot OUT.png [FILE [LABEL GAP_NUMBER]]
// Defaults: the bundled walkingOptiTrack.c3d, the 7th gap of Knee_Marker2 (as docs/editor.md).
#include "document.h"
#include "fill/fill_controller.h"
#include "view3d/view3d_dock.h"
#include "view3d/view3d_widget.h"

#include <trajfill/gaps/gaps.h>
#include <trajfill/io/formats.h>

#include <QApplication>
#include <QPixmap>

#include <cstdio>
#include <limits>
#include <string>

using namespace trajfill;
using namespace trajfill::ui;

int main(int argc, char** argv)
{
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM"))
        qputenv("QT_QPA_PLATFORM", "offscreen");
    QApplication app(argc, argv);
    if (argc < 2) {
        std::fprintf(stderr, "usage: view3d_screenshot OUT.png [FILE [LABEL GAP_NUMBER]]\n");
        return 1;
    }
    const std::string file = argc > 2 ? argv[2] : std::string(TRAJFILL_SAMPLES_DIR) + "/walkingOptiTrack.c3d";
    const std::string label = argc > 4 ? argv[3] : "Knee_Marker2";
    const int gapNumber = argc > 4 ? std::stoi(argv[4]) : 7;
    auto read = readTrialFile(file);
    if (!read.ok()) {
        std::fprintf(stderr, "%s\n", read.error().message.c_str());
        return 2;
    }
    Document doc;
    doc.setTrial(std::move(read).value().trial, QString::fromStdString(file));
    FillController fill(&doc);
    fill.setAsyncThreshold(std::numeric_limits<std::size_t>::max());
    View3DDock dock(&doc, &fill);
    dock.resize(1200, 800);
    const Trial& t = doc.trial();
    const int m = t.findMarkerByName(label);
    if (m < 0) {
        std::fprintf(stderr, "no marker %s\n", label.c_str());
        return 1;
    }
    const std::vector<Gap> gaps = findGaps(t.markers[static_cast<std::size_t>(m)].traj, static_cast<std::size_t>(m));
    if (gapNumber < 1 || static_cast<std::size_t>(gapNumber) > gaps.size()) {
        std::fprintf(stderr, "%s has %zu gaps\n", label.c_str(), gaps.size());
        return 1;
    }
    const Gap g = gaps[static_cast<std::size_t>(gapNumber - 1)];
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
    std::printf("%s: %s, gap %lld-%lld of %s previewed (%s)\n", argv[1], file.c_str(),
        static_cast<long long>(t.toFileFrame(g.range.begin)), static_cast<long long>(t.toFileFrame(g.range.end - 1)),
        label.c_str(), fill.preview() ? "ok" : "refused");
    return 0;
}
