// Source-level breakpoints in the student's C: gdb/MI attached to the interactive worker (Linux).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include <unistd.h>

#include "ks/sim/debug/gdb_mi.h"
#include "ks/sim/isolation/isolated_run.h"
#include "ks/sim/world.h"

namespace fs = std::filesystem;
using namespace ks::sim;

namespace {

const fs::path kSource = KS_TEST_SOURCE_DIR;
const fs::path kTemplate = kSource / "resources/controllers/template.c";
constexpr int kDrive = 4, kTurn = 5;   // template.c's robotState_t

/** 1-based line of the first line of `file` containing `text`, 0 if none. */
int lineOf(const fs::path &file, const std::string &text)
{
    std::ifstream in(file);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n)
        if (line.find(text) != std::string::npos)
            return n;
    return 0;
}

/** Polls gdb until the worker stops (at most 20 s). */
std::optional<debug::GdbStop> waitForStop(debug::GdbSession &gdb, InteractiveRun &run,
                                          std::vector<TraceRow> *rows)
{
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < deadline) {
        if (auto stop = gdb.poll())
            return stop;
        auto more = run.poll();   // the GUI keeps polling the run meanwhile; it must not end it
        rows->insert(rows->end(), more.begin(), more.end());
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return std::nullopt;
}

TEST(GdbSession, ABreakpointOnAControllerLineStopsTheWorkerShowsItsVariablesAndContinues)
{
    // The template with a file-scope static that counts the sides (gdb lists file-scope statics).
    const fs::path dir = fs::temp_directory_path() / ("ks-gdb-test-" + std::to_string(getpid()));
    fs::create_directories(dir);
    const fs::path source = dir / "controller.c";
    {
        std::ifstream in(kTemplate);
        std::ostringstream text;
        text << in.rdbuf();
        std::string c = text.str();
        c.replace(c.find("#define TURN_ANGLE_DEG 90"), 25, "#define TURN_ANGLE_DEG 90\nstatic int sidesDone = 0;");
        c.replace(c.find("            state = TURN;"), 25, "            state = TURN;\n            ++sidesDone;");
        std::ofstream(source) << c;
    }
    BuildOptions options;
    options.extraFlags = {"-O0"};   // what the IDE builds for a debug run: every local readable
    ControllerBuild b = buildController(source.string(), options);
    ASSERT_TRUE(b.ok) << b.compilerOutput;
    RunSpec spec;
    spec.worldPath = (fs::path(resourcesDir()) / "worlds" / "empty.json").string();
    spec.duration_s = 0.0;
    spec.config.presses = {PressDef{0, 1.0, 0.25}};
    spec.debuggable = true;
    InteractiveRun run(b, spec);
    ASSERT_TRUE(run.start(nullptr));

    const auto t0 = std::chrono::steady_clock::now();
    std::string error;
    auto gdb = debug::GdbSession::attach(run.workerPid(), {}, &error);
    ASSERT_TRUE(gdb) << error;
    // The DRIVE -> TURN guard's body: reached when the first 250 mm side is done.
    const int line = lineOf(source, "state = TURN;");
    ASSERT_GT(line, 0);
    const int bp = gdb->insertBreakpoint(source.string(), line, &error);
    ASSERT_GT(bp, 0) << error;
    std::vector<TraceRow> rows = run.advance(400);
    const auto stop = waitForStop(*gdb, run, &rows);
    const double firstStop_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_TRUE(stop) << "the worker should stop at the breakpoint";
    std::printf("[ figures ] gdb attach %.3f s, attach to first stop %.3f s\n", gdb->startTime_s(), firstStop_s);
    EXPECT_EQ(stop->reason, "breakpoint-hit");
    EXPECT_EQ(stop->breakpoint, bp);
    EXPECT_EQ(fs::path(stop->file), source) << "gdb names the student's own file, not the build copy";
    EXPECT_EQ(stop->line, line);
    EXPECT_EQ(stop->function, "KobukiNavigationStatechart");
    EXPECT_EQ(gdb->hitCount(bp), 1);
    EXPECT_TRUE(gdb->stopped());

    const std::vector<debug::GdbFrame> frames = gdb->frames();
    ASSERT_FALSE(frames.empty());
    EXPECT_EQ(frames[0].function, "KobukiNavigationStatechart");
    EXPECT_GE(frames.size(), 2u) << "the worker's own frames lie below the controller";

    const auto state = gdb->evaluate("state", 0, &error);
    ASSERT_TRUE(state) << error;
    EXPECT_EQ(state->value, "DRIVE") << "at the guard's body the state is still DRIVE";
    const auto distance = gdb->evaluate("netDistance - distanceAtManeuverStart");
    ASSERT_TRUE(distance);
    EXPECT_GE(std::stoi(distance->value), 250) << "the guard holds: a side of 250 mm is done";
    bool sawLocal = false, sawFunctionStatic = false;
    for (const auto &v : gdb->locals()) {
        sawLocal |= v.name == "leftWheelSpeed";
        sawFunctionStatic |= v.name == "state" && v.value == "DRIVE";
    }
    EXPECT_TRUE(sawLocal) << "locals of the controller call should be listed";
    EXPECT_TRUE(sawFunctionStatic) << "function-statics are listed with the locals";
    std::vector<std::string> names = run.variableNames();
    names.push_back("state");
    EXPECT_NE(std::find(names.begin(), names.end(), "sidesDone"), names.end())
        << "the worker reports the file-scope static sidesDone";
    std::map<std::string, std::string> statics;
    for (const auto &v : gdb->statics(names))
        statics[v.name] = v.value;
    EXPECT_EQ(statics["sidesDone"], "0") << "the file-scope static is still 0 before the first turn";
    EXPECT_EQ(statics["state"], "DRIVE");
    EXPECT_EQ(statics["unpausedState"], "DRIVE");
    EXPECT_EQ(gdb->statics({"noSuchVariable"}).size(), 0u);

    // The worker sits at the breakpoint: no watchdog, no wall guard ends it.
    std::this_thread::sleep_for(std::chrono::milliseconds(3500));
    {   // rows the worker published before it stopped may still be in the ring: keep them
        auto more = run.poll();
        rows.insert(rows.end(), more.begin(), more.end());
    }
    EXPECT_FALSE(run.ended()) << "a worker stopped at a breakpoint must not be killed: " << run.outcome().message;

    ASSERT_TRUE(gdb->stepOver());
    const auto step = waitForStop(*gdb, run, &rows);
    ASSERT_TRUE(step);
    EXPECT_EQ(step->reason, "end-stepping-range");
    EXPECT_EQ(step->line, line + 1) << "one line further";
    const auto after = gdb->evaluate("state");
    ASSERT_TRUE(after);
    EXPECT_EQ(after->value, "TURN");

    ASSERT_TRUE(gdb->removeBreakpoint(bp));
    ASSERT_TRUE(gdb->continueRun());
    // Generous for ASan with gdb attached on a loaded machine.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    std::string unexpected;
    while (rows.size() < 400 && std::chrono::steady_clock::now() < deadline && !run.ended()) {
        if (auto again = gdb->poll())
            unexpected += again->describe() + " " + again->reason + " " + again->signal + "; ";
        auto more = run.poll();
        rows.insert(rows.end(), more.begin(), more.end());
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ASSERT_EQ(rows.size(), 400u) << "after continue the run goes on to the ticks asked for; gdb stops seen: " << unexpected;
    for (size_t i = 0; i < rows.size(); ++i)
        ASSERT_EQ(rows[i].tick, i) << "no tick is lost or repeated around the breakpoint";
    size_t firstTurn = 0;
    for (size_t i = 1; i < rows.size() && !firstTurn; ++i)
        if (rows[i - 1].state == kDrive && rows[i].state == kTurn)
            firstTurn = i;
    EXPECT_GT(firstTurn, 0u) << "the tick that stopped at the breakpoint finished and turned";
    EXPECT_GE(rows[firstTurn].netDistance - rows[14].netDistance, 250);
    EXPECT_FALSE(run.ended());
    gdb.reset();   // detaches: the worker runs on without breakpoints
    run.advance(10);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    EXPECT_FALSE(run.ended()) << "detaching gdb must leave the worker running: " << run.outcome().message;
    run.stop();
    discardBuild(b);
    fs::remove_all(dir);
}

TEST(GdbSession, AttachingToNoProcessIsAClearError)
{
    std::string error;
    EXPECT_FALSE(debug::GdbSession::attach(-1, {}, &error));
    EXPECT_NE(error.find("no worker process"), std::string::npos) << error;
    debug::GdbOptions missing;
    missing.gdbPath = "/nonexistent/gdb";
    EXPECT_FALSE(debug::GdbSession::attach(1, missing, &error));
    EXPECT_NE(error.find("/nonexistent/gdb"), std::string::npos) << error;
}

} // namespace
