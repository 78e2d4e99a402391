// virtual_kobuki_run.cpp - a VirtualKobuki thread plus the robot program as a QProcess on its pty.
#include "gui/virtual_kobuki_run.h"

#include <QProcess>
#include <QTimer>

namespace ks::app {

VirtualKobukiRun::VirtualKobukiRun(QObject *parent)
    : QObject(parent), m_poll(new QTimer(this)), m_killTimer(new QTimer(this))
{
    m_poll->setInterval(33);
    connect(m_poll, &QTimer::timeout, this, &VirtualKobukiRun::poll);
    m_killTimer->setSingleShot(true);
    connect(m_killTimer, &QTimer::timeout, this, [this] {
        if (m_process && m_process->state() != QProcess::NotRunning) {
            emit output(tr("the robot program did not stop after SIGTERM: killed (no zero-speed "
                           "command from it)"),
                        true);
            m_process->kill();
        }
    });
}

VirtualKobukiRun::~VirtualKobukiRun()
{
    if (m_process) {
        m_process->disconnect(this);
        if (m_process->state() != QProcess::NotRunning) {
            m_process->terminate();
            if (!m_process->waitForFinished(2000)) {
                m_process->kill();
                m_process->waitForFinished(2000);
            }
        }
    }
    if (m_vk)
        m_vk->stop();
    if (m_thread.joinable())
        m_thread.join();
}

bool VirtualKobukiRun::start(const QString &program, const QStringList &prefix,
                             const ks::sim::WorldDef &world, QString *error)
{
    if (m_active) {
        *error = tr("the virtual Kobuki is already running: stop it first");
        return false;
    }
    if (m_thread.joinable())
        m_thread.join();
    ks::sim::VirtualKobukiConfig cfg;
    cfg.world = world;
    cfg.sim.useWorldPresses = false;   // Play is the panel's button, like the real Kobuki's B0
    cfg.waitForRobot = true;
    cfg.maxWait_s = 60;
    m_vk = std::make_unique<ks::sim::VirtualKobuki>(cfg);
    std::string err;
    if (!m_vk->open(&err)) {
        *error = tr("could not create the virtual Kobuki's serial port: %1").arg(QString::fromStdString(err));
        m_vk.reset();
        return false;
    }
    m_vkOk = false;
    m_vkError.clear();
    m_thread = std::thread([this] { m_vkOk = m_vk->run(&m_vkError); });

    delete m_process;
    m_process = new QProcess(this);
    connect(m_process, &QProcess::readyReadStandardOutput, this,
            [this] { emitLines(m_outBuffer, m_process->readAllStandardOutput(), false); });
    connect(m_process, &QProcess::readyReadStandardError, this,
            [this] { emitLines(m_errBuffer, m_process->readAllStandardError(), true); });
    connect(m_process, &QProcess::finished, this, &VirtualKobukiRun::onProgramFinished);
    QStringList args = prefix;
    args << program << QStringLiteral("--serial") << devicePath();
    const QString exe = args.takeFirst();
    m_process->start(exe, args);
    if (!m_process->waitForStarted(5000)) {
        *error = tr("could not start '%1': %2").arg(exe, m_process->errorString());
        m_vk->stop();
        m_thread.join();
        m_vk.reset();
        return false;
    }
    m_active = true;
    m_wasConnected = false;
    m_poll->start();
    emit output(tr("virtual Kobuki on %1; started %2").arg(devicePath(), (QStringList{exe} + args).join(' ')),
                false);
    return true;
}

void VirtualKobukiRun::stop(int timeout_ms)
{
    if (!m_active)
        return;
    if (m_process && m_process->state() != QProcess::NotRunning) {
        m_process->terminate();   // SIGTERM: the runtime commands zero speed, then exits
        m_killTimer->start(timeout_ms);
    } else {
        finishSimulation();
    }
}

void VirtualKobukiRun::press(int button, double hold_s)
{
    if (m_vk && m_active)
        m_vk->press(button, hold_s);
}

bool VirtualKobukiRun::connected() const { return m_vk && m_vk->connected(); }

ks::sim::TraceRow VirtualKobukiRun::latestRow() const { return m_vk ? m_vk->latestRow() : ks::sim::TraceRow{}; }

ks::sim::ReceivedCommand VirtualKobukiRun::latestCommand() const
{
    return m_vk ? m_vk->latestCommand() : ks::sim::ReceivedCommand{};
}

size_t VirtualKobukiRun::commandCount() const { return m_vk ? m_vk->commandCount() : 0; }

QString VirtualKobukiRun::devicePath() const
{
    return m_vk ? QString::fromStdString(m_vk->devicePath()) : QString();
}

qint64 VirtualKobukiRun::programPid() const
{
    return m_process && m_process->state() == QProcess::Running ? m_process->processId() : 0;
}

void VirtualKobukiRun::poll()
{
    if (!m_vk)
        return;
    if (!m_wasConnected && m_vk->connected()) {
        m_wasConnected = true;
        emit robotConnected();
    }
    emit rowUpdated(m_vk->latestRow());
}

void VirtualKobukiRun::emitLines(QByteArray &buffer, const QByteArray &chunk, bool error)
{
    buffer += chunk;
    int nl;
    while ((nl = int(buffer.indexOf('\n'))) >= 0) {
        emit output(QString::fromLocal8Bit(buffer.left(nl)), error);
        buffer.remove(0, nl + 1);
    }
}

void VirtualKobukiRun::onProgramFinished()
{
    m_killTimer->stop();
    emitLines(m_outBuffer, m_process->readAllStandardOutput() + "\n", false);
    emitLines(m_errBuffer, m_process->readAllStandardError(), true);
    if (!m_errBuffer.isEmpty())
        emitLines(m_errBuffer, "\n", true);
    // Give the virtual Kobuki a few feedback periods to read the program's last (zero) command.
    QTimer::singleShot(120, this, &VirtualKobukiRun::finishSimulation);
}

void VirtualKobukiRun::finishSimulation()
{
    if (!m_vk || !m_active)
        return;
    m_vk->stop();
    if (m_thread.joinable())
        m_thread.join();
    m_poll->stop();
    m_active = false;
    emit rowUpdated(m_vk->latestRow());
    const auto &cmds = m_vk->commands();
    QString summary;
    if (cmds.empty())
        summary = tr("the robot program never commanded the virtual Kobuki");
    else
        summary = tr("%1 commands received; the last: speed %2 mm/s, radius %3 mm at t = %4 s")
                      .arg(cmds.size())
                      .arg(cmds.back().speed_mm_s)
                      .arg(cmds.back().radius_mm)
                      .arg(cmds.back().t_s, 0, 'f', 2);
    if (!m_vkOk && !m_vkError.empty())
        summary += tr(" (%1)").arg(QString::fromStdString(m_vkError));
    emit stopped(summary);
}

} // namespace ks::app
