// fuzz_suite.cpp - libFuzzer target for the suite loader: any bytes give a suite or diagnostics, and
// every accepted scenario's monitors can be created and run over a short synthetic trace.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "ks/sim/grading/monitors.h"
#include "ks/sim/grading/suite.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const std::string text(reinterpret_cast<const char *>(data), size);
    ks::sim::Diagnostics diagnostics;
    std::optional<ks::sim::SuiteDef> suite = ks::sim::parseSuite(text, "fuzz.json", diagnostics, false);
    if (!suite) {
        if (diagnostics.empty())
            std::abort();   // a rejected suite must say why
        return 0;
    }
    std::vector<ks::sim::TraceRow> rows(30);
    for (size_t i = 0; i < rows.size(); ++i) {
        rows[i].tick = uint32_t(i);
        rows[i].t_s = 0.08 * double(i);
        rows[i].pose.x_m = 0.01 * double(i);
        rows[i].leftCmd_mm_s = rows[i].rightCmd_mm_s = i > 10 ? 100 : 0;
        if (i == 5)
            rows[i].events |= ks::sim::kEventPressB0;
    }
    for (const auto &sc : suite->scenarios) {
        ks::sim::MonitorSet set;
        for (const auto &id : sc.monitors) {
            std::string error;
            if (!set.add(id, suite->thresholdsFor(sc, id), &error))
                std::abort();   // the loader validated every monitor and threshold
        }
        ks::sim::MonitorContext ctx;
        ctx.goal = sc.goal;
        ctx.duration_s = sc.duration_s;
        set.start(ctx);
        for (const auto &r : rows)
            set.observe(r);
        set.finish({rows.back().t_s, false, ""});
        if (set.results().size() != sc.monitors.size())
            std::abort();
    }
    return 0;
}
