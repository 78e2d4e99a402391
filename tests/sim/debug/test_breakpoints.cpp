// Tests of breakpoints: each kind hits at the expected tick of a scripted row sequence.
#include "ks/sim/debug/breakpoints.h"

#include <gtest/gtest.h>

using namespace ks::sim;
using namespace ks::sim::debug;

namespace {

enum { INITIAL, WAIT_PRESS, WAIT_RELEASE, DRIVE, TURN };

ExprOptions names()
{
    ExprOptions options;
    options.stateNames = {"INITIAL", "WAIT_PRESS", "WAIT_RELEASE", "DRIVE", "TURN"};
    options.variables = {{"turns", ExprType::Int}};
    return options;
}

// A scripted run at 80 ms ticks: wait, press B0 at tick 3..4, drive from tick 5, bump left at
// tick 12, turn from tick 13 (netAngle falls by 10 per tick), drive again from tick 20.
std::vector<TraceRow> script()
{
    std::vector<TraceRow> rows;
    for (uint32_t k = 0; k < 30; ++k) {
        TraceRow r;
        r.tick = k;
        r.t_s = 0.08 * k;
        r.state = k == 0 ? INITIAL : k < 3 ? WAIT_PRESS : k < 5 ? WAIT_RELEASE : k < 13 ? DRIVE
                                   : k < 20 ? TURN : DRIVE;
        r.sensors.buttons.B0 = k == 3 || k == 4;
        r.sensors.bumps_wheelDrops.bumpLeft = k >= 12 && k <= 14;
        r.netDistance = k >= 5 && k < 13 ? static_cast<int32_t>(k - 5) * 8 : 56;
        r.netAngle = k >= 13 && k < 20 ? -10 * static_cast<int32_t>(k - 12) : (k >= 20 ? -70 : 0);
        rows.push_back(r);
    }
    return rows;
}

// Runs the set over the script; returns the ticks where breakpoint `id` hit, and the reasons.
std::vector<uint32_t> hitTicks(BreakpointSet &set, int id, std::vector<std::string> *reasons = nullptr,
                               const TickContext &context = {})
{
    const auto rows = script();
    std::vector<uint32_t> ticks;
    for (size_t k = 0; k < rows.size(); ++k) {
        for (const BreakHit &hit : set.check(k ? &rows[k - 1] : nullptr, rows[k], context)) {
            if (hit.breakpointId == id) {
                ticks.push_back(hit.tick);
                if (reasons)
                    reasons->push_back(hit.reason);
            }
        }
    }
    return ticks;
}

} // namespace

TEST(Breakpoints, EnterStateHitsEachTimeTheStateIsEntered)
{
    BreakpointSet set(names());
    const int id = set.addEnterState(DRIVE);
    std::vector<std::string> reasons;
    EXPECT_EQ(hitTicks(set, id, &reasons), (std::vector<uint32_t>{5, 20}))
        << "DRIVE is entered at tick 5 and again after the turn at tick 20";
    ASSERT_FALSE(reasons.empty());
    EXPECT_EQ(reasons[0], "entered state DRIVE at t = 0.40 s (tick 5)");
    EXPECT_EQ(set.find(id)->hitCount, 2u);
}

TEST(Breakpoints, TransitionHitsOnTheMatchingStateChangeOnly)
{
    BreakpointSet set(names());
    const int driveToTurn = set.addTransition(DRIVE, TURN);
    const int anyToDrive = set.addTransition(-1, DRIVE);
    std::vector<std::string> reasons;
    EXPECT_EQ(hitTicks(set, driveToTurn, &reasons), (std::vector<uint32_t>{13}));
    EXPECT_EQ(reasons.at(0), "transition DRIVE -> TURN fired at t = 1.04 s (tick 13)");
    set.resetHitCounts();
    EXPECT_EQ(hitTicks(set, anyToDrive), (std::vector<uint32_t>{5, 20}));
}

TEST(Breakpoints, TransitionByChartIdUsesTheFiredList)
{
    BreakpointSet set(names());
    const int id = set.addTransitionId(7, "DRIVE -> TURN (bump)");
    const TraceRow prev, row;
    const int32_t fired[] = {3, 7};
    TickContext context;
    context.firedTransitions = fired;
    auto hits = set.check(&prev, row, context);
    ASSERT_EQ(hits.size(), 1u) << "transition 7 fired, so its breakpoint should hit";
    EXPECT_EQ(hits[0].breakpointId, id);
    EXPECT_EQ(hits[0].reason, "transition DRIVE -> TURN (bump) fired at t = 0.00 s (tick 0)");
    EXPECT_TRUE(set.check(&prev, row, {}).empty()) << "no transition fired, no hit";
}

