// The worker's debugging services: controller variables per row, hot swap, exact replay, early --break.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "ks/sim/debug/isolated_replay.h"
#include "ks/sim/debug/session.h"
#include "ks/sim/debug/state_probe.h"
#include "ks/sim/debug/worker_source.h"
#include "ks/sim/isolation/isolated_run.h"
#include "ks/sim/world.h"
#include "worker_test_util.h"

namespace fs = std::filesystem;
using namespace ks::sim;
using ks::sim::debug::InputEvent;
using namespace ks::sim::test;

namespace {

constexpr int kDrive = 4, kTurn = 5;   // template.c's robotState_t

/** The template as the "old" build and an edited copy (`from` replaced by `to`) as the "new" one. */
struct EditedBuilds {
    ControllerBuild before, after;
    EditedBuilds(const TempFolder &dir, const std::string &from, const std::string &to)
        : before(mustBuild(dir.write("old/controller.c", readText(kTemplate)))),
          after(mustBuild(dir.write("new/controller.c", templateWith(from, to))))
    {
    }
    ~EditedBuilds()
    {
        discardBuild(before);
        discardBuild(after);
    }
    bool ok() const { return before.ok && after.ok; }
};

/** An interactive spec on the empty world without scripted presses (buttons come from the test). */
RunSpec interactiveSpec()
{
    RunSpec s;
    s.worldPath = (fs::path(resourcesDir()) / "worlds" / "empty.json").string();
    s.duration_s = 0.0;
    s.config.useWorldPresses = false;
    return s;
}

/** Every row (and its variables) an InteractiveRun returns, from whichever call returned it. */
struct Rows {
    std::vector<TraceRow> rows;
    std::vector<RowVariables> values;
    void add(std::vector<TraceRow> more, std::vector<RowVariables> &v)
    {
        EXPECT_EQ(v.size(), more.size()) << "every returned row comes with its variables";
        v.resize(more.size());
        rows.insert(rows.end(), more.begin(), more.end());
        values.insert(values.end(), v.begin(), v.end());
    }
    void advance(InteractiveRun &run, uint32_t ticks)
    {
        std::vector<RowVariables> v;
        add(run.advance(ticks, &v), v);
    }
    /** Asks for ticks up to `total`, then polls until they arrived or 20 s passed. */
    void runTo(InteractiveRun &run, size_t total)
    {
        if (run.ticksRequested() < total)
            advance(run, uint32_t(total - run.ticksRequested()));
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
        std::vector<RowVariables> v;
        while (rows.size() < total && std::chrono::steady_clock::now() < deadline && !run.ended()) {
            add(run.poll(&v), v);
            std::this_thread::sleep_for(std::chrono::microseconds(300));
        }
        add(run.poll(&v), v);
    }
};

/** Presses and releases B0 (Play) through `run`, recording the inputs as the GUI would. */
void press(InteractiveRun &run, Rows &out, debug::Recording *recording, uint32_t atTick, uint32_t heldTicks)
{
    out.advance(run, uint32_t(atTick - run.ticksRequested()));
    recording->inputs.push_back(debug::inputAt(run, 0, true));
    run.setButton(0, true);
    out.advance(run, heldTicks);
    recording->inputs.push_back(debug::inputAt(run, 0, false));
    run.setButton(0, false);
}

int column(const std::vector<std::string> &names, const std::string &name)
{
    auto it = std::find(names.begin(), names.end(), name);
    return it == names.end() ? -1 : int(it - names.begin());
}

/** The rows are the same tick for tick in every field the simulator writes. */
::testing::AssertionResult sameRows(const std::vector<TraceRow> &a, const std::vector<TraceRow> &b, size_t count)
{
    if (a.size() < count || b.size() < count)
        return ::testing::AssertionFailure() << "only " << a.size() << " and " << b.size() << " rows, wanted " << count;
    for (size_t i = 0; i < count; ++i) {
        const TraceRow &x = a[i], &y = b[i];
        if (x.tick != y.tick || x.t_s != y.t_s || x.pose.x_m != y.pose.x_m || x.pose.y_m != y.pose.y_m ||
            x.pose.yaw_rad != y.pose.yaw_rad || x.netDistance != y.netDistance || x.netAngle != y.netAngle ||
            x.leftCmd_mm_s != y.leftCmd_mm_s || x.rightCmd_mm_s != y.rightCmd_mm_s || x.state != y.state ||
            x.sensors.buttons.B0 != y.sensors.buttons.B0 || x.sensors.LeftWheelEncoder != y.sensors.LeftWheelEncoder ||
            x.events != y.events)
            return ::testing::AssertionFailure() << "row " << i << " differs: x " << x.pose.x_m << " vs "
                                                 << y.pose.x_m << ", state " << x.state << " vs " << y.state;
    }
    std::vector<TraceRow> ha(a.begin(), a.begin() + long(count)), hb(b.begin(), b.begin() + long(count));
    if (traceHash(ha) != traceHash(hb))
        return ::testing::AssertionFailure() << "the trace hashes of the first " << count << " rows differ";
    return ::testing::AssertionSuccess();
}

// ---- 1. controller variables per row ------------------------------------------------------

TEST(WorkerVariables, TheTemplatesStaticsArriveWithEveryRowAndFollowItsTransitions)
{
    ControllerBuild b = mustBuild(kTemplate);
    ASSERT_TRUE(b.ok);
    InteractiveRun run(b, interactiveSpec());
    ASSERT_TRUE(run.start(nullptr));
    debug::Recording rec;
    Rows got;
    press(run, got, &rec, 10, 3);
    got.runTo(run, 120);
    const std::vector<TraceRow> &rows = got.rows;
    const std::vector<RowVariables> &values = got.values;
    ASSERT_EQ(rows.size(), 120u) << (run.ended() ? run.outcome().message : "still running");
    ASSERT_EQ(values.size(), rows.size()) << "every row should come with its variables";
    const std::vector<std::string> names = run.variableNames();
    const int distance = column(names, "distanceAtManeuverStart");
    const int angle = column(names, "angleAtManeuverStart");
    const int history = column(names, "unpausedState");
    ASSERT_GE(distance, 0) << "the template's static distanceAtManeuverStart should be reported";
    ASSERT_GE(angle, 0) << "the template's static angleAtManeuverStart should be reported";
    ASSERT_GE(history, 0) << "the template's static unpausedState should be reported";
    EXPECT_EQ(column(names, "state"), -1) << "the state is TraceRow::state, not a variable column";
    int transitions = 0;
    for (size_t i = 1; i < rows.size(); ++i) {
        ASSERT_EQ(values[i].size(), names.size());
        if (rows[i - 1].state == kDrive && rows[i].state == kTurn) {
            ++transitions;
            EXPECT_EQ(values[i][size_t(distance)], rows[i].netDistance)
                << "at the DRIVE->TURN transition of tick " << i
                << " the template stores netDistance in distanceAtManeuverStart";
            EXPECT_EQ(values[i][size_t(angle)], rows[i].netAngle);
        }
        EXPECT_EQ(values[i][size_t(history)], kDrive) << "unpausedState stays DRIVE without a pause (tick " << i << ")";
    }
    EXPECT_GE(transitions, 1) << "the template should turn at least once within 120 ticks";
    discardBuild(b);
}

TEST(WorkerVariables, ABatchRunReportsTheSameValuesAndNamedVariablesOnly)
{
    ControllerBuild b = mustBuild(kTemplate);
    ASSERT_TRUE(b.ok);
    RunSpec s = interactiveSpec();
    s.duration_s = 10.0;
    s.config.presses = {PressDef{0, 1.0, 0.25}};
    RunOutcome all = runIsolated(b, s);
    ASSERT_EQ(all.end, RunEnd::Completed) << all.message;
    ASSERT_EQ(all.variables.size(), all.rows.size()) << "a batch run gives one value vector per row";
    const int distance = column(all.variableNames, "distanceAtManeuverStart");
    ASSERT_GE(distance, 0);
    EXPECT_NE(all.variables.back()[size_t(distance)], 0.0) << "after several sides the stored distance is not 0";

    s.variables = {"angleAtManeuverStart", "noSuchVariable"};
    RunOutcome named = runIsolated(b, s);
    ASSERT_EQ(named.variableNames, s.variables) << "only the requested variables are reported, in order";
    ASSERT_EQ(named.variables.size(), named.rows.size());
    const int angle = column(all.variableNames, "angleAtManeuverStart");
    for (size_t i = 0; i < named.rows.size(); ++i) {
        EXPECT_EQ(named.variables[i][0], all.variables[i][size_t(angle)]) << "tick " << i;
        EXPECT_TRUE(std::isnan(named.variables[i][1])) << "a variable the controller lacks reads NaN";
    }

    s.reportVariables = false;
    RunOutcome none = runIsolated(b, s);
    EXPECT_TRUE(none.variables.empty() && none.variableNames.empty());
    EXPECT_EQ(traceHash(none.rows), traceHash(named.rows)) << "reporting variables must not change the run";
    discardBuild(b);
}

TEST(WorkerVariables, AChartsGeneratedCodeReportsItsChartVariables)
{
    // The golden codegen output of the bundled template chart, as `run chart.scxml` compiles it.
    TempFolder dir;
    const fs::path c = dir.write("chart/template.c", readText(kSource / "tests/editor/golden/template.c"));
    ControllerBuild b = mustBuild(c);
    ASSERT_TRUE(b.ok);
    RunSpec s = interactiveSpec();
    s.duration_s = 5.0;
    s.config.presses = {PressDef{0, 1.0, 0.25}};
    RunOutcome o = runIsolated(b, s);
    ASSERT_EQ(o.end, RunEnd::Completed) << o.message;
    for (const char *name : {"distanceAtManeuverStart", "angleAtManeuverStart", "unpausedState"})
        EXPECT_GE(column(o.variableNames, name), 0) << "the chart variable " << name << " should be reported";
    EXPECT_EQ(o.variables.size(), o.rows.size());
    discardBuild(b);
}

// ---- 2. hot swap ----------------------------------------------------------------------------

struct SwapRun : Rows {
    SwapResult swap;
};

/** Template run: Play at tick 10, then `swapIn` (if any) after `swapAfter` ticks, 160 ticks in all. */
SwapRun runWithSwap(const ControllerBuild &first, const ControllerBuild *swapIn, uint32_t swapAfter)
{
    SwapRun r;
    InteractiveRun run(first, interactiveSpec());
    EXPECT_TRUE(run.start(nullptr));
    debug::Recording rec;
    press(run, r, &rec, 10, 3);
    if (swapIn) {
        r.advance(run, uint32_t(swapAfter - run.ticksRequested()));
        std::string report;
        EXPECT_TRUE(run.swapController(*swapIn, &report, &r.swap)) << report;
    }
    r.runTo(run, 160);
    EXPECT_EQ(r.rows.size(), 160u) << (run.ended() ? run.outcome().message : "still running");
    return r;
}

TEST(HotSwap, AnEditedGuardTakesOverFromTheNextTickWithTheStateCarried)
{
    TempFolder dir;
    EditedBuilds builds(dir, "#define SIDE_LENGTH_MM 250", "#define SIDE_LENGTH_MM 500");
    ASSERT_TRUE(builds.ok());
    const ControllerBuild &oldBuild = builds.before, &newBuild = builds.after;
    const uint32_t k = 30;   // driving the first side (Play released at tick 13)
    const SwapRun original = runWithSwap(oldBuild, nullptr, 0);
    const SwapRun swapped = runWithSwap(oldBuild, &newBuild, k + 1);
    ASSERT_EQ(original.rows.size(), 160u);
    ASSERT_EQ(swapped.rows.size(), 160u);
    ASSERT_EQ(original.rows[k].state, kDrive) << "the fixture should be driving at the swap tick";

    EXPECT_EQ(swapped.swap.atTick, k + 1) << "the new controller runs from the tick after the last one asked for";
    for (const char *name : {"state", "unpausedState", "distanceAtManeuverStart", "angleAtManeuverStart"})
        EXPECT_NE(std::find(swapped.swap.carried.begin(), swapped.swap.carried.end(), name), swapped.swap.carried.end())
            << name << " should be carried into the new controller";
    EXPECT_TRUE(sameRows(original.rows, swapped.rows, k + 1)) << "the past does not change";
    EXPECT_EQ(swapped.rows[k + 1].state, kDrive)
        << "the carried state keeps the robot driving (a fresh module would wait for Play)";
    EXPECT_EQ(swapped.rows[k + 1].leftCmd_mm_s, 100);

    // The old code turns after 250 mm, the new one only after 500 mm.
    size_t firstTurn = 0;
    for (size_t i = k; i < original.rows.size() && !firstTurn; ++i)
        if (original.rows[i].state == kTurn)
            firstTurn = i;
    ASSERT_GT(firstTurn, k) << "the original run should turn after the swap tick";
    EXPECT_EQ(swapped.rows[firstTurn].state, kDrive)
        << "at tick " << firstTurn << " the edited guard (500 mm) should still be driving";
    size_t newTurn = 0;
    for (size_t i = firstTurn; i < swapped.rows.size() && !newTurn; ++i)
        if (swapped.rows[i].state == kTurn)
            newTurn = i;
    ASSERT_GT(newTurn, firstTurn) << "the edited controller should turn later";
    EXPECT_GE(swapped.rows[newTurn].netDistance - swapped.rows[14].netDistance, 490)
        << "the first side of the edited controller should be 500 mm long";
    std::printf("[ figures ] swap latency incl. 18 pending ticks %.2f ms\n", swapped.swap.latency_s * 1000.0);
}

TEST(HotSwap, SwappingInTheIdenticalBuildReproducesTheOriginalTraceExactly)
{
    ControllerBuild b = mustBuild(kTemplate);
    ASSERT_TRUE(b.ok);
    const SwapRun original = runWithSwap(b, nullptr, 0);
    const SwapRun swapped = runWithSwap(b, &b, 40);
    EXPECT_TRUE(swapped.swap.ok) << swapped.swap.message;
    EXPECT_TRUE(swapped.swap.notCarried.empty()) << "every variable of the same build has a twin";
    EXPECT_TRUE(sameRows(original.rows, swapped.rows, 160)) << "the identical code continues the same run";
    for (size_t i = 0; i < original.values.size() && i < swapped.values.size(); ++i)
        ASSERT_EQ(original.values[i], swapped.values[i]) << "variables differ at tick " << i;
    discardBuild(b);
}

TEST(HotSwap, ABrokenOrChangedSwapIsReportedAndTheOldControllerKeepsRunning)
{
    TempFolder dir;
    ControllerBuild oldBuild = mustBuild(dir.write("old/controller.c", readText(kTemplate)));
    ControllerBuild newBuild = mustBuild(dir.write(
        "new/controller.c", replaced(templateWith("static int32_t angleAtManeuverStart = 0;",
                                                  "static int64_t angleAtManeuverStart = 0;"),
                                     "#define TURN_ANGLE_DEG 90", "#define TURN_ANGLE_DEG 90\nint turns = 0;")));
    ASSERT_TRUE(oldBuild.ok && newBuild.ok);
    InteractiveRun run(oldBuild, interactiveSpec());
    ASSERT_TRUE(run.start(nullptr));
    Rows got;
    got.runTo(run, 5);   // nothing pending: the swap's latency is the worker's own
    ControllerBuild missing = oldBuild;
    missing.modulePath = "/nonexistent/controller.so";
    std::string report;
    EXPECT_FALSE(run.swapController(missing, &report));
    EXPECT_NE(report.find("cannot load the new controller"), std::string::npos) << report;
    SwapResult r;
    ASSERT_TRUE(run.swapController(newBuild, &report, &r)) << report;
    std::printf("[ figures ] swap latency with no ticks pending %.2f ms\n", r.latency_s * 1000.0);
    EXPECT_EQ(r.atTick, 5u);
    EXPECT_NE(report.find("angleAtManeuverStart: size changed (4 -> 8 bytes"), std::string::npos) << report;
    EXPECT_NE(report.find("turns: new variable"), std::string::npos) << report;
    got.runTo(run, 10);
    const std::vector<TraceRow> &rows = got.rows;
    const std::vector<RowVariables> &values = got.values;
    ASSERT_EQ(rows.size(), 10u);
    const std::vector<std::string> names = run.variableNames();
    EXPECT_GE(column(names, "turns"), 0) << "a new static becomes a new column";
    EXPECT_LT(values[0].size(), names.size()) << "rows before the swap have fewer columns";
    EXPECT_EQ(values[9].size(), names.size());
    discardBuild(oldBuild);
    discardBuild(newBuild);
}

// ---- 3. exact replay ------------------------------------------------------------------------

TEST(IsolatedReplay, ReplayingTheInputsReproducesEveryRowBitForBitUpToAnyTick)
{
    ControllerBuild b = mustBuild(kTemplate);
    ASSERT_TRUE(b.ok);
    debug::Recording rec;
    Diagnostics diagnostics;
    rec.world = *loadWorld(interactiveSpec().worldPath, diagnostics);
    rec.config = interactiveSpec().config;
    Rows got;
    {
        InteractiveRun run(b, debug::replaySpec(rec));
        ASSERT_TRUE(run.start(nullptr));
        press(run, got, &rec, 10, 3);    // Play
        press(run, got, &rec, 70, 4);    // pause mid-run ...
        press(run, got, &rec, 90, 2);    // ... and resume
        got.runTo(run, 150);
        ASSERT_EQ(got.rows.size(), 150u);
    }
    const std::vector<TraceRow> &rows = got.rows;
    const std::vector<RowVariables> &values = got.values;
    ASSERT_EQ(rec.inputs.size(), 6u);
    EXPECT_EQ(rec.inputs[2], (InputEvent{70, 0, true}));
    for (uint32_t k : {5u, 11u, 72u, 149u}) {
        InteractiveRun replay(b, debug::replaySpec(rec));
        const debug::ReplayResult r = debug::replayIsolated(replay, rec, k);
        ASSERT_TRUE(r.ok) << r.error;
        ASSERT_EQ(r.rows.size(), size_t(k) + 1);
        EXPECT_TRUE(sameRows(rows, r.rows, k + 1)) << "replay through tick " << k;
        for (size_t i = 0; i <= k; ++i)
            ASSERT_EQ(r.values[i], values[i]) << "variables differ at tick " << i << " (replay through " << k << ")";
        EXPECT_FALSE(replay.ended()) << "the replayed run stays alive, ready to continue";
    }
    discardBuild(b);
}

TEST(IsolatedReplay, RewindReplayAndSwapContinuesWithTheEditedCodeFromThatTick)
{
    // The GUI's "scrub back, edit the guard, continue from here".
    TempFolder dir;
    EditedBuilds builds(dir, "#define TURN_ANGLE_DEG 90", "#define TURN_ANGLE_DEG 180");
    ASSERT_TRUE(builds.ok());
    const ControllerBuild &oldBuild = builds.before, &newBuild = builds.after;
    debug::Recording rec;
    Diagnostics diagnostics;
    rec.world = *loadWorld(interactiveSpec().worldPath, diagnostics);
    rec.config = interactiveSpec().config;
    Rows got;
    {
        InteractiveRun run(oldBuild, debug::replaySpec(rec));
        ASSERT_TRUE(run.start(nullptr));
        press(run, got, &rec, 10, 3);
        got.runTo(run, 160);
        ASSERT_EQ(got.rows.size(), 160u);
    }
    const std::vector<TraceRow> &rows = got.rows;
    size_t turnStart = 0;
    for (size_t i = 1; i < rows.size() && !turnStart; ++i)
        if (rows[i].state == kTurn && rows[i - 1].state == kDrive)
            turnStart = i;
    ASSERT_GT(turnStart, 0u) << "the template should start a turn";
    const uint32_t k = uint32_t(turnStart + 2);   // mid-turn
    InteractiveRun again(oldBuild, debug::replaySpec(rec));
    const debug::ReplayResult replayed = debug::replayIsolated(again, rec, k);
    ASSERT_TRUE(replayed.ok) << replayed.error;
    std::string report;
    ASSERT_TRUE(again.swapController(newBuild, &report)) << report;
    Rows continued;
    continued.rows = replayed.rows;
    continued.values = replayed.values;
    continued.runTo(again, 160);
    const std::vector<TraceRow> &after = continued.rows;
    ASSERT_EQ(after.size(), 160u);
    EXPECT_TRUE(sameRows(rows, after, k + 1));
    size_t oldEnd = 0, newEnd = 0;
    for (size_t i = k; i < 160 && !oldEnd; ++i)
        if (rows[i].state == kDrive)
            oldEnd = i;
    for (size_t i = k; i < 160 && !newEnd; ++i)
        if (after[i].state == kDrive)
            newEnd = i;
    ASSERT_GT(oldEnd, 0u);
    EXPECT_EQ(after[k + 1].state, kTurn) << "the turn in progress goes on with the carried state";
    EXPECT_TRUE(newEnd == 0 || newEnd > oldEnd + 5)
        << "the edited guard (180 deg) should turn for longer: old turn ended at tick " << oldEnd
        << ", new at " << newEnd;
}

// ---- 4. --break stops the worker early ------------------------------------------------------

TEST(IsolatedBreak, ABreakAtTwoSecondsOfATenMinuteRunSimulatesOnlyAFewSeconds)
{
    ControllerBuild b = mustBuild(kTemplate);
    ASSERT_TRUE(b.ok);
    RunSpec s = interactiveSpec();
    s.duration_s = 600.0;
    s.config.presses = {PressDef{0, 1.0, 0.25}};
    debug::ExprError error;
    const auto expr = debug::Expr::compile("t >= 2", {}, &error);
    ASSERT_TRUE(expr) << error.message;
    const debug::IsolatedBreak hit = debug::runIsolatedUntilBreak(b, s, *expr, 64);
    ASSERT_TRUE(hit.stop.hit) << hit.outcome.message;
    EXPECT_GE(hit.stop.row.t_s, 2.0);
    EXPECT_LT(hit.stop.row.t_s, 2.1);
    EXPECT_EQ(hit.rows.size(), size_t(hit.stop.row.tick) + 1);
    const uint64_t fullRun = uint64_t(600.0 / controlPeriod(s.config.profile));
    EXPECT_LE(hit.ticksSimulated, uint64_t(hit.stop.row.tick) + 1 + 2 * 64)
        << "the worker should stop within two chunks of the hit, not run all " << fullRun << " ticks";
    EXPECT_EQ(hit.outcome.end, RunEnd::StoppedAtBreak);

    const auto never = debug::Expr::compile("sensors.cliffLeft", {}, &error);
    s.duration_s = 10.0;
    const debug::IsolatedBreak missed = debug::runIsolatedUntilBreak(b, s, *never, 64);
    EXPECT_FALSE(missed.stop.hit);
    EXPECT_EQ(missed.outcome.end, RunEnd::Completed) << missed.outcome.message;
    EXPECT_EQ(missed.stop.rowsSeen, 125u) << "a break that never holds sees the whole run";
    discardBuild(b);
}

// ---- DebugSession on a worker --------------------------------------------------------------

TEST(WorkerSource, ADebugSessionStopsStepsRewindsAndSwapsWithTheControllerInAWorker)
{
    TempFolder dir;
    EditedBuilds builds(dir, "#define SIDE_LENGTH_MM 250", "#define SIDE_LENGTH_MM 500");
    ASSERT_TRUE(builds.ok());
    const ControllerBuild &oldBuild = builds.before, &newBuild = builds.after;
    std::string why;
    debug::ExprOptions options;
    options.stateNames = {"INITIAL", "PAUSE_WAIT_BUTTON_RELEASE", "UNPAUSE_WAIT_BUTTON_PRESS",
                          "UNPAUSE_WAIT_BUTTON_RELEASE", "DRIVE", "TURN"};
    options.variables = debug::declaredVariables(oldBuild.sourcePath, oldBuild.modulePath, &why);
    ASSERT_FALSE(options.variables.empty()) << why;
    RunSpec base = interactiveSpec();
    for (const auto &v : options.variables)
        base.variables.push_back(v.name);

    debug::Recording rec;
    Diagnostics diagnostics;
    rec.world = *loadWorld(base.worldPath, diagnostics);
    rec.config = base.config;
    rec.addInput(10, 0, true);
    rec.addInput(13, 0, false);
    int sources = 0;
    debug::DebugSession session(rec, [&](const debug::Recording &r) {
        ++sources;
        return std::make_unique<debug::WorkerSource>(oldBuild, debug::replaySpec(r, base));
    }, options);
    debug::ExprError error;
    const int turnStarts = session.breakpoints().addCondition("state == TURN && angleAtManeuverStart == netAngle", &error);
    ASSERT_GT(turnStarts, 0) << error.message;
    const auto hits = session.run(500);
    ASSERT_EQ(hits.size(), 1u) << "the session should stop where the first turn starts";
    const uint32_t hitTick = session.rows().back().tick;
    EXPECT_EQ(session.rows().back().state, kTurn);
    EXPECT_EQ(session.rows()[hitTick - 1].state, kDrive);
    ASSERT_EQ(session.variables().size(), options.variables.size()) << "variables come from the worker";

    const auto t0 = std::chrono::steady_clock::now();
    session.step();
    EXPECT_EQ(session.nextTick(), hitTick + 2) << "step runs exactly one tick";
    for (int n = 0; n < 19; ++n)
        session.step();
    std::printf("[ figures ] WorkerSource: %.1f us per step (one round trip each)\n",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() * 1e6 / 20);

    const auto r0 = std::chrono::steady_clock::now();
    session.rewindTo(hitTick + 20);
    std::printf("[ figures ] WorkerSource: rewind through %u ticks (fresh worker + replay) %.1f ms\n", hitTick + 20,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count() * 1e3);
    // Rewind 10 ticks before the turn, swap in the edited code, go on: no turn at the old tick.
    const uint32_t k = hitTick - 10;
    std::string report;
    ASSERT_TRUE(session.rewindTo(k, [&](debug::TickSource &source) {
        EXPECT_TRUE(static_cast<debug::WorkerSource &>(source).swapController(newBuild, &report)) << report;
    }));
    EXPECT_EQ(sources, 3) << "each rewind starts a fresh worker";
    EXPECT_EQ(session.nextTick(), k + 1);
    session.breakpoints().setEnabled(turnStarts, false);
    session.run(hitTick + 5 - session.nextTick());
    EXPECT_EQ(session.rows()[hitTick].state, kDrive) << "the edited guard keeps driving where the old code turned";
    EXPECT_NE(report.find("carried: state"), std::string::npos) << report;
}

} // namespace
