// debug_controller.h - the IDE's debugger model: breakpoints, state names, the chart mapping, "why not".
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <QJsonArray>
#include <QObject>
#include <QString>
#include <QStringList>

#include "ks/editor/chart.h"
#include "ks/sim/debug/breakpoints.h"
#include "ks/sim/grading/monitors.h"

namespace ks::app {

class RunController;

/** One breakpoint as the IDE lists it (stable id, survives rebuilds of the controller). */
struct DebugBreakpoint {
    enum class Kind { EnterState, Transition, AnyStateChange, Condition, Monitor };
    int id = 0;
    Kind kind = Kind::Condition;
    bool enabled = true;
    uint32_t hits = 0;
    QString stateName;        ///< EnterState: the enumerator / chart state name
    QString transitionId;     ///< Transition: chart transition id ("T4")
    QString condition;        ///< Condition: the C expression as typed
    QString monitorId;        ///< Monitor: registry id ("R1")
    QString description;      ///< "break when entering DRIVE"
    QString problem;          ///< non-empty when it cannot be checked for the current program
};

/** One row of the variables table. */
struct VariableValue {
    QString name;
    QString value;
};

/** One outgoing transition of the active state with its guard's verdict on the shown row. */
struct WhyNotLine {
    QString transitionId;     ///< chart transition id (empty for hand-written C)
    QString transition;       ///< "DRIVE -> TURN" or, for a breakpoint condition, its text
    int priority = 1;
    QString guard;            ///< the C guard ("" = none)
    QString verdict;          ///< "fires", "false", "true but priority 1 fires first", "waiting: after 500 ms"
    bool fires = false;
    QString values;           ///< "netDistance = 120, distanceAtManeuverStart = 0"
};

/** The "why not?" report for one row. */
struct WhyNotView {
    QString state;            ///< active state name
    QString note;             ///< e.g. why only breakpoint conditions are listed for hand-written C
    QList<WhyNotLine> lines;
};

/**
 * Debugger state of the IDE. Owns the breakpoints (stable ids; rebuilt into a
 * ks::sim::debug::BreakpointSet whenever the program changes) and installs the per-row check in
 * RunController, so a run stops on the exact tick. Knows the controller's state names (the enum
 * of the built source) and, for a statechart run, maps state values to chart states and state
 * changes to chart transitions.
 */
class DebugController : public QObject {
    Q_OBJECT
public:
    explicit DebugController(RunController *run, QObject *parent = nullptr);
    ~DebugController() override;

    /**
     * The program of the next run: its C source (state names are read from its enum) and, when it
     * was generated from a statechart, that chart (nullopt for hand-written C).
     */
    void setProgram(const QString &sourcePath, std::optional<ks::editor::Chart> chart,
                    const QString &modulePath = QString());
    /** What monitor breakpoints need to know about the world (like the live lamps). */
    void setMonitorContext(const ks::sim::MonitorContext &context);

    const QStringList &stateNames() const { return m_stateNames; }
    /** "DRIVE", the number when unnamed, "unknown" for -1. */
    QString stateName(int32_t state) const;
    bool isChartRun() const { return m_chart.has_value(); }
    const std::optional<ks::editor::Chart> &chart() const { return m_chart; }
    /** Chart node id of a state value (chart runs), empty otherwise. */
    QString chartStateId(int32_t state) const;
    /** State value of a chart leaf id or state name, -1 if none. */
    int32_t stateValue(const QString &chartIdOrName) const;
    /** Chart transition that took the chart from state `from` to `to`, empty if none is known. */
    QString firedTransition(int32_t from, int32_t to) const;
    /** 1-based line of `case NAME:` (else the enumerator) in the controller source, 0 if none. */
    int sourceLineOfState(const QString &name) const;

