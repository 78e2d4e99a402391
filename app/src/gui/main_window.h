// main_window.h - the IDE window: code editor, simulation view, controls, sensors, plots, console, docks.
#pragma once

#include <memory>

#include <functional>

#include <QMainWindow>
#include <QStringList>

#include "gui/document.h"
#include "ks/sim/simulation.h"

class QAction;
class QComboBox;
class QDockWidget;
class QLabel;
class QMenu;
class QSpinBox;
class QTabWidget;
class QTimer;
class QToolBar;

namespace ks::editor {
class CodeEditor;
class FindBar;
} // namespace ks::editor

namespace ks::sim {
class MonitorSet;
}
namespace ks::editor {
class ChartEditor;
}

namespace ks::app {

class BreakpointPanel;
class ConsolePanel;
class DebugController;
class DeployPanel;   // ---- deploy ----
class DiagnosticsPanel;
class DocumentFile;
class SourceDebugger;
class StateListPanel;
class TimelinePanel;
class VariablesPanel;
class WhyNotPanel;
class PlotPanel;
class RequirementsPanel;
struct GradedRun;
class RobotLogSession;
class RunController;
class SensorPanel;
class SimView;
class TaskLayouts;
class WorldDocument;
class WorldEditTool;
class Workspace;

/** How the window starts (tests turn off everything that touches the user's settings). */
struct MainWindowOptions {
    bool restoreSession = true;     ///< reopen the last workspace and layout from QSettings
    int autosaveInterval_ms = 5000; ///< sidecar autosave period
};

/**
 * The main window. It wires panels together and holds no simulation logic: the simulation runs
 * in a worker process behind RunController and is drawn through ks::sim::DebugDraw.
 */
class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    explicit MainWindow(const MainWindowOptions &options = {}, QWidget *parent = nullptr);
    ~MainWindow() override;

    /** Asks a yes/no question (tests replace it; default: a modal QMessageBox). */
    using Asker = std::function<bool(const QString &title, const QString &question)>;
    void setAsker(Asker asker) { m_ask = std::move(asker); }
    /** Shows an error (tests replace it; default: a modal QMessageBox). */
    using Warner = std::function<void(const QString &title, const QString &message)>;
    void setWarner(Warner warner) { m_warn = std::move(warner); }
    /** Asks "Save / Discard / Cancel" about unsaved documents (tests replace it; default: a QMessageBox). */
    using SaveChooser = std::function<SaveChoice(const QString &title, const QString &question)>;
    void setSaveChooser(SaveChooser chooser) { m_choose = std::move(chooser); }

    // ---- documents (see document.h) ----
    /** Adds a document the window asks about before quitting or switching workspace (not owned). */
    void addDocument(Document *document);
    void removeDocument(Document *document);
    const QList<Document *> &documents() const { return m_documents; }
    /**
     * Asks once about every dirty one of `documents` before `action` ("quitting"): Save saves them
     * all, Discard forgets their edits, Cancel keeps everything. True when the action may go on.
     */
    bool confirmUnsaved(const QList<Document *> &documents, const QString &action);
    /** Picks a file to save to; empty = cancelled (tests replace it; default: QFileDialog). */
    using SaveFileChooser =
        std::function<QString(const QString &title, const QString &suggested, const QString &filter)>;
    void setSaveFileChooser(SaveFileChooser chooser) { m_chooseSaveFile = std::move(chooser); }

    // ---- files and workspace ----
    /** Creates a workspace in `folder` from the bundled template and opens it. */
    bool newFromTemplate(const QString &folder);
    /** Opens a controller .c (its folder is the workspace); offers autosave recovery. */
    bool openController(const QString &path);
    bool save();
    bool saveAs(const QString &path);
    /** Writes the editor text to the sidecar now (the timer does this periodically). */
    void autosaveNow();
    QStringList recentFiles() const;

