// SPDX-License-Identifier: GPL-3.0-or-later
#include "compare/compare_model.h"
#include "compare/compare_view.h"
#include "document.h"
#include "eval/eval_table_model.h"
#include "eval/evaluation_window.h"
#include "fill/fill_controller.h"
#include "main_window.h"
#include "plot/trace_plot_widget.h"
#include "trial_builders.h"
#include "ui_test_support.h"

#include <trajfill/eval/evaluation.h>
#include <trajfill/fill/fill_method.h>

#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QScrollBar>
#include <QSpinBox>
#include <QTableView>
#include <QTemporaryDir>
#include <QUndoStack>
#include <QtTest>

using namespace trajfill;
using namespace trajfill::ui;

class CompareTest : public QObject
{
    Q_OBJECT
private:
    static Trial walkLike()
    {
        // Three markers moving together (so inter-marker methods have donors), one gap.
        Trial t = test::makeTrial(500, { "LBHD", "RBHD", "LFHD" }, [](std::size_t m, std::size_t i) {
            const double s = static_cast<double>(i) * 0.02;
            return std::array<double, 3> { 1000 * s + 30.0 * static_cast<double>(m),
                50 * std::sin(3 * s) + 10.0 * static_cast<double>(m), 1600 + 20 * std::cos(6 * s) };
        });
        test::punch(t, 0, 240, 260);
        return t;
    }

private slots:
    void initTestCase() { test::isolateSettings(); }

    void oneRowAndOneOverlayPerMethod()
    {
        MainWindow w;
        w.setInteractive(false);
        w.document()->setTrial(walkLike(), QStringLiteral("synthetic"));
        w.showCompare(true);
        w.compareView()->setSeed(7);
        w.compareView()->setTestGapCount(15);
        w.selectGap(0, { 240, 260 });
        const auto& methods = builtinFillMethods().methods();
        CompareModel* model = w.compareView()->model();
        QCOMPARE(model->rowCount(), static_cast<int>(methods.size()));
        int filling = 0;
        for (int r = 0; r < model->rowCount(); ++r)
            filling += model->row(r).fills ? 1 : 0;
        QVERIFY(filling >= 1); // linear at least
        QCOMPARE(static_cast<int>(w.compareView()->overlays().size()), filling);
        QCOMPARE(w.tracePlot()->overlayGraphCount(), 3 * filling); // x, y and z of each

        // The numbers are the core evaluation's for the same seed and count.
        EvalConfig cfg;
        cfg.markers = { 0 };
        cfg.gapLengths = { 20 };
        cfg.gapsPerLength = 15;
        cfg.seed = 7;
        cfg.keepGapDetails = false;
        for (const auto& m : methods)
            cfg.methods.push_back(EvalMethod { m->id(), {}, {} });
        Result<EvalReport> report = evaluateFillMethods(w.document()->trial(), cfg);
        QVERIFY2(report.ok(), report.ok() ? "" : report.error().message.c_str());
        for (int r = 0; r < model->rowCount(); ++r) {
            const EvalStats* s = report->find(0, static_cast<std::size_t>(r), 20);
            QVERIFY(s);
            QCOMPARE(model->row(r).id, QString::fromStdString(methods[static_cast<std::size_t>(r)]->id()));
            if (s->gaps > s->failures) {
                QCOMPARE(model->row(r).meanMm, s->meanMm);
                QCOMPARE(model->row(r).maxMm, s->maxMm);
            }
        }
        // The best row is pre-selected.
        QCOMPARE(w.compareView()->selectedRow(), model->bestRow());

        // Leaving the mode leaves the document untouched.
        w.showCompare(false);
        QCOMPARE(w.document()->undoStack()->count(), 0);
        QVERIFY(!w.document()->trial().markers[0].traj.isValid(250));
        QCOMPARE(w.tracePlot()->overlayGraphCount(), 0);
    }

