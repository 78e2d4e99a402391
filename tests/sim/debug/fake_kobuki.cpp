// fake_kobuki.cpp - ideal-wheel Kobuki stepping the real nav loop (see fake_kobuki.h).
#include "fake_kobuki.h"

#include <cmath>

extern "C" {
#include "ks/kobuki.h"
}

namespace ks::test {

using ks::sim::TraceRow;

FakeKobuki::FakeKobuki(KsControllerFn controller, const ks::sim::debug::StateProbe *probe) : m_probe(probe)
{
    KsLoopConfig cfg;
    ks_loop_config_default(&cfg, KS_PROFILE_ROBOT, true);
    ks_loop_init(&m_loop, &cfg, controller);
}

void FakeKobuki::setButton(int button, bool down)
{
    if (button >= 0 && button < 3)
        m_buttons[button] = down;
}

void FakeKobuki::readVariables(std::vector<double> *values)
{
    if (m_probe)
        m_probe->readVariables(values);
    else
        values->clear();
}

TraceRow FakeKobuki::tick()
{
    KobukiSensors_t s{};
    s.buttons.B0 = m_buttons[0];
    s.buttons.B1 = m_buttons[1];
    s.buttons.B2 = m_buttons[2];
    s.LeftWheelEncoder = static_cast<uint16_t>(static_cast<int64_t>(std::lround(m_left_mm * KS_TICKS_PER_MM)) & 0xffff);
    s.RightWheelEncoder = static_cast<uint16_t>(static_cast<int64_t>(std::lround(m_right_mm * KS_TICKS_PER_MM)) & 0xffff);
    s.Angle = static_cast<int16_t>(std::lround(std::remainder(m_heading_deg, 360.0) * 100.0));
    s.TimeStamp = static_cast<uint16_t>((m_tick * KS_ROBOT_PERIOD_MS) & 0xffff);
    KsTickResult r;
    ks_loop_tick(&m_loop, &s, accelerometer_t{0.0, 0.0, 1.0}, &r);

    TraceRow row;
    row.tick = m_tick;
    row.t_s = m_tick * (KS_ROBOT_PERIOD_MS / 1000.0);
    row.sensors = s;
    row.netDistance = r.net_distance;
    row.netAngle = r.net_angle;
    row.accel = r.accel;
    row.leftCmd_mm_s = r.left_mm_s;
    row.rightCmd_mm_s = r.right_mm_s;
    row.faults = r.faults;
    row.state = m_probe ? m_probe->read() : -1;
    row.pose.yaw_rad = m_heading_deg * M_PI / 180.0;

    const double dt = KS_ROBOT_PERIOD_MS / 1000.0;
    m_left_mm += r.left_mm_s * dt;
    m_right_mm += r.right_mm_s * dt;
    m_heading_deg += (r.right_mm_s - r.left_mm_s) * dt / KS_WHEEL_BASE_MM * 180.0 / M_PI;
    ++m_tick;
    return row;
}

bool sameRows(const std::vector<TraceRow> &a, const std::vector<TraceRow> &b, std::string *why)
{
    if (a.size() != b.size()) {
        *why = "the traces have " + std::to_string(a.size()) + " and " + std::to_string(b.size()) + " rows";
        return false;
    }
    for (size_t k = 0; k < a.size(); ++k) {
        const TraceRow &x = a[k], &y = b[k];
        const bool same = x.tick == y.tick && x.t_s == y.t_s && x.pose.x_m == y.pose.x_m &&
                          x.pose.y_m == y.pose.y_m && x.pose.yaw_rad == y.pose.yaw_rad &&
                          x.sensors.buttons.B0 == y.sensors.buttons.B0 &&
                          x.sensors.bumps_wheelDrops.bumpLeft == y.sensors.bumps_wheelDrops.bumpLeft &&
                          x.sensors.LeftWheelEncoder == y.sensors.LeftWheelEncoder &&
                          x.sensors.RightWheelEncoder == y.sensors.RightWheelEncoder &&
                          x.sensors.Angle == y.sensors.Angle &&
                          x.netDistance == y.netDistance && x.netAngle == y.netAngle &&
                          x.leftCmd_mm_s == y.leftCmd_mm_s && x.rightCmd_mm_s == y.rightCmd_mm_s &&
                          x.state == y.state && x.events == y.events && x.faults == y.faults;
        if (!same) {
            *why = "the traces first differ at row " + std::to_string(k) + " (state " +
                   std::to_string(x.state) + " vs " + std::to_string(y.state) + ", netDistance " +
                   std::to_string(x.netDistance) + " vs " + std::to_string(y.netDistance) + ")";
            return false;
        }
    }
    return true;
}

} // namespace ks::test
