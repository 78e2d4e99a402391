// A robot log replayed into a controller in ks-sim-worker (RunSpec::inputRows): identical for the
// same controller, diverging at the expected tick for an edited one, a crash reported, the IDE's
// InteractiveRun path, the replay speed, and `kobuki-studio replay LOG CHART.scxml` (the chart's generated C).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <sys/wait.h>

#include "ks/sim/isolation/isolated_run.h"
#include "ks/sim/robot_log.h"
#include "ks/sim/world.h"
#include "worker_test_util.h"

namespace fs = std::filesystem;
using namespace ks::sim;
using namespace ks::sim::test;

namespace {

/**
 * A robot log in memory made from a simulated run, as kobuki-robot would have written it: one
 * period record per tick with the row's inputs and outputs (a few "not called" periods first).
 */
std::vector<uint8_t> logOf(const std::vector<TraceRow> &rows)
{
    KsLogHeader h;
    ks_rlog_header_default(&h);
    h.run_id = 99;
    std::vector<uint8_t> bytes(KS_RLOG_HEADER_BYTES);
    ks_rlog_encode_header(&h, bytes.data(), bytes.size());
    uint32_t period = 0;
    auto add = [&](KsLogPeriod p) {
        p.period = period++;
        uint8_t rec[KS_RLOG_RECORD_BYTES];
        ks_rlog_encode_period(&p, rec);
        bytes.insert(bytes.end(), rec, rec + sizeof rec);
    };
    for (int i = 0; i < 3; ++i) {
        KsLogPeriod p{};
        p.t_us = uint64_t(i) * 80000;
        add(p);
    }
    for (const TraceRow &r : rows) {
        KsLogPeriod p{};
        p.flags = KS_RLOG_CALLED | KS_RLOG_FRESH;
        p.t_us = uint64_t(std::llround(r.t_s * 1e6)) + 240000;
        p.sensors = r.sensors;
        p.net_distance = r.netDistance;
        p.net_angle = r.netAngle;
        p.accel = r.accel;
        p.left_mm_s = r.leftCmd_mm_s;
        p.right_mm_s = r.rightCmd_mm_s;
        p.cmd_speed_mm_s = r.baseSpeed_mm_s;
        p.cmd_radius_mm = r.baseRadius_mm;
        p.faults = uint8_t(r.faults);
        add(p);
    }
    return bytes;
}

/** The template simulated for 30 s on a world with an obstacle (bumps), B0 at 1 s: the "robot's" run. */
std::vector<TraceRow> robotRun()
{
    ControllerBuild b = mustBuild(kTemplate);
    RunSpec spec;
    spec.worldPath = (fs::path(resourcesDir()) / "worlds" / "obstacle-front.json").string();
    spec.duration_s = 30.0;
    spec.config.presses = {PressDef{0, 1.0, 0.25}};
    RunOutcome o = runIsolated(b, spec);
    discardBuild(b);
    EXPECT_EQ(o.end, RunEnd::Completed) << o.message;
    return o.rows;
}

struct Replay {
    RobotLog log;
    std::shared_ptr<std::vector<TraceRow>> logged;
    RunOutcome outcome;
};

Replay replay(const std::vector<uint8_t> &bytes, const fs::path &controller)
{
    Replay r;
    std::string error;
    EXPECT_TRUE(parseRobotLog(bytes.data(), bytes.size(), &r.log, &error)) << error;
    r.logged = std::make_shared<std::vector<TraceRow>>(robotLogRows(r.log));
    ControllerBuild b = mustBuild(controller);
    r.outcome = runIsolated(b, robotLogReplaySpec(r.log, r.logged));
    discardBuild(b);
    return r;
}

} // namespace

TEST(LogReplay, TheSameControllerReproducesEveryLoggedOutput)
{
    const std::vector<TraceRow> run = robotRun();
    ASSERT_GT(run.size(), 300u);
    const Replay r = replay(logOf(run), kTemplate);
    ASSERT_EQ(r.logged->size(), run.size()) << "the 3 periods without a call are not replayed";
    EXPECT_EQ(r.outcome.end, RunEnd::Completed) << r.outcome.message;
    ASSERT_EQ(r.outcome.rows.size(), run.size()) << "the replay ends after the last logged call";
    EXPECT_EQ(firstDivergence(*r.logged, r.outcome.rows), std::nullopt);
    for (size_t i = 0; i < run.size(); ++i) {
        ASSERT_EQ(r.outcome.rows[i].state, run[i].state) << "tick " << i << ": the replay's state differs";
        ASSERT_EQ(r.outcome.rows[i].sensors.LeftWheelEncoder, run[i].sensors.LeftWheelEncoder);
    }
    EXPECT_NEAR(r.outcome.rows.back().t_s, run.back().t_s + 0.24, 1e-6) << "rows carry the robot's time";
    bool bumped = false;
    for (const TraceRow &row : r.outcome.rows)
        bumped |= (row.events & kEventBump) != 0;
    EXPECT_TRUE(bumped) << "the logged bumps reach the controller (and the row events)";
    ASSERT_FALSE(r.outcome.variableNames.empty()) << "the controller's statics are reported in a replay too";
}