    void largeTrialsCompareOffTheGuiThread()
    {
        MainWindow w;
        w.setInteractive(false);
        w.document()->setTrial(walkLike(), QStringLiteral("synthetic"));
        w.compareView()->setAsyncThreshold(0);
        w.showCompare(true);
        w.selectGap(0, { 240, 260 });
        QVERIFY(w.compareView()->isComputing());
        QCOMPARE(w.compareView()->model()->rowCount(), 0);
        QTRY_VERIFY_WITH_TIMEOUT(!w.compareView()->isComputing(), 60000);
        QCOMPARE(w.compareView()->model()->rowCount(), static_cast<int>(builtinFillMethods().methods().size()));
        QVERIFY(!w.compareView()->overlays().empty());
        QCOMPARE(w.tracePlot()->overlayGraphCount(), 3 * static_cast<int>(w.compareView()->overlays().size()));
    }

    void applyingARowEqualsApplyingThatMethod()
    {
        MainWindow w;
        w.setInteractive(false);
        w.document()->setTrial(walkLike(), QStringLiteral("synthetic"));
        w.showCompare(true);
        w.selectGap(0, { 240, 260 });
        CompareModel* model = w.compareView()->model();
        for (int r = 0; r < model->rowCount(); ++r) {
            if (!model->row(r).fills)
                continue;
            const QString id = model->row(r).id;
            const FillMethod* fm = builtinFillMethods().find(id.toStdString());
            QVERIFY(fm);
            FillRequest req;
            req.trial = &w.document()->trial();
            req.marker = 0;
            req.gap = { 240, 260 };
            req.params = w.fillController()->params();
            Result<FillOutcome> expected = fm->fill(req);
            QVERIFY(expected.ok());

            w.compareView()->table()->selectRow(r);
            QPushButton* apply = nullptr;
            for (auto* b : w.compareView()->findChildren<QPushButton*>())
                if (b->text().startsWith(QStringLiteral("Apply")))
                    apply = b;
            QVERIFY(apply);
            apply->click();
            // auto applies its answer when its worker delivers it (the editor previews a fast
            // method meanwhile); the others at once.
            QTRY_COMPARE_WITH_TIMEOUT(w.document()->undoStack()->count(), 1, 30000);
            const Trajectory& tr = w.document()->trial().markers[0].traj;
            QVERIFY(test::sameBits(std::vector<double>(tr.x.begin() + 240, tr.x.begin() + 260), expected->patch.x));
            QVERIFY(test::sameBits(std::vector<double>(tr.z.begin() + 240, tr.z.begin() + 260), expected->patch.z));
            QCOMPARE(QString::fromStdString(w.document()->trial().fills.back().method).isEmpty(), false);
            w.document()->undoStack()->undo();
            w.document()->undoStack()->clear();
            w.selectGap(0, { 240, 260 });
        }
    }

