// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QFutureWatcher>
#include <QObject>
#include <QTimer>
#include <QtConcurrent/QtConcurrentRun>

#include <algorithm>
#include <atomic>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

namespace trajfill::ui {

/// Progress and cancel shared by the GUI thread and one run of a BackgroundJob.
class JobControl
{
public:
    /// Worker side: the share done (0..1). False once cancel() was asked: the work should stop.
    bool report(double fraction)
    {
        m_permille.store(static_cast<int>(std::clamp(fraction, 0.0, 1.0) * 1000.0));
        return !isCancelled();
    }
    /// report() as the progress callback that core functions take (std::function<bool(double)>);
    /// valid while this control lives (for the whole run).
    std::function<bool(double)> callback()
    {
        return [this](double p) { return report(p); };
    }
    void cancel() { m_cancel.store(true); }
    bool isCancelled() const { return m_cancel.load(); }
    /// The last share reported, in thousandths; -1 before the first report.
    int permille() const { return m_permille.load(); }

private:
    std::atomic<bool> m_cancel { false };
    std::atomic<int> m_permille { -1 };
};

/// Runs work returning an R on a worker thread (QtConcurrent) and hands the result to a
/// callback on the owner's thread: the one pattern behind the fill preview, compare,
/// evaluation and file loading. Only the newest run counts: start() cancels the run before it
/// (through its JobControl) and drops that run's result. Progress is polled on the owner's
/// thread (no call crosses from the worker), so the owner may go away while a run is under way;
/// the work must then hold what it reads by value (a trial snapshot), or the owner calls
/// waitForFinished() in its destructor.
template <typename R>
class BackgroundJob
{
public:
    using Work = std::function<R(JobControl&)>;
    using Done = std::function<void(R)>;

    explicit BackgroundJob(QObject* owner)
        : m_owner(owner)
    {
        m_poll.setInterval(50);
        QObject::connect(&m_poll, &QTimer::timeout, owner, [this] { pollProgress(); });
    }
    ~BackgroundJob()
    {
        // Runs still under way finish unobserved: their watchers go now, so no callback comes later.
        for (auto& run : m_runs) {
            run->control->cancel();
            delete run->watcher;
        }
    }
    BackgroundJob(const BackgroundJob&) = delete;
    BackgroundJob& operator=(const BackgroundJob&) = delete;

    /// Called on the owner's thread with the newest run's progress (0..1000) as it changes.
    void setProgressHandler(std::function<void(int)> handler) { m_onProgress = std::move(handler); }

    /// Start `work` on a worker; `done` gets its result on the owner's thread unless a newer
    /// start() or cancel() came first.
    void start(Work work, Done done)
    {
        cancel();
        auto run = std::make_shared<Run>();
        run->control = std::make_shared<JobControl>();
        run->done = std::move(done);
        run->watcher = new QFutureWatcher<std::shared_ptr<R>>(m_owner);
        Run* raw = run.get();
        QObject::connect(run->watcher, &QFutureWatcherBase::finished, m_owner, [this, raw] { onFinished(raw); });
        m_runs.push_back(run);
        m_current = raw;
        m_lastPermille = -1;
        auto control = run->control;
        run->watcher->setFuture(
            QtConcurrent::run([control, work = std::move(work)]() { return std::make_shared<R>(work(*control)); }));
        m_poll.start();
    }

    /// Ask the newest run to stop (its work sees JobControl::isCancelled()); its result is still
    /// delivered, so the owner learns how it ended.
    void cancel()
    {
        if (m_current)
            m_current->control->cancel();
    }
    /// Forget the newest run: its result is dropped (it is cancelled too).
    void abandon()
    {
        cancel();
        m_current = nullptr;
        m_poll.stop();
    }
    /// True from start() until the newest run's result was handed over.
    bool isRunning() const { return m_current != nullptr; }
    /// The newest run's progress (0..1000), -1 before any report.
    int permille() const { return m_current ? m_current->control->permille() : -1; }
    /// Block until every run under way has finished (their results follow as events).
    void waitForFinished()
    {
        for (auto& run : m_runs)
            run->watcher->waitForFinished();
    }

private:
    struct Run
    {
        std::shared_ptr<JobControl> control;
        QFutureWatcher<std::shared_ptr<R>>* watcher = nullptr;
        Done done;
    };

    void pollProgress()
    {
        const int p = permille();
        if (p >= 0 && p != m_lastPermille) {
            m_lastPermille = p;
            if (m_onProgress)
                m_onProgress(p);
        }
    }

    void onFinished(Run* raw)
    {
        auto it = std::find_if(m_runs.begin(), m_runs.end(), [raw](const auto& r) { return r.get() == raw; });
        if (it == m_runs.end())
            return;
        std::shared_ptr<Run> run = *it;
        m_runs.erase(it);
        run->watcher->deleteLater();
        std::shared_ptr<R> result = run->watcher->result();
        if (raw != m_current)
            return; // superseded or abandoned
        pollProgress();
        m_current = nullptr;
        m_poll.stop();
        if (run->done && result)
            run->done(std::move(*result));
    }

    QObject* m_owner;
    QTimer m_poll;
    std::vector<std::shared_ptr<Run>> m_runs;
    Run* m_current = nullptr;
    int m_lastPermille = -1;
    std::function<void(int)> m_onProgress;
};

} // namespace trajfill::ui
