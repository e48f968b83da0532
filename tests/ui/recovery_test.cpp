// SPDX-License-Identifier: GPL-3.0-or-later
// Crash recovery, as a user meets it: the editor is killed (SIGKILL) with unsaved fills, started
// again, offers the edits, and puts them back bit for bit; a file changed on disk while open is
// not overwritten without asking. The killed editor is this test binary run again with --child.
#include "document.h"
#include "fill/fill_controller.h"
#include "io/file_controller.h"
#include "io/recovery_controller.h"
#include "main_window.h"
#include "ui_test_support.h"

#include <trajfill/gaps/gaps.h>
#include <trajfill/io/formats.h>

#include <QAction>
#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QProcess>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>

#include <cstdio>

using namespace trajfill;
using namespace trajfill::ui;

namespace {

const char* kSample = TRAJFILL_SAMPLES_DIR "/PiG_Motion-FlatFoot-Hole.c3d";

/// Every sample of every marker, raw bytes: equal dumps are equal trials, bit for bit.
QByteArray dump(const Trial& t)
{
    QByteArray out;
    auto add = [&out](const auto& v) {
        out.append(reinterpret_cast<const char*>(v.data()), static_cast<qsizetype>(v.size() * sizeof(v[0])));
    };
    for (const Marker& m : t.markers) {
        add(m.traj.x);
        add(m.traj.y);
        add(m.traj.z);
        add(m.traj.valid);
        add(m.traj.residual);
    }
    out.append(QByteArray::number(static_cast<qulonglong>(t.fills.size())));
    return out;
}

/// A key as the user types it: to the widget with the focus (the window when none has it).
void press(MainWindow& w, Qt::Key key, Qt::KeyboardModifiers modifiers = Qt::NoModifier)
{
    QWidget* target = QApplication::focusWidget();
    QTest::keyClick(target ? target : static_cast<QWidget*>(&w), key, modifiers);
}

bool load(MainWindow& w, const QString& path)
{
    QSignalSpy spy(w.files(), &FileController::loadFinished);
    if (!w.openFile(path))
        return false;
    return spy.wait(60000) && spy.first().at(0).toBool();
}

/// The gaps of physical markers with frames on both sides, first three.
std::vector<Gap> interiorGaps(const Trial& t)
{
    std::vector<Gap> out;
    for (const Gap& g : findGaps(t))
        if (g.range.begin > 0 && g.range.end < static_cast<std::int64_t>(t.frameCount())
            && t.markers[g.marker].role == PointRole::Marker && out.size() < 3)
            out.push_back(g);
    return out;
}

/// The editor that will be killed: opens the trial, fills three gaps with real key presses
/// (Return applies the preview), waits for the recovery file, writes the expected samples, says
/// READY and runs on until killed.
int child(const QString& trial, const QString& expectedDump)
{
    MainWindow w;
    w.setInteractive(false);
    w.setMethod(QStringLiteral("linear"));
    w.recovery()->setDelayMs(200);
    w.resize(1200, 800);
    w.show();
    if (!QTest::qWaitForWindowExposed(&w) || !load(w, trial))
        return 2;
    for (const Gap& g : interiorGaps(w.document()->trial())) {
        w.selectGap(g.marker, g.range);
        QElapsedTimer t;
        t.start();
        while ((!w.fillController()->preview() || w.fillController()->isComputing()) && t.elapsed() < 30000)
            QTest::qWait(10);
        press(w, Qt::Key_Return);
    }
    if (w.document()->undoStack()->count() != 3)
        return 3;
    const QString journal = RecoveryController::recoveryFileFor(trial);
    QElapsedTimer t;
    t.start();
    while (!QFile::exists(journal) && t.elapsed() < 30000)
        QTest::qWait(20);
    QTest::qWait(400); // the last edit's journal too
    QFile out(expectedDump);
    if (!QFile::exists(journal) || !out.open(QIODevice::WriteOnly))
        return 4;
    out.write(dump(w.document()->trial()));
    out.close();
    std::printf("READY\n");
    std::fflush(stdout);
    return QApplication::exec();
}

} // namespace

class RecoveryTest : public QObject
{
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    QString m_trial;

