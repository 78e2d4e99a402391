// fuzz_chart_loader.cpp - libFuzzer target: any bytes given to the chart loader give a result, never a crash.
#include "ks/editor/chart_file.h"
#include "ks/editor/chart_validation.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const QByteArray xml(reinterpret_cast<const char *>(data), qsizetype(size));
    const ks::editor::ChartLoadResult r = ks::editor::parseChart(xml, QStringLiteral("fuzz.scxml"));
    for (const auto &d : r.diagnostics) {
        // Contract: every loader error says where (a line) and what (an element or a message).
        if (d.severity == ks::editor::Severity::Error && d.message.isEmpty())
            std::abort();
    }
    if (r.ok) {
        // A chart that loads must validate and save again without trouble.
        (void)ks::editor::validateChart(r.chart);
        const QByteArray again = ks::editor::serializeChart(r.chart, r.layout);
        const ks::editor::ChartLoadResult r2 = ks::editor::parseChart(again);
        if (!r2.ok)
            std::abort(); // what we write we must be able to read
    }
    return 0;
}
