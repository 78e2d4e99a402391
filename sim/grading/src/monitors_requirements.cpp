// monitors_requirements.cpp - monitors R1 (startup) to R3 (pause/resume) of requirements.md.
#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "monitor_registry.h"
#include "monitor_support.h"

namespace ks::sim::grading {
namespace {

// ---- R1 startup -------------------------------------------------------------------------------
class StartupMonitor : public Monitor {
public:
    using Monitor::Monitor;
    void observe(const TraceRow &row) override
    {
        m_play.update(row);
        if (!m_haveFirst) {
            m_first = row.pose;
            m_haveFirst = true;
        }
        // The press tick itself belongs to the run: the controller saw B0 in that packet.
        if (m_play.started() || failed())
            return;
        markExercised();
        const char *hint = "the robot must not move before Play (B0) is pressed: wait in INITIAL";
        if (commandsMotion(row)) {
            fail(row, hint, "wheel commands (left " + std::to_string(row.leftCmd_mm_s) + ", right " +
                                std::to_string(row.rightCmd_mm_s) + ") mm/s before the first Play press");
            return;
        }
        const double moved = std::hypot(row.pose.x_m - m_first.x_m, row.pose.y_m - m_first.y_m);
        const double turned = std::fabs(toDeg(wrapRad(row.pose.yaw_rad - m_first.yaw_rad)));
        if (moved > threshold("moveTolerance_m"))
            fail(row, hint, "moved " + num(moved * 100.0, 1) + " cm before the first Play press");
        else if (turned > threshold("turnTolerance_deg"))
            fail(row, hint, "turned " + num(turned, 1) + " deg before the first Play press");
    }
    void finish(const RunEndInfo &end) override
    {
        Monitor::finish(end);
        if (!m_play.started() && !failed())
            setNote("Play was never pressed: the robot stayed still for the whole run");
    }

private:
    PlayTracker m_play;
    bool m_haveFirst = false;
    Pose m_first;
};

// ---- R2a ground orientation kept ---------------------------------------------------------------
// After each resume, the heading the robot "returns to" is the heading of its first straight,
// clear drive that lasts straightHold_s; it must match the ground orientation.
class GroundOrientationMonitor : public Monitor {
public:
    using Monitor::Monitor;
    void observe(const TraceRow &row) override
    {
        m_play.update(row);
        if (m_play.pressedNow()) {
            m_armed = m_play.running() && m_play.presses() >= 3;  // a resume
            resetSegment();
            if (m_armed)
                m_resume_s = row.t_s;
        }
        if (m_play.started()) {
            const double err = std::fabs(m_play.headingError_deg(row));
            if (hazard(row)) {
                m_avoiding = true;
                m_peakErr_deg = err;
            } else if (m_avoiding) {
                m_peakErr_deg = std::max(m_peakErr_deg, err);
            }
        }
        if (!m_armed || !m_play.running())
            return;
        const bool straight = row.forwardSpeed_m_s > threshold("straightSpeed_m_s") &&
                              std::fabs(toDeg(row.yawRate_rad_s)) < threshold("straightYawRate_deg_s") &&
                              !hazard(row);
        if (!straight) {
            resetSegment();
            return;
        }
        if (m_segTime_s == 0.0 && m_segErrSum == 0.0) {
            // After an avoidance, a drive is a heading "returned to" only once the robot has turned
            // back towards the ground orientation; one that never turns back is R2c-v's failure.
            const double err = std::fabs(m_play.headingError_deg(row));
            if (m_avoiding && m_peakErr_deg - err < threshold("returnTurn_deg"))
                return;
            m_segStart = row;
        }
        m_segTime_s += m_play.dt();
        m_segErrSum += m_play.headingError_deg(row) * m_play.dt();
        if (atLeast(m_segTime_s, threshold("straightHold_s"))) {
            const double err = m_segErrSum / m_segTime_s;
            markExercised();
            if (std::fabs(err) > threshold("tolerance_deg"))
                fail(m_segStart, "pausing/resuming must not change the ground orientation",
                     "after the resume at " + formatTime(m_resume_s) + " it drives straight at " +
                         num(err, 1) + " deg from the ground orientation (allowed " +
                         num(threshold("tolerance_deg"), 0) + ")");
            m_armed = false;
        }
    }
    void finish(const RunEndInfo &end) override
    {
        Monitor::finish(end);
        if (result().verdict == Verdict::NotExercised)
            setNote(m_play.presses() >= 3 ? "no straight drive after a resume to judge"
                                          : "no pause/resume in this run");
    }

private:
    void resetSegment()
    {
        m_segTime_s = 0.0;
        m_segErrSum = 0.0;
    }
    PlayTracker m_play;
    bool m_armed = false, m_avoiding = false;
    double m_peakErr_deg = 0.0;
    double m_resume_s = 0.0;
    double m_segTime_s = 0.0, m_segErrSum = 0.0;
    TraceRow m_segStart;
};

// ---- R2b drive ---------------------------------------------------------------------------------
class DriveMonitor : public Monitor {
public:
    using Monitor::Monitor;
    void observe(const TraceRow &row) override
    {
        m_play.update(row);
        if (hazard(row))
            m_lastHazard_s = row.t_s;
        const bool level = std::fabs(toDeg(row.pitch_rad)) <= threshold("maxPitch_deg") &&
                           std::fabs(toDeg(row.roll_rad)) <= threshold("maxPitch_deg");
        const bool settled = !m_sawHazard || atLeast(row.t_s - m_lastHazard_s, threshold("settleAfterEvent_s"));
        if (hazard(row))
            m_sawHazard = true;
        const bool clear = m_play.running() && !m_play.pressedNow() && level && settled && !hazard(row);
        if (!clear) {
            closeSegment();
            return;
        }
        if (!m_inSegment) {
            m_inSegment = true;
            m_segStart = row;
            m_travel_m = m_errSum = m_time_s = 0.0;
        } else {
            m_travel_m += std::fabs(row.forwardSpeed_m_s) * m_play.dt();
            m_errSum += std::fabs(m_play.headingError_deg(row)) * m_play.dt();
            m_time_s += m_play.dt();
        }
        m_segEnd = row;
    }
    void finish(const RunEndInfo &end) override
    {
        closeSegment();
        Monitor::finish(end);
        if (result().verdict == Verdict::NotExercised)
            setNote("no clear, level run of " + num(threshold("minClear_s"), 0) + " s");
    }

private:
    void closeSegment()
    {
        if (!m_inSegment)
            return;
        m_inSegment = false;
        if (!atLeast(m_time_s, threshold("minClear_s")))
            return;
        markExercised();
        const double c = std::cos(m_play.groundYaw_rad()), s = std::sin(m_play.groundYaw_rad());
        const double progress = (m_segEnd.pose.x_m - m_segStart.pose.x_m) * c +
                                (m_segEnd.pose.y_m - m_segStart.pose.y_m) * s;
        const double meanErr = m_errSum / m_time_s;
        const char *hint = "on open floor keep the ground orientation and drive forward";
        if (progress < threshold("minProgressRatio") * m_travel_m)
            fail(m_segStart, hint,
                 "from " + formatTime(m_segStart.t_s) + " to " + formatTime(m_segEnd.t_s) +
                     ": forward progress " + num(progress, 2) + " m of " + num(m_travel_m, 2) +
                     " m travelled (needs " + num(threshold("minProgressRatio") * 100.0, 0) + " %)");
        else if (progress < threshold("minSpeed_m_s") * m_time_s)
            // Standing still (or creeping) is not driving forward: 0 m of 0 m is no progress.
            fail(m_segStart, hint,
                 "from " + formatTime(m_segStart.t_s) + " to " + formatTime(m_segEnd.t_s) +
                     ": forward progress " + num(progress, 2) + " m in " + num(m_time_s, 1) +
                     " s of clear running (needs an average of " +
                     num(threshold("minSpeed_m_s") * 1000.0, 0) + " mm/s)");
        else if (meanErr > threshold("maxMeanHeadingError_deg"))
            fail(m_segStart, hint,
                 "from " + formatTime(m_segStart.t_s) + " to " + formatTime(m_segEnd.t_s) +
                     ": mean heading error " + num(meanErr, 1) + " deg (allowed " +
                     num(threshold("maxMeanHeadingError_deg"), 0) + ")");
    }
    PlayTracker m_play;
    bool m_inSegment = false, m_sawHazard = false;
    double m_lastHazard_s = 0.0;
    double m_travel_m = 0.0, m_errSum = 0.0, m_time_s = 0.0;
    TraceRow m_segStart, m_segEnd;
};

// ---- R2c-i cliff -------------------------------------------------------------------------------
class CliffMonitor : public Monitor {
public:
    using Monitor::Monitor;
    void observe(const TraceRow &row) override
    {
        m_play.update(row);
        const WorldDef *w = context().world;
        const bool inHole = w && holeAt(*w, row.pose.x_m, row.pose.y_m) >= 0;
        if (cliffAtEdge(row))
            markExercised();
        if ((row.events & kEventFell) && !inHole) {
            markExercised();
            fail(row, "the robot must never drive off a cliff or edge: react to the cliff sensors",
                 "the robot's centre crossed the floor edge (it fell)");
            return;
        }
        if (!w || w->floors.empty())
            return;
        const double half = 0.5 * w->robot.wheelBase_m;
        bool beyond = false;
        for (double side : {half, -half}) {
            Vec2 p = bodyToWorld(row.pose, 0.0, side);
            if (!onFloor(*w, p.x, p.y) && holeAt(*w, p.x, p.y) < 0)
                beyond = true;
        }
        if (!beyond) {
            m_beyond_s = -1.0;
            return;
        }
        markExercised();
        if (m_beyond_s < 0.0)
            m_beyond_s = row.t_s;
        if (moreThan(row.t_s - m_beyond_s, threshold("wheelBeyond_s")))
            fail(row, "the robot must never drive off a cliff or edge: react to the cliff sensors",
                 "a wheel has been beyond the floor edge since " + formatTime(m_beyond_s));
    }

