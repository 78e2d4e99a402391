// chart_layout.h - one-shot tidy layout: layered left-to-right placement, superstates sized to fit.
#pragma once

#include "ks/editor/chart.h"

namespace ks::editor {

/** Grid every position snaps to, in scene units. */
inline constexpr double kGridSize = 10.0;

/** Default size of a new simple state, in scene units. */
inline constexpr double kStateWidth = 160.0;
inline constexpr double kStateHeight = 60.0;
/** Diameter of initial and history pseudo-states. */
inline constexpr double kPseudoSize = 24.0;
/** Height of a superstate's title band. */
inline constexpr double kTitleHeight = 30.0;

/** Places every node of the chart (columns follow the transitions from each initial state). */
Layout tidyLayout(const Chart &chart);

/** Fills in rectangles for nodes the layout lacks (e.g. after an import), leaving others as they are. */
Layout completeLayout(const Chart &chart, const Layout &layout);

/** Rounds to the grid. */
double snapToGrid(double v);

} // namespace ks::editor
