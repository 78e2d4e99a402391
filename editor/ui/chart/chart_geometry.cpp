// chart_geometry.cpp - fonts, label texts and edge geometry shared by the scene and the auto layout.
#include "chart_geometry.h"

#include "ks/editor/chart_layout.h"

#include <QFontMetricsF>

#include <cmath>

namespace ks::editor {
namespace {

QFont sized(double pt, bool bold)
{
    QFont f;
    f.setPointSizeF(pt);
    f.setBold(bold);
    return f;
}

/** Greedy word wrap of `text` to `width`; more than maxLines: the last line ends with an ellipsis. */
QStringList wrapped(const QString &text, const QFont &font, double width, int maxLines)
{
    const QFontMetricsF fm(font);
    QStringList lines;
    QString cur;
    const QStringList words = text.simplified().split(QLatin1Char(' '), Qt::SkipEmptyParts);
    int i = 0;
    bool full = false;
    for (; i < words.size(); ++i) {
        const QString next = cur.isEmpty() ? words[i] : cur + QLatin1Char(' ') + words[i];
        if (cur.isEmpty() || fm.horizontalAdvance(next) <= width) {
            cur = next;
            continue;
        }
        lines << cur;
        cur.clear();
        if (lines.size() == maxLines) {
            full = true; // words[i..] do not fit
            break;
        }
        cur = words[i];
    }
    if (!full && !cur.isEmpty())
        lines << cur;
    const QStringList rest = full ? words.mid(i) : QStringList();
    for (QString &l : lines)
        l = fm.elidedText(l, Qt::ElideRight, width);
    if (!rest.isEmpty() && !lines.isEmpty()) {
        // What does not fit: the last line runs on and is cut with one ellipsis.
        QString &last = lines.last();
        last = fm.elidedText(last + QLatin1Char(' ') + rest.join(QLatin1Char(' ')), Qt::ElideRight, width);
    }
    return lines;
}

QString shortText(const QString &s, int max)
{
    const QString t = s.simplified();
    return t.size() > max ? t.left(max - 1) + QChar(0x2026) : t;
}

// Where the segment from the rectangle's centre towards `toward` leaves the shape.
QPointF borderPoint(const QRectF &r, bool ellipse, const QPointF &toward)
{
    const QPointF c = r.center();
    const QPointF d = toward - c;
    if (qFuzzyIsNull(d.x()) && qFuzzyIsNull(d.y()))
        return c;
    if (ellipse) {
        const double len = std::hypot(d.x(), d.y());
        return c + d / len * (r.width() / 2);
    }
    const double sx = std::fabs(d.x()) > 1e-9 ? (r.width() / 2) / std::fabs(d.x()) : 1e9;
    const double sy = std::fabs(d.y()) > 1e-9 ? (r.height() / 2) / std::fabs(d.y()) : 1e9;
    return c + d * std::min(sx, sy);
}

QPolygonF arrowHead(const QPointF &tip, const QPointF &from)
{
    const QPointF d = tip - from;
    const double len = std::hypot(d.x(), d.y());
    if (len < 1e-6)
        return {};
    const QPointF u = d / len, n(-u.y(), u.x());
    return QPolygonF({tip, tip - u * 10 + n * 4.5, tip - u * 10 - n * 4.5});
}

} // namespace

QFont chartTitleFont() { return sized(10.5, true); }
QFont chartBodyFont() { return sized(10, false); }
QFont chartLabelFont() { return sized(10, false); }

QString transitionLabel(const Transition &t)
{
    QStringList trigger;
    if (t.after_ms > 0)
        trigger << QStringLiteral("after(%1 ms)").arg(t.after_ms);
    if (!t.guard.trimmed().isEmpty())
        trigger << QStringLiteral("[%1]").arg(t.guard.simplified());
    QStringList lines = wrapped(trigger.join(QLatin1Char(' ')), chartLabelFont(), kLabelWrapWidth, 3);
    if (!t.action.trimmed().isEmpty())
        lines += wrapped(QStringLiteral("/ ") + t.action.simplified(), chartLabelFont(), kLabelWrapWidth, 1);
    return lines.join(QLatin1Char('\n'));
}

QString transitionToolTip(const Transition &t)
{
    QStringList parts;
    if (t.after_ms > 0)
        parts << QStringLiteral("after(%1 ms)").arg(t.after_ms);
    if (!t.guard.trimmed().isEmpty())
        parts << QStringLiteral("[%1]").arg(t.guard.trimmed());
    if (!t.action.trimmed().isEmpty())
        parts << QStringLiteral("/ ") + t.action.trimmed();
    if (!t.comment.trimmed().isEmpty())
        parts << QString() << t.comment.trimmed();
    return parts.join(QLatin1Char('\n'));
}

QString stateBody(const Node &n)
{
    QStringList body;
    if (!n.entry.trimmed().isEmpty())
        body << QStringLiteral("entry: ") + shortText(n.entry, 32);
    if (!n.during.trimmed().isEmpty())
        body << QStringLiteral("during: ") + shortText(n.during, 32);
    if (!n.exit.trimmed().isEmpty())
        body << QStringLiteral("exit: ") + shortText(n.exit, 32);
    return body.join(QLatin1Char('\n'));
}

QString stateToolTip(const Node &n)
{
    QStringList parts;
    if (!n.entry.trimmed().isEmpty())
        parts << QStringLiteral("entry: ") + n.entry.trimmed();
    if (!n.during.trimmed().isEmpty())
        parts << QStringLiteral("during: ") + n.during.trimmed();
    if (!n.exit.trimmed().isEmpty())
        parts << QStringLiteral("exit: ") + n.exit.trimmed();
    if (!n.comment.trimmed().isEmpty())
        parts << n.comment.trimmed();
    return parts.join(QLatin1Char('\n'));
}

QRectF nodeRect(const Layout &l, const Node &n)
{
    const bool state = n.kind == NodeKind::State;
    return l.nodes.value(n.id, QRectF(0, 0, state ? kStateWidth : kPseudoSize, state ? kStateHeight : kPseudoSize));
}

QRectF labelBox(const QString &label, const QPointF &pos)
{
    if (label.isEmpty())
        return QRectF(pos, QSizeF());
    const QRectF r = QFontMetricsF(chartLabelFont())
                         .boundingRect(QRectF(0, 0, kLabelWrapWidth + 20, 400), Qt::TextWordWrap, label);
    return QRectF(pos - QPointF(r.width() / 2, r.height() / 2), r.size()).adjusted(-3, -1, 3, 1);
}

EdgeGeometry edgeGeometry(const Chart &c, const Layout &l, const Transition &t)
{
    return edgeGeometry(c, l, t, l.labels.value(t.id));
}

EdgeGeometry edgeGeometry(const Chart &c, const Layout &l, const Transition &t, const QPointF &labelOffset)
{
    EdgeGeometry g;
    const Node *sn = c.node(t.source);
    const Node *dn = c.node(t.target);
    if (!sn || !dn)
        return g;
    g.ok = true;
    g.showPriority = sn->kind == NodeKind::State;
    const QRectF sr = nodeRect(l, *sn), dr = nodeRect(l, *dn);
    if (t.source == t.target) {
        const QPointF a = sr.topRight() + QPointF(-30, 0);
        const QPointF b = sr.topRight() + QPointF(0, 20);
        QPainterPath p(a);
        p.cubicTo(a + QPointF(0, -45), b + QPointF(45, 0), b);
        g.path = p;
        g.arrow = arrowHead(b, b + QPointF(20, -6));
        g.labelPos = sr.topRight() + QPointF(30, -30) + labelOffset;
        g.priorityPos = a + QPointF(0, -12);
        return g;
    }
    const bool sEll = sn->kind != NodeKind::State, dEll = dn->kind != NodeKind::State;
    // Two transitions between the same pair are drawn side by side.
    bool reverse = false;
    for (const auto &o : c.transitions)
        reverse = reverse || (o.source == t.target && o.target == t.source);
    QPointF sc = sr.center(), dc = dr.center();
    const bool intoChild = c.ancestors(t.target).contains(t.source);
    const bool outOfChild = c.ancestors(t.source).contains(t.target);
    if (intoChild) // into/out of an enclosing state: start from its top edge
        sc = QPointF(dc.x(), sr.top());
    else if (outOfChild)
        dc = QPointF(sc.x(), dr.top());
    QPointF off;
    if (reverse) {
        const QPointF dd = dc - sc;
        const double len = std::max(1.0, std::hypot(dd.x(), dd.y()));
        off = QPointF(-dd.y(), dd.x()) / len * 7.0;
    }
    QPointF a = intoChild ? sc + off : borderPoint(sr, sEll, dc + off) + off;
    QPointF b = outOfChild ? dc + off : borderPoint(dr, dEll, sc + off) + off;
    // Opposite transitions put their labels nearer their own source, on their own side.
    const QPointF mid = reverse ? a + (b - a) * 0.4 : (a + b) / 2;
    const QPointF base = mid + off * 3.0;
    const bool labelled = t.after_ms > 0 || !t.guard.trimmed().isEmpty() || !t.action.trimmed().isEmpty();
    QPainterPath p(a);
    if (labelled && !intoChild && !outOfChild && std::hypot(labelOffset.x(), labelOffset.y()) > 0.5) {
        // A label moved off the line (by the student or the auto layout) takes its line along:
        // the transition runs through it, so it is clear which transition a label belongs to and
        // the auto layout can lead a line around the states in its way.
        const QPointF via = base + labelOffset;
        a = borderPoint(sr, sEll, via);
        b = borderPoint(dr, dEll, via);
        p = QPainterPath(a);
        p.lineTo(via);
        p.lineTo(b);
        g.path = p;
        g.arrow = arrowHead(b, via);
        g.labelPos = via;
        const QPointF u = (via - a) / std::max(1.0, std::hypot((via - a).x(), (via - a).y()));
        g.priorityPos = a + u * 18 + QPointF(-u.y(), u.x()) * 10;
        return g;
    }
    p.lineTo(b);
    g.path = p;
    g.arrow = arrowHead(b, a);
    g.labelPos = base + labelOffset;
    const QPointF u = (b - a) / std::max(1.0, std::hypot((b - a).x(), (b - a).y()));
    g.priorityPos = a + u * 18 + QPointF(-u.y(), u.x()) * 10;
    return g;
}

} // namespace ks::editor
