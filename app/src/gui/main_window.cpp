// main_window.cpp - construction of the window: editor, docks, menus, run toolbar, remembered layout.
#include "gui/main_window.h"

#include "chart_editor.h"
#include "code/code_editor.h"
#include "code/find_bar.h"
#include "gui/console_panel.h"
#include "gui/diagnostics_panel.h"
#include "gui/guide_window.h"
#include "gui/plot_panel.h"
#include "gui/requirements_panel.h"
#include "gui/robot_log_view.h"
#include "gui/run_controller.h"
#include "gui/sensor_panel.h"
#include "gui/sim_view.h"
#include "gui/task_layouts.h"
#include "gui/window_fit.h"
#include "gui/workspace.h"
#include "gui/world_document.h"
#include "gui/world_edit_tool.h"

#include <algorithm>

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDockWidget>
#include <QFileInfo>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QScreen>
#include <QSettings>
#include <QSpinBox>
#include <QStatusBar>
#include <QTabWidget>
#include <QTimer>
#include <QToolBar>
#include <QUndoStack>
#include <QVBoxLayout>

namespace ks::app {

MainWindow::MainWindow(const MainWindowOptions &options, QWidget *parent)
    : QMainWindow(parent), m_options(options), m_workspace(new Workspace(this)),
      m_run(new RunController(this)), m_worldDoc(new WorldDocument(this)),
      m_autosaveTimer(new QTimer(this))
{
    setObjectName(QStringLiteral("KobukiStudioMainWindow"));
    m_ask = [this](const QString &title, const QString &question) {
        return QMessageBox::question(this, title, question) == QMessageBox::Yes;
    };
    m_warn = [this](const QString &title, const QString &message) {
        QMessageBox::warning(this, title, message);
    };
    m_choose = [this](const QString &title, const QString &question) {
        const auto answer = QMessageBox::question(this, title, question,
                                                  QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel,
                                                  QMessageBox::Save);
        return answer == QMessageBox::Save      ? SaveChoice::Save
               : answer == QMessageBox::Discard ? SaveChoice::Discard
                                                : SaveChoice::Cancel;
    };
    createDocuments();
    createEditor();
    createDocks();
    createActions();
    createRunToolBar();
    createDeploy();   // ---- deploy ----
    connectRun();
    createDebugging();
    createRobotLog();
    createTests();   // main_window_tests.cpp
    connect(m_workspace, &Workspace::changedOnDisk, this, &MainWindow::onChangedOnDisk);
    m_autosaveTimer->setInterval(options.autosaveInterval_ms);
    connect(m_autosaveTimer, &QTimer::timeout, this, &MainWindow::autosaveNow);
    m_autosaveTimer->start();
    // The first start takes its size from the screen (a 1280x720 laptop gets its whole screen).
    const QScreen *scr = screen() ? screen() : QGuiApplication::primaryScreen();
    resize(initialWindowSize(scr ? scr->availableGeometry().size() : QSize()));
    createTaskLayouts();   // after every dock exists: the as-built arrangement is each preset's base
    statusBar()->showMessage(tr("Ready"));
    if (m_worldBox->count() > 0)
        selectWorld(QStringLiteral("obstacle-front"));
    if (options.restoreSession)
        restoreLayout();
    updateTitle();
    updateRunActions();
}

MainWindow::~MainWindow()
{
    // The chart's undo stack clears itself (and signals) while the widgets are destroyed.
    if (m_chart) {
        m_chart->document()->undoStack()->disconnect(this);
        m_chart->disconnect(this);
    }
}

void MainWindow::createEditor()
{
    auto *central = new QWidget(this);
    auto *layout = new QVBoxLayout(central);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->setSpacing(0);
    m_tabs = new QTabWidget(central);
    m_tabs->setDocumentMode(true);
    m_editor = new ks::editor::CodeEditor(m_tabs);
    m_tabs->addTab(m_editor, tr("Controller (C)"));
    layout->addWidget(m_tabs, 1);
    m_findBar = new ks::editor::FindBar(central);
    m_findBar->setEditor(m_editor);
    layout->addWidget(m_findBar);
    setCentralWidget(central);
    connect(m_editor, &QsciScintilla::modificationChanged, this, &MainWindow::updateTitle);
}

void MainWindow::createDocks()
{
    auto dock = [this](const QString &title, const char *name, QWidget *widget, Qt::DockWidgetArea area) {
        auto *d = new QDockWidget(title, this);
        d->setObjectName(QLatin1String(name));
        d->setWidget(widget);
        addDockWidget(area, d);
        return d;
    };
    // Simulation view with the world editor's tool bar above it (shown in edit mode only).
    auto *simBox = new QWidget(this);
    auto *simLayout = new QVBoxLayout(simBox);
    simLayout->setContentsMargins(0, 0, 0, 0);
    simLayout->setSpacing(0);
    auto *editBar = m_worldEditBar = new QToolBar(tr("World editor"), simBox);
    editBar->setObjectName(QStringLiteral("worldEditBar"));
    simLayout->addWidget(editBar);
    m_simView = new SimView(simBox);
    simLayout->addWidget(m_simView, 1);
    auto *tool = m_editTool = new WorldEditTool(m_worldDoc, this);
    auto *modes = new QActionGroup(this);
    const std::pair<WorldEditTool::Mode, QString> modeNames[] = {
        {WorldEditTool::Mode::Select, tr("Select")},
        {WorldEditTool::Mode::AddBox, tr("Add box")},
        {WorldEditTool::Mode::AddCylinder, tr("Add cylinder")},
        {WorldEditTool::Mode::DrawFloor, tr("Draw floor")},
        {WorldEditTool::Mode::DrawHole, tr("Draw hole")},
        {WorldEditTool::Mode::DrawRamp, tr("Draw ramp")}};
    for (const auto &[mode, name] : modeNames) {
        QAction *a = editBar->addAction(name);
        a->setCheckable(true);
        a->setChecked(mode == WorldEditTool::Mode::Select);
        a->setData(static_cast<int>(mode));
        modes->addAction(a);
        const WorldEditTool::Mode m = mode;
        connect(a, &QAction::triggered, tool, [tool, m] { tool->setMode(m); });
    }
    connect(tool, &WorldEditTool::modeChanged, this, [modes](WorldEditTool::Mode mode) {
        for (QAction *a : modes->actions())
            a->setChecked(a->data().toInt() == static_cast<int>(mode));
    });
    editBar->addSeparator();
    QAction *del = editBar->addAction(tr("Delete"), tool, &WorldEditTool::deleteSelection);
    del->setToolTip(tr("Delete the selected obstacle, hole or ramp (Del)"));
    QAction *undo = m_worldDoc->undoStack()->createUndoAction(this, tr("Undo"));
    QAction *redo = m_worldDoc->undoStack()->createRedoAction(this, tr("Redo"));
    editBar->addAction(undo);
    editBar->addAction(redo);
    editBar->addSeparator();
    editBar->addAction(tr("Save world as..."), this, &MainWindow::onSaveWorldAs);
    editBar->setVisible(false);
    m_simView->setWorld(&m_worldDoc->world());
    connect(m_worldDoc, &WorldDocument::changed, this, [this] {
        if (m_run->phase() == RunController::Phase::Idle || m_run->rows().empty())
            m_simView->showStartPose();
        m_simView->invalidateWorld();
    });

    QDockWidget *sim = dock(tr("Simulation"), "simulationDock", simBox, Qt::RightDockWidgetArea);
    m_sensors = new SensorPanel(this);
    QDockWidget *sensors = dock(tr("Sensors"), "sensorsDock", m_sensors, Qt::RightDockWidgetArea);
    m_requirements = new RequirementsPanel(this);
    QDockWidget *reqs = dock(tr("Requirements"), "requirementsDock", m_requirements, Qt::RightDockWidgetArea);
    m_console = new ConsolePanel(this);
    QDockWidget *console = dock(tr("Console"), "consoleDock", m_console, Qt::BottomDockWidgetArea);
    m_diagnostics = new DiagnosticsPanel(this);
    QDockWidget *diags = dock(tr("Diagnostics"), "diagnosticsDock", m_diagnostics, Qt::BottomDockWidgetArea);
    m_plots = new PlotPanel(this);
    m_plots->setRows(&m_run->rows());
    QDockWidget *plots = dock(tr("Plots"), "plotsDock", m_plots, Qt::BottomDockWidgetArea);
    splitDockWidget(sim, sensors, Qt::Horizontal);
    tabifyDockWidget(sensors, reqs);
    sensors->raise();
    splitDockWidget(console, plots, Qt::Horizontal);
    tabifyDockWidget(console, diags);
    console->raise();
    connect(m_diagnostics, &DiagnosticsPanel::activated, this, &MainWindow::onDiagnosticActivated);
}

void MainWindow::createActions()
{
    QMenu *file = menuBar()->addMenu(tr("&File"));
    file->addAction(tr("&New from template..."), QKeySequence::New, this, &MainWindow::onNewAction);
    file->addAction(tr("&Open..."), QKeySequence::Open, this, &MainWindow::onOpenAction);
    m_recentMenu = file->addMenu(tr("Open &recent"));
    rebuildRecentMenu();
    QMenu *edit = menuBar()->addMenu(tr("&Edit"));
    createDocumentActions(file, edit);   // Save, Save As, Undo, Redo, the statechart entries
    file->addSeparator();
    file->addAction(tr("Open &world..."), this, &MainWindow::onOpenWorldFile);
    file->addAction(tr("Save world as..."), this, &MainWindow::onSaveWorldAs);
    file->addSeparator();
    file->addAction(tr("Open robot &log..."), this, &MainWindow::onOpenRobotLogAction)
        ->setToolTip(tr("Show a log recorded on the robot (kobuki-robot --log) and replay it into the open controller"));
    file->addSeparator();
    file->addAction(tr("&Quit"), QKeySequence::Quit, this, &QWidget::close);

    edit->addSeparator();
    edit->addAction(tr("&Find..."), QKeySequence::Find, this, [this] { m_findBar->activate(false); });
    edit->addAction(tr("Find and &replace..."), QKeySequence(tr("Ctrl+H")), this,
                    [this] { m_findBar->activate(true); });
    edit->addAction(tr("Find &next"), QKeySequence::FindNext, this, [this] { m_findBar->findNext(false); });
    edit->addAction(tr("Find &previous"), QKeySequence::FindPrevious, this,
                    [this] { m_findBar->findNext(true); });
    edit->addAction(tr("&Complete"), QKeySequence(tr("Ctrl+Space")), m_editor,
                    &QsciScintilla::autoCompleteFromAll);
    edit->addAction(tr("Go to next &diagnostic"), QKeySequence(tr("Alt+Down")), this, [this] {
        const int current = m_diagnostics->currentIndex().row();
        m_diagnostics->activateRow(current + 1 < m_diagnostics->topLevelItemCount() ? current + 1 : 0);
    });

    QMenu *run = menuBar()->addMenu(tr("&Run"));
    m_runAction = run->addAction(tr("&Build && Run"), QKeySequence(Qt::Key_F5), this, &MainWindow::buildAndRun);
    m_runAction->setToolTip(tr("Save, compile and run the controller in the simulator (F5)"));
    m_pauseAction = run->addAction(tr("&Pause"), QKeySequence(Qt::Key_F6), this, &MainWindow::togglePause);
    m_stepAction = run->addAction(tr("&Step one tick"), QKeySequence(Qt::Key_F10), this, &MainWindow::stepTick);
    m_stepAction->setToolTip(tr("Advance one control tick (80 ms in the robot profile) (F10)"));
    m_stepAction->setIconText(tr("Step"));   // the tool bar's short text: all of it fits 1280 px
    m_resetAction = run->addAction(tr("&Reset"), QKeySequence(tr("Ctrl+Shift+F5")), this, &MainWindow::resetRun);
    m_resetAction->setToolTip(tr("Restart the run from the start pose; world edits are kept"));
    m_stopAction = run->addAction(tr("S&top"), QKeySequence(tr("Shift+F5")), m_run, &RunController::stop);
    m_stopAction->setToolTip(tr("End the run; its trace stays on the timeline (Shift+F5)"));
    m_stopAction->setEnabled(false);
    m_gradeAction = run->addAction(tr("&Grade"), QKeySequence(tr("Ctrl+Shift+G")), this, &MainWindow::startGrade);
    m_gradeAction->setToolTip(tr("Grade the controller against the course's requirements (Ctrl+Shift+G)"));
    run->addSeparator();
    QAction *bp = run->addAction(tr("Toggle &breakpoint"), QKeySequence(Qt::Key_F9), this,
                                 &MainWindow::toggleBreakpointAtCursor);
    bp->setToolTip(tr("Break on the selected chart state or transition, the selected state in the state list, "
                      "or the editor's line (a `case STATE:` line breaks on entering STATE) (F9)"));

    m_viewMenu = menuBar()->addMenu(tr("&View"));
    for (QDockWidget *d : findChildren<QDockWidget *>())
        m_viewMenu->addAction(d->toggleViewAction());
    m_viewMenu->addSeparator();
    m_followAction = m_viewMenu->addAction(tr("&Follow the robot"));
    m_followAction->setIconText(tr("Follow"));
    m_followAction->setToolTip(tr("Keep the robot in the middle of the simulation view"));
    m_followAction->setCheckable(true);
    connect(m_followAction, &QAction::toggled, m_simView, &SimView::setFollow);
    connect(m_simView, &SimView::followChanged, m_followAction, &QAction::setChecked);
    QAction *trail = m_viewMenu->addAction(tr("Show path &trail"));
    trail->setCheckable(true);
    trail->setChecked(true);
    connect(trail, &QAction::toggled, m_simView, &SimView::setTrailVisible);
    m_viewMenu->addAction(tr("Fit &robot and obstacles"), m_simView, &SimView::fitWorld);
    m_viewMenu->addAction(tr("Fit whole &world"), m_simView, &SimView::fitAll);
    m_resetLayoutAction = m_viewMenu->addAction(tr("Reset &layout"), this, &MainWindow::resetLayout);
    m_editWorldAction = m_viewMenu->addAction(tr("&Edit world"));
    m_editWorldAction->setCheckable(true);
    connect(m_editWorldAction, &QAction::toggled, this, &MainWindow::setWorldEditMode);

    QMenu *help = menuBar()->addMenu(tr("&Help"));
    help->addAction(tr("&Student guide"), QKeySequence::HelpContents, this, &MainWindow::showStudentGuide);
    help->addAction(tr("&About Kobuki Studio"), this, [this] {
        QMessageBox::about(this, tr("About Kobuki Studio"),
                           tr("Kobuki Studio %1\nA teaching IDE for Kobuki navigation in C.")
                               .arg(QApplication::applicationVersion()));
    });
}

void MainWindow::createRunToolBar()
{
    QToolBar *bar = addToolBar(tr("Run"));
    bar->setObjectName(QStringLiteral("runToolBar"));
    bar->addAction(m_runAction);
    bar->addAction(m_pauseAction);
    bar->addAction(m_stepAction);
    bar->addAction(m_resetAction);
    bar->addSeparator();
    bar->addWidget(new QLabel(tr(" Speed "), bar));
    m_speedBox = new QComboBox(bar);
    for (double f : {0.25, 0.5, 1.0, 2.0, 5.0, 10.0})
        m_speedBox->addItem(QStringLiteral("×%1").arg(f), f);
    m_speedBox->addItem(tr("max"), 0.0);
    m_speedBox->setCurrentIndex(2);
    m_speedBox->setToolTip(tr("Simulated time per wall-clock time"));
    connect(m_speedBox, &QComboBox::currentIndexChanged, this,
            [this](int i) { m_run->setSpeed(m_speedBox->itemData(i).toDouble()); });
    bar->addWidget(m_speedBox);
    m_rtfLabel = new QLabel(bar);
    m_rtfLabel->setMinimumWidth(90);
    m_rtfLabel->setToolTip(tr("Measured real-time factor"));
    bar->addWidget(m_rtfLabel);
    m_timeLabel = new QLabel(bar);
    m_timeLabel->setMinimumWidth(80);
    bar->addWidget(m_timeLabel);
    bar->addSeparator();
    bar->addWidget(new QLabel(tr(" World "), bar));
    m_worldBox = new QComboBox(bar);
    m_worldBox->setMinimumContentsLength(12);
    m_worldBox->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    for (const auto &w : ks::sim::bundledWorlds())
        m_worldBox->addItem(QString::fromStdString(w.title.empty() ? w.name : w.title),
                            QString::fromStdString(w.path));
    for (int i = 0; i < m_worldBox->count(); ++i)
        m_worldBox->setItemData(i, QFileInfo(m_worldBox->itemData(i).toString()).completeBaseName(),
                                Qt::UserRole + 1);
    connect(m_worldBox, &QComboBox::activated, this, [this](int i) {
        selectWorld(m_worldBox->itemData(i, Qt::UserRole + 1).toString());
    });
    bar->addWidget(m_worldBox);
    bar->addWidget(new QLabel(tr(" Profile "), bar));
    m_profileBox = new QComboBox(bar);
    m_profileBox->addItem(tr("robot"), static_cast<int>(KS_PROFILE_ROBOT));
    m_profileBox->addItem(tr("cybersim"), static_cast<int>(KS_PROFILE_CYBERSIM));
    m_profileBox->setToolTip(tr("robot: the myRIO loop (80 ms, wrapped angle); cybersim: the course's "
                                "old simulator (50 ms, cumulative angle, automatic Play press)"));
    bar->addWidget(m_profileBox);
    m_seedBox = new QSpinBox(bar);
    m_seedBox->setPrefix(tr("Seed "));
    m_seedBox->setRange(0, 1000000);
    m_seedBox->setValue(1);
    m_seedBox->setToolTip(tr("Seed of the sensor noise: the same seed gives the same run"));
    bar->addWidget(m_seedBox);
    bar->addSeparator();
    bar->addAction(m_followAction);
    bar->addAction(m_editWorldAction);
    connect(m_profileBox, &QComboBox::currentIndexChanged, this, [this](int i) {
        m_workspace->setSetting(QStringLiteral("profile"), m_profileBox->itemText(i));
    });
    connect(m_seedBox, &QSpinBox::valueChanged, this,
            [this](int v) { m_workspace->setSetting(QStringLiteral("seed"), v); });
}

void MainWindow::showEvent(QShowEvent *event)
{
    QMainWindow::showEvent(event);
    // The default split, once the window is shown at its size (a restored layout keeps its own).
    if (!m_layoutRestored && !m_defaultSplitDone) {
        m_defaultSplitDone = true;
        QTimer::singleShot(0, this, [this] { m_tasks->resetCurrent(); });
    }
}

void MainWindow::createTaskLayouts()
{
    using Task = TaskLayouts::Task;
    m_tasks = new TaskLayouts(this);
    // Edit: the editor or the chart gets the width; below it what a build says. Run: everything
    // as built. Debug: what a stop needs. Grade: the lamps with the simulation and the timeline.
    // (Tests sits beside Requirements on the right: Run and Debug show it, Edit keeps the width.)
    const QStringList below{QStringLiteral("consoleDock"), QStringLiteral("diagnosticsDock"),
                            QStringLiteral("breakpointsDock"), QStringLiteral("deployDock")};
    m_tasks->setPreset(Task::Edit, {below, {QStringLiteral("consoleDock")}});
    QStringList all;
    for (QDockWidget *d : findChildren<QDockWidget *>(Qt::FindDirectChildrenOnly))
        all << d->objectName();
    m_tasks->setPreset(Task::Run, {all, {QStringLiteral("sensorsDock"), QStringLiteral("consoleDock"),
                                         QStringLiteral("plotsDock")}});
    m_tasks->setPreset(Task::Debug,
                       {{QStringLiteral("simulationDock"), QStringLiteral("sensorsDock"), QStringLiteral("statesDock"),
                         QStringLiteral("variablesDock"), QStringLiteral("consoleDock"), QStringLiteral("whyNotDock"),
                         QStringLiteral("breakpointsDock"), QStringLiteral("timelineDock"),
                         QStringLiteral("testsDock")},
                        {QStringLiteral("variablesDock"), QStringLiteral("breakpointsDock"),
                         QStringLiteral("timelineDock")}});
    m_tasks->setPreset(Task::Grade,
                       {{QStringLiteral("simulationDock"), QStringLiteral("requirementsDock"),
                         QStringLiteral("consoleDock"), QStringLiteral("diagnosticsDock"),
                         QStringLiteral("timelineDock")},
                        {QStringLiteral("requirementsDock"), QStringLiteral("consoleDock"),
                         QStringLiteral("timelineDock")}});
    m_tasks->captureBase();
    m_tasks->setSizer([this](Task) { applyDefaultSplit(); });
    menuBar()->setCornerWidget(m_tasks->createSwitcher(menuBar()), Qt::TopRightCorner);

    QMenu *layouts = new QMenu(tr("&Layout"), this);
    layouts->addActions(m_tasks->actions()->actions());
    layouts->addSeparator();
    QAction *automatic = layouts->addAction(tr("Switch &automatically"));
    automatic->setObjectName(QStringLiteral("taskLayoutAutomatic"));
    automatic->setCheckable(true);
    automatic->setChecked(m_tasks->automatic());
    automatic->setToolTip(tr("Build & Run shows the Run layout, a breakpoint stop the Debug layout, Grade the "
                             "Grade layout, the statechart tab the Edit layout"));
    connect(automatic, &QAction::toggled, m_tasks, &TaskLayouts::setAutomatic);
    layouts->addAction(tr("Reset &layout"), this, &MainWindow::resetLayout)
        ->setToolTip(tr("Put the panels of this layout back where they were at the first start"));
    m_viewMenu->insertMenu(m_resetLayoutAction, layouts);
    m_viewMenu->removeAction(m_resetLayoutAction);   // it lives in the Layout menu now
    connect(m_tasks, &TaskLayouts::taskChanged, this, [this, automatic](TaskLayouts::Task task) {
        automatic->setChecked(m_tasks->automatic());
        statusBar()->showMessage(tr("%1 layout").arg(TaskLayouts::title(task)), 3000);
    });
    // The statechart in front while nothing runs: it gets the space.
    connect(m_tabs, &QTabWidget::currentChanged, this, [this] {
        if (chartTabIsCurrent() && m_run->phase() == RunController::Phase::Idle)
            m_tasks->follow(TaskLayouts::Task::Edit);
    });
}

void MainWindow::applyDefaultSplit()
{
    // The editor and the simulation get most of the height; the (empty) console a strip at the
    // bottom (about 8 lines at 720 px); the simulation more width than the panel beside it.
    auto shown = [this](const char *name) {
        auto *d = findChild<QDockWidget *>(QLatin1String(name), Qt::FindDirectChildrenOnly);
        return d && d->isVisible() ? d : nullptr;
    };
    QDockWidget *side = nullptr;
    for (const char *name : {"sensorsDock", "requirementsDock", "statesDock", "variablesDock"})
        if ((side = shown(name)))
            break;
    if (QDockWidget *sim = shown("simulationDock"); sim && side)
        resizeDocks({sim, side}, {width() * 2 / 5, width() / 4}, Qt::Horizontal);
    if (QDockWidget *console = shown("consoleDock"))
        resizeDocks({console}, {std::clamp(height() / 4, 140, 260)}, Qt::Vertical);
    m_simView->fitWorld();
}

void MainWindow::resetLayout()
{
    setWorldEditMode(false);
    m_tasks->resetCurrent();
    statusBar()->showMessage(tr("Layout reset"), 4000);
}

void MainWindow::restoreLayout()
{
    QSettings s;
    restoreGeometry(s.value(QStringLiteral("window/geometry")).toByteArray());
    // Each task's layout; settings written before the task layouts had only the window's state.
    m_layoutRestored = m_tasks->restore() || restoreState(s.value(QStringLiteral("window/state")).toByteArray());
    // A geometry saved on a larger monitor (or while a dock was too wide) is pulled onto this screen.
    if (const QScreen *scr = screen())
        setGeometry(clampToScreen(geometry(), scr->availableGeometry()));
    const QString last = s.value(QStringLiteral("workspace/last")).toString();
    if (!last.isEmpty() && QFileInfo::exists(last))
        openController(last);
    // The statechart of the last session, and the tab that was in front.
    const QString chart = s.value(QStringLiteral("chart/last")).toString();
    if (!chart.isEmpty() && QFileInfo::exists(chart))
        openChart(chart);
    offerUntitledChartRecovery();
    if (m_chart && !s.value(QStringLiteral("chart/current")).toBool())
        m_tabs->setCurrentWidget(m_editor);
}

void MainWindow::saveLayout()
{
    if (!m_options.restoreSession)
        return;
    QSettings s;
    s.setValue(QStringLiteral("window/geometry"), saveGeometry());
    m_tasks->save();
    s.setValue(QStringLiteral("workspace/last"), m_workspace->controllerPath());
    s.setValue(QStringLiteral("chart/last"), chartPath());
    s.setValue(QStringLiteral("chart/current"), chartTabIsCurrent());
}

void MainWindow::closeEvent(QCloseEvent *event)
{
    if (!confirmUnsaved(m_documents + QList<Document *>{m_chartDocument.get()}, tr("quitting"))) {
        event->ignore();
        return;
    }
    m_run->stop();
    saveLayout();
    event->accept();
}

void MainWindow::setWorldEditMode(bool on)
{
    if (m_editWorldAction->isChecked() != on)
        m_editWorldAction->setChecked(on);
    m_worldEditBar->setVisible(on);
    m_simView->setEditTool(on ? m_editTool : nullptr);
    updateFirstStepsHint();
    if (on && m_run->phase() == RunController::Phase::Running) {
        m_run->pause();
        m_console->appendLine(tr("World editing: the run is paused; edits take effect at Reset."),
                              ConsolePanel::Kind::Event);
    }
}

void MainWindow::showStudentGuide()
{
    if (!m_guide)
        m_guide = new GuideWindow(this);
    if (!m_guide->showPage(QStringLiteral("student-guide.md")))
        statusBar()->showMessage(tr("The student guide is not installed next to this program"), 8000);
    if (QScreen *screen = this->screen())   // 900x640 at most; a small screen gets less
        m_guide->setGeometry(clampToScreen(QRect(m_guide->pos(), m_guide->size()), screen->availableGeometry()));
    m_guide->show();
    m_guide->raise();
    m_guide->activateWindow();
}

} // namespace ks::app
