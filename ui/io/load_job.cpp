// SPDX-License-Identifier: GPL-3.0-or-later
#include "io/load_job.h"

#include <QElapsedTimer>
#include <QMetaObject>
#include <QtConcurrent/QtConcurrentRun>

namespace trajfill::ui {

LoadJob::LoadJob(QObject* parent)
    : QObject(parent)
{
    connect(&m_watcher, &QFutureWatcher<std::shared_ptr<LoadResult>>::finished, this, [this] {
        auto r = m_watcher.result();
        m_result = r ? std::move(*r) : LoadResult {};
        emit finished();
    });
}

LoadJob::~LoadJob()
{
    if (m_shared)
        m_shared->cancel = true;
    m_watcher.waitForFinished();
}

LoadResult LoadJob::load(const QString& path, const std::function<bool(double)>& progress)
{
    LoadResult r;
    r.path = path;
    QElapsedTimer timer;
    timer.start();
    ReadOptions opt;
    opt.progress = progress;
    Result<ReadOutcome> read = readTrialFile(path.toStdString(), opt);
    r.milliseconds = static_cast<double>(timer.nsecsElapsed()) / 1e6;
    if (read.ok()) {
        r.outcome = std::move(read).value();
    } else {
        r.cancelled = read.error().code == ErrorCode::Cancelled;
        r.error = QString::fromStdString(read.error().describe());
    }
    return r;
}

void LoadJob::start(const QString& path)
{
    if (isRunning())
        return;
    m_shared = std::make_shared<Shared>();
    auto shared = m_shared;
    // The job waits for the worker in its destructor, so `this` outlives every queued call.
    auto report = [this, shared](double p) {
        const int permille = static_cast<int>(p * 1000.0);
        if (shared->lastPermille.exchange(permille) != permille)
            QMetaObject::invokeMethod(
                this, [this, permille] { emit progress(permille); }, Qt::QueuedConnection);
        return !shared->cancel.load();
    };
    m_watcher.setFuture(
        QtConcurrent::run([path, report]() { return std::make_shared<LoadResult>(load(path, report)); }));
}

bool LoadJob::isRunning() const
{
    return m_watcher.isRunning();
}

void LoadJob::cancel()
{
    if (m_shared)
        m_shared->cancel = true;
}

LoadResult LoadJob::takeResult()
{
    return std::move(m_result);
}

} // namespace trajfill::ui
