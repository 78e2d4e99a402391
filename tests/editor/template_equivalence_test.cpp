// template_equivalence_test.cpp - the C generated from template.scxml behaves like template.c, tick by tick.
#include "KobukiSensorType.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

extern "C" {
// resources/controllers/template.c and tests/editor/golden/template.c, renamed at compile time.
void ks_ref_template(const int16_t, const int32_t, const int32_t, const KobukiSensors_t,
                     const accelerometer_t, int16_t *const, int16_t *const, const bool);
void ks_gen_template(const int16_t, const int32_t, const int32_t, const KobukiSensors_t,
                     const accelerometer_t, int16_t *const, int16_t *const, const bool);
}

namespace {

// B0 as a script: pressed during [from, to) ticks.
struct Press {
    int from, to;
};

} // namespace

// Both controllers get identical inputs; the robot's motion follows the reference's outputs
// (robot profile: 80 ms calls, odometer-like netDistance, netAngle wrapped to [-180, 180)).
TEST(TemplateEquivalence, GeneratedTemplateGivesTheSameWheelSpeedsAsTheHandWrittenOne)
{
    const Press script[] = {{12, 14},   {150, 152}, {170, 180}, {240, 241}, {260, 300},
                            {420, 421}, {421, 422}, {600, 603}, {640, 641}, {900, 950}};
    std::mt19937 rng(20261213);
    std::uniform_real_distribution<double> noise(-0.5, 0.5);
    std::bernoulli_distribution randomPress(0.03), bump(0.05), jump(0.01);

    const double dt_s = 0.08, wheelBase_mm = 230.0;
    double odometer_mm = 0.0, heading_deg = 0.0;
    int drive = 0, turn = 0, stopped = 0, presses = 0;
    bool lastB0 = false;
    const int kTicks = 6000;
    for (int tick = 0; tick < kTicks; ++tick) {
        KobukiSensors_t s{};
        bool b0 = false;
        for (const auto &p : script)
            b0 = b0 || (tick >= p.from && tick < p.to);
        if (tick >= 1000) // a random phase: presses, bumps and odometry jumps
            b0 = lastB0 ? !randomPress(rng) || randomPress(rng) : randomPress(rng);
        s.buttons.B0 = b0;
        s.bumps_wheelDrops.bumpLeft = tick >= 1000 && bump(rng);
        s.cliffCenter = tick >= 1000 && bump(rng);
        s.TimeStamp = uint16_t(tick * 80);
        presses += (b0 && !lastB0) ? 1 : 0;
        lastB0 = b0;
        if (tick >= 1000 && jump(rng))
            heading_deg += 170.0; // crosses the +-180 wrap
        double wrapped = std::fmod(heading_deg + 180.0, 360.0);
        if (wrapped < 0)
            wrapped += 360.0;
        const int32_t netAngle = int32_t(std::floor(wrapped - 180.0));
        const int32_t netDistance = int32_t(odometer_mm);
        const accelerometer_t accel{noise(rng) * 0.01, noise(rng) * 0.01, 1.0};

        int16_t refL = 7, refR = 7, genL = -7, genR = -7;
        ks_ref_template(200, netDistance, netAngle, s, accel, &refR, &refL, true);
        ks_gen_template(200, netDistance, netAngle, s, accel, &genR, &genL, true);
        ASSERT_EQ(genL, refL) << "left wheel differs at tick " << tick << " (netDistance "
                              << netDistance << " mm, netAngle " << netAngle << " deg, B0 " << b0 << ")";
        ASSERT_EQ(genR, refR) << "right wheel differs at tick " << tick << " (netDistance "
                              << netDistance << " mm, netAngle " << netAngle << " deg, B0 " << b0 << ")";

        drive += (refL == 100 && refR == 100) ? 1 : 0;
        turn += (refL == 100 && refR == -100) ? 1 : 0;
        stopped += (refL == 0 && refR == 0) ? 1 : 0;
        odometer_mm += (std::fabs(refL) + std::fabs(refR)) / 2.0 * dt_s + std::fabs(noise(rng));
        heading_deg += (refR - refL) / wheelBase_mm * dt_s * 180.0 / M_PI;
    }
    // The run must have exercised every part of the template for the comparison to mean anything.
    EXPECT_GT(drive, 200) << "the robot should have driven straight for a while";
    EXPECT_GT(turn, 100) << "the robot should have turned";
    EXPECT_GT(stopped, 200) << "the robot should have been paused for a while";
    EXPECT_GT(presses, 20) << "B0 should have been pressed many times";
}
