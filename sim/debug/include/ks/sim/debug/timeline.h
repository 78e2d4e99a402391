// ks/sim/debug/timeline.h - what the timeline shows: the active-state band and event marks over ticks.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "ks/sim/trace.h"

namespace ks::sim::debug {

/** A run of consecutive ticks in one state (one segment of the active-state band). */
struct StateSpan {
    int32_t state = -1;          ///< -1 = unknown
    uint32_t firstTick = 0;
    uint32_t lastTick = 0;       ///< inclusive
    double start_s = 0.0;
    double end_s = 0.0;          ///< time of lastTick
};

/** Kinds of marks on the event lane. */
enum class MarkKind { Bump, Cliff, WheelDrop, PressB0, ReleaseB0, Fell, Fault, StateChange };

/** One event mark: where an event starts (a bump that lasts 5 ticks is one mark). */
struct TimelineMark {
    MarkKind kind = MarkKind::Bump;
    uint32_t tick = 0;
    double t_s = 0.0;
    std::string label;           ///< "bump left", "cliff centre", "B0 pressed", "DRIVE -> TURN"
};

/** The active-state band: consecutive rows with the same state merged. */
std::vector<StateSpan> stateSpans(std::span<const TraceRow> rows);

/** Event marks at rising edges (bumper sectors, cliffs and wheel drops named), presses, falls, faults, state changes. */
std::vector<TimelineMark> timelineMarks(std::span<const TraceRow> rows,
                                        const std::vector<std::string> &stateNames = {});

/** Index of the last row at or before `t_s` (0 if t_s precedes the first row), for scrubbing. */
size_t rowAtTime(std::span<const TraceRow> rows, double t_s);

} // namespace ks::sim::debug
