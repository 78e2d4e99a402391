// main_window_run.cpp - the run wiring: build, pace, rows to view/sensors/plots, diagnostics to the editor.
#include "gui/main_window.h"

#include "code/code_editor.h"
#include "gui/console_panel.h"
#include "gui/debug_controller.h"
#include "gui/diagnostics_panel.h"
#include "gui/plot_panel.h"
#include "gui/requirements_panel.h"
#include "gui/run_controller.h"
#include "gui/sensor_panel.h"
#include "gui/sim_view.h"
#include "gui/task_layouts.h"
#include "gui/workspace.h"
#include "gui/world_document.h"

#include <QAction>
#include <QComboBox>
#include <QDockWidget>
#include <QFileInfo>
#include <QLabel>
#include <QSettings>
#include <QSpinBox>
#include <QStatusBar>
#include <QTimer>

namespace ks::app {
void MainWindow::connectRun()
{
    connect(m_run, &RunController::buildFinished, this, &MainWindow::onBuildFinished);
    connect(m_run, &RunController::rowsAppended, this, &MainWindow::onRowsAppended);
    connect(m_run, &RunController::rowsCleared, this, [this] {
        m_trailFed = 0;
        m_playSeen = false;
        m_simView->clearTrail();
        m_simView->showStartPose();
        m_plots->rowsChanged();
        restartMonitors();
    });
    connect(m_run, &RunController::phaseChanged, this, &MainWindow::updateRunActions);
    connect(m_requirements, &RequirementsPanel::gradeRequested, this, &MainWindow::startGrade);
    // Double-click on a graded failure: that scenario, reproduced up to its failing moment.
    connect(m_requirements, &RequirementsPanel::failureActivated, this,
            [this](const GradedRun &run) { openGradedFailure(run); });
    // Clicking a lamp shows the robot and its sensors at that moment (pause first to keep it there).
    connect(m_requirements, &RequirementsPanel::lampActivated, this, [this](double t_s) {
        for (const auto &row : m_run->rows()) {
            if (row.t_s + 1e-9 >= t_s) {
                m_simView->setRow(row);
                m_sensors->setRow(row);
                m_console->appendLine(tr("Showing t = %1 s").arg(row.t_s, 0, 'f', 2), ConsolePanel::Kind::Event);
                break;
            }
        }
    });
    connect(m_run, &RunController::frame, m_simView, &SimView::setInterpolation);
    connect(m_run, &RunController::consoleLine, this,
            [this](double t, const QString &text) { m_console->appendLine(text, ConsolePanel::Kind::Output, t); });
    connect(m_run, &RunController::runEvent, this, [this](const QString &text, bool error) {
        m_console->appendLine(text, error ? ConsolePanel::Kind::Error : ConsolePanel::Kind::Event);
        // An abnormal end (a crash, the watchdog, a call the sandbox blocked) also goes to the
        // status bar, where it is seen without the console open.
        if (error)
            statusBar()->showMessage(text, 15000);
    });
    connect(m_simView, &SimView::buttonChanged, this, [this](int button, bool down) {
        m_run->setButton(button, down);
        if (button == 0 && down && (m_run->phase() == RunController::Phase::Running ||
                                    m_run->phase() == RunController::Phase::Paused)) {
            QSettings().setValue(QStringLiteral("firstSteps/pressedPlay"), true);   // the hints have done their job
            updateFirstStepsHint();
        }
        if (m_run->phase() != RunController::Phase::Running && m_run->phase() != RunController::Phase::Paused &&
            down)
            m_console->appendLine(tr("Press Build & Run (F5) first: the buttons act on a running controller."),
                                  ConsolePanel::Kind::Event);
    });
    auto *status = new QTimer(this);
    status->setInterval(250);
    connect(status, &QTimer::timeout, this, [this] {
        const bool running = m_run->phase() == RunController::Phase::Running;
        m_rtfLabel->setText(running ? tr("RTF %1").arg(m_run->realTimeFactor(), 0, 'f', 2) : QString());
        m_timeLabel->setText(m_run->rows().empty() ? QString()
                                                   : tr("t = %1 s").arg(m_run->rows().back().t_s, 0, 'f', 2));
    });
    status->start();
}

ks::sim::SimConfig MainWindow::simConfig() const
{
    ks::sim::SimConfig config;
    config.profile = static_cast<KsProfile>(m_profileBox->currentData().toInt());
    config.seed = static_cast<uint64_t>(m_seedBox->value());
    // Interactive runs: the student presses Play; no scripted presses from the world.
    config.useWorldPresses = false;
    return config;
}

void MainWindow::buildAndRun()
{
    if (debugShouldContinue()) {   // F5 while stopped: Continue
        debugContinue();
        return;
    }
    // A new run: the panel shows its live lamps again (not the last grade's report).
    m_gradePinned = false;
    m_debug->stopAtTime(-1.0, {});
    m_requirements->setNotice({});
    if (m_tasks->current() != TaskLayouts::Task::Debug)   // a student debugging stays in Debug
        m_tasks->follow(TaskLayouts::Task::Run);
    if (chartTabIsCurrent()) {   // the chart in front is the controller; it needs no workspace
        buildAndRunChart();
        return;
    }
    if (!m_workspace->isOpen()) {
        m_warn(tr("Build & Run"), tr("Open a controller or create one from the template first (File menu)."));
        return;
    }
    if (m_editor->isModified() && !save())
        return;
    setWorldEditMode(false);
    m_editor->setMarkers({});
    m_diagnostics->setDiagnostics({});
    m_run->buildAndRun(m_workspace->controllerPath(), m_worldDoc->world(), simConfig());
    updateRunActions();
}

void MainWindow::onBuildFinished(bool ok)
{
    const auto &build = m_run->lastBuild();
    m_diagnostics->setDiagnostics(build.diagnostics);
    if (!m_grading)
        m_requirements->setGradeAvailable(ok, ok ? QString() : tr("Fix the build errors, then grade."));
    QList<ks::editor::CodeMarker> markers;
    for (const auto &d : build.diagnostics) {
        if (d.severity == ks::sim::Severity::Note ||
            !sameFile(QString::fromStdString(d.file), m_workspace->controllerPath()))
            continue;
        markers.push_back({d.line, d.column, d.severity == ks::sim::Severity::Error,
                           QString::fromStdString(d.message)});
    }
    m_editor->setMarkers(markers);
    if (!ok) {
        if (!build.compilerOutput.empty())
            for (const QString &line : QString::fromStdString(build.compilerOutput).split(QLatin1Char('\n')))
                if (!line.isEmpty())
                    m_console->appendLine(line, ConsolePanel::Kind::Output);
        if (auto *dock = qobject_cast<QDockWidget *>(m_diagnostics->parentWidget())) {
            dock->show();
            dock->raise();
        }
        if (!build.diagnostics.empty())
            m_diagnostics->activateRow(0);
    }
    updateRunActions();
}

void MainWindow::onRowsAppended()
{
    const auto &rows = m_run->rows();
    if (rows.empty())
        return;
    // B0 reached the controller (a click, or a scripted press such as a graded run's): no hint.
    if (!m_playSeen && !m_simView->hint().isEmpty() &&
        (rows.back().sensors.buttons.B0 || rows.back().leftCmd_mm_s != 0 || rows.back().rightCmd_mm_s != 0)) {
        m_playSeen = true;
        updateFirstStepsHint();
    }
    if (m_trailFed < rows.size()) {
        m_simView->appendTrail(rows.data() + m_trailFed, rows.size() - m_trailFed);
        m_trailFed = rows.size();
    }
    m_simView->setRow(rows.back());
    m_sensors->setRow(rows.back());
    m_plots->rowsChanged();
    feedMonitors();
}

void MainWindow::onDiagnosticActivated(const QString &file, int line, int column)
{
    if (!file.isEmpty() && m_workspace->isOpen() && !sameFile(file, m_workspace->controllerPath())) {
        m_console->appendLine(tr("%1:%2 is not the open controller").arg(file).arg(line), ConsolePanel::Kind::Event);
        return;
    }
    m_editor->goToLine(line, column);
}

void MainWindow::togglePause()
{
    if (m_run->phase() == RunController::Phase::Running)
        m_run->pause();
    else if (m_run->phase() == RunController::Phase::Paused)
        m_run->resume();
}

void MainWindow::stepTick()
{
    if (debugStepSourceLine())   // stopped at a source line: F10 steps over one line
        return;
    m_run->step();
}

void MainWindow::resetRun()
{
    if (m_run->lastBuild().ok) {
        m_run->reset(m_worldDoc->world(), simConfig());
    } else {
        m_simView->clearTrail();
        m_simView->showStartPose();
    }
}

bool MainWindow::selectProfile(const QString &name)
{
    for (int i = 0; i < m_profileBox->count(); ++i) {
        if (m_profileBox->itemData(i).toInt() == (name == QLatin1String("cybersim") ? KS_PROFILE_CYBERSIM
                                                                                    : KS_PROFILE_ROBOT) &&
            (name == QLatin1String("robot") || name == QLatin1String("cybersim"))) {
            m_profileBox->setCurrentIndex(i);
            return true;
        }
    }
    return false;
}

void MainWindow::setSpeed(double factor)
{
    const int i = m_speedBox->findData(factor);
    if (i >= 0)
        m_speedBox->setCurrentIndex(i);
    m_run->setSpeed(factor);
}

void MainWindow::updateFirstStepsHint()
{
    // Shown until the student has once started a controller with B0 (remembered), and never
    // while editing the world.
    QString hint;
    const auto phase = m_run->phase();
    if (!QSettings().value(QStringLiteral("firstSteps/pressedPlay"), false).toBool() &&
        !(m_editWorldAction && m_editWorldAction->isChecked())) {
        if (phase == RunController::Phase::Running || phase == RunController::Phase::Paused) {
            if (!m_playSeen)
                hint = tr("Your controller waits for Play: click the green ▶ B0 button to start the robot "
                      "(and again to pause).");
        } else if (phase != RunController::Phase::Building)
            hint = tr("First steps: Build & Run (F5), then press ▶ B0 to start the robot. "
                      "Help → Student guide (F1) explains the rest.");
    }
    m_simView->setHint(hint);
}

void MainWindow::updateRunActions()
{
    updateFirstStepsHint();
    const auto phase = m_run->phase();
    const bool live = phase == RunController::Phase::Running || phase == RunController::Phase::Paused;
    m_runAction->setEnabled(phase != RunController::Phase::Building);
    m_pauseAction->setEnabled(live);
    m_pauseAction->setText(phase == RunController::Phase::Paused ? tr("&Resume") : tr("&Pause"));
    m_stepAction->setEnabled(live);
    m_resetAction->setEnabled(m_run->lastBuild().ok && phase != RunController::Phase::Building);
    m_stopAction->setEnabled(live);
}

} // namespace ks::app
