// world_edit_tool.cpp - hit tests in world coordinates and drags turned into WorldDocument edits.
#include "gui/world_edit_tool.h"

#include "gui/sim_view.h"
#include "gui/world_document.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>

#include <cmath>

namespace ks::app {
namespace {
using ks::sim::Vec2;

constexpr double kHandle_px = 7.0;

Vec2 toLocal(const ks::sim::ObstacleDef &o, Vec2 p)
{
    const double dx = p.x - o.center.x, dy = p.y - o.center.y;
    const double c = std::cos(-o.yaw_rad), s = std::sin(-o.yaw_rad);
    return {c * dx - s * dy, s * dx + c * dy};
}

Vec2 toWorld(const ks::sim::ObstacleDef &o, Vec2 local)
{
    const double c = std::cos(o.yaw_rad), s = std::sin(o.yaw_rad);
    return {o.center.x + c * local.x - s * local.y, o.center.y + s * local.x + c * local.y};
}

bool insidePolygon(const ks::sim::Polygon &poly, Vec2 p)
{
    bool in = false;
    for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
        if ((poly[i].y > p.y) != (poly[j].y > p.y) &&
            p.x < (poly[j].x - poly[i].x) * (p.y - poly[i].y) / (poly[j].y - poly[i].y) + poly[i].x)
            in = !in;
    }
    return in;
}

bool insideObstacle(const ks::sim::ObstacleDef &o, Vec2 p)
{
    const Vec2 l = toLocal(o, p);
    switch (o.kind) {
    case ks::sim::ShapeKind::Box:
        return std::abs(l.x) <= o.size.x / 2 && std::abs(l.y) <= o.size.y / 2;
    case ks::sim::ShapeKind::Circle:
        return std::hypot(l.x, l.y) <= o.radius_m;
    case ks::sim::ShapeKind::Polygon:
        return o.points.size() >= 3 && insidePolygon(o.points, l);
    }
    return false;
}

double distPx(const SimView &view, Vec2 a, QPointF screen)
{
    const QPointF d = view.worldToScreen(a) - screen;
    return std::hypot(d.x(), d.y());
}

/** Makes a polygon counter-clockwise, as world files expect. */
ks::sim::Polygon counterClockwise(ks::sim::Polygon poly)
{
    double area2 = 0;
    for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
        area2 += poly[j].x * poly[i].y - poly[i].x * poly[j].y;
    if (area2 < 0)
        std::reverse(poly.begin(), poly.end());
    return poly;
}
} // namespace

WorldEditTool::WorldEditTool(WorldDocument *document, QObject *parent)
    : QObject(parent), m_doc(document)
{
}

void WorldEditTool::setMode(Mode mode)
{
    m_mode = mode;
    m_drawing.clear();
    emit modeChanged(mode);
}

void WorldEditTool::select(Kind kind, int index)
{
    m_kind = kind;
    m_index = kind == Kind::None ? -1 : index;
    emit selectionChanged();
}

void WorldEditTool::deleteSelection()
{
    switch (m_kind) {
    case Kind::Obstacle:
        m_doc->removeObstacle(m_index);
        break;
    case Kind::Hole:
        m_doc->removeHole(m_index);
        break;
    case Kind::Ramp:
        m_doc->removeRamp(m_index);
        break;
    default:
        return;
    }
    select(Kind::None, -1);
}

Vec2 WorldEditTool::rotateHandle(const ks::sim::ObstacleDef &o) const
{
    const double reach = o.kind == ks::sim::ShapeKind::Circle ? o.radius_m : o.size.y / 2;
    return toWorld(o, {0.0, reach + 0.12});
}

Vec2 WorldEditTool::resizeHandle(const ks::sim::ObstacleDef &o) const
{
    if (o.kind == ks::sim::ShapeKind::Circle)
        return toWorld(o, {o.radius_m, 0.0});
    return toWorld(o, {o.size.x / 2, -o.size.y / 2});
}

