// ks/sim/debug/break_run.h - headless `--break EXPR`: run until a condition holds, then report the tick.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "ks/sim/debug/expr.h"
#include "ks/sim/trace.h"

namespace ks::sim::debug {

/** Where a break-run stopped. */
struct BreakStop {
    bool hit = false;            ///< false: the rows ended and the condition never held
    TraceRow row;                ///< the row where it held (the last row seen when not hit)
    uint64_t rowsSeen = 0;
    std::string faults;          ///< first evaluation fault seen ("integer division by zero at column 7"), if any
};

/** Context of the report: how to name states and variables. */
struct BreakReportOptions {
    std::vector<std::string> stateNames;
    bool isSimulator = true;
};

/**
 * Pulls rows from `next` (which returns false when the run is over) and stops at the first row
 * where `condition` holds (level, not edge: a condition true from tick 0 stops at tick 0).
 */
BreakStop runUntilBreak(const Expr &condition, const std::function<bool(TraceRow *row)> &next,
                        bool isSimulator = true);

/** The same over rows already simulated. */
BreakStop runUntilBreak(const Expr &condition, std::span<const TraceRow> rows, bool isSimulator = true);

/**
 * The text `kobuki-studio run --break` prints:
 *   break: <expr> held at tick 155, t = 12.40 s, state DRIVE (4)
 *   <field> = <value>   (one line per sensor, input and pose field)
 * or "break: <expr> never held in <n> ticks (<t> s)" when not hit.
 */
std::string formatBreakStop(const BreakStop &stop, const Expr &condition, const BreakReportOptions &options = {});

} // namespace ks::sim::debug
