// cli_run.cpp - 'kobuki-studio run': compile a controller, simulate it isolated, print a summary.
#include "cli.h"
#include "cli_args.h"
#include "cli_controller.h"
#include "cli_format.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "ks/sim/debug/break_run.h"
#include "ks/sim/debug/isolated_replay.h"
#include "ks/sim/debug/state_probe.h"
#include "ks/sim/grading/grade.h"
#include "ks/sim/isolation/isolated_run.h"
#include "ks/sim/grading/reports.h"
#include "ks/sim/grading/suite.h"
#include "ks/sim/world.h"

namespace fs = std::filesystem;
using namespace ks::sim;

namespace ks::app {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Summary {
    double distance_m = 0.0;
    int bumps = 0, cliffs = 0, drops = 0;
};

/** Counts events as rising edges (one bump = one contact, however many ticks it lasts). */
Summary summarize(const std::vector<TraceRow> &rows)
{
    Summary s;
    uint32_t prev = 0;
    for (size_t i = 0; i < rows.size(); ++i) {
        const TraceRow &r = rows[i];
        if (i > 0)
            s.distance_m += std::hypot(r.pose.x_m - rows[i - 1].pose.x_m, r.pose.y_m - rows[i - 1].pose.y_m);
        auto rise = [&](uint32_t bit) { return (r.events & bit) && !(prev & bit); };
        s.bumps += rise(kEventBump);
        s.cliffs += rise(kEventCliff);
        s.drops += rise(kEventWheelDrop);
        prev = r.events;
    }
    return s;
}

const char *faultName(FaultKind f)
{
    switch (f) {
    case FaultKind::None: return "none";
    case FaultKind::Signal: return "signal";
    case FaultKind::Exit: return "exit";
    case FaultKind::Watchdog: return "watchdog";
    case FaultKind::WallTimeout: return "wall-timeout";
    case FaultKind::LoopFault: return "loop-fault";
    case FaultKind::Sandbox: return "sandbox";
    case FaultKind::MemoryLimit: return "memory-limit";
    }
    return "none";
}

const char *endName(RunEnd e)
{
    switch (e) {
    case RunEnd::Completed: return "completed";
    case RunEnd::AbnormalTermination: return "abnormal termination";
    case RunEnd::StoppedAtBreak: return "stopped at break";
    case RunEnd::WorkerError: return "error";
    }
    return "error";
}

} // namespace

