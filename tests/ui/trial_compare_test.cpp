// SPDX-License-Identifier: GPL-3.0-or-later
// compareTrials (core/src/model/compare.cpp), the check the editor runs after every save.
#include "trial_builders.h"
#include "ui_test_support.h"

#include <trajfill/io/formats.h>
#include <trajfill/model/compare.h>

#include <QTemporaryDir>
#include <QtTest>

using namespace trajfill;

class TrialCompareTest : public QObject
{
    Q_OBJECT
private slots:
    void identicalTrials()
    {
        const Trial a = test::makeHelix(100, 2);
        const CompareReport r = compareTrials(a, a);
        QVERIFY(r.same());
        QCOMPARE(r.samplesCompared, std::size_t(200));
        QVERIFY(QString::fromStdString(r.summary()).startsWith(QStringLiteral("identical")));
    }

    void namesEveryKindOfDifference()
    {
        const Trial a = test::makeHelix(100, 2);
        Trial b = a;
        b.markers[1].label = "RENAMED";
        b.markers[0].traj.x[10] += 0.5;
        b.markers[0].traj.clear(20);
        b.frameRate = 120;
        b.events.push_back(Event { "Foot Strike", "Left", "", 0.5, "" });
        const CompareReport r = compareTrials(a, b);
        QCOMPARE(r.total, std::size_t(5));
        const QString s = QString::fromStdString(r.summary());
        QVERIFY2(s.contains(QStringLiteral("label \"M2\" vs \"RENAMED\"")), qPrintable(s));
        QVERIFY2(s.contains(QStringLiteral("frame 11: x")), qPrintable(s)); // file numbering (first frame 1)
        QVERIFY2(s.contains(QStringLiteral("frame 21: valid vs missing")), qPrintable(s));
        QVERIFY2(s.contains(QStringLiteral("frame rate 100 Hz vs 120 Hz")), qPrintable(s));
        QVERIFY2(s.contains(QStringLiteral("event count 0 vs 1")), qPrintable(s));
    }

    void toleranceAndCap()
    {
        const Trial a = test::makeHelix(100, 1);
        Trial b = a;
        for (auto& v : b.markers[0].traj.x)
            v = static_cast<double>(static_cast<float>(v)); // one float rounding
        QVERIFY(!compareTrials(a, b).same());
        CompareOptions o;
        o.relTolerance = 1.2e-7;
        QVERIFY(compareTrials(a, b, o).same());
        for (auto& v : b.markers[0].traj.y)
            v += 1.0;
        o.maxReported = 3;
        const CompareReport r = compareTrials(a, b, o);
        QCOMPARE(r.total, std::size_t(100));
        QCOMPARE(r.differences.size(), std::size_t(3));
        QVERIFY(QString::fromStdString(r.summary()).contains(QStringLiteral("and 97 more")));
    }

    void parametersOrderAndValues()
    {
        Trial a = test::makeHelix(10, 1);
        C3dMeta meta;
        C3dMeta::Item g;
        g.isGroup = true;
        g.groupId = 1;
        g.name = "POINT";
        C3dMeta::Item p1;
        p1.groupId = 1;
        p1.name = "X_SCREEN";
        p1.type = -1;
        p1.dims = { 2 };
        p1.data = { '+', 'X' };
        C3dMeta::Item p2 = p1;
        p2.name = "Y_SCREEN";
        p2.data = { '+', 'Z' };
        meta.items = { g, p1, p2 };
        a.c3d = meta;
        Trial b = a;
        QVERIFY(compareTrials(a, b).same());
        b.c3d->items[2].data = { '+', 'Y' };
        CompareReport r = compareTrials(a, b);
        QCOMPARE(r.total, std::size_t(1));
        QVERIFY(QString::fromStdString(r.summary()).contains(QStringLiteral("POINT:Y_SCREEN: value differs")));
        b = a;
        std::swap(b.c3d->items[1], b.c3d->items[2]);
        r = compareTrials(a, b);
        QVERIFY2(QString::fromStdString(r.summary()).contains(QStringLiteral("out of its original order")),
            r.summary().c_str());
        // A required parameter the writer adds is a note, not a difference.
        b = a;
        C3dMeta::Item rate = p1;
        rate.name = "RATE";
        rate.type = 4;
        rate.dims = {};
        rate.data = { 0, 0, 0xc8, 0x42 };
        b.c3d->items.push_back(rate);
        r = compareTrials(a, b);
        QVERIFY(r.same());
        QCOMPARE(r.notes.size(), std::size_t(1));
    }

    void realSampleRoundTrip()
    {
        // The bundled Elite trial through the core reader and writer, as the editor saves it.
        const std::string in = TRAJFILL_SAMPLES_DIR "/561xxa01_anonym.C3D";
        Result<ReadOutcome> r = readTrialFile(in);
        if (!r.ok() && r.error().code == ErrorCode::Unsupported)
            QSKIP("no C3D reader in this build");
        QVERIFY2(r.ok(), r.ok() ? "" : r.error().message.c_str());
        QTemporaryDir dir;
        const std::string out = dir.filePath(QStringLiteral("rt.c3d")).toStdString();
        const Status w = writeTrialFile(r->trial, out);
        QVERIFY2(w.ok(), w.ok() ? "" : w.error().message.c_str());
        Result<ReadOutcome> back = readTrialFile(out);
        QVERIFY2(back.ok(), back.ok() ? "" : back.error().message.c_str());
        const CompareReport cmp = compareTrials(r->trial, back->trial);
        QVERIFY2(cmp.same(), cmp.summary().c_str());
        QCOMPARE(cmp.samplesCompared, std::size_t(34 * 361 - 982)); // PROVENANCE.md: 982 missing samples
        // And a difference is caught: the same file with one sample moved by 1 mm.
        Trial moved = back->trial;
        moved.markers[0].traj.x[100] += 1.0;
        QCOMPARE(compareTrials(r->trial, moved).total, std::size_t(1));
    }
};

QTEST_MAIN(TrialCompareTest)
#include "trial_compare_test.moc"
