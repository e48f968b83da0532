// SPDX-License-Identifier: GPL-3.0-or-later
// Help > About TrajFill, opened the way a person does (a mouse click on the menu bar and on the item, or
// Alt+H then A): it shows this build's version, the git commit it was built from (checked against the
// source tree's history) and the licences of TrajFill, QCustomPlot, Qt, Eigen, CLI11 and the samples.
#include "dialogs/about_dialog.h"
#include "main_window.h"
#include "ui_test_support.h"

#include <QAction>
#include <QApplication>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QPointer>
#include <QProcess>
#include <QRegularExpression>
#include <QTextDocument>
#include <QtTest>

#include <utility>
#include <vector>

using namespace trajfill;
using namespace trajfill::ui;

namespace {

QMenu* helpMenu(MainWindow& w)
{
    return w.menuBar()->findChild<QMenu*>(QStringLiteral("helpMenu"));
}

AboutDialog* shownAboutDialog(MainWindow& w)
{
    for (AboutDialog* d : w.findChildren<AboutDialog*>())
        if (d->isVisible())
            return d;
    return nullptr;
}

/// The label's text without markup.
QString plainText(const AboutDialog* d)
{
    QTextDocument doc;
    doc.setHtml(d->label()->text());
    return doc.toPlainText();
}

/// "git cat-file -t" of a name in the source tree ("" when git fails).
QString gitObjectType(const QString& name)
{
    QProcess git;
    git.start(QStringLiteral("git"),
        { QStringLiteral("-C"), QStringLiteral(TRAJFILL_SOURCE_DIR), QStringLiteral("cat-file"), QStringLiteral("-t"),
            name });
    if (!git.waitForFinished(10000) || git.exitStatus() != QProcess::NormalExit || git.exitCode() != 0)
        return {};
    return QString::fromUtf8(git.readAllStandardOutput()).trimmed();
}

/// True when the source tree is a git checkout git can read.
bool sourceIsGitCheckout()
{
    return gitObjectType(QStringLiteral("HEAD")) == QStringLiteral("commit");
}

} // namespace

class AboutTest : public QObject
{
    Q_OBJECT
private slots:
    void initTestCase() { test::isolateSettings(); }

