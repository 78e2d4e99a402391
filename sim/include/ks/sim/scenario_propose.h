// ks/sim/scenario_propose.h - scenario skeletons for what the tests never reached: the shortest
// event path (breadth-first over the chart's transitions, as XState's shortest paths) to each
// never-entered state and each never-taken transition, with the inputs read off the guards.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ks/sim/scenario_test.h"

namespace ks::sim {

/** What a guard needs from the inputs, when the scenario language can make it true. */
struct GuardInputs {
    bool known = false;                 ///< every part of the guard was understood
    std::vector<int> press;             ///< buttons that must be down (0 = B0)
    std::vector<int> release;           ///< buttons that must be up
    std::vector<InjectKind> inject;     ///< sensors that must read true (bumps, cliffs, wheel drops)
};

/**
 * Reads a guard (C, as the generated code tests it) over the sensor names a scenario can set:
 * `sensors.buttons.B0` (press), `!sensors.buttons.B0` (release), `sensors.bumps_wheelDrops.bumpLeft`,
 * `.wheeldropLeft`, `sensors.cliffLeft` ... (inject), their `||` (the first alternative understood)
 * and `&&` (all of them), `true`/`1`, and a negated bump/cliff/drop (true when nothing is injected).
 * Anything else (`netAngle > 80`, chart variables, function calls) is not known: `known` false.
 */
GuardInputs inputsForGuard(const std::string &guard);

/** How proposals are made. */
struct ProposeOptions {
    std::vector<std::string> stateNames;   ///< the controller's states by id (Coverage::stateNames)
    int32_t initialState = 0;              ///< where every run starts (initialStateOf)
    std::string world = "empty";
    KsProfile profile = KS_PROFILE_ROBOT;
    double period_s = 0.080;               ///< control period of the profile (timers, windows)
    uint64_t seed = 1;
};

/** One scenario skeleton. */
struct ProposedScenario {
    std::string name;                   ///< file stem and scenario name: "reach-TURN", "take-T5"
    std::string goal;                   ///< "reach TURN", "take T5 (PAUSE_WAIT_BUTTON_RELEASE -> UNPAUSE_WAIT_BUTTON_PRESS)"
    std::vector<std::string> path;      ///< transition ids from the initial state, in order
    int todos = 0;                      ///< expectations whose inputs could not be inferred (marked "todo")
    std::string json;                   ///< the file (kobuki-studio-scenario version 1; parseTestScenario reads it)
};

/** Everything proposed, and what could not be. */
struct ProposeResult {
    std::vector<ProposedScenario> scenarios;
    /** "TURN: no path from INITIAL" (a state or transition the breadth-first search never reaches). */
    std::vector<std::string> unreachable;
};

/**
 * For a chart: one "reach-STATE" skeleton per declared state never entered in `covered` (except
 * the initial state, which every run enters), then one "take-T" skeleton per chart transition never
 * taken and not already on a proposed path. Paths are shortest in transitions; a history target
 * resumes the state the path last left (or the history's default). Each step of a path becomes an
 * input step (after the previous expectation) and an `expect state == TARGET within_ms`; a guard
 * inputsForGuard cannot read gives an expectation with a "todo" saying which condition to make
 * true, with a long window.
 */
ProposeResult proposeScenarios(const ChartModel &chart, const Coverage &covered, const ProposeOptions &options);

/**
 * Hand-written C has no transition list: only its enum's states are known. One "reach-STATE"
 * skeleton per never-entered state, each a single expectation marked "todo" (the inputs that get
 * there must be written by hand).
 */
ProposeResult proposeForStates(const Coverage &covered, const ProposeOptions &options);

} // namespace ks::sim
