// Student controllers compiled by buildController and run in ks-sim-worker: faults, diagnostics, console.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "ks/sim/isolation/isolated_run.h"
#include "ks/sim/world.h"
#include "temp_folder.h"

namespace fs = std::filesystem;
using namespace ks::sim;

namespace {

const fs::path kSource = KS_TEST_SOURCE_DIR;
const fs::path kFaults = kSource / "tests/fixtures/controllers/faults";
constexpr int kFaultCall = 25;   // FAULT_CALL in fault_fixture.h

using ks::sim::test::TempFolder;

RunSpec spec(double duration_s)
{
    RunSpec s;
    s.worldPath = (fs::path(resourcesDir()) / "worlds" / "empty.json").string();
    s.duration_s = duration_s;
    s.config.presses = {PressDef{0, 1.0, 0.25}};
    return s;
}

/** Compiles a controller; the test fails with the diagnostics if it does not build. */
ControllerBuild mustBuild(const fs::path &source)
{
    ControllerBuild b = buildController(source.string());
    std::string diags;
    for (const auto &d : b.diagnostics)
        diags += d.format() + "\n";
    EXPECT_TRUE(b.ok) << source << " should compile, but the compiler said:\n" << diags << b.compilerOutput;
    return b;
}

/** The tick on which a fixture starts running: the first B0-up tick after a B0-down one. */
int startTick(const std::vector<TraceRow> &rows)
{
    bool seenDown = false;
    for (const auto &r : rows) {
        if (r.sensors.buttons.B0)
            seenDown = true;
        else if (seenDown)
            return int(r.tick);
    }
    return -1;
}

std::string formatted(double t)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", t);
    return buf;
}

struct FaultCase {
    const char *file;
    FaultKind kind;
    int signal;
    const char *reason;   ///< text expected in the parenthesis of the message
};

class FaultFixture : public ::testing::TestWithParam<FaultCase> {};

TEST_P(FaultFixture, IsReportedWithItsKindAndTimeAndTheCallerKeepsRunning)
{
    const FaultCase &c = GetParam();
    ControllerBuild b = mustBuild(kFaults / c.file);
    ASSERT_TRUE(b.ok);
    RunSpec s = spec(10.0);
    s.wallTimeout_s = 3.0;   // for the fixture that sleeps
    RunOutcome o = runIsolated(b, s);
    discardBuild(b);

    ASSERT_EQ(o.end, RunEnd::AbnormalTermination)
        << c.file << " should end in an abnormal termination, but the run said: " << o.message;
    EXPECT_EQ(o.fault, c.kind) << c.file << " was reported as the wrong kind of fault: " << o.message;
    EXPECT_EQ(o.signal, c.signal) << c.file << ": wrong terminating signal; message: " << o.message;
    const int start = startTick(o.rows);
    ASSERT_GE(start, 0) << c.file << ": the rows before the fault should include the Play press";
    const uint32_t faultTick = uint32_t(start + kFaultCall - 1);
    double t = 0.0;
    if (c.kind == FaultKind::LoopFault) {
        ASSERT_FALSE(o.rows.empty());
        EXPECT_EQ(o.rows.back().tick, faultTick) << "the run should end on the faulty tick";
        EXPECT_TRUE(o.rows.back().events & kEventFault) << "the last row should carry kEventFault";
        t = o.rows.back().t_s;
    } else {
        ASSERT_TRUE(o.faultRow.has_value()) << "the inputs of the failing call should be reported";
        EXPECT_EQ(o.faultRow->tick, faultTick) << c.file << " failed on another call than its "
                                               << kFaultCall << "th running call";
        EXPECT_EQ(o.rows.size(), size_t(faultTick)) << "every tick before the fault should be kept";
        EXPECT_FALSE(o.faultRow->sensors.buttons.B0) << "the last sensor packet should be the one "
                                                        "the failing call saw (B0 released)";
        t = o.faultRow->t_s;
    }
    EXPECT_DOUBLE_EQ(o.endTime_s, t);
    const std::string expected = "abnormal termination at t = " + formatted(t) + " s (";
    EXPECT_EQ(o.message.rfind(expected, 0), 0u) << "message '" << o.message << "' should start with '"
                                                 << expected << "'";
    EXPECT_NE(o.message.find(c.reason), std::string::npos)
        << "message '" << o.message << "' should mention '" << c.reason << "'";
    if (c.kind == FaultKind::Exit) {
        EXPECT_EQ(o.exitCode, 3);
    }
}

