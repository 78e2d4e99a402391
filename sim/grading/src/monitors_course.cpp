// monitors_course.cpp - the course grader's public debug checks (navigation and hill climb), by name.
#include <cmath>

#include "monitor_registry.h"
#include "monitor_support.h"

namespace ks::sim::grading {
namespace {

// Bumper edge tracking shared by the bump checks.
struct BumpEdges {
    bool left = false, right = false, any = false;
    bool leftRise = false, rightRise = false, anyRise = false, anyFall = false;
    void update(const TraceRow &row)
    {
        const auto &b = row.sensors.bumps_wheelDrops;
        const bool l = b.bumpLeft, r = b.bumpRight, a = anyBump(row);
        leftRise = l && !left;
        rightRise = r && !right;
        anyRise = a && !any;
        anyFall = !a && any;
        left = l;
        right = r;
        any = a;
    }
};

class GoalIn40Monitor : public GoalTimeMonitor {
public:
    GoalIn40Monitor(const MonitorInfo &info, const Thresholds &values)
        : GoalTimeMonitor(info, values, true)
    {
    }
};

// "not backing up enough": a new bump 0.5-4 s after the previous one ended.
class RebumpMonitor : public Monitor {
public:
    using Monitor::Monitor;
    void observe(const TraceRow &row) override
    {
        m_bumps.update(row);
        if (m_bumps.anyFall)
            m_ended_s = row.t_s;
        if (!m_bumps.anyRise)
            return;
        markExercised();
        if (m_ended_s < 0.0)
            return;
        const double gap = row.t_s - m_ended_s;
        if (atLeast(gap, threshold("minGap_s")) && !atLeast(gap, threshold("maxGap_s")))
            fail(row, "not backing up enough",
                 "bumped again " + num(gap, 2) + " s after the previous bump ended");
    }

private:
    BumpEdges m_bumps;
    double m_ended_s = -1.0;
};

// Left-then-right or right-then-left bumps within 10 s.
class AlternateBumpMonitor : public Monitor {
public:
    using Monitor::Monitor;
    void observe(const TraceRow &row) override
    {
        m_bumps.update(row);
        const bool both = m_bumps.left && m_bumps.right;
        if (m_bumps.leftRise || m_bumps.rightRise)
            markExercised();
        if (both)
            return;
        const double w = threshold("window_s");
        if (m_bumps.leftRise) {
            if (m_right_s >= 0.0 && !moreThan(row.t_s - m_right_s, w))
                fail(row, "bumped right then left: turn away from the side that was hit",
                     "left bump " + num(row.t_s - m_right_s, 1) + " s after a right bump");
            m_left_s = row.t_s;
        }
        if (m_bumps.rightRise) {
            if (m_left_s >= 0.0 && !moreThan(row.t_s - m_left_s, w))
                fail(row, "bumped left then right: turn away from the side that was hit",
                     "right bump " + num(row.t_s - m_left_s, 1) + " s after a left bump");
            m_right_s = row.t_s;
        }
    }

private:
    BumpEdges m_bumps;
    double m_left_s = -1.0, m_right_s = -1.0;
};

// "sticks against obstacle": a bumper held for 5 s.
class StickMonitor : public Monitor {
public:
    using Monitor::Monitor;
    void observe(const TraceRow &row) override
    {
        m_bumps.update(row);
        if (!m_bumps.any)
            return;
        markExercised();
        if (m_bumps.anyRise)
            m_since_s = row.t_s;
        if (atLeast(row.t_s - m_since_s, threshold("holdMax_s")))
            fail(row, "sticks against obstacle",
                 "a bumper held since " + formatTime(m_since_s));
    }

private:
    BumpEdges m_bumps;
    double m_since_s = 0.0;
};

// "wrong orientation": |heading error| at the end of the run.
class EndAngleMonitor : public Monitor {
public:
    using Monitor::Monitor;
    void observe(const TraceRow &row) override
    {
        m_play.update(row);
        m_last = row;
    }
    void finish(const RunEndInfo &end) override
    {
        Monitor::finish(end);
        if (!m_play.started() || end.abnormal) {
            setNote(end.abnormal ? "the run ended abnormally (see R4c)" : "Play was never pressed");
            return;
        }
        markExercised();
        const double err = m_play.headingError_deg(m_last);
        if (std::fabs(err) >= threshold("maxError_deg"))
            fail(m_last, "wrong orientation",
                 "heading at the end is " + num(err, 1) + " deg from the ground orientation");
        else
            setNote("heading at the end " + num(err, 1) + " deg");
    }

private:
    PlayTracker m_play;
    TraceRow m_last;
};

// "circling": a full turn in one direction without leaving a small circle.
class CirclingMonitor : public Monitor {
public:
    using Monitor::Monitor;
    void observe(const TraceRow &row) override
    {
        const double d = m_yaw.update(row);
        if (!m_haveAnchor) {
            m_haveAnchor = true;
            m_anchor = row;
            return;
        }
        const double away = std::hypot(row.pose.x_m - m_anchor.pose.x_m, row.pose.y_m - m_anchor.pose.y_m);
        if (away > threshold("radius_m") ||
            (std::fabs(d) > 0.05 && m_turned != 0.0 && (d > 0) != (m_turned > 0))) {
            m_turned = 0.0;
            m_anchor = row;
        }
        if (std::fabs(d) > 0.05)
            m_turned += d;
        if (std::fabs(m_turned) >= 90.0)
            markExercised();
        if (std::fabs(m_turned) >= threshold("maxTurn_deg"))
            fail(m_anchor, "circling in place: stop turning once the heading is back",
                 "turned " + num(std::fabs(m_turned), 0) + " deg within " +
                     num(threshold("radius_m"), 1) + " m of " + formatTime(m_anchor.t_s));
    }

private:
    YawDelta m_yaw;
    bool m_haveAnchor = false;
    double m_turned = 0.0;
    TraceRow m_anchor;
};

// Hill: the top (z above topHeight_m) within the budget after the first press.
class HillTopMonitor : public Monitor {
public:
    using Monitor::Monitor;
    void observe(const TraceRow &row) override
    {
        m_play.update(row);
        m_last = row;
        if (!m_play.started() || m_reached || failed())
            return;
        const double elapsed = row.t_s - m_play.firstPress_s();
        if (row.z_m > threshold("topHeight_m")) {
            m_reached = true;
            markExercised();
            setNote("top reached " + num(elapsed, 1) + " s after Play");
        } else if (moreThan(elapsed, threshold("within_s"))) {
            markExercised();
            fail(row, "never reaches the top of the hill: climb along the slope",
                 "z stayed below " + num(threshold("topHeight_m"), 2) + " m for " +
                     num(threshold("within_s"), 0) + " s");
        }
    }
    void finish(const RunEndInfo &end) override
    {
        Monitor::finish(end);
        if (!m_play.started() || m_reached || failed() || end.abnormal)
            return;
        markExercised();
        fail(m_last, "never reaches the top of the hill: climb along the slope",
             "z stayed below " + num(threshold("topHeight_m"), 2) + " m until the run ended");
    }

private:
    PlayTracker m_play;
    TraceRow m_last;
    bool m_reached = false;
};

// Hill: heading uphill (within maxHeadingOff_deg) by the time it has climbed climbHeight_m.
class UphillMonitor : public Monitor {
public:
    using Monitor::Monitor;
    void observe(const TraceRow &row) override
    {
        if (m_judged)
            return;
        const WorldDef *w = context().world;
        if (!w || row.z_m < threshold("climbHeight_m"))
            return;
        const int ramp = rampAt(*w, row.pose.x_m, row.pose.y_m);
        if (ramp < 0 || w->ramps[size_t(ramp)].slope_deg <= 0.0)
            return;
        m_judged = true;
        markExercised();
        const double off = toDeg(wrapRad(row.pose.yaw_rad - w->ramps[size_t(ramp)].direction_rad));
        if (std::fabs(off) > threshold("maxHeadingOff_deg"))
            fail(row, "never reorients uphill",
                 "climbing " + num(off, 0) + " deg off the uphill direction at z = " +
                     num(row.z_m, 2) + " m");
    }

private:
    bool m_judged = false;
};

// Hill: never driving forward with the nose down for 5 s ("check accel X/Y signs").
class DownhillMonitor : public Monitor {
public:
    using Monitor::Monitor;
    void observe(const TraceRow &row) override
    {
        const double pitch = toDeg(row.pitch_rad);
        // The temptation to head downhill comes at the top: a robot that never got there has not
        // been in the situation (its failures to head downhill for 5 s on the way still count).
        if (row.z_m > threshold("topHeight_m"))
            m_top = true;
        if (m_top)
            markExercised();
        if (pitch <= -threshold("minPitch_deg") && forwardCmd_mm_s(row) > 0.0) {
            if (m_since_s < 0.0)
                m_since_s = row.t_s;
            if (atLeast(row.t_s - m_since_s, threshold("maxDownhill_s")))
                fail(row, "check accel X/Y signs", "heading downhill since " + formatTime(m_since_s));
        } else {
            m_since_s = -1.0;
        }
    }