TEST(LogReplay, AnEditedControllerDivergesAtTheFirstTickItsChangeMatters)
{
    const std::vector<TraceRow> run = robotRun();
    TempFolder dir;
    const fs::path edited = dir.write("kobukiNavigationStatechart.c",
                                      templateWith("#define SIDE_LENGTH_MM 250", "#define SIDE_LENGTH_MM 200"));

    const Replay r = replay(logOf(run), edited);
    // Expected from the inputs alone: Play is released at tick `rel` (DRIVE starts there with
    // distanceAtManeuverStart = netDistance); the edit turns at the first tick 200 mm later.
    size_t rel = 0;
    bool down = false;
    for (size_t i = 0; i < run.size() && rel == 0; ++i) {
        if (run[i].sensors.buttons.B0)
            down = true;
        else if (down)
            rel = i;
    }
    ASSERT_GT(rel, 0u);
    size_t expected = 0;
    for (size_t i = rel + 1; i < run.size() && expected == 0; ++i)
        if (std::abs(run[i].netDistance - run[rel].netDistance) >= 200)
            expected = i;
    ASSERT_GT(expected, rel);
    const std::optional<size_t> div = firstDivergence(*r.logged, r.outcome.rows);
    ASSERT_TRUE(div.has_value()) << "a 200 mm side must not give the 250 mm side's outputs";
    EXPECT_EQ(*div, expected);
    EXPECT_EQ(r.outcome.rows[*div].rightCmd_mm_s, -100) << "the edited controller turns there";
    EXPECT_EQ((*r.logged)[*div].rightCmd_mm_s, 100) << "while the robot still drove";
}

TEST(LogReplay, AControllerThatCrashesInTheReplayEndsAbnormallyAtThatTick)
{
    const std::vector<TraceRow> run = robotRun();
    TempFolder dir;
    const fs::path crash = dir.write("kobukiNavigationStatechart.c", R"(
#include "kobukiNavigationStatechart.h"
void KobukiNavigationStatechart(const int16_t maxWheelSpeed, const int32_t netDistance,
    const int32_t netAngle, const KobukiSensors_t sensors, const accelerometer_t accelAxes,
    int16_t *const pRightWheelSpeed, int16_t *const pLeftWheelSpeed, const bool isSimulator)
{
    static int calls = 0;
    *pLeftWheelSpeed = 0;
    *pRightWheelSpeed = 0;
    if (++calls == 40 && !isSimulator)
        *(volatile int *)0 = 1;
}
)");
    const Replay r = replay(logOf(run), crash);
    EXPECT_EQ(r.outcome.end, RunEnd::AbnormalTermination);
    EXPECT_NE(r.outcome.message.find("SIGSEGV"), std::string::npos) << r.outcome.message;
    EXPECT_EQ(r.outcome.rows.size(), 39u) << "isSimulator is the log's (false): the crash comes at call 40";
    // It writes zeros, so it already differs where the logged template drove; at the latest at the crash.
    const std::optional<size_t> div = firstDivergence(*r.logged, r.outcome.rows);
    ASSERT_TRUE(div.has_value());
    EXPECT_LE(*div, 39u);
}

TEST(LogReplay, AnInteractiveRunStepsThroughALogLikeASimulation)
{
    const std::vector<TraceRow> run = robotRun();
    const std::vector<uint8_t> bytes = logOf(run);
    RobotLog log;
    std::string error;
    ASSERT_TRUE(parseRobotLog(bytes.data(), bytes.size(), &log, &error)) << error;
    auto logged = std::make_shared<std::vector<TraceRow>>(robotLogRows(log));
    ControllerBuild b = mustBuild(kTemplate);
    InteractiveRun ir(b, robotLogReplaySpec(log, logged));
    ASSERT_TRUE(ir.start(&error)) << error;
    std::vector<TraceRow> rows = ir.advance(10);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (rows.size() < 10 && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        auto more = ir.poll();
        rows.insert(rows.end(), more.begin(), more.end());
    }
    ASSERT_EQ(rows.size(), 10u);
    ir.setButton(0, true);   // ignored: the buttons are in the log
    auto more = ir.advance(uint32_t(logged->size()));
    rows.insert(rows.end(), more.begin(), more.end());
    while (!ir.ended() && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        more = ir.poll();
        rows.insert(rows.end(), more.begin(), more.end());
    }
    more = ir.poll();
    rows.insert(rows.end(), more.begin(), more.end());
    ASSERT_TRUE(ir.ended()) << "the interactive replay ends after the log's last call";
    EXPECT_EQ(rows.size(), logged->size());
    EXPECT_EQ(firstDivergence(*logged, rows), std::nullopt);
    discardBuild(b);
}

