// Headless break: scan a row stream for the first tick where a condition holds; report it as text.
#include "ks/sim/debug/break_run.h"

#include <cstdio>

namespace ks::sim::debug {

BreakStop runUntilBreak(const Expr &condition, const std::function<bool(TraceRow *row)> &next, bool isSimulator)
{
    BreakStop stop;
    TraceRow row;
    while (next(&row)) {
        ++stop.rowsSeen;
        stop.row = row;
        const ExprResult r = condition.evaluate(ExprEnv(&stop.row, isSimulator));
        if (!r.ok) {
            if (stop.faults.empty())
                stop.faults = r.error + " (first at tick " + std::to_string(row.tick) + ")";
            continue;
        }
        if (r.value.truthy()) {
            stop.hit = true;
            break;
        }
    }
    return stop;
}

BreakStop runUntilBreak(const Expr &condition, std::span<const TraceRow> rows, bool isSimulator)
{
    size_t index = 0;
    return runUntilBreak(condition, [&](TraceRow *row) {
        if (index >= rows.size())
            return false;
        *row = rows[index++];
        return true;
    }, isSimulator);
}

std::string formatBreakStop(const BreakStop &stop, const Expr &condition, const BreakReportOptions &options)
{
    char buf[160];
    std::string out;
    if (!stop.hit) {
        std::snprintf(buf, sizeof buf, " never held in %llu ticks (%.2f s)\n",
                      static_cast<unsigned long long>(stop.rowsSeen), stop.rowsSeen ? stop.row.t_s : 0.0);
        out = "break: " + condition.text() + buf;
    } else {
        std::snprintf(buf, sizeof buf, " held at tick %u, t = %.2f s, state ", stop.row.tick, stop.row.t_s);
        out = "break: " + condition.text() + buf + stateName(stop.row.state, options.stateNames);
        if (stop.row.state >= 0 && stateName(stop.row.state, options.stateNames) != std::to_string(stop.row.state))
            out += " (" + std::to_string(stop.row.state) + ")";
        out += "\n";
        for (const FieldValue &f : rowFields(stop.row, options.isSimulator)) {
            if (f.name == "state" || f.name == "tick" || f.name == "t")
                continue;   // already in the first line
            out += "  " + f.name + " = " + f.value + "\n";
        }
    }
    if (!stop.faults.empty())
        out += "note: the condition could not be evaluated on some ticks: " + stop.faults + "\n";
    return out;
}

} // namespace ks::sim::debug