    // ---- run ----
    /** Saves, compiles off the GUI thread, then starts the simulation (F5). */
    void buildAndRun();
    void togglePause();
    void stepTick();
    void resetRun();
    /** View → Layout → Reset layout: the current task's docks back to their first-start place and split. */
    void resetLayout();
    /** The per-task layouts (Edit, Run, Debug, Grade; View → Layout, Ctrl+1 ... Ctrl+4). */
    TaskLayouts *taskLayouts() const { return m_tasks; }
    void setSpeed(double factor);  ///< 0 = as fast as possible
    /** Selects the simulation profile by name ("robot", "cybersim"); false if unknown. */
    bool selectProfile(const QString &name);
    /** Selects a bundled world by name; false if unknown. */
    bool selectWorld(const QString &name);
    void setWorldEditMode(bool on);
    /** Opens a world file and makes it the current world (also listed in the world chooser). */
    bool openWorldFile(const QString &path);
    /** Saves the (edited) current world as a world file. */
    bool saveWorldAs(const QString &path);

    // ---- robot log (main_window_robotlog.cpp) ----
    /**
     * Opens a robot log (kobuki-robot --log, .kslog) like a finished run: timeline, sensors,
     * plots, state. With a controller open (the .c or the statechart in front, saved first) it
     * is built and fed the logged inputs in the isolated worker, and the first tick where its
     * outputs differ from the robot's is marked on the timeline and reported. A corrupt or
     * truncated log is an error dialog naming the byte offset; false then.
     */
    bool openRobotLog(const QString &path);
    /** The open robot log (isOpen() false when none is shown). */
    const RobotLogSession *robotLogSession() const { return m_robotLog.get(); }

    // ---- parts (for tests and the integration of later panels) ----
    ks::editor::CodeEditor *editor() const { return m_editor; }
    ks::editor::FindBar *findBar() const { return m_findBar; }
    Workspace *workspace() const { return m_workspace; }
    DiagnosticsPanel *diagnosticsPanel() const { return m_diagnostics; }
    ConsolePanel *consolePanel() const { return m_console; }
    SimView *simView() const { return m_simView; }
    SensorPanel *sensorPanel() const { return m_sensors; }
    PlotPanel *plotPanel() const { return m_plots; }
    RequirementsPanel *requirementsPanel() const { return m_requirements; }
    RunController *runController() const { return m_run; }
    WorldDocument *worldDocument() const { return m_worldDoc; }
    WorldEditTool *worldEditTool() const { return m_editTool; }
    QTabWidget *editorTabs() const { return m_tabs; }

    /**
     * Grades the last built controller against the navigation suite, off the GUI thread; with the
     * panel's "Both odometry profiles" box checked, in the robot and the CyberSim profile.
     */
    void startGrade();
    /** Limits Grade to these scenarios of the suite, `seeds` seeds each (0 = the suite's); empty = all. */
    void setGradeScope(const QStringList &scenarios, int seeds = 0);
    /**
     * Opens a graded failing run at its failing moment (double-click on a failed lamp): loads the
     * scenario's world with the graded start, selects its profile and seed, rebuilds the graded
     * controller and runs the scenario (with its scripted presses) at full speed until the
     * failure's t, where it stops; the message goes to the status bar and the Requirements panel.
     * False, with the reason in the console, when there is no such graded run.
     */
    bool openGradedFailure(const GradedRun &run);

