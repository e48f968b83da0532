// SPDX-License-Identifier: GPL-3.0-or-later
// The TrajFill editor.
//   trajfill [FILE]                          open FILE (or offer the bundled sample)
//   trajfill --screenshot OUT.png [--method ID] [--compare] [--evaluate] [--punch LABEL:FIRST:COUNT]
//            [--gap LABEL:N] [--problems] [--fix] [--size WxH] [FILE]
//                                            open FILE (default: the sample), select the first
//                                            interior gap (or the N-th gap of LABEL), preview it,
//                                            save the window as a PNG, quit
//   trajfill --measure [--method ID] [--synthetic FRAMES] [FILE...]             print load time, window build time and
//   preview
//                                            latency for each FILE (default: the sample);
//                                            --synthetic N first writes a 40-marker N-frame C3D
#include "compare/compare_view.h"
#include "document.h"
#include "eval/evaluation_window.h"
#include "fill/fill_controller.h"
#include "io/load_job.h"
#include "io/recovery_controller.h"
#include "main_window.h"
#include "plot/trace_plot_widget.h"
#include "repair/problems_dock.h"
#include "repair/problems_model.h"
#include "repair/repair_controller.h"

#include <trajfill/gaps/gaps.h>
#include <trajfill/io/formats.h>
#include <trajfill/util/allocator.h>

#include <QApplication>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QTemporaryDir>
#include <QTimer>

#include <cmath>
#include <cstdio>
#include <optional>

namespace {

using trajfill::ui::MainWindow;

/// A smooth synthetic trial (helices, one per marker) written as C3D with the core writer.
QString writeSyntheticTrial(std::size_t frames, std::size_t markers, const QString& dir)
{
    trajfill::Trial t;
    t.frameRate = 100.0;
    for (std::size_t m = 0; m < markers; ++m) {
        trajfill::Marker mk;
        mk.label = "M" + std::to_string(m + 1);
        mk.traj.resize(frames, true);
        for (std::size_t i = 0; i < frames; ++i) {
            const double s = static_cast<double>(i) * 0.01 + static_cast<double>(m);
            mk.traj.set(static_cast<std::int64_t>(i), 300 * std::cos(s), 300 * std::sin(s), 10 * s);
        }
        t.markers.push_back(std::move(mk));
    }
    const QString path = dir + QStringLiteral("/synthetic_%1_frames.c3d").arg(frames);
    const trajfill::Status st = trajfill::writeTrialFile(t, path.toStdString());
    if (!st.ok()) {
        std::fprintf(stderr, "cannot write %s: %s\n", qPrintable(path), st.error().describe().c_str());
        return {};
    }
    return path;
}

int measure(const QStringList& files, const QString& method)
{
    MainWindow w;
    w.setInteractive(false);
    w.recovery()->setEnabled(false);
    if (!method.isEmpty())
        w.setMethod(method);
    w.resize(1400, 900);
    w.show();
    QApplication::processEvents();
    for (const QString& file : files) {
        trajfill::ui::LoadResult r = trajfill::ui::LoadJob::load(file);
        if (!r.outcome) {
            std::fprintf(stderr, "%s: %s\n", qPrintable(file), qPrintable(r.error));
            return 1;
        }
        trajfill::Trial trial = std::move(r.outcome->trial);
        const auto frames = trial.frameCount();
        const auto markers = trial.markers.size();
        const auto gapCount = trajfill::findGaps(trial).size();
        // Preview latency needs an interior gap: punch 30 frames mid-trial when there is none.
        bool punched = false;
        std::optional<trajfill::Gap> target;
        for (const auto& g : trajfill::findGaps(trial))
            if (g.interior()) {
                target = g;
                break;
            }
        if (!target && markers > 0 && frames > 100) {
            const auto mid = static_cast<std::int64_t>(frames / 2);
            for (std::int64_t f = mid; f < mid + 30; ++f)
                trial.markers[0].traj.clear(f);
            target = trajfill::Gap { 0, { mid, mid + 30 }, false, false };
            punched = true;
        }
        QElapsedTimer t;
        t.start();
        w.document()->setTrial(std::move(trial), file);
        QApplication::processEvents(); // the queued replot draws the traces
        const double showMs = static_cast<double>(t.nsecsElapsed()) / 1e6;
        std::printf("%s: %zu markers x %zu frames, %zu gaps\n  read %.1f ms, show (models + plots drawn) %.1f ms\n",
            qPrintable(QFileInfo(file).fileName()), markers, frames, gapCount, r.milliseconds, showMs);
        const double fullMs = w.tracePlot()->measureReplotMs();
        if (target) {
            w.tracePlot()->zoomToFrames(target->range);
            std::printf(
                "  replot: whole trial %.1f ms, zoomed to a gap %.1f ms\n", fullMs, w.tracePlot()->measureReplotMs());
            w.tracePlot()->fitView();
            QApplication::processEvents();
            t.restart();
            w.selectGap(target->marker, target->range);
            QApplication::processEvents(); // the queued replot draws the first preview
            const auto* fc = w.fillController();
            // The first preview drawn: auto's provisional stand-in, or the final one.
            const double firstMs = static_cast<double>(t.nsecsElapsed()) / 1e6;
            const bool provisional = fc->isProvisional();
            const double firstFillMs = fc->lastPreviewMs();
            const QString firstMethod =
                fc->preview() ? QString::fromStdString(fc->preview()->chosenMethod) : QStringLiteral("none");
            while (w.fillController()->isComputing()) // large trials and auto compute off the GUI thread
                QApplication::processEvents(QEventLoop::WaitForMoreEvents, 50);
            QApplication::processEvents();
            const double totalMs = static_cast<double>(t.nsecsElapsed()) / 1e6;
            if (provisional)
                std::printf("  select %s%lld-frame gap -> first preview drawn %.2f ms (provisional %s, fill %.3f ms on "
                            "the GUI thread)\n",
                    punched ? "punched " : "", static_cast<long long>(target->range.size()), firstMs,
                    qPrintable(firstMethod), firstFillMs);
            std::printf("  select %s%lld-frame gap -> preview drawn %.2f ms (fill %.3f ms, method %s%s%s)\n",
                punched ? "punched " : "", static_cast<long long>(target->range.size()), totalMs, fc->lastPreviewMs(),
                qPrintable(fc->methodId()),
                fc->preview() && !fc->preview()->chosenMethod.empty() && fc->methodId() == QLatin1String("auto")
                    ? qPrintable(QStringLiteral(" -> ") + QString::fromStdString(fc->preview()->chosenMethod))
                    : "",
                fc->preview() ? "" : qPrintable(QStringLiteral(", refused: ") + fc->refusal()));
        }
        w.document()->close();
    }
    return 0;
}

} // namespace

