// run_controller.cpp - build on a thread pool, then pace the worker from a 60 Hz frame timer.
#include "gui/run_controller.h"

#include "gui/workspace.h"

#include <QDir>
#include <QFutureWatcher>
#include <QTimer>
#include <QtConcurrent/QtConcurrentRun>

#include <cmath>

namespace ks::app {
namespace {
constexpr double kMaxFrameGap_s = 0.25;     // after a stall, do not try to catch up more than this
constexpr uint64_t kMaxSpeedAhead = 600;    // ticks in flight at "max" (a button waits for them)
constexpr double kRunLength_s = 24 * 3600;  // interactive runs end when the user stops them
} // namespace

RunController::RunController(QObject *parent)
    : QObject(parent), m_buildWatcher(new QFutureWatcher<ks::sim::ControllerBuild>(this)),
      m_frame(new QTimer(this))
{
    m_frame->setTimerType(Qt::PreciseTimer);
    m_frame->setInterval(16);
    connect(m_frame, &QTimer::timeout, this, &RunController::onFrame);
    connect(m_buildWatcher, &QFutureWatcher<ks::sim::ControllerBuild>::finished, this,
            &RunController::onBuilt);
    m_clock.start();
}

RunController::~RunController()
{
    m_buildWatcher->waitForFinished();
}

void RunController::setFramePeriod(int ms) { m_frame->setInterval(ms); }

void RunController::setPhase(Phase phase)
{
    if (phase == m_phase)
        return;
    m_phase = phase;
    emit phaseChanged(phase);
}

void RunController::buildAndRun(const QString &sourcePath, const ks::sim::WorldDef &world,
                                const ks::sim::SimConfig &config)
{
    if (m_phase == Phase::Building)
        return;
    stop();
    m_pendingWorld = world;
    m_pendingConfig = config;
    setPhase(Phase::Building);
    emit runEvent(tr("Building %1 ...").arg(QDir::toNativeSeparators(sourcePath)), false);
    const std::string source = sourcePath.toStdString();
    m_buildWatcher->setFuture(QtConcurrent::run([source] { return ks::sim::buildController(source); }));
}

void RunController::onBuilt()
{
    m_build = m_buildWatcher->result();
    emit buildFinished(m_build.ok);
    if (!m_build.ok) {
        emit runEvent(tr("Build failed: %n error(s), see Diagnostics", nullptr,
                         static_cast<int>(std::count_if(
                             m_build.diagnostics.begin(), m_build.diagnostics.end(),
                             [](const auto &d) { return d.severity == ks::sim::Severity::Error; }))),
                      true);
        setPhase(Phase::Idle);
        return;
    }
    emit runEvent(tr("Built in %1 s").arg(m_build.compileTime_s, 0, 'f', 2), false);
    if (startWorker(m_pendingWorld, m_pendingConfig)) {
        setPhase(Phase::Running);
        emit runEvent(tr("Started"), false);
    }
}

bool RunController::startWorker(const ks::sim::WorldDef &world, const ks::sim::SimConfig &config)
{
    m_runner.reset();
    m_rows.clear();
    emit rowsCleared();
    m_requested = 0;
    m_tickDebt = 0;
    m_stepsPending = 0;
    for (bool &b : m_buttons)
        b = false;
    m_config = config;
    // The worker loads the world from a file: write the edited world, not the bundled one.
    m_worldDir = std::make_unique<QTemporaryDir>();
    const QString worldPath = m_worldDir->filePath(QStringLiteral("world.json"));
    QString error;
    if (!writeFileAtomically(worldPath, QByteArray::fromStdString(ks::sim::worldToJson(world)),
                             &error)) {
        emit runEvent(error, true);
        setPhase(Phase::Ended);
        return false;
    }
    ks::sim::RunSpec spec;
    spec.worldPath = worldPath.toStdString();
    spec.config = config;
    spec.duration_s = kRunLength_s;
    m_runner = std::make_unique<ks::sim::InteractiveRun>(m_build, spec);
    std::string startError;
    if (!m_runner->start(&startError)) {
        emit runEvent(tr("Could not start the simulation worker: %1")
                          .arg(QString::fromStdString(startError)),
                      true);
        m_runner.reset();
        setPhase(Phase::Ended);
        return false;
    }
    m_lastFrame_s = m_clock.elapsed() / 1000.0;
    m_rtfWallStart_s = m_lastFrame_s;
    m_rtfSimStart_s = 0.0;
    m_rtf = 0.0;
    m_frame->start();
    return true;
}

void RunController::reset(const ks::sim::WorldDef &world, const ks::sim::SimConfig &config)
{
    if (!m_build.ok || m_phase == Phase::Building)
        return;
    const bool paused = m_phase == Phase::Paused;
    if (!startWorker(world, config))
        return;
    setPhase(paused ? Phase::Paused : Phase::Running);
    emit runEvent(tr("Reset to the start pose"), false);
}

void RunController::stop()
{
    m_frame->stop();
    m_runner.reset();
    if (m_phase == Phase::Running || m_phase == Phase::Paused)
        setPhase(Phase::Ended);
}

void RunController::pause()
{
    if (m_phase != Phase::Running)
        return;
    setPhase(Phase::Paused);
    emit runEvent(tr("Paused at t = %1 s").arg(m_rows.empty() ? 0.0 : m_rows.back().t_s, 0, 'f', 2),
                  false);
}

void RunController::resume()
{
    if (m_phase != Phase::Paused)
        return;
    m_lastFrame_s = m_clock.elapsed() / 1000.0;
    m_rtfWallStart_s = m_lastFrame_s;
    m_rtfSimStart_s = m_rows.empty() ? 0.0 : m_rows.back().t_s;
    m_tickDebt = 0;
    setPhase(Phase::Running);
    emit runEvent(tr("Resumed"), false);
}

void RunController::step()
{
    if (m_phase == Phase::Running)
        pause();
    if (m_phase == Phase::Paused)
        ++m_stepsPending;
}

void RunController::setSpeed(double factor) { m_speed = factor < 0 ? 0 : factor; }

void RunController::setButton(int button, bool down)
{
    if (button < 0 || button > 2)
        return;
    m_buttons[button] = down;
    if (m_runner && !m_runner->ended())
        m_runner->setButton(button, down);
}

bool RunController::buttonDown(int button) const
{
    return button >= 0 && button <= 2 && m_buttons[button];
}

void RunController::onFrame()
{
    if (!m_runner) {
        m_frame->stop();
        return;
    }
    const double now = m_clock.elapsed() / 1000.0;
    const double dt = std::min(now - m_lastFrame_s, kMaxFrameGap_s);
    m_lastFrame_s = now;
    uint32_t ask = 0;
    if (m_phase == Phase::Running) {
        const double period = ks::sim::controlPeriod(m_config.profile);
        if (m_speed > 0) {
            m_tickDebt += dt * m_speed / period;
            const double whole = std::floor(m_tickDebt);
            m_tickDebt -= whole;
            ask = static_cast<uint32_t>(whole);
        } else {
            const uint64_t inFlight = m_requested - m_rows.size();
            if (inFlight < kMaxSpeedAhead / 2)
                ask = static_cast<uint32_t>(kMaxSpeedAhead - inFlight);
        }
    } else if (m_phase == Phase::Paused && m_stepsPending > 0) {
        ask = static_cast<uint32_t>(m_stepsPending);
        m_stepsPending = 0;
    }
    m_requested += ask;
    collect(m_runner->advance(ask));
    for (const auto &line : m_runner->takeConsole())
        emit consoleLine(line.t_s, QString::fromStdString(line.text));
    checkEnded();
    if (m_phase == Phase::Running)
        emit frame(m_speed > 0 ? std::clamp(m_tickDebt, 0.0, 1.0) : 1.0);
    if (m_phase == Phase::Running && now - m_rtfWallStart_s >= 1.0 && !m_rows.empty()) {
        m_rtf = (m_rows.back().t_s - m_rtfSimStart_s) / (now - m_rtfWallStart_s);
        m_rtfWallStart_s = now;
        m_rtfSimStart_s = m_rows.back().t_s;
    } else if (m_phase != Phase::Running) {
        m_rtf = 0.0;
    }
}

void RunController::collect(std::vector<ks::sim::TraceRow> rows)
{
    if (rows.empty())
        return;
    m_rows.insert(m_rows.end(), rows.begin(), rows.end());
    emit rowsAppended();
}

void RunController::checkEnded()
{
    if (!m_runner || !m_runner->ended() || m_phase == Phase::Ended)
        return;
    const auto &outcome = m_runner->outcome();
    collect(m_runner->poll());   // the last rows before the end
    for (const auto &line : m_runner->takeConsole())
        emit consoleLine(line.t_s, QString::fromStdString(line.text));
    const bool abnormal = outcome.end == ks::sim::RunEnd::AbnormalTermination ||
                          outcome.end == ks::sim::RunEnd::WorkerError;
    QString message = QString::fromStdString(outcome.message);
    if (message.isEmpty())
        message = abnormal ? tr("Abnormal termination at t = %1 s").arg(outcome.endTime_s, 0, 'f', 2)
                           : tr("Run ended at t = %1 s").arg(outcome.endTime_s, 0, 'f', 2);
    if (outcome.droppedConsoleLines > 0)
        emit runEvent(tr("%n console line(s) were dropped (rate limit)", nullptr,
                         static_cast<int>(outcome.droppedConsoleLines)),
                      false);
    emit runEvent(message, abnormal);
    m_frame->stop();
    setPhase(Phase::Ended);
}

} // namespace ks::app
