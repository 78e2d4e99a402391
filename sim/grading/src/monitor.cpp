// monitor.cpp - the Monitor base, the one registry of monitors, MonitorSet and the geometry helpers.
#include <cstdio>

#include "monitor_support.h"
#include "monitor_registry.h"

namespace ks::sim {

const char *verdictName(Verdict verdict)
{
    switch (verdict) {
    case Verdict::Pass:
        return "pass";
    case Verdict::Fail:
        return "fail";
    case Verdict::NotExercised:
        break;
    }
    return "not exercised";
}

Monitor::Monitor(const MonitorInfo &info, Thresholds values) : m_info(info), m_values(std::move(values))
{
    m_result.id = info.id;
}

void Monitor::start(const MonitorContext &context) { m_context = context; }

void Monitor::finish(const RunEndInfo &) { m_result.final = true; }

double Monitor::threshold(const std::string &name) const
{
    auto it = m_values.find(name);
    // Contract: monitors only ask for thresholds declared in their registry entry.
    return it == m_values.end() ? 0.0 : it->second;
}

void Monitor::fail(const TraceRow &row, const std::string &hint, const std::string &detail)
{
    failAt(row.t_s, row.pose, row.state, hint, detail);
}

void Monitor::failAt(double t_s, const Pose &pose, int32_t state, const std::string &hint,
                     const std::string &detail)
{
    if (m_result.verdict == Verdict::Fail)
        return;
    m_result.verdict = Verdict::Fail;
    m_result.failure = Evidence{t_s, pose, state, hint, detail};
}

void Monitor::markExercised()
{
    if (m_result.verdict == Verdict::NotExercised)
        m_result.verdict = Verdict::Pass;
}

const std::vector<MonitorInfo> &monitorRegistry()
{
    static const std::vector<MonitorInfo> registry = [] {
        std::vector<MonitorInfo> r;
        grading::addRequirementMonitors(r);
        grading::addPerformanceMonitors(r);
        grading::addCourseMonitors(r);
        return r;
    }();
    return registry;
}

const MonitorInfo *findMonitor(const std::string &id)
{
    for (const auto &m : monitorRegistry()) {
        if (m.id == id)
            return &m;
    }
    return nullptr;
}

std::unique_ptr<Monitor> createMonitor(const std::string &id, const Thresholds &overrides,
                                       std::string *error)
{
    const MonitorInfo *info = findMonitor(id);
    if (!info) {
        if (error)
            *error = "unknown monitor '" + id + "' (see 'kobuki-studio list monitors')";
        return nullptr;
    }
    Thresholds values;
    for (const auto &t : info->thresholds)
        values[t.name] = t.value;
    for (const auto &[name, value] : overrides) {
        if (!values.count(name)) {
            if (error) {
                std::string known;
                for (const auto &t : info->thresholds)
                    known += (known.empty() ? "" : ", ") + t.name;
                *error = "monitor " + id + " has no threshold '" + name + "' (it has: " +
                         (known.empty() ? "none" : known) + ")";
            }
            return nullptr;
        }
        values[name] = value;
    }
    return info->create(*info, values);
}

bool MonitorSet::add(const std::string &id, const Thresholds &overrides, std::string *error)
{
    auto m = createMonitor(id, overrides, error);
    if (!m)
        return false;
    m_monitors.push_back(std::move(m));
    return true;
}

void MonitorSet::start(const MonitorContext &context)
{
    MonitorContext shared = context;
    for (const auto &m : m_monitors)
        shared.alongside.push_back(m->info().id);
    for (auto &m : m_monitors)
        m->start(shared);
}

void MonitorSet::observe(const TraceRow &row)
{
    for (auto &m : m_monitors)
        m->observe(row);
}

void MonitorSet::finish(const RunEndInfo &end)
{
    for (auto &m : m_monitors)
        m->finish(end);
}

std::vector<MonitorResult> MonitorSet::results() const
{
    std::vector<MonitorResult> out;
    out.reserve(m_monitors.size());
    for (const auto &m : m_monitors)
        out.push_back(m->result());
    return out;
}

std::vector<MonitorResult> evaluateTrace(const std::vector<std::string> &ids,
                                         const std::map<std::string, Thresholds> &overrides,
                                         const MonitorContext &context,
                                         const std::vector<TraceRow> &rows, const RunEndInfo &end,
                                         std::string *error)
{
    MonitorSet set;
    static const Thresholds kNone;
    for (const auto &id : ids) {
        auto it = overrides.find(id);
        if (!set.add(id, it == overrides.end() ? kNone : it->second, error))
            return {};
    }
    set.start(context);
    for (const auto &row : rows)
        set.observe(row);
    set.finish(end);
    return set.results();
}

namespace grading {

bool pointInPolygon(const Polygon &poly, double x, double y)
{
    bool inside = false;
    const size_t n = poly.size();
    for (size_t i = 0, j = n - 1; i < n; j = i++) {
        const Vec2 &a = poly[i], &b = poly[j];
        if ((a.y > y) != (b.y > y) && x < (b.x - a.x) * (y - a.y) / (b.y - a.y) + a.x)
            inside = !inside;
    }
    return inside;
}

bool onFloor(const WorldDef &world, double x, double y)
{
    if (world.floors.empty())
        return true;
    for (const auto &f : world.floors) {
        if (pointInPolygon(f, x, y))
            return true;
    }
    return false;
}

int holeAt(const WorldDef &world, double x, double y)
{
    for (size_t i = 0; i < world.holes.size(); ++i) {
        if (pointInPolygon(world.holes[i].outline, x, y))
            return int(i);
    }
    return -1;
}

int rampAt(const WorldDef &world, double x, double y)
{
    for (size_t i = 0; i < world.ramps.size(); ++i) {
        if (pointInPolygon(world.ramps[i].outline, x, y))
            return int(i);
    }
    return -1;
}

Vec2 bodyToWorld(const Pose &pose, double bx_m, double by_m)
{
    const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
    return {pose.x_m + c * bx_m - s * by_m, pose.y_m + s * bx_m + c * by_m};
}

std::string formatTime(double t_s)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "t = %.2f s", t_s);
    return buf;
}

std::string num(double v, int digits)
{
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
}

} // namespace grading
} // namespace ks::sim
