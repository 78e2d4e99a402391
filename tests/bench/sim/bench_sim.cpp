// bench_sim.cpp - prints the simulator's cost per control tick and its real-time factor per world,
// controller and physics step (in-process: no isolation overhead), plus the accuracy of each step.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "bump_turn.h"
#include "sim_test_util.h"
#include "ks/sim/simulation.h"
#include "ks/sim/world.h"

extern "C" void ks_template_bench(const int16_t, const int32_t, const int32_t, const KobukiSensors_t,
                                  const accelerometer_t, int16_t *const, int16_t *const, const bool);

using namespace ks::sim;

namespace {

WorldDef world(const std::string &name)
{
    Diagnostics d;
    std::optional<WorldDef> w = resolveWorld(name, d);
    if (!w) {
        std::fprintf(stderr, "%s\n", d.empty() ? "cannot load world" : d[0].format().c_str());
        std::exit(1);
    }
    return *w;
}

struct Result {
    double usPerTick = 0;
    double realTime = 0;
    double box2dShare = 0;   ///< share of physics steps that ran Box2D
    Pose end;
};

/** Best of `repeats` runs (the machine is shared: the fastest run is the least disturbed). */
Result measure(const WorldDef &w, KsControllerFn fn, KsProfile profile, double step_s, double simSeconds,
               int repeats = 3)
{
    Result best;
    for (int rep = 0; rep < repeats; ++rep) {
        SimConfig c;
        c.profile = profile;
        c.physicsStep_s = step_s;
        c.presses = {PressDef{0, 0.5, 0.25}};
        ks::sim::test::g_bumpTurn = {};
        const auto t0 = std::chrono::steady_clock::now();
        Simulation sim(w, c, fn);
        uint32_t n = 0;
        while (sim.time_s() < simSeconds) {
            sim.tick();
            ++n;
        }
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const Simulation::Stats st = sim.stats();
        const Result r{wall / n * 1e6, simSeconds / wall,
                       static_cast<double>(st.box2dSteps) / static_cast<double>(st.physicsSteps),
                       sim.lastRow().pose};
        if (rep == 0 || r.usPerTick < best.usPerTick)
            best = r;
    }
    return best;
}

} // namespace

int main(int argc, char **argv)
{
    if (!std::getenv("KS_RESOURCES_DIR"))
        setenv("KS_RESOURCES_DIR", KS_SOURCE_RESOURCES_DIR, 0);
    const double simSeconds = argc > 1 ? std::atof(argv[1]) : 600.0;
    std::printf("simulated %.0f s per run (best of 3), controller in-process (no isolation);\n"
                "Box2D = share of physics steps near obstacles (the rest is integrated directly)\n\n",
                simSeconds);
    std::printf("%-16s %-10s %-9s %7s %10s %9s %12s %8s\n", "world", "controller", "profile", "step",
                "ticks/s", "us/tick", "x real time", "Box2D");
    struct Ctl {
        const char *name;
        KsControllerFn fn;
    };
    for (const char *name : {"empty", "obstacle-course", "hill"}) {
        const WorldDef w = world(name);
        for (Ctl ctl : {Ctl{"template", ks_template_bench}, Ctl{"bump-turn", ks::sim::test::bumpTurnController}}) {
            for (KsProfile profile : {KS_PROFILE_ROBOT, KS_PROFILE_CYBERSIM}) {
                const Result r = measure(w, ctl.fn, profile, 0.010, simSeconds);
                std::printf("%-16s %-10s %-9s %5.0fms %10.0f %9.2f %11.0fx %7.0f%%\n", name, ctl.name,
                            profile == KS_PROFILE_ROBOT ? "robot" : "cybersim", 10.0, 1e6 / r.usPerTick,
                            r.usPerTick, r.realTime, r.box2dShare * 100);
            }
        }
    }

    // Set-up cost: a grading suite creates many simulations.
    {
        const WorldDef course = world("obstacle-course");
        const int n = 200;
        const auto t0 = std::chrono::steady_clock::now();
        for (int i = 0; i < n; ++i) {
            Simulation sim(course, SimConfig{}, ks_template_bench);
            sim.tick();
        }
        const double us = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / n * 1e6;
        const auto t1 = std::chrono::steady_clock::now();
        for (int i = 0; i < n; ++i) {
            Diagnostics d;
            resolveWorld("obstacle-course", d);
        }
        const double load = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count() / n * 1e6;
        std::printf("\nset-up: %.0f us per Simulation (obstacle-course, incl. first tick), %.0f us per world load\n",
                    us, load);
    }

    // Physics step: cost on the course, and contact accuracy against a 1 ms reference: where the
    // robot first touches a wall at 0.5 m/s (bump packet) and where it rests pushing against it.
    std::printf("\nphysics step: cost (obstacle-course, bump-turn, robot) and contact accuracy\n");
    std::printf("%7s %9s %12s %18s %18s\n", "step", "us/tick", "x real time", "bump pos error", "rest pos error");
    const WorldDef course = world("obstacle-course");
    WorldDef wall;
    wall.floors = {{{-5, -5}, {5, -5}, {5, 5}, {-5, 5}}};
    ObstacleDef o;
    o.center = {1.0, 0.0};
    o.size = {0.1, 2.0};
    wall.obstacles.push_back(o);
    auto contact = [&](double step, double &bumpX, double &restX) {
        SimConfig c;
        c.physicsStep_s = step;
        c.noise = false;
        ks::sim::test::g_command = {500, 500};
        Simulation sim(wall, c, ks::sim::test::constantController);
        bumpX = 0;
        while (sim.time_s() < 4.0) {
            const TraceRow &r = sim.tick();
            if (bumpX == 0 && r.sensors.bumps_wheelDrops.bumpCenter)
                bumpX = r.pose.x_m;
        }
        restX = sim.lastRow().pose.x_m;
    };
    double refBump = 0, refRest = 0;
    contact(0.001, refBump, refRest);
    for (double step : {0.002, 0.005, 0.010, 0.020}) {
        const Result r = measure(course, ks::sim::test::bumpTurnController, KS_PROFILE_ROBOT, step, 120.0);
        double bump = 0, rest = 0;
        contact(step, bump, rest);
        std::printf("%5.0fms %9.2f %11.0fx %15.1f mm %15.1f mm\n", step * 1000, r.usPerTick, r.realTime,
                    (bump - refBump) * 1000, (rest - refRest) * 1000);
    }
    return 0;
}
