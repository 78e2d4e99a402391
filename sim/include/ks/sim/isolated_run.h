// ks/sim/isolated_run.h - compile student C and simulate it in a worker process (crash-proof for the caller).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ks/sim/diagnostic.h"
#include "ks/sim/simulation.h"
#include "ks/sim/trace.h"

namespace ks::sim {

/** Result of compiling a controller into a loadable module. */
struct ControllerBuild {
    bool ok = false;
    std::string sourcePath;          ///< the student's .c (diagnostics point here, never at copies)
    std::string modulePath;          ///< built shared object, owned by the build dir
    std::string buildDir;
    Diagnostics diagnostics;         ///< file:line:column errors and warnings from the compiler
    std::string compilerOutput;      ///< raw, for the console
    double compileTime_s = 0.0;
};

struct BuildOptions {
    std::string compiler = "cc";     ///< system C compiler (env KS_CC overrides)
    std::vector<std::string> extraFlags;
    std::string buildDir;            ///< empty = a fresh temp dir
};

/**
 * Compiles `source` (+ any other .c beside it) against the course headers, looked up
 * case-insensitively, with the robustness rules of course-interface.md.
 */
ControllerBuild buildController(const std::string &source, const BuildOptions &options = {});

/** How a run ended. */
enum class RunEnd { Completed, AbnormalTermination, StoppedAtBreak, WorkerError };

/** One line the controller printed, with the simulated time it appeared. */
struct ConsoleLine {
    double t_s = 0.0;
    std::string text;
};

/** What the caller asks the worker to simulate. */
struct RunSpec {
    std::string worldPath;           ///< world JSON file (the worker loads it)
    SimConfig config;
    double duration_s = 60.0;
    double watchdog_s = 0.010;       ///< CPU time allowed per controller call
    int maxConsoleLinesPerSecond = 50;  ///< per simulated second; the rest are counted as dropped
};

struct RunOutcome {
    RunEnd end = RunEnd::Completed;
    std::vector<TraceRow> rows;
    std::vector<ConsoleLine> console;
    uint64_t droppedConsoleLines = 0;
    std::string message;             ///< "abnormal termination at t = 12.34 s (SIGSEGV: segmentation fault)"
    int signal = 0;                  ///< terminating signal, 0 if none
    int exitCode = 0;                ///< when the controller called exit()
    double endTime_s = 0.0;          ///< simulated time when the run ended
    double wall_s = 0.0;             ///< wall time of the run (worker start to end)
};

/** Runs a built controller in a fresh worker process and waits for the outcome. Never throws for student faults. */
RunOutcome runIsolated(const ControllerBuild &build, const RunSpec &spec);

/**
 * An interactive worker for the GUI: ticks on demand, buttons, restarts. Rows arrive in order.
 * Every call returns promptly; a dead worker shows as ended() with the outcome's message.
 */
class InteractiveRun {
public:
    InteractiveRun(const ControllerBuild &build, const RunSpec &spec);
    ~InteractiveRun();
    InteractiveRun(const InteractiveRun &) = delete;
    InteractiveRun &operator=(const InteractiveRun &) = delete;

    bool start(std::string *error);
    /** Asks for n more ticks; returns the rows produced so far (may be fewer than n while running). */
    std::vector<TraceRow> advance(uint32_t ticks);
    void setButton(int button, bool down);
    bool ended() const;
    const RunOutcome &outcome() const;     ///< valid once ended()
    std::vector<ConsoleLine> takeConsole();

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

} // namespace ks::sim
