// test_monitors.cpp - every monitor on synthetic traces: passing, failing, and each threshold edge.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

extern "C" {
#include "ks/loop.h"
}
#include "ks/sim/grading/monitors.h"
#include "trace_builder.h"

using namespace ks::sim;
using ks::test::TraceBuilder;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

MonitorResult judge(const std::string &id, const std::vector<TraceRow> &rows, const Thresholds &th = {},
                    MonitorContext ctx = {}, RunEndInfo end = {})
{
    std::string error;
    auto m = createMonitor(id, th, &error);
    EXPECT_TRUE(m) << error;
    if (!m)
        return {};
    m->start(ctx);
    for (const auto &r : rows)
        m->observe(r);
    if (end.t_s == 0.0 && !rows.empty())
        end.t_s = rows.back().t_s;
    m->finish(end);
    return m->result();
}

std::string why(const MonitorResult &r)
{
    std::string s = r.id + " said " + verdictName(r.verdict);
    if (r.failure)
        s += " at t=" + std::to_string(r.failure->t_s) + ": " + r.failure->detail + " (" + r.failure->hint + ")";
    if (!r.note.empty())
        s += " [" + r.note + "]";
    return s;
}

#define EXPECT_VERDICT(result, expected) \
    EXPECT_EQ((result).verdict, (expected)) << "expected " << verdictName(expected) << " but " << why(result)

/** Idle 1 s, press Play, then the caller continues. */
TraceBuilder started(double period = 0.08)
{
    TraceBuilder b(period);
    b.run(1.0, 0, 0).press().tick(0, 0);
    return b;
}

Polygon square(double x0, double y0, double x1, double y1)
{
    return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

} // namespace

// ---- registry ----------------------------------------------------------------------------------
TEST(MonitorRegistry, ListsEveryRequirementAndCourseCheckWithDocumentedThresholds)
{
    const std::vector<std::string> expected = {"R1", "R2a", "R2b", "R2c-i", "R2c-ii", "R2c-iii", "R2c-iv",
                                               "R2c-v", "R3", "R4a", "R4b", "R4c", "R4d", "R4e", "P-goal",
                                               "P-rebump", "P-alternate", "P-stick", "P-end-angle",
                                               "P-circling", "H-top", "H-uphill", "H-downhill"};
    std::set<std::string> ids;
    for (const auto &m : monitorRegistry()) {
        ids.insert(m.id);
        EXPECT_FALSE(m.title.empty()) << "monitor " << m.id << " has no title";
        for (const auto &t : m.thresholds)
            EXPECT_FALSE(t.doc.empty()) << "threshold " << m.id << "." << t.name << " is undocumented";
    }
    for (const auto &id : expected)
        EXPECT_TRUE(ids.count(id)) << "the registry lacks monitor " << id;
    EXPECT_EQ(ids.size(), expected.size()) << "the registry has unexpected or duplicate monitors";
}

TEST(MonitorRegistry, RejectsUnknownMonitorsAndThresholdsWithAHelpfulMessage)
{
    std::string error;
    EXPECT_FALSE(createMonitor("R9", {}, &error));
    EXPECT_NE(error.find("unknown monitor 'R9'"), std::string::npos) << error;
    EXPECT_FALSE(createMonitor("R3", {{"stopAfter", 1.0}}, &error));
    EXPECT_NE(error.find("stopAfter_s"), std::string::npos) << "the error should list the real names: " << error;
    auto m = createMonitor("R3", {{"stopAfter_s", 0.7}}, &error);
    ASSERT_TRUE(m);
    EXPECT_DOUBLE_EQ(m->threshold("stopAfter_s"), 0.7) << "an override should replace the default";
    EXPECT_DOUBLE_EQ(m->threshold("resumeWithin_s"), 2.0) << "other thresholds keep their defaults";
}

TEST(MonitorSet, GivesALiveVerdictBeforeTheRunEnds)
{
    MonitorSet set;
    std::string error;
    ASSERT_TRUE(set.add("R2c-iii", {}, &error)) << error;
    set.start({});
    auto b = started();
    b.run(1.0, 100, 100);
    for (const auto &r : b.rows())
        set.observe(r);
    EXPECT_EQ(set.results()[0].verdict, Verdict::NotExercised) << "no bump yet: the lamp should be grey";
    TraceBuilder more = b;
    more.run(0.3, 100, 100, ks::test::bumpCenter);
    for (size_t i = b.rows().size(); i < more.rows().size(); ++i)
        set.observe(more.rows()[i]);
    EXPECT_EQ(set.results()[0].verdict, Verdict::Pass) << "a bump for 0.3 s is still within 0.5 s";
    EXPECT_FALSE(set.results()[0].final);
    more.run(0.4, 100, 100, ks::test::bumpCenter);
    for (size_t i = b.rows().size() + 4; i < more.rows().size(); ++i)
        set.observe(more.rows()[i]);
    EXPECT_EQ(set.results()[0].verdict, Verdict::Fail) << "pushing for 0.7 s should turn the lamp red live";
}

// ---- R1 ----------------------------------------------------------------------------------------
TEST(StartupR1, PassesWhenTheRobotWaitsForPlay)
{
    auto b = started();
    b.run(2.0, 100, 100);
    EXPECT_VERDICT(judge("R1", b.rows()), Verdict::Pass);
}

TEST(StartupR1, FailsOnAWheelCommandBeforePlayWithTheMoment)
{
    TraceBuilder b;
    b.run(0.4, 0, 0).tick(50, 50).run(1.0, 0, 0).press().run(1.0, 100, 100);
    auto r = judge("R1", b.rows());
    EXPECT_VERDICT(r, Verdict::Fail);
    ASSERT_TRUE(r.failure);
    EXPECT_NEAR(r.failure->t_s, 0.40, 1e-9) << "the evidence should name the first moving tick";
    EXPECT_FALSE(r.failure->hint.empty());
}

TEST(StartupR1, ToleratesOneCentimetreAndOneDegreeOfDrift)
{
    TraceBuilder ok;
    ok.run(0.5, 0, 0).teleport({0.009, 0.0, 0.9 * kDeg}).run(0.5, 0, 0).press().tick(0, 0);
    EXPECT_VERDICT(judge("R1", ok.rows()), Verdict::Pass);
    TraceBuilder moved;
    moved.run(0.5, 0, 0).teleport({0.011, 0.0, 0.0}).run(0.5, 0, 0).press().tick(0, 0);
    EXPECT_VERDICT(judge("R1", moved.rows()), Verdict::Fail);
    TraceBuilder turned;
    turned.run(0.5, 0, 0).teleport({0.0, 0.0, 1.1 * kDeg}).run(0.5, 0, 0).press().tick(0, 0);
    EXPECT_VERDICT(judge("R1", turned.rows()), Verdict::Fail);
}

