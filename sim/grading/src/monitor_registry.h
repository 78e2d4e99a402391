// monitor_registry.h - each monitor source file appends its entries to the one registry.
#pragma once

#include <memory>
#include <vector>

#include "ks/sim/grading/monitors.h"
#include "monitor_support.h"

namespace ks::sim::grading {

/** R1 ... R3 (monitors_requirements.cpp). */
void addRequirementMonitors(std::vector<MonitorInfo> &registry);
/** R4a ... R4e (monitors_performance.cpp). */
void addPerformanceMonitors(std::vector<MonitorInfo> &registry);
/** The course grader's public debug checks (monitors_course.cpp). */
void addCourseMonitors(std::vector<MonitorInfo> &registry);

/** True when the row's centre is inside the context's goal region. */
bool goalReachedAt(const MonitorContext &ctx, const TraceRow &row);

/**
 * Goal in time: R4e (budget from the goal, or average progress without a goal) and the course's
 * "goal beyond the wall within 40 s" (fixedBudget: threshold within_s, not exercised without a goal).
 */
class GoalTimeMonitor : public Monitor {
public:
    GoalTimeMonitor(const MonitorInfo &info, const Thresholds &values, bool fixedBudget);
    void observe(const TraceRow &row) override;
    void finish(const RunEndInfo &end) override;

private:
    double budget_s() const;
    std::string hint() const;
    bool m_fixedBudget;
    PlayTracker m_play;
    TraceRow m_last;
    bool m_reached = false;
    double m_run_s = 0.0, m_best_m = 0.0;
};

/** Factory used by registry entries. */
template <class T>
std::unique_ptr<Monitor> makeMonitor(const MonitorInfo &info, const Thresholds &values)
{
    return std::make_unique<T>(info, values);
}

} // namespace ks::sim::grading
