// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/io/recovery_journal.h>

#include <QObject>
#include <QString>

#include <functional>
#include <optional>

class QTimer;
class QWidget;

namespace trajfill::ui {

class Document;
class FileController;

/// Crash recovery. A few seconds after each edit the open trial's edit journal (the samples the
/// edits set, not a copy of the trial: trajfill/io/recovery_journal.h) is written to a recovery
/// file under the application's data folder; a save that leaves the document clean, a close and a
/// discard remove it. When a trial is opened that has a recovery file (TrajFill was killed, or the
/// machine went down, with unsaved edits), the user is offered to restore the edits, as one undo
/// step; at start-up the newest recovery file is offered even before its trial is opened.
class RecoveryController : public QObject
{
    Q_OBJECT
public:
    RecoveryController(Document* document, FileController* files, QWidget* window);
    /// A normal end (the window closes after Save or Discard) leaves no recovery file.
    ~RecoveryController() override;

    /// The folder of recovery files: $TRAJFILL_RECOVERY_DIR, else <app data>/recovery.
    static QString recoveryDir();
    /// The recovery file of a trial path.
    static QString recoveryFileFor(const QString& trialPath);

    /// Seconds from an edit to the journal being written (default 5; setting recovery/delaySeconds).
    void setDelayMs(int ms);
    int delayMs() const;
    /// Write the journal now (when the document has unsaved edits); false when it could not be.
    bool writeNow();

    /// Off: no recovery file is written, read or removed (screenshot and measuring runs).
    void setEnabled(bool enabled);
    bool isEnabled() const { return m_enabled; }

    /// Answer to "restore the unsaved edits?" when not interactive (default: no, and the file is removed).
    void setInteractive(bool interactive) { m_interactive = interactive; }
    void setRestoreAnswer(std::function<bool(const QString& question)> answer) { m_restoreAnswer = std::move(answer); }

    /// At start-up: when a recovery file exists and no file is about to be opened, offer the newest
    /// one and open its trial. Returns true when a load was started.
    bool offerAtStartup();

signals:
    void reported(const QString& message, bool error);
    /// The edits of a recovery file were put back (restored = true) or refused.
    void restoreFinished(bool restored, const QString& message);

private:
    void schedule();
    void removeJournal();
    void onTrialSet();
    void onLoadFinished(bool ok);
    bool ask(const QString& question);
    void restore(const RecoveryJournal& journal, const QString& file);

    Document* m_document;
    FileController* m_files;
    QWidget* m_window;
    QTimer* m_timer;
    QString m_journalPath; ///< the recovery file of the open trial
    bool m_interactive = true;
    bool m_enabled = true;
    std::function<bool(const QString&)> m_restoreAnswer;
    QString m_acceptedFor; ///< trial path whose recovery the user accepted at start-up
};

} // namespace trajfill::ui