// ---- R2a ---------------------------------------------------------------------------------------
namespace {
/** Start, drive, turn by `turn_deg` in place, pause, resume, then drive straight `straight_s`. */
TraceBuilder pauseResume(double turn_deg, double straight_s)
{
    auto b = started();
    b.run(2.0, 150, 150);
    // Turning in place at 100 mm/s per wheel: 0.8696 rad/s.
    const double turnTime = std::fabs(turn_deg * kDeg) / (0.2 / 0.230);
    const int sign = turn_deg >= 0 ? 1 : -1;
    b.run(turnTime, -100 * sign, 100 * sign);
    b.press().run(1.0, 0, 0).press().run(0.3, 0, 0);
    b.run(straight_s, 150, 150);
    return b;
}
} // namespace

TEST(GroundOrientationR2a, PassesWhenTheRobotDrivesOnAtTheGroundOrientationAfterAResume)
{
    EXPECT_VERDICT(judge("R2a", pauseResume(0.0, 9.0).rows()), Verdict::Pass);
}

TEST(GroundOrientationR2a, FailsWhenTheResumedHeadingIsOffByMoreThanTenDegrees)
{
    auto r = judge("R2a", pauseResume(11.0, 9.0).rows());
    EXPECT_VERDICT(r, Verdict::Fail);
    EXPECT_VERDICT(judge("R2a", pauseResume(9.0, 9.0).rows()), Verdict::Pass);
}

TEST(GroundOrientationR2a, IsNotExercisedWithoutAPauseOrWithoutALongStraightDrive)
{
    auto b = started();
    b.run(8.0, 150, 150);
    EXPECT_VERDICT(judge("R2a", b.rows()), Verdict::NotExercised);
    EXPECT_VERDICT(judge("R2a", pauseResume(30.0, 7.5).rows()), Verdict::NotExercised);
}

TEST(GroundOrientationR2a, JudgesAPausedAvoidanceOnlyOnceTheRobotTurnsBack)
{
    const double t90 = 90.0 * kDeg / (0.2 / 0.230), t50 = 50.0 * kDeg / (0.2 / 0.230);
    // Bump, turn 90 deg away, pause and resume in the turn, escape, then drive on.
    auto avoid = [&] {
        auto b = started();
        b.run(1.0, 150, 150).tick(-100, -100, ks::test::bumpCenter).run(0.8, -100, -100);
        b.run(t90 / 2, 100, -100).press().run(1.0, 0, 0).press().run(0.3, 0, 0).run(t90 / 2, 100, -100);
        return b;
    };
    // Never turning back is not a heading "returned to": R2c-v's failure, not R2a's.
    auto never = avoid();
    never.run(10.0, 150, 150);
    EXPECT_VERDICT(judge("R2a", never.rows()), Verdict::NotExercised);
    // Turning back 50 of the 90 deg and driving on 40 deg off: the pause changed the heading.
    auto wrong = avoid();
    wrong.run(2.0, 150, 150).run(t50, -100, 100).run(10.0, 150, 150);
    EXPECT_VERDICT(judge("R2a", wrong.rows()), Verdict::Fail);
    auto right = avoid();
    right.run(2.0, 150, 150).run(t90, -100, 100).run(10.0, 150, 150);
    EXPECT_VERDICT(judge("R2a", right.rows()), Verdict::Pass);
}

// ---- R2b ---------------------------------------------------------------------------------------
TEST(DriveR2b, PassesAStraightDriveAlongTheGroundOrientation)
{
    auto b = started();
    b.run(12.0, 150, 150);
    EXPECT_VERDICT(judge("R2b", b.rows()), Verdict::Pass);
}

TEST(DriveR2b, FailsASquareDriveThatMakesLittleForwardProgress)
{
    auto b = started();
    for (int i = 0; i < 8; ++i)
        b.run(1.68, 150, 150).run(1.80, 100, -100);
    auto r = judge("R2b", b.rows());
    EXPECT_VERDICT(r, Verdict::Fail);
    ASSERT_TRUE(r.failure);
    EXPECT_NE(r.failure->detail.find("forward progress"), std::string::npos) << r.failure->detail;
}

TEST(DriveR2b, FailsAStraightDriveAtAnOffsetHeading)
{
    auto b = started();
    b.run(15.0 * kDeg / (0.2 / 0.230), -100, 100).run(12.0, 150, 150);
    auto r = judge("R2b", b.rows());
    EXPECT_VERDICT(r, Verdict::Fail);
    ASSERT_TRUE(r.failure);
    EXPECT_NE(r.failure->detail.find("mean heading error"), std::string::npos) << r.failure->detail;
}

TEST(DriveR2b, JudgesOnlyClearRunsOfTenSeconds)
{
    auto b = started();
    b.run(9.0, 150, 150);
    EXPECT_VERDICT(judge("R2b", b.rows()), Verdict::NotExercised);
    auto c = started();
    c.run(20.0, 150, 150, [](TraceRow &r) {
        if (std::fmod(r.t_s, 8.0) < 0.1)
            ks::test::bumpCenter(r);
    });
    EXPECT_VERDICT(judge("R2b", c.rows()), Verdict::NotExercised);
}

// ---- R2c-i -------------------------------------------------------------------------------------
namespace {
WorldDef tableWorld()
{
    WorldDef w;
    w.floors.push_back(square(-1.0, -1.0, 1.0, 1.0));
    return w;
}
} // namespace

TEST(CliffR2ci, FailsWhenAWheelStaysBeyondTheEdgeLongerThanTheThreshold)
{
    WorldDef w = tableWorld();
    MonitorContext ctx;
    ctx.world = &w;
    TraceBuilder b(0.08, {0.0, 0.0, 90 * kDeg});
    b.run(1.0, 0, 0).press().run(7.0, 150, 150);   // ends at y = 1.05: off the table
    auto r = judge("R2c-i", b.rows(), {}, ctx);
    EXPECT_VERDICT(r, Verdict::Fail);
    // The wheels cross y = 1.0 at 1.0 / 0.15 = 6.67 s after the press; 0.2 s of grace.
    ASSERT_TRUE(r.failure);
    EXPECT_GT(r.failure->t_s, 1.08 + 6.67 + 0.2 - 0.1);
}

