// generated_behaviour_test.cpp - pause_resume.scxml's generated C: after() timers, entry actions, history.
#include "KobukiSensorType.h"

#include <gtest/gtest.h>

#include <string>

extern "C" {
// tests/editor/golden/pause_resume.c (KS_CONTROL_PERIOD_MS 80), renamed at compile time.
void ks_gen_pause_resume(const int16_t, const int32_t, const int32_t, const KobukiSensors_t,
                         const accelerometer_t, int16_t *const, int16_t *const, const bool);
}

namespace {

struct Out {
    int left, right;
};

// One call with B0 and the bumpers as given; the angle is whatever the test says.
Out step(bool b0, bool bumpLeft, bool bumpRight, int32_t angle)
{
    KobukiSensors_t s{};
    s.buttons.B0 = b0;
    s.bumps_wheelDrops.bumpLeft = bumpLeft;
    s.bumps_wheelDrops.bumpRight = bumpRight;
    int16_t l = 0, r = 0;
    ks_gen_pause_resume(200, 0, angle, s, accelerometer_t{0, 0, 1}, &r, &l, true);
    return {l, r};
}

std::string show(Out o)
{
    return "(" + std::to_string(o.left) + ", " + std::to_string(o.right) + ")";
}

} // namespace

// The controller is one static-state machine per process, so the story is told in one test.
TEST(PauseResumeChart, TimersEntryActionsAndHistoryBehaveAsDrawn)
{
    // Waiting for Play: stopped until B0 is pressed and released.
    for (int i = 0; i < 5; ++i)
        EXPECT_EQ(show(step(false, false, false, 0)), show({0, 0})) << "stopped before Play, call " << i;
    step(true, false, false, 0);
    EXPECT_EQ(show(step(false, false, false, 0)), show({150, 150})) << "release of B0 starts DRIVE";

    // A right bump: back up for exactly after(800 ms) = 10 calls of 80 ms, then turn away (left).
    EXPECT_EQ(show(step(false, false, true, 0)), show({-100, -100})) << "a bump starts BACK_UP at once";
    int backing = 1;
    Out o = step(false, false, false, 0);
    while (o.left == -100 && o.right == -100 && backing < 50) {
        ++backing;
        o = step(false, false, false, 0);
    }
    EXPECT_EQ(backing, 10) << "BACK_UP should last 800 ms = 10 calls at the 80 ms robot period";
    EXPECT_EQ(show(o), show({-100, 100})) << "after a right bump the robot turns left (counter-clockwise)";

    // Pause in the middle of the turn, then resume: history brings back TURN_AWAY.
    step(true, false, false, 10);
    EXPECT_EQ(show(step(false, false, false, 10)), show({0, 0})) << "B0 pauses from inside RUNNING";
    step(true, false, false, 10);
    EXPECT_EQ(show(step(false, false, false, 10)), show({-100, 100}))
        << "resuming returns to the state RUNNING was in (shallow history)";

    // Resuming re-enters TURN_AWAY, so its entry action recorded the angle again (10 degrees):
    // 60 degrees more end the turn.
    EXPECT_EQ(show(step(false, false, false, 69)), show({-100, 100})) << "59 degrees turned: still turning";
    EXPECT_EQ(show(step(false, false, false, 70)), show({150, 150})) << "60 degrees turned: back to DRIVE";

    // A left bump, and the turn's 3 s time-out (priority 2) when the angle never changes.
    step(false, true, false, 70);
    for (int i = 0; i < 9; ++i)
        step(false, false, false, 70);
    EXPECT_EQ(show(step(false, false, false, 70)), show({100, -100})) << "after a left bump it turns right";
    int turning = 1;
    while (step(false, false, false, 70).left == 100 && turning < 100)
        ++turning;
    EXPECT_EQ(turning, 38) << "the 3000 ms time-out should end the turn after 3000 / 80 = 37.5 -> 38 calls";
}
