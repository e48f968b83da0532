// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/io/formats.h>

#include <QFutureWatcher>
#include <QObject>
#include <QString>

#include <atomic>
#include <memory>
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

/// Reads a trial file on a worker thread (QtConcurrent) and hands the result back by value.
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
    struct Shared
    {
        std::atomic<bool> cancel { false };
        std::atomic<int> lastPermille { -1 };
    };
    QFutureWatcher<std::shared_ptr<LoadResult>> m_watcher;
    std::shared_ptr<Shared> m_shared;
    LoadResult m_result;
};

} // namespace trajfill::ui