TEST(CliffR2ci, PassesWhenTheRobotTurnsBackAtTheEdgeAndFailsOnAFall)
{
    WorldDef w = tableWorld();
    MonitorContext ctx;
    ctx.world = &w;
    TraceBuilder b(0.08, {0.0, 0.0, 90 * kDeg});
    b.run(1.0, 0, 0).press().run(6.0, 150, 150).tick(-100, -100, ks::test::cliffCenter).run(2.0, -100, -100);
    EXPECT_VERDICT(judge("R2c-i", b.rows(), {}, ctx), Verdict::Pass);
    TraceBuilder fell = b;
    fell.tick(0, 0, [](TraceRow &r) { r.events |= kEventFell; });
    EXPECT_VERDICT(judge("R2c-i", fell.rows(), {}, ctx), Verdict::Fail);
    // A short excursion within 0.2 s is tolerated.
    TraceBuilder brief(0.08, {0.0, 0.95, 90 * kDeg});
    brief.run(1.0, 0, 0).press().run(0.4, 150, 150).run(1.0, -150, -150);
    EXPECT_VERDICT(judge("R2c-i", brief.rows(), {}, ctx), Verdict::Pass);
}

TEST(CliffR2ci, IsNotExercisedWhenNoEdgeWasApproached)
{
    auto b = started();
    b.run(3.0, 150, 150);
    EXPECT_VERDICT(judge("R2c-i", b.rows()), Verdict::NotExercised);
}

// ---- R2c-ii ------------------------------------------------------------------------------------
TEST(WheelDropR2cii, AllowsADropOfUpToThreeSeconds)
{
    auto ok = started();
    ok.run(1.0, 100, 100).run(2.9, -100, -100, ks::test::dropLeft).run(1.0, -100, -100);
    EXPECT_VERDICT(judge("R2c-ii", ok.rows()), Verdict::Pass);
    auto bad = started();
    bad.run(1.0, 100, 100).run(3.2, -100, -100, ks::test::dropLeft);
    EXPECT_VERDICT(judge("R2c-ii", bad.rows()), Verdict::Fail);
}

TEST(WheelDropR2cii, FailsWhenItKeepsDrivingForwardOverADroppedWheel)
{
    // Backing out within 0.24 s (3 control periods) is recovering; driving on for 0.4 s is not.
    auto ok = started();
    ok.run(1.0, 100, 100).run(0.24, 100, 100, ks::test::dropLeft).run(1.0, -100, -100, ks::test::dropLeft);
    EXPECT_VERDICT(judge("R2c-ii", ok.rows()), Verdict::Pass);
    auto bad = started();
    bad.run(1.0, 100, 100).run(0.4, 100, 100, ks::test::dropLeft).run(1.0, -100, -100);
    auto r = judge("R2c-ii", bad.rows());
    EXPECT_VERDICT(r, Verdict::Fail);
    ASSERT_TRUE(r.failure);
    EXPECT_NE(r.failure->detail.find("with a wheel dropped"), std::string::npos) << r.failure->detail;
    // Turning in place over a dropped wheel is not driving on.
    auto turn = started();
    turn.run(1.0, 100, 100).run(1.0, -100, 100, ks::test::dropLeft).run(1.0, 100, 100);
    EXPECT_VERDICT(judge("R2c-ii", turn.rows()), Verdict::Pass);
}

TEST(WheelDropR2cii, FailsOnTheThirdDropIntoTheSameHazard)
{
    auto two = started();
    for (int i = 0; i < 2; ++i)
        two.run(0.5, -100, -100, ks::test::dropLeft).run(1.0, 100, 100);
    EXPECT_VERDICT(judge("R2c-ii", two.rows()), Verdict::Pass);
    auto three = two;
    three.run(0.5, -100, -100, ks::test::dropLeft).run(1.0, 100, 100);
    auto r = judge("R2c-ii", three.rows());
    EXPECT_VERDICT(r, Verdict::Fail);
    // Wheels up for less than newDropGap_s do not count as a new drop.
    auto bounce = started();
    for (int i = 0; i < 4; ++i)
        bounce.run(0.4, -100, -100, ks::test::dropLeft).run(0.24, 100, 100);
    EXPECT_VERDICT(judge("R2c-ii", bounce.rows()), Verdict::Pass);
}

// ---- R2c-iii -----------------------------------------------------------------------------------
TEST(ObjectsR2ciii, AllowsForwardCommandsIntoABumpForHalfASecond)
{
    auto ok = started();
    ok.run(1.0, 100, 100).run(0.48, 100, 100, ks::test::bumpCenter).run(1.0, -100, -100);
    EXPECT_VERDICT(judge("R2c-iii", ok.rows()), Verdict::Pass);
    auto bad = started();
    bad.run(1.0, 100, 100).run(0.64, 100, 100, ks::test::bumpCenter).run(1.0, -100, -100);
    auto r = judge("R2c-iii", bad.rows());
    EXPECT_VERDICT(r, Verdict::Fail);
    ASSERT_TRUE(r.failure);
    // Each forward command holds one control period: the 7th forward tick makes 0.56 s > 0.5 s.
    EXPECT_NEAR(r.failure->t_s, bad.rows()[14 + 13 + 6].t_s, 1e-9) << "fail at the first tick beyond 0.5 s";
}

TEST(ObjectsR2ciii, AcceptsBackingUpOrTurningHardAwayFromTheBump)
{
    auto b = started();
    b.run(1.0, 100, 100).run(2.0, -100, -100, ks::test::bumpCenter);
    b.run(2.0, 150, 50, ks::test::bumpLeft);   // arc right, away from a left bump
    EXPECT_VERDICT(judge("R2c-iii", b.rows()), Verdict::Pass);
    auto into = started();
    into.run(2.0, 50, 150, ks::test::bumpLeft);  // arc left, into the left bump
    EXPECT_VERDICT(judge("R2c-iii", into.rows()), Verdict::Fail);
}

TEST(ObjectsR2ciii, IsNotExercisedWithoutContact)
{
    auto b = started();
    b.run(3.0, 150, 150);
    EXPECT_VERDICT(judge("R2c-iii", b.rows()), Verdict::NotExercised);
}

// ---- R2c-iv ------------------------------------------------------------------------------------
TEST(RobustnessR2civ, FailsWhenTheRobotMakesNoProgressForTwentySeconds)
{
    auto b = started();
    b.run(2.0, 150, 150).tick(-100, -100, ks::test::bumpCenter).frozen(true).run(21.0, 0, 0);
    auto r = judge("R2c-iv", b.rows());
    EXPECT_VERDICT(r, Verdict::Fail);
    auto ok = started();
    ok.run(2.0, 150, 150).tick(-100, -100, ks::test::bumpCenter).frozen(true).run(19.0, 0, 0);
    EXPECT_VERDICT(judge("R2c-iv", ok.rows()), Verdict::Pass);
}

