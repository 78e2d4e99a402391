// test_template.cpp - the bundled template drives its square; runs are deterministic (golden hashes).
#include <gtest/gtest.h>

#include <cinttypes>

#include "bump_turn.h"
#include "sim_test_util.h"

// Two copies of resources/controllers/template.c, renamed at compile time (tests/sim/CMakeLists.txt).
extern "C" void ks_template_square(const int16_t, const int32_t, const int32_t, const KobukiSensors_t,
                                   const accelerometer_t, int16_t *const, int16_t *const, const bool);
extern "C" void ks_template_golden(const int16_t, const int32_t, const int32_t, const KobukiSensors_t,
                                   const accelerometer_t, int16_t *const, int16_t *const, const bool);

using namespace ks::sim;
using namespace ks::sim::test;

namespace {

/*
 * Golden trace hashes. They change whenever the model changes on purpose (a parameter, a sensor
 * model, the physics step): then run
 *     KS_PRINT_GOLDEN=1 ./build/dev/tests/sim/ks_sim_tests --gtest_filter='Determinism.*'
 * check that the change is intended, and paste the printed values here (and say so in the commit).
 */
constexpr uint64_t kGoldenBumpTurnCourse = 0x2a6c2b387b9234ac;
constexpr uint64_t kGoldenTemplateCourse = 0x0697f23bbd4bc7d8;

void reportGolden(const char *name, uint64_t value)
{
    if (std::getenv("KS_PRINT_GOLDEN"))
        std::printf("golden %s = 0x%016" PRIx64 "\n", name, value);
}

std::vector<TraceRow> bumpTurnRun(const WorldDef &w, const SimConfig &c, double duration_s)
{
    g_bumpTurn = BumpTurnState{};
    Simulation sim(w, c, bumpTurnController);
    std::vector<TraceRow> rows;
    while (sim.time_s() < duration_s - 1e-9)
        rows.push_back(sim.tick());
    return rows;
}

WorldDef bundled(const std::string &name)
{
    Diagnostics d;
    std::optional<WorldDef> w = resolveWorld(name, d);
    EXPECT_TRUE(w.has_value()) << "bundled world " << name << " should load: "
                               << (d.empty() ? "" : d[0].format());
    return w ? *w : WorldDef{};
}

} // namespace

TEST(Template, DrivesItsSquareAndReturnsToTheStart)
{
    const WorldDef w = bundled("empty");
    SimConfig c;
    c.presses = {PressDef{0, 0.5, 0.25}};
    Simulation sim(w, c, ks_template_square);
    int turnsDone = 0;
    bool turning = false;
    double farthest = 0.0;
    const Pose start = sim.lastRow().pose;
    while (turnsDone < 4 && sim.time_s() < 60.0) {
        const TraceRow &r = sim.tick();
        if (r.t_s < 0.75) {
            EXPECT_EQ(r.leftCmd_mm_s, 0) << "the template must wait for Play (at t = " << r.t_s << " s)";
        }
        const bool turnNow = r.leftCmd_mm_s == 100 && r.rightCmd_mm_s == -100;
        if (turning && !turnNow)
            ++turnsDone;
        turning = turnNow;
        farthest = std::max(farthest, std::hypot(r.pose.x_m - start.x_m, r.pose.y_m - start.y_m));
    }
    ASSERT_EQ(turnsDone, 4) << "the template should make four turns within 60 s";
    const Pose end = sim.lastRow().pose;
    const double back = std::hypot(end.x_m - start.x_m, end.y_m - start.y_m);
    EXPECT_GT(farthest, 0.3) << "the square's diagonal is about 0.35 m";
    EXPECT_LT(back, 0.15) << "after one lap the template should be within 15 cm of the start, is "
                          << back << " m away";
}

TEST(Determinism, TwoRunsGiveIdenticalRowsAndTheGoldenHash)
{
    const WorldDef w = bundled("obstacle-course");
    SimConfig c;
    c.seed = 42;
    const auto a = bumpTurnRun(w, c, 60.0);
    const auto b = bumpTurnRun(w, c, 60.0);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(traceHash(a), traceHash(b)) << "same world, seed and inputs must give the same trace";
    c.seed = 43;
    EXPECT_NE(traceHash(a), traceHash(bumpTurnRun(w, c, 60.0))) << "another seed should change the noise";
    reportGolden("kGoldenBumpTurnCourse", traceHash(a));
    EXPECT_EQ(traceHash(a), kGoldenBumpTurnCourse)
        << "the bump-and-turn trace changed: if the model change is intended, update the golden value "
           "(see the comment at kGoldenBumpTurnCourse)";
}

TEST(Determinism, TemplateOnTheObstacleCourseMatchesTheGoldenHash)
{
    const WorldDef w = bundled("obstacle-course");
    SimConfig c;
    c.seed = 7;
    c.presses = {PressDef{0, 0.5, 0.25}};
    Simulation sim(w, c, ks_template_golden);
    std::vector<TraceRow> rows;
    while (sim.time_s() < 30.0)
        rows.push_back(sim.tick());
    reportGolden("kGoldenTemplateCourse", traceHash(rows));
    EXPECT_EQ(traceHash(rows), kGoldenTemplateCourse)
        << "the template's trace changed: if the model change is intended, update the golden value";
}
