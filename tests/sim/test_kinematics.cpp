// test_kinematics.cpp - differential drive: straight-line distance, encoder ticks, spin rate.
#include <gtest/gtest.h>

#include "sim_test_util.h"

using namespace ks::sim;
using namespace ks::sim::test;

namespace {

/** 200 mm/s for 5 s, then stop: returns the rows until the robot has stood still for 1 s. */
std::vector<TraceRow> straightRun(const SimConfig &config)
{
    g_command = {200, 200};
    Simulation sim(openWorld(), config, constantController);
    std::vector<TraceRow> rows;
    while (sim.time_s() < 5.0 - 1e-9)
        rows.push_back(sim.tick());
    g_command = {0, 0};
    while (sim.time_s() < 6.0 - 1e-9)
        rows.push_back(sim.tick());
    return rows;
}

} // namespace

TEST(Kinematics, StraightAt200mmPerSecondFor5sCoversOneMetre)
{
    const std::vector<TraceRow> rows = straightRun(quietConfig());
    const TraceRow &end = rows.back();
    EXPECT_NEAR(end.pose.x_m, 1.00, 0.02) << "the robot should drive 1.00 m +- 2 % in 5 s at 200 mm/s";
    EXPECT_NEAR(end.pose.y_m, 0.0, 1e-6) << "driving straight should not drift sideways";
    EXPECT_NEAR(end.pose.yaw_rad, 0.0, 1e-6) << "driving straight should not turn";
    EXPECT_NEAR(rows[40].forwardSpeed_m_s, 0.200, 1e-3) << "cruise speed should be the command";
}

TEST(Kinematics, EncoderTicksMatchTheDistanceDriven)
{
    const std::vector<TraceRow> rows = straightRun(quietConfig());
    const RobotParams p;
    const double dist = rows.back().pose.x_m;   // from the start at the origin
    const int left = encoderDelta(rows.back().sensors.LeftWheelEncoder, rows.front().sensors.LeftWheelEncoder);
    const int right = encoderDelta(rows.back().sensors.RightWheelEncoder, rows.front().sensors.RightWheelEncoder);
    // int16 deltas wrap for > 32767 ticks; 1 m is about 11,724 ticks.
    EXPECT_NEAR(left / p.ticksPerMeter, dist, 0.002) << "left encoder ticks should match the distance";
    EXPECT_NEAR(right / p.ticksPerMeter, dist, 0.002) << "right encoder ticks should match the distance";
    // The robot profile's odometer: netDistance in mm, about the true distance.
    EXPECT_NEAR(rows.back().netDistance, dist * 1000.0, 10.0) << "netDistance should follow the encoders";
}

TEST(Kinematics, EncoderScaleErrorComesFromTheSeedAndStaysSmall)
{
    SimConfig a = quietConfig();
    a.noise = true;
    a.seed = 7;
    SimConfig b = a;
    b.seed = 8;
    const auto ra = straightRun(a), rb = straightRun(b);
    const int la = encoderDelta(ra.back().sensors.LeftWheelEncoder, ra.front().sensors.LeftWheelEncoder);
    const int lb = encoderDelta(rb.back().sensors.LeftWheelEncoder, rb.front().sensors.LeftWheelEncoder);
    EXPECT_NE(la, lb) << "different seeds should give the encoders different scale errors";
    EXPECT_NEAR(la, 11724, 11724 * 0.01) << "the seeded scale error should stay within 1 %";
}

TEST(Kinematics, SpinRateMatchesTheWheelBase)
{
    // Left -100, right +100 mm/s: omega = 0.2 m/s / 0.230 m = 0.8696 rad/s counter-clockwise.
    const std::vector<TraceRow> rows = driveFor(openWorld(), {-100, 100}, 3.0);
    const double expected = 0.200 / 0.230;
    EXPECT_NEAR(rows[25].yawRate_rad_s, expected, expected * 0.01)
        << "an in-place spin at +-100 mm/s should turn at 0.87 rad/s with a 230 mm wheel base";
    EXPECT_NEAR(rows[25].pose.x_m, 0.0, 1e-3) << "a spin should stay in place";
    // The gyro agrees (0.01 deg/s units).
    EXPECT_NEAR(rows[25].sensors.AngleRate / 100.0, expected * 180.0 / kPi, 0.5);
    // Over 2 s of steady spinning the gyro angle advances by omega * 2 s.
    const double a0 = rows[12].sensors.Angle / 100.0, a1 = rows[37].sensors.Angle / 100.0;
    double d = a1 - a0;
    if (d < 0)
        d += 360.0;
    EXPECT_NEAR(d, expected * 2.0 * 180.0 / kPi, 1.0) << "the gyro Angle should follow the spin";
}

TEST(Kinematics, ArcFollowsTheBaseControlRadius)
{
    // Left 100, right 200: R = b (r + l) / (2 (r - l)) = 0.345 m, centre to the left.
    const std::vector<TraceRow> rows = driveFor(openWorld(), {100, 200}, 20.0);
    for (size_t i = 10; i < rows.size(); i += 20) {
        const double radius = rows[i].forwardSpeed_m_s / rows[i].yawRate_rad_s;
        EXPECT_NEAR(radius, 0.345, 0.345 * 0.01)
            << "an arc command should drive a 345 mm radius (at t = " << rows[i].t_s << " s)";
    }
    // After the start-up ramp the robot keeps one circle: its distance from that circle's centre holds.
    const double cx = (rows[30].pose.x_m + rows[30 + 90].pose.x_m) / 2;   // half a lap (14.45 s) apart
    const double cy = (rows[30].pose.y_m + rows[30 + 90].pose.y_m) / 2;
    for (size_t i = 30; i < rows.size(); ++i)
        EXPECT_NEAR(std::hypot(rows[i].pose.x_m - cx, rows[i].pose.y_m - cy), 0.345, 0.01);
}

TEST(Kinematics, CybersimProfileTicksEvery50ms)
{
    const std::vector<TraceRow> rows = driveFor(openWorld(), {0, 0}, 1.0, quietConfig(KS_PROFILE_CYBERSIM));
    ASSERT_EQ(rows.size(), 20u) << "1 s in the cybersim profile should be 20 controller calls";
    EXPECT_DOUBLE_EQ(rows[3].t_s, 0.150);
    // The controller sees the latest 50 Hz packet: at t = 150 ms that is the packet of 140 ms.
    EXPECT_EQ(rows[3].sensors.TimeStamp, 140);
    const std::vector<TraceRow> robot = driveFor(openWorld(), {0, 0}, 1.0);
    EXPECT_EQ(robot.size(), 13u) << "1 s in the robot profile should be 13 calls of 80 ms";
    EXPECT_EQ(robot[3].sensors.TimeStamp, 240);
}

TEST(Kinematics, PhysicsStepBarelyChangesFreeMotion)
{
    SimConfig fine = quietConfig();
    fine.physicsStep_s = 0.002;
    SimConfig coarse = quietConfig();
    coarse.physicsStep_s = 0.020;
    const auto a = driveFor(openWorld(), {100, 180}, 6.0, fine);
    const auto b = driveFor(openWorld(), {100, 180}, 6.0, coarse);
    EXPECT_NEAR(a.back().pose.x_m, b.back().pose.x_m, 0.003);
    EXPECT_NEAR(a.back().pose.y_m, b.back().pose.y_m, 0.003);
}