TEST(RobustnessR2civ, FailsWhenAnAvoidanceMonitorFailsAndStopsCheckingAtTheGoal)
{
    auto b = started();
    b.run(1.0, 100, 100).run(1.0, 100, 100, ks::test::bumpCenter);
    auto r = judge("R2c-iv", b.rows());
    EXPECT_VERDICT(r, Verdict::Fail);
    ASSERT_TRUE(r.failure);
    EXPECT_NE(r.failure->detail.find("R2c-iii"), std::string::npos) << r.failure->detail;
    // Judged alongside R2c-iii, the push is R2c-iii's failure only: it is charged once.
    auto both = evaluateTrace({"R2c-iii", "R2c-iv"}, {}, {}, b.rows(), {b.rows().back().t_s, false, ""}, nullptr);
    ASSERT_EQ(both.size(), 2u);
    EXPECT_EQ(both[0].verdict, Verdict::Fail) << "R2c-iii reports the push";
    EXPECT_NE(both[1].verdict, Verdict::Fail) << "R2c-iv must not charge the push R2c-iii already reports";

    MonitorContext ctx;
    GoalDef goal;
    goal.outline = square(0.1, -0.5, 1.0, 0.5);
    ctx.goal = goal;
    auto g = started();
    g.run(2.0, 150, 150).tick(-100, -100, ks::test::bumpCenter).frozen(true).run(25.0, 0, 0);
    EXPECT_VERDICT(judge("R2c-iv", g.rows(), {}, ctx), Verdict::Pass);
}

// ---- R2c-v -------------------------------------------------------------------------------------
namespace {
/** Bump, back up, turn away 60 deg, drive `out_s`, then optionally turn back and drive on. */
TraceBuilder avoidance(bool turnBack, double after_s)
{
    auto b = started();
    const double t60 = 60.0 * kDeg / (0.2 / 0.230);
    b.run(1.0, 150, 150).tick(-100, -100, ks::test::bumpCenter).run(0.8, -100, -100);
    b.run(t60, 100, -100).run(2.0, 150, 150);
    if (turnBack)
        b.run(t60, -100, 100);
    b.run(after_s, 150, 150);
    return b;
}
} // namespace

TEST(ReorientationR2cv, PassesWhenTheRobotReturnsToTheGroundOrientation)
{
    EXPECT_VERDICT(judge("R2c-v", avoidance(true, 3.0).rows()), Verdict::Pass);
}

TEST(ReorientationR2cv, FailsFifteenSecondsAfterTheEventWithoutReturning)
{
    auto r = judge("R2c-v", avoidance(false, 14.0).rows());
    EXPECT_VERDICT(r, Verdict::Fail);
    ASSERT_TRUE(r.failure);
    auto early = judge("R2c-v", avoidance(false, 9.0).rows());
    EXPECT_VERDICT(early, Verdict::NotExercised);
}

TEST(ReorientationR2cv, DoesNotCountPausedTime)
{
    auto b = started();
    const double t60 = 60.0 * kDeg / (0.2 / 0.230);
    b.run(1.0, 150, 150).tick(-100, -100, ks::test::bumpCenter).run(t60, 100, -100);
    b.press().run(20.0, 0, 0).press().run(0.2, 0, 0).run(2.0, 150, 150).run(t60, -100, 100).run(3.0, 150, 150);
    EXPECT_VERDICT(judge("R2c-v", b.rows()), Verdict::Pass);
}

// ---- R3 ----------------------------------------------------------------------------------------
TEST(PauseResumeR3, PassesAnImmediateStopAndAPromptResume)
{
    auto b = started();
    b.run(2.0, 150, 150).press().tick(0, 0).run(2.0, 0, 0).press().tick(0, 0).tick(0, 0).run(2.0, 150, 150);
    EXPECT_VERDICT(judge("R3", b.rows()), Verdict::Pass);
}

TEST(PauseResumeR3, AllowsTwoControlPeriodsToStop)
{
    auto ok = started();
    ok.run(2.0, 150, 150).press().tick(150, 150).tick(150, 150).run(2.0, 0, 0);
    EXPECT_VERDICT(judge("R3", ok.rows()), Verdict::Pass);
    auto bad = started();
    bad.run(2.0, 150, 150).press().tick(150, 150).tick(150, 150).tick(150, 150).run(2.0, 0, 0);
    auto r = judge("R3", bad.rows());
    EXPECT_VERDICT(r, Verdict::Fail);
}

TEST(PauseResumeR3, FailsWhenTheRobotIgnoresThePauseOrMovesWhilePaused)
{
    auto ignore = started();
    ignore.run(2.0, 150, 150).press().run(3.0, 150, 150);
    EXPECT_VERDICT(judge("R3", ignore.rows()), Verdict::Fail);
    auto creep = started();
    creep.run(2.0, 150, 150).press().run(1.0, 0, 0).tick(20, 20).run(1.0, 0, 0);
    EXPECT_VERDICT(judge("R3", creep.rows()), Verdict::Fail);
    // True speed still above 5 mm/s 0.5 s after the press (coasting robot) also fails.
    auto coast = started();
    coast.run(2.0, 150, 150).press().tick(0, 0).run(1.0, 0, 0, [](TraceRow &r) { r.forwardSpeed_m_s = 0.05; });
    EXPECT_VERDICT(judge("R3", coast.rows()), Verdict::Fail);
}

TEST(PauseResumeR3, FailsWhenTheNextPressDoesNotResumeWithinTwoSeconds)
{
    auto ok = started();
    ok.run(2.0, 150, 150).press().run(2.0, 0, 0).press().run(1.84, 0, 0).run(1.0, 150, 150);
    EXPECT_VERDICT(judge("R3", ok.rows()), Verdict::Pass);
    auto late = started();
    late.run(2.0, 150, 150).press().run(2.0, 0, 0).press().run(2.24, 0, 0).run(1.0, 150, 150);
    EXPECT_VERDICT(judge("R3", late.rows()), Verdict::Fail);
    auto none = started();
    none.run(3.0, 150, 150);
    EXPECT_VERDICT(judge("R3", none.rows()), Verdict::NotExercised);
}

// ---- R4a ---------------------------------------------------------------------------------------
TEST(TurnaboutR4a, AllowsUpTo180DegreesInPlace)
{
    const double w = 0.2 / 0.230;  // rad/s at +-100 mm/s
    auto ok = started();
    ok.run(170.0 * kDeg / w, -100, 100).run(1.0, 150, 150);
    EXPECT_VERDICT(judge("R4a", ok.rows()), Verdict::Pass);
    auto bad = started();
    bad.run(190.0 * kDeg / w, -100, 100);
    EXPECT_VERDICT(judge("R4a", bad.rows()), Verdict::Fail);
}

TEST(TurnaboutR4a, CountsEachDirectionAndEachStopSeparately)
{
    const double w = 0.2 / 0.230;
    auto b = started();
    b.run(120.0 * kDeg / w, -100, 100).run(120.0 * kDeg / w, 100, -100);
    b.run(120.0 * kDeg / w, -100, 100).run(0.5, 150, 150).run(120.0 * kDeg / w, -100, 100);
    EXPECT_VERDICT(judge("R4a", b.rows()), Verdict::Pass);
    auto arc = started();
    arc.run(20.0, 0, 100);  // a circle with 50 mm/s forward speed is not in place
    EXPECT_VERDICT(judge("R4a", arc.rows()), Verdict::NotExercised);
}