    // ---- statecharts (main_window_chart.cpp) ----
    /**
     * Opens any document by its kind: a statechart (.scxml), a world (.json) or a controller (.c).
     * Needs no workspace (command line, Open recent, the installed file association).
     */
    bool openDocument(const QString &path);
    /**
     * Opens a statechart in the Statechart tab beside the code editor; asks Save/Discard/Cancel
     * first when the open chart has unsaved edits, and offers its autosave recovery.
     */
    bool openChart(const QString &path);
    /** Starts a new, untitled statechart (an initial state and one state) in the Statechart tab. */
    bool newChart();
    /** Copies the bundled template chart into the workspace (controller.scxml) and opens it. */
    bool newChartFromTemplate();
    /** Saves the chart (Save As when it has no file yet). */
    bool saveChart();
    bool saveChartAs(const QString &path);
    /** Drops the chart's unsaved edits and reloads its file (asks first). */
    bool revertChart();
    /** True when the chart has edits that are not in its file. */
    bool chartModified() const;
    /** The chart's file, empty while untitled or when no chart is open. */
    QString chartPath() const;
    /** Where Build & Run, Grade and Deploy put the chart's generated C (never a hand-written file). */
    QString generatedChartCPath() const;
    /** Save/Discard/Cancel for the chart's unsaved edits before `action`; false = cancelled. */
    bool maybeSaveChart(const QString &action);
    /**
     * Imports a controller .c as a new, unsaved statechart (File > Import C...); a file the import
     * refuses is reported with its file:line reasons and changes nothing.
     */
    bool importC(const QString &cPath);
    /** Exports the open chart's diagram as .png or .svg (by extension), e.g. for a lab report. */
    bool exportDiagram(const QString &path);
    /** Offers the autosaved untitled chart of a previous session (if any). */
    bool offerUntitledChartRecovery();
    /** The Statechart tab's editor, null until a chart is opened. */
    ks::editor::ChartEditor *chartEditor() const { return m_chart; }
    /** Save, Save As, Undo, Redo: one action each, acting on the document of the current tab. */
    QAction *saveAction() const { return m_saveAction; }
    QAction *saveAsAction() const { return m_saveAsAction; }
    QAction *undoAction() const { return m_undoAction; }
    QAction *redoAction() const { return m_redoAction; }

