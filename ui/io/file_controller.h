// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QDateTime>
#include <QObject>
#include <QStringList>

#include <functional>

class QDialog;
class QMainWindow;
class QMenu;
class QProgressDialog;
class QSettings;
class QToolButton;

namespace trajfill::ui {

class Document;
class LoadJob;

/// The window's files: open (off the GUI thread, with a progress dialog), drag and drop onto
/// the window, save, save as, export, the recent files, "save changes?", and the reader's
/// warnings about the open file. Reports through reported(); the window shows the message.
class FileController : public QObject
{
    Q_OBJECT
public:
    FileController(Document* document, QMainWindow* window);
    ~FileController() override;

    /// Off: no dialogs (tests, screenshots); the answer to "save changes?" is setUnsavedAnswer's.
    void setInteractive(bool interactive) { m_interactive = interactive; }
    bool isInteractive() const { return m_interactive; }
    /// Answer for "save changes?" when not interactive (default Discard).
    void setUnsavedAnswer(std::function<int()> answer) { m_unsavedAnswer = std::move(answer); }
    /// Answer for "the file changed on disk; overwrite it?" when not interactive (default: no).
    void setChangedOnDiskAnswer(std::function<bool()> answer) { m_changedOnDiskAnswer = std::move(answer); }

    /// Size and modification time of the open document's file when it was read or last saved
    /// (size -1 when there is none): a save over a file changed since then asks first.
    struct DiskStamp
    {
        qint64 size = -1;
        QDateTime modified;
        bool operator==(const DiskStamp&) const = default;
    };
    DiskStamp diskStamp() const { return m_stamp; }
    static DiskStamp stampOf(const QString& path);

    /// Start loading a file off the GUI thread; emits loadFinished(). False if refused now
    /// (unsaved changes kept by the user, or a load already running).
    bool openFile(const QString& path);
    /// Ask for a file and open it.
    void open();
    void openSample();
    bool save();
    bool saveAs();
    void exportText();
    /// Write the document; after writing, read the file back and compare. C3D saves mark the
    /// document clean. Returns false when the write failed (the document is unchanged).
    bool saveTo(const QString& path, const QString& formatId, bool exportOnly);
    /// Ask Save / Discard / Cancel if there are unsaved changes. True = go on.
    bool maybeSave();

    QMenu* recentMenu() const { return m_recentMenu; }
    void readSettings(const QSettings& settings);
    void writeSettings(QSettings& settings) const;

    /// Every warning the reader gave for the open file (empty for documents set directly).
    QStringList readerWarnings() const { return m_warnings; }
    /// "3 reader warnings" for the status bar; shown only when there are some, opens the list.
    QToolButton* warningsButton() const { return m_warningsButton; }
    /// List all reader warnings in a non-modal dialog (nullptr when there are none).
    QDialog* showReaderWarnings();

    /// The bundled sample trial next to the program (or in the source tree), or empty.
    static QString findSampleTrial();

signals:
    void loadFinished(bool ok, const QString& message);
    void saveFinished(bool ok, bool verified, const QString& message);
    /// A message for the user; errors deserve a box when interactive.
    void reported(const QString& message, bool error);
    /// A passing note for the status bar ("Loading ...").
    void busy(const QString& message);
    void readerWarningsChanged(const QStringList& warnings);

protected:
    /// Drag and drop of a local file onto the window opens it.
    bool eventFilter(QObject* watched, QEvent* event) override;

private:
    void onLoadFinished();
    void closeProgress();
    void addRecent(const QString& path);
    void updateRecentMenu();
    void setWarnings(const QStringList& warnings);

    Document* m_document;
    QMainWindow* m_window;
    LoadJob* m_load;
    QMenu* m_recentMenu;
    QToolButton* m_warningsButton;
    QProgressDialog* m_progress = nullptr;
    QStringList m_recent;
    QStringList m_warnings;
    QString m_lastFolder;
    QString m_pendingPath;
    bool m_interactive = true;
    std::function<int()> m_unsavedAnswer;
    std::function<bool()> m_changedOnDiskAnswer;
    DiskStamp m_stamp;
};

} // namespace trajfill::ui
