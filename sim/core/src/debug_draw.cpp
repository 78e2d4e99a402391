// debug_draw.cpp - drawWorld/drawRobot: the world and the robot as DebugDraw calls (no toolkit here).
#include "ks/sim/debug_draw.h"

#include <algorithm>
#include <cmath>

#include "geometry.h"

namespace ks::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;

const Color kDropOff{40, 40, 48, 255};
const Color kFloor{228, 224, 214, 255};
const Color kFloorEdge{150, 140, 120, 255};
const Color kHole{20, 20, 24, 255};
const Color kObstacle{120, 90, 60, 255};
const Color kMovable{170, 130, 70, 255};
const Color kOutline{60, 45, 30, 255};
const Color kGoal{60, 180, 90, 70};
const Color kGoalEdge{40, 140, 70, 255};
const Color kStart{50, 90, 200, 255};
const Color kRobot{70, 70, 78, 255};
const Color kRobotEdge{20, 20, 24, 255};
const Color kBumper{110, 110, 120, 255};
const Color kLit{240, 80, 40, 255};
const Color kSensor{80, 200, 255, 255};

Polygon transformed(const Polygon &local, Vec2 c, double yaw)
{
    const double cs = std::cos(yaw), sn = std::sin(yaw);
    Polygon out;
    out.reserve(local.size());
    for (const Vec2 &p : local)
        out.push_back({c.x + cs * p.x - sn * p.y, c.y + sn * p.x + cs * p.y});
    return out;
}

/** A ring sector from angle a0 to a1 (radians, world), between radii r0 and r1. */
Polygon ringSector(Vec2 c, double r0, double r1, double a0, double a1)
{
    Polygon p;
    const int n = 8;
    for (int i = 0; i <= n; ++i) {
        const double a = a0 + (a1 - a0) * i / n;
        p.push_back({c.x + r1 * std::cos(a), c.y + r1 * std::sin(a)});
    }
    for (int i = n; i >= 0; --i) {
        const double a = a0 + (a1 - a0) * i / n;
        p.push_back({c.x + r0 * std::cos(a), c.y + r0 * std::sin(a)});
    }
    return p;
}

void extend(geom::Box &b, const Polygon &p)
{
    for (const Vec2 &v : p) {
        b.minX = std::min(b.minX, v.x);
        b.minY = std::min(b.minY, v.y);
        b.maxX = std::max(b.maxX, v.x);
        b.maxY = std::max(b.maxY, v.y);
    }
}

} // namespace

void drawWorld(const WorldDef &world, DebugDraw &draw)
{
    // Extent of everything, so the drop-off background (or an unbounded floor) covers it.
    geom::Box box{world.start.x_m - 1, world.start.y_m - 1, world.start.x_m + 1, world.start.y_m + 1};
    for (const Polygon &f : world.floors)
        extend(box, f);
    for (const RampDef &r : world.ramps)
        extend(box, r.outline);
    for (const ObstacleDef &o : world.obstacles)
        extend(box, {{o.center.x - 1, o.center.y - 1}, {o.center.x + 1, o.center.y + 1}});
    const double m = 1.0;
    const Polygon extent{{box.minX - m, box.minY - m}, {box.maxX + m, box.minY - m},
                         {box.maxX + m, box.maxY + m}, {box.minX - m, box.maxY + m}};
    if (world.floors.empty()) {
        draw.polygon(extent, kFloor, kFloor, DrawRole::Floor);
    } else {
        draw.polygon(extent, kDropOff, kDropOff, DrawRole::DropOff);
        for (const Polygon &f : world.floors)
            draw.polygon(f, kFloor, kFloorEdge, DrawRole::Floor);
    }
    for (const RampDef &r : world.ramps) {
        // Steeper and higher ramps are darker; an arrow points uphill.
        const double shade = std::clamp(r.slope_deg / 15.0 + r.baseHeight_m, 0.0, 1.0);
        const auto c = static_cast<uint8_t>(210 - 90 * shade);
        draw.polygon(r.outline, Color{c, static_cast<uint8_t>(c - 10), static_cast<uint8_t>(c + 20), 255},
                     kFloorEdge, DrawRole::Ramp);
        if (r.slope_deg > 0) {
            Vec2 mid{0, 0};
            for (const Vec2 &v : r.outline)
                mid = {mid.x + v.x / r.outline.size(), mid.y + v.y / r.outline.size()};
            const Vec2 tip{mid.x + 0.3 * std::cos(r.direction_rad), mid.y + 0.3 * std::sin(r.direction_rad)};
            draw.segment(mid, tip, kFloorEdge, 0.02, DrawRole::Ramp);
        }
    }
    for (const HoleDef &h : world.holes)
        draw.polygon(h.outline, kHole, kHole, DrawRole::Hole);
    if (world.goal)
        draw.polygon(world.goal->outline, kGoal, kGoalEdge, DrawRole::Goal);
    for (const ObstacleDef &o : world.obstacles) {
        const Color fill = o.movable ? kMovable : kObstacle;
        if (o.kind == ShapeKind::Circle) {
            draw.circle(o.center, o.radius_m, fill, kOutline, DrawRole::Obstacle);
        } else if (o.kind == ShapeKind::Box) {
            const double w = o.size.x / 2, d = o.size.y / 2;
            draw.polygon(transformed({{-w, -d}, {w, -d}, {w, d}, {-w, d}}, o.center, o.yaw_rad), fill,
                         kOutline, DrawRole::Obstacle);
        } else {
            draw.polygon(transformed(o.points, o.center, o.yaw_rad), fill, kOutline, DrawRole::Obstacle);
        }
        if (!o.name.empty())
            draw.text(o.center, o.name, kOutline, DrawRole::Label);
    }
    const Vec2 s{world.start.x_m, world.start.y_m};
    draw.circle(s, 0.05, kStart, kStart, DrawRole::StartPose);
    const Vec2 tip{s.x + 0.4 * std::cos(world.start.yaw_rad), s.y + 0.4 * std::sin(world.start.yaw_rad)};
    draw.segment(s, tip, kStart, 0.015, DrawRole::GroundOrientation);
}