    // ---- debugging ----
    DebugController *debugController() const { return m_debug; }
    BreakpointPanel *breakpointPanel() const { return m_breakpointPanel; }
    StateListPanel *stateListPanel() const { return m_stateList; }
    VariablesPanel *variablesPanel() const { return m_variables; }
    WhyNotPanel *whyNotPanel() const { return m_whyNot; }
    TimelinePanel *timelinePanel() const { return m_timeline; }
    SourceDebugger *sourceDebugger() const { return m_source; }
    /** Continues a stopped or paused run (F5 while stopped with nothing edited). */
    void debugContinue();
    /** Shows row `index` everywhere (world view, sensors, variables, why-not); pauses a running run. */
    void scrubTo(int index);
    /** Index of the row shown by a scrub or a stop, -1 = the latest row. */
    int shownRow() const { return m_shownRow; }
    /** Rewinds the run to the shown row and runs on from it (Continue from here). */
    bool continueFromHere();
    /** F9: a breakpoint on the selected chart element, on the state list's selection, or on the editor's line. */
    void toggleBreakpointAtCursor();
    // ---- deploy ----
    /** The Deploy dock (target settings, deploy steps and log, virtual Kobuki). */
    DeployPanel *deployPanel() const { return m_deployPanel; }
    /** Saves, builds for the robot and deploys from the Deploy dock (toolbar "Deploy to robot"). */
    void deployToRobot();
    /** Saves, then runs the controller against the virtual Kobuki in the current world. */
    void runOnVirtualKobuki();

signals:
    /** A Grade run finished (score out of maxScore). */
    void gradeFinished(double score, double maxScore);

protected:
    void closeEvent(QCloseEvent *event) override;
    void showEvent(QShowEvent *event) override;

private:
    void createEditor();
    void createDocks();
    void createActions();
    void createRunToolBar();
    void restoreLayout();
    void saveLayout();
    void updateTitle();
    void addRecentFile(const QString &path);
    void rebuildRecentMenu();
    /** True when the world chooser's current world is a file of the user (not a bundled one). */
    QString ownWorldFile() const;
    bool saveWorldDocument(QString *error);
    /** Loads the world of chooser entry `index` without asking about edits; false if it fails. */
    bool loadWorldAt(int index, const QString &key);
    void createDocuments();
    void storeBreakpoints();
    void onChangedOnDisk(const QString &path);
    void onOpenAction();
    void onNewAction();
    void onSaveAsAction();
    void loadWorkspaceSettings();
    void connectRun();
    void onBuildFinished(bool ok);
    void onRowsAppended();
    void onDiagnosticActivated(const QString &file, int line, int column);
    void updateRunActions();
    void updateFirstStepsHint();
    void showStudentGuide();
    void applyDefaultSplit();
    void onOpenWorldFile();
    void onSaveWorldAs();
    QStringList stateNamesFromSource() const;
    void restartMonitors();
    void onOpenChartAction();
    void onSaveChartAsAction();
    void onImportCAction();
    void onExportDiagramAction();
    bool chartTabIsCurrent() const;
    ks::editor::ChartEditor *ensureChartEditor();
    void onChartChangedOnDisk(const QString &path);
    void updateChartTab();
    void autosaveChart();
    /** Save, Save As, Undo and Redo follow the current tab (enabled for its document only). */
    void updateEditActions();
    void createDocumentActions(QMenu *file, QMenu *edit);
    void buildAndRunChart();
    /**
     * Saves the chart and generates its C into generated/ for a control period (0 = the selected
     * profile's); the file's path, empty on errors (listed in the console).
     */
    QString generateChartC(int period_ms = 0);
    /**
     * The controller that Deploy and the virtual Kobuki use, saved first: the chart's generated C
     * when the Statechart tab is in front, else the workspace's .c. Empty (after saying why) if none.
     */
    QString savedControllerSource(const QString &what, int period_ms);
    void feedMonitors();
    void updateLamps();
    ks::sim::SimConfig simConfig() const;
    // ---- debugging ----
    void createDebugging();
    void onDebugRowsAppended();
    void onDebugBuildFinished(bool ok);
    void showDebugRow(size_t index);
    void refreshDebugMarks();
    bool debugShouldContinue() const;
    void connectChartDebugging();
    bool debugStepSourceLine();
    // ---- grade view (main_window_grade.cpp) ----
    struct GradeSession;
    void showGradeResult();
    std::shared_ptr<GradeSession> m_gradeSession;   ///< the last grade: its reports, for reproducing a failure
    QStringList m_gradeScenarios;                   ///< setGradeScope()
    int m_gradeSeeds = 0;
    bool m_gradePinned = false;   ///< the panel shows the graded lamps (not the live ones) until the next F5
    // ---- robot log ----
    void createRobotLog();
    void onOpenRobotLogAction();
    void updateRobotLogDivergence();
    std::unique_ptr<RobotLogSession> m_robotLog;
    int m_reportedDivergence = -2;   ///< tick last reported (-1: "identical" reported, -2: nothing yet)
    QString m_robotLogController;    ///< file name of the controller replayed beside the log
    bool m_divergenceShown = false;  ///< the ended replay was scrubbed to its divergence
    // ---- deploy ----
    void createDeploy();
    void syncDeploySettings();
    DeployPanel *m_deployPanel = nullptr;
    QString m_deploySettingsFolder;   ///< workspace whose deploy settings the panel shows

