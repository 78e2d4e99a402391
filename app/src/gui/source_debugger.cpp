// source_debugger.cpp - gdb attached off the GUI thread, breakpoints kept in step, stops polled from a timer.
#include "gui/source_debugger.h"

#include "gui/run_controller.h"
#include "gui/workspace.h"

#include "ks/sim/debug/gdb_mi.h"

#include <QFileInfo>
#include <QFutureWatcher>
#include <QTimer>
#include <QtConcurrent/QtConcurrentRun>

#include <cstdio>

namespace ks::app {

using ks::sim::debug::GdbSession;

SourceDebugger::SourceDebugger(RunController *run, QObject *parent)
    : QObject(parent), m_run(run), m_attach(new QFutureWatcher<GdbSession *>(this)),
      m_poll(new QTimer(this))
{
    m_poll->setInterval(30);
    connect(m_poll, &QTimer::timeout, this, &SourceDebugger::onPoll);
    connect(m_attach, &QFutureWatcher<GdbSession *>::finished, this, &SourceDebugger::onAttached);
    connect(m_run, &RunController::workerStarted, this, &SourceDebugger::onWorkerStarted);
    connect(m_run, &RunController::workerEnding, this, [this] {
        m_session.reset();   // detaches: the worker runs on and can be ended
        m_numbers.clear();
        m_stopped = false;
    });
    connect(m_run, &RunController::rowsCleared, this, [this] { m_stopped = false; });
}

SourceDebugger::~SourceDebugger()
{
    m_attach->waitForFinished();
    if (!m_resultTaken && m_attach->future().resultCount() > 0)
        delete m_attach->result();
}

void SourceDebugger::setBreakpoints(const QString &file, const QSet<int> &lines)
{
    m_file = file;
    m_lines = lines;
    syncBreakpoints();
}

QList<int> SourceDebugger::placedLines() const
{
    QList<int> out;
    for (const auto &[line, number] : m_numbers) {
        const auto where = m_session ? m_session->breakpointLocation(number) : std::nullopt;
        out << (where ? where->line : line);
    }
    return out;
}

void SourceDebugger::onWorkerStarted(int pid)
{
    m_session.reset();   // the old worker is gone: its session with it
    m_numbers.clear();
    m_stopped = false;
    // Only a hand-written controller whose file has the breakpoints (not a chart's generated C).
    if (m_lines.isEmpty() || pid <= 0 || !sameFile(QString::fromStdString(m_run->lastBuild().sourcePath), m_file)) {
        m_run->setHold(false);
        return;
    }
    // Hold the ticks until the breakpoints are in, so the first lines are not passed by.
    m_run->setHold(true);
    if (m_attach->isRunning()) {
        m_pendingPid = pid;   // attach to it once the current attach is done
        return;
    }
    m_resultTaken = false;
    m_attach->setFuture(QtConcurrent::run([pid] {
        std::string why;
        GdbSession *session = GdbSession::attach(pid, {}, &why).release();
        if (!session)
            std::fprintf(stderr, "kobuki-studio: gdb: %s\n", why.c_str());
        return session;
    }));
}

void SourceDebugger::onAttached()
{
    std::unique_ptr<GdbSession> session(m_attach->result());
    m_resultTaken = true;
    if (m_pendingPid > 0) {
        // A newer worker replaced the one we attached to.
        const int pid = m_pendingPid;
        m_pendingPid = -1;
        onWorkerStarted(pid);
        return;
    }
    if (!session) {
        m_run->setHold(false);
        emit failed(tr("gdb could not attach to the simulation worker (is gdb installed, and may this user "
                       "ptrace its own processes?); the run goes on without source breakpoints"));
        return;
    }
    m_session = std::move(session);
    syncBreakpoints();
    m_poll->start();
    m_run->setHold(false);
    emit attached(m_session->startTime_s());
}

void SourceDebugger::syncBreakpoints()
{
    if (!m_session)
        return;
    for (auto it = m_numbers.begin(); it != m_numbers.end();) {
        if (!m_lines.contains(it->first)) {
            m_session->removeBreakpoint(it->second);
            it = m_numbers.erase(it);
        } else {
            ++it;
        }
    }
    for (int line : m_lines) {
        if (m_numbers.count(line))
            continue;
        std::string error;
        const int number = m_session->insertBreakpoint(m_file.toStdString(), line, &error);
        if (number > 0)
            m_numbers[line] = number;
        else
            emit failed(tr("line %1: %2").arg(line).arg(QString::fromStdString(error)));
    }
}

void SourceDebugger::onPoll()
{
    if (!m_session)
        return;
    if (!m_session->alive()) {
        m_session.reset();
        m_numbers.clear();
        m_stopped = false;
        return;
    }
    const auto stop = m_session->poll();
    if (!stop)
        return;
    if (stop->reason == "exited" || stop->reason == "exited-normally" || stop->reason == "exited-signalled")
        return;
    if (m_run->resyncing()) {
        // A fresh worker replaying ticks already shown: it must get to the shown tick.
        m_session->continueRun();
        return;
    }
    m_stopped = true;
    m_stopFile = QString::fromStdString(stop->file);
    m_stopLine = stop->line;
    if (m_run->phase() == RunController::Phase::Running)
        m_run->pause();
    if (!m_file.isEmpty() && !sameFile(m_stopFile, m_file) && stop->reason == "end-stepping-range") {
        // Stepped out of the student's file (into the runtime): go on to the next stop.
        m_stopped = false;
        m_session->continueRun();
        m_run->resume();
        return;
    }
    emit stopped(m_stopFile, m_stopLine, QString::fromStdString(stop->describe()));
}

void SourceDebugger::continueRun()
{
    if (!m_session || !m_stopped)
        return;
    m_stopped = false;
    m_session->continueRun();
    m_run->resume();
    emit resumed();
}

void SourceDebugger::stepOver()
{
    if (!m_session || !m_stopped)
        return;
    m_stopped = false;
    m_session->stepOver();
    emit resumed();
}

QList<VariableValue> SourceDebugger::variables()
{
    QList<VariableValue> out;
    if (!m_session || !m_stopped)
        return out;
    out.push_back({tr("stopped at"), QStringLiteral("%1:%2").arg(QFileInfo(m_stopFile).fileName()).arg(m_stopLine)});
    for (const auto &v : m_session->locals(0))
        out.push_back(VariableValue{QString::fromStdString(v.name), QString::fromStdString(v.value)});
    std::vector<std::string> names = m_run->variableNames();
    names.insert(names.begin(), "state");
    for (const auto &v : m_session->statics(names))
        out.push_back(VariableValue{tr("static %1").arg(QString::fromStdString(v.name)), QString::fromStdString(v.value)});
    return out;
}

} // namespace ks::app
