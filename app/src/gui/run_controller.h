// run_controller.h - builds the controller off the GUI thread and paces an InteractiveRun worker in real time.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <QTemporaryDir>

#include "ks/sim/debug/recording.h"
#include "ks/sim/isolation/isolated_run.h"
#include "ks/sim/world.h"

class QTimer;
template <typename T> class QFutureWatcher;

namespace ks::app {

/**
 * The IDE's run loop. Compiles with ks::sim::buildController on a thread pool, then drives a
 * ks::sim::InteractiveRun (student code lives in the worker process, never here) at a chosen
 * speed from a frame timer. Keeps every row received so far for plots, sensors and export.
 */
class RunController : public QObject {
    Q_OBJECT
public:
    enum class Phase { Idle, Building, Running, Paused, Ended };
    Q_ENUM(Phase)

    explicit RunController(QObject *parent = nullptr);
    ~RunController() override;

    /** Compiles `sourcePath`, then runs it in `world` with `config` (replaces a current run). */
    void buildAndRun(const QString &sourcePath, const ks::sim::WorldDef &world,
                     const ks::sim::SimConfig &config);
    /**
     * Compiles `sourcePath`, then replays a robot log into it: `replaySpec` carries the logged
     * inputs (RunSpec::inputRows, see ks::sim::robotLogReplaySpec); the worker is isolated and
     * sandboxed like every run. Rows get `poses[tick]` (the log's odometry) as their pose when
     * given. A replay runs as fast as the worker goes; everything else (pause, step, breakpoints,
     * rewind, continue from here after an edit) works as in a simulated run.
     */
    void buildAndReplay(const QString &sourcePath, const ks::sim::RunSpec &replaySpec,
                        std::vector<ks::sim::Pose> poses = {});
    /** Shows finished rows without a worker (a robot log without a controller): phase Ended. */
    void showRows(std::vector<ks::sim::TraceRow> rows);
    /** True while the current (or last) run replays a robot log or shows rows without a worker. */
    bool isReplay() const { return m_replay.has_value() || m_rowsOnly; }
    /** Restarts the last build from t = 0 in `world` (edits survive), keeping run/pause. */
    void reset(const ks::sim::WorldDef &world, const ks::sim::SimConfig &config);
    /** Ends the worker; rows stay for inspection. */
    void stop();
    void pause();
    void resume();
    /** One control tick while paused (F10). */
    void step();
    /** Speed factor of simulated to wall time; 0 = as fast as the worker goes. */
    void setSpeed(double factor);
    double speed() const { return m_speed; }
    /** Virtual button press (down) or release of B0..B2 in the running simulation. */
    void setButton(int button, bool down);
    bool buttonDown(int button) const;

    Phase phase() const { return m_phase; }
    const std::vector<ks::sim::TraceRow> &rows() const { return m_rows; }
    const ks::sim::ControllerBuild &lastBuild() const { return m_build; }
    /** Measured simulated seconds per wall second over the last second of running. */
    double realTimeFactor() const { return m_rtf; }
    /** Frame period of the pacing timer, ms (60 Hz by default). */
    void setFramePeriod(int ms);

