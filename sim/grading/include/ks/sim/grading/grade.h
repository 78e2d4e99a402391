// ks/sim/grade.h - grades a controller against a suite: compile once, every scenario x seed in an
// isolated worker (in parallel), the scenario's monitors over each trace, scores per requirement.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ks/sim/isolation/isolated_run.h"
#include "ks/sim/grading/monitors.h"
#include "ks/sim/grading/suite.h"
#include "ks/sim/scenario_test.h"

namespace ks::sim {

/** One scenario x seed run and its verdicts. */
struct RunRecord {
    std::string scenario;
    uint64_t seed = 1;
    Pose start;                          ///< the jittered start pose used
    RunEnd end = RunEnd::Completed;
    std::string message;                 ///< the runner's message (abnormal end, worker error)
    double endTime_s = 0.0;              ///< simulated time reached
    double wall_s = 0.0;
    size_t ticks = 0;
    std::vector<MonitorResult> results;  ///< the scenario's monitors, in its order
    /** States entered and state changes of this run (GradeReport::stateNames; empty names: none). */
    Coverage coverage;
};

/** Where a requirement first failed. */
struct FailureRef {
    std::string scenario;
    uint64_t seed = 1;
    Evidence evidence;
};

/** One requirement (monitor) over the whole suite. */
struct RequirementSummary {
    std::string id;
    std::string title;
    Verdict verdict = Verdict::NotExercised;  ///< Fail if any run failed; Pass if exercised and none failed
    int passed = 0, failed = 0, notExercised = 0;  ///< counts of runs that counted it
    double maxPoints = 0.0;
    double points = 0.0;                      ///< maxPoints x passed / (passed + failed); 0 if never exercised
    std::optional<FailureRef> firstFailure;   ///< the earliest-listed failing run
};

/** The whole grade of one submission. */
struct GradeReport {
    std::string submission;              ///< a display name (file stem or folder name)
    std::string sourcePath;
    std::string suiteName;
    /// How a command line names the suite: its name when bundled, else its file (reproduceCommand).
    std::string suiteArg;
    /// "robot" or "cybersim" when every scenario was graded in that profile instead of its own
    /// (the portability check); reproduceCommand then names it. Empty: the scenarios' own.
    std::string profileArg;
    bool compiled = false;
    Diagnostics diagnostics;             ///< compiler errors (when !compiled) or setup problems
    std::string compilerOutput;
    std::vector<ScenarioDef> scenarios;  ///< as graded (seed counts applied)
    std::vector<RunRecord> runs;         ///< scenario order, then seed order
    std::vector<RequirementSummary> requirements;  ///< registry order
    double score = 0.0, maxScore = 0.0;
    double compile_s = 0.0, wall_s = 0.0;
    /** Names of the controller's states by id, from its state enum (empty when none was found). */
    std::vector<std::string> stateNames;
    /** The state before the first call (initialStateOf), -1 unknown; each run counts it entered. */
    int32_t initialState = -1;
    /** A chart's states and transitions, when the graded C was generated from one (its anchors). */
    std::optional<ChartModel> chart;
    /**
     * Coverage over the whole suite (every run merged, filled by summarize): states entered, state
     * changes, and for a chart its transitions (read off the state changes; ambiguous ones listed).
     */
    Coverage coverage;

