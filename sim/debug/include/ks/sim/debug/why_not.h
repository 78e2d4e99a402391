// ks/sim/debug/why_not.h - "why didn't this transition fire?": every outgoing guard evaluated now.
#pragma once

#include <string>
#include <vector>

#include "ks/sim/debug/expr.h"

namespace ks::sim::debug {

/** One outgoing transition of the active state, as the chart (or the user) describes it. */
struct OutgoingTransition {
    std::string target;      ///< "TURN"
    std::string guard;       ///< C expression; empty = no guard (always true)
    int priority = 1;        ///< 1 = checked first, as in the course's charts
};

/** What a guard did on the current values. */
enum class GuardVerdict {
    Fires,          ///< true and first in priority: this transition fires
    Shadowed,       ///< true, but a transition with a higher priority fires first
    False,
    Fault,          ///< evaluation fault (division by zero, bad shift)
    Invalid,        ///< the guard does not compile
};

/** The verdict on one transition with the values it read. */
struct WhyNotEntry {
    OutgoingTransition transition;
    GuardVerdict verdict = GuardVerdict::False;
    std::vector<ExprBinding> bindings;        ///< each identifier the guard reads, with its value
    std::vector<std::string> falseConjuncts;  ///< for a && chain: the parts that are false
    std::string error;                        ///< for Fault / Invalid
    /** "DRIVE -> TURN [priority 1]: abs(netDistance - distanceAtManeuverStart) >= 250 is false (netDistance = 120, ...)" */
    std::string line;
};

/** The whole report for the active state. */
struct WhyNotReport {
    std::string state;
    std::vector<WhyNotEntry> entries;         ///< in priority order
    /** One line per transition; "no outgoing transitions" when there are none. */
    std::string text() const;
};

/**
 * Evaluates each transition's guard on `env` (sorted by priority, ties in the given order) and
 * explains the outcome. `options` gives state names and variables, as for breakpoints.
 */
WhyNotReport whyNot(const std::string &activeState, std::vector<OutgoingTransition> transitions,
                    const ExprEnv &env, const ExprOptions &options = {});

} // namespace ks::sim::debug
