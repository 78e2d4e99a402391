// ks/sim/simulation.h - one simulated Kobuki in one world, stepped one control tick at a time.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

extern "C" {
#include "ks/loop.h"
}
#include "ks/sim/trace.h"
#include "ks/sim/world.h"

namespace ks::sim {

class DebugDraw;

/** How a run is set up (everything that, with the world and the controller, fixes the trace). */
struct SimConfig {
    KsProfile profile = KS_PROFILE_ROBOT;
    uint64_t seed = 1;
    double physicsStep_s = 0.010;       ///< Box2D step (also cut at every 20 ms sensor packet)
    bool noise = true;                  ///< seeded sensor noise on/off
    /** Scripted presses; when empty and profile is cybersim, an automatic B0 pulse at 1.0 s. */
    std::vector<PressDef> presses;
    bool useWorldPresses = true;        ///< if presses is empty, take the world's default presses
};

/** Control period of a profile, s (robot 0.080, cybersim 0.050). */
double controlPeriod(KsProfile profile);

/**
 * The simulator. Not thread-safe; deterministic: same world, config and inputs -> same rows.
 * The controller runs in this process: callers that run student code use ks::sim::IsolatedRun.
 */
class Simulation {
public:
    Simulation(const WorldDef &world, const SimConfig &config, KsControllerFn controller);
    ~Simulation();
    Simulation(const Simulation &) = delete;
    Simulation &operator=(const Simulation &) = delete;

    /** Advances one control period (physics, 50 Hz packets, one controller call); returns its row. */
    const TraceRow &tick();

    /** Presses (down=true) or releases a button now, e.g. the GUI's virtual Play button. */
    void setButton(int button, bool down);

    /** Sets the controller state id to record in following rows (from a debugger probe), -1 unknown. */
    void setStateProbe(int32_t (*probe)(void *ctx), void *ctx);

    double time_s() const;
    uint32_t tickCount() const;
    const WorldDef &world() const;
    const SimConfig &config() const;
    const TraceRow &lastRow() const;   ///< the row of the last tick (a start row before the first)

    /** Draws the world (movable obstacles where they are now) and the robot in its current state. */
    void draw(DebugDraw &draw) const;

    /** Current pose of every obstacle, in world order (movable ones move when pushed). */
    std::vector<Pose> obstaclePoses() const;

    /** The robot parameters in use (the world's, with its overrides). */
    const RobotParams &params() const;

    /** True once the robot's centre went beyond a floor edge (it no longer moves). */
    bool fell() const;

    /** Work counters, for benchmarks. */
    struct Stats {
        uint64_t physicsSteps = 0;   ///< all physics steps
        uint64_t box2dSteps = 0;     ///< steps that ran Box2D (near obstacles or a moving one)
        uint64_t packets = 0;        ///< 50 Hz sensor packets sampled
    };
    Stats stats() const;

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

} // namespace ks::sim