INSTANTIATE_TEST_SUITE_P(
    Faults, FaultFixture,
    ::testing::Values(
        FaultCase{"crash.c", FaultKind::Signal, SIGSEGV, "SIGSEGV: segmentation fault"},
        FaultCase{"abort.c", FaultKind::Signal, SIGABRT, "SIGABRT"},
        FaultCase{"exit.c", FaultKind::Exit, 0, "the controller called exit(3)"},
        FaultCase{"endless_loop.c", FaultKind::Watchdog, SIGXCPU, "10 ms of CPU time"},
        FaultCase{"stack_overflow.c", FaultKind::Signal, SIGSEGV, "SIGSEGV: stack overflow"},
        FaultCase{"huge_stack_array.c", FaultKind::Signal, SIGSEGV, "SIGSEGV: stack overflow"},
        FaultCase{"outputs_not_written.c", FaultKind::LoopFault, 0, "did not write"},
        FaultCase{"out_of_range.c", FaultKind::LoopFault, 0, "700 mm/s"},
        FaultCase{"divide_by_zero.c", FaultKind::Signal, SIGFPE, "SIGFPE"},
        FaultCase{"sleeps.c", FaultKind::WallTimeout, SIGKILL, "wall time"}),
    [](const auto &param) {
        std::string n = param.param.file;
        return n.substr(0, n.find('.'));
    });

/** A controller that burns `cpu_ms` of CPU time in each of its calls 20..29. */
fs::path slowController(const TempFolder &dir, int cpu_ms)
{
    return dir.write("slow.c",
                     "#include \"kobukiNavigationStatechart.h\"\n"
                     "#include <time.h>\n"
                     "static double cpuMs(void) { struct timespec t;\n"
                     "  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t); return t.tv_sec * 1e3 + t.tv_nsec / 1e6; }\n"
                     "void KobukiNavigationStatechart(const int16_t maxWheelSpeed, const int32_t netDistance,\n"
                     "  const int32_t netAngle, const KobukiSensors_t sensors, const accelerometer_t accelAxes,\n"
                     "  int16_t *const pRightWheelSpeed, int16_t *const pLeftWheelSpeed, const bool isSimulator) {\n"
                     "    static int calls;\n"
                     "    if (++calls >= 20 && calls < 30) { double t0 = cpuMs(); while (cpuMs() - t0 < " +
                         std::to_string(cpu_ms) + ") {} }\n"
                     "    *pRightWheelSpeed = 0; *pLeftWheelSpeed = 0;\n"
                     "}\n");
}

TEST(Isolation, TheWatchdogToleratesCallsUnderTheLimitAndCatchesOneCallOverIt)
{
    TempFolder dir;
    ControllerBuild fast = mustBuild(slowController(dir, 7));
    RunOutcome o = runIsolated(fast, spec(4.0));
    discardBuild(fast);
    EXPECT_EQ(o.end, RunEnd::Completed) << "ten calls of 7 ms CPU each are within the 10 ms limit: "
                                        << o.message;
    ControllerBuild slow = mustBuild(slowController(dir, 14));
    o = runIsolated(slow, spec(4.0));
    discardBuild(slow);
    EXPECT_EQ(o.fault, FaultKind::Watchdog) << "one call of 14 ms CPU should trip the watchdog: " << o.message;
    ASSERT_TRUE(o.faultRow.has_value());
    EXPECT_EQ(o.faultRow->tick, 19u) << "the first slow call (the 20th) should be the one reported";
}

/** A controller whose 10th call runs `body` (C statements). */
fs::path hostileController(const TempFolder &dir, const std::string &includes, const std::string &body)
{
    return dir.write("hostile.c",
                     "#include \"kobukiNavigationStatechart.h\"\n" + includes +
                     "void KobukiNavigationStatechart(const int16_t maxWheelSpeed, const int32_t netDistance,\n"
                     "  const int32_t netAngle, const KobukiSensors_t sensors, const accelerometer_t accelAxes,\n"
                     "  int16_t *const pRightWheelSpeed, int16_t *const pLeftWheelSpeed, const bool isSimulator) {\n"
                     "    static int calls;\n"
                     "    if (++calls == 10) { " + body + " }\n"
                     "    *pRightWheelSpeed = 0; *pLeftWheelSpeed = 0;\n"
                     "}\n");
}