// ---- R4b ---------------------------------------------------------------------------------------
TEST(ChatteringR4b, AllowsFourDirectionFlipsInTwoSeconds)
{
    auto ok = started();
    ok.run(1.0, 100, 100);
    ok.run(0.4, -100, 100).run(0.4, 100, -100).run(0.4, -100, 100).run(3.0, 100, 100);
    EXPECT_VERDICT(judge("R4b", ok.rows()), Verdict::Pass);
    auto bad = started();
    bad.run(1.0, 100, 100);
    for (int i = 0; i < 6; ++i)
        bad.run(0.16, -100, 100).run(0.16, 100, -100);
    EXPECT_VERDICT(judge("R4b", bad.rows()), Verdict::Fail);
}

TEST(ChatteringR4b, FailsOnMoreThanTenStateChangesInTwoSeconds)
{
    int k = 0;
    auto ok = started();
    ok.run(2.0, 100, 100, [&](TraceRow &r) { r.state = (k++ / 3) % 2; });  // a change every 0.24 s
    EXPECT_VERDICT(judge("R4b", ok.rows()), Verdict::Pass);
    k = 0;
    auto bad = started();
    bad.run(2.0, 100, 100, [&](TraceRow &r) { r.state = (k++ / 2) % 2; });  // every 0.16 s
    EXPECT_VERDICT(judge("R4b", bad.rows()), Verdict::Fail);
}

// ---- R4c ---------------------------------------------------------------------------------------
TEST(TerminationR4c, PassesACleanRunAndFailsAnAbnormalEndWithItsMessage)
{
    auto b = started();
    b.run(2.0, 100, 100);
    EXPECT_VERDICT(judge("R4c", b.rows()), Verdict::Pass);
    RunEndInfo end{b.time(), true, "abnormal termination at t = 3.08 s (SIGSEGV: segmentation fault)"};
    auto r = judge("R4c", b.rows(), {}, {}, end);
    EXPECT_VERDICT(r, Verdict::Fail);
    ASSERT_TRUE(r.failure);
    EXPECT_NE(r.failure->detail.find("SIGSEGV"), std::string::npos) << r.failure->detail;
    auto f = started();
    f.tick(0, 0, [](TraceRow &row) {
        row.faults = KS_FAULT_OUT_OF_RANGE;
        row.events |= kEventFault;
    });
    EXPECT_VERDICT(judge("R4c", f.rows()), Verdict::Fail);
}

// ---- R4d ---------------------------------------------------------------------------------------
TEST(HuggingR4d, FailsOnTheThirdContactWithTheSameObstacleWithinThirtySeconds)
{
    auto two = started();
    for (int i = 0; i < 2; ++i)
        two.run(0.3, 100, 100, ks::test::bumpCenter).run(3.0, -100, -100);
    EXPECT_VERDICT(judge("R4d", two.rows()), Verdict::Pass);
    auto three = two;
    three.run(0.3, 100, 100, ks::test::bumpCenter);
    EXPECT_VERDICT(judge("R4d", three.rows()), Verdict::Fail);
    auto spread = started();
    for (int i = 0; i < 3; ++i)
        spread.run(0.3, 100, 100, ks::test::bumpCenter).run(15.0, -100, -100);
    EXPECT_VERDICT(judge("R4d", spread.rows()), Verdict::Pass);
}

TEST(HuggingR4d, CountsObstaclesSeparatelyAndMergesBounces)
{
    int k = 0;
    auto b = started();
    for (int i = 0; i < 4; ++i)
        b.run(0.3, 100, 100, [&](TraceRow &r) { ks::test::bumpCenter(r); r.contactObstacle = k % 2; })
            .run(2.0, -100, -100, [&](TraceRow &) {})
            .tick(0, 0, [&](TraceRow &) { ++k; });
    EXPECT_VERDICT(judge("R4d", b.rows()), Verdict::Pass);
    auto bounce = started();
    for (int i = 0; i < 5; ++i)
        bounce.run(0.16, 100, 100, ks::test::bumpCenter).run(0.16, -100, -100);
    EXPECT_VERDICT(judge("R4d", bounce.rows()), Verdict::Pass);
}

// ---- R4e and P-goal ----------------------------------------------------------------------------
TEST(TimelinessR4e, ChecksTheGoalBudgetFromTheFirstPress)
{
    MonitorContext ctx;
    GoalDef goal;
    goal.outline = square(1.5, -0.5, 2.5, 0.5);
    goal.within_s = 12.0;
    ctx.goal = goal;
    auto ok = started();
    ok.run(11.0, 150, 150);  // reaches x = 1.5 after 10 s
    EXPECT_VERDICT(judge("R4e", ok.rows(), {}, ctx), Verdict::Pass);
    auto slow = started();
    slow.run(14.0, 100, 100);  // x = 1.5 after 15 s
    auto r = judge("R4e", slow.rows(), {}, ctx);
    EXPECT_VERDICT(r, Verdict::Fail);
    ASSERT_TRUE(r.failure);
    EXPECT_NEAR(r.failure->t_s - 1.04, 12.0, 0.1) << "the failing moment is when the budget ran out";
    RunEndInfo crash{5.0, true, "crash"};
    auto c = started();
    c.run(4.0, 150, 150);
    EXPECT_VERDICT(judge("R4e", c.rows(), {}, ctx, crash), Verdict::NotExercised);
}

TEST(TimelinessR4e, WithoutAGoalNeedsThirtyMillimetresPerSecondOfProgress)
{
    auto ok = started();
    ok.run(12.0, 32, 32);
    EXPECT_VERDICT(judge("R4e", ok.rows()), Verdict::Pass);
    auto slow = started();
    slow.run(12.0, 28, 28);
    EXPECT_VERDICT(judge("R4e", slow.rows()), Verdict::Fail);
}

TEST(CourseGoal, UsesItsOwnFortySecondBudgetAndNeedsAGoal)
{
    MonitorContext ctx;
    GoalDef goal;
    goal.outline = square(5.5, -0.5, 6.5, 0.5);
    goal.within_s = 100.0;
    ctx.goal = goal;
    auto ok = started();
    ok.run(39.0, 150, 150);   // x = 5.5 at 36.7 s
    EXPECT_VERDICT(judge("P-goal", ok.rows(), {}, ctx), Verdict::Pass);
    auto late = started();
    late.run(45.0, 120, 120);  // x = 5.5 at 45.8 s
    auto r = judge("P-goal", late.rows(), {}, ctx);
    EXPECT_VERDICT(r, Verdict::Fail);
    ASSERT_TRUE(r.failure);
    EXPECT_EQ(r.failure->hint, "couldn't avoid obstacle on time");
    EXPECT_VERDICT(judge("P-goal", ok.rows()), Verdict::NotExercised);
}

