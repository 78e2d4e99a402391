// chart.cpp - queries over the chart's structure (hierarchy, leaves, default entry, ids).
#include "ks/editor/chart.h"

#include <QRegularExpression>
#include <QSet>

#include <algorithm>
#include <functional>

namespace ks::editor {

bool isCIdentifier(const QString &s)
{
    static const QRegularExpression re(QStringLiteral("^[A-Za-z_][A-Za-z0-9_]*$"));
    return re.match(s).hasMatch();
}

const Node *Chart::node(const QString &id) const
{
    for (const auto &n : nodes)
        if (n.id == id)
            return &n;
    return nullptr;
}

Node *Chart::node(const QString &id)
{
    for (auto &n : nodes)
        if (n.id == id)
            return &n;
    return nullptr;
}

const Transition *Chart::transition(const QString &id) const
{
    for (const auto &t : transitions)
        if (t.id == id)
            return &t;
    return nullptr;
}

Transition *Chart::transition(const QString &id)
{
    for (auto &t : transitions)
        if (t.id == id)
            return &t;
    return nullptr;
}

const Variable *Chart::variable(const QString &id) const
{
    for (const auto &v : variables)
        if (v.id == id)
            return &v;
    return nullptr;
}

QString Chart::nodeByName(const QString &wanted) const
{
    for (const auto &n : nodes)
        if (n.name == wanted && n.kind != NodeKind::Initial)
            return n.id;
    return {};
}

QVector<const Node *> Chart::children(const QString &parentId) const
{
    QVector<const Node *> out;
    for (const auto &n : nodes)
        if (n.parent == parentId)
            out.push_back(&n);
    return out;
}

bool Chart::isComposite(const QString &id) const
{
    const Node *n = node(id);
    if (!n || n->kind != NodeKind::State)
        return false;
    for (const auto &c : nodes)
        if (c.parent == id && c.kind == NodeKind::State)
            return true;
    return false;
}

bool Chart::isLeaf(const QString &id) const
{
    const Node *n = node(id);
    return n && n->kind == NodeKind::State && !isComposite(id);
}

static void collectLeaves(const Chart &c, const QString &parent, QStringList &out, int depth)
{
    if (depth > 64) // cycles in parent links are reported by validation; do not recurse forever
        return;
    for (const Node *n : c.children(parent)) {
        if (n->kind != NodeKind::State)
            continue;
        if (c.isComposite(n->id))
            collectLeaves(c, n->id, out, depth + 1);
        else
            out << n->id;
    }
}

QStringList Chart::leaves() const
{
    QStringList out;
    collectLeaves(*this, QString(), out, 0);
    return out;
}

QStringList Chart::leavesOf(const QString &id) const
{
    QStringList out;
    collectLeaves(*this, id, out, 0);
    return out;
}

QStringList Chart::ancestors(const QString &id) const
{
    QStringList out;
    const Node *n = node(id);
    while (n && !n->parent.isEmpty() && out.size() < 64) {
        if (out.contains(n->parent))
            break;
        out << n->parent;
        n = node(n->parent);
    }
    return out;
}

bool Chart::containsOrIs(const QString &ancestor, const QString &id) const
{
    return ancestor == id || ancestors(id).contains(ancestor);
}

const Node *Chart::initialOf(const QString &parentId) const
{
    for (const auto &n : nodes)
        if (n.kind == NodeKind::Initial && n.parent == parentId)
            return &n;
    return nullptr;
}

const Node *Chart::historyOf(const QString &compositeId) const
{
    for (const auto &n : nodes)
        if (n.kind == NodeKind::History && n.parent == compositeId)
            return &n;
    return nullptr;
}

QVector<const Transition *> Chart::outgoing(const QString &id) const
{
    QVector<const Transition *> out;
    for (const auto &t : transitions)
        if (t.source == id)
            out.push_back(&t);
    std::stable_sort(out.begin(), out.end(),
                     [](const Transition *a, const Transition *b) { return a->priority < b->priority; });
    return out;
}

QString Chart::defaultLeaf(const QString &id) const
{
    QString cur = id;
    for (int guard = 0; guard < 64; ++guard) {
        const Node *n = node(cur);
        if (!n)
            return {};
        if (n->kind == NodeKind::History) {
            // Entering a history for the first time: its own default, else its parent's initial.
            const auto out = outgoing(n->id);
            cur = !out.isEmpty() ? out.first()->target : n->parent;
            if (cur == n->parent && !isComposite(cur))
                return {};
            continue;
        }
        if (n->kind == NodeKind::Initial) {
            const auto out = outgoing(n->id);
            if (out.isEmpty())
                return {};
            cur = out.first()->target;
            continue;
        }
        if (!isComposite(cur))
            return cur;
        const Node *init = initialOf(cur);
        if (!init)
            return {};
        cur = init->id;
    }
    return {};
}

QString Chart::nextId(const QString &prefix) const
{
    int maxN = 0;
    auto consider = [&](const QString &id) {
        if (!id.startsWith(prefix))
            return;
        bool ok = false;
        const int n = id.mid(prefix.size()).toInt(&ok);
        if (ok)
            maxN = std::max(maxN, n);
    };
    for (const auto &n : nodes)
        consider(n.id);
    for (const auto &t : transitions)
        consider(t.id);
    for (const auto &v : variables)
        consider(v.id);
    return prefix + QString::number(maxN + 1);
}

void Chart::normalizePriorities()
{
    QMap<QString, QVector<int>> bySource;
    for (int i = 0; i < transitions.size(); ++i)
        bySource[transitions[i].source].push_back(i);
    for (auto &idx : bySource) {
        std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) {
            return transitions[a].priority < transitions[b].priority;
        });
        for (int k = 0; k < idx.size(); ++k)
            transitions[idx[k]].priority = k + 1;
    }
}

void Chart::sortNodesTreeOrder()
{
    QVector<Node> out;
    QSet<QString> placed;
    std::function<void(const QString &, int)> walk = [&](const QString &parent, int depth) {
        if (depth > 64)
            return;
        for (const auto &n : nodes) {
            if (n.parent == parent && !placed.contains(n.id)) {
                placed.insert(n.id);
                out.push_back(n);
                walk(n.id, depth + 1);
            }
        }
    };
    walk(QString(), 0);
    for (const auto &n : nodes) // orphans (dangling parent) keep their place at the end
        if (!placed.contains(n.id))
            out.push_back(n);
    nodes = out;
    // Transitions follow their source's place, then priority: one canonical order for a chart.
    QMap<QString, int> index;
    for (int i = 0; i < nodes.size(); ++i)
        index.insert(nodes[i].id, i);
    std::stable_sort(transitions.begin(), transitions.end(),
                     [&](const Transition &a, const Transition &b) {
                         const int ia = index.value(a.source, 1 << 30);
                         const int ib = index.value(b.source, 1 << 30);
                         return ia != ib ? ia < ib : a.priority < b.priority;
                     });
}

} // namespace ks::editor