TEST(Breakpoints, ConditionHitsWhenItBecomesTrue)
{
    BreakpointSet set(names());
    ExprError error;
    const int id = set.addCondition("sensors.bumps_wheelDrops.bumpLeft && netAngle < -15", &error);
    ASSERT_GT(id, 0) << error.message;
    std::vector<std::string> reasons;
    EXPECT_EQ(hitTicks(set, id, &reasons), (std::vector<uint32_t>{14}))
        << "bumpLeft is down at 12..14, netAngle passes -15 at tick 14: one hit";
    EXPECT_EQ(reasons.at(0), "condition sensors.bumps_wheelDrops.bumpLeft && netAngle < -15 held at "
                             "t = 1.12 s (tick 14)");

    const int level = set.addCondition("sensors.buttons.B0", &error, ConditionTrigger::WhileTrue);
    EXPECT_EQ(hitTicks(set, level), (std::vector<uint32_t>{3, 4})) << "WhileTrue hits on every tick";
    const int edge = set.addCondition("sensors.buttons.B0", &error);
    EXPECT_EQ(hitTicks(set, edge), (std::vector<uint32_t>{3})) << "BecomesTrue hits once per press";
}

TEST(Breakpoints, ConditionErrorsAreReportedAndNothingIsAdded)
{
    BreakpointSet set(names());
    ExprError error;
    EXPECT_EQ(set.addCondition("sensors.bumpLeft", &error), 0);
    EXPECT_EQ(error.column, 1);
    EXPECT_NE(error.message.find("did you mean sensors.bumps_wheelDrops.bumpLeft?"), std::string::npos)
        << error.message;
    EXPECT_TRUE(set.breakpoints().empty());
}

TEST(Breakpoints, ConditionsSeeStateNamesAndVariables)
{
    BreakpointSet set(names());
    ExprError error;
    const int id = set.addCondition("state == TURN && turns > 0", &error);
    ASSERT_GT(id, 0) << error.message;
    const double turns[] = {1};
    TickContext context;
    context.variables = turns;
    EXPECT_EQ(hitTicks(set, id, nullptr, context), (std::vector<uint32_t>{13}));
    const double none[] = {0};
    context.variables = none;
    set.resetHitCounts();
    EXPECT_TRUE(hitTicks(set, id, nullptr, context).empty()) << "turns == 0: the condition never holds";
}

TEST(Breakpoints, MonitorFailureHitsAndMonitorsSeeEveryRow)
{
    BreakpointSet set(names());
    int rowsSeen = 0;
    const int id = set.addMonitor("no-bump", [&](const TraceRow &row) -> std::optional<std::string> {
        ++rowsSeen;
        if (row.sensors.bumps_wheelDrops.bumpLeft && row.tick == 12)
            return std::string("the robot hit an obstacle with its left bumper");
        return std::nullopt;
    });
    set.setEnabled(id, false);
    EXPECT_TRUE(hitTicks(set, id).empty()) << "a disabled monitor breakpoint does not stop";
    EXPECT_EQ(rowsSeen, 30) << "a disabled monitor still observes every row";
    set.setEnabled(id, true);
    std::vector<std::string> reasons;
    EXPECT_EQ(hitTicks(set, id, &reasons), (std::vector<uint32_t>{12}));
    EXPECT_EQ(reasons.at(0), "monitor 'no-bump' failed at t = 0.96 s (tick 12): the robot hit an "
                             "obstacle with its left bumper");
}

TEST(Breakpoints, DisableRemoveAndDescribe)
{
    BreakpointSet set(names());
    const int a = set.addEnterState(TURN);
    const int b = set.addTransition(DRIVE, -1);
    ExprError error;
    const int c = set.addCondition("netAngle < -45", &error);
    EXPECT_EQ(set.describe(*set.find(a)), "break when entering TURN");
    EXPECT_EQ(set.describe(*set.find(b)), "break on transition DRIVE -> any state");
    EXPECT_EQ(set.describe(*set.find(c)), "break when netAngle < -45 becomes true");
    EXPECT_TRUE(set.setEnabled(a, false));
    EXPECT_TRUE(hitTicks(set, a).empty()) << "a disabled breakpoint never hits";
    EXPECT_EQ(set.find(a)->hitCount, 0u);
    EXPECT_TRUE(set.remove(b));
    EXPECT_FALSE(set.remove(b)) << "removing twice reports the unknown id";
    EXPECT_EQ(set.find(b), nullptr);
    EXPECT_FALSE(set.setEnabled(999, true));
    EXPECT_EQ(hitTicks(set, c), (std::vector<uint32_t>{17}));
}
