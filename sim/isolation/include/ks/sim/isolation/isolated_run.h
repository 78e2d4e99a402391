// ks/sim/isolated_run.h - compile student C and simulate it in a worker process (crash-proof for the caller).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ks/sim/debug_draw.h"   // simulation.h uses DebugDraw without including it
#include "ks/sim/diagnostic.h"
#include "ks/sim/simulation.h"
#include "ks/sim/trace.h"
#include "ks/student_build/build.h"
#include "ks/student_build/flags.h"
#include "ks/student_build/submission.h"

namespace ks::sim {

// Student C is compiled by ks::student_build (sim/student_build): one shim and one rule for the simulator,
// the robot and the compile check. These names keep the simulator's callers short.

/** Result of compiling a controller into a loadable module (student_build::ModuleBuild). */
using ControllerBuild = ks::student_build::ModuleBuild;
/** How to compile it (compiler, extra flags, build folder, nav folder). */
using BuildOptions = ks::student_build::ModuleOptions;

/**
 * Compiles `source` (+ any other .c beside it that does not define the controller or main)
 * against the course headers, with the rules of docs/which-files-build.md: headers looked up
 * case-insensitively, the submission's own headers first, Windows include paths mapped by base
 * name, `#define int16_t short` tolerated, printf without <stdio.h>, myRIO calls linked to stubs,
 * integer-width parameter differences and the older 7-parameter prototype called through an
 * adapter. A missing KobukiNavigationStatechart is a diagnostic.
 */
inline ControllerBuild buildController(const std::string &source, const BuildOptions &options = {})
{
    return ks::student_build::buildModule(source, options);
}

using ks::student_build::definesController;   ///< comments and strings ignored
using ks::student_build::discardBuild;        ///< removes the temp dir of a build made by buildController
using ks::student_build::navRuntimeDir;       ///< course headers (include/) and myRIO layer (compat/)

/** Path of the ks-sim-worker executable: env KS_WORKER, else beside the running executable, else the build tree's. */
std::string workerExecutable();

/** How a run ended. */
enum class RunEnd { Completed, AbnormalTermination, StoppedAtBreak, WorkerError };

/**
 * What ended an abnormal run (RunOutcome::fault). Sandbox: the controller made a system call the
 * simulator does not allow (opened a file, a socket, started a process, signalled another
 * process, ...; docs/sandbox.md); MemoryLimit: it crashed after using up RunSpec::memoryLimit_MiB.
 */
enum class FaultKind { None, Signal, Exit, Watchdog, WallTimeout, LoopFault, Sandbox, MemoryLimit };

/** One line the controller printed, with the simulated time it appeared. */
struct ConsoleLine {
    double t_s = 0.0;
    std::string text;
};

/** What the caller asks the worker to simulate. */
struct RunSpec {
    std::string worldPath;           ///< world JSON file (the worker loads it)
    SimConfig config;
    double duration_s = 60.0;        ///< simulated; interactive runs: 0 = until stopped
    double watchdog_s = 0.010;       ///< CPU time allowed per controller call
    int maxConsoleLinesPerSecond = 50;  ///< per simulated second; the rest are counted as dropped
    double wallTimeout_s = 0.0;      ///< batch: wall-clock guard, 0 = 5 s + 5 % of duration
    /**
     * Controller variables reported with every row (RunOutcome::variables,
     * InteractiveRun::variableNames): true = the statics listed in `variables`, or when that is
     * empty every scalar static/global the source declares (int, enum, bool, float, double; the
     * state variable is not repeated: it is TraceRow::state). At most kMaxRowVariables.
     */
    bool reportVariables = true;
    std::vector<std::string> variables;   ///< names to report; empty = all scalar statics found
    /**
     * Interactive runs: prepare the worker for a source-level debugger (GdbSession::attach): the
     * worker allows ptrace from any process of this user, and neither the CPU watchdog nor the
     * wall-clock guard ends a worker (it may sit at a breakpoint for minutes).
     */
    bool debuggable = false;
    /**
     * Memory the controller may allocate, MiB (the worker's address space beyond what the
     * simulator itself mapped; 0 = unlimited). Past it malloc returns NULL; a crash that follows
     * ends as FaultKind::MemoryLimit ("memory limit of 1024 MiB exceeded").
     */
    int memoryLimit_MiB = 1024;
    /**
     * Replay instead of simulation (a robot log, kobuki-studio replay, the IDE's log view): when
     * set and non-empty, tick k calls the controller with row k's sensors, netDistance, netAngle
     * and accel exactly as recorded (same output validation as the robot); worldPath is ignored,
     * setButton does nothing (the buttons are in the packets), the rows have no pose. The run
     * ends after the last row (duration_s is capped there). Still in the isolated worker.
     */
    std::shared_ptr<const std::vector<TraceRow>> inputRows;
    int16_t inputMaxWheelSpeed = 200;    ///< maxWheelSpeed passed in a replay (the log's header)
    bool inputIsSimulator = false;       ///< isSimulator passed in a replay (false: it was the robot)
};

/** Most sensor injections per run (SimConfig::injections). */
constexpr size_t kMaxInjections = 256;

/** Most controller variables reported per row. */
constexpr size_t kMaxRowVariables = 32;

/** Values of the reported controller variables after one tick (index j = variableNames()[j]). */
using RowVariables = std::vector<double>;

struct RunOutcome {
    RunEnd end = RunEnd::Completed;
    FaultKind fault = FaultKind::None;
    std::vector<TraceRow> rows;      ///< every completed tick, in order
    std::vector<ConsoleLine> console;
    uint64_t droppedConsoleLines = 0;
    /**
     * "abnormal termination at t = 12.34 s (SIGSEGV: segmentation fault)"; sandbox and memory
     * faults: "abnormal termination at t = 1.04 s: the controller tried to open /etc/passwd (not
     * allowed in the simulator)", "... s: memory limit of 1024 MiB exceeded (...)".
     */
    std::string message;
    int signal = 0;                  ///< terminating signal, 0 if none
    int exitCode = 0;                ///< when the controller called exit()
    uint32_t loopFaults = 0;         ///< KS_FAULT_* bits when fault == LoopFault
    double endTime_s = 0.0;          ///< simulated time when the run ended
    double wall_s = 0.0;             ///< wall time of the run (worker start to end)
    /** The inputs of the controller call that failed (sensors, net values, accel; outputs 0). */
    std::optional<TraceRow> faultRow;
    /** Names of the controller variables reported with each row (RunSpec::reportVariables). */
    std::vector<std::string> variableNames;
    /** Batch runs: one entry per row of `rows`, in variableNames order (empty if not reported). */
    std::vector<RowVariables> variables;
};

/** What InteractiveRun::swapController did. */
struct SwapResult {
    bool ok = false;
    uint32_t atTick = 0;                  ///< the first tick the new controller runs
    std::vector<std::string> carried;     ///< statics copied from the old module (same name and size)
    std::vector<std::string> notCarried;  ///< "name: why" (new variable, size changed, gone)
    double latency_s = 0.0;               ///< wall time from the call until the worker swapped
    std::string message;                  ///< error, when !ok
};

/**
 * Runs a built controller in a fresh ks-sim-worker process (the whole simulation runs there;
 * rows stream back through shared memory) and waits for the outcome, at most
 * RunSpec::wallTimeout_s. Never throws and never crashes for student faults: a crash, abort,
 * exit(), endless loop, stack overflow or loop fault ends as RunEnd::AbnormalTermination with
 * the course's message; a missing worker or an unloadable world is RunEnd::WorkerError.
 * Thread-safe: several runs may go at once (each has its own worker and shared memory).
 */
RunOutcome runIsolated(const ControllerBuild &build, const RunSpec &spec);

/**
 * An interactive worker for the GUI: ticks on demand, buttons, stop. Rows arrive in order.
 * Every call returns promptly (no call waits for the worker); poll it from a timer. A dead
 * worker shows as ended() with the outcome's message. Commands are applied in the order given:
 * a setButton() after advance(n) takes effect after those n ticks.
 */
class InteractiveRun {
public:
    InteractiveRun(const ControllerBuild &build, const RunSpec &spec);
    ~InteractiveRun();  ///< stops the worker (kills it after a short grace period)
    InteractiveRun(const InteractiveRun &) = delete;
    InteractiveRun &operator=(const InteractiveRun &) = delete;

