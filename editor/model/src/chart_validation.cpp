// chart_validation.cpp - structure, reachability, Pause reachability and overlapping guards.
#include "ks/editor/chart_validation.h"

#include <QSet>

namespace ks::editor {
namespace {

ChartDiagnostic diag(Severity sev, const QString &element, const QString &field, const QString &code,
                     const QString &message, const QString &hint = QString())
{
    ChartDiagnostic d;
    d.severity = sev;
    d.element = element;
    d.field = field;
    d.code = code;
    d.message = message;
    d.hint = hint;
    return d;
}

QString label(const Chart &c, const QString &id)
{
    const Node *n = c.node(id);
    if (!n)
        return id;
    if (n->kind == NodeKind::Initial)
        return QStringLiteral("the initial state of %1")
            .arg(n->parent.isEmpty() ? QStringLiteral("the chart") : label(c, n->parent));
    return n->name;
}

QString normalized(const QString &s)
{
    return s.simplified().remove(QLatin1Char(' '));
}

// Leaves entered when a transition to target fires (history: its default only, as history
// only returns to leaves visited before).
QString entered(const Chart &c, const QString &target)
{
    return c.defaultLeaf(target);
}

// Transitions that can fire while leaf is active: its own and its superstates'.
QVector<const Transition *> activeTransitions(const Chart &c, const QString &leaf)
{
    QVector<const Transition *> out;
    QStringList chain = c.ancestors(leaf);
    std::reverse(chain.begin(), chain.end());
    chain << leaf;
    for (const auto &id : chain)
        out += c.outgoing(id);
    return out;
}

QSet<QString> reachableFrom(const Chart &c, const QStringList &start)
{
    QSet<QString> seen;
    QStringList todo = start;
    while (!todo.isEmpty()) {
        const QString l = todo.takeLast();
        if (l.isEmpty() || seen.contains(l))
            continue;
        seen.insert(l);
        for (const Transition *t : activeTransitions(c, l))
            todo << entered(c, t->target);
    }
    return seen;
}

} // namespace

bool isReservedName(const QString &name)
{
    static const QSet<QString> reserved = {
        // C keywords and the course header's names
        QStringLiteral("auto"), QStringLiteral("break"), QStringLiteral("case"), QStringLiteral("char"),
        QStringLiteral("const"), QStringLiteral("continue"), QStringLiteral("default"),
        QStringLiteral("do"), QStringLiteral("double"), QStringLiteral("else"), QStringLiteral("enum"),
        QStringLiteral("extern"), QStringLiteral("float"), QStringLiteral("for"), QStringLiteral("goto"),
        QStringLiteral("if"), QStringLiteral("inline"), QStringLiteral("int"), QStringLiteral("long"),
        QStringLiteral("register"), QStringLiteral("restrict"), QStringLiteral("return"),
        QStringLiteral("short"), QStringLiteral("signed"), QStringLiteral("sizeof"),
        QStringLiteral("static"), QStringLiteral("struct"), QStringLiteral("switch"),
        QStringLiteral("typedef"), QStringLiteral("union"), QStringLiteral("unsigned"),
        QStringLiteral("void"), QStringLiteral("volatile"), QStringLiteral("while"),
        QStringLiteral("bool"), QStringLiteral("true"), QStringLiteral("false"),
        QStringLiteral("DISCHARGING"), QStringLiteral("DOCKING_CHARGED"),
        QStringLiteral("DOCKING_CHARGING"), QStringLiteral("ADAPTER_CHARGED"),
        QStringLiteral("ADAPTER_CHARGING"), QStringLiteral("abs"), QStringLiteral("fabs"),
        // the generated function's own names
        QStringLiteral("state"), QStringLiteral("previousState"), QStringLiteral("started"),
        QStringLiteral("ticksInState"), QStringLiteral("timeInState_ms"),
        QStringLiteral("leftWheelSpeed"), QStringLiteral("rightWheelSpeed"),
        QStringLiteral("robotState_t"), QStringLiteral("maxWheelSpeed"),
        QStringLiteral("netDistance"), QStringLiteral("netAngle"), QStringLiteral("sensors"),
        QStringLiteral("accelAxes"), QStringLiteral("pRightWheelSpeed"),
        QStringLiteral("pLeftWheelSpeed"), QStringLiteral("isSimulator"),
        QStringLiteral("KobukiNavigationStatechart"),
    };
    return reserved.contains(name) || name.startsWith(QLatin1String("KS_")) ||
           name.startsWith(QLatin1String("ticksIn_"));
}

bool isPauseState(const Chart &chart, const QString &leafId)
{
    const Node *n = chart.node(leafId);
    return n && n->name.contains(QLatin1String("PAUSE"), Qt::CaseInsensitive);
}

ChartDiagnostics validateChart(const Chart &c)
{
    ChartDiagnostics out;
    const auto err = Severity::Error;
    const auto warn = Severity::Warning;

    // ---- names and structure ----
    QMap<QString, QString> names; // name -> id
    for (const auto &n : c.nodes) {
        if (!n.parent.isEmpty() && !c.node(n.parent))
            out << diag(err, n.id, QStringLiteral("parent"), QStringLiteral("structure"),
                        QStringLiteral("%1 is inside %2, which does not exist").arg(label(c, n.id), n.parent));
        if (c.ancestors(n.id).contains(n.id))
            out << diag(err, n.id, QStringLiteral("parent"), QStringLiteral("structure"),
                        QStringLiteral("%1 encloses itself").arg(label(c, n.id)));
        if (n.kind == NodeKind::Initial)
            continue;
        if (!isCIdentifier(n.name))
            out << diag(err, n.id, QStringLiteral("name"), QStringLiteral("name"),
                        QStringLiteral("\"%1\" is not a C identifier").arg(n.name),
                        QStringLiteral("use letters, digits and _, e.g. DRIVE_FORWARD"));
        else if (isReservedName(n.name))
            out << diag(err, n.id, QStringLiteral("name"), QStringLiteral("name"),
                        QStringLiteral("\"%1\" is a name the generated C uses itself").arg(n.name),
                        QStringLiteral("choose another name"));
        if (names.contains(n.name))
            out << diag(err, n.id, QStringLiteral("name"), QStringLiteral("name"),
                        QStringLiteral("two states are called %1").arg(n.name),
                        QStringLiteral("names become C enum values and must be unique"));
        names.insert(n.name, n.id);
        if (n.kind == NodeKind::History && !c.isComposite(n.parent))
            out << diag(err, n.id, QString(), QStringLiteral("structure"),
                        QStringLiteral("history %1 is not inside a superstate").arg(n.name),
                        QStringLiteral("put it inside the superstate whose last state it remembers"));
    }
    QSet<QString> varNames;
    for (const auto &v : c.variables) {
        if (!isCIdentifier(v.name) || isReservedName(v.name))
            out << diag(err, v.id, QStringLiteral("name"), QStringLiteral("name"),
                        QStringLiteral("variable name \"%1\" is not allowed").arg(v.name),
                        QStringLiteral("use a C identifier the generated code does not use"));
        if (names.contains(v.name) || varNames.contains(v.name))
            out << diag(err, v.id, QStringLiteral("name"), QStringLiteral("name"),
                        QStringLiteral("the name %1 is used twice").arg(v.name));
        varNames.insert(v.name);
        if (!v.isConstant && v.type.trimmed().isEmpty())
            out << diag(err, v.id, QStringLiteral("type"), QStringLiteral("name"),
                        QStringLiteral("variable %1 has no C type").arg(v.name),
                        QStringLiteral("e.g. int32_t"));
        if (v.isConstant && v.initial.trimmed().isEmpty())
            out << diag(err, v.id, QStringLiteral("value"), QStringLiteral("name"),
                        QStringLiteral("constant %1 has no value").arg(v.name));
    }
    for (const auto &t : c.transitions) {
        const Node *s = c.node(t.source);
        const Node *d = c.node(t.target);
        if (!s || !d) {
            out << diag(err, t.id, s ? QStringLiteral("target") : QStringLiteral("source"),
                        QStringLiteral("structure"),
                        QStringLiteral("transition %1 has a missing end").arg(t.id));
            continue;
        }
        if (d->kind == NodeKind::Initial)
            out << diag(err, t.id, QStringLiteral("target"), QStringLiteral("structure"),
                        QStringLiteral("a transition cannot lead into an initial pseudo-state"),
                        QStringLiteral("point it at the state itself"));
        if (s->kind == NodeKind::Initial && !c.containsOrIs(s->parent, t.target) && !s->parent.isEmpty())
            out << diag(err, t.id, QStringLiteral("target"), QStringLiteral("structure"),
                        QStringLiteral("the initial state of %1 leads outside it").arg(label(c, s->parent)));
        if (s->kind != NodeKind::State && (!t.guard.trimmed().isEmpty() || t.after_ms > 0))
            out << diag(warn, t.id, QStringLiteral("guard"), QStringLiteral("structure"),
                        QStringLiteral("the guard of a default transition is ignored"));
    }

    // ---- initial states ----
    const Node *rootInit = c.initialOf(QString());
    if (!rootInit || c.outgoing(rootInit->id).isEmpty())
        out << diag(err, rootInit ? rootInit->id : QString(), QString(), QStringLiteral("no-initial"),
                    QStringLiteral("the chart has no initial state"),
                    QStringLiteral("add an initial pseudo-state (the dot) and connect it to the "
                                   "first state"));
    for (const auto &n : c.nodes) {
        if (n.kind != NodeKind::State || !c.isComposite(n.id))
            continue;
        const Node *init = c.initialOf(n.id);
        if (!init || c.outgoing(init->id).isEmpty())
            out << diag(err, n.id, QString(), QStringLiteral("no-initial"),
                        QStringLiteral("superstate %1 has no initial state").arg(n.name),
                        QStringLiteral("add an initial pseudo-state inside it"));
    }
    if (hasErrors(out))
        return out; // the behavioural checks below assume a sound structure

    // ---- reachability ----
    const QString start = c.defaultLeaf(rootInit->id);
    const QSet<QString> reach = reachableFrom(c, {start});
    QSet<QString> reported;
    for (const auto &n : c.nodes) {
        if (n.kind != NodeKind::State)
            continue;
        const QStringList ls = c.isComposite(n.id) ? c.leavesOf(n.id) : QStringList{n.id};
        bool any = false;
        for (const auto &l : ls)
            any = any || reach.contains(l);
        bool parentReported = false;
        for (const auto &a : c.ancestors(n.id))
            parentReported = parentReported || reported.contains(a);
        if (!any && !parentReported) {
            reported.insert(n.id);
            out << diag(warn, n.id, QString(), QStringLiteral("unreachable"),
                        QStringLiteral("%1 can never become active").arg(n.name),
                        QStringLiteral("add a transition into it, or delete it"));
        }
    }

    // ---- no way out, Pause reachability ----
    QStringList pauses;
    for (const auto &l : c.leaves())
        if (isPauseState(c, l))
            pauses << l;
    if (pauses.isEmpty())
        out << diag(warn, QString(), QString(), QStringLiteral("no-pause"),
                    QStringLiteral("the chart has no Pause state: the robot cannot be stopped with B0"),
                    QStringLiteral("name the state that waits for B0 with PAUSE in it, as in the "
                                   "template"));
    for (const auto &l : c.leaves()) {
        if (!reach.contains(l))
            continue;
        if (activeTransitions(c, l).isEmpty()) {
            out << diag(warn, l, QString(), QStringLiteral("no-way-out"),
                        QStringLiteral("%1 has no way out: once entered, the chart stays there")
                            .arg(label(c, l)),
                        QStringLiteral("add a transition, e.g. to Pause on B0"));
            continue;
        }
        if (!pauses.isEmpty() && !isPauseState(c, l)) {
            const QSet<QString> r = reachableFrom(c, {l});
            bool ok = false;
            for (const auto &p : pauses)
                ok = ok || r.contains(p);
            if (!ok)
                out << diag(warn, l, QString(), QStringLiteral("pause-unreachable"),
                            QStringLiteral("no Pause state can be reached from %1").arg(label(c, l)),
                            QStringLiteral("put it inside the superstate that goes to Pause on B0"));
        }
    }

    // ---- guards that can be true together ----
    QSet<QString> sources;
    for (const auto &t : c.transitions)
        sources.insert(t.source);
    for (const auto &src : sources) {
        const auto outT = c.outgoing(src);
        for (int i = 0; i < outT.size(); ++i) {
            for (int j = i + 1; j < outT.size(); ++j) {
                const Transition *a = outT[i];
                const Transition *b = outT[j];
                if (a->priority == b->priority)
                    out << diag(err, b->id, QStringLiteral("priority"), QStringLiteral("overlap"),
                                QStringLiteral("two transitions of %1 have priority %2")
                                    .arg(label(c, src))
                                    .arg(a->priority),
                                QStringLiteral("give each transition of a state its own number"));
                else if (normalized(a->guard) == normalized(b->guard) && a->after_ms == b->after_ms)
                    out << diag(warn, b->id, QStringLiteral("guard"), QStringLiteral("overlap"),
                                QStringLiteral("transition %1 of %2 has the same condition as "
                                               "priority %3 and never fires")
                                    .arg(b->priority)
                                    .arg(label(c, src))
                                    .arg(a->priority),
                                QStringLiteral("make the guards differ or delete one"));
                else if (a->guard.trimmed().isEmpty() && a->after_ms == 0)
                    out << diag(warn, b->id, QStringLiteral("guard"), QStringLiteral("overlap"),
                                QStringLiteral("transition %1 of %2 never fires: priority %3 has no "
                                               "guard and always fires first")
                                    .arg(b->priority)
                                    .arg(label(c, src))
                                    .arg(a->priority),
                                QStringLiteral("give priority %1 a guard, or move it last")
                                    .arg(a->priority));
            }
        }
    }
    return out;
}

} // namespace ks::editor