    MainWindowOptions m_options;
    Asker m_ask;
    Warner m_warn;
    SaveChooser m_choose;
    QList<Document *> m_documents;
    std::unique_ptr<FunctionDocument> m_codeDocument;    ///< the controller .c in the editor
    std::unique_ptr<FunctionDocument> m_worldDocument;   ///< the world shown (and edited)
    bool m_restoringBreakpoints = false;
    void createTaskLayouts();
    TaskLayouts *m_tasks = nullptr;   ///< one dock layout per task (Edit, Run, Debug, Grade)
    QAction *m_resetLayoutAction = nullptr;
    bool m_defaultSplitDone = false;
    bool m_playSeen = false;   ///< this run's controller has seen B0 (or driven): no first-steps hint
    bool m_layoutRestored = false;   ///< the dock layout came from QSettings (no default split)
    QString m_worldKey;   ///< chooser key (bundled name or file path) of the world loaded in m_worldDoc
    Workspace *m_workspace = nullptr;
    QTabWidget *m_tabs = nullptr;
    ks::editor::CodeEditor *m_editor = nullptr;
    ks::editor::FindBar *m_findBar = nullptr;
    DiagnosticsPanel *m_diagnostics = nullptr;
    ConsolePanel *m_console = nullptr;
    SimView *m_simView = nullptr;
    SensorPanel *m_sensors = nullptr;
    PlotPanel *m_plots = nullptr;
    RequirementsPanel *m_requirements = nullptr;
    RunController *m_run = nullptr;
    WorldDocument *m_worldDoc = nullptr;
    WorldEditTool *m_editTool = nullptr;
    QToolBar *m_worldEditBar = nullptr;
    size_t m_trailFed = 0;   ///< rows already added to the view's trail
    std::shared_ptr<ks::sim::MonitorSet> m_monitors;   ///< live lamps of the current run
    size_t m_monitorFed = 0;                           ///< rows already observed by m_monitors
    bool m_grading = false;
    ks::editor::ChartEditor *m_chart = nullptr;
    DocumentFile *m_chartFile = nullptr;    ///< the chart's file: saved bytes, autosave sidecar, watcher
    /**
     * The chart as a Document for the Save/Discard/Cancel prompt. It is not in m_documents: a chart
     * does not belong to the workspace (opening another controller keeps it), so only quitting and
     * replacing the chart ask about it.
     */
    std::unique_ptr<FunctionDocument> m_chartDocument;
    SaveFileChooser m_chooseSaveFile;
    bool m_chartReloadPromptOpen = false;
    QByteArray m_chartDeclinedDisk;
    QString m_importedFrom;   ///< the .c an untitled chart was imported from (Save As suggests its name)   ///< file contents whose reload the student declined
    QAction *m_saveAction = nullptr;
    QAction *m_saveAsAction = nullptr;
    QAction *m_undoAction = nullptr;
    QAction *m_redoAction = nullptr;
    QTimer *m_autosaveTimer = nullptr;
    QMenu *m_recentMenu = nullptr;
    QMenu *m_viewMenu = nullptr;
    QAction *m_runAction = nullptr;
    QAction *m_pauseAction = nullptr;
    QAction *m_stepAction = nullptr;
    QAction *m_resetAction = nullptr;
    QAction *m_stopAction = nullptr;
    QAction *m_gradeAction = nullptr;
    class GuideWindow *m_guide = nullptr;
    QAction *m_followAction = nullptr;
    QAction *m_editWorldAction = nullptr;
    QComboBox *m_speedBox = nullptr;
    QComboBox *m_profileBox = nullptr;
    QComboBox *m_worldBox = nullptr;
    QSpinBox *m_seedBox = nullptr;
    QLabel *m_rtfLabel = nullptr;
    QLabel *m_timeLabel = nullptr;
    bool m_reloadPromptOpen = false;
    // ---- debugging ----
    DebugController *m_debug = nullptr;
    BreakpointPanel *m_breakpointPanel = nullptr;
    StateListPanel *m_stateList = nullptr;
    VariablesPanel *m_variables = nullptr;
    WhyNotPanel *m_whyNot = nullptr;
    TimelinePanel *m_timeline = nullptr;
    SourceDebugger *m_source = nullptr;
    QTimer *m_debugRefresh = nullptr;
    int m_shownRow = -1;
    int32_t m_lastState = -1;
    bool m_chartModified = false;
};

} // namespace ks::app
