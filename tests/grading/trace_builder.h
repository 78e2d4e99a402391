// trace_builder.h - synthetic traces for monitor unit tests: ideal differential-drive kinematics.
#pragma once

#include <cmath>
#include <functional>
#include <vector>

#include "ks/sim/grading/monitors.h"

namespace ks::test {

/** Builds TraceRow sequences tick by tick; each row holds the pose after that tick's motion. */
class TraceBuilder {
public:
    using Mod = std::function<void(sim::TraceRow &)>;

    explicit TraceBuilder(double period_s = 0.08, sim::Pose start = {}) : m_period(period_s), m_pose(start) {}

    /** One tick commanding (left, right) mm/s; the robot follows the command exactly. */
    TraceBuilder &tick(int left, int right, const Mod &mod = {})
    {
        sim::TraceRow r;
        r.tick = uint32_t(m_rows.size());
        r.t_s = m_t;
        r.leftCmd_mm_s = int16_t(left);
        r.rightCmd_mm_s = int16_t(right);
        const double v = (left + right) / 2000.0, w = (right - left) / 1000.0 / 0.230;
        r.forwardSpeed_m_s = m_frozen ? 0.0 : v;
        r.yawRate_rad_s = m_frozen ? 0.0 : w;
        if (!m_frozen) {
            m_pose.x_m += v * std::cos(m_pose.yaw_rad) * m_period;
            m_pose.y_m += v * std::sin(m_pose.yaw_rad) * m_period;
            m_pose.yaw_rad += w * m_period;
        }
        r.pose = m_pose;
        if (m_pressNext) {
            r.events |= sim::kEventPressB0;
            r.sensors.buttons.B0 = true;
            m_pressNext = false;
        }
        if (mod)
            mod(r);
        m_rows.push_back(r);
        m_t += m_period;
        return *this;
    }
    /** Ticks for `seconds` with the same command (rounded to whole ticks). */
    TraceBuilder &run(double seconds, int left, int right, const Mod &mod = {})
    {
        const int n = int(std::lround(seconds / m_period));
        for (int i = 0; i < n; ++i)
            tick(left, right, mod);
        return *this;
    }
    /** The next tick carries a Play (B0) press. */
    TraceBuilder &press()
    {
        m_pressNext = true;
        return *this;
    }
    /** While frozen, commands do not move the robot (a stalled robot against a wall). */
    TraceBuilder &frozen(bool f)
    {
        m_frozen = f;
        return *this;
    }
    /** Moves the robot without a command (pushed, or sliding before Play). */
    TraceBuilder &teleport(const sim::Pose &p)
    {
        m_pose = p;
        return *this;
    }
    const std::vector<sim::TraceRow> &rows() const { return m_rows; }
    double time() const { return m_t; }
    const sim::Pose &pose() const { return m_pose; }

private:
    double m_period;
    sim::Pose m_pose;
    double m_t = 0.0;
    bool m_pressNext = false, m_frozen = false;
    std::vector<sim::TraceRow> m_rows;
};

inline void bumpCenter(sim::TraceRow &r)
{
    r.sensors.bumps_wheelDrops.bumpCenter = true;
    r.events |= sim::kEventBump;
    r.contactObstacle = 0;
}
inline void bumpLeft(sim::TraceRow &r)
{
    r.sensors.bumps_wheelDrops.bumpLeft = true;
    r.events |= sim::kEventBump;
    r.contactObstacle = 0;
}
inline void bumpRight(sim::TraceRow &r)
{
    r.sensors.bumps_wheelDrops.bumpRight = true;
    r.events |= sim::kEventBump;
    r.contactObstacle = 0;
}
inline void dropLeft(sim::TraceRow &r)
{
    r.sensors.bumps_wheelDrops.wheeldropLeft = true;
    r.events |= sim::kEventWheelDrop;
}
inline void cliffCenter(sim::TraceRow &r)
{
    r.sensors.cliffCenter = true;
    r.events |= sim::kEventCliff;
}

} // namespace ks::test
