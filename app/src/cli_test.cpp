// cli_test.cpp - 'kobuki-studio test': run scenario files against a controller, report expectations and coverage.
#include "cli.h"
#include "cli_args.h"
#include "cli_controller.h"
#include "cli_format.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "ks/sim/debug/state_probe.h"
#include "ks/sim/isolation/isolated_run.h"
#include "ks/sim/grading/reports.h"
#include "ks/sim/scenario_propose.h"
#include "ks/sim/scenario_test.h"

namespace fs = std::filesystem;
using namespace ks::sim;

namespace ks::app {
namespace {

/** One scenario file with its run. */
struct Ran {
    std::string path;
    TestScenario scenario;
    TestRunResult result;
};

const char *statusName(StepStatus s)
{
    switch (s) {
    case StepStatus::Passed: return "passed";
    case StepStatus::Failed: return "failed";
    case StepStatus::Skipped: return "skipped";
    case StepStatus::Applied: return "applied";
    }
    return "skipped";
}


std::string valuesText(const StepOutcome &o)
{
    std::string out;
    for (const auto &b : o.values)
        out += (out.empty() ? "" : ", ") + b.name + " = " + b.value;
    return out;
}


std::string toJson(const std::string &controller, const std::vector<Ran> &ran, const Coverage &total,
                   const ChartModel *chart)
{
    std::ostringstream j;
    int passed = 0, failed = 0, skipped = 0;
    for (const auto &r : ran) {
        passed += r.result.passed;
        failed += r.result.failed;
        skipped += r.result.skipped;
    }
    j << "{\"controller\": " << jsonString(controller) << ", \"passed\": " << passed << ", \"failed\": " << failed
      << ", \"skipped\": " << skipped << ", \"scenarios\": [";
    for (size_t i = 0; i < ran.size(); ++i) {
        const Ran &r = ran[i];
        const TestRunResult &res = r.result;
        j << (i ? ", " : "") << "\n  {\"file\": " << jsonString(r.path) << ", \"name\": " << jsonString(r.scenario.name)
          << ", \"ok\": " << (res.ok() ? "true" : "false") << ", \"seed\": " << res.seed << ", \"runs\": " << res.runs
          << ", \"simulated_s\": " << num(res.outcome.endTime_s, 3) << ", \"ticks\": " << res.outcome.rows.size()
          << ", \"run_end\": " << jsonString(res.error.empty() ? res.outcome.message : res.error) << ", \"steps\": [";
        for (size_t k = 0; k < r.scenario.steps.size() && k < res.steps.size(); ++k) {
            const TestStep &s = r.scenario.steps[k];
            const StepOutcome &o = res.steps[k];
            j << (k ? ", " : "") << "\n    {\"id\": " << jsonString(s.id) << ", \"line\": " << s.line
              << ", \"does\": " << jsonString(describeStep(s)) << ", \"status\": " << jsonString(statusName(o.status))
              << ", \"start_s\": " << (o.start_s >= 0 ? num(o.start_s, 3) : "null")
              << ", \"moment_s\": " << (o.moment_s >= 0 ? num(o.moment_s, 3) : "null")
              << ", \"message\": " << jsonString(o.message);
            if (o.status == StepStatus::Failed) {
                j << ", \"fail_t_s\": " << (o.failTime_s >= 0 ? num(o.failTime_s, 3) : "null")
                  << ", \"fail_tick\": " << o.failTick << ", \"state\": " << jsonString(o.state) << ", \"values\": {";
                for (size_t v = 0; v < o.values.size(); ++v)
                    j << (v ? ", " : "") << jsonString(o.values[v].name) << ": " << jsonString(o.values[v].value);
                j << "}";
            }
            j << "}";
        }
        j << "],\n   \"coverage\": " << coverageJson(res.coverage, chart) << "}";
    }
    j << "],\n \"coverage\": " << coverageJson(total, chart) << "}\n";
    return j.str();
}

std::string toJUnit(const std::vector<Ran> &ran, const Coverage &total, const ChartModel *chart)
{
    std::ostringstream x;
    int tests = 0, failures = 0;
    for (const auto &r : ran) {
        tests += r.scenario.expectations();
        failures += r.result.failed + r.result.skipped;
    }
    x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"kobuki-studio test\" tests=\"" << tests
      << "\" failures=\"" << failures << "\">\n";
    for (const auto &r : ran) {
        const TestRunResult &res = r.result;
        x << "  <testsuite name=\"" << xmlEscape(r.scenario.name) << "\" tests=\"" << r.scenario.expectations()
          << "\" failures=\"" << res.failed + res.skipped << "\" time=\"" << num(res.outcome.wall_s, 3) << "\">\n";
        x << "    <properties>\n"
          << "      <property name=\"file\" value=\"" << xmlEscape(r.path) << "\"/>\n"
          << "      <property name=\"seed\" value=\"" << res.seed << "\"/>\n"
          << "      <property name=\"states_entered\" value=\"" << res.coverage.statesEntered() << "\"/>\n"
          << "      <property name=\"states_declared\" value=\"" << res.coverage.statesDeclared() << "\"/>\n"
          << "      <property name=\"state_changes_taken\" value=\"" << res.coverage.changes.size() << "\"/>\n"
          << "      <property name=\"suite_states_entered\" value=\"" << total.statesEntered() << "\"/>\n";
        if (chart)
            x << "      <property name=\"transitions_taken\" value=\"" << transitionCoverage(res.coverage, *chart).takenCount()
              << "\"/>\n"
              << "      <property name=\"transitions_total\" value=\"" << chart->transitions.size() << "\"/>\n"
              << "      <property name=\"suite_transitions_taken\" value=\"" << transitionCoverage(total, *chart).takenCount()
              << "\"/>\n";
        if (chart && !res.coverage.conditionProbed.empty()) {
            std::string ids;
            for (const auto &g : guardsNeverTrue(total, *chart))
                ids += (ids.empty() ? "" : " ") + g.substr(0, g.find(' '));
            x << "      <property name=\"guards_never_true\" value=\"" << guardsNeverTrue(res.coverage, *chart).size()
              << "\"/>\n"
              << "      <property name=\"suite_guards_never_true\" value=\"" << xmlEscape(ids) << "\"/>\n";
        }
        x
          << "    </properties>\n";
        for (size_t k = 0; k < r.scenario.steps.size() && k < res.steps.size(); ++k) {
            const TestStep &s = r.scenario.steps[k];
            if (s.kind != StepKind::Expect)
                continue;
            const StepOutcome &o = res.steps[k];
            x << "    <testcase classname=\"" << xmlEscape(r.scenario.name) << "\" name=\""
              << xmlEscape(s.id + ": " + describeStep(s)) << "\"";
            if (o.status == StepStatus::Passed) {
                x << "/>\n";
                continue;
            }
            std::string detail = o.message;
            if (o.failTime_s >= 0)
                detail += "\nat t = " + num(o.failTime_s, 2) + " s (tick " + std::to_string(o.failTick) + "), state " +
                          o.state + (o.values.empty() ? "" : ": " + valuesText(o));
            x << ">\n      <failure message=\"" << xmlEscape(o.message) << "\">" << xmlEscape(detail)
              << "</failure>\n    </testcase>\n";
        }
        x << "  </testsuite>\n";
    }
    x << "</testsuites>\n";
    return x.str();
}

bool writeFile(const std::optional<std::string> &path, const std::string &text, const char *what)
{
    if (!path)
        return true;
    if (*path == "-") {
        std::cout << text;
        return true;
    }
    std::string error;
    if (!writeTextFile(*path, text, &error)) {
        std::cerr << "kobuki-studio test: " << error << " (" << what << ")\n";
        return false;
    }
    return true;
}

/** A controller compiled for one profile (a chart's timers depend on the control period). */
struct Built {
    std::unique_ptr<ControllerSource> source = std::make_unique<ControllerSource>();
    ControllerBuild build;
    debug::ExprOptions names;
    int32_t initialState = -1;
    std::optional<ChartModel> chart;   ///< a statechart's states and transitions (from the generated C)
    std::optional<ConditionProbe> probe;   ///< the chart's condition probe, when `build` was made from it
    bool ok = false;
};

/**
 * A chart is built with its condition probe (instrumentConditions), written beside the generated
 * C in a folder of its own; when that cannot be made, b.probe stays empty and the plain C is built.
 */
void buildWithConditionProbe(Built &b)
{
    std::ifstream in(b.source->cPath(), std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    std::string error;
    std::optional<ConditionProbe> probe = instrumentConditions(text.str(), *b.chart, &error);
    if (!probe || probe->variables.empty() || probe->variables.size() > kMaxRowVariables / 2)
        return;
    const fs::path dir = fs::path(b.source->cPath()).parent_path() / "condition-probe";
    std::error_code ec;
    fs::create_directories(dir, ec);
    const std::string path = (dir / fs::path(b.source->cPath()).filename()).string();
    if (ec || !writeTextFile(path, probe->source, &error))
        return;
    ControllerBuild build = buildController(path);
    if (!build.ok) {
        discardBuild(build);
        return;
    }
    b.build = std::move(build);
    b.probe = std::move(probe);
}

/**
 * `test --propose DIR`: the skeletons for what `covered` left out, written into DIR (created);
 * an existing file is kept and the skeleton goes to NAME-2.scenario.json. False on a write error.
 */
bool writeProposals(const std::string &dir, const std::string &controller, const Coverage &covered,
                    const ChartModel *chart, KsProfile profile, int32_t initialState)
{
    std::cout << "\nproposals (test --propose " << dir << "):\n";
    if (covered.statesDeclared() == 0) {
        std::cout << "  " << controller << " declares no state enum: nothing to propose\n";
        return true;
    }
    ProposeOptions o;
    o.stateNames = covered.stateNames;
    o.initialState = initialState >= 0 ? initialState : 0;
    o.profile = profile;
    o.period_s = controlPeriod(profile);
    const ProposeResult proposed = chart ? proposeScenarios(*chart, covered, o) : proposeForStates(covered, o);
    if (!chart)
        std::cout << "  " << controller << " is hand-written C: without a chart its transitions are not known, only the\n"
                  << "  states of its enum; each never-entered state gets a skeleton with one \"todo\" expectation\n"
                  << "  (write the presses and injections that lead there yourself)\n";
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) {
        std::cerr << "kobuki-studio test: --propose " << dir << ": " << ec.message() << '\n';
        return false;
    }
    for (const auto &sc : proposed.scenarios) {
        fs::path file = fs::path(dir) / (sc.name + ".scenario.json");
        for (int n = 2; fs::exists(file, ec); ++n)
            file = fs::path(dir) / (sc.name + "-" + std::to_string(n) + ".scenario.json");
        std::string error;
        if (!writeTextFile(file.string(), sc.json, &error)) {
            std::cerr << "kobuki-studio test: " << error << " (--propose)\n";
            return false;
        }
        std::string via;
        for (const auto &id : sc.path)
            via += (via.empty() ? "" : " ") + id;
        std::cout << "  wrote " << file.string() << ": " << sc.goal;
        if (!via.empty())
            std::cout << " via " << via;
        if (sc.todos)
            std::cout << " (" << sc.todos << " todo)";
        std::cout << '\n';
    }
    for (const auto &u : proposed.unreachable)
        std::cout << "  not proposed: " << u << '\n';
    if (proposed.scenarios.empty() && proposed.unreachable.empty())
        std::cout << "  nothing to propose: every state was entered and every transition taken\n";
    return true;
}

} // namespace

int cmdTest(const Args &args)
{
    ArgParser p("test");
    p.description(
        "Runs scenario files (docs/scenarios.md) against CONTROLLER.c or a statechart: each scenario\n"
        "names a world, a profile, a duration and a seed, and lists steps - press/release B0..B2,\n"
        "inject a bump, cliff, wheel drop or pick-up, set the accelerometer, and expect a C condition\n"
        "(the names of 'run --break': state == TURN, sensors.bumps_wheelDrops.bumpLeft, netAngle > 80)\n"
        "to hold within N ms, always or never over a window. Steps may start 'after' another step.\n"
        "Each scenario runs in the isolated, sandboxed worker, like 'run'.\n"
        "\n"
        "Prints one line per expectation (each failure with its time, tick, the controller's state\n"
        "and the values of the condition's names there) and the coverage: states entered of those\n"
        "the controller's state enum declares, never-entered states, and the state changes taken,\n"
        "per scenario and for the whole set. For a statechart also the chart's transitions taken and\n"
        "the guards never true (a copy of its C reports each condition it evaluates, so a count is\n"
        "exact and a guard's state being active is known; docs/scenarios.md#coverage).\n"
        "\n"
        "The same inputs give the same result: --seed N replaces every scenario's seed.\n"
        "\n"
        "--propose DIR (scenarios optional) then writes scenario skeletons into DIR for what the\n"
        "scenarios left out: for a statechart, the shortest path of transitions (breadth first, as\n"
        "XState's shortest paths) to each never-entered state (reach-STATE.scenario.json) and each\n"
        "never-taken transition (take-T5.scenario.json), with the presses and injections read off the\n"
        "guards (B0..B2, bumps, cliffs, wheel drops, after(N ms) timers); an expectation whose guard\n"
        "reads anything else (netAngle, chart variables) is marked \"todo\". Hand-written C has no\n"
        "transition list: each never-entered state of its enum gets a skeleton with a \"todo\"\n"
        "expectation only. Existing files are never overwritten.\n"
        "\n"
        "Exit codes: 0 every expectation held, 1 some expectation failed (or could not be checked),\n"
        "2 bad input (a scenario error is printed as file:line:column: error: ... [field]; compile\n"
        "errors as file:line:column: error: ...).");
    p.positional("CONTROLLER SCENARIO.json...",
                 "the controller (a .c file - its folder's other .c files too - or a statechart .scxml), then one or "
                 "more scenario files (none with --propose)", 1, 1000);
    p.value("--junit", "FILE", "write JUnit XML (one testcase per expectation, coverage as properties); - = stdout");
    p.value("--json", "FILE", "write the results and coverage as JSON; - = stdout");
    p.value("--seed", "N", "run every scenario with this seed instead of its own");
    p.flag("--quiet", "print only failures and the totals");
    p.value("--propose", "DIR", "write scenario skeletons for the states and transitions not covered into DIR");
    if (!p.parse(args)) {
        std::cerr << "kobuki-studio test: " << p.error() << '\n';
        return kExitUsage;
    }
    if (p.helpRequested()) {
        std::cout << p.help();
        return kExitOk;
    }
    const auto &pos = p.positionals();
    const std::optional<std::string> proposeDir = p.get("--propose");
    if (pos.size() < 2 && !proposeDir) {
        std::cerr << "kobuki-studio test: expected CONTROLLER and at least one SCENARIO.json (see 'kobuki-studio test --help')\n";
        return kExitUsage;
    }
    std::optional<uint64_t> seed;
    if (p.get("--seed")) {
        long long s = 0;
        if (!p.getInt("--seed", s) || s < 0) {
            std::cerr << "kobuki-studio test: --seed must be a whole number >= 0\n";
            return kExitUsage;
        }
        seed = uint64_t(s);
    }
    const bool quiet = p.has("--quiet");
    const std::string controller = pos[0];
    std::error_code ec;
    if (!fs::is_regular_file(controller, ec)) {
        std::cerr << "kobuki-studio test: " << controller << ": no such file\n";
        return kExitUsage;
    }

    // Every scenario is read (and every error shown) before anything runs.
    std::vector<Ran> ran;
    bool bad = false;
    for (size_t i = 1; i < pos.size(); ++i) {
        Diagnostics d;
        std::optional<TestScenario> sc = loadTestScenario(pos[i], d);
        for (const auto &x : d)
            std::cerr << x.format() << '\n';
        if (!sc) {
            bad = true;
            continue;
        }
        ran.push_back(Ran{pos[i], std::move(*sc), {}});
    }
    if (bad)
        return kExitUsage;

    std::map<KsProfile, Built> builds;
    struct Cleanup {
        std::map<KsProfile, Built> &b;
        ~Cleanup()
        {
            for (auto &[k, v] : b)
                discardBuild(v.build);
        }
    } cleanup{builds};
    std::vector<KsProfile> profiles;
    for (const auto &r : ran)
        profiles.push_back(r.scenario.profile);
    if (profiles.empty())
        profiles.push_back(KS_PROFILE_ROBOT);   // --propose without scenarios: the names and the chart
    for (KsProfile profile : profiles) {
        if (builds.count(profile))
            continue;
        Built &b = builds[profile];
        std::string error;
        if (!b.source->prepare(controller, profile, &error)) {
            std::cerr << error << '\n';
            return kExitUsage;
        }
        b.names.stateNames = debug::stateNamesOfFile(b.source->cPath());
        if (b.source->generated())
            b.chart = chartModelOfGeneratedC(b.source->cPath(), b.names.stateNames);
        if (b.chart)
            buildWithConditionProbe(b);
        if (!b.probe)
            b.build = buildController(b.source->cPath());
        for (const auto &d : b.build.diagnostics)
            std::cerr << d.format() << '\n';
        if (!b.build.ok) {
            std::cerr << "kobuki-studio test: " << controller << " did not compile\n";
            return kExitUsage;
        }
        std::string why;
        for (auto &v : debug::declaredVariables(b.build.sourcePath, b.build.modulePath, &why))
            if (v.name.rfind("ks_probe", 0) != 0)
                b.names.variables.push_back(v);
        const size_t room = kMaxRowVariables - (b.probe ? b.probe->variables.size() : 0);
        if (b.names.variables.size() > room)
            b.names.variables.resize(room);
        b.ok = true;
    }
    std::vector<std::vector<std::optional<debug::Expr>>> conditions;
    for (const auto &r : ran) {
        Diagnostics d;
        auto c = checkConditions(r.scenario, builds[r.scenario.profile].names, d);
        for (const auto &x : d)
            std::cerr << x.format() << '\n';
        if (!c) {
            bad = true;
            conditions.emplace_back();
            continue;
        }
        conditions.push_back(std::move(*c));
    }
    if (bad)
        return kExitUsage;

    Coverage total;
    const ChartModel *chart = nullptr;   // the statechart's states and transitions; null for hand-written C
    for (auto &[profile, b] : builds) {
        b.initialState = initialStateOf(b.source->cPath(), b.names.stateNames);
        if (!chart && b.chart)
            chart = &*b.chart;
    }
    int passed = 0, failed = 0, skipped = 0, expectations = 0;
    if (!quiet && !ran.empty())
        std::cout << "kobuki-studio test: " << controller << ", " << ran.size() << " scenario"
                  << (ran.size() == 1 ? "" : "s") << '\n';
    for (size_t i = 0; i < ran.size(); ++i) {
        Ran &r = ran[i];
        const Built &b = builds[r.scenario.profile];
        TestRunOptions opts;
        opts.exprOptions = b.names;
        opts.seed = seed;
        opts.initialState = b.initialState;
        opts.conditionProbe = b.probe ? &*b.probe : nullptr;
        r.result = runTestScenario(b.build, r.scenario, conditions[i], opts);
        const TestRunResult &res = r.result;
        if (!res.error.empty()) {
            std::cerr << "kobuki-studio test: " << r.path << ": " << res.error << '\n';
            return kExitUsage;
        }
        total.merge(res.coverage);
        passed += res.passed;
        failed += res.failed;
        skipped += res.skipped;
        expectations += r.scenario.expectations();
        if (!quiet || !res.ok()) {
            std::cout << "\n" << (res.ok() ? "PASS " : "FAIL ") << r.scenario.name << " (" << r.path << ", "
                      << (r.scenario.profile == KS_PROFILE_CYBERSIM ? "cybersim" : "robot") << " profile, seed "
                      << res.seed << ", world " << r.scenario.world << ", " << num(res.outcome.endTime_s, 2)
                      << " s simulated)\n";
            if (res.outcome.end != RunEnd::Completed)
                std::cout << "  run ended: " << res.outcome.message << '\n';
        }
        for (size_t k = 0; k < r.scenario.steps.size() && k < res.steps.size(); ++k) {
            const TestStep &s = r.scenario.steps[k];
            const StepOutcome &o = res.steps[k];
            if (o.status == StepStatus::Applied)
                continue;
            if (quiet && o.status == StepStatus::Passed)
                continue;
            const char *tag = o.status == StepStatus::Passed ? "ok  " : o.status == StepStatus::Failed ? "FAIL" : "SKIP";
            std::cout << "  " << tag << "  " << r.path << ":" << s.line << " step '" << s.id << "': " << describeStep(s)
                      << '\n'
                      << "        " << o.message << '\n';
            if (!s.todo.empty())
                std::cout << "        TODO: " << s.todo << '\n';
            if (o.status == StepStatus::Failed && o.failTime_s >= 0)
                std::cout << "        at t = " << num(o.failTime_s, 2) << " s (tick " << o.failTick << "), state "
                          << o.state << (o.values.empty() ? "" : ": " + valuesText(o)) << '\n';
        }
        if (!quiet)
            std::cout << coverageText(res.coverage, chart, "  ");
    }
    if (!ran.empty()) {
        std::cout << "\n" << passed << " of " << expectations << " expectations held";
        if (failed)
            std::cout << ", " << failed << " failed";
        if (skipped)
            std::cout << ", " << skipped << " not checked";
        std::cout << " (" << ran.size() << " scenario" << (ran.size() == 1 ? "" : "s") << ")\n";
        std::cout << "coverage of the set:\n";
        std::cout << coverageText(total, chart, "  ");
    }
    if (proposeDir) {
        const Built &b = builds.begin()->second;
        if (total.stateNames.empty()) {
            total.stateNames = b.names.stateNames;
            total.initialState = b.initialState;
        }
        if (!writeProposals(*proposeDir, controller, total, chart, builds.begin()->first, b.initialState))
            return kExitUsage;
    }

    bool ok = writeFile(p.get("--json"), toJson(controller, ran, total, chart), "--json");
    ok = writeFile(p.get("--junit"), toJUnit(ran, total, chart), "--junit") && ok;
    if (!ok)
        return kExitUsage;
    return failed == 0 && skipped == 0 ? kExitOk : kExitFailed;
}

} // namespace ks::app