    /// The bundled walk with three gaps punched into physical markers, written as C3D to m_trial
    /// (the editor opens it as a user's trial with gaps).
    bool writePunchedTrial()
    {
        auto r = readTrialFile(kSample);
        if (!r)
            return false;
        Trial t = std::move(r->trial);
        int punched = 0;
        for (std::size_t m = 0; m < t.markers.size() && punched < 3; ++m)
            if (t.markers[m].role == PointRole::Marker && t.markers[m].traj.validCount() == t.frameCount()) {
                for (std::int64_t f = 100 + 30 * punched; f < 112 + 30 * punched; ++f)
                    t.markers[m].traj.clear(f);
                ++punched;
            }
        return punched == 3 && writeTrialFile(t, m_trial.toStdString()).ok();
    }

    /// Run the child editor, make its fills, kill it with SIGKILL. Returns the expected dump.
    QByteArray killEditorWithUnsavedFills()
    {
        QProcess p;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert(QStringLiteral("TRAJFILL_RECOVERY_DIR"), m_dir.filePath(QStringLiteral("recovery")));
        p.setProcessEnvironment(env);
        const QString expected = m_dir.filePath(QStringLiteral("expected.bin"));
        p.start(QCoreApplication::applicationFilePath(), { QStringLiteral("--child"), m_trial, expected });
        if (!p.waitForStarted(30000))
            return {};
        QByteArray said;
        QElapsedTimer t;
        t.start();
        while (!said.contains("READY") && p.state() == QProcess::Running && t.elapsed() < 120000) {
            p.waitForReadyRead(1000);
            said += p.readAllStandardOutput();
        }
        if (!said.contains("READY")) {
            qWarning("child editor: exit %d, %s", p.exitCode(), p.readAllStandardError().constData());
            return {};
        }
        p.kill(); // SIGKILL: no destructor, no clean-up runs
        p.waitForFinished(30000);
        QFile f(expected);
        return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
    }

private slots:
    void initTestCase()
    {
        test::isolateSettings();
        QVERIFY(m_dir.isValid());
        qputenv("TRAJFILL_RECOVERY_DIR", m_dir.filePath(QStringLiteral("recovery")).toLocal8Bit());
    }

    void init()
    {
        QDir(m_dir.filePath(QStringLiteral("recovery"))).removeRecursively();
        m_trial = m_dir.filePath(QStringLiteral("walk.c3d"));
        QFile::remove(m_trial);
        QVERIFY(writePunchedTrial());
    }

