// ks/sim/debug/isolated_replay.h - exact replay of a Recording on an isolated worker, and --break on a worker.
//
// The GUI's rewind: start a fresh InteractiveRun with the old build, replay the recorded inputs
// through tick k (rows 0..k equal the original run bit for bit), then optionally swap in the
// edited controller (InteractiveRun::swapController) and go on from tick k+1.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "ks/sim/debug/break_run.h"
#include "ks/sim/debug/expr.h"
#include "ks/sim/debug/recording.h"
#include "ks/sim/isolation/isolated_run.h"

namespace ks::sim::debug {

/**
 * Records a run's inputs the way replayIsolated() replays them: InputEvent::tick is
 * InteractiveRun::ticksRequested() at the moment of the setButton() call.
 */
InputEvent inputAt(const InteractiveRun &run, int button, bool down);

/** A RunSpec for re-simulating `recording` (its world file, config, duration 0 = until stopped). */
RunSpec replaySpec(const Recording &recording, const RunSpec &base = {});

/** Rows (and controller variables) of a replay. */
struct ReplayResult {
    bool ok = false;
    std::string error;                   ///< why not ok (worker failed, ended early, timed out)
    std::vector<TraceRow> rows;          ///< rows 0..lastTick
    std::vector<RowVariables> values;    ///< parallel to rows
};

/**
 * Starts `run` (constructed, not yet started) and replays `recording`'s inputs through tick
 * `lastTick` (each InputEvent applied just before the tick it names); blocks until rows
 * 0..lastTick have arrived (at most timeout_s of wall time). `run` stays alive after row lastTick,
 * ready to swap controllers or advance further.
 */
ReplayResult replayIsolated(InteractiveRun &run, const Recording &recording, uint32_t lastTick,
                            double timeout_s = 30.0);

/** Where an isolated break-run stopped, and how much it simulated. */
struct IsolatedBreak {
    BreakStop stop;                      ///< the hit row, or the last row when never hit
    RunOutcome outcome;                  ///< how the worker ended (Completed when stopped at the hit)
    std::vector<TraceRow> rows;          ///< every row simulated (through the hit)
    uint64_t ticksSimulated = 0;         ///< rows the worker produced (the hit tick + 1 when hit early)
    std::vector<std::string> variableNames;   ///< the controller variables reported (RunSpec::variables)
    RowVariables values;                 ///< their values at stop.row
};

/**
 * `kobuki-studio run --break`: drives an InteractiveRun of `spec` in chunks of `chunkTicks` and
 * stops the worker at the first tick where `condition` holds, so a break at 2 s of a 600 s run
 * simulates only about 2 s. spec.duration_s bounds the run.
 */
IsolatedBreak runIsolatedUntilBreak(const ControllerBuild &build, const RunSpec &spec,
                                    const Expr &condition, uint32_t chunkTicks = 64);

} // namespace ks::sim::debug
