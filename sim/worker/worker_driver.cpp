// The worker's driver. TEMPORARY synthetic kinematics until ks::sim::Simulation lands (then replaced).
#include "worker_driver.h"

#include <cmath>

extern "C" {
#include "ks/kobuki.h"
}

namespace ks::sim::isolation {
namespace {

/** Ideal differential drive feeding the real nav loop: enough to exercise isolation. */
class SyntheticDriver final : public WorkerDriver {
public:
    SyntheticDriver(const ShmSpec &spec, KsControllerFn controller) : m_spec(spec)
    {
        KsLoopConfig cfg;
        ks_loop_config_default(&cfg, KsProfile(spec.profile), true);
        ks_loop_init(&m_loop, &cfg, controller);
        m_period_s = spec.profile == KS_PROFILE_CYBERSIM ? KS_CYBERSIM_PERIOD_MS / 1000.0
                                                         : KS_ROBOT_PERIOD_MS / 1000.0;
    }

    const TraceRow &tick() override
    {
        const double t = nextCallTime_s();
        KobukiSensors_t s{};
        s.LeftWheelEncoder = uint16_t(int64_t(std::llround(m_leftTicks)) & 0xffff);
        s.RightWheelEncoder = uint16_t(int64_t(std::llround(m_rightTicks)) & 0xffff);
        s.TimeStamp = uint16_t(int64_t(t * 1000.0) & 0xffff);
        s.BatteryVoltage = 162;
        s.cliffLeftSignal = s.cliffCenterSignal = s.cliffRightSignal = 750;
        bool down[3] = {m_manual[0], m_manual[1], m_manual[2]};
        const bool autoPulse = m_spec.pressCount == 0 && m_spec.profile == KS_PROFILE_CYBERSIM;
        if (autoPulse && t >= 1.0 && t < 1.25)
            down[0] = true;
        for (uint32_t i = 0; i < m_spec.pressCount; ++i) {
            const ShmPress &p = m_spec.presses[i];
            if (p.button >= 0 && p.button < 3 && t >= p.at_s && t < p.at_s + p.hold_s)
                down[p.button] = true;
        }
        s.buttons.B0 = down[0];
        s.buttons.B1 = down[1];
        s.buttons.B2 = down[2];

        KsTickResult r{};
        ks_loop_tick(&m_loop, &s, accelerometer_t{0.0, 0.0, 1.0}, &r);

        const double vl = r.left_mm_s / 1000.0, vr = r.right_mm_s / 1000.0;
        const double v = 0.5 * (vl + vr), w = (vr - vl) / (KS_WHEEL_BASE_MM / 1000.0);
        m_row.tick = m_ticks;
        m_row.t_s = t;
        m_row.sensors = s;
        m_row.netDistance = r.net_distance;
        m_row.netAngle = r.net_angle;
        m_row.accel = r.accel;
        m_row.leftCmd_mm_s = r.left_mm_s;
        m_row.rightCmd_mm_s = r.right_mm_s;
        m_row.faults = r.faults;
        m_row.events = (r.faults & KS_FAULTS_FATAL) ? uint32_t(kEventFault) : 0u;
        if (r.faults & KS_WARN_ABOVE_MAX)
            m_row.events |= kEventWarnAboveMax;
        m_row.pose.x_m += v * std::cos(m_row.pose.yaw_rad) * m_period_s;
        m_row.pose.y_m += v * std::sin(m_row.pose.yaw_rad) * m_period_s;
        m_row.pose.yaw_rad += w * m_period_s;
        m_row.forwardSpeed_m_s = v;
        m_row.yawRate_rad_s = w;
        m_leftTicks += r.left_mm_s * m_period_s * KS_TICKS_PER_MM;
        m_rightTicks += r.right_mm_s * m_period_s * KS_TICKS_PER_MM;
        ++m_ticks;
        return m_row;
    }

    void setButton(int button, bool down) override
    {
        if (button >= 0 && button < 3)
            m_manual[button] = down;
    }
    uint32_t tickCount() const override { return m_ticks; }
    double nextCallTime_s() const override { return m_ticks * m_period_s; }
    double period_s() const override { return m_period_s; }

private:
    ShmSpec m_spec;
    KsLoop m_loop{};
    TraceRow m_row{};
    double m_period_s = 0.08;
    double m_leftTicks = 0.0, m_rightTicks = 0.0;
    uint32_t m_ticks = 0;
    bool m_manual[3] = {false, false, false};
};

} // namespace

std::unique_ptr<WorkerDriver> makeDriver(const ShmSpec &spec, KsControllerFn controller,
                                         std::string *)
{
    return std::make_unique<SyntheticDriver>(spec, controller);
}

} // namespace ks::sim::isolation