    void finish(const RunEndInfo &end) override
    {
        Monitor::finish(end);
        if (result().verdict == Verdict::NotExercised)
            setNote("the robot never reached the top (z > " + num(threshold("topHeight_m"), 2) + " m)");
    }

private:
    double m_since_s = -1.0;
    bool m_top = false;
};

} // namespace

void addCourseMonitors(std::vector<MonitorInfo> &r)
{
    const std::string nav = "course navigation", hill = "course hill";
    r.push_back({"P-goal", "goal beyond the wall in time", "reach the region beyond the wall within 40 s",
                 nav, "R4e", {{"within_s", 40.0, "time budget from the first Play press"}},
                 &makeMonitor<GoalIn40Monitor>});
    r.push_back({"P-rebump", "no quick re-bump", "no bump 0.5-4 s after a bump ended", nav, "R4d",
                 {{"minGap_s", 0.5, "shortest gap that is a quick re-bump (inclusive; shorter is the same contact)"},
                  {"maxGap_s", 4.0, "a gap of this or more is not a quick re-bump (exclusive)"}},
                 &makeMonitor<RebumpMonitor>});
    r.push_back({"P-alternate", "no left-then-right bumps",
                 "no left-then-right or right-then-left bumps within 10 s", nav, "R2c-iv",
                 {{"window_s", 10.0, "time between the two bumps"}}, &makeMonitor<AlternateBumpMonitor>});
    r.push_back({"P-stick", "no bumper held", "no bumper held for 5 s", nav, "R2c-iii",
                 {{"holdMax_s", 5.0, "continuous bumper press that fails"}}, &makeMonitor<StickMonitor>});
    r.push_back({"P-end-angle", "orientation at the end", "|angle| < 15 deg at the end", nav, "R2c-v",
                 {{"maxError_deg", 15.0, "heading error allowed at the end of the run"}},
                 &makeMonitor<EndAngleMonitor>});
    r.push_back({"P-circling", "no circling in place",
                 "no circling in place until the heading comes back", nav, "R4a",
                 {{"maxTurn_deg", 360.0, "rotation in one direction that counts as circling"},
                  {"radius_m", 0.5, "while staying within this distance"}},
                 &makeMonitor<CirclingMonitor>});
    r.push_back({"H-top", "top reached", "reach the top (z > 0.3 m) within the budget", hill, "R4e",
                 {{"topHeight_m", 0.3, "height of the centre that counts as the top"},
                  {"within_s", 80.0, "time budget from the first Play press"}},
                 &makeMonitor<HillTopMonitor>});
    r.push_back({"H-uphill", "reorients uphill", "reorient uphill before climbing", hill, "",
                 {{"climbHeight_m", 0.1, "height by which it must be heading uphill"},
                  {"maxHeadingOff_deg", 25.0, "allowed difference from the uphill direction"}},
                 &makeMonitor<UphillMonitor>});
    r.push_back({"H-downhill", "never heads downhill", "not heading downhill for 5 s", hill, "",
                 {{"maxDownhill_s", 5.0, "time driving forward nose-down that fails"},
                  {"minPitch_deg", 1.5, "pitch that counts as being on a slope"},
                  {"topHeight_m", 0.3, "height of the centre after which the check is exercised (the top)"}},
                 &makeMonitor<DownhillMonitor>});
}

} // namespace ks::sim::grading