TEST(Isolation, HostileControllersCannotDisarmTheWatchdogOrHangTheCaller)
{
    TempFolder dir;
    // Blocks every signal it can, then loops: the watchdog thread ends the run by itself.
    ControllerBuild blocker = mustBuild(hostileController(
        dir, "#include <signal.h>\n",
        "sigset_t all; sigfillset(&all); sigprocmask(SIG_BLOCK, &all, 0); for (volatile int i = 1; i;) {}"));
    RunSpec s = spec(4.0);
    s.wallTimeout_s = 30.0;
    RunOutcome o = runIsolated(blocker, s);
    discardBuild(blocker);
    EXPECT_EQ(o.fault, FaultKind::Watchdog) << "blocking signals must not defeat the watchdog: " << o.message;

    // Tries to leave a child process behind that holds on for a minute: the sandbox stops the
    // fork (tests/sim/isolation/test_sandbox.cpp) and the run still ends at once.
    ControllerBuild forker = mustBuild(hostileController(
        dir, "#include <unistd.h>\n", "if (fork() == 0) { sleep(60); _exit(0); }"));
    const auto t0 = std::chrono::steady_clock::now();
    o = runIsolated(forker, spec(2.0));
    discardBuild(forker);
    EXPECT_EQ(o.fault, FaultKind::Sandbox) << o.message;
    EXPECT_NE(o.message.find("tried to start a new process"), std::string::npos) << o.message;
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 20.0)
        << "a forked child of the controller must not keep the run waiting";
}

TEST(Isolation, TheTemplateRunsToTheEndAfterACrashInAnotherRun)
{
    ControllerBuild crash = mustBuild(kFaults / "crash.c");
    EXPECT_EQ(runIsolated(crash, spec(5.0)).end, RunEnd::AbnormalTermination);
    discardBuild(crash);
    ControllerBuild tpl = mustBuild(kSource / "resources/controllers/template.c");
    RunOutcome o = runIsolated(tpl, spec(8.0));
    discardBuild(tpl);
    EXPECT_EQ(o.end, RunEnd::Completed) << o.message;
    EXPECT_EQ(o.rows.size(), 100u) << "8 s at 80 ms per tick is 100 controller calls";
    EXPECT_TRUE(o.message.empty() || o.message.find("completed") != std::string::npos) << o.message;
}

TEST(Isolation, ACompileErrorNamesTheStudentsFileLineAndColumn)
{
    TempFolder dir;
    const fs::path src = dir.write("kobukiNavigationStatechart.c",
                                   "#include \"kobukiNavigationStatechart.h\"\n"
                                   "void KobukiNavigationStatechart(const int16_t a, const int32_t b,\n"
                                   "  const int32_t c, const KobukiSensors_t s, const accelerometer_t x,\n"
                                   "  int16_t *const r, int16_t *const l, const bool sim) {\n"
                                   "    *r = undeclaredSpeed;\n"
                                   "    *l = 0;\n"
                                   "}\n");
    ControllerBuild b = buildController(src.string());
    discardBuild(b);
    EXPECT_FALSE(b.ok) << "a controller using an undeclared variable must not build";
    bool found = false;
    for (const auto &d : b.diagnostics) {
        if (d.severity == Severity::Error && d.message.find("undeclaredSpeed") != std::string::npos) {
            found = true;
            EXPECT_EQ(d.file, src.string()) << "the diagnostic should name the student's file, not a copy";
            EXPECT_EQ(d.line, 5);
            EXPECT_EQ(d.column, 10);
        }
    }
    EXPECT_TRUE(found) << "no error about 'undeclaredSpeed' in:\n" << b.compilerOutput;
}

