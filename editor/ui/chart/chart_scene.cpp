// chart_scene.cpp - diagram items (states, pseudo-states, transitions) and the mouse tools.
#include "chart_scene.h"

#include "chart_geometry.h"
#include "ks/editor/chart_layout.h"

#include <QGraphicsItem>
#include <QGraphicsLineItem>
#include <QGraphicsSceneMouseEvent>
#include <QPainter>
#include <QtMath>

namespace ks::editor {
namespace {

const QColor kInk(40, 44, 52);
const QColor kSelect(30, 120, 220);
const QColor kActive(60, 170, 90);
const QColor kError(210, 50, 50);
const QColor kWarning(220, 140, 20);
const QColor kBreak(180, 0, 120);
const QColor kFlash(240, 150, 0);
constexpr int kNodeType = QGraphicsItem::UserType + 1;
constexpr int kEdgeType = QGraphicsItem::UserType + 2;

/** A state or pseudo-state. */
class NodeItem : public QGraphicsItem {
public:
    QString id, title, body;
    NodeKind kind = NodeKind::State;
    bool composite = false, selected = false, active = false, activeLeaf = false, breakpoint = false;
    int mark = 0; // 0 none, 1 warning, 2 error
    QRectF rect;

    int type() const override { return kNodeType; }
    QRectF boundingRect() const override { return rect.adjusted(-4, -4, 4, 4); }
    QPainterPath shape() const override
    {
        QPainterPath p;
        if (kind == NodeKind::State)
            p.addRoundedRect(rect, 10, 10);
        else
            p.addEllipse(rect);
        return p;
    }
    void paint(QPainter *p, const QStyleOptionGraphicsItem *, QWidget *) override
    {
        p->setRenderHint(QPainter::Antialiasing);
        QColor border = mark == 2 ? kError : mark == 1 ? kWarning : kInk;
        QPen pen(selected ? kSelect : activeLeaf ? kActive : border, selected || mark ? 2.5 : activeLeaf ? 3.5 : 1.4);
        if (kind == NodeKind::Initial) {
            p->setPen(Qt::NoPen);
            p->setBrush(selected ? kSelect : kInk);
            p->drawEllipse(rect);
            return;
        }
        if (kind == NodeKind::History) {
            p->setPen(pen);
            p->setBrush(Qt::white);
            p->drawEllipse(rect);
            p->setPen(kInk);
            QFont f = chartTitleFont();
            f.setPointSizeF(10);
            p->setFont(f);
            p->drawText(rect, Qt::AlignCenter, QStringLiteral("H"));
            return;
        }
        p->setPen(pen);
        p->setBrush(activeLeaf ? QColor(165, 225, 175)
                    : active   ? QColor(225, 246, 229)
                    : composite ? QColor(246, 248, 252)
                                : QColor(255, 255, 250));
        p->drawRoundedRect(rect, 10, 10);
        const QFont f = chartTitleFont();
        p->setFont(f);
        p->setPen(kInk);
        const QRectF titleRect(rect.left() + 8, rect.top() + 4, rect.width() - 16, kTitleHeight - 8);
        p->drawText(titleRect, Qt::AlignLeft | Qt::AlignVCenter,
                    QFontMetricsF(f).elidedText(title, Qt::ElideRight, titleRect.width()));
        if (composite) {
            p->setPen(QPen(kInk, 0.8));
            p->drawLine(QPointF(rect.left(), rect.top() + kTitleHeight - 4),
                        QPointF(rect.right(), rect.top() + kTitleHeight - 4));
        }
        if (!body.isEmpty() && !composite) {
            p->setFont(chartBodyFont());
            p->setPen(QColor(90, 90, 90));
            p->drawText(rect.adjusted(8, kTitleHeight - 6, -8, -4), Qt::AlignLeft | Qt::AlignTop, body);
        }
        if (mark) {
            const QRectF badge(rect.right() - 16, rect.top() - 6, 16, 16);
            p->setPen(Qt::NoPen);
            p->setBrush(mark == 2 ? kError : kWarning);
            p->drawEllipse(badge);
            p->setPen(Qt::white);
            p->drawText(badge, Qt::AlignCenter, QStringLiteral("!"));
        }
        if (selected) { // resize grip
            p->setPen(Qt::NoPen);
            p->setBrush(kSelect);
            p->drawRect(QRectF(rect.bottomRight() - QPointF(7, 7), QSizeF(7, 7)));
        }
        if (breakpoint) { // debugger breakpoint: a dot on the left edge of the title
            p->setPen(QPen(Qt::white, 1.5));
            p->setBrush(kBreak);
            p->drawEllipse(QRectF(rect.left() - 7, rect.top() + 5, 14, 14));
        }
    }
};

/** A transition: a line (or a loop) with an arrowhead, its priority and its label. */
class EdgeItem : public QGraphicsItem {
public:
    QString id, label;
    int priority = 1;
    bool showPriority = true, selected = false, flash = false, breakpoint = false;
    int mark = 0;
    QPainterPath path;
    QPolygonF arrow;
    QPointF labelPos, priorityPos;

