// SPDX-License-Identifier: GPL-3.0-or-later
#include "compare/compare_model.h"
#include "compare/compare_view.h"
#include "document.h"
#include "eval/eval_table_model.h"
#include "eval/evaluation_window.h"
#include "fill/fill_controller.h"
#include "fill/fill_panel.h"
#include "main_window.h"
#include "plot/trace_plot_widget.h"
#include "style/method_palette.h"
#include "trial_builders.h"
#include "ui_test_support.h"

#include <trajfill/eval/evaluation.h>
#include <trajfill/eval/evaluation_csv.h>
#include <trajfill/fill/fill_method.h>

#include <QAbstractSpinBox>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QScrollBar>
#include <QSpinBox>
#include <QTableView>
#include <QTemporaryDir>
#include <QUndoStack>
#include <QtTest>

#include <set>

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
        // Each fill is drawn over the traces, joined to the measured frames either side of the gap.
        QCOMPARE(w.tracePlot()->series().overlays().size(), std::size_t(filling));
        for (std::size_t k = 0; k < w.tracePlot()->series().overlays().size(); ++k)
            for (int c = 0; c < 3; ++c)
                QCOMPARE(w.tracePlot()->series().overlay(k, c).size(), std::size_t(20 + 2));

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
        QVERIFY(w.tracePlot()->series().overlays().empty());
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
        QCOMPARE(w.tracePlot()->series().overlays().size(), w.compareView()->overlays().size());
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
        const QByteArray csvText = csv.readAll();
        QCOMPARE(csvText.count('\n'), qsizetype(1 + 2 * 2 * 3)); // header + markers x lengths x methods
        // Written by core's evaluationCsv, the CLI's writer: the same bytes, the same columns.
        QVERIFY(ev.report());
        QCOMPARE(csvText, QByteArray::fromStdString(evaluationCsv(*ev.report())));
        QVERIFY(csvText.startsWith(kEvaluationCsvHeader));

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

    void everyMethodHasItsOwnLookInCompareAndEvaluation()
    {
        MainWindow w;
        w.setInteractive(false);
        w.document()->setTrial(walkLike(), QStringLiteral("synthetic"));
        w.showCompare(true);
        w.compareView()->setTestGapCount(5);
        w.selectGap(0, { 240, 260 });
        const MethodPalette& palette = MethodPalette::builtin();
        std::set<std::pair<QRgb, int>> seen;
        CompareModel* model = w.compareView()->model();
        for (int r = 0; r < model->rowCount(); ++r) {
            const CompareModel::Row& row = model->row(r);
            const MethodStyle s = palette.style(row.id.toStdString());
            QCOMPARE(row.color, s.color);
            QCOMPARE(row.dash, s.dash);
            QVERIFY2(seen.insert({ row.color.rgb(), static_cast<int>(row.dash) }).second, qPrintable(row.id));
        }
        QVERIFY(!w.compareView()->overlays().empty());
        for (const auto& o : w.compareView()->overlays()) {
            const MethodStyle s = palette.style(o.name.toStdString()); // named by the method id
            QCOMPARE(o.color, s.color);
            QCOMPARE(o.dash, s.dash);
        }
        // The evaluation plot (and so its exported figures) draws each method the same way.
        Document doc;
        doc.setTrial(walkLike(), QStringLiteral("walk.c3d"));
        EvaluationWindow ev(&doc);
        const std::vector<std::string> methods = { "linear", "rigid-body", "lagrange5", "pca" };
        ev.configure({ "RBHD" }, { 5 }, 3, 1, methods);
        QSignalSpy done(&ev, &EvaluationWindow::finished);
        ev.run();
        QVERIFY(done.wait(60000));
        QCOMPARE(ev.errorGraphCount(), 4);
        for (int i = 0; i < 4; ++i) {
            // Columns and graphs follow the method list (registry order).
            const std::string& id = ev.report()->config.methods[static_cast<std::size_t>(i)].id;
            QVERIFY(std::find(methods.begin(), methods.end(), id) != methods.end());
            QVERIFY2(ev.errorGraphStyle(i) == palette.style(id), id.c_str());
        }
    }

    void refusingSomeTestGapsIsNeverBestOverFillingAll()
    {
        // Compare: the lowest mean over 3 of 10 test gaps does not beat a method that filled all 10.
        CompareModel compare;
        std::vector<CompareModel::Row> rows(3);
        rows[0].id = QStringLiteral("partial");
        rows[0].fills = rows[0].evaluated = true;
        rows[0].meanMm = 0.2;
        rows[0].gaps = 10;
        rows[0].failures = 7;
        rows[1].id = QStringLiteral("complete");
        rows[1].fills = rows[1].evaluated = true;
        rows[1].meanMm = 1.5;
        rows[1].gaps = 10;
        rows[2].id = QStringLiteral("worse");
        rows[2].fills = rows[2].evaluated = true;
        rows[2].meanMm = 2.5;
        rows[2].gaps = 10;
        compare.setRows(rows);
        QCOMPARE(compare.bestRow(), 1);
        rows[1].failures = rows[2].failures = 1; // nobody filled all: the lowest mean wins
        compare.setRows(rows);
        QCOMPARE(compare.bestRow(), 0);

        // Evaluation table: the same rule, the refusals counted in the cell, the marks explained.
        auto report = std::make_shared<EvalReport>();
        report->config.gapLengths = { 10 };
        report->config.methods = { EvalMethod { "linear", {}, {} }, EvalMethod { "cubic-spline", {}, {} },
            EvalMethod { "pchip", {}, {} } };
        for (std::size_t m = 0; m < 3; ++m) {
            EvalStats s;
            s.marker = 0;
            s.markerLabel = "LANK";
            s.methodIndex = m;
            s.method = report->config.methods[m].id;
            s.gapFrames = 10;
            s.gaps = 20;
            s.failures = m == 0 ? 4 : 0;
            s.meanMm = m == 0 ? 0.3 : (m == 1 ? 1.2 : 0.9);
            report->stats.push_back(s);
        }
        EvalTableModel model;
        model.setReport(report);
        QCOMPARE(model.bestColumn(0), 2); // pchip: the lowest of those that filled all 20
        QVERIFY(model.index(0, 2).data(Qt::FontRole).value<QFont>().bold());
        QVERIFY(!model.index(0, 0).data(Qt::FontRole).value<QFont>().bold());
        QCOMPARE(model.index(0, 0).data().toString(), QStringLiteral("0.30 *4"));
        QCOMPARE(model.index(0, 1).data().toString(), QStringLiteral("1.20"));
        QVERIFY(EvalTableModel::legendText().contains(QStringLiteral("*N")));

        Document doc;
        doc.setTrial(walkLike(), QStringLiteral("walk.c3d"));
        EvaluationWindow ev(&doc);
        ev.resize(1500, 950);
        ev.show();
        QVERIFY(QTest::qWaitForWindowExposed(&ev));
        auto* legend = ev.findChild<QLabel*>(QStringLiteral("evalTableLegend"));
        QVERIFY(legend);
        QVERIFY(legend->isVisible()); // in plain sight, not only in a tooltip
        QCOMPARE(legend->text(), EvalTableModel::legendText());
    }

    void evaluationSelectsNoDuplicateMethodByDefault()
    {
        Document doc;
        doc.setTrial(walkLike(), QStringLiteral("walk.c3d"));
        EvaluationWindow ev(&doc);
        const std::vector<std::string> chosen = ev.selectedMethodIds();
        QCOMPARE(chosen, EvaluationWindow::defaultMethodIds());
        auto has = [&](const char* id) { return std::find(chosen.begin(), chosen.end(), id) != chosen.end(); };
        QVERIFY(has("lagrange5"));
        QVERIFY(!has("lagrange")); // at its default degree 5 it is "Lagrange, degree 5" again
        QVERIFY(!has("auto")); // opt in: it re-runs every method
        QVERIFY(has("linear") && has("lagrange2") && has("cubic-spline") && has("pca"));
        // No two selected methods fill a gap identically.
        Trial t = walkLike();
        std::vector<std::vector<double>> fills;
        for (const std::string& id : chosen) {
            FillRequest req;
            req.trial = &t;
            req.marker = 0;
            req.gap = { 240, 260 };
            Result<FillOutcome> r = builtinFillMethods().find(id)->fill(req);
            if (!r.ok())
                continue;
            std::vector<double> xyz = r->patch.x;
            xyz.insert(xyz.end(), r->patch.y.begin(), r->patch.y.end());
            xyz.insert(xyz.end(), r->patch.z.begin(), r->patch.z.end());
            QVERIFY2(std::find(fills.begin(), fills.end(), xyz) == fills.end(), id.c_str());
            fills.push_back(std::move(xyz));
        }
        // The table's column headers are all different.
        std::set<std::string> labels;
        for (const EvalMethod& m : ev.config().methods)
            QVERIFY(labels.insert(m.displayLabel()).second);
    }

    void compareKeepsThePlotsReadableAt1024x700()
    {
        MainWindow w;
        w.setInteractive(false);
        w.resize(1024, 700);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        w.document()->setTrial(walkLike(), QStringLiteral("synthetic"));
        w.showCompare(true);
        w.compareView()->setTestGapCount(5);
        w.selectGap(0, { 240, 260 });
        QVERIFY(!w.compareView()->overlays().empty());
        TracePlotWidget* plot = w.tracePlot();
        // Each of the x, y, z plots keeps a readable height, with room for its tick labels.
        const int label = QFontMetrics(plot->font()).height();
        QTRY_VERIFY(plot->plotRectOf(2).height() >= 80);
        for (int c = 0; c < 3; ++c) {
            QVERIFY2(plot->plotRectOf(c).height() >= 80,
                qPrintable(QStringLiteral("plot %1: %2 px").arg(c).arg(plot->plotRectOf(c).height())));
            QTRY_VERIFY(plot->yTickPixels(c).size() >= 2);
            const std::vector<int> ticks = plot->yTickPixels(c);
            for (std::size_t k = 1; k < ticks.size(); ++k)
                QVERIFY2(ticks[k] - ticks[k - 1] >= label + 4,
                    qPrintable(QStringLiteral("plot %1: ticks %2 px apart").arg(c).arg(ticks[k] - ticks[k - 1])));
        }
        // Every method's name in the legend is whole (no "cubic-splin").
        QTRY_VERIFY(plot->legendEntriesFit());
        // The window is not forced wider than 1024 px, the plots keep half of it, and the fill
        // panel scrolls rather than squashing its fields (spin boxes were 5 px high).
        QCOMPARE(w.width(), 1024);
        QTRY_VERIFY(plot->width() >= 480);
        const auto fields = w.fillPanel()->findChildren<QAbstractSpinBox*>();
        QVERIFY(!fields.isEmpty());
        for (QAbstractSpinBox* f : fields)
            QVERIFY2(f->height() >= f->sizeHint().height() - 2,
                qPrintable(QStringLiteral("%1: %2 px").arg(f->objectName()).arg(f->height())));
        // The comparison table shows a few rows at least; more scroll.
        QTableView* table = w.compareView()->table();
        QVERIFY(table->isVisible());
        QVERIFY2(table->viewport()->height() >= 3 * table->verticalHeader()->defaultSectionSize(),
            qPrintable(QStringLiteral("%1 px").arg(table->viewport()->height())));
        // Its columns show their whole text.
        for (int c = 0; c < table->model()->columnCount(); ++c) {
            const QString head = table->model()->headerData(c, Qt::Horizontal).toString();
            QVERIFY2(table->horizontalHeader()->sectionSize(c) >= QFontMetrics(table->font()).horizontalAdvance(head),
                qPrintable(head));
        }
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
