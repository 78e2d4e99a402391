// cli_replay.cpp - 'kobuki-studio replay': summarise a robot log, or replay it into a controller (isolated) and compare.
#include "cli.h"
#include "cli_args.h"
#include "cli_controller.h"
#include "cli_format.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "ks/sim/debug/break_run.h"
#include "ks/sim/debug/state_probe.h"
#include "ks/sim/isolation/isolated_run.h"
#include "ks/sim/robot_log.h"

extern "C" {
#include "ks/loop.h"
}

namespace fs = std::filesystem;
using namespace ks::sim;

namespace ks::app {
namespace {

constexpr int kExitDiverged = 1;
constexpr size_t kMaxEventsShown = 40;

std::string utcTime(int64_t unix_us)
{
    const std::time_t t = std::time_t(unix_us / 1000000);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[64];
    std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
    return buf;
}

std::string faultText(uint32_t faults)
{
    return faults ? ks_fault_describe(faults) : "none";
}

/** "state TURN (2)" or "" when the state is not known. */
std::string stateText(int32_t state, const std::vector<std::string> &names)
{
    if (state < 0)
        return "";
    return "state " + debug::stateName(state, names);
}

void printSummary(std::ostream &out, const RobotLog &log, const RobotLogSummary &s)
{
    out << "robot log " << log.path << ": " << s.periods << " periods of " << log.header.period_ms
        << " ms (" << s.calls << " controller calls), " << num(s.duration_s, 2) << " s, recorded "
        << utcTime(log.header.start_unix_us);
    if (log.header.segment > 0)
        out << ", file " << log.header.segment << " of a rotated run (from period "
            << log.header.first_period << ")";
    out << "\n"
        << "  missed periods    " << s.missedPeriods << " (start jitter mean " << num(s.meanJitter_us / 1000, 2)
        << " ms, max " << num(s.maxJitter_us / 1000.0, 2) << " ms)\n"
        << "  serial            " << s.framesOk << " frames ok, " << s.framesBad << " bad, " << s.resyncs
        << " resyncs, " << s.bytesDropped << " bytes dropped; packet age max " << s.maxPacketAge_ms << " ms\n";
    if (log.rawRecords)
        out << "  raw serial        " << log.rawBytesRx << " bytes read, " << log.rawBytesTx << " bytes written\n";
    out << "  events            " << s.bumps << " bumps, " << s.cliffs << " cliffs, " << s.drops
        << " wheel drops, B0 pressed " << s.pressesB0 << "x, B1 " << s.pressesB1 << "x, B2 " << s.pressesB2
        << "x, " << s.faultPeriods << " periods with faulty outputs\n";
    for (size_t i = 0; i < s.events.size() && i < kMaxEventsShown; ++i)
        out << "    t = " << num(s.events[i].t_s, 2) << " s (period " << s.events[i].period << ")  "
            << s.events[i].what << '\n';
    if (s.events.size() > kMaxEventsShown)
        out << "    ... " << (s.events.size() - kMaxEventsShown) << " more events (--trace FILE.csv has every period)\n";
}

std::string summaryJson(const RobotLog &log, const RobotLogSummary &s)
{
    std::ostringstream j;
    j << "\"log\": " << jsonString(log.path) << ", \"periods\": " << s.periods << ", \"calls\": " << s.calls
      << ", \"period_ms\": " << log.header.period_ms << ", \"duration_s\": " << num(s.duration_s, 3)
      << ", \"start_unix_us\": " << log.header.start_unix_us << ", \"segment\": " << log.header.segment
      << ", \"missed_periods\": " << s.missedPeriods << ", \"max_jitter_us\": " << s.maxJitter_us
      << ", \"frames_ok\": " << s.framesOk << ", \"frames_bad\": " << s.framesBad
      << ", \"resyncs\": " << s.resyncs << ", \"bumps\": " << s.bumps << ", \"cliffs\": " << s.cliffs
      << ", \"wheel_drops\": " << s.drops << ", \"presses_b0\": " << s.pressesB0
      << ", \"fault_periods\": " << s.faultPeriods << ", \"events\": [";
    for (size_t i = 0; i < s.events.size(); ++i)
        j << (i ? ", " : "") << "{\"t_s\": " << num(s.events[i].t_s, 3) << ", \"period\": " << s.events[i].period
          << ", \"what\": " << jsonString(s.events[i].what) << "}";
    j << "]";
    return j.str();
}

std::string outputsJson(const TraceRow &r)
{
    std::ostringstream j;
    j << "{\"left_mm_s\": " << r.leftCmd_mm_s << ", \"right_mm_s\": " << r.rightCmd_mm_s
      << ", \"speed_mm_s\": " << r.baseSpeed_mm_s << ", \"radius_mm\": " << r.baseRadius_mm
      << ", \"faults\": " << r.faults << "}";
    return j.str();
}

/** The first row (of `rows`, with `values`) where `expr` holds; rows.size() when never. */
size_t findBreak(const debug::Expr &expr, const std::vector<TraceRow> &rows,
                 const std::vector<RowVariables> &values, debug::BreakStop *stop)
{
    for (size_t i = 0; i < rows.size(); ++i) {
        stop->rowsSeen = i + 1;
        stop->row = rows[i];
        const std::span<const double> v = i < values.size() ? std::span<const double>(values[i])
                                                            : std::span<const double>();
        const debug::ExprResult r = expr.evaluate(debug::ExprEnv(&rows[i], false, v));
        if (!r.ok) {
            if (stop->faults.empty())
                stop->faults = r.error + " (first at tick " + std::to_string(rows[i].tick) + ")";
        } else if (r.value.truthy()) {
            stop->hit = true;
            return i;
        }
    }
    return rows.size();
}

} // namespace

int cmdReplay(const Args &args)
{
    ArgParser p("replay");
    p.description(
        "Reads a robot log written by 'kobuki-robot --log FILE' (docs/robot-log.md).\n"
        "\n"
        "Without a controller it prints a summary: duration, periods, missed periods and jitter,\n"
        "serial errors, and the events (bumps, cliffs, wheel drops, button presses, faults) with\n"
        "their times.\n"
        "\n"
        "With CONTROLLER.c (or a statechart .scxml, generated first) it compiles the controller\n"
        "and feeds it the logged inputs tick by tick - the packet, netDistance, netAngle and\n"
        "accelAxes exactly as the robot's controller got them - in the isolated worker (the\n"
        "controller never runs inside kobuki-studio), then compares its outputs with the logged\n"
        "ones. Identical: exit 0. Otherwise it prints the first divergent tick, its time, the\n"
        "controller's state and variables there, both outputs and the inputs, and exits 1.\n"
        "\n"
        "--break EXPR (a C condition, as in 'run --break': sensors.<field>, netDistance, t, tick,\n"
        "state, the controller's statics) prints the first tick where EXPR holds: in the replay\n"
        "with a controller, in the log without one (then exit 0 hit, 4 never held).\n"
        "--trace FILE.csv writes one row per controller call: the replay's rows with a\n"
        "controller, the logged rows without one.\n"
        "\n"
        "Exit codes: 0 identical (or summary printed), 1 diverged, 2 bad input: a truncated or\n"
        "corrupt log (the message names the byte offset), a controller that does not compile,\n"
        "bad usage; 4 --break never held (without a controller).");
    p.positional("LOG [CONTROLLER.c|CHART.scxml]", "the robot log, and optionally the controller to replay it into", 1, 2);
    p.value("--trace", "FILE.csv", "write one row per controller call to FILE.csv");
    p.value("--break", "EXPR", "print the first tick where the C condition EXPR holds");
    p.value("--watchdog-ms", "MS", "CPU time one controller call may take (default: 10)");
    p.flag("--json", "print one JSON object instead of text");
    if (!p.parse(args)) {
        std::cerr << "kobuki-studio replay: " << p.error() << '\n';
        return kExitUsage;
    }
    if (p.helpRequested()) {
        std::cout << p.help();
        return kExitOk;
    }
    if (p.positionals().empty()) {
        std::cerr << "kobuki-studio replay: missing LOG (see 'kobuki-studio replay --help')\n";
        return kExitUsage;
    }
    const bool json = p.has("--json");
    double watchdogMs = 10.0;
    if (!p.getDouble("--watchdog-ms", watchdogMs) || !(watchdogMs > 0.0)) {
        std::cerr << "kobuki-studio replay: --watchdog-ms must be a number > 0\n";
        return kExitUsage;
    }

    const std::string logPath = p.positionals()[0];
    RobotLog log;
    std::string error;
    if (!readRobotLog(logPath, &log, &error)) {
        std::cerr << "kobuki-studio replay: " << error << '\n';
        return kExitUsage;
    }
    std::vector<uint32_t> periodOf;
    auto logged = std::make_shared<std::vector<TraceRow>>(robotLogRows(log, &periodOf));
    const RobotLogSummary summary = summarizeRobotLog(log);
    const std::optional<std::string> breakText = p.get("--break");
    const std::optional<std::string> tracePath = p.get("--trace");

    // ---- no controller: the summary (and --break over the logged rows) ----
    if (p.positionals().size() < 2) {
        if (tracePath && !writeTraceCsv(*tracePath, *logged, &error)) {
            std::cerr << "kobuki-studio replay: --trace '" << *tracePath << "': " << error << '\n';
            return kExitUsage;
        }
        std::optional<debug::BreakStop> stop;
        std::optional<debug::Expr> expr;
        if (breakText) {
            debug::ExprError exprError;
            expr = debug::Expr::compile(*breakText, {}, &exprError);
            if (!expr) {
                std::cerr << "kobuki-studio replay: --break '" << *breakText << "': " << exprError.message << '\n';
                return kExitUsage;
            }
            stop.emplace();
            findBreak(*expr, *logged, {}, &*stop);
        }
        if (json) {
            std::cout << "{" << summaryJson(log, summary);
            if (stop)
                std::cout << ", \"break\": " << jsonString(*breakText) << ", \"hit\": " << (stop->hit ? "true" : "false")
                          << ", \"tick\": " << stop->row.tick << ", \"t_s\": " << num(stop->row.t_s, 3);
            std::cout << "}\n";
        } else {
            printSummary(std::cout, log, summary);
            if (stop)
                std::cout << debug::formatBreakStop(*stop, *expr, debug::BreakReportOptions{{}, false});
        }
        return stop && !stop->hit ? kExitBreakNotHit : kExitOk;
    }

    // ---- with a controller: replay in the worker, compare ----
    std::string controller = p.positionals()[1];
    const std::string shownController = controller;
    ControllerSource prepared;
    if (!prepared.prepare(controller, KsProfile(log.header.profile), &error)) {
        std::cerr << error << '\n';
        return kExitUsage;
    }
    controller = prepared.cPath();
    if (logged->empty()) {
        std::cerr << "kobuki-studio replay: " << logPath << ": the log has no controller call to replay "
                     "(the robot never received a feedback packet)\n";
        return kExitUsage;
    }
    ControllerBuild build = buildController(controller);
    for (const auto &d : build.diagnostics)
        if (!json || !build.ok)
            std::cerr << d.format() << '\n';
    if (!build.ok) {
        std::cerr << "kobuki-studio replay: " << shownController << " did not compile\n";
        discardBuild(build);
        return kExitUsage;
    }
    const std::vector<std::string> stateNames = debug::stateNamesOfFile(controller);
    debug::ExprOptions exprOptions;
    exprOptions.stateNames = stateNames;
    RunSpec base;
    base.watchdog_s = watchdogMs / 1000.0;
    {
        // The controller's scalar statics, reported with every row (for the divergence and --break).
        std::string why;
        exprOptions.variables = debug::declaredVariables(build.sourcePath, build.modulePath, &why);
        if (exprOptions.variables.size() > kMaxRowVariables)
            exprOptions.variables.resize(kMaxRowVariables);
        for (const auto &v : exprOptions.variables)
            base.variables.push_back(v.name);
        base.reportVariables = !base.variables.empty();
    }
    std::optional<debug::Expr> expr;
    if (breakText) {
        debug::ExprError exprError;
        expr = debug::Expr::compile(*breakText, exprOptions, &exprError);
        if (!expr) {
            std::cerr << "kobuki-studio replay: --break '" << *breakText << "': " << exprError.message << '\n';
            discardBuild(build);
            return kExitUsage;
        }
    }
    const RunSpec spec = robotLogReplaySpec(log, logged, base);
    const RunOutcome o = runIsolated(build, spec);
    discardBuild(build);
    if (o.end == RunEnd::WorkerError) {
        std::cerr << "kobuki-studio replay: " << o.message << '\n';
        return kExitUsage;
    }
    if (tracePath && !writeTraceCsv(*tracePath, o.rows, &error)) {
        std::cerr << "kobuki-studio replay: --trace '" << *tracePath << "': " << error << '\n';
        return kExitUsage;
    }
    const std::optional<size_t> div = firstDivergence(*logged, o.rows);
    const double speed = o.wall_s > 0 ? double(o.rows.size()) / o.wall_s : 0.0;
    const double rtf = o.wall_s > 0 ? (logged->back().t_s - logged->front().t_s) / o.wall_s : 0.0;
    std::optional<debug::BreakStop> stop;
    if (expr) {
        stop.emplace();
        findBreak(*expr, o.rows, o.variables, &*stop);
    }

    auto valuesAt = [&](size_t i) -> const RowVariables * {
        return i < o.variables.size() ? &o.variables[i] : nullptr;
    };
    if (json) {
        std::ostringstream j;
        j << "{" << summaryJson(log, summary) << ", \"controller\": " << jsonString(shownController)
          << ", \"ticks_logged\": " << logged->size() << ", \"ticks_replayed\": " << o.rows.size()
          << ", \"replay_wall_s\": " << num(o.wall_s, 4) << ", \"identical\": " << (div ? "false" : "true");
        if (div) {
            const size_t i = *div;
            const TraceRow &l = (*logged)[i];
            j << ", \"divergence\": {\"tick\": " << i << ", \"period\": " << periodOf[i]
              << ", \"t_s\": " << num(l.t_s, 3) << ", \"logged\": " << outputsJson(l);
            if (i < o.rows.size())
                j << ", \"replayed\": " << outputsJson(o.rows[i]) << ", \"state\": "
                  << jsonString(debug::stateName(o.rows[i].state, stateNames));
            else
                j << ", \"replay_ended\": " << jsonString(o.message);
            j << "}";
        }
        if (stop)
            j << ", \"break\": " << jsonString(*breakText) << ", \"hit\": " << (stop->hit ? "true" : "false")
              << ", \"break_tick\": " << stop->row.tick << ", \"break_t_s\": " << num(stop->row.t_s, 3);
        j << ", \"console\": [";
        for (size_t i = 0; i < o.console.size(); ++i)
            j << (i ? ", " : "") << "{\"t_s\": " << num(o.console[i].t_s, 3) << ", \"text\": "
              << jsonString(o.console[i].text) << "}";
        j << "]}\n";
        std::cout << j.str();
        return div ? kExitDiverged : kExitOk;
    }

    std::cout << "kobuki-studio replay: " << logPath << " (" << logged->size() << " controller calls, "
              << num(summary.duration_s, 2) << " s on the robot) into " << shownController << '\n'
              << "  replayed " << o.rows.size() << " ticks in " << num(o.wall_s, 3) << " s in the isolated worker ("
              << num(speed, 0) << " ticks/s, " << num(rtf, 0) << "x real time)\n";
    if (stop) {
        debug::BreakReportOptions names{stateNames, false};
        std::cout << debug::formatBreakStop(*stop, *expr, names);
    }
    if (!div) {
        std::cout << "identical: all " << logged->size() << " outputs match the log (wheel speeds, "
                     "command, faults)\n";
        return kExitOk;
    }
    const size_t i = *div;
    const TraceRow &l = (*logged)[i];
    std::cout << "diverged at tick " << i << " (period " << periodOf[i] << ", t = " << num(l.t_s, 2)
              << " s on the robot)";
    if (i >= o.rows.size()) {
        std::cout << ": the replay ended before it: " << o.message << '\n';
        printSensors(std::cout, l, "inputs of that tick");
        return kExitDiverged;
    }
    const TraceRow &r = o.rows[i];
    const std::string st = stateText(r.state, stateNames);
    std::cout << (st.empty() ? "" : ", replayed controller in " + st) << '\n';
    if (i > 0) {
        const std::string before = stateText(o.rows[i - 1].state, stateNames);
        std::cout << "  (tick " << (i - 1) << " still matched" << (before.empty() ? "" : ", in " + before) << ")\n";
    }
    auto line = [&](const char *name, long a, long b, const char *unit) {
        std::cout << "  " << name << std::string(16 - std::min<size_t>(15, std::strlen(name)), ' ')
                  << a << std::string(12 - std::min<size_t>(11, std::to_string(a).size()), ' ') << b << ' '
                  << unit << (a != b ? "   <-" : "") << '\n';
    };
    std::cout << "                  robot (log)  replay\n";
    line("left wheel", l.leftCmd_mm_s, r.leftCmd_mm_s, "mm/s");
    line("right wheel", l.rightCmd_mm_s, r.rightCmd_mm_s, "mm/s");
    line("command speed", l.baseSpeed_mm_s, r.baseSpeed_mm_s, "mm/s");
    line("command radius", l.baseRadius_mm, r.baseRadius_mm, "mm");
    if ((l.faults | r.faults) != 0)
        std::cout << "  faults: robot " << faultText(l.faults) << "; replay " << faultText(r.faults) << '\n';
    if (const RowVariables *v = valuesAt(i)) {
        std::cout << "  controller variables after the replayed call:";
        for (size_t k = 0; k < o.variableNames.size() && k < v->size(); ++k)
            std::cout << (k ? ", " : " ") << o.variableNames[k] << " = "
                      << num((*v)[k], std::floor((*v)[k]) == (*v)[k] ? 0 : 4);
        std::cout << '\n';
    }
    printSensors(std::cout, l, "inputs of that tick");
    return kExitDiverged;
}

} // namespace ks::app