    void finish(const RunEndInfo &end) override
    {
        Monitor::finish(end);
        if (result().verdict == Verdict::NotExercised)
            setNote("no cliff sensor saw a floor edge and no wheel got beyond one");
    }

private:
    /** A cliff sensor fires over something that is not a hole: a floor edge (or a ramp's drop). */
    bool cliffAtEdge(const TraceRow &row) const
    {
        const WorldDef *w = context().world;
        if (!w)
            return anyCliff(row);
        const RobotParams &p = w->robot;
        const struct {
            bool on;
            double x, y;
        } sensors[] = {{row.sensors.cliffLeft, p.cliffLeftX_m, p.cliffLeftY_m},
                       {row.sensors.cliffCenter, p.cliffCenterX_m, p.cliffCenterY_m},
                       {row.sensors.cliffRight, p.cliffRightX_m, p.cliffRightY_m}};
        for (const auto &c : sensors) {
            if (!c.on)
                continue;
            const Vec2 q = bodyToWorld(row.pose, c.x, c.y);
            if (holeAt(*w, q.x, q.y) < 0)
                return true;
        }
        return false;
    }
    PlayTracker m_play;
    double m_beyond_s = -1.0;
};

// ---- R2c-ii wheel drop -------------------------------------------------------------------------
class WheelDropMonitor : public Monitor {
public:
    using Monitor::Monitor;
    void observe(const TraceRow &row) override
    {
        m_play.update(row);
        const WorldDef *w = context().world;
        const char *hint = "when a wheel drops, back out and steer around the hazard";
        if ((row.events & kEventFell) && w && holeAt(*w, row.pose.x_m, row.pose.y_m) >= 0) {
            markExercised();
            fail(row, hint, "the robot fell into the hole");
        }
        const auto &b = row.sensors.bumps_wheelDrops;
        // A wheel over a floor edge (not a hole) is the cliff's business (R2c-i).
        bool dropped = anyDrop(row);
        if (dropped && w && !w->holes.empty()) {
            const double half = 0.5 * w->robot.wheelBase_m;
            bool overHole = holeAt(*w, row.pose.x_m, row.pose.y_m) >= 0;
            for (double side : {half, -half}) {
                Vec2 p = bodyToWorld(row.pose, 0.0, side);
                overHole = overHole || holeAt(*w, p.x, p.y) >= 0;
            }
            dropped = overHole;
        } else if (dropped && w && !w->floors.empty()) {
            dropped = false;  // no holes in this world: every drop is at an edge
        }
        if (w && !m_metHole && anyCliff(row)) {
            // A cliff sensor over a hole: the robot met the hazard (avoiding it is passing).
            const RobotParams &p = w->robot;
            for (auto [x, y] : {std::pair{p.cliffLeftX_m, p.cliffLeftY_m}, std::pair{p.cliffCenterX_m, p.cliffCenterY_m},
                                std::pair{p.cliffRightX_m, p.cliffRightY_m}}) {
                Vec2 q = bodyToWorld(row.pose, x, y);
                if (holeAt(*w, q.x, q.y) >= 0)
                    m_metHole = true;
            }
            if (m_metHole)
                markExercised();
        }
        if (!dropped) {
            if (m_dropped)
                m_released_s = row.t_s;
            m_dropped = false;
            m_driveOn_s = 0.0;
            return;
        }
        markExercised();
        // Recovering starts with not driving on over the hazard (as R2c-iii's push for a bump).
        // Forward-commanded ticks x control period, summed while the wheel stays dropped (bursts count).
        if (forwardCmd_mm_s(row) > threshold("forwardCmd_mm_s")) {
            m_driveOn_s += context().controlPeriod_s;
            if (moreThan(m_driveOn_s, threshold("driveOn_s")))
                fail(row, hint,
                     "commanded forward for " + num(m_driveOn_s, 2) +
                         " s with a wheel dropped (allowed " + num(threshold("driveOn_s"), 2) + " s)");
        }
        if (!m_dropped) {
            m_dropped = true;
            m_since_s = row.t_s;
            if (m_released_s < 0.0 || atLeast(row.t_s - m_released_s, threshold("newDropGap_s"))) {
                int hole = -1;
                if (w) {
                    const double half = 0.5 * w->robot.wheelBase_m;
                    Vec2 p = bodyToWorld(row.pose, 0.0, b.wheeldropLeft ? half : -half);
                    hole = holeAt(*w, p.x, p.y);
                    if (hole < 0)
                        hole = holeAt(*w, row.pose.x_m, row.pose.y_m);
                }
                int &count = m_drops[hole];
                ++count;
                if (count > int(threshold("maxDropsPerHazard")))
                    fail(row, hint,
                         "dropped into the same hazard " + std::to_string(count) + " times (allowed " +
                             num(threshold("maxDropsPerHazard"), 0) + ")");
            }
        }
        if (moreThan(row.t_s - m_since_s, threshold("maxDropped_s")))
            fail(row, hint, "a wheel has stayed dropped since " + formatTime(m_since_s) + " (> " +
                                num(threshold("maxDropped_s"), 1) + " s)");
    }

private:
    PlayTracker m_play;
    bool m_dropped = false, m_metHole = false;
    double m_since_s = 0.0, m_released_s = -1.0, m_driveOn_s = 0.0;
    std::map<int, int> m_drops;
};

// ---- R2c-iii objects ---------------------------------------------------------------------------
class ObjectMonitor : public Monitor {
public:
    using Monitor::Monitor;
    void observe(const TraceRow &row) override
    {
        if (!anyBump(row)) {
            m_pushed_s = 0.0;  // the contact ended
            m_pushTicks = 0;
            return;
        }
        markExercised();
        const auto &b = row.sensors.bumps_wheelDrops;
        const double fwd = forwardCmd_mm_s(row);
        const double turnLeft = double(row.rightCmd_mm_s) - double(row.leftCmd_mm_s);
        // Turning hard away from the pressed side is a change of course, not a push.
        bool away = false;
        if (b.bumpLeft && !b.bumpCenter && !b.bumpRight)
            away = -turnLeft >= threshold("turnAway_mm_s");
        else if (b.bumpRight && !b.bumpCenter && !b.bumpLeft)
            away = turnLeft >= threshold("turnAway_mm_s");
        if (fwd <= threshold("forwardCmd_mm_s") || away)
            return;  // not pushing in this tick; the contact (and what it has pushed) persists
        // Each command holds for one control period: pushing in bursts (stop, push a tick, stop)
        // adds up over the same contact.
        m_pushed_s += context().controlPeriod_s;
        ++m_pushTicks;
        if (moreThan(m_pushed_s, threshold("pushFor_s")))
            fail(row, "on a bump, change course at once (back up and turn away)",
                 "commanded forward into the pressed bumper for " + num(m_pushed_s, 2) + " s (" +
                     std::to_string(m_pushTicks) + " ticks) of one contact (allowed " +
                     num(threshold("pushFor_s"), 1) + " s)");
    }

private:
    double m_pushed_s = 0.0;
    int m_pushTicks = 0;
};

// ---- R2c-iv robustness -------------------------------------------------------------------------
class RobustnessMonitor : public Monitor {
public:
    using Monitor::Monitor;
    void start(const MonitorContext &ctx) override
    {
        Monitor::start(ctx);
        // Each failure is charged once: a part judged alongside reports its own failures.
        m_parts.clear();
        for (const char *id : {"R2c-i", "R2c-ii", "R2c-iii"}) {
            if (std::find(ctx.alongside.begin(), ctx.alongside.end(), id) == ctx.alongside.end())
                m_parts.push_back(createMonitor(id, {}, nullptr));
        }
        for (auto &p : m_parts)
            p->start(ctx);
    }
    void observe(const TraceRow &row) override
    {
        m_play.update(row);
        for (auto &p : m_parts) {
            p->observe(row);
            const auto &r = p->result();
            if (r.verdict == Verdict::Fail && !failed()) {
                const Evidence &e = *r.failure;
                failAt(e.t_s, e.pose, e.state, e.hint,
                       "(" + r.id + " in a multi-obstacle run) " + e.detail);
            }
        }
        if (hazard(row))
            markExercised();
        if (!m_play.running() || m_goalReached)
            return;
        const auto &goal = context().goal;
        if (goal && pointInPolygon(goal->outline, row.pose.x_m, row.pose.y_m)) {
            m_goalReached = true;
            return;
        }
        // Progress = getting somewhere: minProgress_m away from where it was when it last made progress.
        if (!m_haveAnchor || m_play.pressedNow()) {
            m_anchor = row.pose;
            m_anchorRun_s = m_run_s;
            m_haveAnchor = true;
            return;
        }
        m_run_s += m_play.dt();
        if (std::hypot(row.pose.x_m - m_anchor.x_m, row.pose.y_m - m_anchor.y_m) >= threshold("minProgress_m")) {
            m_anchor = row.pose;
            m_anchorRun_s = m_run_s;
        } else if (moreThan(m_run_s - m_anchorRun_s, threshold("noProgress_s"))) {
            markExercised();
            fail(row, "the robot is stuck: avoid the obstacles and keep making progress",
                 "stayed within " + num(threshold("minProgress_m") * 100.0, 0) + " cm of (" + num(m_anchor.x_m, 2) +
                     ", " + num(m_anchor.y_m, 2) + ") for " + num(threshold("noProgress_s"), 0) + " s of running");
        }
    }
    void finish(const RunEndInfo &end) override
    {
        for (auto &p : m_parts)
            p->finish(end);
        Monitor::finish(end);
    }

private:
    std::vector<std::unique_ptr<Monitor>> m_parts;
    PlayTracker m_play;
    bool m_goalReached = false;
    bool m_haveAnchor = false;
    Pose m_anchor;
    double m_run_s = 0.0, m_anchorRun_s = 0.0;
};

// ---- R2c-v reorientation -----------------------------------------------------------------------
// Each avoidance episode starts at a contact/cliff/drop row. The avoidance manoeuvre (backing up,
// turning away in place) lasts until the robot first drives forward again; from then on the
// driving is "clear", and within within_s of it the robot must drive forward within tolerance of
// the ground orientation for hold_s. A new event before that supersedes the episode.
class ReorientationMonitor : public Monitor {
public:
    using Monitor::Monitor;
    void observe(const TraceRow &row) override
    {
        m_play.update(row);
        if (!m_play.started())
            return;
        if (hazard(row)) {
            m_active = m_manoeuvre = true;
            m_clear_s = m_hold_s = m_manoeuvre_s = 0.0;
            m_event = row;
            return;
        }
        // Only time spent driving counts: a robot standing still is judged by R2c-iv / R4e.
        if (!m_active || !m_play.running() || m_play.pressedNow() || !commandsMotion(row))
            return;
        const bool forward = row.forwardSpeed_m_s > threshold("forwardSpeed_m_s");
        if (m_manoeuvre) {
            // A manoeuvre that never drives forward again counts as ended after within_s.
            m_manoeuvre_s += m_play.dt();
            if (!forward && !moreThan(m_manoeuvre_s, threshold("within_s")))
                return;
            m_manoeuvre = false;
            m_clearStart = row;
        }
        m_clear_s += m_play.dt();
        const double err = m_play.headingError_deg(row);
        if (std::fabs(err) <= threshold("tolerance_deg") && forward) {
            m_hold_s += m_play.dt();
            if (atLeast(m_hold_s, threshold("hold_s"))) {
                m_active = false;
                markExercised();
                ++m_returns;
            }
        } else {
            m_hold_s = 0.0;
        }
        if (m_active && moreThan(m_clear_s, threshold("within_s"))) {
            markExercised();
            fail(row, "after avoiding, return to the ground orientation",
                 "after the event at " + formatTime(m_event.t_s) + " (manoeuvre ended " +
                     formatTime(m_clearStart.t_s) + ") the heading is still " + num(err, 1) +
                     " deg off after " + num(threshold("within_s"), 0) + " s of clear driving");
            m_active = false;
        }
    }
    void finish(const RunEndInfo &end) override
    {
        Monitor::finish(end);
        if (result().verdict == Verdict::NotExercised)
            setNote(m_active ? "the run ended before the last avoidance settled"
                             : "no contact, cliff or wheel drop happened");
    }

private:
    PlayTracker m_play;
    bool m_active = false, m_manoeuvre = false;
    int m_returns = 0;
    double m_clear_s = 0.0, m_hold_s = 0.0, m_manoeuvre_s = 0.0;
    TraceRow m_event, m_clearStart;
};

// ---- R3 pause/resume ---------------------------------------------------------------------------
class PauseResumeMonitor : public Monitor {
public:
    using Monitor::Monitor;
    void observe(const TraceRow &row) override
    {
        m_play.update(row);
        const double wheelHalf = 0.115;
        const double speed = std::max(std::fabs(row.forwardSpeed_m_s), std::fabs(row.yawRate_rad_s) * wheelHalf);
        const bool wasMoving = m_moving;
        m_moving = commandsMotion(row) || speed > threshold("moveSpeed_m_s");
        if (m_play.pressedNow()) {
            if (m_play.presses() >= 2 && !m_play.running()) {
                m_pause_s = row.t_s;
                // "While moving": a press while the robot already stands still (stopped for good,
                // or between two moves) does not exercise the stop, nor the resume after it. Moving
                // during that pause still fails below.
                m_pauseJudged = wasMoving;
                if (wasMoving)
                    markExercised();
                else
                    ++m_stillPresses;
            } else if (m_play.presses() >= 3) {
                m_resume_s = row.t_s;
                m_waitResume = m_pauseJudged;
            }
            return;
        }
        if (m_play.presses() >= 2 && !m_play.running()) {
            const double since = row.t_s - m_pause_s;
            // Commands must be zero from the stopPeriods-th control period after the press on.
            const double cmdGrace = threshold("stopPeriods") * context().controlPeriod_s - 1e-6;
            const char *hint = "Play while moving must stop the robot at once and completely";
            if (since >= cmdGrace && commandsMotion(row))
                fail(row, hint,
                     "wheel commands (left " + std::to_string(row.leftCmd_mm_s) + ", right " +
                         std::to_string(row.rightCmd_mm_s) + ") mm/s " + num(since, 2) +
                         " s after the pause press at " + formatTime(m_pause_s));
            else if (moreThan(since, threshold("stopAfter_s")) && speed > threshold("stopSpeed_m_s"))
                fail(row, hint,
                     "still moving at " + num(speed * 1000.0, 0) + " mm/s " + num(since, 2) +
                         " s after the pause press at " + formatTime(m_pause_s));
            return;
        }
        if (m_waitResume) {
            if (commandsMotion(row) || speed > threshold("moveSpeed_m_s")) {
                m_waitResume = false;
            } else if (moreThan(row.t_s - m_resume_s, threshold("resumeWithin_s"))) {
                m_waitResume = false;
                fail(row, "the next Play press must resume where the robot left off",
                     "not moving " + num(threshold("resumeWithin_s"), 1) + " s after the resume press at " +
                         formatTime(m_resume_s));
            }
        }
    }
    void finish(const RunEndInfo &end) override
    {
        Monitor::finish(end);
        if (result().verdict == Verdict::NotExercised)
            setNote(m_stillPresses ? "Play was pressed only while the robot stood still"
                                   : "Play was not pressed while running");
    }

private:
    PlayTracker m_play;
    double m_pause_s = 0.0, m_resume_s = 0.0;
    bool m_waitResume = false, m_moving = false, m_pauseJudged = false;
    int m_stillPresses = 0;
};

} // namespace

void addRequirementMonitors(std::vector<MonitorInfo> &r)
{
    r.push_back({"R1", "startup",
                 "after power-on or reset the robot does not move until Play is pressed",
                 "requirement", "",
                 {{"moveTolerance_m", 0.01, "true displacement allowed before the first press"},
                  {"turnTolerance_deg", 1.0, "true rotation allowed before the first press"}},
                 &makeMonitor<StartupMonitor>});
    r.push_back({"R2a", "ground orientation kept",
                 "pausing/resuming does not change the ground orientation", "requirement", "",
                 {{"tolerance_deg", 10.0, "allowed difference of the heading driven after a resume"},
                  {"straightHold_s", 8.0, "straight, clear driving that defines the heading returned to"},
                  {"straightSpeed_m_s", 0.01, "minimum forward speed of that straight drive"},
                  {"straightYawRate_deg_s", 3.0, "maximum yaw rate of that straight drive"},
                  {"returnTurn_deg", 10.0, "turn back towards the ground orientation after an avoidance that makes a drive a return"}},
                 &makeMonitor<GroundOrientationMonitor>});
    r.push_back({"R2b", "drive",
                 "on level ground and clear of obstacles it keeps the ground orientation and drives forward",
                 "requirement", "",
                 {{"minClear_s", 10.0, "length of a clear, level run that is judged"},
                  {"minProgressRatio", 0.5, "forward progress / distance travelled required"},
                  {"maxMeanHeadingError_deg", 10.0, "mean |heading error| allowed"},
                  {"minSpeed_m_s", 0.01, "average forward progress speed required (a robot that stands still fails)"},
                  {"settleAfterEvent_s", 15.0, "time after an avoidance event before a run counts as clear"},
                  {"maxPitch_deg", 2.0, "tilt above which the ground is not level"}},
                 &makeMonitor<DriveMonitor>});
    r.push_back({"R2c-i", "cliff", "it never falls off a cliff or edge", "requirement", "",
                 {{"wheelBeyond_s", 0.2, "time a wheel contact point may be beyond a floor edge"}},
                 &makeMonitor<CliffMonitor>});
    r.push_back({"R2c-ii", "wheel drop",
                 "it avoids losing wheel contact; if a wheel drops it recovers and moves around the hazard",
                 "requirement", "",
                 {{"maxDropped_s", 3.0, "time a wheel may stay dropped"},
                  {"maxDropsPerHazard", 2.0, "drops into the same hazard allowed"},
                  {"newDropGap_s", 0.5, "wheels up this long before a drop counts as a new one"},
                  {"driveOn_s", 0.3, "forward-commanded time (ticks x period) allowed while a wheel stays dropped; more fails"},
                  {"forwardCmd_mm_s", 5.0, "commanded forward speed that counts as driving on"}},
                 &makeMonitor<WheelDropMonitor>});
    r.push_back({"R2c-iii", "objects",
                 "it avoids objects in its path; touching is fine if it changes course at once",
                 "requirement", "",
                 {{"pushFor_s", 0.5, "forward-commanded time (ticks x period) allowed while one contact lasts; more fails"},
                  {"forwardCmd_mm_s", 5.0, "commanded forward speed that counts as pushing"},
                  {"turnAway_mm_s", 50.0, "wheel-speed difference away from a side bump that counts as turning away"}},
                 &makeMonitor<ObjectMonitor>});
    r.push_back({"R2c-iv", "robustness",
                 "avoidance holds when several obstacles come at once or in quick succession",
                 "requirement", "",
                 {{"noProgress_s", 20.0, "running time without progress that counts as stuck"},
                  {"minProgress_m", 0.25, "distance from where it last made progress that counts as progress"}},
                 &makeMonitor<RobustnessMonitor>});
    r.push_back({"R2c-v", "reorientation",
                 "after avoiding, it eventually returns to the ground orientation", "requirement", "",
                 {{"tolerance_deg", 10.0, "heading error that counts as returned"},
                  {"within_s", 15.0, "clear driving time (wheels commanded, from the end of the manoeuvre) allowed to return; more fails"},
                  {"hold_s", 1.0, "time driving forward within tolerance that counts as returned"},
                  {"forwardSpeed_m_s", 0.01, "minimum forward speed of that drive"}},
                 &makeMonitor<ReorientationMonitor>});
    r.push_back({"R3", "pause/resume",
                 "while moving, Play stops it immediately and completely; the next press resumes",
                 "requirement", "",
                 {{"stopPeriods", 2.0, "control periods after the press before wheel commands must be 0"},
                  {"stopAfter_s", 0.5, "time after the press before the true speed must be below stopSpeed"},
                  {"stopSpeed_m_s", 0.005, "true speed that counts as stopped"},
                  {"resumeWithin_s", 2.0, "time after the next press by which it must move again"},
                  {"moveSpeed_m_s", 0.005, "true speed that counts as moving (before a pause press; again after a resume)"}},
                 &makeMonitor<PauseResumeMonitor>});
}

} // namespace ks::sim::grading
