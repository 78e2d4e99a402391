// chart_autolayout.cpp - dot (through libgvc) lays the chart out; labels are dot nodes of the drawn size.
//
// How: every labelled transition S -> T becomes S -> L -> T in the dot graph, where L is a box of
// exactly the label's drawn size; superstates are clusters (with a title band). dot keeps nodes,
// and so the label boxes, apart. The diagram draws transitions straight, so each label is then put
// on its own line where that overlaps nothing, else where dot put its box.
#include "chart_autolayout.h"

#include "chart_geometry.h"
#include "ks/editor/chart_layout.h"

#include <QFontMetricsF>
#include <QLineF>
#include <QMap>
#include <QSet>

#include <graphviz/gvc.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <mutex>

namespace ks::editor {
namespace {

constexpr double kMargin = 40.0;     // the chart's top-left corner in the scene
constexpr double kClusterPad = 16.0; // room between a superstate's border and its children

QString q(const QString &s)
{
    return QLatin1Char('"') + s + QLatin1Char('"');
}

QString inches(double units)
{
    return QString::number(units / 72.0, 'f', 4);
}

double snapUp(double v)
{
    return std::ceil(v / kGridSize) * kGridSize;
}

struct DotInput {
    QString text;
    QMap<QString, QSizeF> nodeSize;  // leaf and pseudo-state ids
    QMap<QString, QSizeF> labelSize; // transition id -> label box size
};

/**
 * The node a transition attaches to in dot: a leaf itself; for a superstate its initial state
 * (where entering it leads; leaving it is ranked from there too, so the superstate does not grow
 * towards the chart's start), or an invisible anchor when it has none.
 */
QString dotEnd(const Chart &c, const QString &id)
{
    if (!c.isComposite(id))
        return id;
    const Node *init = c.initialOf(id);
    return init ? init->id : id + QStringLiteral("_anchor");
}

/** The innermost superstate enclosing both a and b (empty = the top level). */
QString commonParent(const Chart &c, const QString &a, const QString &b)
{
    QStringList pa = c.ancestors(a);
    if (c.isComposite(a))
        pa.prepend(a);
    QStringList pb = c.ancestors(b);
    if (c.isComposite(b))
        pb.prepend(b);
    for (const QString &x : pa)
        if (pb.contains(x))
            return x;
    return {};
}

/**
 * The transitions dot should rank backwards: those out of a superstate (pause, bump handling lead
 * back to where the chart came from, so the superstate does not stretch to the chart's start) and
 * those that close a cycle in a depth-first walk from the initial state. Chosen here and not by dot
 * so that both halves of a labelled transition (S -> label -> T) turn round together.
 */
QSet<QString> backTransitions(const Chart &c)
{
    QSet<QString> back;
    QMap<QString, QVector<const Transition *>> out;
    for (const auto &t : c.transitions) {
        if (!c.node(t.source) || !c.node(t.target) || t.source == t.target)
            continue;
        if (c.isComposite(t.source) && !c.ancestors(t.target).contains(t.source))
            back.insert(t.id);
        else
            out[dotEnd(c, t.source)] << &t;
    }
    QMap<QString, int> state; // 1 on the walk's stack, 2 done
    std::function<void(const QString &, int)> walk = [&](const QString &n, int depth) {
        state[n] = 1;
        for (const Transition *t : out.value(n)) {
            const QString m = dotEnd(c, t->target);
            if (state.value(m) == 1)
                back.insert(t->id);
            else if (state.value(m) == 0 && depth < 512)
                walk(m, depth + 1);
        }
        state[n] = 2;
    };
    if (const Node *init = c.initialOf(QString()))
        walk(init->id, 0);
    for (const auto &n : c.nodes)
        if (n.kind == NodeKind::Initial && state.value(n.id) == 0)
            walk(n.id, 0);
    for (const auto &n : c.nodes)
        if (state.value(dotEnd(c, n.id)) == 0)
            walk(dotEnd(c, n.id), 0);
    return back;
}

DotInput dotText(const Chart &c, const QString &direction)
{
    DotInput in;
    QMap<QString, QStringList> labelsIn; // cluster (or "") -> label node statements
    for (const auto &t : c.transitions) {
        const QString text = transitionLabel(t);
        if (text.isEmpty() || !c.node(t.source) || !c.node(t.target))
            continue;
        const QSizeF s = labelBox(text, {}).size() + QSizeF(8, 6);
        in.labelSize.insert(t.id, s);
        labelsIn[commonParent(c, t.source, t.target)]
            << QStringLiteral("%1 [shape=box, width=%2, height=%3];").arg(q(t.id), inches(s.width()), inches(s.height()));
    }
    QString out;
    out += QStringLiteral("digraph chart {\n graph [rankdir=%1, compound=true, nodesep=0.25, ranksep=0.25, "
                          "newrank=true, splines=false];\n node [fixedsize=true, label=\"\"];\n")
               .arg(direction);
    std::function<void(const QString &, int)> emitNodes = [&](const QString &parent, int depth) {
        const QString pad(depth + 1, QLatin1Char(' '));
        for (const Node *n : c.children(parent)) {
            if (c.isComposite(n->id) && depth < 32) {
                // The cluster's label is blank but as high as the title band the diagram draws.
                out += pad + QStringLiteral("subgraph %1 {\n").arg(q(QStringLiteral("cluster_") + n->id));
                out += pad + QStringLiteral(" graph [label=\" \", labelloc=t, fontsize=%1, margin=%2];\n")
                                 .arg(QString::number(kTitleHeight / 1.3, 'f', 1), QString::number(kClusterPad));
                emitNodes(n->id, depth + 1);
                if (!c.initialOf(n->id))
                    out += pad + QStringLiteral(" %1 [shape=point, width=0.05, style=invis];\n")
                                     .arg(q(n->id + QStringLiteral("_anchor")));
                out += pad + QStringLiteral("}\n");
                continue;
            }
            const QSizeF s = n->kind == NodeKind::State ? stateSizeFor(*n) : QSizeF(kPseudoSize, kPseudoSize);
            in.nodeSize.insert(n->id, s);
            out += pad + QStringLiteral("%1 [shape=%2, width=%3, height=%4];\n")
                             .arg(q(n->id), n->kind == NodeKind::State ? QStringLiteral("box") : QStringLiteral("circle"),
                                  inches(s.width()), inches(s.height()));
        }
        for (const QString &l : labelsIn.value(parent))
            out += pad + l + QLatin1Char('\n');
    };
    emitNodes(QString(), 0);
    const QSet<QString> backEdges = backTransitions(c);
    for (const auto &t : c.transitions) {
        if (!c.node(t.source) || !c.node(t.target))
            continue;
        const QString a = dotEnd(c, t.source), b = dotEnd(c, t.target);
        // A transition out of a superstate (pause, bump handling) leads back to where the chart
        // came from: ranked as a back edge, so the superstate does not stretch to the chart's start.
        const bool back = backEdges.contains(t.id);
        auto edge = [&](const QString &from, const QString &to, const QString &attrs) {
            out += back ? QStringLiteral(" %1 -> %2 [dir=back %3];\n").arg(q(to), q(from), attrs)
                        : QStringLiteral(" %1 -> %2 [%3];\n").arg(q(from), q(to), attrs);
        };
        if (in.labelSize.contains(t.id)) {
            edge(a, t.id, QStringLiteral("weight=2"));
            edge(t.id, b, QStringLiteral("weight=2"));
        } else if (a != b) {
            edge(a, b, QString());
        }
    }
    out += QStringLiteral("}\n");
    in.text = out;
    return in;
}

struct DotOutput {
    bool ok = false;
    QString error;
    QMap<QString, QRectF> nodes;  // leaves, pseudo-states and superstates (from their clusters)
    QMap<QString, QPointF> labels; // transition id -> centre of its label box
};

std::mutex gvMutex; // libgvc keeps global state

DotOutput runDot(const Chart &c, const DotInput &in)
{
    DotOutput r;
    std::lock_guard<std::mutex> lock(gvMutex);
    agseterr(AGERR);
    GVC_t *gvc = gvContext();
    if (!gvc) {
        r.error = QStringLiteral("Graphviz: no context");
        return r;
    }
    const QByteArray text = in.text.toUtf8();
    Agraph_t *g = agmemread(text.constData());
    if (!g) {
        r.error = QStringLiteral("Graphviz: the chart's graph was not read (%1)").arg(QString::fromLocal8Bit(aglasterr()));
        gvFreeContext(gvc);
        return r;
    }
    if (gvLayout(gvc, g, "dot") != 0) {
        const char *why = aglasterr();
        r.error = QStringLiteral("Graphviz: dot did not lay the chart out (%1)").arg(why ? QString::fromLocal8Bit(why) : QString());
        agclose(g);
        gvFreeContext(gvc);
        return r;
    }
    const double top = GD_bb(g).UR.y;
    auto centre = [&](Agnode_t *n) { return QPointF(ND_coord(n).x, top - ND_coord(n).y); };
    for (auto it = in.nodeSize.begin(); it != in.nodeSize.end(); ++it) {
        QByteArray name = it.key().toUtf8();
        if (Agnode_t *n = agnode(g, name.data(), 0))
            r.nodes.insert(it.key(), QRectF(centre(n) - QPointF(it->width() / 2, it->height() / 2), *it));
    }
    for (auto it = in.labelSize.begin(); it != in.labelSize.end(); ++it) {
        QByteArray name = it.key().toUtf8();
        if (Agnode_t *n = agnode(g, name.data(), 0))
            r.labels.insert(it.key(), centre(n));
    }
    for (const auto &n : c.nodes) {
        if (!c.isComposite(n.id))
            continue;
        QByteArray name = (QStringLiteral("cluster_") + n.id).toUtf8();
        if (Agraph_t *sg = agsubg(g, name.data(), 0)) {
            const boxf b = GD_bb(sg);
            r.nodes.insert(n.id, QRectF(QPointF(b.LL.x, top - b.UR.y), QPointF(b.UR.x, top - b.LL.y)));
        }
    }
    gvFreeLayout(gvc, g);
    agclose(g);
    gvFreeContext(gvc);
    r.ok = true;
    return r;
}

bool crosses(const QLineF &s, const QRectF &r)
{
    if (r.contains(s.p1()) || r.contains(s.p2()))
        return true;
    const QLineF sides[] = {{r.topLeft(), r.topRight()}, {r.topRight(), r.bottomRight()},
                            {r.bottomRight(), r.bottomLeft()}, {r.bottomLeft(), r.topLeft()}};
    for (const QLineF &side : sides)
        if (s.intersects(side, nullptr) == QLineF::BoundedIntersection)
            return true;
    return false;
}

/**
 * True when label box r may go there: clear of states, superstate titles/borders and other labels
 * (and, when `lines` is not empty, of the other transitions' lines).
 */
bool isFree(const Chart &c, const Layout &l, const QRectF &r, const QVector<QRectF> &taken,
            const QVector<QLineF> &lines = {})
{
    for (const QLineF &s : lines)
        if (crosses(s, r))
            return false;
    for (const QRectF &o : taken)
        if (o.adjusted(-2, -2, 2, 2).intersects(r))
            return false;
    for (const auto &n : c.nodes) {
        const QRectF nr = nodeRect(l, n);
        if (!c.isComposite(n.id)) {
            if (nr.adjusted(-4, -4, 4, 4).intersects(r))
                return false;
            continue;
        }
        const QRectF inside = nr.adjusted(4, kTitleHeight + 2, -4, -4);
        if (nr.adjusted(-4, -4, 4, 4).intersects(r) && !inside.contains(r))
            return false;
    }
    return true;
}

} // namespace

QSizeF stateSizeFor(const Node &n)
{
    if (n.kind != NodeKind::State)
        return {kPseudoSize, kPseudoSize};
    const QFontMetricsF title(chartTitleFont()), body(chartBodyFont());
    double w = title.horizontalAdvance(n.name) + 40; // room for the findings badge and breakpoint dot
    const QStringList lines = stateBody(n).split(QLatin1Char('\n'), Qt::SkipEmptyParts);
    for (const QString &line : lines)
        w = std::max(w, body.horizontalAdvance(line) + 20);
    const double h = kTitleHeight + lines.size() * body.lineSpacing() + 10;
    return {snapUp(std::max(kStateWidth, w)), snapUp(std::max(kStateHeight, h))};
}

AutoLayoutResult autoLayout(const Chart &chart, const QSizeF &view)
{
    AutoLayoutResult best;
    double bestZoom = -1;
    for (const QString &dir : {QStringLiteral("LR"), QStringLiteral("TB")}) {
        const DotInput in = dotText(chart, dir);
        const DotOutput out = runDot(chart, in);
        if (!out.ok) {
            best.error = out.error;
            continue;
        }
        // Move to the margin and snap the top-left corners to the grid (sizes are already on it).
        QRectF all;
        for (const QRectF &r : out.nodes)
            all = all.united(r);
        const QPointF shift = QPointF(kMargin, kMargin) - all.topLeft();
        Layout l;
        for (auto it = out.nodes.begin(); it != out.nodes.end(); ++it) {
            const QRectF r = it->translated(shift);
            const QPointF tl(snapToGrid(r.left()), snapToGrid(r.top()));
            const QSizeF s = chart.isComposite(it.key())
                                 ? QSizeF(snapUp(r.right() - tl.x()), snapUp(r.bottom() - tl.y()))
                                 : r.size();
            l.nodes.insert(it.key(), QRectF(tl, s));
        }
        // Labels: on their own line where that is free, else in dot's box (reserved for it until then).
        QMap<QString, QRectF> reserved;
        for (auto it = out.labels.begin(); it != out.labels.end(); ++it)
            reserved.insert(it.key(), labelBox(transitionLabel(*chart.transition(it.key())), *it + shift));
        QVector<QRectF> taken;
        for (const auto &t : chart.transitions) {
            if (!reserved.contains(t.id))
                continue;
            const QString text = transitionLabel(t);
            const EdgeGeometry g0 = edgeGeometry(chart, l, t, QPointF());
            QVector<QPointF> candidates{g0.labelPos, reserved.value(t.id).center()};
            if (t.source != t.target && g0.path.elementCount() >= 2) {
                const QPointF a = g0.path.elementAt(0), b = g0.path.elementAt(1);
                for (double f : {0.35, 0.65, 0.25, 0.75})
                    candidates << a + (b - a) * f + (g0.labelPos - (a + b) / 2);
            }
            QVector<QRectF> others = taken;
            for (auto r = reserved.begin(); r != reserved.end(); ++r)
                if (r.key() != t.id)
                    others << *r;
            // Beside its own line too (left/right of it, or above/below), never over another line if possible.
            const QSizeF box = labelBox(text, {}).size();
            const QVector<QPointF> onLine = candidates;
            for (const QPointF &p : onLine) {
                candidates << p + QPointF(box.width() / 2 + 8, 0) << p - QPointF(box.width() / 2 + 8, 0);
                candidates << p + QPointF(0, box.height() / 2 + 8) << p - QPointF(0, box.height() / 2 + 8);
            }
            // Last: around dot's box, further and further out.
            for (double r = 12; r <= 96; r += 12)
                for (int k = 0; k < 8; ++k)
                    candidates << reserved.value(t.id).center() +
                                      QPointF(std::cos(k * M_PI / 4) * r * 1.6, std::sin(k * M_PI / 4) * r);
            // Other transitions' lines and priority badges (as drawn so far: placed ones with their labels).
            QVector<QLineF> lines;
            for (const auto &o : chart.transitions) {
                if (o.id == t.id)
                    continue;
                const EdgeGeometry og = edgeGeometry(chart, l, o);
                if (!og.ok)
                    continue;
                if (og.showPriority)
                    others << priorityBox(og.priorityPos);
                if (o.source != o.target)
                    for (int k = 1; k < og.path.elementCount(); ++k)
                        lines << QLineF(og.path.elementAt(k - 1), og.path.elementAt(k));
            }
            // The line through a candidate must not cut through a state on its way.
            auto clearPath = [&](const QPointF &p) {
                const EdgeGeometry g = edgeGeometry(chart, l, t, p - g0.labelPos);
                const QRectF badge = priorityBox(g.priorityPos);
                if (g.showPriority && labelBox(text, p).intersects(badge))
                    return false;
                for (const QRectF &placedLabel : taken)
                    if (g.showPriority && placedLabel.intersects(badge))
                        return false;
                for (int k = 1; k < g.path.elementCount(); ++k) {
                    const QLineF seg(g.path.elementAt(k - 1), g.path.elementAt(k));
                    for (const auto &n : chart.nodes)
                        if (n.id != t.source && n.id != t.target && !chart.isComposite(n.id) &&
                            crosses(seg, nodeRect(l, n).adjusted(-2, -2, 2, 2)))
                            return false;
                }
                return true;
            };
            QPointF chosen = reserved.value(t.id).center();
            bool placed = false;
            for (const QPointF &p : candidates)
                if (clearPath(p) && isFree(chart, l, labelBox(text, p), others, lines)) {
                    chosen = p;
                    placed = true;
                    break;
                }
            for (int k = 0; !placed && k < candidates.size(); ++k)
                if (clearPath(candidates[k]) && isFree(chart, l, labelBox(text, candidates[k]), others)) {
                    chosen = candidates[k];
                    placed = true;
                }
            reserved.remove(t.id);
            taken << labelBox(text, chosen).adjusted(-1, -1, 1, 1);   // the offset is rounded below
            const QPointF offset(std::round(chosen.x() - g0.labelPos.x()), std::round(chosen.y() - g0.labelPos.y()));
            if (std::hypot(offset.x(), offset.y()) > 0.5)
                l.labels.insert(t.id, offset);
            else
                l.labels.remove(t.id);
        }
        QRectF bounds;
        for (const QRectF &r : l.nodes)
            bounds = bounds.united(r);
        for (const QRectF &r : taken)
            bounds = bounds.united(r);
        const double zoom = std::min(view.width() / std::max(1.0, bounds.width() + 40),
                                     view.height() / std::max(1.0, bounds.height() + 40));
        if (zoom > bestZoom) {
            bestZoom = zoom;
            best.ok = true;
            best.layout = l;
            best.direction = dir;
            best.error.clear();
        }
    }
    if (!best.ok)
        best.layout = tidyLayout(chart);
    return best;
}

} // namespace ks::editor
