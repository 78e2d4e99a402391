// ks/sim/simulation.h - one simulated Kobuki in one world, stepped one control tick at a time.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

extern "C" {
#include "ks/loop.h"
}
#include "ks/sim/debug_draw.h"
#include "ks/sim/trace.h"
#include "ks/sim/world.h"

namespace ks::sim {

/** Which sensor a scripted injection (scenario tests, docs/scenarios.md) overrides. */
enum class InjectKind : int32_t {
    BumpLeft = 0, BumpCenter, BumpRight,
    CliffLeft, CliffCenter, CliffRight,
    WheelDropLeft, WheelDropRight,
    PickUp,   ///< both wheel drops and all three cliffs (the robot is lifted)
    Accel,    ///< the raw accelerometer reads (x_g, y_g, z_g); the loop's filter still applies
};

/**
 * A sensor override: every controller call at a time t with from_s <= t < to_s sees the field(s)
 * set (a bump, cliff or wheel drop reads true, cliffs with the drop-off signal), whatever the
 * physics says. The packet is changed only on its way to the controller; the robot's physics,
 * the noise sequence and everything before from_s stay as they were.
 */
struct SensorInjection {
    InjectKind kind = InjectKind::BumpCenter;
    double from_s = 0.0;
    double to_s = 0.0;
    accelerometer_t accel{0.0, 0.0, 1.0};   ///< Accel only, g
};

/** How a run is set up (everything that, with the world and the controller, fixes the trace). */
struct SimConfig {
    KsProfile profile = KS_PROFILE_ROBOT;
    uint64_t seed = 1;
    double physicsStep_s = 0.010;       ///< Box2D step (also cut at every 20 ms sensor packet)
    bool noise = true;                  ///< seeded sensor noise on/off
    /** Scripted presses; when empty and profile is cybersim, an automatic B0 pulse at 1.0 s. */
    std::vector<PressDef> presses;
    bool useWorldPresses = true;        ///< if presses is empty, take the world's default presses
    /** false: an empty `presses` means no press at all (not the cybersim's automatic B0 pulse). */
    bool defaultPress = true;
    std::vector<SensorInjection> injections;   ///< scripted sensor overrides, any order
};

/** Applies the injections active at t_s to what the controller is about to see. */
void applyInjections(const std::vector<SensorInjection> &injections, double t_s, KobukiSensors_t &sensors,
                     accelerometer_t &accel);

/** Control period of a profile, s (robot 0.080, cybersim 0.050). */
double controlPeriod(KsProfile profile);

/**
 * The simulator. Not thread-safe; deterministic: same world, config and inputs -> same rows.
 * The controller runs in this process: callers that run student code use ks::sim::IsolatedRun.
 */
class Simulation {
public:
    /** controller may be null for hardware in the loop (applyBaseControl + stepPacket only). */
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

    // Hardware in the loop (the virtual Kobuki): commands come from outside, e.g. kobuki-robot
    // over a pty. Construct with a null controller and use these two instead of tick().

    /** What the Kobuki's firmware received: the wheels follow it from now on (until the next). */
    void applyBaseControl(KsBaseControl cmd);

    /**
     * Advances the physics to the next 20 ms feedback packet without calling a controller and
     * returns a row for it: true pose, the new packet, the applied command (baseSpeed/baseRadius,
     * and the wheel speeds it means in left/rightCmd). tick counts packets. The accelerometer is
     * the myRIO's, not the Kobuki's: it is not part of the packet and not sampled here.
     */
    const TraceRow &stepPacket();

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

} // namespace ks::sim
