// chart_validation.h - checks a chart for mistakes a student would want to hear about before running it.
#pragma once

#include "ks/editor/chart.h"
#include "ks/editor/chart_diagnostic.h"

namespace ks::editor {

/**
 * Structural and behavioural checks. Errors (the C cannot be generated): bad or duplicate names,
 * dangling targets, missing initial states, duplicate priorities. Warnings: unreachable states,
 * states with no way out, states from which no Pause state is reachable, transitions of one source
 * that can be true together (same guard, or an unguarded one before others). Compiler errors in
 * guards and actions come from ks::codegen::checkCompiles. Diagnostics name the element id.
 */
ChartDiagnostics validateChart(const Chart &chart);

/** Names the generated C uses itself; a state or variable may not take them. */
bool isReservedName(const QString &name);

/** True for a leaf that counts as a Pause state (its name contains PAUSE, any case). */
bool isPauseState(const Chart &chart, const QString &leafId);

} // namespace ks::editor
