// scripted_rows.h - synthetic trace rows for the debugger tests (tick and time filled in, 80 ms ticks).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "ks/sim/trace.h"

namespace ks::test {

/** `count` rows at 80 ms; `fill(k, row)` sets the rest of row k. */
inline std::vector<ks::sim::TraceRow> scriptedRows(uint32_t count,
                                                   const std::function<void(uint32_t, ks::sim::TraceRow &)> &fill)
{
    std::vector<ks::sim::TraceRow> rows;
    for (uint32_t k = 0; k < count; ++k) {
        ks::sim::TraceRow r;
        r.tick = k;
        r.t_s = 0.08 * k;
        fill(k, r);
        rows.push_back(r);
    }
    return rows;
}

} // namespace ks::test