    void killedEditorsFillsAreRestoredAtStartup()
    {
        const QByteArray expected = killEditorWithUnsavedFills();
        QVERIFY2(!expected.isEmpty(), "the child editor did not get to its fills");
        QVERIFY(QFile::exists(RecoveryController::recoveryFileFor(m_trial)));

        MainWindow w;
        w.setInteractive(false);
        QString asked;
        w.recovery()->setRestoreAnswer([&asked](const QString& q) {
            asked = q;
            return true;
        });
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QSignalSpy restored(w.recovery(), &RecoveryController::restoreFinished);
        QVERIFY(w.recovery()->offerAtStartup());
        QVERIFY(restored.wait(60000));
        QVERIFY(restored.first().at(0).toBool());
        QVERIFY2(asked.contains(QStringLiteral("walk.c3d")) && asked.contains(QStringLiteral("3 stretches")),
            qPrintable(asked));
        QCOMPARE(dump(w.document()->trial()), expected);
        QVERIFY(w.isWindowModified());

        // One undo step takes the restored edits back to the file as it is on disk.
        QByteArray onDisk;
        {
            auto r = readTrialFile(m_trial.toStdString());
            QVERIFY(r);
            onDisk = dump(r->trial);
        }
        QVERIFY(onDisk != expected);
        press(w, Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(dump(w.document()->trial()), onDisk);
        QVERIFY(!w.isWindowModified());
        QVERIFY(!QFile::exists(RecoveryController::recoveryFileFor(m_trial))); // clean again: nothing to recover
    }

    void reopeningTheTrialOffersItsEditsAndNoAnswerDiscardsThem()
    {
        const QByteArray expected = killEditorWithUnsavedFills();
        QVERIFY(!expected.isEmpty());
        {
            MainWindow w;
            w.setInteractive(false);
            w.recovery()->setRestoreAnswer([](const QString&) { return true; });
            w.show();
            QVERIFY(load(w, m_trial)); // opened by hand (File > Open, a recent file, the command line)
            QCOMPARE(dump(w.document()->trial()), expected);
            // Saved: nothing left to recover.
            QSignalSpy saved(w.files(), &FileController::saveFinished);
            w.action(QStringLiteral("actionSave"))->trigger();
            QVERIFY(!saved.isEmpty() && saved.first().at(0).toBool());
            QVERIFY(!QFile::exists(RecoveryController::recoveryFileFor(m_trial)));
        }
        QVERIFY(writePunchedTrial()); // new gaps, filled again by a new editor that is killed too
        const QByteArray expected2 = killEditorWithUnsavedFills();
        QVERIFY(!expected2.isEmpty());
        MainWindow w;
        w.setInteractive(false);
        w.recovery()->setRestoreAnswer([](const QString&) { return false; });
        w.show();
        QVERIFY(load(w, m_trial));
        QVERIFY(!w.isWindowModified());
        QVERIFY(dump(w.document()->trial()) != expected2);
        QVERIFY(!QFile::exists(RecoveryController::recoveryFileFor(m_trial))); // the user said no
    }

    void recoveryOfAnotherTrialIsRefusedAndKept()
    {
        const QByteArray expected = killEditorWithUnsavedFills();
        QVERIFY(!expected.isEmpty());
        // The file was replaced by another trial under the same name.
        QFile::remove(m_trial);
        QVERIFY(QFile::copy(QStringLiteral(TRAJFILL_SAMPLES_DIR "/walkingOptiTrack.c3d"), m_trial));
        MainWindow w;
        w.setInteractive(false);
        w.recovery()->setRestoreAnswer([](const QString&) { return true; });
        w.show();
        QSignalSpy restored(w.recovery(), &RecoveryController::restoreFinished);
        QVERIFY(load(w, m_trial));
        QVERIFY(!restored.isEmpty());
        QVERIFY(!restored.first().at(0).toBool());
        QVERIFY(restored.first().at(1).toString().contains(QStringLiteral("cannot be restored")));
        QVERIFY(!w.isWindowModified());
        QVERIFY(QFile::exists(RecoveryController::recoveryFileFor(m_trial) + QStringLiteral(".unused")));
    }

    void saveOverAFileChangedOnDiskAsksFirst()
    {
        MainWindow w;
        w.setInteractive(false);
        w.setMethod(QStringLiteral("linear"));
        w.show();
        QVERIFY(load(w, m_trial));
        const Gap g = interiorGaps(w.document()->trial()).front();
        w.selectGap(g.marker, g.range);
        QTRY_VERIFY(w.fillController()->preview() && !w.fillController()->isComputing());
        w.action(QStringLiteral("actionApply"))->trigger();
        QVERIFY(w.isWindowModified());
        // Another program writes the file meanwhile.
        QTest::qWait(20);
        {
            QFile f(m_trial);
            QVERIFY(f.open(QIODevice::Append));
            f.write("other program's bytes");
        }
        const QByteArray theirs = [this] {
            QFile f(m_trial);
            return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
        }();
        int asked = 0;
        bool answer = false;
        w.files()->setChangedOnDiskAnswer([&] {
            ++asked;
            return answer;
        });
        press(w, Qt::Key_S, Qt::ControlModifier);
        QCOMPARE(asked, 1);
        QVERIFY(w.isWindowModified()); // not saved
        {
            QFile f(m_trial);
            QVERIFY(f.open(QIODevice::ReadOnly));
            QCOMPARE(f.readAll(), theirs); // their work is still there
        }
        answer = true;
        press(w, Qt::Key_S, Qt::ControlModifier);
        QCOMPARE(asked, 2);
        QVERIFY(!w.isWindowModified());
        // Saved by us now: the next save does not ask.
        w.action(QStringLiteral("actionUndo"))->trigger();
        press(w, Qt::Key_S, Qt::ControlModifier);
        QCOMPARE(asked, 2);
    }
};

int main(int argc, char** argv)
{
    QApplication app(argc, argv);
    if (argc == 4 && QByteArray(argv[1]) == "--child") {
        test::isolateSettings();
        return child(QString::fromLocal8Bit(argv[2]), QString::fromLocal8Bit(argv[3]));
    }
    RecoveryTest t;
    return QTest::qExec(&t, argc, argv);
}

#include "recovery_test.moc"
