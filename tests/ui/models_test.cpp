// SPDX-License-Identifier: GPL-3.0-or-later
#include "compare/compare_model.h"
#include "document.h"
#include "fill/param_form.h"
#include "models/gap_table_model.h"
#include "models/marker_list_model.h"
#include "trial_builders.h"
#include "ui_test_support.h"

#include <trajfill/io/formats.h>
#include <trajfill/model/patch.h>

#include <QAbstractItemModelTester>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QSortFilterProxyModel>
#include <QSpinBox>
#include <QtTest>

using namespace trajfill;
using namespace trajfill::ui;

class ModelsTest : public QObject
{
    Q_OBJECT
private:
    /// 3 markers, 200 frames: M1 complete, M2 gaps [10,20) and [50,53), M3 gap [0,5) (at start).
    static Trial threeMarkers()
    {
        Trial t = test::makeHelix(200, 3);
        test::punch(t, 1, 10, 20);
        test::punch(t, 1, 50, 53);
        test::punch(t, 2, 0, 5);
        return t;
    }

private slots:
    void initTestCase() { test::isolateSettings(); }

    void markerListColumns()
    {
        Document doc;
        MarkerListModel model(&doc);
        QAbstractItemModelTester tester(&model, QAbstractItemModelTester::FailureReportingMode::QtTest);
        QCOMPARE(model.rowCount(), 0);
        doc.setTrial(threeMarkers(), QStringLiteral("synthetic"));
        QCOMPARE(model.rowCount(), 3);
        QCOMPARE(model.index(1, MarkerListModel::Label).data().toString(), QStringLiteral("M2"));
        QCOMPARE(model.index(1, MarkerListModel::Gaps).data().toInt(), 2);
        QCOMPARE(model.index(1, MarkerListModel::Longest).data().toInt(), 10);
        // 13 of 200 frames missing
        QCOMPARE(model.index(1, MarkerListModel::Missing).data().toString(), QStringLiteral("6.5"));
        QCOMPARE(model.index(0, MarkerListModel::Gaps).data().toString(), QString()); // complete: blank
        QVERIFY(model.index(1, 0).data(Qt::FontRole).value<QFont>().bold());
        QVERIFY(!model.index(0, 0).data(Qt::FontRole).isValid());
        QCOMPARE(model.index(1, MarkerListModel::Filled).data().toString(), QString());
    }

    void markerListFollowsFillsAndUndo()
    {
        Document doc;
        MarkerListModel model(&doc);
        QAbstractItemModelTester tester(&model, QAbstractItemModelTester::FailureReportingMode::QtTest);
        doc.setTrial(threeMarkers(), QStringLiteral("synthetic"));
        QSignalSpy changed(&model, &QAbstractItemModel::dataChanged);
        TrajectoryPatch p = TrajectoryPatch::filled(
            1, { 10, 20 }, std::vector<double>(10, 1.0), std::vector<double>(10, 2.0), std::vector<double>(10, 3.0));
        p.records = { FillRecord { "M2", { 10, 20 }, "linear", {}, {} } };
        doc.swapPatch(p);
        QCOMPARE(changed.count(), 1);
        QCOMPARE(changed.first().at(0).toModelIndex().row(), 1);
        QCOMPARE(model.index(1, MarkerListModel::Gaps).data().toInt(), 1);
        QCOMPARE(model.index(1, MarkerListModel::Longest).data().toInt(), 3);
        QVERIFY(model.filled(1));
        doc.swapPatch(p);
        QCOMPARE(model.index(1, MarkerListModel::Gaps).data().toInt(), 2);
        QVERIFY(!model.filled(1));
    }

    void markerListSortAndFilter()
    {
        Document doc;
        MarkerListModel model(&doc);
        QSortFilterProxyModel proxy;
        proxy.setSourceModel(&model);
        proxy.setSortRole(MarkerListModel::SortRole);
        proxy.setFilterCaseSensitivity(Qt::CaseInsensitive);
        QAbstractItemModelTester tester(&proxy, QAbstractItemModelTester::FailureReportingMode::QtTest);
        doc.setTrial(threeMarkers(), QStringLiteral("synthetic"));
        proxy.sort(MarkerListModel::Missing, Qt::DescendingOrder);
        QCOMPARE(proxy.index(0, 0).data().toString(), QStringLiteral("M2"));
        QCOMPARE(proxy.index(1, 0).data().toString(), QStringLiteral("M3"));
        QCOMPARE(proxy.index(2, 0).data().toString(), QStringLiteral("M1"));
        proxy.setFilterFixedString(QStringLiteral("m3"));
        QCOMPARE(proxy.rowCount(), 1);
        QCOMPARE(proxy.index(0, 0).data().toString(), QStringLiteral("M3"));
    }

