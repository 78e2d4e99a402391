// fake_kobuki.h - a tiny deterministic Kobuki for tests: the real nav loop, ideal wheels, no world.
#pragma once

#include "ks/sim/debug/recording.h"
#include "ks/sim/debug/state_probe.h"

namespace ks::test {

/**
 * Integrates the validated wheel commands of the real controller loop into encoder ticks and a gyro
 * heading (no obstacles, no noise), so tests can drive real controllers without the Box2D world.
 */
class FakeKobuki final : public ks::sim::debug::TickSource {
public:
    explicit FakeKobuki(KsControllerFn controller, const ks::sim::debug::StateProbe *probe = nullptr);
    ks::sim::TraceRow tick() override;
    void setButton(int button, bool down) override;
    void readVariables(std::vector<double> *values) override;
    /** Reads state and variables through `probe` from the next tick on. */
    void setProbe(const ks::sim::debug::StateProbe *probe) { m_probe = probe; }
    /** Calls `controller` from the next tick on. */
    void setController(KsControllerFn controller) { m_loop.controller = controller; }

private:
    KsLoop m_loop{};
    const ks::sim::debug::StateProbe *m_probe;
    double m_left_mm = 0.0;
    double m_right_mm = 0.0;
    double m_heading_deg = 0.0;
    bool m_buttons[3] = {false, false, false};
    uint32_t m_tick = 0;
};

/** True when both traces agree on every field the tests care about; *why names the first difference. */
bool sameRows(const std::vector<ks::sim::TraceRow> &a, const std::vector<ks::sim::TraceRow> &b,
              std::string *why);

} // namespace ks::test
