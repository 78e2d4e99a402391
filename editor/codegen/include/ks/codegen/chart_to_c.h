// chart_to_c.h - plain C++ entry points for run/grade/deploy: accept a chart wherever a .c is accepted.
#pragma once

#include <string>

namespace ks::codegen {

/** True when the path names a statechart (.scxml), i.e. it must be generated before compiling. */
bool isChartPath(const std::string &path);

/**
 * Generates outPath (a kobukiNavigationStatechart.c) from the chart at chartPath.
 * Returns false with *error holding one diagnostic per line ("file:line: error: ...").
 * period_ms is the control period baked into KS_CONTROL_PERIOD_MS (80 = robot profile,
 * 50 = cybersim profile); -DKS_CONTROL_PERIOD_MS=... at compile time overrides it.
 */
bool chartToC(const std::string &chartPath, const std::string &outPath, std::string *error,
              int period_ms = 80);

} // namespace ks::codegen