Vec2 WorldEditTool::startHandle() const
{
    const auto &s = m_doc->world().start;
    const double r = m_doc->world().robot.bodyRadius_m + 0.12;
    return {s.x_m + r * std::cos(s.yaw_rad), s.y_m + r * std::sin(s.yaw_rad)};
}

bool WorldEditTool::mousePress(const SimView &view, QMouseEvent *event)
{
    if (event->button() != Qt::LeftButton)
        return false;
    const QPointF pos = event->position();
    const Vec2 w = view.screenToWorld(pos);
    const auto &world = m_doc->world();
    m_grab = m_lastWorld = w;
    switch (m_mode) {
    case Mode::AddBox:
    case Mode::AddCylinder: {
        ks::sim::ObstacleDef o;
        o.center = w;
        if (m_mode == Mode::AddBox) {
            o.kind = ks::sim::ShapeKind::Box;
            o.size = {0.6, 0.1};
        } else {
            o.kind = ks::sim::ShapeKind::Circle;
            o.radius_m = 0.1;
        }
        const int index = m_doc->addObstacle(o);
        setMode(Mode::Select);
        select(Kind::Obstacle, index);
        return true;
    }
    case Mode::DrawFloor:
    case Mode::DrawHole:
    case Mode::DrawRamp:
        m_drawing.push_back(w);
        return true;
    case Mode::Select:
        break;
    }
    // Handles of the current selection first, then the start pose, obstacles, ramps, holes.
    if (m_kind == Kind::Obstacle && m_index < static_cast<int>(world.obstacles.size())) {
        const auto &o = world.obstacles[static_cast<size_t>(m_index)];
        if (distPx(view, rotateHandle(o), pos) <= kHandle_px) {
            m_drag = Drag::Rotate;
        } else if (distPx(view, resizeHandle(o), pos) <= kHandle_px) {
            m_drag = Drag::Resize;
        }
        if (m_drag != Drag::None) {
            m_dragId = m_doc->newDragId();
            return true;
        }
    }
    if (distPx(view, startHandle(), pos) <= kHandle_px) {
        select(Kind::Start, 0);
        m_drag = Drag::StartTurn;
        m_dragId = m_doc->newDragId();
        return true;
    }
    const auto &s = world.start;
    if (std::hypot(w.x - s.x_m, w.y - s.y_m) <= world.robot.bodyRadius_m) {
        select(Kind::Start, 0);
        m_drag = Drag::StartMove;
        m_dragId = m_doc->newDragId();
        return true;
    }
    auto grabbed = [&](Kind kind, int index) {
        select(kind, index);
        m_drag = Drag::Move;
        m_dragId = m_doc->newDragId();
        return true;
    };
    for (int i = static_cast<int>(world.obstacles.size()) - 1; i >= 0; --i) {
        if (insideObstacle(world.obstacles[static_cast<size_t>(i)], w))
            return grabbed(Kind::Obstacle, i);
    }
    for (int i = static_cast<int>(world.ramps.size()) - 1; i >= 0; --i) {
        if (insidePolygon(world.ramps[static_cast<size_t>(i)].outline, w))
            return grabbed(Kind::Ramp, i);
    }
    for (int i = static_cast<int>(world.holes.size()) - 1; i >= 0; --i) {
        if (insidePolygon(world.holes[static_cast<size_t>(i)].outline, w))
            return grabbed(Kind::Hole, i);
    }
    if (m_kind != Kind::None)
        select(Kind::None, -1);
    return false;   // empty space: let the view pan
}

void WorldEditTool::translateRegion(Kind kind, int index, Vec2 delta)
{
    auto shift = [&](ks::sim::Polygon &poly) {
        for (auto &p : poly) {
            p.x += delta.x;
            p.y += delta.y;
        }
    };
    const auto &world = m_doc->world();
    if (kind == Kind::Ramp) {
        auto ramp = world.ramps[static_cast<size_t>(index)];
        shift(ramp.outline);
        m_doc->setRamp(index, ramp, m_dragId);
    } else if (kind == Kind::Hole) {
        auto hole = world.holes[static_cast<size_t>(index)];
        shift(hole.outline);
        m_doc->setHole(index, hole, m_dragId);
    }
}