int cmdRun(const Args &args)
{
    ArgParser p("run");
    p.description(
        "Compiles CONTROLLER.c with the system C compiler (env KS_CC) and simulates it in a\n"
        "separate worker process, so a crash, exit() or endless loop in the controller ends only\n"
        "the run. Prints simulated time, wall time, real-time factor, final pose, distance,\n"
        "bump/cliff/wheel-drop counts, how the run ended and what the controller printed.\n"
        "\n"
        "The controller runs in a sandbox (docs/sandbox.md): it may compute, print and allocate up to\n"
        "--memory-mib, but opening files, sockets, starting or signalling processes ends the run as\n"
        "abnormal termination that names the attempt. The compile is confined too: an #include (or\n"
        "asm .incbin) of a file outside the controller's folder, the course headers and /usr is refused\n"
        "with its file:line, and the compiler cannot open such a file.\n"
        "\n"
        "Presses: without --press, the robot profile presses B0 (Play) at 1.0 s for 0.25 s\n"
        "(unless the world scripts its own presses); the cybersim profile presses it by itself,\n"
        "as CyberSim did. Any --press replaces these defaults.\n"
        "\n"
        "With --break EXPR (a C condition over sensors.<field>, netDistance, netAngle, accelAxes.x,\n"
        "t, tick, state, ... e.g. 'sensors.bumps_wheelDrops.bumpLeft && netAngle < -45'), prints\n"
        "the first tick where EXPR holds with its time, state and every sensor, instead of the\n"
        "summary (see docs/debugging.md). EXPR may also name the controller's scalar statics\n"
        "(e.g. 'angleAtManeuverStart != 0'). The run stops at that tick; --trace then holds the\n"
        "rows up to it.\n"
        "\n"
        "Grading runs: --suite NAME|FILE --scenario NAME [--seed N] runs exactly one run of\n"
        "'kobuki-studio grade' (the scenario's world, seed N's start jitter, its presses, duration\n"
        "and profile; seeds start at 1) and prints the scenario's verdicts too; with --json the\n"
        "same 'ticks' and 'results' as that run in 'grade --json'. Every failure that grade reports\n"
        "carries this command line. --world, --press and --duration do not combine with --suite\n"
        "(the scenario fixes them); --profile runs the scenario in that profile instead of its own,\n"
        "as 'grade --profiles' graded it (its reproduce lines name it).\n"
        "\n"
        "Exit codes: 0 completed (with --break: EXPR held), 3 abnormal termination of the\n"
        "controller, 4 --break EXPR never held, 2 bad input or usage (compile errors are\n"
        "printed as file:line:column: error: ...).");
    p.positional("CONTROLLER.c", "the controller source (its folder's other .c files are compiled too), or a statechart .scxml (generated first)", 0, 1);
    p.value("--world", "NAME|FILE", "bundled world name or world JSON file (default: empty)");
    p.value("--duration", "S", "simulated seconds (default: 60)");
    p.value("--press", "B0@S", "press button B0..B2 at S seconds, held 0.25 s", true);
    p.value("--profile", "robot|cybersim", "caller behaviour: the myRIO loop or CyberSim (default: robot)");
    p.value("--seed", "N", "noise seed (default: 1); with --suite the grading seed (1..seeds)");
    p.value("--suite", "NAME|FILE", "run one scenario of a grading suite exactly as 'grade' does (needs --scenario)");
    p.value("--scenario", "NAME", "the suite scenario to run (an unknown name lists the suite's scenarios)");
    p.value("--trace", "FILE.csv", "write one row per control tick to FILE.csv");
    p.value("--watchdog-ms", "MS", "CPU time one controller call may take (default: 10)");
    p.value("--memory-mib", "N", "memory the controller may allocate, MiB (default: 1024; 0 = no limit)");
    p.value("--break", "EXPR", "stop at the first tick where the C condition EXPR holds (exit 4 if never)");
    p.flag("--json", "print one JSON object instead of the text summary");
    p.flag("--demo", "run the bundled template on the empty world for 30 s, B0 pressed at 1 s");
    if (!p.parse(args)) {
        std::cerr << "kobuki-studio run: " << p.error() << '\n';
        return kExitUsage;
    }
    if (p.helpRequested()) {
        std::cout << p.help();
        return kExitOk;
    }
    const bool demo = p.has("--demo");
    const bool json = p.has("--json");
    std::string controller;
    if (demo)
        controller = (fs::path(resourcesDir()) / "controllers" / "template.c").string();
    else if (!p.positionals().empty())
        controller = p.positionals()[0];
    else {
        std::cerr << "kobuki-studio run: missing CONTROLLER.c (see 'kobuki-studio run --help')\n";
        return kExitUsage;
    }

    RunSpec spec;
    spec.duration_s = demo ? 30.0 : 60.0;
    long long seed = 1;
    double watchdogMs = 10.0;
    long long memoryMiB = spec.memoryLimit_MiB;
    if (!p.getDouble("--duration", spec.duration_s) || !p.getInt("--seed", seed) ||
        !p.getDouble("--watchdog-ms", watchdogMs) || !p.getInt("--memory-mib", memoryMiB)) {
        std::cerr << "kobuki-studio run: " << p.error() << '\n';
        return kExitUsage;
    }
    if (!(spec.duration_s > 0.0) || spec.duration_s > 24 * 3600.0) {
        std::cerr << "kobuki-studio run: --duration must be between 0 and 86400 seconds\n";
        return kExitUsage;
    }
    if (seed < 0) {
        std::cerr << "kobuki-studio run: --seed must be a whole number >= 0\n";
        return kExitUsage;
    }
    if (!(watchdogMs > 0.0)) {
        std::cerr << "kobuki-studio run: --watchdog-ms must be > 0\n";
        return kExitUsage;
    }
    const std::optional<std::string> suiteArg = p.get("--suite"), scenarioArg = p.get("--scenario");
    if (scenarioArg && !suiteArg) {
        std::cerr << "kobuki-studio run: --scenario needs --suite NAME|FILE\n";
        return kExitUsage;
    }
    if (suiteArg && !scenarioArg) {
        std::cerr << "kobuki-studio run: --suite needs --scenario NAME (a grade report's 'reproduce:' line names "
                     "one; an unknown name lists the suite's scenarios)\n";
        return kExitUsage;
    }
    if (suiteArg) {
        for (const char *fixed : {"--world", "--press", "--duration"}) {
            if (p.get(fixed) || !p.all(fixed).empty()) {
                std::cerr << "kobuki-studio run: " << fixed << " does not combine with --suite: the scenario fixes "
                          << "the world, presses and duration of a grading run\n";
                return kExitUsage;
            }
        }
    }
    // A grading run: exactly what `grade` runs for this scenario and seed (sim/grading/include/ks/sim/grading/grade.h).
    std::optional<SuiteDef> suite;
    std::optional<ScenarioRun> graded;
    if (suiteArg) {
        Diagnostics d;
        suite = resolveSuite(*suiteArg, d);
        if (suite && p.get("--profile")) {
            // A portability check's run: the scenario graded in the other profile.
            const std::string wanted = *p.get("--profile");
            if (wanted != "robot" && wanted != "cybersim") {
                std::cerr << "kobuki-studio run: --profile '" << wanted << "': expected robot or cybersim\n";
                return kExitUsage;
            }
            for (auto &sc : suite->scenarios)
                sc.profile = wanted == "cybersim" ? KS_PROFILE_CYBERSIM : KS_PROFILE_ROBOT;
        }
        if (suite)
            graded = scenarioRun(*suite, *scenarioArg, uint64_t(seed), d);
        if (!graded) {
            for (const auto &x : d)
                std::cerr << x.format() << '\n';
            return kExitUsage;
        }
        const double watchdog = spec.watchdog_s;
        spec = graded->spec;
        spec.watchdog_s = watchdog;
        if (p.get("--watchdog-ms"))
            spec.watchdog_s = watchdogMs / 1000.0;
    } else {
        spec.watchdog_s = watchdogMs / 1000.0;
    }
    if (memoryMiB < 0 || memoryMiB > 1024 * 1024) {
        std::cerr << "kobuki-studio run: --memory-mib must be 0 (no limit) .. 1048576\n";
        return kExitUsage;
    }
    spec.memoryLimit_MiB = int(memoryMiB);
    spec.config.seed = uint64_t(seed);
    const std::string profile = graded ? std::string(graded->scenario.profile == KS_PROFILE_CYBERSIM ? "cybersim" : "robot")
                                       : p.get("--profile").value_or("robot");
    if (profile == "robot") {
        spec.config.profile = KS_PROFILE_ROBOT;
    } else if (profile == "cybersim") {
        spec.config.profile = KS_PROFILE_CYBERSIM;
    } else {
        std::cerr << "kobuki-studio run: --profile '" << profile << "': expected robot or cybersim\n";
        return kExitUsage;
    }
    for (const auto &text : p.all("--press")) {
        PressDef press;
        std::string error;
        if (!ks::sim::parsePress(text, press, &error)) {
            std::cerr << "kobuki-studio run: " << error << '\n';
            return kExitUsage;
        }
        spec.config.presses.push_back(press);
    }
    const std::string worldArg = graded ? graded->scenario.world : p.get("--world").value_or("empty");
    Diagnostics worldDiagnostics;
    std::string gradedDir;   // the scenario world as grade writes it, removed after the run
    struct DirGuard {
        std::string &dir;
        ~DirGuard()
        {
            std::error_code ec;
            if (!dir.empty())
                fs::remove_all(dir, ec);
        }
    } dirGuard{gradedDir};
    if (graded) {
        std::string tmpl = (fs::temp_directory_path() / "ks-run-XXXXXX").string();
        if (!mkdtemp(tmpl.data())) {
            std::cerr << "kobuki-studio run: cannot create a temporary directory under " << fs::temp_directory_path()
                      << '\n';
            return kExitUsage;
        }
        gradedDir = tmpl;
        std::string why;
        if (!writeScenarioWorld(*graded, (fs::path(tmpl) / "world.json").string(), &why)) {
            std::cerr << "kobuki-studio run: " << why << '\n';
            return kExitUsage;
        }
        spec.worldPath = graded->spec.worldPath;
    }
    const std::optional<WorldDef> world =
        graded ? std::optional<WorldDef>(graded->world) : resolveWorld(worldArg, worldDiagnostics);
    if (!world) {
        for (const auto &d : worldDiagnostics)
            std::cerr << (d.file.empty() ? "--world '" + worldArg + "': " + d.message +
                                               (d.hint.empty() ? "" : " (" + d.hint + ")")
                                         : d.format())
                      << '\n';
        return kExitUsage;
    }
    if (!graded)
        spec.worldPath = fs::absolute(world->sourcePath).string();
    if (!graded && spec.config.presses.empty() && spec.config.profile == KS_PROFILE_ROBOT && world->presses.empty())
        spec.config.presses.push_back(PressDef{0, 1.0, 0.25});
    std::string error;
    const std::string shownController = controller;   // what the user named (a chart stays a chart)
    ControllerSource prepared;
    if (!prepared.prepare(controller, spec.config.profile, &error)) {
        std::cerr << error << '\n';
        return kExitUsage;
    }
    controller = prepared.cPath();

    const std::optional<std::string> breakText = p.get("--break");
    debug::BreakReportOptions breakNames;
    debug::ExprOptions exprOptions;
    if (breakText) {
        // State names (DRIVE, TURN) come from the controller's enum, as the debugger's probe names them.
        breakNames.stateNames = debug::stateNamesOfFile(controller);
        exprOptions.stateNames = breakNames.stateNames;
        debug::ExprError exprError;
        // Checked before compiling the controller; controller variables are known only after it.
        if (!debug::Expr::compile(*breakText, exprOptions, &exprError) &&
            exprError.message.find("unknown") == std::string::npos) {
            std::cerr << "kobuki-studio run: --break '" << *breakText << "': " << exprError.message << '\n';
            return kExitUsage;
        }
    }

    ControllerBuild build = buildController(controller);
    for (const auto &d : build.diagnostics) {
        if (!json || !build.ok)
            std::cerr << d.format() << '\n';
    }
    if (!build.ok) {
        std::error_code ec;
        if (fs::is_regular_file(controller, ec))
            std::cerr << "kobuki-studio run: " << controller << " did not compile\n";
        discardBuild(build);
        return kExitUsage;
    }

    if (breakText) {
        // The controller's scalar statics may appear in EXPR (e.g. 'angleAtManeuverStart > 10'):
        // the worker reports exactly these, in this order, with every row.
        std::string why;
        exprOptions.variables = debug::declaredVariables(build.sourcePath, build.modulePath, &why);
        if (exprOptions.variables.size() > kMaxRowVariables)
            exprOptions.variables.resize(kMaxRowVariables);
        spec.variables.clear();
        for (const auto &v : exprOptions.variables)
            spec.variables.push_back(v.name);
        spec.reportVariables = !spec.variables.empty();
        debug::ExprError exprError;
        const std::optional<debug::Expr> breakExpr = debug::Expr::compile(*breakText, exprOptions, &exprError);
        if (!breakExpr) {
            std::cerr << "kobuki-studio run: --break '" << *breakText << "': " << exprError.message << '\n';
            discardBuild(build);
            return kExitUsage;
        }
        // Stops the worker at the hit: a break at 2 s of a 10-minute run simulates about 2 s.
        const debug::IsolatedBreak result = debug::runIsolatedUntilBreak(build, spec, *breakExpr);
        discardBuild(build);
        const RunOutcome &o = result.outcome;
        const debug::BreakStop &stop = result.stop;
        if (o.end == RunEnd::WorkerError) {
            std::cerr << "kobuki-studio run: " << o.message << '\n';
            return kExitUsage;
        }
        if (auto trace = p.get("--trace")) {
            if (!writeTraceCsv(*trace, result.rows, &error)) {
                std::cerr << "kobuki-studio run: --trace '" << *trace << "': " << error << '\n';
                return kExitUsage;
            }
        }
        const debug::BreakReportOptions &names = breakNames;
        const bool stateUnknown = std::all_of(result.rows.begin(), result.rows.end(),
                                              [](const TraceRow &r) { return r.state < 0; });
        if (stateUnknown && breakExpr->text().find("state") != std::string::npos)
            std::cerr << "kobuki-studio run: note: the controller's state is not known in this run "
                         "(state reads -1 on every tick)\n";
        if (json) {
            std::cout << "{\"controller\": " << jsonString(controller) << ", \"break\": "
                      << jsonString(breakExpr->text()) << ", \"hit\": " << (stop.hit ? "true" : "false")
                      << ", \"tick\": " << stop.row.tick << ", \"t_s\": " << num(stop.row.t_s, 3)
                      << ", \"state\": " << jsonString(debug::stateName(stop.row.state, names.stateNames))
                      << ", \"end\": " << jsonString(endName(o.end))
                      << ", \"ticks_simulated\": " << result.ticksSimulated << "}\n";
        } else {
            std::cout << debug::formatBreakStop(stop, *breakExpr, names);
            for (size_t j = 0; stop.hit && j < result.variableNames.size() && j < result.values.size(); ++j)
                std::cout << "  " << result.variableNames[j] << " = " << num(result.values[j], std::floor(result.values[j]) == result.values[j] ? 0 : 4) << '\n';
            if (!stop.hit && o.end != RunEnd::Completed)
                std::cout << "  ended             " << o.message << '\n';
        }
        if (stop.hit)
            return kExitOk;
        return o.end == RunEnd::Completed ? kExitBreakNotHit : kExitAbnormal;
    }

    RunOutcome o = runIsolated(build, spec);
    discardBuild(build);
    if (o.end == RunEnd::WorkerError) {
        std::cerr << "kobuki-studio run: " << o.message << '\n';
        return kExitUsage;
    }
    if (auto trace = p.get("--trace")) {
        if (!writeTraceCsv(*trace, o.rows, &error)) {
            std::cerr << "kobuki-studio run: --trace '" << *trace << "': " << error << '\n';
            return kExitUsage;
        }
    }

    std::optional<RunRecord> verdicts;
    if (graded)
        verdicts = evaluateRun(*suite, graded->scenario, graded->world, graded->seed, o);
    const Summary s = summarize(o.rows);
    const double simulated = o.endTime_s;
    const double rtf = o.wall_s > 0 ? simulated / o.wall_s : 0.0;
    const Pose pose = o.rows.empty() ? Pose{} : o.rows.back().pose;
    const int code = o.end == RunEnd::Completed ? kExitOk : kExitAbnormal;
    if (json) {
        std::ostringstream j;
        j << "{\"controller\": " << jsonString(controller) << ", \"world\": " << jsonString(worldArg)
          << ", \"profile\": " << jsonString(profile) << ", \"seed\": " << seed
          << ", \"end\": " << jsonString(endName(o.end)) << ", \"message\": " << jsonString(o.message)
          << ", \"simulated_s\": " << num(simulated, 3) << ", \"wall_s\": " << num(o.wall_s, 6)
          << ", \"compile_s\": " << num(build.compileTime_s, 3)
          << ", \"realtime_factor\": " << num(rtf, 1) << ", \"ticks\": " << o.rows.size()
          << ", \"final_pose\": {\"x_m\": " << num(pose.x_m, 4) << ", \"y_m\": " << num(pose.y_m, 4)
          << ", \"yaw_deg\": " << num(pose.yaw_rad * 180.0 / kPi, 2) << "}"
          << ", \"distance_m\": " << num(s.distance_m, 4) << ", \"bumps\": " << s.bumps
          << ", \"cliffs\": " << s.cliffs << ", \"wheel_drops\": " << s.drops;
        j << ", \"fault\": " << jsonString(faultName(o.fault));
        if (o.signal)
            j << ", \"signal\": " << o.signal;
        if (o.fault == FaultKind::Exit)
            j << ", \"exit_code\": " << o.exitCode;
        if (o.faultRow)
            j << ", \"fault_tick\": " << o.faultRow->tick << ", \"fault_t_s\": " << num(o.faultRow->t_s, 3);
        j << ", \"console\": [";
        for (size_t i = 0; i < o.console.size(); ++i)
            j << (i ? ", " : "") << "{\"t_s\": " << num(o.console[i].t_s, 3)
              << ", \"text\": " << jsonString(o.console[i].text) << "}";
        j << "], \"dropped_console_lines\": " << o.droppedConsoleLines;
        if (verdicts)
            j << ", \"suite\": " << jsonString(suite->name) << ", \"scenario\": " << jsonString(graded->scenario.name)
              << ", \"results\": " << runResultsJson(*verdicts);
        j << "}\n";
        std::cout << j.str();
        return code;
    }

    std::cout << "kobuki-studio run: " << shownController << " on world '" << worldArg << "' (" << profile
              << " profile, seed " << seed << ")\n";
    if (!o.console.empty() || o.droppedConsoleLines) {
        std::cout << "console:\n";
        for (const auto &l : o.console)
            std::cout << "  [" << num(l.t_s, 2) << " s] " << l.text << '\n';
        if (o.droppedConsoleLines)
            std::cout << "  (" << o.droppedConsoleLines << " more lines dropped: at most "
                      << spec.maxConsoleLinesPerSecond << " lines per simulated second are kept)\n";
    }
    std::cout << "  simulated time    " << num(simulated, 2) << " s (" << o.rows.size() << " ticks)\n"
              << "  wall time         " << num(o.wall_s, 3) << " s (+ compile " << num(build.compileTime_s, 3)
              << " s)\n"
              << "  real-time factor  " << num(rtf, 0) << "x\n"
              << "  final pose        x = " << num(pose.x_m, 3) << " m, y = " << num(pose.y_m, 3)
              << " m, yaw = " << num(pose.yaw_rad * 180.0 / kPi, 1) << " deg\n"
              << "  distance          " << num(s.distance_m, 3) << " m\n"
              << "  bumps " << s.bumps << ", cliffs " << s.cliffs << ", wheel drops " << s.drops << '\n'
              << "  ended             " << o.message << '\n';
    if (verdicts) {
        std::cout << "  grading run       suite '" << suite->name << "', scenario '" << graded->scenario.name
                  << "', seed " << graded->seed << '\n';
        for (const auto &r : verdicts->results) {
            const MonitorInfo *m = findMonitor(r.id);
            std::cout << "    " << r.id << " " << (m ? m->title : std::string()) << ": " << verdictName(r.verdict);
            if (r.failure)
                std::cout << " at " << num(r.failure->t_s, 2) << " s: " << r.failure->detail << " (hint: "
                          << r.failure->hint << ")";
            else if (!r.note.empty())
                std::cout << " (" << r.note << ")";
            std::cout << '\n';
        }
    }
    if (o.faultRow)
        printSensors(std::cout, *o.faultRow);
    else if (o.end == RunEnd::AbnormalTermination && !o.rows.empty())
        printSensors(std::cout, o.rows.back());
    return code;
}

} // namespace ks::app
