// monitor_support.h - shared pieces of the monitors: Play tracking, heading maths, world geometry.
#pragma once

#include <cmath>
#include <string>

#include "ks/sim/grading/monitors.h"

namespace ks::sim::grading {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadPerDeg = kPi / 180.0;

inline double toDeg(double rad) { return rad / kRadPerDeg; }

/** Angle wrapped to [-pi, pi). */
inline double wrapRad(double a)
{
    a = std::fmod(a + kPi, 2.0 * kPi);
    if (a < 0)
        a += 2.0 * kPi;
    return a - kPi;
}

/**
 * Durations in a trace are differences or sums of tick times, computed in floating point; a
 * duration that is a whole number of control periods equal to a threshold (50 ticks of 80 ms =
 * 4 s) must compare equal to it, whichever way the rounding went. Every comparison of a duration
 * with a threshold goes through these two, with this tolerance (1 us, far below any period).
 */
constexpr double kTimeEps_s = 1e-6;
/** d >= threshold (inclusive, grid-safe). */
inline bool atLeast(double d_s, double threshold_s) { return d_s >= threshold_s - kTimeEps_s; }
/** d > threshold (exclusive, grid-safe). */
inline bool moreThan(double d_s, double threshold_s) { return d_s > threshold_s + kTimeEps_s; }

/** Ray-casting point-in-polygon (edges count as inside for convex shapes closely enough). */
bool pointInPolygon(const Polygon &poly, double x, double y);

/** True when (x, y) is on some floor region (an empty floor list is an infinite floor). */
bool onFloor(const WorldDef &world, double x, double y);

/** Index of the hole containing (x, y), or -1. */
int holeAt(const WorldDef &world, double x, double y);

/** Index of the ramp under (x, y), or -1. */
int rampAt(const WorldDef &world, double x, double y);

/** World position of a body-frame point (x forward, y left). */
Vec2 bodyToWorld(const Pose &pose, double bx_m, double by_m);

/** True when a bumper is pressed in the packet. */
inline bool anyBump(const TraceRow &r)
{
    const auto &b = r.sensors.bumps_wheelDrops;
    return b.bumpLeft || b.bumpCenter || b.bumpRight || (r.events & kEventBump);
}

inline bool anyCliff(const TraceRow &r)
{
    return r.sensors.cliffLeft || r.sensors.cliffCenter || r.sensors.cliffRight ||
           (r.events & kEventCliff);
}

inline bool anyDrop(const TraceRow &r)
{
    const auto &b = r.sensors.bumps_wheelDrops;
    return b.wheeldropLeft || b.wheeldropRight || (r.events & kEventWheelDrop);
}

/** Contact, cliff or wheel-drop seen in this tick (the "avoidance" events of R2c). */
inline bool hazard(const TraceRow &r) { return anyBump(r) || anyCliff(r) || anyDrop(r); }

inline bool commandsMotion(const TraceRow &r) { return r.leftCmd_mm_s != 0 || r.rightCmd_mm_s != 0; }

/** Commanded forward body speed, mm/s. */
inline double forwardCmd_mm_s(const TraceRow &r)
{
    return 0.5 * (double(r.leftCmd_mm_s) + double(r.rightCmd_mm_s));
}

/** Wrapped change of the true heading since the previous row, degrees (0 on the first row). */
class YawDelta {
public:
    double update(const TraceRow &row)
    {
        const double d = m_have ? toDeg(wrapRad(row.pose.yaw_rad - m_prev)) : 0.0;
        m_have = true;
        m_prev = row.pose.yaw_rad;
        return d;
    }

private:
    bool m_have = false;
    double m_prev = 0.0;
};

/**
 * Tracks the Play button as the requirements see it: the first press starts the run, then presses
 * alternate pause / resume. The ground orientation is the true heading at the first press.
 */
class PlayTracker {
public:
    /** Call first in every observe(). */
    void update(const TraceRow &row)
    {
        m_dt = m_haveLast ? row.t_s - m_lastT : 0.0;
        m_lastT = row.t_s;
        m_haveLast = true;
        m_pressedNow = (row.events & kEventPressB0) != 0;
        if (m_pressedNow) {
            ++m_presses;
            m_lastPress_s = row.t_s;
            if (m_presses == 1) {
                m_groundYaw = row.pose.yaw_rad;
                m_start = row.pose;
                m_firstPress_s = row.t_s;
            }
        }
    }
    /** Presses so far. */
    int presses() const { return m_presses; }
    bool started() const { return m_presses >= 1; }
    /** After an odd number of presses the robot should run; after an even number it is paused. */
    bool running() const { return m_presses % 2 == 1; }
    bool pressedNow() const { return m_pressedNow; }
    double firstPress_s() const { return m_firstPress_s; }
    double lastPress_s() const { return m_lastPress_s; }
    double groundYaw_rad() const { return m_groundYaw; }
    const Pose &startPose() const { return m_start; }
    /** Time since the previous row, s (0 on the first row). */
    double dt() const { return m_dt; }
    /** Heading error against the ground orientation, degrees in [-180, 180). */
    double headingError_deg(const TraceRow &row) const
    {
        return toDeg(wrapRad(row.pose.yaw_rad - m_groundYaw));
    }
    /** Progress along the ground orientation since the first press, m. */
    double progress_m(const TraceRow &row) const
    {
        return (row.pose.x_m - m_start.x_m) * std::cos(m_groundYaw) +
               (row.pose.y_m - m_start.y_m) * std::sin(m_groundYaw);
    }

private:
    int m_presses = 0;
    bool m_pressedNow = false;
    bool m_haveLast = false;
    double m_lastT = 0.0, m_dt = 0.0;
    double m_firstPress_s = 0.0, m_lastPress_s = 0.0;
    double m_groundYaw = 0.0;
    Pose m_start;
};

/** "t = 12.34 s". */
std::string formatTime(double t_s);
/** Number with `digits` decimals. */
std::string num(double v, int digits = 2);

} // namespace ks::sim::grading