    void evaluationModeTableEqualsCoreAndLeavesDocument()
    {
        Document doc;
        doc.setTrial(walkLike(), QStringLiteral("/tmp/walk like.c3d"));
        const Trial before = doc.trial();
        EvaluationWindow ev(&doc);
        const std::vector<std::string> methods = { "linear", "cubic-spline", "lagrange5" };
        ev.configure({ "RBHD", "LFHD" }, { 5, 12 }, 9, 42, methods);
        const EvalConfig cfg = ev.config();
        QCOMPARE(cfg.markers.size(), std::size_t(2));
        QCOMPARE(cfg.methods.size(), std::size_t(3));
        QSignalSpy done(&ev, &EvaluationWindow::finished);
        ev.run();
        QVERIFY(done.wait(60000));
        QVERIFY(done.first().at(0).toBool());
        QVERIFY(ev.report());

        // N methods -> N columns, one row per marker, numbers equal to the core for the same seed.
        EvalTableModel* model = ev.model();
        QCOMPARE(model->columnCount(), 3);
        QCOMPARE(model->rowCount(), 2);
        QCOMPARE(ev.errorGraphCount(), 3);
        Result<EvalReport> core = evaluateFillMethods(before, cfg);
        QVERIFY(core.ok());
        for (std::int64_t len : { 5, 12 }) {
            ev.selectCell(len, 0, 0);
            for (int r = 0; r < 2; ++r)
                for (int c = 0; c < 3; ++c) {
                    const EvalStats* mine = model->stats(r, c);
                    const EvalStats* ref = core->find(model->markerOfRow(r), static_cast<std::size_t>(c), len);
                    QVERIFY(mine && ref);
                    QCOMPARE(mine->meanMm, ref->meanMm);
                    QCOMPARE(mine->maxMm, ref->maxMm);
                    QCOMPARE(model->index(r, c).data(Qt::UserRole).toDouble(), ref->meanMm);
                }
        }
        model->setStatistic(EvalTableModel::Statistic::Max);
        QCOMPARE(model->index(0, 0).data(Qt::UserRole).toDouble(), model->stats(0, 0)->maxMm);

        QTemporaryDir dir;
        const QStringList files = ev.exportTo(dir.path());
        QVERIFY2(files.contains(QStringLiteral("walk_like_evaluation.csv")), qPrintable(files.join(',')));
        QVERIFY2(files.size() >= 5, qPrintable(files.join(','))); // csv + error png/pdf + gap png/pdf
        QFile csv(dir.filePath(QStringLiteral("walk_like_evaluation.csv")));
        QVERIFY(csv.open(QIODevice::ReadOnly));
        QCOMPARE(csv.readAll().count('\n'), qsizetype(1 + 2 * 2 * 3)); // header + markers x lengths x methods

        // Leaving the mode leaves the document untouched.
        QCOMPARE(doc.undoStack()->count(), 0);
        QVERIFY(test::sameTrajectory(doc.trial().markers[0].traj, before.markers[0].traj));
        QVERIFY(test::sameTrajectory(doc.trial().markers[1].traj, before.markers[1].traj));
    }

    void evaluationLayout()
    {
        Document doc;
        doc.setTrial(walkLike(), QStringLiteral("walk.c3d"));
        EvaluationWindow ev(&doc);
        ev.resize(1500, 950);
        ev.show();
        QVERIFY(QTest::qWaitForWindowExposed(&ev));
        ev.configure({ "RBHD", "LFHD" }, { 5, 12 }, 4, 1, { "linear", "cubic-spline", "lagrange5" });
        QSignalSpy done(&ev, &EvaluationWindow::finished);
        ev.run();
        QVERIFY(done.wait(60000));
        QVERIFY(done.first().at(0).toBool());
        ev.selectCell(12, 0, 0);
        QTest::qWait(50);
        // The table is as tall as its header and rows, no empty area below them.
        QTableView* table = ev.table();
        const int rows = table->verticalHeader()->length();
        const int natural = rows + table->horizontalHeader()->height() + 2 * table->frameWidth();
        QVERIFY2(table->height() >= natural
                && table->height() <= natural + table->horizontalScrollBar()->sizeHint().height(),
            qPrintable(QStringLiteral("%1 vs %2").arg(table->height()).arg(natural)));
        // The error plot and the gap viewer share the space below side by side, the viewer wider.
        QWidget* err = ev.errorPlotWidget();
        QWidget* gap = ev.gapPlotWidget();
        QVERIFY(err->mapTo(&ev, QPoint(0, 0)).x() + err->width() <= gap->mapTo(&ev, QPoint(0, 0)).x());
        QVERIFY2(
            gap->width() > err->width(), qPrintable(QStringLiteral("%1 vs %2").arg(gap->width()).arg(err->width())));
        QVERIFY(err->width() >= 350);
        QVERIFY2(gap->height() >= ev.height() / 2,
            qPrintable(QStringLiteral("%1 of %2").arg(gap->height()).arg(ev.height())));
        QVERIFY(ev.legendBesideData());
    }