    int type() const override { return kEdgeType; }
    QRectF labelRect() const { return labelBox(label, labelPos); }
    QRectF priorityRect() const { return showPriority ? priorityBox(priorityPos) : QRectF(); }
    QRectF boundingRect() const override
    {
        return path.boundingRect().united(arrow.boundingRect()).united(labelRect()).adjusted(-12, -12, 12, 12);
    }
    QPainterPath shape() const override
    {
        QPainterPathStroker s;
        s.setWidth(10);
        QPainterPath p = s.createStroke(path);
        p.addRect(labelRect());
        return p;
    }
    void paint(QPainter *p, const QStyleOptionGraphicsItem *, QWidget *) override
    {
        p->setRenderHint(QPainter::Antialiasing);
        const QColor c = selected ? kSelect : flash ? kFlash : mark == 2 ? kError : mark == 1 ? kWarning : kInk;
        p->setPen(QPen(c, selected ? 2.2 : flash ? 3.5 : 1.3));
        p->setBrush(Qt::NoBrush);
        p->drawPath(path);
        p->setBrush(c);
        p->drawPolygon(arrow);
        p->setFont(chartLabelFont());
        if (!label.isEmpty()) {
            const QRectF r = labelRect();
            p->setPen(Qt::NoPen);
            p->setBrush(QColor(255, 255, 255, 220));
            p->drawRect(r);
            p->setPen(c);
            p->drawText(r, Qt::AlignCenter | Qt::TextWordWrap, label);
        }
        if (showPriority) {
            const QRectF b = priorityRect();
            p->setPen(QPen(c, 1));
            p->setBrush(Qt::white);
            p->drawEllipse(b);
            p->drawText(b, Qt::AlignCenter, QString::number(priority));
        }
        if (breakpoint) {
            const QRectF r = labelRect();
            p->setPen(QPen(Qt::white, 1.5));
            p->setBrush(kBreak);
            p->drawEllipse(QRectF(r.left() - 14, r.center().y() - 6, 12, 12));
        }
    }
};

} // namespace

ChartScene::ChartScene(ChartDocument *doc, QObject *parent) : QGraphicsScene(parent), m_doc(doc)
{
    connect(doc, &ChartDocument::changed, this, &ChartScene::rebuild);
    rebuild();
}

void ChartScene::setTool(ChartTool tool)
{
    m_tool = tool;
}

void ChartScene::setSelectedIds(const QStringList &ids)
{
    select(ids);
}

void ChartScene::select(const QStringList &ids)
{
    QStringList valid;
    for (const auto &id : ids)
        if ((m_doc->chart().node(id) || m_doc->chart().transition(id)) && !valid.contains(id))
            valid << id;
    if (valid == m_selection)
        return;
    m_selection = valid;
    rebuild();
    emit selectionChangedIds(m_selection);
}

void ChartScene::setActiveState(const QString &id)
{
    if (id == m_active)
        return;
    m_active = id;
    rebuild();
}

void ChartScene::setFlashedTransition(const QString &id)
{
    if (id == m_flash)
        return;
    m_flash = id;
    rebuild();
}

void ChartScene::setBreakpointMarks(const QSet<QString> &ids)
{
    if (ids == m_breakMarks)
        return;
    m_breakMarks = ids;
    rebuild();
}

void ChartScene::setDiagnostics(const ChartDiagnostics &d)
{
    m_marks.clear();
    m_markIsError.clear();
    for (const auto &x : d) {
        if (x.element.isEmpty())
            continue;
        m_marks[x.element] << x.format();
        m_markIsError[x.element] = m_markIsError.value(x.element) || x.severity == Severity::Error;
    }
    rebuild();
}

void ChartScene::rebuild()
{
    // Items are transient views of the document; the connect/rubber helpers survive.
    for (QGraphicsItem *it : items())
        if (it->type() == kNodeType || it->type() == kEdgeType)
            delete it;
    const Chart &c = m_doc->chart();
    const Layout &l = m_doc->layout();
    QStringList keep;
    for (const auto &id : m_selection)
        if (c.node(id) || c.transition(id))
            keep << id;
    const bool selectionShrank = keep != m_selection;
    m_selection = keep;

    QMap<QString, NodeItem *> nodes;
    for (const auto &n : c.nodes) {
        auto *it = new NodeItem;
        it->id = n.id;
        it->kind = n.kind;
        it->title = n.name;
        it->composite = c.isComposite(n.id);
        it->rect = nodeRect(l, n);
        it->body = stateBody(n);
        it->selected = m_selection.contains(n.id);
        it->active = n.id == m_active || (!m_active.isEmpty() && c.ancestors(m_active).contains(n.id));
        it->activeLeaf = n.id == m_active;
        it->mark = m_marks.contains(n.id) ? (m_markIsError.value(n.id) ? 2 : 1) : 0;
        it->breakpoint = m_breakMarks.contains(n.id);
        it->setZValue(c.ancestors(n.id).size() * 2 + (n.kind == NodeKind::State ? 0 : 1));
        // Hovering shows the findings and the full entry/during/exit (the diagram elides them).
        QStringList tip = m_marks.value(n.id);
        if (const QString full = stateToolTip(n); !full.isEmpty())
            tip << full;
        if (!tip.isEmpty())
            it->setToolTip(QStringLiteral("%1\n%2").arg(n.name, tip.join(QLatin1Char('\n'))));
        addItem(it);
        nodes.insert(n.id, it);
    }
    for (const auto &t : c.transitions) {
        const EdgeGeometry g = edgeGeometry(c, l, t);
        if (!g.ok)
            continue;
        auto *e = new EdgeItem;
        e->id = t.id;
        e->priority = t.priority;
        e->showPriority = g.showPriority;
        e->selected = m_selection.contains(t.id);
        e->mark = m_marks.contains(t.id) ? (m_markIsError.value(t.id) ? 2 : 1) : 0;
        e->flash = t.id == m_flash;
        e->breakpoint = m_breakMarks.contains(t.id);
        e->label = transitionLabel(t);
        e->path = g.path;
        e->arrow = g.arrow;
        e->labelPos = g.labelPos;
        e->priorityPos = g.priorityPos;
        e->setZValue(1000);
        // Hovering shows the findings and the full guard and action (the label wraps and elides them).
        QStringList tip = m_marks.value(t.id);
        if (const QString full = transitionToolTip(t); !full.isEmpty())
            tip << full;
        if (!tip.isEmpty())
            e->setToolTip(tip.join(QLatin1Char('\n')));
        addItem(e);
    }
    // Room to draw around the chart, centred on it: a view that shows the whole scene centres the
    // chart (a fitted chart is not pushed off to one side).
    const QRectF b = chartBounds();
    const QPointF half(std::max(b.width() / 2 + 400, 600.0), std::max(b.height() / 2 + 300, 450.0));
    setSceneRect(QRectF(b.center() - half, b.center() + half));
    if (selectionShrank)
        emit selectionChangedIds(m_selection);
}

QRectF ChartScene::chartBounds() const
{
    QRectF r;
    for (QGraphicsItem *it : items())
        if (it->type() == kNodeType || it->type() == kEdgeType)
            r = r.united(it->sceneBoundingRect());
    return r.isNull() ? QRectF(0, 0, 200, 100) : r.adjusted(-20, -20, 20, 20);
}

QRectF ChartScene::priorityRectOf(const QString &id) const
{
    for (QGraphicsItem *it : items())
        if (it->type() == kEdgeType && static_cast<EdgeItem *>(it)->id == id)
            return static_cast<EdgeItem *>(it)->priorityRect();
    return {};
}

QRectF ChartScene::labelRectOf(const QString &id) const
{
    for (QGraphicsItem *it : items())
        if (it->type() == kEdgeType && static_cast<EdgeItem *>(it)->id == id)
            return static_cast<EdgeItem *>(it)->labelRect();
    return {};
}

QString ChartScene::labelTextOf(const QString &id) const
{
    for (QGraphicsItem *it : items())
        if (it->type() == kEdgeType && static_cast<EdgeItem *>(it)->id == id)
            return static_cast<EdgeItem *>(it)->label;
    return {};
}

QString ChartScene::toolTipOf(const QString &id) const
{
    for (QGraphicsItem *it : items())
        if ((it->type() == kEdgeType && static_cast<EdgeItem *>(it)->id == id) ||
            (it->type() == kNodeType && static_cast<NodeItem *>(it)->id == id))
            return it->toolTip();
    return {};
}

QPointF ChartScene::anchorOf(const QString &id) const
{
    for (QGraphicsItem *it : items()) {
        if (it->type() == kNodeType && static_cast<NodeItem *>(it)->id == id)
            return static_cast<NodeItem *>(it)->rect.center();
        if (it->type() == kEdgeType && static_cast<EdgeItem *>(it)->id == id)
            return static_cast<EdgeItem *>(it)->labelPos;
    }
    return {};
}

QString ChartScene::nodeAt(const QPointF &p) const
{
    for (QGraphicsItem *it : items(p, Qt::IntersectsItemShape, Qt::DescendingOrder))
        if (it->type() == kNodeType)
            return static_cast<NodeItem *>(it)->id;
    return {};
}

QString ChartScene::elementAt(const QPointF &p) const
{
    for (QGraphicsItem *it : items(p, Qt::IntersectsItemShape, Qt::DescendingOrder)) {
        if (it->type() == kEdgeType)
            return static_cast<EdgeItem *>(it)->id;
        if (it->type() == kNodeType)
            return static_cast<NodeItem *>(it)->id;
    }
    return {};
}

QString ChartScene::containerAt(const QPointF &p, const QStringList &exclude) const
{
    const Chart &c = m_doc->chart();
    for (QGraphicsItem *it : items(p, Qt::IntersectsItemShape, Qt::DescendingOrder)) {
        if (it->type() != kNodeType)
            continue;
        const auto *n = static_cast<NodeItem *>(it);
        if (n->kind != NodeKind::State)
            continue;
        bool excluded = false;
        for (const auto &x : exclude)
            excluded = excluded || c.containsOrIs(x, n->id);
        if (!excluded)
            return n->id;
    }
    return {};
}

void ChartScene::mousePressEvent(QGraphicsSceneMouseEvent *e)
{
    if (e->button() != Qt::LeftButton) {
        QGraphicsScene::mousePressEvent(e);
        return;
    }
    m_pressPos = e->scenePos();
    const QString hit = elementAt(e->scenePos());
    const QString node = nodeAt(e->scenePos());
    const bool connect = m_tool == ChartTool::Connect || (e->modifiers() & Qt::AltModifier);
    if (connect && !node.isEmpty()) {
        m_drag = Drag::Connect;
        m_dragNode = node;
        m_connectLine = addLine(QLineF(m_pressPos, m_pressPos), QPen(kSelect, 1.5, Qt::DashLine));
        m_connectLine->setZValue(2000);
        return;
    }
    if (m_tool == ChartTool::AddState) {
        m_drag = Drag::Create;
        m_rubber = addRect(QRectF(m_pressPos, QSizeF()), QPen(kSelect, 1, Qt::DashLine));
        m_rubber->setZValue(2000);
        return;
    }
    if (m_tool == ChartTool::AddInitial || m_tool == ChartTool::AddHistory) {
        const QString parent = containerAt(e->scenePos());
        const QPointF p(snapToGrid(m_pressPos.x() - kPseudoSize / 2), snapToGrid(m_pressPos.y() - kPseudoSize / 2));
        const QString id = m_doc->addPseudoState(
            m_tool == ChartTool::AddInitial ? NodeKind::Initial : NodeKind::History, parent, p);
        if (!id.isEmpty())
            select({id});
        return;
    }
    if (hit.isEmpty()) {
        m_drag = Drag::Rubber;
        if (!(e->modifiers() & (Qt::ShiftModifier | Qt::ControlModifier)))
            select({});
        m_rubber = addRect(QRectF(m_pressPos, QSizeF()), QPen(kSelect, 1, Qt::DashLine), QColor(30, 120, 220, 30));
        m_rubber->setZValue(2000);
        return;
    }
    QStringList sel = m_selection;
    if (e->modifiers() & (Qt::ShiftModifier | Qt::ControlModifier)) {
        if (sel.contains(hit))
            sel.removeAll(hit);
        else
            sel << hit;
    } else if (!sel.contains(hit)) {
        sel = {hit};
    }
    select(sel);
    if (m_doc->chart().transition(hit)) {
        // Dragging a transition's label moves the label (layout only).
        for (QGraphicsItem *it : items(e->scenePos()))
            if (it->type() == kEdgeType && static_cast<EdgeItem *>(it)->id == hit &&
                static_cast<EdgeItem *>(it)->labelRect().contains(e->scenePos())) {
                m_drag = Drag::Label;
                m_dragNode = hit;
                m_startLabel = m_doc->layout().labels.value(hit);
                m_dragId = m_doc->newDragId();
            }
        return;
    }
    if (!m_doc->chart().node(hit))
        return;
    const QRectF r = m_doc->layout().nodes.value(hit);
    m_dragNode = hit;
    m_startTopLeft = r.topLeft();
    m_dragId = m_doc->newDragId();
    const QPointF grip = r.bottomRight() - m_pressPos;
    const bool resizable = m_doc->chart().node(hit)->kind == NodeKind::State;
    m_drag = (resizable && grip.x() >= 0 && grip.x() < 10 && grip.y() >= 0 && grip.y() < 10) ? Drag::Resize
                                                                                             : Drag::Move;
}

void ChartScene::mouseMoveEvent(QGraphicsSceneMouseEvent *e)
{
    const QPointF p = e->scenePos();
    switch (m_drag) {
    case Drag::Connect:
        m_connectLine->setLine(QLineF(m_pressPos, p));
        break;
    case Drag::Rubber:
    case Drag::Create:
        m_rubber->setRect(QRectF(m_pressPos, p).normalized());
        break;
    case Drag::Move: {
        const QRectF cur = m_doc->layout().nodes.value(m_dragNode);
        const QPointF target(snapToGrid(m_startTopLeft.x() + p.x() - m_pressPos.x()),
                             snapToGrid(m_startTopLeft.y() + p.y() - m_pressPos.y()));
        const QPointF delta = target - cur.topLeft();
        if (!delta.isNull()) {
            QStringList nodes;
            for (const auto &id : m_selection)
                if (m_doc->chart().node(id))
                    nodes << id;
            m_doc->moveNodes(nodes, delta, m_dragId);
        }
        break;
    }
    case Drag::Resize: {
        QRectF r = m_doc->layout().nodes.value(m_dragNode);
        r.setBottomRight(QPointF(std::max(r.left() + 60, snapToGrid(p.x())), std::max(r.top() + 40, snapToGrid(p.y()))));
        m_doc->setNodeRect(m_dragNode, r, m_dragId);
        break;
    }
    case Drag::Label:
        m_doc->setLabelOffset(m_dragNode, m_startLabel + p - m_pressPos, m_dragId);
        break;
    case Drag::None:
        QGraphicsScene::mouseMoveEvent(e);
        break;
    }
}

void ChartScene::mouseReleaseEvent(QGraphicsSceneMouseEvent *e)
{
    const QPointF p = e->scenePos();
    const Drag drag = m_drag;
    m_drag = Drag::None;
    if (drag == Drag::Connect) {
        delete m_connectLine;
        m_connectLine = nullptr;
        const QString target = nodeAt(p);
        if (!target.isEmpty() && (target != m_dragNode || QLineF(m_pressPos, p).length() > 2)) {
            const QString id = m_doc->addTransition(m_dragNode, target);
            if (!id.isEmpty())
                select({id});
        }
    } else if (drag == Drag::Rubber) {
        const QRectF r = m_rubber->rect();
        delete m_rubber;
        m_rubber = nullptr;
        QStringList sel = m_selection;
        for (const auto &n : m_doc->chart().nodes)
            if (r.contains(m_doc->layout().nodes.value(n.id)) && !sel.contains(n.id))
                sel << n.id;
        select(sel);
    } else if (drag == Drag::Create) {
        QRectF r = m_rubber->rect();
        delete m_rubber;
        m_rubber = nullptr;
        if (r.width() < 40 || r.height() < 30)
            r = QRectF(p - QPointF(kStateWidth / 2, kStateHeight / 2), QSizeF(kStateWidth, kStateHeight));
        r = QRectF(QPointF(snapToGrid(r.left()), snapToGrid(r.top())),
                   QSizeF(snapToGrid(r.width()), snapToGrid(r.height())));
        const QString parent = containerAt(m_pressPos);
        const QString id = m_doc->addState(QStringLiteral("STATE"), parent, r);
        if (!id.isEmpty()) {
            select({id});
            emit renameRequested(id);
        }
    } else if (drag == Drag::Move && QLineF(m_pressPos, p).length() > 2) {
        // Dropping a single state into another one makes it a child (and out of it, a sibling).
        const Chart &c = m_doc->chart();
        const QRectF r = m_doc->layout().nodes.value(m_dragNode);
        const QString into = containerAt(r.center(), {m_dragNode});
        const Node *n = c.node(m_dragNode);
        if (n && m_selection.size() == 1 && into != n->parent)
            m_doc->setParent(m_dragNode, into);
    }
    m_dragNode.clear();
    QGraphicsScene::mouseReleaseEvent(e);
}

void ChartScene::mouseDoubleClickEvent(QGraphicsSceneMouseEvent *e)
{
    const QString node = nodeAt(e->scenePos());
    if (!node.isEmpty() && m_doc->chart().node(node)->kind != NodeKind::Initial)
        emit renameRequested(node);
}

void ChartScene::drawBackground(QPainter *p, const QRectF &rect)
{
    p->fillRect(rect, Qt::white);
    if (!m_showGrid)
        return;
    p->setPen(QPen(QColor(232, 236, 242), 0));
    const double step = kGridSize * 2;
    for (double x = std::floor(rect.left() / step) * step; x < rect.right(); x += step)
        p->drawLine(QPointF(x, rect.top()), QPointF(x, rect.bottom()));
    for (double y = std::floor(rect.top() / step) * step; y < rect.bottom(); y += step)
        p->drawLine(QPointF(rect.left(), y), QPointF(rect.right(), y));
}

} // namespace ks::editor
