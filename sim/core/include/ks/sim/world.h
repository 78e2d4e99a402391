// ks/sim/world.h - world definitions (SI units, versioned JSON) and their loader.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ks/sim/diagnostic.h"
#include "ks/sim/robot_params.h"
#include "ks/sim/trace.h"

namespace ks::sim {

struct Vec2 {
    double x = 0.0;
    double y = 0.0;
};

/** A simple polygon, counter-clockwise, metres. */
using Polygon = std::vector<Vec2>;

// GCC's -Wshadow flags the scoped enumerator below against the Polygon alias (a false positive).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#endif
/** Obstacle outline kind. */
enum class ShapeKind { Box, Circle, Polygon };
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

/** An obstacle the bumpers can hit. */
struct ObstacleDef {
    std::string name;                 ///< optional, shown in reports ("wall")
    ShapeKind kind = ShapeKind::Box;
    Vec2 center;                      ///< m
    double yaw_rad = 0.0;
    Vec2 size{0.1, 0.1};              ///< box: full width (x) and depth (y), m
    double radius_m = 0.1;            ///< circle
    Polygon points;                   ///< polygon, relative to center
    bool movable = false;             ///< dynamic body that the robot can push
    double mass_kg = 5.0;             ///< when movable
    double height_m = 0.2;            ///< for drawing; anything counts for the bumper
};

/** A hole in the floor: wheels over it drop; the robot's centre over it falls. */
struct HoleDef {
    std::string name;
    Polygon outline;                  ///< absolute, m
};

/** A sloped or raised region. The floor height inside is z0 + slope along `direction`. */
struct RampDef {
    std::string name;
    Polygon outline;                  ///< absolute, m
    double slope_deg = 0.0;           ///< rise angle; 0 = plateau
    double direction_rad = 0.0;       ///< world direction of "uphill"
    double baseHeight_m = 0.0;        ///< height at the outline's lowest point (plateau height if slope 0)
};

/** Scripted button action. */
struct PressDef {
    int button = 0;                   ///< 0 = B0 (Play), 1 = B1, 2 = B2
    double at_s = 0.0;
    double hold_s = 0.25;             ///< how long the button stays down
};

/**
 * Parses a command-line press "B0@2.5" or "B0@2.5:0.4" (button B0..B2, time s, hold s). On bad
 * text returns false and sets *error to "--press 'TEXT': expected ..." (options share the form).
 */
bool parsePress(const std::string &text, PressDef &out, std::string *error);

/** A goal region for timeliness monitors. */
struct GoalDef {
    Polygon outline;
    double within_s = 0.0;            ///< time budget from the first Play press; 0 = run duration
};

/** A whole world. Outside every floor region is a drop-off (cliff). */
struct WorldDef {
    int formatVersion = 1;
    std::string name;                 ///< id, e.g. "obstacle-front"
    std::string title;                ///< human title
    std::string description;
    std::vector<Polygon> floors;      ///< union = floor; empty = infinite floor
    std::vector<ObstacleDef> obstacles;
    std::vector<HoleDef> holes;
    std::vector<RampDef> ramps;
    Pose start;
    std::optional<GoalDef> goal;
    std::vector<PressDef> presses;    ///< default scripted presses of this world (may be empty)
    RobotParams robot;                ///< with the world's overrides applied
    std::string sourcePath;           ///< file it was loaded from, if any
};

/** Parses a world from JSON text; on error returns nullopt and appends diagnostics naming file, line, field. */
std::optional<WorldDef> parseWorld(const std::string &jsonText, const std::string &fileName,
                                   Diagnostics &diagnostics);

/** Loads a world file. */
std::optional<WorldDef> loadWorld(const std::string &path, Diagnostics &diagnostics);

/** Serialises deterministically (stable key order, 2-space indent) in the current format version. */
std::string worldToJson(const WorldDef &world);

/** Bundled worlds (one registry; menus, --list worlds and tests iterate over it). */
struct WorldEntry {
    std::string name;   ///< file stem in resources/worlds
    std::string title;
    std::string path;   ///< absolute path
};
std::vector<WorldEntry> bundledWorlds();

/** Resolves a world argument: a bundled name or a path. */
std::optional<WorldDef> resolveWorld(const std::string &nameOrPath, Diagnostics &diagnostics);

/** The folder with bundled resources (env KS_RESOURCES_DIR, else next to the executable, else the source tree). */
std::string resourcesDir();

} // namespace ks::sim
