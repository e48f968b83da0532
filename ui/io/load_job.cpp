// SPDX-License-Identifier: GPL-3.0-or-later
#include "io/load_job.h"

#include <QElapsedTimer>

namespace trajfill::ui {

LoadJob::LoadJob(QObject* parent)
    : QObject(parent)
{
    m_job.setProgressHandler([this](int permille) { emit progress(permille); });
}

LoadJob::~LoadJob()
{
    m_job.cancel();
    m_job.waitForFinished();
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
    m_job.start([path](JobControl& control) { return load(path, control.callback()); },
        [this](LoadResult r) {
            m_result = std::move(r);
            emit finished();
        });
}

bool LoadJob::isRunning() const
{
    return m_job.isRunning();
}

void LoadJob::cancel()
{
    m_job.cancel();
}

LoadResult LoadJob::takeResult()
{
    return std::move(m_result);
}

} // namespace trajfill::ui
