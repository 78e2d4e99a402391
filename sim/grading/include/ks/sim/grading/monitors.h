// ks/sim/monitors.h - the course requirements as read-only observers of the per-tick trace.
//
// A monitor is an ARGoS-style loop function that only watches: start(context) once, observe(row)
// every control tick, finish(end) once. result() is valid at any time, so the GUI's live lamps
// and the headless grader run exactly the same code. One registry (monitorRegistry()) lists
// every monitor with its thresholds; `kobuki-studio list monitors`, the suite loader and the GUI
// read it.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ks/sim/trace.h"
#include "ks/sim/world.h"

namespace ks::sim {

/** Outcome of one monitor. */
enum class Verdict {
    NotExercised,  ///< the run never got into the situation the requirement is about
    Pass,
    Fail,
};

/** "pass", "fail", "not exercised". */
const char *verdictName(Verdict verdict);

/** The first failing moment: where, when, in which state, and what to do about it. */
struct Evidence {
    double t_s = 0.0;      ///< simulated time of the failing tick
    Pose pose;             ///< true pose at that tick
    int32_t state = -1;    ///< controller state id when known, -1 unknown
    std::string hint;      ///< one line in the course's language ("not backing up enough")
    std::string detail;    ///< the measurement that failed ("forward command for 0.64 s > 0.50 s")
};

/** Current (live) or final verdict of a monitor. */
struct MonitorResult {
    std::string id;
    Verdict verdict = Verdict::NotExercised;
    bool final = false;                ///< true after finish()
    std::optional<Evidence> failure;   ///< set when verdict == Fail
    std::string note;                  ///< short remark on a pass / not exercised ("no bump happened")
};

/** A named, documented parameter of a monitor. Suites override it as "<id>.<name>". */
struct ThresholdDef {
    std::string name;    ///< e.g. "stopAfter_s" (unit in the name)
    double value = 0.0;  ///< default, from requirements.md
    std::string doc;     ///< one line
};

/** Resolved threshold values of one monitor instance (name -> value). */
using Thresholds = std::map<std::string, double>;

/** What a monitor may know about the run before it starts. */
struct MonitorContext {
    const WorldDef *world = nullptr;    ///< floor edges, holes, obstacles, ramps; may be null
    std::optional<GoalDef> goal;        ///< the scenario's goal region (overrides the world's)
    double controlPeriod_s = 0.080;
    double duration_s = 60.0;           ///< planned run length
    /// Ids of the monitors judged together with this one (MonitorSet fills it). A composite
    /// monitor (R2c-iv) does not charge again a failure that one of these already reports.
    std::vector<std::string> alongside;
};

/** How the run ended (R4c takes this as input). */
struct RunEndInfo {
    double t_s = 0.0;           ///< simulated time of the last row
    bool abnormal = false;      ///< crash, exit(), abort(), watchdog, fatal loop fault
    std::string message;        ///< "abnormal termination at t = 12.34 s (SIGSEGV ...)"
};

class Monitor;

/** One registry entry. */
struct MonitorInfo {
    std::string id;                      ///< "R2c-iii", "P-rebump"
    std::string title;                   ///< "objects"
    std::string requirement;             ///< what it checks, from requirements.md
    std::string group;                   ///< "requirement", "course navigation", "course hill"
    std::string twinOf;                  ///< for course-parity checks: the requirement it mirrors
    std::vector<ThresholdDef> thresholds;
    std::unique_ptr<Monitor> (*create)(const MonitorInfo &info, const Thresholds &values) = nullptr;
};

/** Every monitor, in report order. */
const std::vector<MonitorInfo> &monitorRegistry();

/** The entry with this id, or null. */
const MonitorInfo *findMonitor(const std::string &id);

/**
 * Creates a monitor with defaults overridden by `overrides` (names without the id prefix).
 * Returns null and sets *error for an unknown id or threshold name.
 */
std::unique_ptr<Monitor> createMonitor(const std::string &id, const Thresholds &overrides,
                                       std::string *error);

/** Base of every monitor. Observers only: they never change the run. */
class Monitor {
public:
    Monitor(const MonitorInfo &info, Thresholds values);
    virtual ~Monitor() = default;
    Monitor(const Monitor &) = delete;
    Monitor &operator=(const Monitor &) = delete;

    /** Called once before the first row. */
    virtual void start(const MonitorContext &context);
    /** Called for every trace row, in order. */
    virtual void observe(const TraceRow &row) = 0;
    /** Called once after the last row; settles pending checks. */
    virtual void finish(const RunEndInfo &end);

    /** The verdict so far (live), or the final one after finish(). */
    const MonitorResult &result() const { return m_result; }
    const MonitorInfo &info() const { return m_info; }
    /** A resolved threshold value. */
    double threshold(const std::string &name) const;

protected:
    /** Records the first failure (later ones are ignored): the verdict becomes Fail. */
    void fail(const TraceRow &row, const std::string &hint, const std::string &detail);
    /** Same, at an explicit time and pose (for checks settled after the fact). */
    void failAt(double t_s, const Pose &pose, int32_t state, const std::string &hint,
                const std::string &detail);
    /** The situation happened: NotExercised becomes Pass unless already failed. */
    void markExercised();
    bool failed() const { return m_result.verdict == Verdict::Fail; }
    void setNote(const std::string &note) { m_result.note = note; }

    const MonitorContext &context() const { return m_context; }

private:
    const MonitorInfo &m_info;
    Thresholds m_values;
    MonitorContext m_context;
    MonitorResult m_result;
};

/**
 * A set of monitors run together over one trace (a scenario's counted monitors, or the GUI's lamps).
 * Feed rows with observe(); results() is live.
 */
class MonitorSet {
public:
    /** Adds a monitor; overrides are "<name>" -> value for that monitor. */
    bool add(const std::string &id, const Thresholds &overrides, std::string *error);
    void start(const MonitorContext &context);
    void observe(const TraceRow &row);
    void finish(const RunEndInfo &end);
    std::vector<MonitorResult> results() const;
    size_t size() const { return m_monitors.size(); }

private:
    std::vector<std::unique_ptr<Monitor>> m_monitors;
};

/** Convenience: runs the given monitors over a whole recorded trace. */
std::vector<MonitorResult> evaluateTrace(const std::vector<std::string> &ids,
                                         const std::map<std::string, Thresholds> &overrides,
                                         const MonitorContext &context,
                                         const std::vector<TraceRow> &rows, const RunEndInfo &end,
                                         std::string *error);

} // namespace ks::sim