    void gapTableRowsInFileNumbering()
    {
        Document doc;
        GapTableModel model(&doc);
        QAbstractItemModelTester tester(&model, QAbstractItemModelTester::FailureReportingMode::QtTest);
        Trial t = threeMarkers();
        t.firstFrame = 143; // as in the PiG walk
        doc.setTrial(std::move(t), QStringLiteral("synthetic"));
        QCOMPARE(model.rowCount(), 3); // all markers by default
        model.setMarker(1);
        QCOMPARE(model.rowCount(), 2);
        QCOMPARE(model.index(0, GapTableModel::Marker).data().toString(), QStringLiteral("M2"));
        QCOMPARE(model.index(0, GapTableModel::First).data().toLongLong(), 153LL);
        QCOMPARE(model.index(0, GapTableModel::Last).data().toLongLong(), 162LL);
        QCOMPARE(model.index(0, GapTableModel::Frames).data().toLongLong(), 10LL);
        QCOMPARE(model.index(0, GapTableModel::Milliseconds).data().toString(),
            QStringLiteral("100")); // 10 frames at 100 Hz
        QCOMPARE(model.index(0, GapTableModel::Status).data().toString(), QStringLiteral("open"));
        model.setMarker(2);
        QCOMPARE(model.rowCount(), 1);
        QCOMPARE(model.index(0, GapTableModel::Status).data().toString(), QStringLiteral("open (at start)"));
    }

    void gapTableStatusFilledAndRefused()
    {
        Document doc;
        GapTableModel model(&doc);
        QAbstractItemModelTester tester(&model, QAbstractItemModelTester::FailureReportingMode::QtTest);
        doc.setTrial(threeMarkers(), QStringLiteral("synthetic"));
        model.setMarker(1);
        doc.setRefusal(1, { 50, 53 }, QStringLiteral("needs more context"));
        QCOMPARE(
            model.index(1, GapTableModel::Status).data().toString(), QStringLiteral("refused: needs more context"));
        TrajectoryPatch p = TrajectoryPatch::filled(
            1, { 10, 20 }, std::vector<double>(10, 1.0), std::vector<double>(10, 2.0), std::vector<double>(10, 3.0));
        p.records = { FillRecord { "M2", { 10, 20 }, "cubic-spline", {}, {} } };
        doc.swapPatch(p);
        QCOMPARE(model.rowCount(), 2);
        QCOMPARE(model.index(0, GapTableModel::Status).data().toString(), QStringLiteral("filled by cubic-spline"));
        QCOMPARE(model.findRow(1, { 10, 20 }), 0);
        QCOMPARE(model.row(0).state, GapTableModel::State::Filled);
    }

    void gapTableMarksASuspectGapWithItsReason()
    {
        // The raw gait trial with RANK and RTIB exchanged over 30 frames and RANK missing at the
        // boundary: the gap is open, marked suspect, with the reason in the tooltip and an icon.
        auto read = readTrialFile(std::string(TRAJFILL_TEST_DATA_DIR) + "/c3d/gait-raw.c3d");
        QVERIFY(read.ok());
        Trial t = std::move(read).value().trial;
        const int rank = t.findMarker("RANK"), rtib = t.findMarker("RTIB");
        QVERIFY(rank >= 0 && rtib >= 0);
        auto& a = t.markers[static_cast<std::size_t>(rank)].traj;
        auto& b = t.markers[static_cast<std::size_t>(rtib)].traj;
        for (std::size_t f = 60; f < 90; ++f) {
            std::swap(a.x[f], b.x[f]);
            std::swap(a.y[f], b.y[f]);
            std::swap(a.z[f], b.z[f]);
        }
        for (std::int64_t f = 58; f < 62; ++f)
            a.clear(f);
        for (std::int64_t f = 20; f < 24; ++f) // an ordinary gap of the same marker
            a.clear(f);
        Document doc;
        GapTableModel model(&doc);
        QAbstractItemModelTester tester(&model, QAbstractItemModelTester::FailureReportingMode::QtTest);
        doc.setTrial(std::move(t), QStringLiteral("gait-raw swapped"));
        model.setMarker(rank);
        QCOMPARE(model.rowCount(), 2);
        QCOMPARE(model.index(0, GapTableModel::Status).data().toString(), QStringLiteral("open"));
        QVERIFY(model.row(0).suspect.isEmpty());
        QVERIFY(model.index(0, GapTableModel::Status).data(Qt::DecorationRole).isNull());
        QCOMPARE(model.index(1, GapTableModel::Status).data().toString(), QStringLiteral("open (suspect)"));
        QVERIFY2(model.row(1).suspect.startsWith(QStringLiteral("swap with RTIB after the gap")),
            qPrintable(model.row(1).suspect));
        const QString tip = model.index(1, GapTableModel::Status).data(Qt::ToolTipRole).toString();
        QVERIFY2(tip.contains(QStringLiteral("swap with RTIB")), qPrintable(tip));
        QVERIFY(!model.index(1, GapTableModel::Status).data(Qt::DecorationRole).isNull());
    }

