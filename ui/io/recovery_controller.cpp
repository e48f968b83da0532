// SPDX-License-Identifier: GPL-3.0-or-later
#include "io/recovery_controller.h"

#include "commands/apply_fill_command.h"
#include "commands/trial_properties_command.h"
#include "document.h"
#include "io/file_controller.h"

#include <trajfill/io/formats.h>

#include <QCoreApplication>
#include <QCryptographicHash>
#include <QDateTime>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QMessageBox>
#include <QSettings>
#include <QStandardPaths>
#include <QTimer>
#include <QUndoStack>
#include <QWidget>

#include <algorithm>
#include <span>

namespace trajfill::ui {
namespace {

constexpr int kDefaultDelayMs = 5000;
constexpr qint64 kMaxJournalBytes = qint64(4) << 30;

QString suffix()
{
    return QStringLiteral(".trajfill-recovery");
}

Result<RecoveryJournal> readJournal(const QString& file)
{
    QFile f(file);
    if (!f.open(QIODevice::ReadOnly))
        return makeError(ErrorCode::Io, file.toStdString() + ": " + f.errorString().toStdString());
    if (f.size() > kMaxJournalBytes)
        return makeError(
            ErrorCode::Unsupported, file.toStdString() + ": larger than any recovery file TrajFill writes");
    const QByteArray bytes = f.readAll();
    return decodeRecoveryJournal(
        std::as_bytes(std::span(bytes.constData(), static_cast<std::size_t>(bytes.size()))), file.toStdString());
}

/// Move a recovery file that cannot be used out of the way (kept, never offered again).
void setAside(const QString& file)
{
    QFile::remove(file + QStringLiteral(".unused"));
    QFile::rename(file, file + QStringLiteral(".unused"));
}

QString editCount(const RecoveryJournal& j)
{
    const auto n = static_cast<qulonglong>(j.patches.size());
    return n == 1 ? QCoreApplication::translate("RecoveryController", "the changes to 1 stretch of a marker")
                  : QCoreApplication::translate("RecoveryController", "the changes to %1 stretches of markers").arg(n);
}

} // namespace

RecoveryController::RecoveryController(Document* document, FileController* files, QWidget* window)
    : QObject(window)
    , m_document(document)
    , m_files(files)
    , m_window(window)
    , m_timer(new QTimer(this))
{
    m_timer->setSingleShot(true);
    m_timer->setInterval(
        QSettings().value(QStringLiteral("recovery/delaySeconds"), kDefaultDelayMs / 1000).toInt() * 1000);
    connect(m_timer, &QTimer::timeout, this, [this] { writeNow(); });
    connect(m_document, &Document::trajectoryChanged, this, &RecoveryController::schedule);
    connect(m_document, &Document::propertiesChanged, this, &RecoveryController::schedule);
    connect(m_document, &Document::modifiedChanged, this, [this](bool modified) {
        if (modified)
            schedule();
        else
            removeJournal(); // saved, undone back to the file, closed or replaced by another trial
    });
    connect(m_files, &FileController::loadFinished, this, [this](bool ok, const QString&) { onLoadFinished(ok); });
}

RecoveryController::~RecoveryController()
{
    removeJournal();
}

QString RecoveryController::recoveryDir()
{
    const QString env = qEnvironmentVariable("TRAJFILL_RECOVERY_DIR");
    if (!env.isEmpty())
        return env;
    return QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + QStringLiteral("/recovery");
}

QString RecoveryController::recoveryFileFor(const QString& trialPath)
{
    const QByteArray key = QFileInfo(trialPath).absoluteFilePath().toUtf8();
    const QString hash = QString::fromLatin1(QCryptographicHash::hash(key, QCryptographicHash::Sha1).toHex().left(16));
    return recoveryDir() + QLatin1Char('/') + QFileInfo(trialPath).completeBaseName() + QLatin1Char('-') + hash
        + suffix();
}

void RecoveryController::setDelayMs(int ms)
{
    m_timer->setInterval(std::max(0, ms));
}

int RecoveryController::delayMs() const
{
    return m_timer->interval();
}

void RecoveryController::setEnabled(bool enabled)
{
    m_enabled = enabled;
    if (!enabled)
        m_timer->stop();
}

void RecoveryController::schedule()
{
    if (!m_enabled || !m_document->hasTrial() || m_document->path().isEmpty() || !m_document->isModified())
        return;
    if (!m_timer->isActive())
        m_timer->start();
}

bool RecoveryController::writeNow()
{
    m_timer->stop();
    if (!m_enabled || !m_document->hasTrial() || m_document->path().isEmpty() || !m_document->isModified())
        return false;
    m_journalPath = recoveryFileFor(m_document->path());
    RecoveryJournal j = makeRecoveryJournal(m_document->trial(), m_document->touchedRanges());
    j.sourcePath = QFileInfo(m_document->path()).absoluteFilePath().toStdString();
    const FileController::DiskStamp stamp = m_files->diskStamp();
    j.sourceSize = static_cast<std::uint64_t>(std::max<qint64>(0, stamp.size));
    j.sourceModified = stamp.modified.isValid() ? stamp.modified.toMSecsSinceEpoch() * 1000000 : 0;
    QDir().mkpath(recoveryDir());
    const auto bytes = encodeRecoveryJournal(j);
    const Status st = writeFileAtomic(m_journalPath.toStdString(), bytes);
    if (!st.ok()) {
        emit reported(
            tr("Could not write the crash-recovery file: %1").arg(QString::fromStdString(st.error().describe())),
            false);
        return false;
    }
    return true;
}

void RecoveryController::removeJournal()
{
    m_timer->stop();
    if (m_enabled && !m_journalPath.isEmpty())
        QFile::remove(m_journalPath);
    m_journalPath.clear();
}

bool RecoveryController::ask(const QString& question)
{
    if (!m_interactive)
        return m_restoreAnswer && m_restoreAnswer(question);
    return QMessageBox::question(
               m_window, tr("Restore unsaved edits"), question, QMessageBox::Yes | QMessageBox::No, QMessageBox::Yes)
        == QMessageBox::Yes;
}

bool RecoveryController::offerAtStartup()
{
    if (!m_enabled)
        return false;
    const QDir dir(recoveryDir());
    const QStringList files = dir.entryList({ QStringLiteral("*") + suffix() }, QDir::Files);
    QString newest;
    std::optional<RecoveryJournal> newestJournal;
    for (const QString& name : files) {
        const QString file = dir.filePath(name);
        auto j = readJournal(file);
        if (!j) {
            emit reported(tr("A crash-recovery file cannot be used and was set aside: %1")
                              .arg(QString::fromStdString(j.error().describe())),
                false);
            setAside(file);
            continue;
        }
        if (!newestJournal || j->writtenAt > newestJournal->writtenAt) {
            newest = file;
            newestJournal = std::move(j).value();
        }
    }
    if (!newestJournal)
        return false;
    const QString trial = QString::fromStdString(newestJournal->sourcePath);
    const QString when =
        QDateTime::fromSecsSinceEpoch(newestJournal->writtenAt).toString(QStringLiteral("yyyy-MM-dd HH:mm"));
    if (!QFileInfo::exists(trial)) {
        emit reported(tr("TrajFill closed without saving edits to %1 (%2), but the file is gone; the recovery "
                         "file is kept as %3.")
                          .arg(trial, when, newest + QStringLiteral(".unused")),
            false);
        setAside(newest);
        return false;
    }
    const QString question = tr("TrajFill closed without saving %1 of %2 (last kept at %3).\n\n"
                                "Open the trial and restore them?")
                                 .arg(editCount(*newestJournal), QFileInfo(trial).fileName(), when);
    if (!ask(question)) {
        QFile::remove(newest);
        return false;
    }
    m_acceptedFor = QFileInfo(trial).absoluteFilePath();
    return m_files->openFile(trial);
}

void RecoveryController::onLoadFinished(bool ok)
{
    if (!m_enabled || !ok || !m_document->hasTrial())
        return;
    const QString path = QFileInfo(m_document->path()).absoluteFilePath();
    const bool accepted = m_acceptedFor == path;
    m_acceptedFor.clear();
    const QString file = recoveryFileFor(path);
    if (!QFileInfo::exists(file))
        return;
    auto j = readJournal(file);
    if (!j) {
        emit reported(tr("The crash-recovery file of %1 cannot be used and was set aside: %2")
                          .arg(QFileInfo(path).fileName(), QString::fromStdString(j.error().describe())),
            false);
        setAside(file);
        return;
    }
    if (!accepted) {
        const QString when = QDateTime::fromSecsSinceEpoch(j->writtenAt).toString(QStringLiteral("yyyy-MM-dd HH:mm"));
        if (!ask(tr("TrajFill closed without saving %1 of %2 (last kept at %3).\n\nRestore them?")
                     .arg(editCount(*j), QFileInfo(path).fileName(), when))) {
            QFile::remove(file);
            emit restoreFinished(false, tr("Unsaved edits of %1 discarded.").arg(QFileInfo(path).fileName()));
            return;
        }
    }
    restore(*j, file);
}

void RecoveryController::restore(const RecoveryJournal& journal, const QString& file)
{
    const QString name = QFileInfo(m_document->path()).fileName();
    const std::string why = recoveryMismatch(journal, m_document->trial());
    if (!why.empty()) {
        setAside(file);
        const QString msg = tr("The unsaved edits of %1 cannot be restored: %2. The recovery file is kept as %3.")
                                .arg(name, QString::fromStdString(why), file + QStringLiteral(".unused"));
        emit reported(msg, true);
        emit restoreFinished(false, msg);
        return;
    }
    std::string changed;
    const FileController::DiskStamp stamp = m_files->diskStamp();
    if (journal.sourceSize != static_cast<std::uint64_t>(std::max<qint64>(0, stamp.size)))
        changed = " (the file has changed since; its points and frames still match)";
    auto* restoreCmd = new QUndoCommand(tr("Restore unsaved edits"));
    for (TrajectoryPatch& p : recoveryPatches(journal, m_document->trial()))
        new ApplyFillCommand(m_document, std::move(p), tr("Restore unsaved edits"), restoreCmd);
    const TrialProperties now = propertiesOf(m_document->trial());
    if (!(journal.properties == now))
        new TrialPropertiesCommand(m_document, now, journal.properties, restoreCmd);
    m_document->undoStack()->push(restoreCmd);
    m_journalPath = file; // still the recovery of this trial until it is saved
    const QString msg =
        tr("Restored %1 of %2%3; Undo takes them back.").arg(editCount(journal), name, QString::fromStdString(changed));
    emit reported(msg, false);
    emit restoreFinished(true, msg);
}

} // namespace trajfill::ui
