// ks/sim/debug/recording.h - a run as snapshot + input log; deterministic rewind and "continue from here".
//
// design.md lesson 8: with a fixed seed the same world, config and inputs give the same rows bit
// for bit, so rewinding to tick k re-simulates ticks 0..k from the start instead of storing states.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

extern "C" {
#include "ks/loop.h"
}
#include "ks/sim/debug_draw.h"   // simulation.h uses DebugDraw (include kept before it)
#include "ks/sim/simulation.h"
#include "ks/sim/trace.h"
#include "ks/sim/world.h"

namespace ks::sim::debug {

/**
 * A button change applied just before the tick that produces row `tick`. (In Simulation the
 * button is sampled into the 50 Hz packets during that tick, so the controller sees it from the
 * next row on; what matters for replay is that it is applied at the same point every time.)
 */
struct InputEvent {
    uint32_t tick = 0;
    int button = 0;          ///< 0 = B0 (Play), 1 = B1, 2 = B2
    bool down = true;
    bool operator==(const InputEvent &) const = default;
};

/** Everything needed to reproduce a run: the initial snapshot and the inputs, in tick order. */
struct Recording {
    int formatVersion = 1;
    WorldDef world;
    SimConfig config;        ///< profile, seed, physics step, noise, scripted presses
    std::vector<InputEvent> inputs;

    /** Adds a button change at `tick`, keeping inputs sorted (stable for equal ticks). */
    void addInput(uint32_t tick, int button, bool down);
    /** The inputs with tick <= lastTick. */
    std::vector<InputEvent> inputsThrough(uint32_t lastTick) const;
};

/**
 * What a replay steps: a simulator at tick 0 (SimulationSource in-process, or a worker-backed
 * source). Buttons set before tick() apply from that tick's physics on.
 */
class TickSource {
public:
    virtual ~TickSource() = default;
    /** Runs one control tick and returns its row. */
    virtual TraceRow tick() = 0;
    /** Runs `n` ticks and appends their rows (replays use it; a worker source asks for all at once). */
    virtual void tickMany(uint32_t n, std::vector<TraceRow> *rows)
    {
        for (uint32_t k = 0; k < n; ++k)
            rows->push_back(tick());
    }
    /** Presses or releases a button from the next tick on. */
    virtual void setButton(int button, bool down) = 0;
    /** The controller's variables after the last tick (e.g. from a StateProbe); none by default. */
    virtual void readVariables(std::vector<double> *values) { values->clear(); }
};

/**
 * Runs `source` (fresh, at tick 0) with `recording`'s inputs for rows 0..lastTick; returns those
 * rows. `source` is left after row lastTick, ready to continue.
 */
std::vector<TraceRow> replayThrough(const Recording &recording, uint32_t lastTick, TickSource &source);

/** What happens to recorded inputs after the tick a run continues from. */
enum class LaterInputs {
    Keep,   ///< they replay at their ticks: unchanged code reproduces the original run exactly
    Drop,   ///< the future is rewritten: only new inputs apply
};

/** Result of continuing a run from some tick. */
struct ContinueResult {
    Recording recording;                 ///< original inputs through the tick + the new ones
    std::vector<TraceRow> rows;          ///< rows 0..fromTick re-simulated, then the new rows
};

/**
 * "Continue from here": replays rows 0..fromTick on `source` (fresh, at tick 0), calls `atSwitch`
 * (e.g. to swap in the edited controller, see SimulationSource::setController), then runs
 * `extraTicks` more. The recording's inputs after fromTick are kept or dropped (`later`);
 * `newInputs` are added (absolute ticks; those <= fromTick are ignored: the past cannot change).
 */
ContinueResult continueFrom(const Recording &recording, uint32_t fromTick, TickSource &source,
                            const std::function<void()> &atSwitch, uint32_t extraTicks,
                            const std::vector<InputEvent> &newInputs = {},
                            LaterInputs later = LaterInputs::Keep);

/**
 * A Simulation in this process as a TickSource, with a controller that can be swapped between
 * ticks (the course's controller signature has no context pointer, so the source routes calls
 * through a per-thread trampoline set for the duration of each tick).
 */
class SimulationSource final : public TickSource {
public:
    SimulationSource(const Recording &recording, KsControllerFn controller);
    ~SimulationSource() override;
    SimulationSource(const SimulationSource &) = delete;
    SimulationSource &operator=(const SimulationSource &) = delete;

    TraceRow tick() override;
    void setButton(int button, bool down) override;
    /** Calls `controller` from the next tick on. */
    void setController(KsControllerFn controller);
    /** Forwards to Simulation::setStateProbe (e.g. StateProbe::readThunk). */
    void setStateProbe(int32_t (*probe)(void *ctx), void *ctx);
    /** How readVariables() gets the controller's variables (e.g. StateProbe::readVariables). */
    void setVariableReader(std::function<void(std::vector<double> *)> reader) { m_reader = std::move(reader); }
    void readVariables(std::vector<double> *values) override;
    Simulation &simulation();

private:
    std::unique_ptr<Simulation> m_sim;
    KsControllerFn m_controller = nullptr;
    std::function<void(std::vector<double> *)> m_reader;
};

} // namespace ks::sim::debug
