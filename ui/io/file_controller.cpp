// SPDX-License-Identifier: GPL-3.0-or-later
#include "io/file_controller.h"

#include "document.h"
#include "io/export_dialog.h"
#include "io/file_dialogs.h"
#include "io/load_job.h"

#include <trajfill/gaps/gaps.h>
#include <trajfill/io/formats.h>
#include <trajfill/model/compare.h>

#include <QCoreApplication>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMainWindow>
#include <QMenu>
#include <QMessageBox>
#include <QMimeData>
#include <QPlainTextEdit>
#include <QProgressDialog>
#include <QSettings>
#include <QToolButton>
#include <QVBoxLayout>

#include <cmath>

namespace trajfill::ui {

namespace {

constexpr int kMaxRecent = 8;

/// How closely a file read back must match, given how the format stores coordinates.
CompareOptions verifyOptions(const Trial& t, const QString& formatId, const WriteOptions& w)
{
    CompareOptions o;
    if (formatId == QLatin1String("c3d")) {
        const bool floats = !t.c3d || t.c3d->floatStorage;
        if (floats) {
            o.relTolerance = 1.2e-7; // one float rounding of a double
            o.absTolerance = 1e-9;
        } else {
            o.absTolerance = std::fabs(t.c3d->pointScale) * 0.5 + 1e-9;
            o.relTolerance = 1e-7;
        }
        o.compareParameters = t.c3d.has_value();
    } else {
        o.relTolerance = std::pow(10.0, 1 - w.precision);
        o.absTolerance = 1e-9;
        o.compareAnalog = false;
        o.compareEvents = false;
        o.compareParameters = false;
        o.compareFills = false;
        o.compareResiduals = false;
    }
    return o;
}

QString fileName(const QString& path)
{
    return QFileInfo(path).fileName();
}

} // namespace

FileController::FileController(Document* document, QMainWindow* window)
    : QObject(window)
    , m_document(document)
    , m_window(window)
    , m_load(new LoadJob(this))
    , m_recentMenu(new QMenu(tr("Open &Recent"), window))
    , m_warningsButton(new QToolButton(window))
{
    m_warningsButton->setObjectName(QStringLiteral("readerWarningsButton"));
    m_warningsButton->setAutoRaise(true);
    m_warningsButton->setToolButtonStyle(Qt::ToolButtonTextOnly);
    m_warningsButton->setVisible(false);
    connect(m_warningsButton, &QToolButton::clicked, this, &FileController::showReaderWarnings);
    setObjectName(QStringLiteral("fileController"));
    window->setAcceptDrops(true);
    window->installEventFilter(this);
    connect(m_load, &LoadJob::finished, this, &FileController::onLoadFinished);
    connect(m_load, &LoadJob::progress, this, [this](int permille) {
        if (m_progress)
            m_progress->setValue(permille);
    });
    // Warnings belong to the file they came with: a new trial starts without.
    connect(document, &Document::trialOpened, this, [this] { setWarnings({}); });
    updateRecentMenu();
}

FileController::~FileController() = default;

QString FileController::findSampleTrial()
{
    QStringList dirs;
    const QString exe = QCoreApplication::applicationDirPath();
    dirs << exe + QStringLiteral("/samples") << exe + QStringLiteral("/../share/trajfill/samples")
         << exe + QStringLiteral("/../resources/samples") << exe + QStringLiteral("/../../resources/samples");
#ifdef TRAJFILL_SAMPLES_DIR
    dirs << QStringLiteral(TRAJFILL_SAMPLES_DIR);
#endif
    for (const QString& d : dirs) {
        // The default trial has real interior gaps (see resources/samples/PROVENANCE.md).
        const QString preferred = QDir(d).filePath(QStringLiteral("walkingOptiTrack.c3d"));
        if (QFileInfo::exists(preferred))
            return QDir::cleanPath(preferred);
    }
    for (const QString& d : dirs) {
        const QStringList found = QDir(d).entryList(readablePatterns(), QDir::Files, QDir::Name);
        if (!found.isEmpty())
            return QDir::cleanPath(QDir(d).filePath(found.front()));
    }
    return {};
}

// ---- settings and recent files -----------------------------------------------------------

void FileController::readSettings(const QSettings& s)
{
    m_recent = s.value(QStringLiteral("recentFiles")).toStringList();
    m_lastFolder = s.value(QStringLiteral("lastFolder")).toString();
    updateRecentMenu();
}

void FileController::writeSettings(QSettings& s) const
{
    s.setValue(QStringLiteral("recentFiles"), m_recent);
    s.setValue(QStringLiteral("lastFolder"), m_lastFolder);
}

void FileController::updateRecentMenu()
{
    m_recentMenu->clear();
    for (const QString& path : m_recent) {
        QAction* a = m_recentMenu->addAction(QDir::toNativeSeparators(path));
        connect(a, &QAction::triggered, this, [this, path] { openFile(path); });
    }
    m_recentMenu->setEnabled(!m_recent.isEmpty());
}

void FileController::addRecent(const QString& path)
{
    const QString abs = QFileInfo(path).absoluteFilePath();
    m_recent.removeAll(abs);
    m_recent.prepend(abs);
    while (m_recent.size() > kMaxRecent)
        m_recent.removeLast();
    m_lastFolder = QFileInfo(abs).absolutePath();
    updateRecentMenu();
    QSettings s;
    writeSettings(s);
}

// ---- open --------------------------------------------------------------------------------

bool FileController::maybeSave()
{
    if (!m_document->isModified())
        return true;
    int answer = QMessageBox::Discard;
    if (m_interactive) {
        answer = QMessageBox::question(m_window, tr("Unsaved changes"),
            tr("%1 has unsaved changes. Save them first?").arg(m_document->displayName()),
            QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
    } else if (m_unsavedAnswer) {
        answer = m_unsavedAnswer();
    }
    if (answer == QMessageBox::Save)
        return save();
    return answer == QMessageBox::Discard;
}

void FileController::open()
{
    if (!maybeSave())
        return;
    const QString path = QFileDialog::getOpenFileName(m_window, tr("Open trial"), m_lastFolder, openFilter());
    if (!path.isEmpty())
        openFile(path);
}

void FileController::openSample()
{
    const QString s = findSampleTrial();
    if (s.isEmpty())
        emit reported(tr("No sample trial was found next to the program."), true);
    else
        openFile(s);
}

bool FileController::openFile(const QString& path)
{
    if (m_load->isRunning()) {
        emit reported(tr("Still loading %1.").arg(m_pendingPath), false);
        return false;
    }
    if (!maybeSave())
        return false;
    m_pendingPath = path;
    emit busy(tr("Loading %1...").arg(fileName(path)));
    if (m_interactive) {
        m_progress = new QProgressDialog(tr("Reading %1...").arg(fileName(path)), tr("Cancel"), 0, 1000, m_window);
        m_progress->setObjectName(QStringLiteral("loadProgress"));
        m_progress->setWindowModality(Qt::WindowModal);
        m_progress->setMinimumDuration(400);
        m_progress->setAutoClose(false);
        m_progress->setAutoReset(false);
        m_progress->setValue(0);
        connect(m_progress, &QProgressDialog::canceled, m_load, &LoadJob::cancel);
    }
    m_load->start(path);
    return true;
}

void FileController::closeProgress()
{
    // Gone at once, not by deleteLater(): the error box that may follow runs its own event loop,
    // where a deferred delete never happens and the dialog's show timer would put it over the box.
    delete m_progress;
    m_progress = nullptr;
}

void FileController::onLoadFinished()
{
    closeProgress();
    LoadResult r = m_load->takeResult();
    if (!r.outcome) {
        const QString msg = r.cancelled ? tr("Loading %1 was cancelled.").arg(fileName(r.path))
                                        : tr("Could not open %1:\n%2").arg(fileName(r.path), r.error);
        emit reported(msg, !r.cancelled);
        emit loadFinished(false, msg);
        return;
    }
    const auto readerWarnings = r.outcome->warnings;
    m_stamp = stampOf(r.path);
    m_document->setTrial(std::move(r.outcome->trial), r.path);
    addRecent(r.path);
    const Trial& t = m_document->trial();
    QString msg = tr("Opened %1: %2 markers, %3 frames at %4 Hz, %5 gaps (%6 ms).")
                      .arg(fileName(r.path))
                      .arg(t.markers.size())
                      .arg(t.frameCount())
                      .arg(t.frameRate)
                      .arg(findGaps(t).size())
                      .arg(r.milliseconds, 0, 'f', 0);
    QStringList warnings;
    for (const auto& w : readerWarnings)
        warnings << QString::fromStdString(w);
    if (!warnings.isEmpty()) {
        // The status bar shows the first line only: it names the first warning; the rest are
        // one click away (the status bar button or Trial > Reader Warnings).
        QString first = warnings.front().simplified();
        if (first.size() > 140)
            first = first.left(139) + QChar(0x2026);
        msg += warnings.size() == 1
            ? tr(" 1 warning: %1").arg(first)
            : tr(" %1 warnings, the first: %2 (Trial > Reader Warnings lists all)").arg(warnings.size()).arg(first);
        for (const QString& w : warnings)
            msg += QStringLiteral("\n") + w;
    }
    setWarnings(warnings);
    emit reported(msg, false);
    emit loadFinished(true, msg);
}

bool FileController::eventFilter(QObject* watched, QEvent* event)
{
    if (watched == m_window && event->type() == QEvent::DragEnter) {
        auto* e = static_cast<QDragEnterEvent*>(event);
        if (e->mimeData()->hasUrls() && !e->mimeData()->urls().isEmpty() && e->mimeData()->urls().front().isLocalFile())
            e->acceptProposedAction();
        return true;
    }
    if (watched == m_window && event->type() == QEvent::Drop) {
        auto* e = static_cast<QDropEvent*>(event);
        const auto urls = e->mimeData()->urls();
        if (urls.isEmpty() || !urls.front().isLocalFile())
            return true;
        e->acceptProposedAction();
        openFile(urls.front().toLocalFile());
        return true;
    }
    return QObject::eventFilter(watched, event);
}

// ---- reader warnings ---------------------------------------------------------------------

void FileController::setWarnings(const QStringList& warnings)
{
    if (warnings == m_warnings)
        return;
    m_warnings = warnings;
    m_warningsButton->setVisible(!warnings.isEmpty());
    m_warningsButton->setText(
        warnings.size() == 1 ? tr("1 reader warning") : tr("%1 reader warnings").arg(warnings.size()));
    m_warningsButton->setToolTip(warnings.join(QLatin1Char('\n')));
    emit readerWarningsChanged(m_warnings);
}

QDialog* FileController::showReaderWarnings()
{
    if (m_warnings.isEmpty())
        return nullptr;
    if (auto* old = m_window->findChild<QDialog*>(QStringLiteral("readerWarningsDialog")))
        old->close();
    auto* dialog = new QDialog(m_window);
    dialog->setObjectName(QStringLiteral("readerWarningsDialog"));
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    dialog->setWindowTitle(tr("Reader warnings - %1").arg(m_document->displayName()));
    auto* l = new QVBoxLayout(dialog);
    l->addWidget(
        new QLabel(tr("Reading %1 gave %2 warning(s):").arg(m_document->displayName()).arg(m_warnings.size()), dialog));
    auto* text = new QPlainTextEdit(dialog);
    text->setObjectName(QStringLiteral("readerWarningsText"));
    text->setReadOnly(true);
    text->setLineWrapMode(QPlainTextEdit::WidgetWidth);
    QStringList lines;
    for (int i = 0; i < m_warnings.size(); ++i)
        lines << QStringLiteral("%1. %2").arg(i + 1).arg(m_warnings[i]);
    text->setPlainText(lines.join(QLatin1Char('\n')));
    l->addWidget(text);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, dialog);
    connect(buttons, &QDialogButtonBox::rejected, dialog, &QDialog::close);
    l->addWidget(buttons);
    dialog->resize(720, 360);
    dialog->show();
    return dialog;
}

// ---- save and export ---------------------------------------------------------------------

FileController::DiskStamp FileController::stampOf(const QString& path)
{
    const QFileInfo fi(path);
    if (!fi.exists())
        return {};
    return { fi.size(), fi.lastModified() };
}

bool FileController::save()
{
    if (!m_document->hasTrial())
        return false;
    const QString path = m_document->path();
    const bool c3d = m_document->trial().source.format == "c3d"
        || QFileInfo(path).suffix().compare(QLatin1String("c3d"), Qt::CaseInsensitive) == 0;
    if (path.isEmpty() || !c3d)
        return saveAs();
    return saveTo(path, QStringLiteral("c3d"), false);
}

bool FileController::saveAs()
{
    if (!m_document->hasTrial())
        return false;
    QString suggestion = m_document->path();
    if (QFileInfo(suggestion).suffix().compare(QLatin1String("c3d"), Qt::CaseInsensitive) != 0)
        suggestion = QFileInfo(suggestion).path() + QLatin1Char('/') + QFileInfo(suggestion).completeBaseName()
            + QStringLiteral(".c3d");
    QString path =
        QFileDialog::getSaveFileName(m_window, tr("Save trial as C3D"), suggestion, saveFilter(QStringLiteral("c3d")));
    if (path.isEmpty())
        return false;
    if (QFileInfo(path).suffix().isEmpty())
        path += QStringLiteral(".c3d");
    return saveTo(path, QStringLiteral("c3d"), false);
}

void FileController::exportText()
{
    if (!m_document->hasTrial())
        return;
    ExportDialog dialog(m_window);
    if (dialog.exec() != QDialog::Accepted)
        return;
    const QString id = dialog.formatId();
    const QString base =
        QFileInfo(m_document->path()).path() + QLatin1Char('/') + QFileInfo(m_document->path()).completeBaseName();
    QString path = QFileDialog::getSaveFileName(
        m_window, tr("Export"), base + QStringLiteral("_filled.") + defaultExtension(id), saveFilter(id));
    if (path.isEmpty())
        return;
    const WriteOptions opts = dialog.options();
    const Status st = writeTrialFile(m_document->trial(), path.toStdString(), id.toStdString(), opts);
    if (!st.ok()) {
        emit reported(
            tr("Could not export %1:\n%2").arg(fileName(path), QString::fromStdString(st.error().describe())), true);
        return;
    }
    Result<ReadOutcome> back = readTrialFile(path.toStdString());
    if (!back.ok()) {
        emit reported(tr("Exported %1, but it cannot be read back: %2")
                          .arg(fileName(path), QString::fromStdString(back.error().describe())),
            true);
        return;
    }
    const CompareReport cmp =
        compareTrials(m_document->trial(), back->trial, verifyOptions(m_document->trial(), id, opts));
    emit reported(cmp.same()
            ? tr("Exported and verified %1: %2").arg(fileName(path), QString::fromStdString(cmp.summary()))
            : tr("Exported %1; reading it back shows %2").arg(fileName(path), QString::fromStdString(cmp.summary())),
        !cmp.same());
}

bool FileController::saveTo(const QString& path, const QString& formatId, bool exportOnly)
{
    if (!m_document->hasTrial())
        return false;
    const bool overDocument = !m_document->path().isEmpty()
        && QFileInfo(path).absoluteFilePath() == QFileInfo(m_document->path()).absoluteFilePath();
    if (overDocument && m_stamp.size >= 0 && QFileInfo::exists(path) && !(stampOf(path) == m_stamp)) {
        // Another program wrote the file since TrajFill read it: saving would silently drop its work.
        const QString question = tr("%1 has changed on disk since TrajFill read it (another program wrote it).\n"
                                    "Overwrite it with the trial as it is here? Its new content will be lost.")
                                     .arg(fileName(path));
        bool overwrite = false;
        if (m_interactive)
            overwrite = QMessageBox::warning(m_window, tr("File changed on disk"), question,
                            QMessageBox::Save | QMessageBox::Cancel, QMessageBox::Cancel)
                == QMessageBox::Save;
        else
            overwrite = m_changedOnDiskAnswer && m_changedOnDiskAnswer();
        if (!overwrite) {
            const QString msg = tr("Not saved: %1 has changed on disk since it was read. Use Save As to keep both.")
                                    .arg(fileName(path));
            emit reported(msg, false);
            emit saveFinished(false, false, msg);
            return false;
        }
    }
    WriteOptions opts;
    std::vector<std::string> writerWarnings;
    opts.warnings = &writerWarnings;
    const Status st = writeTrialFile(m_document->trial(), path.toStdString(), formatId.toStdString(), opts);
    if (!st.ok()) {
        const QString msg = tr("Could not save %1:\n%2\nThe document is unchanged.")
                                .arg(fileName(path), QString::fromStdString(st.error().describe()));
        emit reported(msg, true);
        emit saveFinished(false, false, msg);
        return false;
    }
    bool verified = false;
    QString msg;
    Result<ReadOutcome> back = readTrialFile(path.toStdString());
    if (!back.ok()) {
        msg = tr("Saved %1, but it cannot be read back: %2")
                  .arg(fileName(path), QString::fromStdString(back.error().describe()));
    } else {
        const CompareReport cmp =
            compareTrials(m_document->trial(), back->trial, verifyOptions(m_document->trial(), formatId, opts));
        verified = cmp.same();
        msg = verified
            ? tr("Saved and verified %1: %2").arg(fileName(path), QString::fromStdString(cmp.summary()))
            : tr("Saved %1, but reading it back shows %2").arg(fileName(path), QString::fromStdString(cmp.summary()));
    }
    for (const std::string& w : writerWarnings)
        msg += QStringLiteral("\n") + tr("Note: %1").arg(QString::fromStdString(w));
    if (!exportOnly && formatId == QLatin1String("c3d")) {
        m_stamp = stampOf(path);
        m_document->setPath(path);
        m_document->markSaved();
        addRecent(path);
    }
    emit reported(msg, !verified);
    emit saveFinished(true, verified, msg);
    return true;
}

} // namespace trajfill::ui