TEST(Isolation, CourseStyleFilesBuildUnchangedAndRun)
{
    TempFolder dir;
    // A helper module with its own header, included with another spelling.
    dir.write("Filter.h", "#ifndef FILTER_H\n#define FILTER_H\nint16_t filterSpeed(int16_t v);\n#endif\n");
    dir.write("filter.c", "#include \"filter.h\"\nint16_t filterSpeed(int16_t v) { return v > 150 ? 150 : v; }\n");
    const fs::path src = dir.write(
        "kobukiNavigationStatechart.c",
        "#define int16_t short\n"
        "#define int32_t int\n"
        "#include \"C:\\\\Users\\\\student\\\\Desktop\\\\Kobuki\\\\KobukiNavigationStateChart.h\"\n"
        "#include \"filter.h\"\n"
        "int calls = 0;   /* global state, not static */\n"
        "void KobukiNavigationStatechart(const int16_t maxWheelSpeed, const int32_t netDistance,\n"
        "  const int32_t netAngle, const KobukiSensors_t sensors, const accelerometer_t accelAxes,\n"
        "  int16_t *const pRightWheelSpeed, int16_t *const pLeftWheelSpeed, const bool isSimulator) {\n"
        "    calls++;\n"
        "    if (calls % 10 == 1) printf(\"call %d at %d mm\\n\", calls, netDistance);\n"
        "    *pRightWheelSpeed = filterSpeed(isSimulator ? 200 : 0);\n"
        "    *pLeftWheelSpeed = filterSpeed(200);\n"
        "}\n");
    ControllerBuild b = mustBuild(src);
    ASSERT_TRUE(b.ok);
    EXPECT_EQ(b.sources.size(), 2u) << "filter.c beside the controller should be compiled in";
    RunOutcome o = runIsolated(b, spec(2.0));
    discardBuild(b);
    ASSERT_EQ(o.end, RunEnd::Completed) << o.message;
    ASSERT_FALSE(o.rows.empty());
    EXPECT_EQ(o.rows.back().leftCmd_mm_s, 150) << "filterSpeed() from filter.c should limit the speed";
    EXPECT_EQ(o.rows.back().rightCmd_mm_s, 150) << "isSimulator should be true in the simulator";
    ASSERT_GE(o.console.size(), 3u) << "printf without <stdio.h> should print to the console";
    EXPECT_EQ(o.console[0].text, "call 1 at 0 mm");
    EXPECT_EQ(o.console[1].text.rfind("call 11 at", 0), 0u) << o.console[1].text;
    EXPECT_NEAR(o.console[1].t_s, 0.8, 1e-9) << "console lines carry the simulated time of the call";
}

TEST(Isolation, MyRioLibraryCallsLinkAgainstTheStubs)
{
    const fs::path compat = fs::path(navRuntimeDir()) / "compat" / "MyRio.h";
    ASSERT_TRUE(fs::exists(compat)) << "the myRIO compatibility headers are missing at " << compat;
    TempFolder dir;
    const fs::path src = dir.write(
        "kobukiNavigationStatechart.c",
        "#include \"kobukiNavigationStatechart.h\"\n"
        "#include \"MyRio.h\"\n"
        "void KobukiNavigationStatechart(const int16_t maxWheelSpeed, const int32_t netDistance,\n"
        "  const int32_t netAngle, const KobukiSensors_t sensors, const accelerometer_t accelAxes,\n"
        "  int16_t *const pRightWheelSpeed, int16_t *const pLeftWheelSpeed, const bool isSimulator) {\n"
        "    NiFpga_WriteU8(myrio_session, DOLED30, 0x0F);\n"
        "    *pRightWheelSpeed = 0;\n"
        "    *pLeftWheelSpeed = 0;\n"
        "}\n");
    ControllerBuild b = mustBuild(src);
    ASSERT_TRUE(b.ok);
    RunOutcome o = runIsolated(b, spec(1.0));
    discardBuild(b);
    EXPECT_EQ(o.end, RunEnd::Completed) << o.message;
}

TEST(Isolation, TheOlderSevenParameterPrototypeRunsThroughAnAdapterWithANote)
{
    TempFolder dir;
    const fs::path src = dir.write(
        "old.c",
        "#include \"KobukiSensorType.h\"\n"
        "\n"
        "void KobukiNavigationStatechart(const int32_t netDistance, const int32_t netAngle,\n"
        "  const KobukiSensors_t sensors, const accelerometer_t accelAxes, const bool isSimulator,\n"
        "  int16_t *const pRightWheelSpeed, int16_t *const pLeftWheelSpeed) {\n"
        "    *pRightWheelSpeed = isSimulator ? 120 : 0; *pLeftWheelSpeed = 60;\n"
        "}\n");
    ControllerBuild b = mustBuild(src);
    ASSERT_TRUE(b.ok);
    EXPECT_TRUE(b.adapted);
    ASSERT_EQ(b.diagnostics.size(), 1u);
    const Diagnostic &d = b.diagnostics[0];
    EXPECT_EQ(d.severity, Severity::Note);
    EXPECT_EQ(d.file, src.string());
    EXPECT_EQ(d.line, 3);
    EXPECT_NE(d.message.find("7-parameter"), std::string::npos) << d.format();
    EXPECT_NE(d.hint.find("const int16_t maxWheelSpeed"), std::string::npos)
        << "the note should spell out the 8-parameter prototype: " << d.format();
    RunOutcome o = runIsolated(b, spec(1.0));
    discardBuild(b);
    ASSERT_EQ(o.end, RunEnd::Completed) << o.message;
    ASSERT_FALSE(o.rows.empty());
    EXPECT_EQ(o.rows.back().rightCmd_mm_s, 120) << "isSimulator (5th of 7) must be true and the right wheel first";
    EXPECT_EQ(o.rows.back().leftCmd_mm_s, 60);
}

