// ks/sim/debug/worker_source.h - a DebugSession TickSource backed by an isolated worker (no student code in the caller).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ks/sim/debug/recording.h"
#include "ks/sim/isolation/isolated_run.h"

namespace ks::sim::debug {

/**
 * One InteractiveRun as a TickSource, so DebugSession (breakpoints, step, rewind, "continue
 * from here") drives the controller in a worker process. tick() asks for one tick and waits for
 * its row (one round trip: 30-100 µs on an idle machine, up to ~1 ms under heavy load); a
 * rewind's replay asks for all ticks between two inputs at once.
 * readVariables() gives the worker's values in RunSpec::variables order: set that list to
 * ExprOptions::variables' names so conditions and "why not" index them correctly.
 * Not for runs under gdb: tick() would wait while the worker sits at a breakpoint.
 */
class WorkerSource final : public TickSource {
public:
    /** Starts a worker for `build` (e.g. with replaySpec(recording, base)); see ok(). */
    WorkerSource(const ControllerBuild &build, const RunSpec &spec);
    ~WorkerSource() override;
    WorkerSource(const WorkerSource &) = delete;
    WorkerSource &operator=(const WorkerSource &) = delete;

    /** False when the worker did not start or has ended (error() says why). */
    bool ok() const;
    /** Why !ok(): the start error, or how the run ended ("abnormal termination at t = ..."). */
    std::string error() const;

    /**
     * Runs one tick and returns its row. When the worker has ended (a crash in the controller,
     * the duration reached) it returns the last row again with kEventFault set in `events`;
     * ok() is then false.
     */
    TraceRow tick() override;
    /** n ticks in one request (a rewind's replay: ~the worker's own speed, not n round trips). */
    void tickMany(uint32_t n, std::vector<TraceRow> *rows) override;
    void setButton(int button, bool down) override;
    void readVariables(std::vector<double> *values) override;

    /** Hot swap from the next tick on (see InteractiveRun::swapController), e.g. in rewindTo's atSwitch. */
    bool swapController(const ControllerBuild &newBuild, std::string *report);
    /** The worker, e.g. for variableNames() or takeConsole(). */
    InteractiveRun &run() { return *m_run; }

private:
    std::unique_ptr<InteractiveRun> m_run;
    std::string m_error;
    TraceRow m_last;
    RowVariables m_values;
    double m_tickTimeout_s = 10.0;
};

} // namespace ks::sim::debug
