// virtual_kobuki_run.h - the deploy panel's hardware-in-the-loop run: a virtual Kobuki and kobuki-robot.
#pragma once

#include <memory>
#include <thread>

#include <QObject>
#include <QString>
#include <QStringList>

#include "ks/sim/virtual_kobuki/virtual_kobuki.h"

class QProcess;
class QTimer;

namespace ks::app {

/**
 * Runs ks::sim::VirtualKobuki (our simulator, in this process on its own thread, speaking the
 * serial protocol on a pty) and the student's robot program as a separate process pointed at
 * that pty (`kobuki-robot --serial /dev/pts/N`, optionally behind a prefix such as
 * "qemu-arm -cpu cortex-a9"). Reports the robot's pose at ~30 Hz and both programs' output.
 * stop() sends SIGTERM, so the runtime's own shutdown leaves a zero-speed last command.
 */
class VirtualKobukiRun : public QObject {
    Q_OBJECT
public:
    explicit VirtualKobukiRun(QObject *parent = nullptr);
    ~VirtualKobukiRun() override;

    /** Opens the pty, starts the simulation thread and the program; false with a sentence in error. */
    bool start(const QString &program, const QStringList &prefix, const ks::sim::WorldDef &world,
               QString *error);
    /** SIGTERM to the program; the simulation ends once it exited (or after timeout_ms, killed). */
    void stop(int timeout_ms = 3000);
    /** Presses a Kobuki button for hold_s (Play is B0). */
    void press(int button, double hold_s = 0.3);

    /** True from start() until both the program and the simulation ended. */
    bool isActive() const { return m_active; }
    /** True once the robot program sent its first command. */
    bool connected() const;
    ks::sim::TraceRow latestRow() const;
    ks::sim::ReceivedCommand latestCommand() const;
    size_t commandCount() const;
    /** The pty the program talks to (empty before start). */
    QString devicePath() const;
    /** The program's PID while it runs, else 0. */
    qint64 programPid() const;

signals:
    /** A line the robot program (or the virtual Kobuki) printed. */
    void output(const QString &line, bool error);
    /** The simulated robot's latest row (about 30 times a second while active). */
    void rowUpdated(const ks::sim::TraceRow &row);
    /** The robot program connected (sent its first command). */
    void robotConnected();
    /** Both ended; summary says how (last command, packets). */
    void stopped(const QString &summary);

private:
    void poll();
    void onProgramFinished();
    void finishSimulation();
    void emitLines(QByteArray &buffer, const QByteArray &chunk, bool error);

    std::unique_ptr<ks::sim::VirtualKobuki> m_vk;
    std::thread m_thread;
    bool m_vkOk = false;
    std::string m_vkError;
    QProcess *m_process = nullptr;
    QTimer *m_poll = nullptr;
    QTimer *m_killTimer = nullptr;
    QByteArray m_outBuffer, m_errBuffer;
    bool m_active = false;
    bool m_wasConnected = false;
};

} // namespace ks::app