void drawRobot(const RobotParams &p, const TraceRow &row, DebugDraw &draw)
{
    const Vec2 c{row.pose.x_m, row.pose.y_m};
    const double yaw = row.pose.yaw_rad;
    const double r = p.bodyRadius_m;
    auto at = [&](double bx, double by) {
        return Vec2{c.x + std::cos(yaw) * bx - std::sin(yaw) * by, c.y + std::sin(yaw) * bx + std::cos(yaw) * by};
    };
    draw.circle(c, r, kRobot, kRobotEdge, DrawRole::Robot);
    draw.segment(c, at(r * 0.9, 0.0), Color{255, 255, 255, 255}, 0.012, DrawRole::RobotHeading);

    const auto &b = row.sensors.bumps_wheelDrops;
    const double d = kPi / 180.0;
    struct Sector { double a0, a1; bool lit; };
    for (const Sector &sec : {Sector{30 * d, 90 * d, b.bumpLeft}, Sector{-30 * d, 30 * d, b.bumpCenter},
                              Sector{-90 * d, -30 * d, b.bumpRight}}) {
        draw.polygon(ringSector(c, r, r + 0.015, yaw + sec.a0 + 0.02, yaw + sec.a1 - 0.02),
                     sec.lit ? kLit : kBumper, sec.lit ? kLit : kBumper,
                     sec.lit ? DrawRole::BumperPressed : DrawRole::Bumper);
    }
    struct Cliff { double x, y; bool on; };
    for (const Cliff &cl : {Cliff{p.cliffLeftX_m, p.cliffLeftY_m, row.sensors.cliffLeft},
                            Cliff{p.cliffCenterX_m, p.cliffCenterY_m, row.sensors.cliffCenter},
                            Cliff{p.cliffRightX_m, p.cliffRightY_m, row.sensors.cliffRight}}) {
        draw.point(at(cl.x, cl.y), cl.on ? 9.0 : 6.0, cl.on ? kLit : kSensor,
                   cl.on ? DrawRole::CliffSensorTriggered : DrawRole::CliffSensor);
    }
    struct Wheel { double y; bool dropped; };
    for (const Wheel &wh : {Wheel{p.wheelBase_m / 2, b.wheeldropLeft}, Wheel{-p.wheelBase_m / 2, b.wheeldropRight}}) {
        const double hl = p.wheelRadius_m, hw = 0.0105;
        Polygon tyre{at(-hl, wh.y - hw), at(hl, wh.y - hw), at(hl, wh.y + hw), at(-hl, wh.y + hw)};
        draw.polygon(tyre, wh.dropped ? kLit : Color{30, 30, 30, 255}, kRobotEdge,
                     wh.dropped ? DrawRole::WheelDrop : DrawRole::Robot);
    }
}

} // namespace ks::sim
