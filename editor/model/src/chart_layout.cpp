// chart_layout.cpp - the tidy layout: BFS layers from each initial state become columns.
#include "ks/editor/chart_layout.h"

#include <QSet>

#include <algorithm>
#include <cmath>

namespace ks::editor {
namespace {

constexpr double kColumnGap = 90.0;
constexpr double kRowGap = 50.0;
constexpr double kPad = 20.0;

QSizeF leafSize(const Node &n)
{
    if (n.kind != NodeKind::State)
        return {kPseudoSize, kPseudoSize};
    const double w = std::max(kStateWidth, snapToGrid(double(n.name.size()) * 9.0 + 40.0));
    return {w, kStateHeight};
}

// The direct child of parent that contains id, or empty.
QString childContaining(const Chart &c, const QString &parent, const QString &id)
{
    QString cur = id;
    for (int i = 0; i < 64; ++i) {
        const Node *n = c.node(cur);
        if (!n)
            return {};
        if (n->parent == parent)
            return cur;
        cur = n->parent;
        if (cur.isEmpty())
            return {};
    }
    return {};
}

struct Placer {
    const Chart &c;
    Layout out;
    QMap<QString, QSizeF> sizes;
    QMap<QString, QMap<QString, QPointF>> relative; // container -> child -> offset

    QSizeF measure(const QString &parent, int depth)
    {
        const auto kids = c.children(parent);
        for (const Node *k : kids)
            sizes[k->id] = (depth < 64 && c.isComposite(k->id)) ? measure(k->id, depth + 1)
                                                                 : leafSize(*k);
        // Layers: BFS over transitions among the children, from the initial pseudo-state.
        QMap<QString, int> layer;
        QStringList order;
        QStringList queue;
        if (const Node *init = c.initialOf(parent))
            queue << init->id, layer[init->id] = 0;
        auto visit = [&](const QStringList &q0) {
            QStringList q = q0;
            while (!q.isEmpty()) {
                const QString id = q.takeFirst();
                order << id;
                for (const auto &t : c.transitions) {
                    const QString from = childContaining(c, parent, t.source);
                    const QString to = childContaining(c, parent, t.target);
                    if (from != id || to.isEmpty() || layer.contains(to))
                        continue;
                    layer[to] = layer[id] + 1;
                    q << to;
                }
            }
        };
        visit(queue);
        for (const Node *k : kids) { // history first, then states nobody reaches
            if (!layer.contains(k->id)) {
                layer[k->id] = k->kind == NodeKind::History ? 0 : 1;
                visit({k->id});
            }
        }
        int columns = 0;
        for (auto v : layer)
            columns = std::max(columns, v + 1);
        QVector<double> colWidth(columns, 0.0), colHeight(columns, 0.0);
        QMap<QString, QPointF> pos;
        for (const auto &id : order) {
            const int col = layer[id];
            const QSizeF s = sizes[id];
            pos[id] = QPointF(col, colHeight[col]);
            colHeight[col] += s.height() + kRowGap;
            colWidth[col] = std::max(colWidth[col], s.width());
        }
        QVector<double> colX(columns, 0.0);
        double x = 0;
        for (int i = 0; i < columns; ++i) {
            colX[i] = x;
            x += colWidth[i] + kColumnGap;
        }
        double maxH = 0;
        for (double h : colHeight)
            maxH = std::max(maxH, h - kRowGap);
        QMap<QString, QPointF> rel;
        for (const auto &id : order) {
            const int col = int(pos[id].x());
            const QSizeF s = sizes[id];
            // Centre each item in its column; pseudo-states sit in the middle of their slot.
            const double cx = colX[col] + (colWidth[col] - s.width()) / 2.0;
            rel[id] = QPointF(snapToGrid(cx), snapToGrid(pos[id].y()));
        }
        relative[parent] = rel;
        if (parent.isEmpty())
            return {};
        const double w = std::max(kStateWidth, x - kColumnGap + 2 * kPad);
        const double h = std::max(kStateHeight, maxH + kTitleHeight + 2 * kPad);
        return {snapToGrid(w + kGridSize / 2), snapToGrid(h + kGridSize / 2)};
    }

    void place(const QString &parent, const QPointF &origin, int depth)
    {
        const auto rel = relative.value(parent);
        for (auto it = rel.cbegin(); it != rel.cend(); ++it) {
            const QPointF p = origin + it.value();
            out.nodes.insert(it.key(), QRectF(p, sizes[it.key()]));
            if (depth < 64 && c.isComposite(it.key()))
                place(it.key(), p + QPointF(kPad, kTitleHeight + kPad), depth + 1);
        }
    }
};

} // namespace

double snapToGrid(double v)
{
    return std::round(v / kGridSize) * kGridSize;
}

Layout tidyLayout(const Chart &chart)
{
    Placer p{chart, {}, {}, {}};
    p.measure(QString(), 0);
    p.place(QString(), QPointF(40, 40), 0);
    return p.out;
}

Layout completeLayout(const Chart &chart, const Layout &layout)
{
    bool missing = false;
    for (const auto &n : chart.nodes)
        missing = missing || !layout.nodes.contains(n.id);
    if (!missing)
        return layout;
    Layout tidy = tidyLayout(chart);
    Layout out = layout;
    for (const auto &n : chart.nodes)
        if (!out.nodes.contains(n.id))
            out.nodes.insert(n.id, tidy.nodes.value(n.id));
    return out;
}

} // namespace ks::editor
