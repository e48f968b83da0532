// SPDX-License-Identifier: GPL-3.0-or-later
// The TrajFill editor.
//   trajfill [FILE]                          open FILE (or offer the bundled sample)
//   trajfill --screenshot OUT.png [--method ID] [--compare] [--size WxH] [FILE]
//                                            open FILE (default: the sample), select the first
//                                            gap, preview it, save the window as a PNG, quit
//   trajfill --measure [--method ID] [FILE...]             print load time, window build time and preview
//                                            latency for each FILE (default: the sample)
#include "compare/compare_view.h"
#include "document.h"
#include "fill/fill_controller.h"
#include "io/load_job.h"
#include "main_window.h"
#include "plot/trace_plot_widget.h"

#include <trajfill/gaps/gaps.h>

#include <QApplication>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QTimer>

#include <cstdio>

namespace {

using trajfill::ui::MainWindow;

int measure(const QStringList& files, const QString& method)
{
    MainWindow w;
    if (!method.isEmpty())
        w.setMethod(method);
    w.setInteractive(false);
    w.resize(1400, 900);
    w.show();
    QApplication::processEvents();
    for (const QString& file : files) {
        trajfill::ui::LoadResult r = trajfill::ui::LoadJob::load(file);
        if (!r.outcome) {
            std::fprintf(stderr, "%s: %s\n", qPrintable(file), qPrintable(r.error));
            return 1;
        }
        const auto frames = r.outcome->trial.frameCount();
        const auto markers = r.outcome->trial.markers.size();
        QElapsedTimer t;
        t.start();
        w.document()->setTrial(std::move(r.outcome->trial), file);
        w.tracePlot()->fitView();
        QApplication::processEvents();
        const double showMs = static_cast<double>(t.nsecsElapsed()) / 1e6;
        const auto gaps = trajfill::findGaps(w.document()->trial());
        double previewMs = -1.0, fillMs = -1.0, totalMs = -1.0;
        for (const auto& g : gaps) {
            if (!g.interior())
                continue;
            t.restart();
            w.selectGap(g.marker, g.range);
            QApplication::processEvents(); // the queued replot draws the preview
            totalMs = static_cast<double>(t.nsecsElapsed()) / 1e6;
            previewMs = w.fillController()->lastPreviewMs();
            fillMs = previewMs;
            break;
        }
        std::printf("%s: %zu markers x %zu frames, %zu gaps\n  read %.1f ms, show (models + plots) %.1f ms\n",
                    qPrintable(QFileInfo(file).fileName()), markers, frames, gaps.size(), r.milliseconds, showMs);
        if (totalMs >= 0)
            std::printf("  select gap -> preview drawn %.2f ms (fill computation %.3f ms, method %s)\n", totalMs, fillMs,
                        qPrintable(w.fillController()->methodId()));
        else
            std::printf("  no interior gap to preview\n");
        w.document()->close();
    }
    return 0;
}

} // namespace

int main(int argc, char** argv)
{
    QApplication app(argc, argv);
    QApplication::setOrganizationName(QStringLiteral("TrajFill"));
    QApplication::setApplicationName(QStringLiteral("TrajFill"));
    QApplication::setApplicationVersion(QStringLiteral("0.1.0"));

    QStringList args = QApplication::arguments().mid(1);
    QString screenshot;
    bool compare = false;
    bool measureMode = false;
    QString method;
    QSize size(1500, 950);
    QStringList files;
    for (int i = 0; i < args.size(); ++i) {
        const QString& a = args[i];
        if (a == QLatin1String("--screenshot") && i + 1 < args.size()) {
            screenshot = args[++i];
        } else if (a == QLatin1String("--method") && i + 1 < args.size()) {
            method = args[++i];
        } else if (a == QLatin1String("--compare")) {
            compare = true;
        } else if (a == QLatin1String("--measure")) {
            measureMode = true;
        } else if (a == QLatin1String("--size") && i + 1 < args.size()) {
            const QStringList wh = args[++i].split(QLatin1Char('x'));
            if (wh.size() == 2)
                size = QSize(wh[0].toInt(), wh[1].toInt());
        } else if (a == QLatin1String("--help") || a == QLatin1String("-h")) {
            std::printf("usage: trajfill [FILE]\n       trajfill --screenshot OUT.png [--method ID] [--compare] [--size WxH] [FILE]\n"
                        "       trajfill --measure [--method ID] [FILE...]\n");
            return 0;
        } else {
            files << a;
        }
    }

    if (measureMode) {
        if (files.isEmpty())
            files << MainWindow::findSampleTrial();
        return measure(files, method);
    }

    MainWindow w;
    if (!method.isEmpty())
        w.setMethod(method);
    if (!screenshot.isEmpty()) {
        w.setInteractive(false);
        w.resize(size);
        if (files.isEmpty())
            files << MainWindow::findSampleTrial();
        QObject::connect(&w, &MainWindow::loadFinished, &w, [&](bool ok, const QString& message) {
            if (!ok) {
                std::fprintf(stderr, "%s\n", qPrintable(message));
                QApplication::exit(1);
                return;
            }
            w.selectFirstGap();
            if (compare)
                w.showCompare(true);
            QTimer::singleShot(400, &w, [&] {
                const bool saved = w.grab().save(screenshot);
                std::fprintf(saved ? stdout : stderr, "%s %s\n", saved ? "wrote" : "could not write", qPrintable(screenshot));
                QApplication::exit(saved ? 0 : 1);
            });
        });
    }
    w.show();
    if (!files.isEmpty())
        w.openFile(files.front());
    return app.exec();
}
