// Breakpoint set: per-tick checks of state entries, transitions, conditions and monitor failures.
#include "ks/sim/debug/breakpoints.h"

#include <algorithm>
#include <cstdio>

namespace ks::sim::debug {

std::string formatTickTime(const TraceRow &row)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, "t = %.2f s (tick %u)", row.t_s, row.tick);
    return buf;
}

BreakpointSet::BreakpointSet(ExprOptions options) : m_options(std::move(options)) {}

int BreakpointSet::add(Breakpoint bp)
{
    bp.id = m_nextId++;
    m_breakpoints.push_back(std::move(bp));
    return m_breakpoints.back().id;
}

int BreakpointSet::addEnterState(int32_t state)
{
    Breakpoint bp;
    bp.kind = BreakKind::EnterState;
    bp.state = state;
    return add(std::move(bp));
}

int BreakpointSet::addTransition(int32_t from, int32_t to)
{
    Breakpoint bp;
    bp.kind = BreakKind::Transition;
    bp.fromState = from;
    bp.toState = to;
    return add(std::move(bp));
}

int BreakpointSet::addTransitionId(int32_t transitionId, std::string label)
{
    Breakpoint bp;
    bp.kind = BreakKind::Transition;
    bp.transitionId = transitionId;
    bp.label = std::move(label);
    return add(std::move(bp));
}

int BreakpointSet::addCondition(const std::string &text, ExprError *error, ConditionTrigger trigger)
{
    auto expr = Expr::compile(text, m_options, error);
    if (!expr)
        return 0;
    Breakpoint bp;
    bp.kind = BreakKind::Condition;
    bp.condition = std::move(expr);
    bp.trigger = trigger;
    return add(std::move(bp));
}

int BreakpointSet::addMonitor(std::string name, MonitorCheck check)
{
    Breakpoint bp;
    bp.kind = BreakKind::Monitor;
    bp.monitorName = std::move(name);
    bp.monitor = std::move(check);
    return add(std::move(bp));
}

bool BreakpointSet::remove(int id)
{
    const auto it = std::find_if(m_breakpoints.begin(), m_breakpoints.end(),
                                 [id](const Breakpoint &bp) { return bp.id == id; });
    if (it == m_breakpoints.end())
        return false;
    m_breakpoints.erase(it);
    return true;
}

bool BreakpointSet::setEnabled(int id, bool enabled)
{
    for (Breakpoint &bp : m_breakpoints) {
        if (bp.id == id) {
            bp.enabled = enabled;
            return true;
        }
    }
    return false;
}

void BreakpointSet::resetHitCounts()
{
    for (Breakpoint &bp : m_breakpoints)
        bp.hitCount = 0;
}

const Breakpoint *BreakpointSet::find(int id) const
{
    for (const Breakpoint &bp : m_breakpoints)
        if (bp.id == id)
            return &bp;
    return nullptr;
}

std::string BreakpointSet::stateLabel(int32_t id) const { return stateName(id, m_options.stateNames); }

std::string BreakpointSet::describe(const Breakpoint &bp) const
{
    switch (bp.kind) {
    case BreakKind::EnterState:
        return "break when entering " + stateLabel(bp.state);
    case BreakKind::Transition:
        if (bp.transitionId >= 0)
            return "break when transition " + (bp.label.empty() ? "#" + std::to_string(bp.transitionId)
                                                                 : bp.label) + " fires";
        return "break on transition " + (bp.fromState < 0 ? std::string("any state") : stateLabel(bp.fromState)) +
               " -> " + (bp.toState < 0 ? std::string("any state") : stateLabel(bp.toState));
    case BreakKind::Condition:
        return "break when " + bp.condition->text() +
               (bp.trigger == ConditionTrigger::BecomesTrue ? " becomes true" : " holds");
    case BreakKind::Monitor:
        return "break when monitor '" + bp.monitorName + "' fails";
    }
    return {};
}

std::vector<BreakHit> BreakpointSet::check(const TraceRow *prev, const TraceRow &row,
                                           const TickContext &context)
{
    std::vector<BreakHit> hits;
    const std::string when = formatTickTime(row);
    const bool stateChanged = prev != nullptr ? prev->state != row.state : row.state >= 0;
    const ExprEnv env(&row, context.isSimulator, context.variables);
    for (Breakpoint &bp : m_breakpoints) {
        std::string reason;
        switch (bp.kind) {
        case BreakKind::EnterState:
            if (stateChanged && row.state == bp.state)
                reason = "entered state " + stateLabel(row.state) + " at " + when;
            break;
        case BreakKind::Transition:
            if (bp.transitionId >= 0) {
                const auto &fired = context.firedTransitions;
                if (std::find(fired.begin(), fired.end(), bp.transitionId) != fired.end())
                    reason = "transition " + (bp.label.empty() ? "#" + std::to_string(bp.transitionId)
                                                               : bp.label) + " fired at " + when;
            } else if (prev != nullptr && stateChanged && (bp.fromState < 0 || prev->state == bp.fromState) &&
                       (bp.toState < 0 || row.state == bp.toState)) {
                reason = "transition " + stateLabel(prev->state) + " -> " + stateLabel(row.state) +
                         " fired at " + when;
            }
            break;
        case BreakKind::Condition: {
            if (!bp.enabled)
                break;   // conditions cost an evaluation: skip disabled ones early
            if (!bp.condition->holds(env))
                break;
            if (bp.trigger == ConditionTrigger::BecomesTrue && prev != nullptr &&
                bp.condition->holds(ExprEnv(prev, context.isSimulator,
                                            context.previousVariables.empty() ? context.variables
                                                                              : context.previousVariables)))
                break;
            reason = "condition " + bp.condition->text() + " held at " + when;
            break;
        }
        case BreakKind::Monitor:
            if (bp.monitor) {
                if (auto failure = bp.monitor(row))
                    reason = "monitor '" + bp.monitorName + "' failed at " + when + ": " + *failure;
            }
            break;
        }
        if (reason.empty() || !bp.enabled)
            continue;
        ++bp.hitCount;
        hits.push_back({bp.id, bp.kind, row.tick, row.t_s, std::move(reason)});
    }
    return hits;
}

} // namespace ks::sim::debug
