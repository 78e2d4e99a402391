// import_c.h - best-effort import of a hand-written controller in the template's shape into a chart.
#pragma once

#include "ks/editor/chart.h"
#include "ks/editor/chart_diagnostic.h"

#include <QString>
#include <QStringList>

namespace ks::codegen {

/** What the import produced, and what it could not map (each "line N: what and why"). */
struct ImportResult {
    bool ok = false;            ///< false: not in the template's shape at all (see diagnostics)
    editor::Chart chart;
    editor::Layout layout;      ///< a tidy layout of the imported chart
    QStringList unmapped;       ///< code the chart could not represent; empty = complete import
    editor::ChartDiagnostics diagnostics;
};

/**
 * Reads a controller shaped like the course template: a `typedef enum {...}` of states, a function-
 * static `state`, a transition section (an if/else-if chain on `state ==`, optionally led by a
 * pause region `if (state == A || ... || sensors.buttons.B0) { switch (state) ... default: H = state;
 * state = P; }` which becomes a superstate with shallow history H), and a `switch (state)` of state
 * actions. #defines become constants, other function-static variables chart variables.
 */
ImportResult importTemplateC(const QString &source, const QString &fileName = QString());

} // namespace ks::codegen
