// chart_autolayout.h - the automatic layout: Graphviz's dot (libgvc) places states, superstates
// (clusters) and transition labels; the labels' boxes are those the diagram draws (chart_geometry.h).
#pragma once

#include "ks/editor/chart.h"

#include <QSizeF>

namespace ks::editor {

struct AutoLayoutResult {
    bool ok = false;
    Layout layout;
    QString error;        ///< why dot failed (then `layout` is the model's tidy layout)
    QString direction;    ///< "LR" or "TB": the one that fits a 16:9 view better
};

/**
 * Lays the whole chart out with dot: each superstate is a cluster with room for its title, each
 * labelled transition gets a label box of the size the diagram draws, placed where it overlaps no
 * state, no superstate title and no other label. `view` is the room the diagram is fitted into
 * (left-to-right and top-to-bottom are both tried; the one that fits it at the larger zoom wins).
 */
AutoLayoutResult autoLayout(const Chart &chart, const QSizeF &view = QSizeF(1200, 560));

/** The size a state needs for its title and its entry/during/exit lines in the diagram's fonts. */
QSizeF stateSizeFor(const Node &n);

} // namespace ks::editor