int main(int argc, char** argv)
{
    trajfill::tuneAllocatorForFills();
    // A save interrupted by Ctrl+C or a SIGTERM (logout, a killed session) leaves no temporary file.
    trajfill::installTempFileCleanupOnSignals();
    QApplication app(argc, argv);
    QApplication::setOrganizationName(QStringLiteral("TrajFill"));
    QApplication::setApplicationName(QStringLiteral("TrajFill"));
    QApplication::setApplicationVersion(QStringLiteral("0.1.0"));

    QStringList args = QApplication::arguments().mid(1);
    QString screenshot;
    bool compare = false;
    bool problems = false;
    bool fix = false;
    bool measureMode = false;
    bool evaluate = false;
    QString punch;
    QString gapChoice;
    long long synthetic = 0;
    QString method;
    QSize size(1500, 950);
    QStringList files;
    for (int i = 0; i < args.size(); ++i) {
        const QString& a = args[i];
        if (a == QLatin1String("--screenshot") && i + 1 < args.size()) {
            screenshot = args[++i];
        } else if (a == QLatin1String("--method") && i + 1 < args.size()) {
            method = args[++i];
        } else if (a == QLatin1String("--evaluate")) {
            evaluate = true;
        } else if (a == QLatin1String("--punch") && i + 1 < args.size()) {
            punch = args[++i];
        } else if (a == QLatin1String("--gap") && i + 1 < args.size()) {
            gapChoice = args[++i];
        } else if (a == QLatin1String("--compare")) {
            compare = true;
        } else if (a == QLatin1String("--problems")) {
            problems = true;
        } else if (a == QLatin1String("--fix")) {
            problems = true;
            fix = true;
        } else if (a == QLatin1String("--synthetic") && i + 1 < args.size()) {
            synthetic = args[++i].toLongLong();
        } else if (a == QLatin1String("--measure")) {
            measureMode = true;
        } else if (a == QLatin1String("--size") && i + 1 < args.size()) {
            const QStringList wh = args[++i].split(QLatin1Char('x'));
            if (wh.size() == 2)
                size = QSize(wh[0].toInt(), wh[1].toInt());
        } else if (a == QLatin1String("--help") || a == QLatin1String("-h")) {
            std::printf(
                "usage: trajfill [FILE]\n       trajfill --screenshot OUT.png [--method ID] [--compare] [--evaluate]\n"
                "                [--punch LABEL:FIRST:COUNT] [--gap LABEL:N] [--problems] [--fix] [--size WxH] [FILE]\n"
                "       trajfill --measure [--method ID] [--synthetic FRAMES] [FILE...]\n");
            return 0;
        } else {
            files << a;
        }
    }

    if (measureMode) {
        QTemporaryDir tmp;
        if (synthetic > 0) {
            const QString path = writeSyntheticTrial(static_cast<std::size_t>(synthetic), 40, tmp.path());
            if (path.isEmpty())
                return 1;
            files << path;
        }
        if (files.isEmpty())
            files << MainWindow::findSampleTrial();
        return measure(files, method);
    }

    MainWindow w;
    if (!method.isEmpty())
        w.setMethod(method);
    if (!screenshot.isEmpty()) {
        w.setInteractive(false);
        w.recovery()->setEnabled(false);
        w.resize(size);
        if (files.isEmpty())
            files << MainWindow::findSampleTrial();
        QObject::connect(&w, &MainWindow::loadFinished, &w, [&](bool ok, const QString& message) {
            if (!ok) {
                std::fprintf(stderr, "%s\n", qPrintable(message));
                QApplication::exit(1);
                return;
            }
            if (!punch.isEmpty()) {
                // LABEL:FIRST:COUNT (file numbering): a test gap made in memory only.
                const QStringList p = punch.split(QLatin1Char(':'));
                trajfill::Trial t = w.document()->trial();
                const int m = p.size() == 3 ? t.findMarker(p[0].toStdString()) : -1;
                if (m < 0) {
                    std::fprintf(stderr, "--punch: no marker %s\n", qPrintable(p.value(0)));
                    QApplication::exit(1);
                    return;
                }
                const std::int64_t first = t.toIndex(p[1].toLongLong());
                for (std::int64_t f = first; f < first + p[2].toLongLong(); ++f)
                    t.markers[static_cast<std::size_t>(m)].traj.clear(f);
                w.document()->setTrial(std::move(t), w.document()->path());
                w.selectGap(static_cast<std::size_t>(m), { first, first + p[2].toLongLong() });
                w.tracePlot()->zoomToFrames({ first, first + p[2].toLongLong() });
            } else if (!gapChoice.isEmpty()) {
                // LABEL:N: the N-th gap (1-based, in frame order) of marker LABEL.
                const int colon = static_cast<int>(gapChoice.lastIndexOf(QLatin1Char(':')));
                const QString label = colon > 0 ? gapChoice.left(colon) : gapChoice;
                const long long n = colon > 0 ? gapChoice.mid(colon + 1).toLongLong() : 1;
                const trajfill::Trial& t = w.document()->trial();
                const int m = t.findMarker(label.toStdString());
                if (m < 0) {
                    std::fprintf(stderr, "--gap: no marker %s\n", qPrintable(label));
                    QApplication::exit(1);
                    return;
                }
                const auto gaps =
                    trajfill::findGaps(t.markers[static_cast<std::size_t>(m)].traj, static_cast<std::size_t>(m));
                if (n < 1 || static_cast<std::size_t>(n) > gaps.size()) {
                    std::fprintf(stderr, "--gap: %s has %zu gaps, not %lld\n", qPrintable(label), gaps.size(), n);
                    QApplication::exit(1);
                    return;
                }
                const trajfill::Gap& g = gaps[static_cast<std::size_t>(n - 1)];
                w.selectGap(g.marker, g.range);
                w.tracePlot()->zoomToFrames(g.range);
            } else {
                w.selectFirstGap();
            }
            if (compare)
                w.showCompare(true);
            if (problems) {
                // The Problems dock with the trial's check done, its first error (else first problem)
                // selected and, with --fix, that problem's fix previewed.
                auto* repair = w.repair();
                QEventLoop wait;
                QObject::connect(repair, &trajfill::ui::RepairController::problemsChecked, &wait, &QEventLoop::quit);
                repair->checkProblems->trigger();
                if (repair->isChecking())
                    wait.exec();
                const auto& list = repair->problemsModel()->problems();
                auto first = std::find_if(list.begin(), list.end(), [](const trajfill::Problem& p) {
                    return p.severity == trajfill::Severity::Error && p.fix != trajfill::FixKind::Inspect;
                });
                if (first == list.end())
                    first = list.begin();
                if (first != list.end()) {
                    repair->dock()->selectProblem(static_cast<int>(first - list.begin()));
                    if (fix)
                        repair->previewFix(*first);
                }
            }
            QWidget* target = &w;
            if (evaluate) {
                auto* ev = w.openEvaluation();
                ev->resize(size);
                target = ev;
                QObject::connect(ev, &trajfill::ui::EvaluationWindow::finished, ev, [&, ev](bool) {
                    ev->selectCell(20, 0, 0); // 20-frame gaps, first marker, first method
                    QTimer::singleShot(400, ev, [&, ev] {
                        const bool saved = ev->grab().save(screenshot);
                        std::fprintf(saved ? stdout : stderr, "%s %s\n", saved ? "wrote" : "could not write",
                            qPrintable(screenshot));
                        QApplication::exit(saved ? 0 : 1);
                    });
                });
                ev->run();
                return;
            }
            QTimer::singleShot(400, &w, [&, target] {
                while (w.fillController()->isComputing())
                    QApplication::processEvents(QEventLoop::WaitForMoreEvents, 50);
                QApplication::processEvents();
                const bool saved = target->grab().save(screenshot);
                std::fprintf(
                    saved ? stdout : stderr, "%s %s\n", saved ? "wrote" : "could not write", qPrintable(screenshot));
                QApplication::exit(saved ? 0 : 1);
            });
        });
    }
    w.show();
    if (!files.isEmpty())
        w.openFile(files.front()); // a recovery file of that trial is offered when it has loaded
    else if (screenshot.isEmpty())
        QTimer::singleShot(0, &w, [&w] { w.recovery()->offerAtStartup(); });
    return app.exec();
}
