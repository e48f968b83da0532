// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "util/background_job.h"

#include <trajfill/io/formats.h>

#include <QObject>
#include <QString>

#include <functional>
#include <optional>

namespace trajfill::ui {

/// What a load produced: the trial, or an error in plain words.
struct LoadResult
{
    QString path;
    std::optional<ReadOutcome> outcome;
    QString error;
    bool cancelled = false;
    double milliseconds = 0.0;
};

/// Reads a trial file on a worker thread (BackgroundJob) and hands the result back by value.
/// Progress arrives as signals on the GUI thread; cancel() makes the reader stop.
class LoadJob : public QObject
{
    Q_OBJECT
public:
    explicit LoadJob(QObject* parent = nullptr);
    ~LoadJob() override; ///< cancels and waits: the worker never outlives the job

    void start(const QString& path);
    bool isRunning() const;
    void cancel();
    /// The result of the finished load (valid after finished()).
    LoadResult takeResult();

    /// Read synchronously on the calling thread (command-line measurement).
    static LoadResult load(const QString& path, const std::function<bool(double)>& progress = {});

signals:
    void progress(int permille);
    void finished();

private:
    BackgroundJob<LoadResult> m_job { this };
    LoadResult m_result;
};

} // namespace trajfill::ui