bool WorldEditTool::mouseMove(const SimView &view, QMouseEvent *event)
{
    const Vec2 w = view.screenToWorld(event->position());
    if (m_mode != Mode::Select)
        return !m_drawing.empty();   // repaint the rubber band
    if (m_drag == Drag::None)
        return false;
    const auto &world = m_doc->world();
    const Vec2 delta{w.x - m_lastWorld.x, w.y - m_lastWorld.y};
    m_lastWorld = w;
    switch (m_drag) {
    case Drag::Move:
        if (m_kind == Kind::Obstacle) {
            auto o = world.obstacles[static_cast<size_t>(m_index)];
            o.center.x += delta.x;
            o.center.y += delta.y;
            m_doc->setObstacle(m_index, o, m_dragId);
        } else {
            translateRegion(m_kind, m_index, delta);
        }
        break;
    case Drag::Rotate: {
        auto o = world.obstacles[static_cast<size_t>(m_index)];
        // The handle sits on the local +y axis.
        o.yaw_rad = std::atan2(w.y - o.center.y, w.x - o.center.x) - M_PI / 2;
        m_doc->setObstacle(m_index, o, m_dragId);
        break;
    }
    case Drag::Resize: {
        auto o = world.obstacles[static_cast<size_t>(m_index)];
        const Vec2 l = toLocal(o, w);
        if (o.kind == ks::sim::ShapeKind::Circle)
            o.radius_m = std::max(0.02, std::hypot(l.x, l.y));
        else
            o.size = {std::max(0.02, 2 * std::abs(l.x)), std::max(0.02, 2 * std::abs(l.y))};
        m_doc->setObstacle(m_index, o, m_dragId);
        break;
    }
    case Drag::StartMove: {
        auto s = world.start;
        s.x_m += delta.x;
        s.y_m += delta.y;
        m_doc->setStart(s, m_dragId);
        break;
    }
    case Drag::StartTurn: {
        auto s = world.start;
        s.yaw_rad = std::atan2(w.y - s.y_m, w.x - s.x_m);
        m_doc->setStart(s, m_dragId);
        break;
    }
    case Drag::None:
        break;
    }
    return true;
}

bool WorldEditTool::mouseRelease(const SimView &, QMouseEvent *)
{
    const bool was = m_drag != Drag::None;
    m_drag = Drag::None;
    return was;
}

bool WorldEditTool::mouseDoubleClick(const SimView &, QMouseEvent *)
{
    if (m_mode == Mode::DrawFloor || m_mode == Mode::DrawHole || m_mode == Mode::DrawRamp) {
        finishPolygon();
        return true;
    }
    return false;
}

bool WorldEditTool::keyPress(int key)
{
    if (key == Qt::Key_Delete || key == Qt::Key_Backspace) {
        deleteSelection();
        return true;
    }
    if (key == Qt::Key_Return || key == Qt::Key_Enter) {
        finishPolygon();
        return true;
    }
    if (key == Qt::Key_Escape) {
        setMode(Mode::Select);
        return true;
    }
    return false;
}

void WorldEditTool::finishPolygon()
{
    // A double-click also delivered a press: drop the duplicate last corner.
    while (m_drawing.size() >= 2 &&
           std::hypot(m_drawing.back().x - m_drawing[m_drawing.size() - 2].x,
                      m_drawing.back().y - m_drawing[m_drawing.size() - 2].y) < 1e-3)
        m_drawing.pop_back();
    if (m_drawing.size() >= 3) {
        const auto poly = counterClockwise(m_drawing);
        if (m_mode == Mode::DrawFloor) {
            m_doc->addFloor(poly);
        } else if (m_mode == Mode::DrawHole) {
            m_doc->addHole({tr("hole").toStdString(), poly});
            select(Kind::Hole, static_cast<int>(m_doc->world().holes.size()) - 1);
        } else if (m_mode == Mode::DrawRamp) {
            ks::sim::RampDef ramp;
            ramp.name = tr("ramp").toStdString();
            ramp.outline = poly;
            ramp.slope_deg = 5.0;
            ramp.direction_rad = M_PI / 2;
            m_doc->addRamp(ramp);
            select(Kind::Ramp, static_cast<int>(m_doc->world().ramps.size()) - 1);
        }
    }
    m_drawing.clear();
    setMode(Mode::Select);
}