    // ---- breakpoints ----
    const QList<DebugBreakpoint> &breakpoints() const { return m_breakpoints; }
    int addEnterState(const QString &stateName);
    int addChartTransition(const QString &transitionId);
    int addAnyStateChange();
    /** Compiles `text`; 0 and *error ("column 5: unknown field ...") when it does not compile. */
    int addCondition(const QString &text, QString *error);
    /** A requirement monitor failing (its registry id); 0 and *error when unknown. */
    int addMonitor(const QString &monitorId, QString *error);
    bool remove(int id);
    bool setEnabled(int id, bool enabled);
    /** Adds an enter-state breakpoint, or removes the one that exists. Returns true when added. */
    bool toggleEnterState(const QString &stateName);
    /** Same for a chart transition. */
    bool toggleChartTransition(const QString &transitionId);
    /**
     * The breakpoints as stored in the workspace settings: one object per breakpoint with "kind"
     * ("enter-state", "transition", "state-change", "condition", "monitor"), "enabled" and its
     * subject ("state", "transition", "condition", "monitor"); no ids, no hit counts.
     */
    QJsonArray toJson() const;
    /**
     * Replaces all breakpoints by the stored ones (unknown kinds are skipped). A condition that does
     * not compile for the current program is kept and shows its problem, like after a rebuild.
     */
    void restore(const QJsonArray &stored);
    /**
     * A one-shot stop, apart from the breakpoints: the run stops on its first row at or after
     * `t_s` (the failing moment of a graded run) and stopped() says `reason`. It stays armed
     * across the rebuild and restart that reproduce the run; t_s < 0 cancels it.
     */
    void stopAtTime(double t_s, const QString &reason);
    bool stopAtTimePending() const { return m_stopAt_s >= 0; }
    /** Hits of the tick the run stopped at (empty when it did not stop at a breakpoint). */
    const std::vector<ks::sim::debug::BreakHit> &lastHits() const { return m_lastHits; }
    /** "Stopped at t = 1.20 s (tick 15): condition ... became true" for the last stop. */
    QString lastStopText() const { return m_lastStop; }

    // ---- values of a row ----
    /** Seconds the run had been in row i's state at row i. */
    double timeInState(size_t rowIndex) const;
    /** Chart constants, chart/controller variables, state and time in state at row i. */
    QList<VariableValue> variablesAt(size_t rowIndex) const;
    /** Every outgoing transition of row i's state with its guard evaluated on row i. */
    WhyNotView whyNot(size_t rowIndex) const;

signals:
    /** The list, a breakpoint's enabled flag or hit count changed. */
    void breakpointsChanged();
    /** The run stopped at a breakpoint (after RunController::breakHit); `text` says which and why. */
    void stopped(uint32_t tick, const QString &text);

private:
    struct MonitorWatch;
    bool check(const ks::sim::TraceRow *prev, const ks::sim::TraceRow &row);
    void rebuildSet();
    void restartMonitors(size_t rows);
    int append(DebugBreakpoint bp);
    ks::sim::debug::ExprOptions exprOptions() const;
    std::vector<double> valuesAt(size_t rowIndex) const;
    /** The same with options already built (exprOptions() is not free: callers per row reuse it). */
    std::vector<double> valuesAt(const ks::sim::debug::ExprOptions &options, size_t rowIndex) const;
    QString describe(const DebugBreakpoint &bp) const;

    RunController *m_run;
    QString m_source;                      ///< controller source text
    std::optional<ks::editor::Chart> m_chart;
    QStringList m_stateNames;
    QStringList m_leafIds;                 ///< chart: leaf id by state value
    std::vector<ks::sim::debug::VariableDecl> m_declared;   ///< the controller's statics (hand-written C)
    bool m_programKnown = false;
    ks::sim::MonitorContext m_monitorContext;
    QList<DebugBreakpoint> m_breakpoints;
    int m_nextId = 1;
    std::unique_ptr<ks::sim::debug::BreakpointSet> m_set;
    std::vector<int> m_setToId;            ///< BreakpointSet id -> DebugBreakpoint id (index = set id)
    std::vector<std::shared_ptr<MonitorWatch>> m_watches;
    std::vector<ks::sim::debug::BreakHit> m_lastHits, m_pendingHits;
    QString m_lastStop;
    double m_stopAt_s = -1.0;   ///< stopAtTime(): -1 = none
    QString m_stopAtReason;
};

} // namespace ks::app
