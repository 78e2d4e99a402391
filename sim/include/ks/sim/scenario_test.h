// ks/sim/scenario_test.h - scenario tests students write: scripted presses and sensor injections,
// expectations over the `--break` expression language, run in the isolated worker, with coverage.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "ks/sim/debug/expr.h"
#include "ks/sim/diagnostic.h"
#include "ks/sim/isolation/isolated_run.h"
#include "ks/sim/simulation.h"
#include "ks/sim/world.h"

namespace ks::sim {

/** What one step of a scenario does (docs/scenarios.md). */
enum class StepKind { Press, Release, Inject, Expect };

/** How an `expect` step judges its condition over its window. */
enum class ExpectMode {
    Within,   ///< becomes true at some tick of the window (then the step passes at that tick)
    Always,   ///< holds on every tick of the window
    Never,    ///< holds on no tick of the window
};

/** One step of a scenario file. */
struct TestStep {
    std::string id;          ///< the file's "id", or "step N" (1-based) when it has none
    bool namedInFile = false;
    int line = 0;            ///< where the step's object starts
    StepKind kind = StepKind::Expect;
    int afterIndex = -1;     ///< index of the anchor step; -1 = the start of the run
    double at_s = 0.0;       ///< offset from the anchor's moment (>= 0)
    // press / release
    int button = 0;          ///< 0 = B0 (Play), 1 = B1, 2 = B2
    double hold_s = -1.0;    ///< press: how long it stays down; < 0 = until a later release step (or the end)
    // inject
    InjectKind inject = InjectKind::BumpCenter;
    double for_s = 0.1;      ///< inject: how long the sensor reads it (>= one control period in effect)
    accelerometer_t accel{0.0, 0.0, 1.0};
    // expect
    std::string condition;   ///< C expression, the names of `run --break`
    int conditionLine = 0, conditionColumn = 0;
    ExpectMode mode = ExpectMode::Within;
    double window_s = -1.0;  ///< within: the time allowed; always/never: the window; < 0 = until the end
    /**
     * Any step: what is left for the student to write ("todo" in the file; `test --propose` marks
     * the expectations whose inputs it could not infer). Printed with the step's result.
     */
    std::string todo;
};

/** A scenario file (*.scenario.json), format version 1. */
struct TestScenario {
    int formatVersion = 1;
    std::string name;
    std::string title;
    std::string sourcePath;
    std::string world = "empty";       ///< bundled world name or a path (relative to the file)
    KsProfile profile = KS_PROFILE_ROBOT;
    double duration_s = 10.0;
    uint64_t seed = 1;
    bool noise = true;
    std::vector<TestStep> steps;

