// ks/sim/debug_draw.h - the drawing interface sim owns; the GUI implements it with QPainter, tests record.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ks/sim/world.h"

namespace ks::sim {

/** RGBA colour, 0..255. */
struct Color {
    uint8_t r = 0, g = 0, b = 0, a = 255;
};

/** What a draw call depicts, so a sink can style or hit-test it. */
enum class DrawRole { Floor, DropOff, Hole, Ramp, Obstacle, Goal, Robot, RobotHeading, Bumper,
                      BumperPressed, CliffSensor, CliffSensorTriggered, WheelDrop, Trail, StartPose,
                      GroundOrientation, Label };

/** Sink for world drawing. World coordinates (m, y up); the sink maps to the screen. */
class DebugDraw {
public:
    virtual ~DebugDraw() = default;
    virtual void polygon(const Polygon &points, Color fill, Color outline, DrawRole role) = 0;
    virtual void circle(Vec2 center, double radius_m, Color fill, Color outline, DrawRole role) = 0;
    virtual void segment(Vec2 a, Vec2 b, Color color, double width_m, DrawRole role) = 0;
    virtual void point(Vec2 p, double size_px, Color color, DrawRole role) = 0;
    virtual void text(Vec2 p, const std::string &text, Color color, DrawRole role) = 0;
};

/** Draws a world (floors, drop-offs, holes, ramps shaded by slope, obstacles, goal, start pose). */
void drawWorld(const WorldDef &world, DebugDraw &draw);

/** Draws the robot at a trace row: body, heading, bumper sectors (lit when pressed), cliff sensors, drops. */
void drawRobot(const RobotParams &params, const TraceRow &row, DebugDraw &draw);

} // namespace ks::sim