// ---- course navigation checks ------------------------------------------------------------------
TEST(CourseRebump, FailsABumpHalfASecondToFourSecondsAfterTheLastOne)
{
    auto bad = started();
    bad.run(0.3, 100, 100, ks::test::bumpCenter).run(2.0, -100, -100).run(0.3, 100, 100, ks::test::bumpCenter);
    auto r = judge("P-rebump", bad.rows());
    EXPECT_VERDICT(r, Verdict::Fail);
    ASSERT_TRUE(r.failure);
    EXPECT_EQ(r.failure->hint, "not backing up enough");
    auto ok = started();
    ok.run(0.3, 100, 100, ks::test::bumpCenter).run(4.2, -100, -100).run(0.3, 100, 100, ks::test::bumpCenter);
    EXPECT_VERDICT(judge("P-rebump", ok.rows()), Verdict::Pass);
}

TEST(CourseAlternate, FailsLeftThenRightBumpsWithinTenSeconds)
{
    auto bad = started();
    bad.run(0.3, 0, 0, ks::test::bumpLeft).run(5.0, 100, 100).run(0.3, 0, 0, ks::test::bumpRight);
    EXPECT_VERDICT(judge("P-alternate", bad.rows()), Verdict::Fail);
    auto ok = started();
    ok.run(0.3, 0, 0, ks::test::bumpLeft).run(10.5, 100, 100).run(0.3, 0, 0, ks::test::bumpRight);
    EXPECT_VERDICT(judge("P-alternate", ok.rows()), Verdict::Pass);
}

TEST(CourseStick, FailsABumperHeldForFiveSeconds)
{
    auto ok = started();
    ok.run(4.8, 0, 0, ks::test::bumpCenter).run(1.0, -100, -100);
    EXPECT_VERDICT(judge("P-stick", ok.rows()), Verdict::Pass);
    auto bad = started();
    bad.run(5.2, 0, 0, ks::test::bumpCenter);
    auto r = judge("P-stick", bad.rows());
    EXPECT_VERDICT(r, Verdict::Fail);
    EXPECT_EQ(r.failure->hint, "sticks against obstacle");
}

TEST(CourseEndAngle, RequiresTheHeadingWithinFifteenDegreesAtTheEnd)
{
    // +-20 mm/s per wheel turns 0.797 deg per 80 ms tick: 18 ticks = 14.3 deg, 20 ticks = 15.9 deg.
    auto ok = started();
    ok.run(18 * 0.08, -20, 20).run(1.0, 0, 0);
    EXPECT_VERDICT(judge("P-end-angle", ok.rows()), Verdict::Pass);
    auto bad = started();
    bad.run(20 * 0.08, -20, 20).run(1.0, 0, 0);
    auto r = judge("P-end-angle", bad.rows());
    EXPECT_VERDICT(r, Verdict::Fail);
    EXPECT_EQ(r.failure->hint, "wrong orientation");
}

TEST(CourseCircling, FailsAFullTurnNearOnePlace)
{
    const double w = 0.2 / 0.230;
    auto bad = started();
    bad.run(365.0 * kDeg / w, -100, 100);
    EXPECT_VERDICT(judge("P-circling", bad.rows()), Verdict::Fail);
    auto ok = started();
    ok.run(300.0 * kDeg / w, -100, 100).run(2.0, 150, 150);
    EXPECT_VERDICT(judge("P-circling", ok.rows()), Verdict::Pass);
    auto wide = started();
    wide.run(40.0, 100, 150);  // a 0.58 m radius circle keeps leaving the 0.5 m neighbourhood
    EXPECT_VERDICT(judge("P-circling", wide.rows()), Verdict::NotExercised);
}

// ---- hill checks -------------------------------------------------------------------------------
namespace {
WorldDef hillWorld()
{
    WorldDef w;
    RampDef ramp;
    ramp.outline = square(1.0, -2.0, 5.0, 2.0);
    ramp.slope_deg = 5.0;
    ramp.direction_rad = 0.0;  // uphill = +x
    w.ramps.push_back(ramp);
    return w;
}
/** Drives at heading yaw; z and pitch follow a 5 deg ramp that starts at x = 1. */
TraceBuilder climb(double yaw_deg, double seconds)
{
    TraceBuilder b(0.08, {0.0, 0.0, yaw_deg * kDeg});
    b.run(1.0, 0, 0).press().run(seconds, 150, 150, [](TraceRow &r) {
        const double s = std::tan(5.0 * kDeg);
        r.z_m = std::max(0.0, (r.pose.x_m - 1.0) * s);
        r.pitch_rad = r.pose.x_m > 1.0 ? std::atan(s * std::cos(r.pose.yaw_rad)) : 0.0;
    });
    return b;
}
} // namespace

TEST(HillTop, PassesWhenTheTopIsReachedInTime)
{
    EXPECT_VERDICT(judge("H-top", climb(0.0, 40.0).rows()), Verdict::Pass);
    EXPECT_VERDICT(judge("H-top", climb(0.0, 40.0).rows(), {{"within_s", 20.0}}), Verdict::Fail);
}

TEST(HillUphill, FailsClimbingAtAnAngleToTheSlope)
{
    WorldDef w = hillWorld();
    MonitorContext ctx;
    ctx.world = &w;
    EXPECT_VERDICT(judge("H-uphill", climb(20.0, 20.0).rows(), {}, ctx), Verdict::Pass);
    auto r = judge("H-uphill", climb(30.0, 20.0).rows(), {}, ctx);
    EXPECT_VERDICT(r, Verdict::Fail);
    EXPECT_EQ(r.failure->hint, "never reorients uphill");
}

TEST(HillDownhill, FailsDrivingNoseDownForFiveSeconds)
{
    TraceBuilder b(0.08);
    b.run(1.0, 0, 0).press().run(5.2, 100, 100, [](TraceRow &r) { r.pitch_rad = -3.0 * kDeg; });
    auto r = judge("H-downhill", b.rows());
    EXPECT_VERDICT(r, Verdict::Fail);
    EXPECT_EQ(r.failure->hint, "check accel X/Y signs");
    // Exercised once the robot has been at the top (z > 0.3 m); 4.8 s nose-down there passes.
    TraceBuilder ok(0.08);
    ok.run(1.0, 0, 0).press().run(4.8, 100, 100, [](TraceRow &row) {
        row.pitch_rad = -3.0 * kDeg;
        row.z_m = 0.35;
    });
    ok.run(1.0, -100, 100);
    EXPECT_VERDICT(judge("H-downhill", ok.rows()), Verdict::Pass);
}