    /** Number of `expect` steps. */
    int expectations() const;
};

/**
 * Parses a scenario; on error returns nullopt and appends diagnostics naming file, line and
 * field (unknown keys, step kinds, injections and `after` ids get a "did you mean" hint).
 * `checkWorld` also resolves the world. Conditions are checked by checkConditions (their names
 * depend on the controller).
 */
std::optional<TestScenario> parseTestScenario(const std::string &jsonText, const std::string &fileName,
                                              Diagnostics &diagnostics, bool checkWorld = true);
/** Loads a scenario file. */
std::optional<TestScenario> loadTestScenario(const std::string &path, Diagnostics &diagnostics,
                                             bool checkWorld = true);
/** The scenario's world (a bundled name, or a path relative to the scenario file). */
std::optional<WorldDef> testScenarioWorld(const TestScenario &scenario, Diagnostics &diagnostics);

/**
 * Compiles every `expect` condition with the controller's names (state names, variables); each
 * error is a diagnostic at the condition's line and column, field steps[i].expect, with the
 * expression language's "did you mean". Returns the compiled conditions (index = step index,
 * nullopt for other steps) or nullopt when one does not compile.
 */
std::optional<std::vector<std::optional<debug::Expr>>> checkConditions(const TestScenario &scenario,
                                                                      const debug::ExprOptions &options,
                                                                      Diagnostics &diagnostics);

/** How a step ended. */
enum class StepStatus {
    Passed,    ///< expect: held as asked
    Failed,    ///< expect: did not (or the run ended first)
    Skipped,   ///< its anchor never happened (a failed or never-true expectation, or after the run)
    Applied,   ///< press / release / inject: took place at start_s
};

/** What one step did in one run. */
struct StepOutcome {
    StepStatus status = StepStatus::Skipped;
    double start_s = -1.0;    ///< start of its window (inputs: when it took place); < 0 unknown
    double moment_s = -1.0;   ///< the moment `after` steps count from; < 0 never
    double failTime_s = -1.0; ///< failed: the tick that decided it
    uint32_t failTick = 0;
    std::string state;        ///< failed: the controller's state at that tick (name)
    std::vector<debug::ExprBinding> values;   ///< failed: the condition's names and their values there
    std::string message;      ///< one sentence: what happened (passed or failed)
};

/** States entered and state changes taken, by the controller's state ids. */
struct Coverage {
    std::vector<std::string> stateNames;                 ///< every state the controller declares
    /**
     * The state before the first controller call (the state variable's initializer, see
     * initialStateOf), -1 unknown: each run enters it first, and leaves it on the first row's
     * state (rows record the state after each call, so a state left on the first call, like the
     * template's INITIAL, shows in no row).
     */
    int32_t initialState = -1;
    std::map<int32_t, uint64_t> entered;                 ///< state id -> times entered (the first row counts)
    std::map<std::pair<int32_t, int32_t>, uint64_t> changes;   ///< (from, to) -> times taken
    /**
     * Chart runs with the condition probe (instrumentConditions), per ChartModel::transitions
     * index; empty without a probe. A condition is the transition's guard and/or timer as the
     * generated C tests it, after the state test; it is evaluated only while its source state is
     * active and no transition before it in the if/else chain fired, and when it holds the
     * transition fires (so `conditionHeld` counts firings exactly, self-transitions included).
     */
    std::vector<uint64_t> conditionEvaluated;   ///< calls that evaluated it; probed transitions only
    std::vector<uint64_t> conditionHeld;        ///< calls where it held
    std::vector<bool> conditionProbed;          ///< the transition has a probed condition
    std::map<std::pair<int32_t, int32_t>, uint64_t> changesByProbe;   ///< state changes a held condition explains
    /** Adds a run's rows (state changes between consecutive rows; -1 rows are ignored). */
    void add(std::span<const TraceRow> rows);
    void merge(const Coverage &other);
    /** Declared states (non-empty names) entered at least once. */
    size_t statesEntered() const;
    size_t statesDeclared() const;
    /** Names of the declared states never entered, in enum order. */
    std::vector<std::string> neverEntered() const;
};

/**
 * The value the controller's `state` variable starts with (`static robotState_t state = INITIAL;`)
 * as an index into stateNames, -1 when the source does not say (or cannot be read).
 */
int32_t initialStateOf(const std::string &sourcePath, const std::vector<std::string> &stateNames);

/** A superstate of a generated chart: its name and the leaf states (state ids) inside it. */
struct ChartSuperstate {
    std::string name;
    std::vector<int32_t> leaves;
    std::string historyVariable;     ///< its history's C variable ("unpausedState"), "" = none
    int32_t historyDefault = -1;     ///< the leaf the history holds before the superstate was left
};

/** One transition of a generated chart, from its `@ks:transition` anchor. */
struct ChartTransition {
    std::string id;                 ///< the chart's id, "T9"
    std::string label;              ///< "DRIVE -> TURN", "UNPAUSE_WAIT_BUTTON_RELEASE -> history of RUNNING"
    std::vector<int32_t> from;      ///< leaf state ids it leaves (a superstate: every leaf inside)
    std::vector<int32_t> to;        ///< leaf state ids it may enter (history or superstate: every leaf inside)
    std::string source, target;     ///< as the anchor names them ("RUNNING", "history of RUNNING")
    int priority = 1;
    double after_s = -1.0;          ///< its after(N ms) timer, s; < 0 none
    /**
     * The guard as the generated C tests it (the chart's guard, without the state test and the
     * timer); "" when the transition has none.
     */
    std::string guard;
    /** The whole condition of its `if` (state test, timer and guard); "" = none (an else or the only way out). */
    std::string condition;
    int conditionLine = 0;          ///< 1-based line of that `if` in the generated C; 0 none
    bool neverFires = false;        ///< an earlier transition of the state has no guard
    int32_t targetLeaf = -1;        ///< the leaf its body sets (`state = DRIVE;`), -1 = a history (targetHistory)
    std::string targetHistory;      ///< the history variable its body sets the state from, "" none
    std::vector<std::string> savesHistory;   ///< history variables its body saves (`unpausedState = state;`)
};

/** The states and transitions of a chart as its generated C names them (docs/statecharts.md anchors). */
struct ChartModel {
    std::vector<ChartSuperstate> superstates;
    std::vector<ChartTransition> transitions;
};

/**
 * Reads the chart's model from generated C (`@ks:state`, `KS_IN_X` superstates, `@ks:transition`
 * anchors); nullopt when the file has no transition anchors (hand-written C).
 */
std::optional<ChartModel> chartModelOfGeneratedC(const std::string &cPath, const std::vector<std::string> &stateNames);

/**
 * The condition probe of a generated chart: each transition's condition (the part after the
 * state test) wrapped as `ks_probe(k, (COND) ? 1 : 0)`, which sets bit k of two globals,
 * `ks_probeEvaluated0` and `ks_probeHeld0` (`...1` for k >= 32, ...), cleared at the start of each
 * call and reported with each row like any controller variable. Behaviour is unchanged: each
 * condition is evaluated exactly when, and as often as, the generated C evaluates it.
 */
struct ConditionProbe {
    std::string source;                    ///< the instrumented C (compile this instead)
    std::vector<int> transitionOfBit;      ///< probe k -> ChartModel::transitions index
    std::vector<std::string> variables;    ///< ks_probeEvaluated0, ks_probeHeld0, ... (report these first)
    size_t transitions = 0;                ///< ChartModel::transitions.size()
};

/**
 * Instruments `generatedC` (the text chartModelOfGeneratedC read `model` from). Transitions with
 * no condition (the only way out of a state, `else`) are not probed: their firings are still read
 * off the state changes. nullopt with *error when an anchor's `if` line is not where the model says.
 */
std::optional<ConditionProbe> instrumentConditions(const std::string &generatedC, const ChartModel &model,
                                                   std::string *error);

/**
 * Adds the probe's bits of one run to `coverage` (conditionEvaluated, conditionHeld,
 * changesByProbe): `names` the run's variable names (RunOutcome::variableNames), `values` its rows'
 * values. Rows without the probe's variables add nothing.
 */
void addConditionProbe(Coverage &coverage, const ConditionProbe &probe, std::span<const TraceRow> rows,
                       const std::vector<std::string> &names, std::span<const RowVariables> values);

/** Which chart transitions the state changes of `coverage` took. */
struct TransitionCoverage {
    /**
     * Per ChartModel::transitions index: times taken. With the condition probe, a probed
     * transition's count is exact (its condition held); the state changes no held condition
     * explains are matched to the unprobed transitions. Without it: a state change that exactly one
     * transition explains.
     */
    std::vector<uint64_t> taken;
    /**
     * State changes that more than one transition explains (e.g. a guard and an after(3 s) timeout
     * between the same two states): "T8 or T9 (TURN_AWAY -> DRIVE) x2". They count for none of them.
     */
    std::vector<std::string> ambiguous;
    size_t takenCount() const;
};
TransitionCoverage transitionCoverage(const Coverage &coverage, const ChartModel &model);

/**
 * Coverage for people, one line each, every line starting with `indent`: "states entered: 6 of 7
 * (86 %); never entered: X", the state changes taken, and for a chart (`chart` non-null) the
 * chart's transitions taken and the guards never true (docs/scenarios.md#coverage).
 */
std::string coverageText(const Coverage &coverage, const ChartModel *chart, const std::string &indent);
/** The same as one JSON object (states_entered, ..., transitions_taken, guards_never_true, conditions). */
std::string coverageJson(const Coverage &coverage, const ChartModel *chart);
/** A transition's condition as the chart says it: "!sensors.buttons.B0", "after 3000 ms", "after 800 ms and g". */
std::string conditionText(const ChartTransition &transition);
/**
 * Probed transitions whose condition never held: "T5 A -> B (!sensors.buttons.B0): evaluated 14
 * times, never true" or "...: never evaluated (its source state was never active)". `probed`
 * (optional) gets the number of probed transitions.
 */
std::vector<std::string> guardsNeverTrue(const Coverage &coverage, const ChartModel &chart, size_t *probed = nullptr);

/** What a scenario run needs besides the build and the scenario. */
struct TestRunOptions {
    debug::ExprOptions exprOptions;   ///< state names and controller variables (checkConditions)
    std::optional<uint64_t> seed;     ///< overrides the scenario's seed
    int32_t initialState = -1;        ///< Coverage::initialState (initialStateOf)
    /** A chart built from ConditionProbe::source: its bits are reported and counted (Coverage). */
    const ConditionProbe *conditionProbe = nullptr;
    double watchdog_s = 0.010;
    int memoryLimit_MiB = 1024;
};

/** The result of one scenario with one controller. */
struct TestRunResult {
    std::vector<StepOutcome> steps;   ///< index = step index
    RunOutcome outcome;               ///< the final run (rows, console, how it ended)
    RunSpec spec;                     ///< the final run's spec (world file, duration, presses, injections): reproduces it
    int runs = 0;                     ///< worker runs (1 + one per input step anchored on a condition)
    int passed = 0;
    int failed = 0;
    int skipped = 0;
    uint64_t seed = 1;
    std::string error;                ///< the worker could not run it (world, worker); then nothing else counts
    Coverage coverage;
    bool ok() const { return error.empty() && failed == 0 && skipped == 0; }
};

/**
 * Judges every step over rows already simulated (pure: the same rows give the same outcomes).
 * `conditions` as checkConditions returns them; `values` the controller variables per row
 * (may be empty); `period_s` the control period; `runEnd` describes an early end ("" when the
 * run completed its duration).
 */
std::vector<StepOutcome> judgeSteps(const TestScenario &scenario,
                                    const std::vector<std::optional<debug::Expr>> &conditions,
                                    std::span<const TraceRow> rows, std::span<const RowVariables> values,
                                    const std::vector<std::string> &stateNames, double period_s,
                                    const std::string &runEnd);

/**
 * Runs the scenario in the isolated worker: the world, profile, duration and seed of the file,
 * the presses and injections of its steps. An input step that starts after a condition needs the
 * moment the condition became true: the run is repeated with it (deterministic: the ticks before
 * it come out the same), so a scenario costs 1 + that many runs.
 */
TestRunResult runTestScenario(const ControllerBuild &build, const TestScenario &scenario,
                              const std::vector<std::optional<debug::Expr>> &conditions,
                              const TestRunOptions &options);

/** Bundled scenarios (resources/scenarios/ *.json), by file stem. */
struct TestScenarioEntry {
    std::string name;
    std::string title;
    std::string path;
};
std::vector<TestScenarioEntry> bundledTestScenarios();

/** "within 500 ms", "always for 2000 ms", "never (until the end)". */
std::string describeExpect(const TestStep &step);
/** "press B0", "inject bumpLeft for 100 ms", "expect state == TURN within 500 ms". */
std::string describeStep(const TestStep &step);
/** The JSON names of the injections ("bumpLeft", ..., "pickUp"). */
const std::vector<std::string> &injectionNames();

} // namespace ks::sim