    /** Starts the worker; false with error set if it cannot start. */
    bool start(std::string *error);
    /** Asks for n more ticks; returns the rows produced so far (may be fewer than n while running). */
    std::vector<TraceRow> advance(uint32_t ticks);
    /** Rows produced since the last call, without asking for more. */
    std::vector<TraceRow> poll();
    /**
     * advance()/poll() that also return the controller variables after each returned row:
     * `values` gets one RowVariables per row (parallel to the returned rows). Index j always means
     * variableNames()[j]; a row's vector may be shorter than variableNames() (names only grow, e.g.
     * when a swapped-in controller brings a new static) and a variable the current controller
     * lacks reads NaN.
     */
    std::vector<TraceRow> advance(uint32_t ticks, std::vector<RowVariables> *values);
    std::vector<TraceRow> poll(std::vector<RowVariables> *values);
    /**
     * Names of the reported controller variables (RunSpec::reportVariables); complete for every
     * row returned so far (valid from the first rows on; empty before and for controllers whose
     * statics cannot be read, e.g. without ELF symbols).
     */
    std::vector<std::string> variableNames() const;
    /** Ticks asked for since start (advance() totals): the tick a setButton() now applies before. */
    uint64_t ticksRequested() const;
    /**
     * Hot swap ("continue from here after editing the code"): at the next tick boundary (after the
     * ticks already asked for) the worker loads `newBuild`, copies every static of the old
     * controller into the new one's variable of the same name when the sizes match, and calls the
     * new controller from then on (the state probe follows it). Blocks until the worker answers
     * (a few ms plus the pending ticks; at most 10 s). `report` (optional) gets a human-readable
     * summary ("carried: state, angleAtManeuverStart; not carried: turns (new variable)"),
     * `result` (optional) the details. False when the run has ended or the module cannot load
     * (the old controller then keeps running).
     */
    bool swapController(const ControllerBuild &newBuild, std::string *report,
                        SwapResult *result = nullptr);
    /** Process id of the worker (for GdbSession::attach), -1 before start() or after the end. */
    int workerPid() const;
    /** Presses (down) or releases a button (0 = B0 Play). */
    void setButton(int button, bool down);
    /** Ticks asked for and not yet produced (a GUI asks for more when this runs low). */
    uint64_t pendingTicks() const;
    /** Ends the run now (outcome: Completed at the current time). */
    void stop();
    bool ended() const;
    /** How the run ended, valid once ended(); its rows stay empty (rows come from advance()/poll()). */
    const RunOutcome &outcome() const;
    std::vector<ConsoleLine> takeConsole();

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

} // namespace ks::sim
