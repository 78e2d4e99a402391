// ks/sim/debug/breakpoints.h - breakpoints on states, transitions, conditions and monitors, checked per tick.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ks/sim/debug/expr.h"
#include "ks/sim/trace.h"

namespace ks::sim::debug {

/** What a breakpoint watches. */
enum class BreakKind {
    EnterState,   ///< the row's state becomes `state` (it was different, or unknown, on the previous row)
    Transition,   ///< the state changes from `fromState` to `toState` (-1 = any), or chart transition `transitionId` fires
    Condition,    ///< an expression becomes true (or holds, see ConditionTrigger)
    Monitor,      ///< a requirement monitor reports a failure on this tick
};

/** When a condition breakpoint hits. */
enum class ConditionTrigger {
    BecomesTrue,  ///< false (or no previous row) on the previous tick, true now: stops once per occurrence
    WhileTrue,    ///< on every tick where it holds
};

/**
 * A requirement monitor as breakpoints see it (the grading monitors adapt to this). Called once per
 * tick in order; returns a failure message ("crossed the cliff edge") on the tick it fails, else nullopt.
 */
using MonitorCheck = std::function<std::optional<std::string>(const TraceRow &row)>;

/** One breakpoint. Create with the BreakpointSet::add* functions. */
struct Breakpoint {
    int id = 0;                   ///< unique within its set, > 0
    BreakKind kind = BreakKind::Condition;
    bool enabled = true;
    uint32_t hitCount = 0;        ///< hits since added (or resetHitCounts)
    int32_t state = -1;           ///< EnterState
    int32_t fromState = -1;       ///< Transition, -1 = any
    int32_t toState = -1;         ///< Transition, -1 = any
    int32_t transitionId = -1;    ///< Transition by chart id (when >= 0, the states are not used)
    std::string label;            ///< how messages name a chart transition ("DRIVE -> TURN")
    std::optional<Expr> condition;   ///< Condition
    ConditionTrigger trigger = ConditionTrigger::BecomesTrue;
    std::string monitorName;      ///< Monitor
    MonitorCheck monitor;
};

/** One breakpoint hit on one tick. */
struct BreakHit {
    int breakpointId = 0;
    BreakKind kind = BreakKind::Condition;
    uint32_t tick = 0;
    double t_s = 0.0;
    /** "condition sensors.bumps_wheelDrops.bumpLeft && netAngle < -45 held at t = 12.40 s (tick 155)" */
    std::string reason;
};

/** Extra facts about a tick that are not in the row. */
struct TickContext {
    std::span<const double> variables;      ///< chart variable values (ExprOptions::variables order)
    std::span<const double> previousVariables;  ///< their values on the previous tick (empty = same)
    std::span<const int32_t> firedTransitions;  ///< chart transition ids that fired this tick, if known
    bool isSimulator = true;
};

/**
 * The breakpoints of one debugging session. check() is pure over its inputs apart from hit counts
 * and monitor calls, so it works the same live and while scrubbing a recording.
 */
class BreakpointSet {
public:
    /** `options` gives state names (for messages and conditions) and chart variables. */
    explicit BreakpointSet(ExprOptions options = {});

    /** Breaks when `state` is entered. Returns the new id. */
    int addEnterState(int32_t state);
    /** Breaks when the state changes from `from` to `to` (-1 = any). */
    int addTransition(int32_t from, int32_t to);
    /** Breaks when chart transition `transitionId` fires (TickContext::firedTransitions). */
    int addTransitionId(int32_t transitionId, std::string label);
    /** Compiles `text`; returns the id, or 0 with *error filled (column, message) when it does not compile. */
    int addCondition(const std::string &text, ExprError *error,
                     ConditionTrigger trigger = ConditionTrigger::BecomesTrue);
    /** Breaks when `check` reports a failure. */
    int addMonitor(std::string name, MonitorCheck check);

    /** Removes a breakpoint; false when the id is unknown. */
    bool remove(int id);
    /** Enables or disables; false when the id is unknown. */
    bool setEnabled(int id, bool enabled);
    void resetHitCounts();

    const std::vector<Breakpoint> &breakpoints() const { return m_breakpoints; }
    const Breakpoint *find(int id) const;
    const ExprOptions &options() const { return m_options; }

    /**
     * Checks every enabled breakpoint on `row`, whose predecessor is `prev` (nullptr on the first
     * tick). Increments hit counts. Monitors are called for every row, enabled or not, so their
     * internal state stays in step.
     */
    std::vector<BreakHit> check(const TraceRow *prev, const TraceRow &row, const TickContext &context = {});

    /** Human name of a state for messages: names[id], or the number. */
    std::string stateLabel(int32_t id) const;

    /** One-line description, e.g. "break when entering DRIVE", "break when netAngle < -45 becomes true". */
    std::string describe(const Breakpoint &bp) const;

private:
    int add(Breakpoint bp);

    ExprOptions m_options;
    std::vector<Breakpoint> m_breakpoints;
    int m_nextId = 1;
};

/** "t = 12.40 s (tick 155)" */
std::string formatTickTime(const TraceRow &row);

} // namespace ks::sim::debug