    void evaluationSimultaneousMarkers()
    {
        Document doc;
        doc.setTrial(walkLike(), QStringLiteral("/tmp/walk like.c3d"));
        const Trial before = doc.trial();
        EvaluationWindow ev(&doc);
        auto* spin = ev.findChild<QSpinBox*>(QStringLiteral("simultaneousMarkers"));
        QVERIFY(spin);
        QCOMPARE(spin->value(), 1); // off by default
        QCOMPARE(ev.config().simultaneous, 1);
        bool labelled = false;
        for (const QLabel* l : ev.findChildren<QLabel*>())
            labelled = labelled || l->text() == QStringLiteral("Simultaneous markers");
        QVERIFY(labelled);
        ev.configure({ "RBHD" }, { 5, 12 }, 6, 3, { "linear", "pattern" }, 3);
        QCOMPARE(spin->value(), 3);
        const EvalConfig cfg = ev.config();
        QCOMPARE(cfg.simultaneous, 3);
        QSignalSpy done(&ev, &EvaluationWindow::finished);
        ev.run();
        QVERIFY(done.wait(60000));
        QVERIFY(done.first().at(0).toBool());
        const EvalReport* r = ev.report();
        QVERIFY(r);
        QCOMPARE(r->coBlanked.size(), std::size_t(1));
        QCOMPARE(r->coBlanked[0].labels.size(), std::size_t(2)); // LBHD and LFHD: the only other markers
        QVERIFY2(ev.status().contains(QStringLiteral("RBHD blanked with")), qPrintable(ev.status()));
        Result<EvalReport> core = evaluateFillMethods(before, cfg);
        QVERIFY(core.ok());
        for (std::int64_t len : { 5, 12 }) {
            const EvalStats* lin = r->find(1, 0, len);
            const EvalStats* pat = r->find(1, 1, len);
            QVERIFY(lin && pat);
            QCOMPARE(lin->simultaneous, 3);
            QCOMPARE(lin->meanMm, core->find(1, 0, len)->meanMm);
            // Both donors are missing with the target: pattern refuses every gap.
            QCOMPARE(pat->failures, pat->gaps);
            // No punched gap touches LBHD's real hole (240-260): the co-blanked truth is known.
            for (const auto& g : r->gaps)
                QVERIFY(g.range.end <= 240 || g.range.begin >= 260);
        }
        ev.selectCell(5, 0, 0);
        QTemporaryDir dir;
        ev.exportTo(dir.path());
        QFile csv(dir.filePath(QStringLiteral("walk_like_evaluation.csv")));
        QVERIFY(csv.open(QIODevice::ReadOnly));
        const QStringList lines = QString::fromUtf8(csv.readAll()).split(QLatin1Char('\n'), Qt::SkipEmptyParts);
        QVERIFY(lines.first().endsWith(QStringLiteral(",simultaneous")));
        QCOMPARE(lines.size(), 1 + 2 * 2);
        for (int i = 1; i < lines.size(); ++i)
            QVERIFY2(lines[i].endsWith(QStringLiteral(",3")), qPrintable(lines[i]));
        QCOMPARE(doc.undoStack()->count(), 0);
        QVERIFY(test::sameTrajectory(doc.trial().markers[0].traj, before.markers[0].traj));
        QVERIFY(test::sameTrajectory(doc.trial().markers[2].traj, before.markers[2].traj));
    }

    void evaluationCancels()
    {
        Document doc;
        doc.setTrial(test::makeHelix(20000, 3), QStringLiteral("long"));
        EvaluationWindow ev(&doc);
        ev.configure({ "M1", "M2", "M3" }, { 5, 10, 20, 40, 80 }, 1000, 1, { "cubic-spline", "lagrange5" });
        QSignalSpy done(&ev, &EvaluationWindow::finished);
        ev.run();
        QVERIFY(ev.isRunning());
        ev.cancel();
        QVERIFY(done.wait(60000));
        QVERIFY(!done.first().at(0).toBool());
        QVERIFY2(ev.status().contains(QStringLiteral("Cancelled")), qPrintable(ev.status()));
    }
};

QTEST_MAIN(CompareTest)
#include "compare_test.moc"
