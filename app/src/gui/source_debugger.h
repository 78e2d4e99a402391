// source_debugger.h - source-line breakpoints in hand-written C: gdb/MI attached to the run's worker.
#pragma once

#include <map>
#include <memory>

#include <QList>
#include <QObject>
#include <QSet>
#include <QString>

#include "gui/debug_controller.h"

class QTimer;
template <typename T> class QFutureWatcher;

namespace ks::sim::debug {
class GdbSession;
}

namespace ks::app {

class RunController;

/**
 * Drives ks::sim::debug::GdbSession for the IDE (Linux with gdb). While breakpoint lines exist,
 * runs start debuggable; each new worker (a run, a resync, a rewind) gets gdb attached off the
 * GUI thread while RunController holds the ticks, so no line is passed before the breakpoints are
 * in. A stop pauses the run; continueRun()/stepOver() go on. Stops while a fresh worker replays
 * ticks already shown are passed over (the replay must reach the shown tick).
 */
class SourceDebugger : public QObject {
    Q_OBJECT
public:
    explicit SourceDebugger(RunController *run, QObject *parent = nullptr);
    ~SourceDebugger() override;

    /** Lines (1-based) of `file` to break at; an attached session follows at once. */
    void setBreakpoints(const QString &file, const QSet<int> &lines);
    /** True when there are breakpoint lines (the next run starts debuggable). */
    bool wanted() const { return !m_lines.isEmpty(); }
    bool isAttached() const { return m_session != nullptr; }
    /** True while the worker is stopped at a line. */
    bool stoppedInSource() const { return m_stopped; }
    /** File and line of the last stop (0 when not stopped). */
    QString stopFile() const { return m_stopFile; }
    int stopLine() const { return m_stopped ? m_stopLine : 0; }
    /** Where gdb put each requested line's breakpoint (it moves to the next line with code). */
    QList<int> placedLines() const;
    /** Resumes the stopped worker (and the run). */
    void continueRun();
    /** Steps over one source line of the stopped worker. */
    void stepOver();
    /** Locals of the innermost frame and the controller's statics, while stopped. */
    QList<VariableValue> variables();

signals:
    /** gdb is attached to the current worker and its breakpoints are in (startup time in s). */
    void attached(double seconds);
    void failed(const QString &message);
    /** The worker stopped at file:line (text: "stopped at ctl.c:42 (breakpoint 1)"). */
    void stopped(const QString &file, int line, const QString &text);
    void resumed();

private:
    void onWorkerStarted(int pid);
    void onAttached();
    void onPoll();
    void syncBreakpoints();

    RunController *m_run;
    std::unique_ptr<ks::sim::debug::GdbSession> m_session;
    /** The attach runs on the thread pool and hands over an owning pointer (taken in onAttached). */
    QFutureWatcher<ks::sim::debug::GdbSession *> *m_attach = nullptr;
    bool m_resultTaken = true;
    QTimer *m_poll = nullptr;
    QString m_file;
    QSet<int> m_lines;
    std::map<int, int> m_numbers;   ///< requested line -> gdb breakpoint number
    bool m_stopped = false;
    QString m_stopFile;
    int m_stopLine = 0;
    int m_pendingPid = -1;
};

} // namespace ks::app
