// main_window_debug.cpp - the debugger wiring: active state, breakpoints, stop/step/continue, timeline and scrub.
#include "gui/main_window.h"

#include "code/code_editor.h"
#include "gui/breakpoint_panel.h"
#include "gui/console_panel.h"
#include "gui/debug_controller.h"
#include "gui/debug_panel.h"
#include "gui/plot_panel.h"
#include "gui/run_controller.h"
#include "gui/sensor_panel.h"
#include "gui/sim_view.h"
#include "gui/source_debugger.h"
#include "gui/task_layouts.h"
#include "gui/timeline_widget.h"
#include "gui/workspace.h"
#include "gui/world_document.h"

#include "chart_editor.h"

#include <QAction>
#include <QDir>
#include <QDockWidget>
#include <QFileInfo>
#include <QLineEdit>
#include <QMenuBar>
#include <QRegularExpression>
#include <QStatusBar>
#include <QTabWidget>
#include <QTimer>

namespace ks::app {

void MainWindow::createDebugging()
{
    m_debug = new DebugController(m_run, this);
    m_source = new SourceDebugger(m_run, this);
    auto dock = [this](const QString &title, const char *name, QWidget *widget, Qt::DockWidgetArea area) {
        auto *d = new QDockWidget(title, this);
        d->setObjectName(QLatin1String(name));
        d->setWidget(widget);
        addDockWidget(area, d);
        m_viewMenu->addAction(d->toggleViewAction());
        return d;
    };
    m_stateList = new StateListPanel(this);
    m_variables = new VariablesPanel(this);
    m_whyNot = new WhyNotPanel(this);
    m_breakpointPanel = new BreakpointPanel(m_debug, this);
    m_timeline = new TimelinePanel(this);
    m_timeline->timeline()->setRows(&m_run->rows());
    QDockWidget *states = dock(tr("States"), "statesDock", m_stateList, Qt::RightDockWidgetArea);
    QDockWidget *vars = dock(tr("Variables"), "variablesDock", m_variables, Qt::RightDockWidgetArea);
    QDockWidget *why = dock(tr("Why not?"), "whyNotDock", m_whyNot, Qt::BottomDockWidgetArea);
    QDockWidget *bps = dock(tr("Breakpoints"), "breakpointsDock", m_breakpointPanel, Qt::BottomDockWidgetArea);
    QDockWidget *timeline = dock(tr("Timeline"), "timelineDock", m_timeline, Qt::BottomDockWidgetArea);
    if (auto *sensors = qobject_cast<QDockWidget *>(m_sensors->parentWidget())) {
        tabifyDockWidget(sensors, states);
        tabifyDockWidget(sensors, vars);
        sensors->raise();
    }
    if (auto *console = qobject_cast<QDockWidget *>(m_console->parentWidget())) {
        tabifyDockWidget(console, why);
        tabifyDockWidget(console, bps);
        console->raise();
    }
    if (auto *plots = qobject_cast<QDockWidget *>(m_plots->parentWidget()))
        tabifyDockWidget(plots, timeline);

    QMenu *debug = new QMenu(tr("&Debug"), this);
    menuBar()->insertMenu(m_viewMenu->menuAction(), debug);
    QAction *cont = debug->addAction(tr("&Continue"), this, &MainWindow::debugContinue);
    cont->setToolTip(tr("Run on from the stopped tick (F5 while stopped)"));
    cont->setShortcutVisibleInContextMenu(true);
    debug->addAction(m_stepAction);
    debug->addSeparator();
    debug->addAction(tr("Break on any state &change"), this, [this] { m_debug->addAnyStateChange(); });
    debug->addAction(tr("Add &condition breakpoint..."), this, [this] {
        if (auto *d = qobject_cast<QDockWidget *>(m_breakpointPanel->parentWidget())) {
            d->show();
            d->raise();
        }
        m_breakpointPanel->conditionEdit()->setFocus();
    });
    debug->addAction(tr("Continue from the &shown tick"), this, &MainWindow::continueFromHere);
    debug->addAction(tr("Show the &latest tick"), this, [this] {
        m_shownRow = -1;
        if (!m_run->rows().empty())
            showDebugRow(m_run->rows().size() - 1);
    });

    connect(m_run, &RunController::buildFinished, this, &MainWindow::onDebugBuildFinished);
    connect(m_run, &RunController::rowsAppended, this, &MainWindow::onDebugRowsAppended);
    connect(m_run, &RunController::rowsCleared, this, [this] {
        m_shownRow = -1;
        m_lastState = -1;
        m_stateList->setActive(-1, 0.0);
        m_timeline->timeline()->setCursorRow(-1);
        m_timeline->timeline()->refresh();
        m_editor->setExecutionLine(0);
        if (m_chart) {
            m_chart->setActiveState({});
            m_chart->flashTransition({});
        }
    });
    connect(m_run, &RunController::rowsTruncated, this, [this](size_t size) {
        // A rewind: the trail, the lamps and the plots forget the rows after it.
        const auto &rows = m_run->rows();
        m_simView->clearTrail();
        m_simView->appendTrail(rows.data(), size);
        m_trailFed = size;
        restartMonitors();
        feedMonitors();
        m_plots->rowsChanged();
        m_shownRow = -1;
        m_timeline->timeline()->setCursorRow(-1);
        m_timeline->timeline()->refresh();
    });
    connect(m_debug, &DebugController::stopped, this, [this](uint32_t tick, const QString &text) {
        m_tasks->follow(TaskLayouts::Task::Debug);
        m_console->appendLine(text, ConsolePanel::Kind::Event);
        statusBar()->showMessage(text, 8000);
        m_shownRow = -1;
        showDebugRow(tick);
        if (auto *d = qobject_cast<QDockWidget *>(m_whyNot->parentWidget())) {
            d->show();
            d->raise();
        }
        // An enter-state hit in hand-written C points at the state's `case` line.
        if (!m_debug->isChartRun() && tick < m_run->rows().size()) {
            const int line = m_debug->sourceLineOfState(m_debug->stateName(m_run->rows()[tick].state));
            m_editor->setExecutionLine(line);
        }
    });
    connect(m_run, &RunController::phaseChanged, this, [this](RunController::Phase phase) {
        if (phase == RunController::Phase::Running) {
            m_editor->setExecutionLine(0);
            m_shownRow = -1;
            m_timeline->timeline()->setCursorRow(-1);
        } else if (phase == RunController::Phase::Ended && m_chart) {
            m_chart->setCompact(false);   // editing again: palette and properties come back
        } else if (phase == RunController::Phase::Paused && !m_run->rows().empty()) {
            showDebugRow(m_shownRow >= 0 ? size_t(m_shownRow) : m_run->rows().size() - 1);
        }
    });
    connect(m_debug, &DebugController::breakpointsChanged, this, &MainWindow::refreshDebugMarks);
    connect(m_debug, &DebugController::breakpointsChanged, this, &MainWindow::storeBreakpoints);
    connect(m_stateList, &StateListPanel::toggleBreakpointRequested, this,
            [this](const QString &name) { m_debug->toggleEnterState(name); });
    connect(m_timeline->timeline(), &TimelineWidget::scrubbed, this, &MainWindow::scrubTo);
    connect(m_timeline, &TimelinePanel::continueFromHereRequested, this, &MainWindow::continueFromHere);
    connect(m_timeline, &TimelinePanel::liveRequested, this, [this] {
        m_shownRow = -1;
        if (!m_run->rows().empty())
            showDebugRow(m_run->rows().size() - 1);
    });
    connect(m_whyNot, &WhyNotPanel::transitionActivated, this, [this](const QString &id) {
        if (m_chart) {
            m_tabs->setCurrentWidget(m_chart);
            m_chart->selectElement(id);
        }
    });
    // Source-line breakpoints (gdb on the worker): the editor margin is the list.
    connect(m_editor, &ks::editor::CodeEditor::breakpointToggled, this, [this] {
        m_source->setBreakpoints(m_workspace->controllerPath(), m_editor->breakpoints());
        m_run->setDebuggable(m_source->wanted());
        storeBreakpoints();
    });
    connect(m_source, &SourceDebugger::attached, this, [this](double seconds) {
        QStringList lines;
        for (int line : m_source->placedLines())
            lines << QString::number(line);
        m_console->appendLine(tr("gdb attached in %1 s; source breakpoints at line(s) %2")
                                  .arg(seconds, 0, 'f', 1).arg(lines.join(QStringLiteral(", "))),
                              ConsolePanel::Kind::Event);
    });
    connect(m_source, &SourceDebugger::failed, this,
            [this](const QString &message) { m_console->appendLine(message, ConsolePanel::Kind::Error); });
    connect(m_source, &SourceDebugger::stopped, this, [this](const QString &file, int line, const QString &text) {
        m_tasks->follow(TaskLayouts::Task::Debug);
        m_console->appendLine(tr("Stopped in the C code: %1").arg(text), ConsolePanel::Kind::Event);
        statusBar()->showMessage(text, 8000);
        if (QFileInfo(file).fileName() == QFileInfo(m_workspace->controllerPath()).fileName()) {
            m_tabs->setCurrentWidget(m_editor);
            m_editor->setExecutionLine(line);
            m_editor->goToLine(line);
        }
        m_variables->setValues(m_source->variables());
        if (auto *d = qobject_cast<QDockWidget *>(m_variables->parentWidget())) {
            d->show();
            d->raise();
        }
    });
    connect(m_source, &SourceDebugger::resumed, this, [this] { m_editor->setExecutionLine(0); });
    // The timeline and the state list follow a running run a few times a second (cheap redraws).
    m_debugRefresh = new QTimer(this);
    m_debugRefresh->setInterval(200);
    connect(m_debugRefresh, &QTimer::timeout, this, [this] {
        if (m_run->phase() != RunController::Phase::Running || m_run->rows().empty())
            return;
        m_timeline->timeline()->refresh();
        const size_t last = m_run->rows().size() - 1;
        m_stateList->setActive(m_run->rows()[last].state, m_debug->timeInState(last));
        m_timeline->setCursorText(tr("t = %1 s (tick %2)").arg(m_run->rows()[last].t_s, 0, 'f', 2).arg(last));
    });
    // Only while a run is going: an idle IDE has no timer waking it.
    connect(m_run, &RunController::phaseChanged, this, [this](RunController::Phase phase) {
        if (phase == RunController::Phase::Running)
            m_debugRefresh->start();
        else
            m_debugRefresh->stop();
    });
}

void MainWindow::connectChartDebugging()
{
    connect(m_chart, &ks::editor::ChartEditor::breakpointToggleRequested, this, [this](const QString &id) {
        const auto &chart = m_chart->document()->chart();
        if (chart.transition(id))
            m_debug->toggleChartTransition(id);
        else if (chart.isLeaf(id))
            m_debug->toggleEnterState(chart.node(id)->name);
        else
            m_console->appendLine(tr("Breakpoints go on a simple state or a transition."), ConsolePanel::Kind::Event);
    });
    connect(m_chart, &ks::editor::ChartEditor::modificationChanged, this,
            [this](bool modified) { m_chartModified = modified; });
    refreshDebugMarks();
}

void MainWindow::onDebugBuildFinished(bool ok)
{
    if (!ok)
        return;
    const auto &build = m_run->lastBuild();
    const QString source = QString::fromStdString(build.sourcePath);
    std::optional<ks::editor::Chart> chart;
    if (m_chart && !chartPath().isEmpty() && sameFile(generatedChartCPath(), source))
        chart = m_chart->document()->chart();
    m_debug->setProgram(source, chart, QString::fromStdString(build.modulePath));
    ks::sim::MonitorContext context;
    context.world = &m_worldDoc->world();
    context.goal = m_worldDoc->world().goal;
    context.controlPeriod_s = ks::sim::controlPeriod(simConfig().profile);
    context.duration_s = 1e9;
    m_debug->setMonitorContext(context);
    m_sensors->setStateNames(m_debug->stateNames());
    m_stateList->setStates(m_debug->stateNames());
    m_timeline->timeline()->setStateNames(m_debug->stateNames());
    m_lastState = -1;
    refreshDebugMarks();
    if (chart) {
        // The diagram gets the room while the chart runs ("Panels" brings the properties back).
        m_chart->setCompact(true);
        QTimer::singleShot(0, m_chart, [this] { m_chart->zoomToFit(); });
    }
}

void MainWindow::onDebugRowsAppended()
{
    const auto &rows = m_run->rows();
    if (rows.empty())
        return;
    const auto &row = rows.back();
    if (row.state != m_lastState) {
        if (m_chart && m_debug->isChartRun()) {
            m_chart->setActiveState(m_debug->chartStateId(row.state));
            const QString fired = m_debug->firedTransition(m_lastState, row.state);
            if (!fired.isEmpty())
                m_chart->flashTransition(fired);
        }
        m_stateList->setActive(row.state, m_debug->timeInState(rows.size() - 1));
        m_lastState = row.state;
    }
    if (m_run->phase() == RunController::Phase::Paused) {
        // A step (F10) or the last rows after a pause: show them.
        m_shownRow = -1;
        showDebugRow(rows.size() - 1);
    }
}

void MainWindow::showDebugRow(size_t index)
{
    const auto &rows = m_run->rows();
    if (index >= rows.size())
        return;
    const auto &row = rows[index];
    m_simView->setRow(row);
    m_sensors->setRow(row);
    m_variables->setValues(m_debug->variablesAt(index));
    m_whyNot->setView(m_debug->whyNot(index));
    m_stateList->setActive(row.state, m_debug->timeInState(index));
    if (m_chart && m_debug->isChartRun()) {
        m_chart->setActiveState(m_debug->chartStateId(row.state));
        // The transition that led into this row's state stays lit while stopped.
        const QString fired = index > 0 ? m_debug->firedTransition(rows[index - 1].state, row.state) : QString();
        m_chart->flashTransition(fired, 0);
    }
    m_timeline->timeline()->refresh();
    m_timeline->timeline()->setCursorRow(m_shownRow);
    m_plots->setCursorTime(m_shownRow >= 0 ? row.t_s : -1.0);
    m_timeline->setCursorText(tr("t = %1 s (tick %2)%3")
                                  .arg(row.t_s, 0, 'f', 2)
                                  .arg(row.tick)
                                  .arg(m_shownRow >= 0 && size_t(m_shownRow) + 1 < rows.size()
                                           ? tr(" - scrubbed back %1 s").arg(rows.back().t_s - row.t_s, 0, 'f', 2)
                                           : QString()));
}

void MainWindow::scrubTo(int index)
{
    const auto &rows = m_run->rows();
    if (index < 0 || size_t(index) >= rows.size())
        return;
    if (m_run->phase() == RunController::Phase::Running)
        m_run->pause();
    m_shownRow = index;
    showDebugRow(size_t(index));
}

bool MainWindow::debugShouldContinue() const
{
    // While stopped, F5 continues; an edit made while stopped is swapped in (continue from here).
    return m_run->phase() == RunController::Phase::Paused && m_workspace->isOpen();
}

bool MainWindow::debugStepSourceLine()
{
    if (m_source && m_source->stoppedInSource()) {
        m_source->stepOver();
        return true;
    }
    return false;
}

void MainWindow::debugContinue()
{
    if (m_source && m_source->stoppedInSource()) {
        m_source->continueRun();
        return;
    }
    if (m_run->phase() != RunController::Phase::Paused)
        return;
    const bool edited = m_debug->isChartRun() ? m_chartModified : m_editor->isModified();
    if (edited || (m_shownRow >= 0 && size_t(m_shownRow) + 1 < m_run->rows().size())) {
        // Scrubbed back: the run goes on from the tick shown.
        continueFromHere();
        return;
    }
    m_run->resume();
}

bool MainWindow::continueFromHere()
{
    const auto &rows = m_run->rows();
    if (rows.empty() || !m_run->lastBuild().ok) {
        m_console->appendLine(tr("Run the controller first (F5); then scrub the timeline and continue from there."),
                              ConsolePanel::Kind::Event);
        return false;
    }
    const size_t index = m_shownRow >= 0 ? size_t(m_shownRow) : rows.size() - 1;
    const uint32_t tick = rows[index].tick;
    const bool chartEdited = m_debug->isChartRun() && m_chartModified;
    const bool codeEdited = !m_debug->isChartRun() && m_editor->isModified();
    m_shownRow = -1;
    if (!chartEdited && !codeEdited)
        return m_run->rewindTo(tick, true);
    // Edited: rebuild, replay the old code to the tick, then the new code takes over (hot swap).
    QString source;
    if (chartEdited) {
        source = generateChartC();
    } else if (save()) {
        source = m_workspace->controllerPath();
    }
    if (source.isEmpty())
        return false;
    m_editor->setMarkers({});
    m_run->rebuildAndContinueFrom(source, tick);
    return true;
}

void MainWindow::toggleBreakpointAtCursor()
{
    if (chartTabIsCurrent() && !m_chart->selectedIds().isEmpty()) {
        const QString id = m_chart->selectedIds().front();
        const auto &chart = m_chart->document()->chart();
        if (const auto *t = chart.transition(id)) {
            m_debug->toggleChartTransition(t->id);
            return;
        }
        if (const auto *n = chart.node(id); n && chart.isLeaf(id)) {
            m_debug->toggleEnterState(n->name);
            return;
        }
        m_console->appendLine(tr("Breakpoints go on a simple state or a transition; select one in the chart."),
                              ConsolePanel::Kind::Event);
        return;
    }
    if (m_stateList->hasFocus() && !m_stateList->selectedState().isEmpty()) {
        m_debug->toggleEnterState(m_stateList->selectedState());
        return;
    }
    const int line = m_editor->currentLine();
    static const QRegularExpression caseRe(QStringLiteral("^\\s*case\\s+(\\w+)\\s*:"));
    const auto m = caseRe.match(m_editor->text(line - 1));
    if (m.hasMatch() && (m_debug->stateNames().contains(m.captured(1)) || m_debug->stateNames().isEmpty())) {
        m_debug->toggleEnterState(m.captured(1));
        return;
    }
    m_editor->toggleBreakpoint(line);
    if (!m_editor->breakpoints().contains(line))
        return;
    if (!m_source)
        m_console->appendLine(tr("Line %1: the breakpoint is kept in the margin, but this build of Kobuki Studio "
                                 "has no gdb support to stop at C lines; use a `case STATE:` line or a condition.")
                                  .arg(line),
                              ConsolePanel::Kind::Event);
    else if (m_run->phase() != RunController::Phase::Idle && !m_source->isAttached())
        m_console->appendLine(tr("Line %1: source breakpoints take effect from the next Build & Run (F5), which "
                                 "starts the controller under gdb.").arg(line),
                              ConsolePanel::Kind::Event);
}

void MainWindow::refreshDebugMarks()
{
    QSet<QString> stateNames, chartMarks;
    QSet<int> lines;
    const auto *chart = m_chart ? &m_chart->document()->chart() : nullptr;
    for (const auto &bp : m_debug->breakpoints()) {
        if (bp.kind == DebugBreakpoint::Kind::EnterState) {
            stateNames << bp.stateName;
            if (chart && !chart->nodeByName(bp.stateName).isEmpty())
                chartMarks << chart->nodeByName(bp.stateName);
            if (!m_debug->isChartRun())
                if (const int line = m_debug->sourceLineOfState(bp.stateName))
                    lines << line;
        } else if (bp.kind == DebugBreakpoint::Kind::Transition) {
            chartMarks << bp.transitionId;
        }
    }
    m_stateList->setBreakpointStates(stateNames);
    m_editor->setDebugMarkLines(lines);
    if (m_chart)
        m_chart->setBreakpointMarks(chartMarks);
}

} // namespace ks::app