    /** Every counted requirement passed (compiled, no failure, none left unexercised). */
    bool allPassed() const;
    /** "DRIVE (4)" when the state's name is known, else "4". */
    std::string stateLabel(int32_t state) const;
    /** The runs of one scenario. */
    std::vector<const RunRecord *> runsOf(const std::string &scenario) const;
};

struct GradeOptions {
    int seeds = 0;             ///< > 0 overrides every scenario's seed count
    int jobs = 0;              ///< parallel worker runs; 0 = hardware cores
    std::string workDir;       ///< scenario worlds and builds go here; empty = a fresh temp dir
    BuildOptions build;
    std::vector<std::string> onlyScenarios;  ///< when non-empty, grade only these
    int memoryLimit_MiB = 1024;  ///< memory each run's controller may allocate (RunSpec::memoryLimit_MiB)
    /** Called after each run finishes (from worker threads, serialised). */
    std::function<void(const RunRecord &)> onRun;
};

/**
 * Exactly one grading run, as `grade` runs it: the scenario as graded, the world with the seed's
 * jittered start and the scenario's goal, and the RunSpec (profile, seed, scripted presses,
 * duration, world presses on). `kobuki-studio run --suite S --scenario N --seed K`, the grader's
 * own jobs and the IDE's "open the failing scenario" all build their run with scenarioRun(), so
 * the three cannot drift apart. spec.worldPath is empty until writeScenarioWorld().
 */
struct ScenarioRun {
    ScenarioDef scenario;
    uint64_t seed = 1;
    WorldDef world;
    RunSpec spec;
};

/** The run of `scenario` (a scenario of `suite` whose world is `world`, unjittered) for `seed`. */
ScenarioRun scenarioRun(const SuiteDef &suite, const ScenarioDef &scenario, const WorldDef &world, uint64_t seed);

/**
 * The run of the scenario named `name` for `seed` (>= 1): resolves its world against the suite.
 * An unknown name or a world that does not load returns nullopt with diagnostics (an unknown name
 * lists the suite's scenarios).
 */
std::optional<ScenarioRun> scenarioRun(const SuiteDef &suite, const std::string &name, uint64_t seed,
                                       Diagnostics &diagnostics);

/** Writes run.world (JSON) to `path` and points run.spec.worldPath at it; false and *error on failure. */
bool writeScenarioWorld(ScenarioRun &run, const std::string &path, std::string *error);

/**
 * The command line that reproduces one graded run of `report`:
 * `kobuki-studio run SOURCE --suite SUITE --scenario NAME --seed N` (arguments shell-quoted).
 */
std::string reproduceCommand(const GradeReport &report, const std::string &scenario, uint64_t seed);

/** Grades an already compiled controller (several submissions can share one pool through gradeBatch). */
GradeReport gradeBuild(const ControllerBuild &build, const SuiteDef &suite, const GradeOptions &options);

/** Compiles `source` (plus .c/.h beside it) and grades it. */
GradeReport gradeSource(const std::string &source, const SuiteDef &suite, const GradeOptions &options);

/** One submission of a batch: a folder holding a student's .c (+ .h/.c beside it). */
struct Submission {
    std::string name;          ///< folder name (the student)
    std::string folder;
    std::string source;        ///< the .c that defines KobukiNavigationStatechart, empty if none
    std::string problem;       ///< why no source was found ("no .c file", "two files define ...")
};

/** Submissions under `dir`: each sub-folder (sorted), or the folder itself when it holds a .c. */
std::vector<Submission> findSubmissions(const std::string &dir);

/**
 * Grades many submissions, compiling and running them in one pool of `options.jobs` workers.
 * A broken submission (no file, compile error, crash) yields a report with compiled = false or
 * failures; it never stops the batch. `onReport` is called as each submission completes.
 */
std::vector<GradeReport> gradeBatch(const std::vector<Submission> &submissions, const SuiteDef &suite,
                                    const GradeOptions &options,
                                    const std::function<void(const GradeReport &)> &onReport = {});

/** Runs the scenario's monitors over a finished run (what gradeBuild does per run; for tests/GUI). */
RunRecord evaluateRun(const SuiteDef &suite, const ScenarioDef &scenario, const WorldDef &world,
                      uint64_t seed, const RunOutcome &outcome);

/** Fills requirements, score and maxScore from runs (used by gradeBuild; exposed for tests). */
void summarize(const SuiteDef &suite, GradeReport &report);

} // namespace ks::sim