void WorldEditTool::paintOverlay(QPainter &p, const SimView &view) const
{
    const auto &world = m_doc->world();
    p.setBrush(Qt::NoBrush);
    auto handle = [&](Vec2 at, bool round) {
        const QPointF c = view.worldToScreen(at);
        p.setPen(QPen(Qt::black, 1));
        p.setBrush(QColor(255, 255, 255));
        if (round)
            p.drawEllipse(c, kHandle_px - 2, kHandle_px - 2);
        else
            p.drawRect(QRectF(c.x() - 4, c.y() - 4, 8, 8));
    };
    QPen selPen(QColor(255, 140, 0), 2, Qt::DashLine);
    if (m_kind == Kind::Obstacle && m_index < static_cast<int>(world.obstacles.size())) {
        const auto &o = world.obstacles[static_cast<size_t>(m_index)];
        p.setPen(selPen);
        if (o.kind == ks::sim::ShapeKind::Circle) {
            const double r = o.radius_m * view.scale();
            p.drawEllipse(view.worldToScreen(o.center), r, r);
        } else {
            const double hx = o.kind == ks::sim::ShapeKind::Box ? o.size.x / 2 : 0.1;
            const double hy = o.kind == ks::sim::ShapeKind::Box ? o.size.y / 2 : 0.1;
            QPolygonF box;
            for (Vec2 c : {Vec2{-hx, -hy}, Vec2{hx, -hy}, Vec2{hx, hy}, Vec2{-hx, hy}})
                box << view.worldToScreen(toWorld(o, c));
            p.drawPolygon(box);
        }
        p.setPen(QPen(Qt::black, 1));
        p.drawLine(view.worldToScreen(o.center), view.worldToScreen(rotateHandle(o)));
        handle(rotateHandle(o), true);
        handle(resizeHandle(o), false);
    }
    auto outline = [&](const ks::sim::Polygon &poly) {
        QPolygonF q;
        for (const auto &pt : poly)
            q << view.worldToScreen(pt);
        p.setPen(selPen);
        p.setBrush(Qt::NoBrush);
        p.drawPolygon(q);
    };
    if (m_kind == Kind::Ramp && m_index < static_cast<int>(world.ramps.size()))
        outline(world.ramps[static_cast<size_t>(m_index)].outline);
    if (m_kind == Kind::Hole && m_index < static_cast<int>(world.holes.size()))
        outline(world.holes[static_cast<size_t>(m_index)].outline);
    // The start pose is always editable: a ghost robot with a heading handle.
    const auto &s = world.start;
    const double r = world.robot.bodyRadius_m * view.scale();
    p.setPen(QPen(m_kind == Kind::Start ? QColor(255, 140, 0) : QColor(40, 160, 60), 2, Qt::DashLine));
    p.setBrush(Qt::NoBrush);
    p.drawEllipse(view.worldToScreen({s.x_m, s.y_m}), r, r);
    p.drawLine(view.worldToScreen({s.x_m, s.y_m}), view.worldToScreen(startHandle()));
    handle(startHandle(), true);
    if (!m_drawing.empty()) {
        QPolygonF q;
        for (const auto &pt : m_drawing)
            q << view.worldToScreen(pt);
        p.setPen(QPen(QColor(255, 140, 0), 2));
        p.drawPolyline(q);
        for (const auto &pt : q)
            p.drawEllipse(pt, 3, 3);
    }
}

} // namespace ks::app
