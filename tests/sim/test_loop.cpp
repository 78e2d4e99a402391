// test_loop.cpp - the nav loop inside the simulator: faults, warnings, state probe, profile inputs.
#include <gtest/gtest.h>

#include "sim_test_util.h"

using namespace ks::sim;
using namespace ks::sim::test;

namespace {

void neverWrites(const int16_t, const int32_t, const int32_t, const KobukiSensors_t,
                 const accelerometer_t, int16_t *const, int16_t *const, const bool)
{
}

int g_calls = 0;
int32_t callCountProbe(void *ctx)
{
    return *static_cast<int *>(ctx);
}
void countingController(const int16_t, const int32_t, const int32_t, const KobukiSensors_t,
                        const accelerometer_t, int16_t *const right, int16_t *const left, const bool)
{
    ++g_calls;
    *left = 50;
    *right = 50;
}

} // namespace

TEST(Loop, UnwrittenOutputsAreAFatalFaultAndTheWheelsStop)
{
    Simulation sim(openWorld(), quietConfig(), neverWrites);
    const TraceRow &r = sim.tick();
    EXPECT_TRUE(r.events & kEventFault) << "a controller that writes no wheel speed is a fatal fault";
    EXPECT_TRUE(r.faults & KS_FAULT_LEFT_NOT_WRITTEN);
    EXPECT_EQ(r.leftCmd_mm_s, 0);
    EXPECT_EQ(sim.tick().pose.x_m, 0.0) << "the wheels stay stopped";
}

TEST(Loop, NoControllerIsAFaultNotACrash)
{
    Simulation sim(openWorld(), quietConfig(), nullptr);
    EXPECT_TRUE(sim.tick().events & kEventFault);
}

TEST(Loop, OutOfRangeIsFatalAboveMaxIsAWarning)
{
    const auto fast = driveFor(openWorld(), {800, 800}, 0.2);
    EXPECT_TRUE(fast[0].events & kEventFault) << "800 mm/s is beyond the Kobuki's 700 mm/s";
    EXPECT_TRUE(fast[0].faults & KS_FAULT_OUT_OF_RANGE);
    const auto above = driveFor(openWorld(), {300, 300}, 2.0);
    EXPECT_FALSE(above[0].events & kEventFault);
    EXPECT_TRUE(above[0].events & kEventWarnAboveMax) << "300 mm/s is above maxWheelSpeed (200)";
    EXPECT_NEAR(above.back().forwardSpeed_m_s, 0.3, 1e-3) << "a warning does not stop the wheels";
}

TEST(Loop, StateProbeIsRecordedInEachRow)
{
    g_calls = 0;
    Simulation sim(openWorld(), quietConfig(), countingController);
    sim.setStateProbe(callCountProbe, &g_calls);
    sim.tick();
    sim.tick();
    EXPECT_EQ(sim.tick().state, 3) << "the probe is read after the controller call";
    EXPECT_EQ(sim.tickCount(), 3u);
    EXPECT_DOUBLE_EQ(sim.time_s(), 0.24);
}

TEST(Loop, RobotProfileWrapsNetAngleCybersimDoesNot)
{
    // A 270 deg counter-clockwise spin: omega = 0.8696 rad/s, 270 deg takes 5.42 s.
    const auto robot = driveFor(openWorld(), {-100, 100}, 5.6);
    const auto cyber = driveFor(openWorld(), {-100, 100}, 5.6, quietConfig(KS_PROFILE_CYBERSIM));
    EXPECT_LT(robot.back().netAngle, 0) << "the robot profile wraps netAngle to [-180, 180)";
    EXPECT_GT(cyber.back().netAngle, 260) << "cybersim's netAngle is cumulative";
    EXPECT_GT(robot.back().netDistance, 500) << "the robot's netDistance is an odometer that grows in spins";
    EXPECT_LT(std::abs(cyber.back().netDistance), 5) << "cybersim's netDistance is the true translation";
}