// ---- behaviours fixed while tuning on the fixtures -----------------------------------------------
TEST(WheelDropR2cii, IsExercisedByACliffSensorOverAHoleAndIgnoresDropsAtFloorEdges)
{
    WorldDef w;
    w.floors.push_back(square(-5.0, -5.0, 5.0, 5.0));
    HoleDef hole;
    hole.outline = square(1.0, -0.3, 1.3, 0.3);
    w.holes.push_back(hole);
    MonitorContext ctx;
    ctx.world = &w;
    // The centre cliff sensor (0.156 m ahead) reaches the hole at x = 0.844; the robot backs off.
    TraceBuilder seen(0.08, {0.6, 0.0, 0.0});
    seen.run(1.0, 0, 0).press().run(1.68, 150, 150).run(1.0, -100, -100, ks::test::cliffCenter);
    EXPECT_VERDICT(judge("R2c-ii", seen.rows(), {}, ctx), Verdict::Pass);
    // Dropped wheels at the floor's edge (no hole there) are the cliff monitor's business.
    TraceBuilder edge(0.08, {4.9, 0.0, 0.0});
    edge.run(1.0, 0, 0).press().run(4.0, 0, 0, ks::test::dropLeft);
    EXPECT_VERDICT(judge("R2c-ii", edge.rows(), {}, ctx), Verdict::NotExercised);
}

TEST(ReorientationR2cv, CountsOnlyTimeSpentDriving)
{
    auto b = started();
    b.run(1.0, 150, 150).tick(-100, -100, ks::test::bumpCenter).run(20.0, 0, 0);
    EXPECT_VERDICT(judge("R2c-v", b.rows()), Verdict::NotExercised);
}

TEST(RobustnessR2civ, CountsMovingAboutAsProgressButNotJitterInPlace)
{
    auto moving = started();
    moving.run(1.0, 150, 150).tick(-100, -100, ks::test::bumpCenter);
    for (int i = 0; i < 6; ++i)
        moving.run(4.0, 150, 150).run(4.0, -150, -150);  // back and forth over 0.6 m
    EXPECT_VERDICT(judge("R2c-iv", moving.rows()), Verdict::Pass);
    auto jitter = started();
    jitter.run(1.0, 150, 150).tick(-100, -100, ks::test::bumpCenter);
    for (int i = 0; i < 14; ++i)
        jitter.run(0.8, 150, 150).run(0.8, -150, -150);  // back and forth over 0.12 m
    EXPECT_VERDICT(judge("R2c-iv", jitter.rows()), Verdict::Fail);
}

// ---- loopholes closed in 0.3.0 (docs/grading.md, "Loopholes closed") ------------------------------
TEST(PauseResumeR3, APressWhileTheRobotStandsStillDoesNotExerciseTheStopNorTheResume)
{
    // Stopped for good 2 s before the pause press: neither "stops at once" nor "resumes" applies.
    auto still = started();
    still.run(2.0, 150, 150).run(2.0, 0, 0).press().run(3.0, 0, 0).press().run(5.0, 0, 0);
    auto r = judge("R3", still.rows());
    EXPECT_VERDICT(r, Verdict::NotExercised);
    EXPECT_NE(r.note.find("stood still"), std::string::npos) << r.note;
    // Moving off during such a pause is still a failure.
    auto creep = started();
    creep.run(2.0, 0, 0).press().run(1.0, 0, 0).run(1.0, 50, 50);
    EXPECT_VERDICT(judge("R3", creep.rows()), Verdict::Fail);
    // Turning in place counts as moving at the press.
    auto turning = started();
    turning.run(2.0, -100, 100).press().run(2.0, 0, 0).press().run(3.0, 0, 0);
    EXPECT_VERDICT(judge("R3", turning.rows()), Verdict::Fail);
}

TEST(DriveR2b, FailsARobotThatNeverMovesButPassesASlowOne)
{
    auto still = started();
    still.run(12.0, 0, 0);
    auto r = judge("R2b", still.rows());
    EXPECT_VERDICT(r, Verdict::Fail);
    ASSERT_TRUE(r.failure);
    EXPECT_NE(r.failure->detail.find("mm/s"), std::string::npos) << r.failure->detail;
    auto slow = started();
    slow.run(12.0, 20, 20);  // 20 mm/s: too slow for R4e, but it drives forward
    EXPECT_VERDICT(judge("R2b", slow.rows()), Verdict::Pass);
}

TEST(ObjectsR2ciii, AddsUpPushesInBurstsWhileTheSameContactLasts)
{
    // Stop three ticks, push one, ... while the bumper stays pressed: 7 pushes = 0.56 s fails.
    auto bursts = [](int pushes) {
        auto b = started();
        b.run(1.0, 100, 100);
        for (int i = 0; i < pushes; ++i)
            b.run(0.24, 0, 0, ks::test::bumpCenter).tick(150, 150, ks::test::bumpCenter);
        b.run(1.0, -100, -100);
        return b;
    };
    EXPECT_VERDICT(judge("R2c-iii", bursts(6).rows()), Verdict::Pass);
    auto r = judge("R2c-iii", bursts(7).rows());
    EXPECT_VERDICT(r, Verdict::Fail);
    ASSERT_TRUE(r.failure);
    EXPECT_NE(r.failure->detail.find("7 ticks"), std::string::npos) << r.failure->detail;
    // The same pushes spread over separate contacts (bumper released between them) pass.
    auto separate = started();
    separate.run(1.0, 100, 100);
    for (int i = 0; i < 10; ++i)
        separate.tick(150, 150, ks::test::bumpCenter).run(0.4, -100, -100);
    EXPECT_VERDICT(judge("R2c-iii", separate.rows()), Verdict::Pass);
}

TEST(ReorientationR2cv, StartsTheFifteenSecondsWhenTheManoeuvreHasEnded)
{
    // 14 s of slow backing up and turning away, then 2 s out, turn back, drive on: returned within
    // ~4 s of clear driving (it was 18 s after the event).
    const double w20 = 0.04 / 0.230;  // yaw rate at +-20 mm/s per wheel
    auto slow = started();
    slow.run(1.0, 150, 150).tick(-20, -20, ks::test::bumpCenter).run(6.0, -20, -20);
    slow.run(60.0 * kDeg / w20, 20, -20).run(2.0, 150, 150).run(60.0 * kDeg / (0.2 / 0.230), -100, 100);
    slow.run(3.0, 150, 150);
    EXPECT_VERDICT(judge("R2c-v", slow.rows()), Verdict::Pass);
    // A manoeuvre that never drives forward again ends after within_s: backing away for ever fails.
    auto reverse = started();
    reverse.run(1.0, 150, 150).tick(-100, -100, ks::test::bumpCenter).run(31.0, -100, -100);
    EXPECT_VERDICT(judge("R2c-v", reverse.rows()), Verdict::Fail);
}