    // ---- debugging ----
    /**
     * Asked for every new row (prev = the row before it, nullptr on tick 0); returning true stops
     * the run after that row, exactly: later rows the worker already produced are dropped and a
     * fresh worker replays the inputs through that tick (resyncing()).
     */
    using BreakCheck = std::function<bool(const ks::sim::TraceRow *prev, const ks::sim::TraceRow &row)>;
    void setBreakCheck(BreakCheck check) { m_breakCheck = std::move(check); }
    /** The run's input log: every button change with the tick it applies before (replays use it). */
    const std::vector<ks::sim::debug::InputEvent> &inputs() const { return m_inputs; }
    /**
     * Rewinds to just after row `tick`: rows after it are dropped, a fresh worker replays the
     * recorded inputs through it (later recorded inputs replay at their ticks when the run goes
     * on, so unchanged code reproduces the original rows). Runs on when `runOn`, else paused.
     * False when there is no such row or no build.
     */
    bool rewindTo(uint32_t tick, bool runOn);
    /**
     * Continue from here after an edit: compiles `sourcePath` off the GUI thread, then rewinds to
     * `tick` with the code that ran there and hot-swaps the new build in for tick + 1 on (the
     * worker carries the statics over by name). buildFinished() reports the compile; a failed
     * build leaves the run where it is.
     */
    void rebuildAndContinueFrom(const QString &sourcePath, uint32_t tick);
    /** Workers of later runs start debuggable (gdb may attach; no CPU watchdog), for source breakpoints. */
    void setDebuggable(bool on) { m_debuggable = on; }
    /** While held, no ticks are asked of the worker (e.g. until gdb is attached). */
    void setHold(bool hold) { m_hold = hold; }
    /** What the last hot swap carried over ("swapped at tick 90; carried: state, ..."). */
    const QString &lastSwapReport() const { return m_lastSwapReport; }
    /** True while a fresh worker replays ticks that are already in rows(). */
    bool resyncing() const { return m_runner && m_received < m_rows.size(); }
    /** Replayed ticks that differed from the recorded row (0 = the replay was deterministic). */
    uint64_t replayMismatches() const { return m_replayMismatches; }
    /** Ticks asked from the worker whose rows have not reached rows() yet (they still arrive after a pause). */
    uint64_t ticksInFlight() const { return m_runner && !m_runner->ended() && m_requested > m_received ? m_requested - m_received : 0; }
    /** Names of the controller variables reported with the rows (empty until the worker reports them). */
    const std::vector<std::string> &variableNames() const { return m_variableNames; }
    /** Variable values after row i (parallel to rows(); empty when not reported). */
    const std::vector<std::vector<double>> &rowVariables() const { return m_rowVariables; }
    /** The spec of the current run's worker (world file, config, seed). */
    const ks::sim::RunSpec &runSpec() const { return m_spec; }

signals:
    void phaseChanged(ks::app::RunController::Phase phase);
    /** Compilation ended; lastBuild() has the diagnostics and the compiler output. */
    void buildFinished(bool ok);
    /** New rows were appended to rows(). */
    void rowsAppended();
    /**
     * Every frame while running: `alpha` (0..1) is how far wall time has advanced towards the
     * next tick, for smooth drawing between ticks.
     */
    void frame(double alpha);
    /** rows() was cleared (new run or reset). */
    void rowsCleared();
    /** A line the controller printed. */
    void consoleLine(double t_s, const QString &text);
    /** A run event for the console ("started", "paused", "abnormal termination ..."). */
    void runEvent(const QString &text, bool error);
    // ---- debugging ----
    /** The break check held on row `tick`; the run is paused there. */
    void breakHit(uint32_t tick);
    /** rows() was cut back to `size` rows (a rewind); views showing later rows must drop them. */
    void rowsTruncated(size_t size);
    /** A worker process started (a run, a resync or a rewind); `pid` for a debugger to attach. */
    void workerStarted(int pid);
    /** The current worker is about to be ended (a debugger attached to it must let go now). */
    void workerEnding();
    /** The edited controller took over at tick `atTick` (report: what was carried over). */
    void swapped(uint32_t atTick, const QString &report, bool ok);
    /** A fresh worker has caught up with rows() after a stop or a rewind. */
    void resynced();

private:
    void setPhase(Phase phase);
    /** Compiles `sourcePath` on the thread pool (phase Building); onBuilt() starts the worker. */
    void startBuild(const QString &sourcePath, const QString &message);
    bool startWorker(const ks::sim::WorldDef &world, const ks::sim::SimConfig &config);
    void onBuilt();
    void onFrame();
    /** Rows and their controller variables, as they come from the worker. */
    struct Batch {
        std::vector<ks::sim::TraceRow> rows;
        std::vector<ks::sim::RowVariables> values;
    };
    void collect(Batch batch);
    void checkEnded();
    // ---- debugging ----
    bool launchWorker(std::string *error);
    void endWorker();
    Batch request(uint32_t ticks);
    void replayThrough(uint32_t tick);
    void maybeSwap();

    Phase m_phase = Phase::Idle;
    double m_speed = 1.0;
    ks::sim::ControllerBuild m_build;
    std::unique_ptr<ks::sim::InteractiveRun> m_runner;
    std::unique_ptr<QTemporaryDir> m_worldDir;
    std::vector<ks::sim::TraceRow> m_rows;
    ks::sim::WorldDef m_pendingWorld;
    ks::sim::SimConfig m_pendingConfig;
    ks::sim::SimConfig m_config;
    QFutureWatcher<ks::sim::ControllerBuild> *m_buildWatcher = nullptr;
    QTimer *m_frame = nullptr;
    QElapsedTimer m_clock;
    double m_lastFrame_s = 0.0;
    double m_tickDebt = 0.0;       ///< ticks owed to the pacing but not yet requested
    uint64_t m_requested = 0;      ///< ticks asked from the worker
    int m_stepsPending = 0;
    bool m_buttons[3] = {false, false, false};
    bool m_stoppedAtBreak = false;   ///< paused by a breakpoint (not by the user)
    int64_t m_lastInputTick[3] = {-1, -1, -1};   ///< tick of each button's last logged change (-1: none)
    // real-time factor window
    double m_rtfWallStart_s = 0.0;
    double m_rtfSimStart_s = 0.0;
    double m_rtf = 0.0;
    // ---- debugging ----
    BreakCheck m_breakCheck;
    ks::sim::RunSpec m_spec;
    std::vector<ks::sim::debug::InputEvent> m_inputs;
    size_t m_nextInput = 0;        ///< first input of m_inputs not yet sent to this worker
    uint64_t m_received = 0;       ///< rows received from this worker (replayed ones included)
    uint64_t m_replayMismatches = 0;
    std::vector<std::string> m_variableNames;
    std::vector<std::vector<double>> m_rowVariables;
    /** An edited controller that takes over at a tick (continue from here after an edit). */
    struct Swap {
        uint32_t atTick = 0;      ///< first tick the new controller runs
        ks::sim::ControllerBuild build;
    };
    ks::sim::ControllerBuild m_baseBuild;   ///< the build every worker of this run starts with
    std::vector<Swap> m_swaps;              ///< in tick order; replayed at their ticks
    size_t m_nextSwap = 0;                  ///< next swap for the current worker
    uint64_t m_replayTarget = 0;            ///< ticks a replay must reach (past the swaps)
    QString m_lastSwapReport;
    QFutureWatcher<ks::sim::ControllerBuild> *m_swapWatcher = nullptr;
    uint32_t m_swapFromTick = 0;
    bool m_debuggable = false;
    bool m_hold = false;
    // ---- robot log replay ----
    std::optional<ks::sim::RunSpec> m_replay;   ///< set: the worker replays these logged inputs
    std::optional<ks::sim::RunSpec> m_pendingReplay;
    std::vector<ks::sim::Pose> m_replayPoses;   ///< pose of each replayed tick (odometry)
    bool m_rowsOnly = false;                    ///< rows shown without a worker (showRows)
};

} // namespace ks::app
