// The worker's driver: ks::sim::Simulation of the spec's world, calling the student's controller.
#include "worker_driver.h"

#include "ks/sim/simulation.h"
#include "ks/sim/world.h"

namespace ks::sim::isolation {
namespace {

class SimulationDriver final : public WorkerDriver {
public:
    SimulationDriver(const WorldDef &world, const SimConfig &config, KsControllerFn controller)
        : m_sim(world, config, controller), m_period_s(controlPeriod(config.profile))
    {
    }
    const TraceRow &tick() override { return m_sim.tick(); }
    void setButton(int button, bool down) override { m_sim.setButton(button, down); }
    uint32_t tickCount() const override { return m_sim.tickCount(); }
    double nextCallTime_s() const override { return m_sim.time_s(); }
    double period_s() const override { return m_period_s; }
    void setStateProbe(int32_t (*probe)(void *ctx), void *ctx) override { m_sim.setStateProbe(probe, ctx); }

private:
    Simulation m_sim;
    double m_period_s;
};

} // namespace

std::unique_ptr<WorkerDriver> makeDriver(const ShmSpec &spec, KsControllerFn controller,
                                         std::string *error)
{
    Diagnostics diagnostics;
    std::optional<WorldDef> world = loadWorld(spec.worldPath, diagnostics);
    if (!world) {
        *error = "cannot load the world";
        for (const auto &d : diagnostics)
            *error += "\n" + d.format();
        return nullptr;
    }
    SimConfig config;
    config.profile = KsProfile(spec.profile);
    config.seed = spec.seed;
    if (spec.physicsStep_s > 0)
        config.physicsStep_s = spec.physicsStep_s;
    config.noise = spec.noise != 0;
    config.useWorldPresses = spec.useWorldPresses != 0;
    for (uint32_t i = 0; i < spec.pressCount && i < kMaxPresses; ++i)
        config.presses.push_back(PressDef{spec.presses[i].button, spec.presses[i].at_s,
                                          spec.presses[i].hold_s});
    return std::make_unique<SimulationDriver>(*world, config, controller);
}

} // namespace ks::sim::isolation
