// motion_test.cpp - drive geometry, odometry in both profiles, and the controller loop's checks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>

#include "ks/drive.h"
#include "ks/kobuki.h"
#include "ks/loop.h"
#include "ks/odometry.h"

namespace {

void wheels(KsBaseControl c, double *l, double *r)
{
    ks_drive_to_wheels(c, l, r);
}

TEST(navDrive, EqualWheelsDriveStraight)
{
    KsBaseControl c = ks_drive_from_wheels(100, 100);
    EXPECT_EQ(c.speed_mm_s, 100);
    EXPECT_EQ(c.radius_mm, 0) << "equal wheel speeds must give radius 0 (straight)";
    c = ks_drive_from_wheels(-250, -250);
    EXPECT_EQ(c.speed_mm_s, -250) << "backwards straight keeps the sign on the speed";
    EXPECT_EQ(c.radius_mm, 0);
}

TEST(navDrive, OppositeWheelsSpinInPlaceBothWays)
{
    KsBaseControl ccw = ks_drive_from_wheels(-100, 100);
    EXPECT_EQ(ccw.radius_mm, 1);
    EXPECT_EQ(ccw.speed_mm_s, 100) << "left back, right forward = counter-clockwise = positive";
    KsBaseControl cw = ks_drive_from_wheels(100, -100);
    EXPECT_EQ(cw.radius_mm, 1);
    EXPECT_EQ(cw.speed_mm_s, -100) << "the template's clockwise turn must be speed -100, radius 1";
    double l, r;
    wheels(cw, &l, &r);
    EXPECT_DOUBLE_EQ(l, 100.0);
    EXPECT_DOUBLE_EQ(r, -100.0);
}

TEST(navDrive, ArcsOnBothSidesUseExactGeometry)
{
    // left 50, right 150: R = b (r + l) / (2 (r - l)) = 230 * 200 / 200 = 230 mm, centre left.
    KsBaseControl left = ks_drive_from_wheels(50, 150);
    EXPECT_EQ(left.radius_mm, 230);
    EXPECT_EQ(left.speed_mm_s, 150) << "the speed of an arc is the outer wheel's";
    KsBaseControl right = ks_drive_from_wheels(150, 50);
    EXPECT_EQ(right.radius_mm, -230) << "an arc to the right has a negative radius";
    EXPECT_EQ(right.speed_mm_s, 150);
    double l, r;
    wheels(right, &l, &r);
    EXPECT_NEAR(l, 150.0, 0.5);
    EXPECT_NEAR(r, 50.0, 0.5);
}

TEST(navDrive, RoundTripToWheelsWithinOneMillimetrePerSecond)
{
    // Every pair in the course's range (|v| <= 200 mm/s, the maxWheelSpeed passed to students).
    // Near a pure spin (|R| < 20 mm) the firmware's whole-millimetre radius limits the match:
    // r = l (R + b/2) / (R - b/2) moves ~3.4 mm/s per mm of R there, so allow 2 mm/s.
    double worst = 0.0;
    for (int left = -200; left <= 200; left++) {
        for (int right = -200; right <= 200; right++) {
            double l, r;
            wheels(ks_drive_from_wheels(int16_t(left), int16_t(right)), &l, &r);
            const double radius = left == right ? 1e9 : 230.0 * (right + left) / (2.0 * (right - left));
            const double tolerance = std::fabs(radius) < 20.0 ? 2.0 : 1.0;
            const double err = std::max(std::fabs(l - left), std::fabs(r - right));
            worst = std::max(worst, err);
            ASSERT_LE(err, tolerance) << "wheels left " << left << " right " << right
                                      << " came back as " << l << " / " << r;
        }
    }
    RecordProperty("worst_error_mm_s", std::to_string(worst));
}

TEST(navDrive, HugeRadiusClampsToStraight)
{
    // left 700, right 699: R = 230 * 1399 / (2 * -1) = -160885 mm, beyond int16.
    KsBaseControl c = ks_drive_from_wheels(700, 699);
    EXPECT_EQ(c.radius_mm, 0) << "a radius beyond int16 becomes straight";
    EXPECT_GE(c.speed_mm_s, 699);
    EXPECT_LE(c.speed_mm_s, 700);
    // Extreme inputs do not overflow: a spin at the int16 limits.
    c = ks_drive_from_wheels(32767, -32768);
    EXPECT_EQ(c.radius_mm, 1);
    EXPECT_EQ(c.speed_mm_s, -32768) << "the spin speed is clamped to int16";
}

// Feeds n samples moving the wheels by dl/dr ticks each, from (l0, r0).
void feed(KsOdometry *o, uint16_t *l, uint16_t *r, int dl, int dr, int n)
{
    for (int i = 0; i < n; i++) {
        *l = uint16_t(*l + dl);
        *r = uint16_t(*r + dr);
        ks_odometry_update(o, *l, *r);
    }
}

TEST(navOdometry, ForwardAcrossTheEncoderWrapInBothProfiles)
{
    for (KsProfile p : {KS_PROFILE_ROBOT, KS_PROFILE_CYBERSIM}) {
        KsOdometry o;
        ks_odometry_init(&o, p);
        uint16_t l = 65000, r = 65100;
        ks_odometry_update(&o, l, r);
        feed(&o, &l, &r, 128, 128, 12);   // 1536 ticks forward, through 65535 -> 0
        const double mm = 1536 * (p == KS_PROFILE_ROBOT ? KS_COURSE_MM_PER_TICK : KS_MM_PER_TICK);
        EXPECT_EQ(ks_odometry_net_distance(&o), int32_t(mm))
            << "profile " << p << ": a forward wrap must not look like a 65 m jump";
        EXPECT_EQ(ks_odometry_net_angle(&o), 0);
    }
}

TEST(navOdometry, BackwardAcrossTheWrapRobotCountsUpCybersimDown)
{
    KsOdometry robot, sim;
    ks_odometry_init(&robot, KS_PROFILE_ROBOT);
    ks_odometry_init(&sim, KS_PROFILE_CYBERSIM);
    uint16_t l = 500, r = 600, l2 = 500, r2 = 600;
    ks_odometry_update(&robot, l, r);
    ks_odometry_update(&sim, l2, r2);
    feed(&robot, &l, &r, -128, -128, 12);
    feed(&sim, &l2, &r2, -128, -128, 12);
    EXPECT_EQ(ks_odometry_net_distance(&robot), int32_t(1536 * KS_COURSE_MM_PER_TICK))
        << "the robot profile's netDistance is an odometer: reversing still adds";
    EXPECT_EQ(ks_odometry_net_distance(&sim), int32_t(-1536 * KS_MM_PER_TICK))
        << "cybersim's netDistance is signed translation";
}

TEST(navOdometry, SpinsGrowTheRobotOdometerButNotCybersim)
{
    KsOdometry robot, sim;
    ks_odometry_init(&robot, KS_PROFILE_ROBOT);
    ks_odometry_init(&sim, KS_PROFILE_CYBERSIM);
    uint16_t l = 0, r = 0, l2 = 0, r2 = 0;
    ks_odometry_update(&robot, l, r);
    ks_odometry_update(&sim, l2, r2);
    feed(&robot, &l, &r, -100, 100, 10);   // counter-clockwise, 1000 ticks per wheel
    feed(&sim, &l2, &r2, -100, 100, 10);
    EXPECT_EQ(ks_odometry_net_distance(&robot), int32_t(1000 * KS_COURSE_MM_PER_TICK))
        << "85 mm of wheel travel during a spin count on the robot";
    EXPECT_EQ(ks_odometry_net_distance(&sim), 0);
    // (right - left) = 2000 ticks: robot 2000 * 0.021255 = 42.51 deg; exact geometry 42.49 deg.
    EXPECT_EQ(ks_odometry_net_angle(&robot), 42) << "counter-clockwise is positive";
    EXPECT_EQ(ks_odometry_net_angle(&sim), 42);
}

TEST(navOdometry, RobotAngleWrapsToMinus180To180CybersimAccumulates)
{
    KsOdometry robot, sim;
    ks_odometry_init(&robot, KS_PROFILE_ROBOT);
    ks_odometry_init(&sim, KS_PROFILE_CYBERSIM);
    uint16_t l = 0, r = 0, l2 = 0, r2 = 0;
    ks_odometry_update(&robot, l, r);
    ks_odometry_update(&sim, l2, r2);
    int32_t prev = 0;
    bool wrapped = false;
    for (int i = 0; i < 400; i++) {   // 400 * 40 ticks * 0.021255 = 340 deg counter-clockwise
        feed(&robot, &l, &r, -20, 20, 1);
        feed(&sim, &l2, &r2, -20, 20, 1);
        const int32_t a = ks_odometry_net_angle(&robot);
        ASSERT_GE(a, -180) << "netAngle left [-180, 180) at step " << i;
        ASSERT_LT(a, 180) << "netAngle left [-180, 180) at step " << i;
        if (a < prev - 300)
            wrapped = true;
        prev = a;
    }
    EXPECT_TRUE(wrapped) << "a 340 degree spin must cross +180 and reappear near -180";
    EXPECT_EQ(ks_odometry_net_angle(&robot), int32_t(340.08 - 360.0));
    EXPECT_EQ(ks_odometry_net_angle(&sim), 339) << "cybersim keeps the cumulative angle";
    // Clockwise the other way round.
    for (int i = 0; i < 800; i++)
        feed(&robot, &l, &r, 20, -20, 1);
    // 340.08 - 680.16 = -340.08 deg, which is +19.92 in [-180, 180).
    EXPECT_EQ(ks_odometry_net_angle(&robot), 19) << "clockwise wraps through -180 as well";
}

// ---- the loop ----

int16_t g_right = 0, g_left = 0;
int g_calls = 0;
int32_t g_seen_distance = 0;
accelerometer_t g_seen_accel;

void writesBoth(const int16_t, const int32_t netDistance, const int32_t, const KobukiSensors_t,
                const accelerometer_t accel, int16_t *const right, int16_t *const left, const bool)
{
    g_calls++;
    g_seen_distance = netDistance;
    g_seen_accel = accel;
    *right = g_right;
    *left = g_left;
}

void writesNothing(const int16_t, const int32_t, const int32_t, const KobukiSensors_t,
                   const accelerometer_t, int16_t *const, int16_t *const, const bool)
{
}

void writesLeftOnly(const int16_t, const int32_t, const int32_t, const KobukiSensors_t,
                    const accelerometer_t, int16_t *const, int16_t *const left, const bool)
{
    *left = 100;
}

struct navLoop : ::testing::Test {
    KsLoop loop;
    KobukiSensors_t sensors;
    accelerometer_t flat{0.0, 0.0, 1.0};
    KsTickResult res;
    void start(KsControllerFn fn)
    {
        KsLoopConfig cfg;
        ks_loop_config_default(&cfg, KS_PROFILE_ROBOT, false);
        ks_loop_init(&loop, &cfg, fn);
        std::memset(&sensors, 0, sizeof(sensors));
    }
};

TEST_F(navLoop, OutputsNotWrittenAreAFaultAndStopTheWheels)
{
    start(writesNothing);
    ks_loop_tick(&loop, &sensors, flat, &res);
    EXPECT_TRUE(res.faults & KS_FAULT_LEFT_NOT_WRITTEN);
    EXPECT_TRUE(res.faults & KS_FAULT_RIGHT_NOT_WRITTEN);
    EXPECT_EQ(res.command.speed_mm_s, 0) << "an unwritten output must stop the robot";
    start(writesLeftOnly);
    ks_loop_tick(&loop, &sensors, flat, &res);
    EXPECT_EQ(res.faults & KS_FAULTS_FATAL, unsigned(KS_FAULT_RIGHT_NOT_WRITTEN));
    EXPECT_EQ(res.left_mm_s, 0) << "one missing output stops both wheels";
    EXPECT_EQ(res.command.speed_mm_s, 0);
    EXPECT_NE(std::string(ks_fault_describe(res.faults)).find("did not write"), std::string::npos);
}

TEST_F(navLoop, OutOfRangeIsAFatalFault)
{
    start(writesBoth);
    g_right = 800;
    g_left = 100;
    ks_loop_tick(&loop, &sensors, flat, &res);
    EXPECT_TRUE(res.faults & KS_FAULT_OUT_OF_RANGE) << "800 mm/s is beyond the Kobuki's 700";
    EXPECT_EQ(res.raw_right_mm_s, 800) << "the raw value is kept for the report";
    EXPECT_EQ(res.right_mm_s, 0);
    EXPECT_EQ(res.command.speed_mm_s, 0);
}

TEST_F(navLoop, AboveMaxIsOnlyAWarning)
{
    start(writesBoth);
    g_right = 250;
    g_left = 250;
    ks_loop_tick(&loop, &sensors, flat, &res);
    EXPECT_EQ(res.faults, unsigned(KS_WARN_ABOVE_MAX)) << "250 > maxWheelSpeed 200 is a warning";
    EXPECT_EQ(res.command.speed_mm_s, 250) << "a warning does not change the command";
}

TEST_F(navLoop, PassesRightBeforeLeftAndTheOdometry)
{
    start(writesBoth);
    g_right = -100;
    g_left = 100;
    sensors.LeftWheelEncoder = 1000;
    sensors.RightWheelEncoder = 1000;
    ks_loop_tick(&loop, &sensors, flat, &res);
    sensors.LeftWheelEncoder = 2172;   // 1172 ticks = 100 mm at 0.08532 mm/tick
    sensors.RightWheelEncoder = 2172;
    ks_loop_tick(&loop, &sensors, flat, &res);
    EXPECT_EQ(g_seen_distance, 99) << "netDistance = 1172 * 0.08532 = 99.99 mm, truncated";
    EXPECT_EQ(res.left_mm_s, 100);
    EXPECT_EQ(res.right_mm_s, -100) << "the 6th parameter is the right wheel";
    EXPECT_EQ(res.command.speed_mm_s, -100);
    EXPECT_EQ(res.command.radius_mm, 1);
}

TEST_F(navLoop, FiltersTheAccelerometer)
{
    start(writesBoth);
    g_right = g_left = 0;
    ks_loop_tick(&loop, &sensors, accelerometer_t{0.0, 0.0, 1.0}, &res);
    EXPECT_DOUBLE_EQ(g_seen_accel.z, 1.0) << "the first sample seeds the filter";
    ks_loop_tick(&loop, &sensors, accelerometer_t{1.0, -1.0, 1.0}, &res);
    EXPECT_NEAR(g_seen_accel.x, 0.1, 1e-12) << "v = 0.1 new + 0.9 old";
    ks_loop_tick(&loop, &sensors, accelerometer_t{1.0, -1.0, 1.0}, &res);
    EXPECT_NEAR(g_seen_accel.x, 0.19, 1e-12);
    EXPECT_NEAR(g_seen_accel.y, -0.19, 1e-12);
    EXPECT_NEAR(res.accel.z, 1.0, 1e-12);
}

}  // namespace