    void helpMenuByMouseOpensAboutWithVersionCommitAndLicences()
    {
        MainWindow w;
        w.setInteractive(false);
        w.resize(1200, 800);
        w.show();
        QVERIFY(QTest::qWaitForWindowActive(&w));
        QMenu* help = helpMenu(w);
        QVERIFY(help);
        QCOMPARE(w.menuBar()->actions().last(), help->menuAction()); // Help is the last menu
        auto* about = help->findChild<QAction*>(QStringLiteral("actionAbout"));
        QVERIFY(about && help->actions().contains(about));
        QCOMPARE(about->text(), QStringLiteral("&About TrajFill"));

        const QRect helpAt = w.menuBar()->actionGeometry(help->menuAction());
        QVERIFY(!helpAt.isEmpty());
        QTest::mouseClick(w.menuBar(), Qt::LeftButton, Qt::NoModifier, helpAt.center());
        QTRY_VERIFY(help->isVisible());
        QTest::mouseClick(help, Qt::LeftButton, Qt::NoModifier, help->actionGeometry(about).center());
        QTRY_VERIFY(shownAboutDialog(w));
        QPointer<AboutDialog> dialog = shownAboutDialog(w);
        QVERIFY(!help->isVisible());
        QCOMPARE(dialog->windowTitle(), QStringLiteral("About TrajFill"));
        // All of the text is shown: the label is laid out at least as large as its text needs.
        QTRY_VERIFY(dialog->label()->height() >= dialog->label()->sizeHint().height());
        QVERIFY(dialog->label()->width() >= dialog->label()->sizeHint().width());
        QVERIFY(dialog->rect().contains(dialog->label()->geometry()));

        const QString text = plainText(dialog);
        QVERIFY2(text.contains(QStringLiteral("TrajFill " TRAJFILL_PROJECT_VERSION)), qPrintable(text));
        // Each library (with its version as this build sees it) beside its licence, in one table row.
        const QString html = dialog->label()->text();
        const QString qt = QRegularExpression::escape(QLatin1String(qVersion()));
        const std::vector<std::pair<QString, QString>> rows {
            { QStringLiteral("TrajFill"), QStringLiteral("GNU GPL 3.0 or later \\(GPL-3.0-or-later\\)") },
            { QStringLiteral("QCustomPlot \\d+\\.\\d+\\.\\d+"), QStringLiteral("GNU GPL 3.0 \\(GPL-3.0\\)") },
            { QStringLiteral("Qt ") + qt, QStringLiteral("GNU LGPL 3.0 \\(LGPL-3.0\\)") },
            { QStringLiteral("Eigen \\d+\\.\\d+\\.\\d+"), QStringLiteral("Mozilla Public License 2.0 \\(MPL-2.0\\)") },
            { QStringLiteral("CLI11 \\(trajfill-cli only\\)"), QStringLiteral("BSD 3-Clause \\(BSD-3-Clause\\)") },
            { QStringLiteral("walkingOptiTrack.c3d"), QStringLiteral("Kinetics Toolkit, Apache-2.0 .*") },
            { QStringLiteral("PiG_Motion-FlatFoot-Hole.c3d"), QStringLiteral("BTKData, BSD 3-Clause .*") },
            { QStringLiteral("561xxa01_anonym.C3D"), QStringLiteral("BTKData, BSD 3-Clause .*") },
        };
        for (const auto& [what, licence] : rows) {
            const QRegularExpression row(QStringLiteral("<tr><td>") + what + QStringLiteral("</td><td>(&nbsp;)*")
                    + licence + QStringLiteral("</td></tr>"),
                QRegularExpression::InvertedGreedinessOption);
            QVERIFY2(row.match(html).hasMatch(),
                qPrintable(QStringLiteral("no row %1 | %2 in:\n%3").arg(what, licence, html)));
        }

        // The commit: what `git describe --always --dirty` said at configure time, a commit of this history.
        const QRegularExpressionMatch m = QRegularExpression(QStringLiteral("Built from commit (\\S+)")).match(text);
        QVERIFY2(m.hasMatch(), qPrintable(text));
        QString commit = m.captured(1);
        QCOMPARE(commit, AboutDialog::commit());
        if (sourceIsGitCheckout()) {
            if (commit.endsWith(QStringLiteral("-dirty")))
                commit.chop(6);
            const qsizetype g = commit.lastIndexOf(QStringLiteral("-g")); // tag-N-gHASH
            if (g >= 0)
                commit = commit.mid(g + 2);
            QVERIFY2(
                QRegularExpression(QStringLiteral("^[0-9a-f]{7,40}$")).match(commit).hasMatch(), qPrintable(commit));
            QCOMPARE(gitObjectType(commit), QStringLiteral("commit"));
        } else {
            QCOMPARE(commit, QStringLiteral("unknown"));
        }

        // Escape closes it; asking again opens one dialog, not a second.
        QTest::keyClick(dialog, Qt::Key_Escape);
        QTRY_VERIFY(dialog.isNull() || !dialog->isVisible());
        about->trigger();
        about->trigger();
        QTRY_VERIFY(shownAboutDialog(w));
        QCOMPARE(w.findChildren<AboutDialog*>().size(), 1);
    }

    void altHThenAOpensAbout()
    {
        MainWindow w;
        w.setInteractive(false);
        w.resize(1200, 800);
        w.show();
        QVERIFY(QTest::qWaitForWindowActive(&w));
        QMenu* help = helpMenu(w);
        QVERIFY(help);
        QTest::keyClick(&w, Qt::Key_H, Qt::AltModifier);
        QTRY_VERIFY(help->isVisible());
        QTest::keyClick(help, Qt::Key_A);
        QTRY_VERIFY(shownAboutDialog(w));
        QVERIFY(plainText(shownAboutDialog(w)).contains(QStringLiteral("TrajFill " TRAJFILL_PROJECT_VERSION)));
    }
};

QTEST_MAIN(AboutTest)
#include "about_test.moc"
