// ks/sim/debug/session.h - one debugging session: run until a breakpoint, step, rewind, continue from here.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "ks/sim/debug/breakpoints.h"
#include "ks/sim/debug/recording.h"

namespace ks::sim::debug {

/**
 * The stop/step/continue/rewind logic the GUI's debugger drives (Qt-free). Owns the timeline
 * (every row so far), the recording (snapshot + inputs) and the breakpoints; a factory makes a
 * fresh TickSource at tick 0 whenever the session rewinds. The source owns whatever must start
 * afresh with it: the controller's statics (a new ControllerModule) and its StateProbe.
 */
class DebugSession {
public:
    /** Makes a source at tick 0 for the session's recording (e.g. a SimulationSource with a fresh controller). */
    using SourceFactory = std::function<std::unique_ptr<TickSource>(const Recording &)>;

    DebugSession(Recording recording, SourceFactory factory, ExprOptions options = {});

    BreakpointSet &breakpoints() { return m_breakpoints; }
    const Recording &recording() const { return m_recording; }
    /** The timeline: rows 0..nextTick()-1. */
    const std::vector<TraceRow> &rows() const { return m_rows; }
    /** Variable values after the last tick (TickSource::readVariables, ExprOptions::variables order). */
    const std::vector<double> &variables() const { return m_values; }
    /** The tick the next step will simulate. */
    uint32_t nextTick() const { return static_cast<uint32_t>(m_rows.size()); }

    /** Presses or releases a button from the next tick on; it becomes part of the recording. */
    void setButton(int button, bool down);

    /** Runs until a breakpoint hits or `maxTicks` ticks have run; returns the hits of the stopping tick. */
    std::vector<BreakHit> run(uint32_t maxTicks);
    /** Runs exactly one tick; returns its hits (the session stops after it in any case). */
    std::vector<BreakHit> step();

    /**
     * Rewinds to just after row `tick` (the timeline keeps rows 0..tick): re-simulates them from a
     * fresh source, then calls `atSwitch` on that source (e.g. to swap in edited code). Recorded
     * inputs after `tick` replay when the session runs on (Keep), or are dropped (Drop).
     * Returns false if tick >= nextTick().
     */
    bool rewindTo(uint32_t tick, const std::function<void(TickSource &)> &atSwitch = {},
                  LaterInputs later = LaterInputs::Keep);

    /** Uses `factory` for later rewinds (e.g. once the edited code is the new baseline). */
    void setSourceFactory(SourceFactory factory) { m_factory = std::move(factory); }

private:
    std::vector<BreakHit> tickOnce();

    Recording m_recording;
    SourceFactory m_factory;
    BreakpointSet m_breakpoints;
    std::unique_ptr<TickSource> m_source;
    std::vector<TraceRow> m_rows;
    std::vector<double> m_values, m_previousValues;
};

} // namespace ks::sim::debug