TEST(Isolation, AFileWithoutTheControllerFunctionIsRejected)
{
    TempFolder dir;
    const fs::path src = dir.write("empty.c", "int helper(int x) { return x + 1; }\n");
    ControllerBuild b = buildController(src.string());
    discardBuild(b);
    ASSERT_FALSE(b.ok);
    ASSERT_FALSE(b.diagnostics.empty());
    EXPECT_NE(b.diagnostics[0].message.find("no definition of KobukiNavigationStatechart"),
              std::string::npos) << b.diagnostics[0].format();

    ControllerBuild missing = buildController((dir.path() / "nope.c").string());
    ASSERT_FALSE(missing.ok);
    EXPECT_NE(missing.diagnostics.at(0).message.find("not found"), std::string::npos);
}

TEST(Isolation, ConsoleOutputIsRateLimitedPerSimulatedSecondAndKeptUpToACrash)
{
    TempFolder dir;
    const fs::path src = dir.write(
        "chatty.c",
        "#include \"kobukiNavigationStatechart.h\"\n"
        "static int calls;\n"
        "void KobukiNavigationStatechart(const int16_t maxWheelSpeed, const int32_t netDistance,\n"
        "  const int32_t netAngle, const KobukiSensors_t sensors, const accelerometer_t accelAxes,\n"
        "  int16_t *const pRightWheelSpeed, int16_t *const pLeftWheelSpeed, const bool isSimulator) {\n"
        "    for (int i = 0; i < 10; ++i) printf(\"call %d line %d\\n\", calls, i);\n"
        "    fprintf(stderr, \"err %d\\n\", calls);\n"
        "    if (++calls == 40) { printf(\"last words\"); *(volatile int *)0 = 0; }\n"
        "    *pRightWheelSpeed = 0; *pLeftWheelSpeed = 0;\n"
        "}\n");
    ControllerBuild b = mustBuild(src);
    ASSERT_TRUE(b.ok);
    RunSpec s = spec(10.0);
    s.maxConsoleLinesPerSecond = 20;
    RunOutcome o = runIsolated(b, s);
    discardBuild(b);
    ASSERT_EQ(o.end, RunEnd::AbnormalTermination) << o.message;
    // 40 calls in 3.2 s: seconds 0, 1, 2 are full (20 lines each), second 3 has 3 calls = 33 lines.
    std::map<int, int> perSecond;
    for (const auto &l : o.console)
        perSecond[int(l.t_s)]++;
    EXPECT_EQ(perSecond[0], 20);
    EXPECT_EQ(perSecond[1], 20);
    EXPECT_EQ(perSecond[2], 20);
    EXPECT_EQ(perSecond[3], 21) << "20 lines plus the unterminated 'last words' before the crash";
    EXPECT_EQ(o.console.front().text, "call 0 line 0");
    EXPECT_EQ(o.console.back().text, "last words") << "text printed just before the crash is kept";
    EXPECT_EQ(o.droppedConsoleLines, uint64_t(40 * 11 - 80)) << "every line over the limit is counted";
    bool sawStderr = false;
    for (const auto &l : o.console)
        sawStderr |= l.text == "err 0";
    EXPECT_TRUE(sawStderr) << "stderr output should be captured too";
}

