// sim_test_util.h - small worlds, controllers and run helpers shared by the simulator tests.
#pragma once

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "ks/sim/simulation.h"
#include "ks/sim/world.h"

namespace ks::sim::test {

constexpr double kPi = 3.14159265358979323846;

/** A world with one large floor (20 x 20 m around the origin), robot at the origin facing +x. */
inline WorldDef openWorld()
{
    WorldDef w;
    w.name = "test";
    w.floors = {{{-10, -10}, {10, -10}, {10, 10}, {-10, 10}}};
    return w;
}

inline Polygon rect(double cx, double cy, double width, double depth)
{
    return {{cx - width / 2, cy - depth / 2}, {cx + width / 2, cy - depth / 2},
            {cx + width / 2, cy + depth / 2}, {cx - width / 2, cy + depth / 2}};
}

inline ObstacleDef box(double cx, double cy, double width, double depth, bool movable = false)
{
    ObstacleDef o;
    o.kind = ShapeKind::Box;
    o.center = {cx, cy};
    o.size = {width, depth};
    o.movable = movable;
    return o;
}

/** Wheel speeds the constant controller writes (mm/s). */
struct Command {
    int16_t left = 0;
    int16_t right = 0;
};
inline Command g_command;

/** Writes g_command every call. */
inline void constantController(const int16_t, const int32_t, const int32_t, const KobukiSensors_t,
                               const accelerometer_t, int16_t *const right, int16_t *const left,
                               const bool)
{
    *right = g_command.right;
    *left = g_command.left;
}

/** A config without noise, for exact kinematics. */
inline SimConfig quietConfig(KsProfile profile = KS_PROFILE_ROBOT)
{
    SimConfig c;
    c.profile = profile;
    c.noise = false;
    return c;
}

/** Runs the constant controller with (left, right) for duration_s and returns every row. */
inline std::vector<TraceRow> driveFor(const WorldDef &world, Command cmd, double duration_s,
                                      const SimConfig &config = quietConfig())
{
    g_command = cmd;
    Simulation sim(world, config, constantController);
    std::vector<TraceRow> rows;
    while (sim.time_s() < duration_s - 1e-9)
        rows.push_back(sim.tick());
    return rows;
}

/** First row where pred holds, or nullptr. */
inline const TraceRow *firstWhere(const std::vector<TraceRow> &rows,
                                  const std::function<bool(const TraceRow &)> &pred)
{
    for (const TraceRow &r : rows)
        if (pred(r))
            return &r;
    return nullptr;
}

inline int16_t encoderDelta(uint16_t now, uint16_t before)
{
    return static_cast<int16_t>(static_cast<uint16_t>(now - before));
}

} // namespace ks::sim::test
