// SimulationSource: an in-process Simulation as a replay source, with a swappable controller.
#include "ks/sim/debug/recording.h"

namespace ks::sim::debug {

namespace {

// The controller of the SimulationSource whose tick() is running on this thread.
thread_local KsControllerFn t_current = nullptr;

void trampoline(const int16_t maxWheelSpeed, const int32_t netDistance, const int32_t netAngle,
                const KobukiSensors_t sensors, const accelerometer_t accelAxes,
                int16_t *const pRightWheelSpeed, int16_t *const pLeftWheelSpeed, const bool isSimulator)
{
    if (t_current)
        t_current(maxWheelSpeed, netDistance, netAngle, sensors, accelAxes, pRightWheelSpeed,
                  pLeftWheelSpeed, isSimulator);
}

// Sets t_current for one scope (ticks of different sources may nest only through callbacks).
struct CurrentController {
    KsControllerFn saved;
    explicit CurrentController(KsControllerFn fn) : saved(t_current) { t_current = fn; }
    ~CurrentController() { t_current = saved; }
};

} // namespace

SimulationSource::SimulationSource(const Recording &recording, KsControllerFn controller)
    : m_controller(controller)
{
    // The constructor may already call the controller (e.g. a start row): route it too.
    CurrentController scope(m_controller);
    m_sim = std::make_unique<Simulation>(recording.world, recording.config, &trampoline);
}

SimulationSource::~SimulationSource() = default;

TraceRow SimulationSource::tick()
{
    CurrentController scope(m_controller);
    return m_sim->tick();
}

void SimulationSource::setButton(int button, bool down) { m_sim->setButton(button, down); }

void SimulationSource::setController(KsControllerFn controller) { m_controller = controller; }

void SimulationSource::setStateProbe(int32_t (*probe)(void *ctx), void *ctx) { m_sim->setStateProbe(probe, ctx); }

void SimulationSource::readVariables(std::vector<double> *values)
{
    if (m_reader)
        m_reader(values);
    else
        values->clear();
}

Simulation &SimulationSource::simulation() { return *m_sim; }

} // namespace ks::sim::debug