TEST(LogReplay, ReplaySpeedOfATenMinuteLog)
{
    // 7,500 calls (10 minutes at 80 ms): the rows of a 30 s run repeated with growing time.
    const std::vector<TraceRow> run = robotRun();
    std::vector<TraceRow> longRun;
    for (size_t i = 0; longRun.size() < 7500; ++i) {
        TraceRow r = run[i % run.size()];
        r.t_s = double(longRun.size()) * 0.08;
        longRun.push_back(r);
    }
    const std::vector<uint8_t> bytes = logOf(longRun);
    const auto t0 = std::chrono::steady_clock::now();
    const Replay r = replay(bytes, kTemplate);
    const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_EQ(r.outcome.rows.size(), 7500u) << r.outcome.message;
    std::printf("[ figures  ] replay of a 10-minute log (7500 calls, %zu bytes): worker %.3f s "
                "(%.0f ticks/s, %.0fx real time); with parse + compile %.2f s\n", bytes.size(),
                r.outcome.wall_s, 7500 / r.outcome.wall_s, 600.0 / r.outcome.wall_s, total);
}

namespace {

/** Runs `kobuki-studio ARGS` (stdout and stderr to one file) and returns its exit code and output. */
int studio(const std::string &args, const fs::path &outFile, std::string *out)
{
    const std::string cmd = std::string("'") + KS_TEST_STUDIO_BIN + "' " + args + " >'" + outFile.string() + "' 2>&1";
    const int rc = std::system(cmd.c_str());
    *out = readText(outFile);
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

} // namespace

TEST(LogReplay, TheCliReplaysALogIntoAStatechartThroughItsGeneratedC)
{
    // The robot ran the hand-written template; the course's chart of the same controller must
    // reproduce its every output, and the chart with a 200 mm side must diverge (exit 1).
    const std::vector<TraceRow> run = robotRun();
    TempFolder dir;
    const std::vector<uint8_t> bytes = logOf(run);
    const fs::path log = dir.path() / "robot.kslog";
    std::ofstream(log, std::ios::binary).write(reinterpret_cast<const char *>(bytes.data()), std::streamsize(bytes.size()));
    const fs::path chart = kSource / "resources/charts/template.scxml";
    std::string out;
    int rc = studio("replay '" + log.string() + "' '" + chart.string() + "'", dir.path() / "out1.txt", &out);
    EXPECT_EQ(rc, 0) << out;
    EXPECT_NE(out.find("identical"), std::string::npos) << out;

    const std::string text = readText(chart);
    const std::string from = "<data id=\"SIDE_LENGTH_MM\" expr=\"250\"";
    ASSERT_NE(text.find(from), std::string::npos) << "the template chart's side constant moved";
    const fs::path edited = dir.write("edited/template.scxml", replaced(text, from, "<data id=\"SIDE_LENGTH_MM\" expr=\"200\""));
    rc = studio("replay '" + log.string() + "' '" + edited.string() + "'", dir.path() / "out2.txt", &out);
    EXPECT_EQ(rc, 1) << "the edited chart must diverge:\n" << out;
    EXPECT_NE(out.find("diverged at tick"), std::string::npos) << out;

    // A chart with an error is refused with its file:line, exit 2.
    const fs::path broken = dir.write("broken/broken.scxml",
                                      "<scxml xmlns=\"http://www.w3.org/2005/07/scxml\" initial=\"A\">\n"
                                      "  <state id=\"A\">\n    <transition target=\"GONE\"/>\n  </state>\n</scxml>\n");
    rc = studio("replay '" + log.string() + "' '" + broken.string() + "'", dir.path() / "out3.txt", &out);
    EXPECT_EQ(rc, 2) << out;
    EXPECT_NE(out.find("broken.scxml:3"), std::string::npos) << "the refusal names the chart's line:\n" << out;
}
