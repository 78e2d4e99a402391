// Scripted scenario: the real template controller on the fake Kobuki, every breakpoint kind at once.
#include "ks/sim/debug/breakpoints.h"
#include "ks/sim/debug/recording.h"
#include "ks/sim/debug/state_probe.h"

#include "controller_fixture.h"
#include "fake_kobuki.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace ks::sim;
using namespace ks::sim::debug;

TEST(Scenario, EachBreakpointKindHitsAtTheExpectedTick)
{
    std::string log;
    const std::string so = ks::test::buildModule(ks::test::templateSourcePath(), "-O1", &log);
    ASSERT_FALSE(so.empty()) << log;
    std::string error;
    auto module = ControllerModule::load(so, &error);
    ASSERT_TRUE(module) << error;
    Diagnostics diags;
    auto probe = StateProbe::attach(ks::test::templateSourcePath(), so, module->handle(), &diags);
    ASSERT_TRUE(probe.has_value());

    ExprOptions options;
    options.stateNames = probe->names();
    options.variables = probe->variableDecls();
    BreakpointSet set(options);
    const int enterDrive = set.addEnterState(4);
    const int driveToTurn = set.addTransition(4, 5);
    ExprError exprError;
    const int quarterTurn = set.addCondition("state == TURN && netAngle <= -45", &exprError);
    ASSERT_GT(quarterTurn, 0) << exprError.message;
    // Like the grading monitors, it reports its failure once, on the tick it fails.
    bool failed = false;
    const int farFromStart = set.addMonitor("stays within 200 mm", [&failed](const TraceRow &row) -> std::optional<std::string> {
        if (failed || row.netDistance <= 200)
            return std::nullopt;
        failed = true;
        return "netDistance = " + std::to_string(row.netDistance) + " mm";
    });

    // Play: pressed before tick 5, released before tick 8. The template drives from the release.
    Recording rec;
    rec.addInput(5, 0, true);
    rec.addInput(8, 0, false);
    ks::test::FakeKobuki sim(module->controller(), &*probe);
    const auto rows = replayThrough(rec, 120, sim);
    std::map<int, std::vector<uint32_t>> hits;
    std::vector<double> values;
    for (size_t k = 0; k < rows.size(); ++k) {
        TickContext context;
        context.variables = values;   // the statics are not traced; the current ones serve both rows
        for (const BreakHit &hit : set.check(k ? &rows[k - 1] : nullptr, rows[k], context))
            hits[hit.breakpointId].push_back(hit.tick);
    }

    // 100 mm/s at 80 ms ticks is 8 mm per tick; the sides are 250 mm; turning at +-100 mm/s on a
    // 230 mm wheel base is 200/230 rad/s, i.e. 3.99 degrees per tick.
    const double mmPerTick = 8.0;
    const double degPerTick = 200.0 / 230.0 * 0.08 * 180.0 / M_PI;
    const auto expectedTurn = static_cast<uint32_t>(8 + std::ceil(250.0 / mmPerTick));
    const auto expectedQuarter = static_cast<uint32_t>(expectedTurn + std::ceil(45.0 / degPerTick));
    const auto expectedDriveAgain = static_cast<uint32_t>(expectedTurn + std::ceil(90.0 / degPerTick));
    const auto expectedFar = static_cast<uint32_t>(8 + std::floor(200.0 / mmPerTick) + 1);

    ASSERT_GE(hits[enterDrive].size(), 2u) << "DRIVE is entered at the release and after the first turn";
    EXPECT_EQ(hits[enterDrive][0], 8u) << "the release is seen at tick 8";
    EXPECT_NEAR(hits[enterDrive][1], expectedDriveAgain, 1.0);
    ASSERT_FALSE(hits[driveToTurn].empty()) << "the first side ends within 120 ticks";
    EXPECT_NEAR(hits[driveToTurn][0], expectedTurn, 1.0) << "DRIVE -> TURN after 250 mm";
    ASSERT_FALSE(hits[quarterTurn].empty());
    EXPECT_NEAR(hits[quarterTurn][0], expectedQuarter, 1.0) << "half-way through the turn";
    ASSERT_FALSE(hits[farFromStart].empty());
    EXPECT_NEAR(hits[farFromStart][0], expectedFar, 1.0) << "the monitor fails once 200 mm are passed";
    EXPECT_EQ(set.find(enterDrive)->hitCount, hits[enterDrive].size());
    EXPECT_EQ(hits[farFromStart].size(), 1u) << "a monitor that fails once stops the run once";
}
