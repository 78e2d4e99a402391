// Tests of the headless break: stops at the first tick where the condition holds, reports it.
#include "ks/sim/debug/break_run.h"

#include <gtest/gtest.h>

using namespace ks::sim;
using namespace ks::sim::debug;

namespace {

// 100 rows at 80 ms; the left bumper goes down at tick 42 while netAngle is -50.
std::vector<TraceRow> rows()
{
    std::vector<TraceRow> out;
    for (uint32_t k = 0; k < 100; ++k) {
        TraceRow r;
        r.tick = k;
        r.t_s = 0.08 * k;
        r.state = k < 40 ? 4 : 5;
        r.netAngle = -static_cast<int32_t>(k) - 8;
        r.sensors.bumps_wheelDrops.bumpLeft = k >= 42;
        out.push_back(r);
    }
    return out;
}

} // namespace

TEST(BreakRun, StopsAtTheFirstTickWhereTheConditionHolds)
{
    const auto data = rows();
    const Expr e = *Expr::compile("sensors.bumps_wheelDrops.bumpLeft && netAngle < -45");
    const BreakStop stop = runUntilBreak(e, data);
    ASSERT_TRUE(stop.hit) << "the left bumper is down from tick 42 with netAngle < -45";
    EXPECT_EQ(stop.row.tick, 42u);
    EXPECT_EQ(stop.rowsSeen, 43u) << "no row after the hit is consumed";

    BreakReportOptions options;
    options.stateNames = {"INITIAL", "A", "B", "C", "DRIVE", "TURN"};
    const std::string text = formatBreakStop(stop, e, options);
    EXPECT_EQ(text.substr(0, text.find('\n')),
              "break: sensors.bumps_wheelDrops.bumpLeft && netAngle < -45 held at tick 42, t = 3.36 s, "
              "state TURN (5)");
    EXPECT_NE(text.find("\n  sensors.bumps_wheelDrops.bumpLeft = 1\n"), std::string::npos) << text;
    EXPECT_NE(text.find("\n  netAngle = -50\n"), std::string::npos) << text;
    EXPECT_NE(text.find("\n  accelAxes.z = 0.0\n"), std::string::npos) << text;
}

TEST(BreakRun, StreamsRowsAndStopsPullingAtTheHit)
{
    const auto data = rows();
    size_t pulled = 0;
    const Expr e = *Expr::compile("t >= 2.0");
    const BreakStop stop = runUntilBreak(e, [&](TraceRow *row) {
        if (pulled >= data.size())
            return false;
        *row = data[pulled++];
        return true;
    });
    ASSERT_TRUE(stop.hit);
    EXPECT_EQ(stop.row.tick, 25u) << "t = 2.00 s is tick 25 at 80 ms";
    EXPECT_EQ(pulled, 26u) << "the run is not simulated past the break";
}

TEST(BreakRun, SaysWhenTheConditionNeverHeld)
{
    const auto data = rows();
    const Expr e = *Expr::compile("sensors.cliffLeft");
    const BreakStop stop = runUntilBreak(e, data);
    EXPECT_FALSE(stop.hit);
    EXPECT_EQ(stop.rowsSeen, 100u);
    EXPECT_EQ(formatBreakStop(stop, e), "break: sensors.cliffLeft never held in 100 ticks (7.92 s)\n");

    const Expr faulty = *Expr::compile("1 / (tick - tick)");
    const BreakStop none = runUntilBreak(faulty, data);
    EXPECT_FALSE(none.hit);
    EXPECT_EQ(formatBreakStop(none, faulty),
              "break: 1 / (tick - tick) never held in 100 ticks (7.92 s)\n"
              "note: the condition could not be evaluated on some ticks: integer division by zero at "
              "column 3 (first at tick 0)\n");
}
