// monitors_performance.cpp - monitors R4a (turnabout) to R4e (timeliness) of requirements.md.
#include <algorithm>
#include <cmath>
#include <deque>
#include <map>

extern "C" {
#include "ks/loop.h"
}
#include "monitor_registry.h"
#include "monitor_support.h"

namespace ks::sim::grading {

// Shared with monitors_course.cpp (goal-in-time checks).
bool goalReachedAt(const MonitorContext &ctx, const TraceRow &row)
{
    return ctx.goal && pointInPolygon(ctx.goal->outline, row.pose.x_m, row.pose.y_m);
}

namespace {

// ---- R4a turnabout -----------------------------------------------------------------------------
class TurnaboutMonitor : public Monitor {
public:
    using Monitor::Monitor;
    void observe(const TraceRow &row) override
    {
        const double d = m_yaw.update(row);
        if (std::fabs(row.forwardSpeed_m_s) >= threshold("inPlaceSpeed_m_s")) {
            m_turned = 0.0;
            return;
        }
        if (std::fabs(d) <= threshold("deadband_deg"))
            return;
        if (m_turned != 0.0 && (d > 0) != (m_turned > 0))
            m_turned = 0.0;  // reversed: a new rotation
        if (m_turned == 0.0)
            m_startRow = row;
        m_turned += d;
        if (std::fabs(m_turned) >= threshold("exercisedAt_deg"))
            markExercised();
        if (std::fabs(m_turned) > threshold("maxRotation_deg"))
            fail(m_startRow, "never rotate in place more than 180 deg: turn the shorter way",
                 "one rotation in place reached " + num(std::fabs(m_turned), 0) + " deg (started at " +
                     formatTime(m_startRow.t_s) + ", " + formatTime(row.t_s) + " now)");
    }
    void finish(const RunEndInfo &end) override
    {
        Monitor::finish(end);
        if (result().verdict == Verdict::NotExercised)
            setNote("the robot never rotated in place");
    }

private:
    YawDelta m_yaw;
    double m_turned = 0.0;
    TraceRow m_startRow;
};

// ---- R4b chattering ----------------------------------------------------------------------------
class ChatterMonitor : public Monitor {
public:
    using Monitor::Monitor;
    void observe(const TraceRow &row) override
    {
        const double window = threshold("window_s");
        bool flip = false;
        for (int w = 0; w < 2; ++w) {
            const int16_t cmd = w == 0 ? row.leftCmd_mm_s : row.rightCmd_mm_s;
            if (cmd == 0)
                continue;
            const int sign = cmd > 0 ? 1 : -1;
            if (m_sign[w] != 0 && sign != m_sign[w])
                flip = true;
            m_sign[w] = sign;
        }
        if (commandsMotion(row))
            markExercised();
        if (flip) {
            m_flips.push_back(row.t_s);
            while (!m_flips.empty() && atLeast(row.t_s - m_flips.front(), window))
                m_flips.pop_front();
            if (int(m_flips.size()) > int(threshold("maxFlips")))
                fail(row, "no erratic motion: a state must last long enough to do its job",
                     "wheel direction flipped " + std::to_string(m_flips.size()) + " times in " +
                         num(window, 0) + " s (allowed " + num(threshold("maxFlips"), 0) + ")");
        }
        if (row.state >= 0 && m_state >= 0 && row.state != m_state) {
            m_changes.push_back(row.t_s);
            while (!m_changes.empty() && atLeast(row.t_s - m_changes.front(), window))
                m_changes.pop_front();
            if (int(m_changes.size()) > int(threshold("maxStateChanges")))
                fail(row, "no chattering between states: add hysteresis or a minimum time per state",
                     "the state changed " + std::to_string(m_changes.size()) + " times in " +
                         num(window, 0) + " s (allowed " + num(threshold("maxStateChanges"), 0) + ")");
        }
        if (row.state >= 0)
            m_state = row.state;
    }

private:
    int m_sign[2] = {0, 0};
    int32_t m_state = -1;
    std::deque<double> m_flips, m_changes;
};

// ---- R4c abnormal termination ------------------------------------------------------------------
class TerminationMonitor : public Monitor {
public:
    using Monitor::Monitor;
    void observe(const TraceRow &row) override
    {
        markExercised();
        m_last = row;
        if ((row.faults & KS_FAULTS_FATAL) || (row.events & kEventFault))
            fail(row, "the controller must always write both wheel speeds within +/-700 mm/s",
                 ks_fault_describe(row.faults));
    }
    void finish(const RunEndInfo &end) override
    {
        Monitor::finish(end);
        markExercised();
        // A call the sandbox stopped (docs/sandbox.md) needs another hint than a crash.
        const bool sandboxed = end.message.find("(not allowed in the simulator)") != std::string::npos;
        if (end.abnormal)
            failAt(end.t_s, m_last.pose, m_last.state,
                   sandboxed ? "the controller must only compute and print: no files, network, "
                               "processes or signals to others"
                             : "the controller must never crash, exit or hang (check pointers, array indices, loops)",
                   end.message.empty() ? "abnormal termination" : end.message);
    }

private:
    TraceRow m_last;
};

// ---- R4d hugging -------------------------------------------------------------------------------
class HuggingMonitor : public Monitor {
public:
    using Monitor::Monitor;
    void observe(const TraceRow &row) override
    {
        const bool bump = anyBump(row);
        if (!bump) {
            if (m_bumping)
                m_released_s = row.t_s;
            m_bumping = false;
            return;
        }
        markExercised();
        if (m_bumping)
            return;
        m_bumping = true;
        if (m_released_s >= 0.0 && !atLeast(row.t_s - m_released_s, threshold("separation_s")))
            return;  // the same contact bouncing
        auto &times = m_contacts[row.contactObstacle];
        times.push_back(row.t_s);
        while (!times.empty() && moreThan(row.t_s - times.front(), threshold("window_s")))
            times.pop_front();
        if (int(times.size()) >= int(threshold("contacts")))
            fail(row, "do not navigate by touching the obstacle: back up and turn far enough away",
                 std::to_string(times.size()) + " separate contacts with the same obstacle within " +
                     num(threshold("window_s"), 0) + " s (first at " + formatTime(times.front()) + ")");
    }

private:
    bool m_bumping = false;
    double m_released_s = -1.0;
    std::map<int32_t, std::deque<double>> m_contacts;
};

} // namespace

// ---- R4e timeliness (and the course's goal-in-40-s check) ----------------------------------------
// With a goal: reach it within its budget from the first press. Without: average progress along the
// ground orientation per running second.
GoalTimeMonitor::GoalTimeMonitor(const MonitorInfo &info, const Thresholds &values, bool fixedBudget)
    : Monitor(info, values), m_fixedBudget(fixedBudget)
{
}

double GoalTimeMonitor::budget_s() const
{
    if (m_fixedBudget)
        return threshold("within_s");
    const auto &g = context().goal;
    if (g && g->within_s > 0.0)
        return g->within_s;
    return context().duration_s - m_play.firstPress_s();
}

void GoalTimeMonitor::observe(const TraceRow &row)
{
    m_play.update(row);
    m_last = row;
    if (!m_play.started() || m_reached || failed())
        return;
    if (m_play.running() && !m_play.pressedNow())
        m_run_s += m_play.dt();
    m_best_m = std::max(m_best_m, m_play.progress_m(row));
    if (!context().goal)
        return;
    const double elapsed = row.t_s - m_play.firstPress_s();
    if (goalReachedAt(context(), row)) {
        m_reached = true;
        markExercised();
        setNote("goal reached " + num(elapsed, 1) + " s after Play (budget " + num(budget_s(), 0) + " s)");
    } else if (moreThan(elapsed, budget_s())) {
        markExercised();
        fail(row, hint(), "goal not reached " + num(budget_s(), 0) + " s after the first Play press");
    }
}

void GoalTimeMonitor::finish(const RunEndInfo &end)
{
    Monitor::finish(end);
    if (!m_play.started() || m_reached || failed()) {
        if (!m_play.started())
            setNote("Play was never pressed");
        return;
    }
    if (end.abnormal) {
        setNote("the run ended abnormally before the goal was reached (see R4c)");
        return;
    }
    if (context().goal) {
        markExercised();
        fail(m_last, hint(),
             "goal not reached by the end of the run (" + num(m_last.t_s - m_play.firstPress_s(), 1) +
                 " s after Play, budget " + num(budget_s(), 0) + " s)");
        return;
    }
    if (m_fixedBudget) {
        setNote("no goal region in this scenario");
        return;
    }
    if (!atLeast(m_run_s, threshold("minRun_s"))) {
        setNote("ran too briefly to judge the average progress");
        return;
    }
    markExercised();
    const double avg = 1000.0 * std::max(0.0, m_best_m) / m_run_s;
    if (avg < threshold("minAverageProgress_mm_s"))
        fail(m_last, hint(),
             "average progress along the ground orientation " + num(avg, 0) + " mm/s (needs " +
                 num(threshold("minAverageProgress_mm_s"), 0) + ")");
    else
        setNote("average progress " + num(avg, 0) + " mm/s");
}

std::string GoalTimeMonitor::hint() const
{
    return m_fixedBudget ? "couldn't avoid obstacle on time"
                         : "reach the goal in a timely manner: drive on as soon as the way is clear";
}

namespace {
class TimelinessMonitor : public GoalTimeMonitor {
public:
    TimelinessMonitor(const MonitorInfo &info, const Thresholds &values)
        : GoalTimeMonitor(info, values, false)
    {
    }
};
} // namespace

void addPerformanceMonitors(std::vector<MonitorInfo> &r)
{
    r.push_back({"R4a", "turnabout", "it never rotates in place more than 180 deg", "requirement", "",
                 {{"maxRotation_deg", 180.0, "largest continuous rotation in place"},
                  {"inPlaceSpeed_m_s", 0.02, "|forward speed| below which a rotation is in place"},
                  {"deadband_deg", 0.05, "per-tick rotation ignored (sensor-free true pose jitter)"},
                  {"exercisedAt_deg", 10.0, "rotation in place that counts as exercising the check"}},
                 &makeMonitor<TurnaboutMonitor>});
    r.push_back({"R4b", "chattering", "no erratic motion or chattering", "requirement", "",
                 {{"window_s", 2.0, "sliding window"},
                  {"maxFlips", 4.0, "wheel-command direction flips allowed in the window"},
                  {"maxStateChanges", 10.0, "controller state changes allowed in the window (when known)"}},
                 &makeMonitor<ChatterMonitor>});
    r.push_back({"R4c", "abnormal termination", "the controller never terminates abnormally",
                 "requirement", "",
                 {{"watchdog_ms", 10.0, "CPU time per controller call (enforced by the isolated runner)"}},
                 &makeMonitor<TerminationMonitor>});
    r.push_back({"R4d", "hugging", "it does not repeatedly touch an obstacle as a way to navigate",
                 "requirement", "",
                 {{"contacts", 3.0, "separate contacts with the same obstacle that fail"},
                  {"window_s", 30.0, "within this time"},
                  {"separation_s", 0.3, "bumper released this long before a new contact counts"}},
                 &makeMonitor<HuggingMonitor>});
    r.push_back({"R4e", "timeliness", "it reaches its goals in a timely manner", "requirement", "",
                 {{"minAverageProgress_mm_s", 30.0, "without a goal: average progress along the ground orientation"},
                  {"minRun_s", 10.0, "without a goal: running time needed to judge"}},
                 &makeMonitor<TimelinessMonitor>});
}

} // namespace ks::sim::grading