    void compareModelBestRow()
    {
        CompareModel model;
        QAbstractItemModelTester tester(&model, QAbstractItemModelTester::FailureReportingMode::QtTest);
        std::vector<CompareModel::Row> rows(3);
        rows[0].id = QStringLiteral("a");
        rows[0].fills = true;
        rows[0].evaluated = true;
        rows[0].gaps = 10;
        rows[0].meanMm = 2.5;
        rows[1].id = QStringLiteral("b");
        rows[1].fills = true;
        rows[1].evaluated = true;
        rows[1].gaps = 10;
        rows[1].meanMm = 1.25;
        rows[2].id = QStringLiteral("c");
        rows[2].fills = false; // refuses this gap: never the best even with the lowest error
        rows[2].refusal = QStringLiteral("no donor");
        rows[2].evaluated = true;
        rows[2].gaps = 10;
        rows[2].meanMm = 0.5;
        model.setRows(rows);
        QCOMPARE(model.rowCount(), 3);
        QCOMPARE(model.bestRow(), 1);
        QCOMPARE(model.index(1, CompareModel::Mean).data().toString(), QStringLiteral("1.25"));
        QCOMPARE(model.index(2, CompareModel::Status).data().toString(), QStringLiteral("refused: no donor"));
    }

    void paramFormBuildsEveryKind()
    {
        std::vector<ParamSpec> specs(5);
        specs[0] = { "degree", "Degree", ParamSpec::Kind::Int, "5", 1, 9, {}, "" };
        specs[1] = { "tol", "Tolerance", ParamSpec::Kind::Double, "0.5", 0, 10, {}, "" };
        specs[2] = { "hold", "Hold ends", ParamSpec::Kind::Bool, "true", 0, 0, {}, "" };
        specs[3] = { "mode", "Mode", ParamSpec::Kind::Choice, "b", 0, 0, { "a", "b", "c" }, "" };
        specs[4] = { "donor", "Donor", ParamSpec::Kind::Marker, "", 0, 0, {}, "" };
        ParamForm form;
        QSignalSpy changed(&form, &ParamForm::changed);
        form.setSpecs(specs, { QStringLiteral("LASI"), QStringLiteral("RASI") });
        QCOMPARE(form.fieldCount(), 5);
        ParamValues v = form.values();
        QCOMPARE(v.integer("degree", 0), 5);
        QCOMPARE(v.number("tol", 0), 0.5);
        QCOMPARE(v.flag("hold", false), true);
        QCOMPARE(QString::fromStdString(v.text("mode")), QStringLiteral("b"));
        QCOMPARE(QString::fromStdString(v.text("donor", "x")), QString());
        qobject_cast<QSpinBox*>(form.field(QStringLiteral("degree")))->setValue(3);
        qobject_cast<QComboBox*>(form.field(QStringLiteral("donor")))->setCurrentIndex(2);
        QVERIFY(changed.count() >= 2);
        v = form.values();
        QCOMPARE(v.integer("degree", 0), 3);
        QCOMPARE(QString::fromStdString(v.text("donor")), QStringLiteral("RASI"));
        // The range of the spec is enforced by the widget.
        qobject_cast<QSpinBox*>(form.field(QStringLiteral("degree")))->setValue(42);
        QCOMPARE(form.values().integer("degree", 0), 9);
    }
};

QTEST_MAIN(ModelsTest)
#include "models_test.moc"
