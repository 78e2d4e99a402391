// chart_geometry.h - what the diagram draws where: fonts, label texts, edge lines and label boxes.
// The scene draws with these and the automatic layout places with them, so a label the layout put
// clear of the states is drawn exactly there.
#pragma once

#include "ks/editor/chart.h"

#include <QFont>
#include <QPainterPath>
#include <QPolygonF>

namespace ks::editor {

/** Fonts of the diagram (point sizes at zoom 1: >= 10 pt). */
QFont chartTitleFont();
QFont chartBodyFont();
QFont chartLabelFont();

/** Widest line of a transition label before it wraps, in scene units. */
inline constexpr double kLabelWrapWidth = 220.0;

/**
 * The text drawn on a transition: `after(N ms) [guard]` wrapped to at most three lines of
 * kLabelWrapWidth and `/ action` on one line, each elided (with an ellipsis) beyond; the
 * tooltip has the whole text.
 */
QString transitionLabel(const Transition &t);
/** The full text of a transition (guard, action, after, comment) for its tooltip; empty if none. */
QString transitionToolTip(const Transition &t);
/** The entry/during/exit lines drawn in a state (elided) and the full text for its tooltip. */
QString stateBody(const Node &n);
QString stateToolTip(const Node &n);

/** The rectangle of a node in the layout, or the default size at the origin. */
QRectF nodeRect(const Layout &l, const Node &n);
/** Box of a label centred at pos (with its white margin). Empty label: an empty rectangle. */
QRectF labelBox(const QString &label, const QPointF &pos);

/** The priority badge (a circle with the number) centred at pos. */
inline QRectF priorityBox(const QPointF &pos) { return QRectF(pos - QPointF(9, 9), QSizeF(18, 18)); }

/** A transition as drawn: its line, arrowhead, label centre and priority badge centre. */
struct EdgeGeometry {
    bool ok = false;          ///< false when the source or target node is missing
    QPainterPath path;
    QPolygonF arrow;
    QPointF labelPos;
    QPointF priorityPos;
    bool showPriority = true; ///< not for transitions from pseudo-states
};

/** Geometry of transition t with the layout's label offset (or `labelOffset` when given). */
EdgeGeometry edgeGeometry(const Chart &c, const Layout &l, const Transition &t);
EdgeGeometry edgeGeometry(const Chart &c, const Layout &l, const Transition &t, const QPointF &labelOffset);

} // namespace ks::editor