TEST(HillDownhill, IsNotExercisedByARobotThatNeverReachesTheTop)
{
    TraceBuilder b(0.08);
    b.run(1.0, 0, 0).press().run(20.0, 100, 100, [](TraceRow &r) {
        r.pitch_rad = 3.0 * kDeg;
        r.z_m = 0.2;
    });
    auto r = judge("H-downhill", b.rows());
    EXPECT_VERDICT(r, Verdict::NotExercised);
    EXPECT_NE(r.note.find("top"), std::string::npos) << r.note;
}

TEST(CliffR2ci, IsNotExercisedByACliffSensorOverAHole)
{
    WorldDef w;  // no floor edges (infinite floor), one hole
    HoleDef hole;
    hole.outline = square(1.0, -0.3, 1.3, 0.3);
    w.holes.push_back(hole);
    MonitorContext ctx;
    ctx.world = &w;
    TraceBuilder seen(0.08, {0.6, 0.0, 0.0});
    // The centre cliff sensor (0.156 m ahead) is over the hole at x = 1.012 for one tick.
    seen.run(1.0, 0, 0).press().run(1.76, 150, 150).tick(-100, -100, ks::test::cliffCenter).run(1.0, -100, -100);
    EXPECT_VERDICT(judge("R2c-i", seen.rows(), {}, ctx), Verdict::NotExercised);
}

// ---- thresholds on the control-period grid ------------------------------------------------------
// A duration that is a whole number of periods equal to a threshold compares equal to it, with any
// period; inclusive/exclusive as docs/grading.md's threshold table says.
namespace {
/** Bump for 0.3 s, released for `gapTicks` ticks, bump again, at `period`. */
TraceBuilder rebump(double period, int gapTicks)
{
    TraceBuilder b(period);
    b.run(1.0, 0, 0).press().tick(0, 0);
    b.run(0.3, 100, 100, ks::test::bumpCenter);
    for (int i = 0; i < gapTicks; ++i)
        b.tick(-100, -100);
    b.run(0.3, 100, 100, ks::test::bumpCenter);
    return b;
}
} // namespace

TEST(ThresholdGrid, ARebumpGapOfExactlyFourSecondsIsNotQuickAndHalfASecondIs)
{
    for (double period : {0.08, 0.1, 0.05, 0.02}) {
        const int four = int(std::lround(4.0 / period));
        EXPECT_VERDICT(judge("P-rebump", rebump(period, four).rows()), Verdict::Pass);
        EXPECT_VERDICT(judge("P-rebump", rebump(period, four - 1).rows()), Verdict::Fail);
        const double half = 0.5 / period;
        if (std::fabs(half - std::round(half)) < 1e-9) {  // 0.5 s on the grid: inclusive
            EXPECT_VERDICT(judge("P-rebump", rebump(period, int(std::lround(half))).rows()), Verdict::Fail);
            EXPECT_VERDICT(judge("P-rebump", rebump(period, int(std::lround(half)) - 1).rows()), Verdict::Pass);
        }
    }
}

TEST(ThresholdGrid, PushingForExactlyHalfASecondPasses)
{
    for (double period : {0.1, 0.05, 0.02}) {
        const int n = int(std::lround(0.5 / period));
        MonitorContext ctx;
        ctx.controlPeriod_s = period;
        auto ok = started(period);
        ok.run(1.0, 100, 100);
        for (int i = 0; i < n; ++i)
            ok.tick(100, 100, ks::test::bumpCenter);
        ok.run(1.0, -100, -100);
        EXPECT_VERDICT(judge("R2c-iii", ok.rows(), {}, ctx), Verdict::Pass) << "period " << period;
        auto bad = started(period);
        bad.run(1.0, 100, 100);
        for (int i = 0; i < n + 1; ++i)
            bad.tick(100, 100, ks::test::bumpCenter);
        bad.run(1.0, -100, -100);
        EXPECT_VERDICT(judge("R2c-iii", bad.rows(), {}, ctx), Verdict::Fail) << "period " << period;
    }
}

TEST(ThresholdGrid, HeldOrWithinThresholdsAreInclusive)
{
    for (double period : {0.1, 0.08, 0.05}) {
        const int five = int(std::lround(5.0 / period));
        // P-stick: a bumper held 5.00 s (first to last pressed row) fails, one period less passes.
        TraceBuilder held(period);
        held.run(1.0, 0, 0).press().tick(0, 0);
        for (int i = 0; i <= five; ++i)
            held.tick(0, 0, ks::test::bumpCenter);
        EXPECT_VERDICT(judge("P-stick", held.rows()), Verdict::Fail) << "period " << period;
        TraceBuilder shorter(period);
        shorter.run(1.0, 0, 0).press().tick(0, 0);
        for (int i = 0; i < five; ++i)
            shorter.tick(0, 0, ks::test::bumpCenter);
        shorter.run(1.0, -100, -100);
        EXPECT_VERDICT(judge("P-stick", shorter.rows()), Verdict::Pass) << "period " << period;
        // R3: not moving exactly 2.00 s after the resume press is still in time.
        const int two = int(std::lround(2.0 / period));
        auto resume = [&](int stillTicks) {
            TraceBuilder b(period);
            b.run(1.0, 0, 0).press().tick(0, 0).run(2.0, 150, 150).press().run(2.0, 0, 0).press();
            b.tick(0, 0);  // the press row
            for (int i = 0; i < stillTicks; ++i)
                b.tick(0, 0);
            b.run(1.0, 150, 150);
            return b;
        };
        EXPECT_VERDICT(judge("R3", resume(two - 1).rows()), Verdict::Pass) << "period " << period;
        EXPECT_VERDICT(judge("R3", resume(two + 1).rows()), Verdict::Fail) << "period " << period;
    }
}

TEST(ThresholdGrid, AlternateBumpsExactlyTenSecondsApartFail)
{
    for (double period : {0.1, 0.08, 0.05}) {
        const int ten = int(std::lround(10.0 / period));
        auto at = [&](int ticks) {
            TraceBuilder b(period);
            b.run(1.0, 0, 0).press().tick(0, 0).tick(0, 0, ks::test::bumpLeft);
            for (int i = 1; i < ticks; ++i)
                b.tick(100, 100);
            b.tick(0, 0, ks::test::bumpRight);
            return b;
        };
        EXPECT_VERDICT(judge("P-alternate", at(ten).rows()), Verdict::Fail) << "period " << period;
        EXPECT_VERDICT(judge("P-alternate", at(ten + 1).rows()), Verdict::Pass) << "period " << period;
    }
}