TEST(Isolation, AnInteractiveRunTicksOnDemandTakesButtonsAndNeverBlocks)
{
    ControllerBuild b = mustBuild(kSource / "resources/controllers/template.c");
    ASSERT_TRUE(b.ok);
    RunSpec s = spec(0.0);
    s.config.presses.clear();
    s.config.useWorldPresses = false;
    InteractiveRun run(b, s);
    std::string error;
    ASSERT_TRUE(run.start(&error)) << error;
    std::vector<TraceRow> rows = run.advance(10);
    run.setButton(0, true);
    run.advance(3);
    run.setButton(0, false);
    run.advance(20);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (rows.size() < 33 && std::chrono::steady_clock::now() < deadline) {
        auto more = run.poll();
        rows.insert(rows.end(), more.begin(), more.end());
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ASSERT_EQ(rows.size(), 33u) << "the worker should produce exactly the ticks asked for; "
                                << (run.ended() ? run.outcome().message : std::string("running"));
    for (size_t i = 0; i < rows.size(); ++i)
        ASSERT_EQ(rows[i].tick, uint32_t(i)) << "rows must arrive in order";
    // A button pressed after tick 9 shows in the next 20 ms packet, which the call of tick 11 reads.
    for (size_t i = 0; i < rows.size(); ++i) {
        EXPECT_EQ(bool(rows[i].sensors.buttons.B0), i >= 11 && i <= 13)
            << "B0 should be down in the packets of ticks 11..13 only (tick " << i << ")";
    }
    EXPECT_EQ(rows[32].leftCmd_mm_s, 100) << "after press and release the template drives";
    EXPECT_EQ(run.pendingTicks(), 0u);
    EXPECT_FALSE(run.ended());
    run.stop();
    EXPECT_TRUE(run.ended());
    EXPECT_EQ(run.outcome().end, RunEnd::Completed) << run.outcome().message;
    discardBuild(b);
}

TEST(Isolation, AnInteractiveRunReportsACrashAndAStuckControllerWithoutBlocking)
{
    ControllerBuild b = mustBuild(kFaults / "sleeps.c");
    ASSERT_TRUE(b.ok);
    InteractiveRun run(b, spec(0.0));
    ASSERT_TRUE(run.start(nullptr));
    const auto t0 = std::chrono::steady_clock::now();
    run.advance(1000);
    double longestCall_s = 0.0;
    while (!run.ended() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20)) {
        const auto c0 = std::chrono::steady_clock::now();
        run.advance(1);
        longestCall_s = std::max(longestCall_s,
                                 std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count());
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ASSERT_TRUE(run.ended()) << "a controller sleeping in a call must end the interactive run";
    EXPECT_LT(longestCall_s, 0.5) << "no InteractiveRun call may wait for the worker";
    EXPECT_EQ(run.outcome().fault, FaultKind::WallTimeout) << run.outcome().message;
    discardBuild(b);
}

TEST(Isolation, ConcurrentIsolatedRunsAreIndependentAndDeterministic)
{
    ControllerBuild b = mustBuild(kSource / "tests/fixtures/controllers/bump_turn.c");
    ASSERT_TRUE(b.ok);
    RunSpec s = spec(30.0);
    s.worldPath = (fs::path(resourcesDir()) / "worlds" / "obstacle-front.json").string();
    RunOutcome outcomes[3];
    std::vector<std::thread> threads;
    for (auto &o : outcomes)
        threads.emplace_back([&b, &s, &o] { o = runIsolated(b, s); });
    for (auto &t : threads)
        t.join();
    discardBuild(b);
    for (const auto &o : outcomes) {
        ASSERT_EQ(o.end, RunEnd::Completed) << o.message;
        EXPECT_EQ(o.rows.size(), 375u);
        EXPECT_EQ(traceHash(o.rows), traceHash(outcomes[0].rows))
            << "the same controller, world and seed must give the same trace in every worker";
    }
}

TEST(Isolation, AMissingWorkerIsAClearErrorNotACrash)
{
    ControllerBuild b = mustBuild(kSource / "resources/controllers/template.c");
    ASSERT_TRUE(b.ok);
    setenv("KS_WORKER", "/nonexistent/ks-sim-worker", 1);
    RunOutcome o = runIsolated(b, spec(1.0));
    unsetenv("KS_WORKER");
    discardBuild(b);
    EXPECT_EQ(o.end, RunEnd::WorkerError);
    EXPECT_NE(o.message.find("/nonexistent/ks-sim-worker"), std::string::npos) << o.message;
}

} // namespace
