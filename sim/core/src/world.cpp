// world.cpp - world files: strict schema reading (file:line:field errors), deterministic writing.
//
// Sections: robot parameter table | WorldReader (schema: points, regions, obstacles, holes, ramps,
// presses, robot, root; warnings) | writing helpers | parseWorld / loadWorld / worldToJson /
// resolveWorld.
#include "ks/sim/world.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "geometry.h"
#include "ks/sim/json.h"

namespace fs = std::filesystem;

namespace ks::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kFormatVersion = 1;
constexpr double kMaxCoordinate_m = 1e4;   // Box2D works in float: keep worlds within +-10 km
constexpr double kMaxSize_m = 1e3;

double degToRad(double d) { return d * kPi / 180.0; }
double radToDeg(double r) { return r * 180.0 / kPi; }

using json::ObjectReader;
using json::ReadContext;
using json::Value;

/** The RobotParams fields a world may override, by their C++ names. */
struct DoubleParam {
    const char *name;
    double RobotParams::*field;
    bool mustBePositive;
};
const DoubleParam kDoubleParams[] = {
    {"wheelBase_m", &RobotParams::wheelBase_m, true},
    {"wheelRadius_m", &RobotParams::wheelRadius_m, true},
    {"bodyRadius_m", &RobotParams::bodyRadius_m, true},
    {"mass_kg", &RobotParams::mass_kg, true},
    {"maxWheelSpeed_m_s", &RobotParams::maxWheelSpeed_m_s, true},
    {"wheelAccel_m_s2", &RobotParams::wheelAccel_m_s2, true},
    {"ticksPerMeter", &RobotParams::ticksPerMeter, true},
    {"cliffLeftX_m", &RobotParams::cliffLeftX_m, false},
    {"cliffLeftY_m", &RobotParams::cliffLeftY_m, false},
    {"cliffCenterX_m", &RobotParams::cliffCenterX_m, false},
    {"cliffCenterY_m", &RobotParams::cliffCenterY_m, false},
    {"cliffRightX_m", &RobotParams::cliffRightX_m, false},
    {"cliffRightY_m", &RobotParams::cliffRightY_m, false},
    {"cliffSignalNoise", &RobotParams::cliffSignalNoise, false},
    {"gyroDrift_deg_s", &RobotParams::gyroDrift_deg_s, false},
    {"gyroNoise_deg", &RobotParams::gyroNoise_deg, false},
    {"encoderSlip", &RobotParams::encoderSlip, false},
    {"accelNoise_g", &RobotParams::accelNoise_g, false},
    {"mountTiltX_deg", &RobotParams::mountTiltX_deg, false},
    {"batteryVoltage_V", &RobotParams::batteryVoltage_V, true},
    {"stallCurrent_A", &RobotParams::stallCurrent_A, false},
    {"freeCurrent_A", &RobotParams::freeCurrent_A, false},
    {"overCurrentAfter_s", &RobotParams::overCurrentAfter_s, false},
    {"tractionMu", &RobotParams::tractionMu, true},
    {"droppedWheelTraction", &RobotParams::droppedWheelTraction, false},
    {"cliffDropThreshold_m", &RobotParams::cliffDropThreshold_m, true},
    {"fallHeight_m", &RobotParams::fallHeight_m, true},
};
struct SignalParam {
    const char *name;
    uint16_t RobotParams::*field;
};
const SignalParam kSignalParams[] = {
    {"cliffFloorSignal", &RobotParams::cliffFloorSignal},
    {"cliffDropSignal", &RobotParams::cliffDropSignal},
};
// Noise-like parameters must not be negative.
bool mustBeNonNegative(const std::string &name)
{
    return name == "cliffSignalNoise" || name == "gyroNoise_deg" || name == "encoderSlip" ||
           name == "accelNoise_g" || name == "stallCurrent_A" || name == "freeCurrent_A" ||
           name == "overCurrentAfter_s" || name == "droppedWheelTraction" ||
           name == "gyroDrift_deg_s";
}

/** Reads the world schema; every problem becomes a diagnostic, reading continues where it can. */
class WorldReader {
public:
    WorldReader(ReadContext &ctx) : m_ctx(ctx) {}

    bool vec2(const Value &v, const std::string &path, Vec2 &out)
    {
        if (!v.isArray() || v.items.size() != 2 || !v.items[0].isNumber() || !v.items[1].isNumber()) {
            m_ctx.error(v, path, path + " must be a point [x, y] of two numbers (m)");
            return false;
        }
        out = {v.items[0].number, v.items[1].number};
        if (std::fabs(out.x) > kMaxCoordinate_m || std::fabs(out.y) > kMaxCoordinate_m) {
            m_ctx.error(v, path, path + " is too far out (coordinates must be within +-10000 m)");
            return false;
        }
        return true;
    }

    bool size2(const Value &v, const std::string &path, Vec2 &out)
    {
        if (!v.isArray() || v.items.size() != 2 || !v.items[0].isNumber() ||
            !v.items[1].isNumber() || !(v.items[0].number > 0) || !(v.items[1].number > 0)) {
            m_ctx.error(v, path, path + " must be two positive numbers [width, depth] (m)");
            return false;
        }
        out = {v.items[0].number, v.items[1].number};
        if (out.x > kMaxSize_m || out.y > kMaxSize_m) {
            m_ctx.error(v, path, path + " is too large (at most 1000 m)");
            return false;
        }
        return true;
    }

    /** A number in (0, max]. */
    void bounded(ObjectReader &r, const char *key, double &out, double max, const char *unit)
    {
        double v = out;
        if (!r.positive(key, v))
            return;
        if (v > max) {
            m_ctx.error(*r.get(key, false), r.fieldPath(key),
                        r.fieldPath(key) + " must be at most " + json::formatNumber(max) + " " + unit);
            return;
        }
        out = v;
    }

    /** Polygon from "points" (>= 3 points, simple, non-zero area), normalised to counter-clockwise. */
    bool polygon(const Value &v, const std::string &path, Polygon &out, size_t maxPoints = 0)
    {
        if (!v.isArray()) {
            m_ctx.error(v, path, path + " must be an array of points [[x, y], ...]");
            return false;
        }
        Polygon p;
        bool ok = true;
        for (size_t i = 0; i < v.items.size(); ++i) {
            Vec2 q;
            if (vec2(v.items[i], path + "[" + std::to_string(i) + "]", q))
                p.push_back(q);
            else
                ok = false;
        }
        if (!ok)
            return false;
        if (p.size() < 3) {
            m_ctx.error(v, path, path + " must have at least 3 points (has " +
                                     std::to_string(p.size()) + ")");
            return false;
        }
        if (maxPoints && p.size() > maxPoints) {
            m_ctx.error(v, path, path + " has " + std::to_string(p.size()) + " points; at most " +
                                     std::to_string(maxPoints) + " are allowed here",
                        "split it into several obstacles");
            return false;
        }
        int bad = geom::firstSelfIntersection(p);
        if (bad >= 0) {
            m_ctx.error(v.items[static_cast<size_t>(bad)], path,
                        path + " crosses itself at edge " + std::to_string(bad) + " (from point " +
                            std::to_string(bad) + ")",
                        "list the points in order around the outline");
            return false;
        }
        double area = geom::signedArea(p);
        if (std::fabs(area) < 1e-8) {
            m_ctx.error(v, path, path + " has no area (its points are on one line)");
            return false;
        }
        if (area < 0)
            std::reverse(p.begin(), p.end());
        out = std::move(p);
        return true;
    }

    /** A region: "points", or "center" + "size" (+ "yaw_deg") for a rectangle. */
    bool region(ObjectReader &r, Polygon &out)
    {
        const Value *points = r.get("points", false);
        const Value *center = r.get("center", false);
        const Value *size = r.get("size", false);
        double yaw_deg = 0.0;
        r.number("yaw_deg", yaw_deg);
        if (points) {
            if (center || size) {
                m_ctx.error(*points, r.fieldPath("points"),
                            "give either \"points\" or \"center\" + \"size\", not both");
                return false;
            }
            return polygon(*points, r.fieldPath("points"), out);
        }
        if (!center || !size) {
            const Value *at = center ? center : size;
            m_ctx.error(at ? *at : objectOf(r), r.fieldPath("points"),
                        "missing required field \"points\"" +
                            (r.path().empty() ? std::string() : " in " + r.path()),
                        "give \"points\": [[x, y], ...] or a rectangle's \"center\" and \"size\"");
            return false;
        }
        Vec2 c, s;
        const bool centerOk = vec2(*center, r.fieldPath("center"), c);
        const bool sizeOk = size2(*size, r.fieldPath("size"), s);   // report both problems
        if (!centerOk || !sizeOk)
            return false;
        out = rectangle(c, s, degToRad(yaw_deg));
        return true;
    }

    static Polygon rectangle(Vec2 c, Vec2 s, double yaw)
    {
        const double cs = std::cos(yaw), sn = std::sin(yaw);
        Polygon p;
        for (Vec2 corner : {Vec2{-s.x / 2, -s.y / 2}, Vec2{s.x / 2, -s.y / 2}, Vec2{s.x / 2, s.y / 2},
                            Vec2{-s.x / 2, s.y / 2}})
            p.push_back({c.x + cs * corner.x - sn * corner.y, c.y + sn * corner.x + cs * corner.y});
        return p;
    }

    /** The object an ObjectReader reads (for errors reported at the object itself). */
    static const Value &objectOf(const ObjectReader &r) { return r.object(); }

    template <typename Fn>
    void array(ObjectReader &r, const char *key, Fn &&each)
    {
        const Value *v = r.get(key, false);
        if (!v)
            return;
        if (!v->isArray()) {
            m_ctx.error(*v, r.fieldPath(key),
                        r.fieldPath(key) + " must be an array, not " + json::typeName(v->type));
            return;
        }
        for (size_t i = 0; i < v->items.size(); ++i)
            each(v->items[i], r.fieldPath(key) + "[" + std::to_string(i) + "]");
    }

    void obstacle(const Value &v, const std::string &path, WorldDef &w)
    {
        ObjectReader r(v, path, m_ctx);
        if (!r.ok())
            return;
        ObstacleDef o;
        r.string("name", o.name);
        int kind = 0;
        r.choice("shape", {"box", "circle", "polygon"}, kind, true);
        o.kind = static_cast<ShapeKind>(kind);
        if (const Value *c = r.get("center", true))
            vec2(*c, r.fieldPath("center"), o.center);
        double yaw_deg = 0.0;
        if (r.number("yaw_deg", yaw_deg))
            o.yaw_rad = degToRad(yaw_deg);
        const Value *size = r.get("size", o.kind == ShapeKind::Box);
        const Value *radius = r.get("radius", o.kind == ShapeKind::Circle);
        const Value *points = r.get("points", o.kind == ShapeKind::Polygon);
        auto notFor = [&](const Value *val, const char *key) {
            if (val)
                m_ctx.error(*val, r.fieldPath(key),
                            std::string("\"") + key + "\" does not apply to a " +
                                (o.kind == ShapeKind::Box ? "box" : o.kind == ShapeKind::Circle
                                                                        ? "circle"
                                                                        : "polygon"),
                            o.kind == ShapeKind::Box      ? "a box takes \"size\""
                            : o.kind == ShapeKind::Circle ? "a circle takes \"radius\""
                                                          : "a polygon takes \"points\"");
        };
        if (o.kind == ShapeKind::Box) {
            if (size)
                size2(*size, r.fieldPath("size"), o.size);
            notFor(radius, "radius");
            notFor(points, "points");
        } else if (o.kind == ShapeKind::Circle) {
            bounded(r, "radius", o.radius_m, kMaxSize_m, "m");
            notFor(size, "size");
            notFor(points, "points");
        } else {
            if (points && polygon(*points, r.fieldPath("points"), o.points, 8) &&
                !geom::isConvex(o.points))
                m_ctx.error(*points, r.fieldPath("points"),
                            r.fieldPath("points") + " must be convex",
                            "split a concave obstacle into several convex ones");
            notFor(size, "size");
            notFor(radius, "radius");
        }
        r.boolean("movable", o.movable);
        if (const Value *mass = r.get("mass", false)) {
            if (!o.movable)
                m_ctx.error(*mass, r.fieldPath("mass"), "\"mass\" applies only to a movable obstacle",
                            "add \"movable\": true or remove \"mass\"");
        }
        bounded(r, "mass", o.mass_kg, 1e4, "kg");
        bounded(r, "height", o.height_m, kMaxSize_m, "m");
        r.finish();
        w.obstacles.push_back(std::move(o));
    }

    void hole(const Value &v, const std::string &path, WorldDef &w)
    {
        ObjectReader r(v, path, m_ctx);
        if (!r.ok())
            return;
        HoleDef h;
        r.string("name", h.name);
        region(r, h.outline);
        r.finish();
        w.holes.push_back(std::move(h));
    }

    void ramp(const Value &v, const std::string &path, WorldDef &w)
    {
        ObjectReader r(v, path, m_ctx);
        if (!r.ok())
            return;
        RampDef d;
        r.string("name", d.name);
        region(r, d.outline);
        if (r.number("slope_deg", d.slope_deg, true) && (d.slope_deg < 0 || d.slope_deg > 30)) {
            m_ctx.error(*r.get("slope_deg", false), r.fieldPath("slope_deg"),
                        r.fieldPath("slope_deg") + " must be from 0 to 30 degrees");
        }
        double uphill_deg = 0.0;
        if (r.number("uphill_deg", uphill_deg))
            d.direction_rad = degToRad(uphill_deg);
        if (r.nonNegative("base_height", d.baseHeight_m) && d.baseHeight_m > kMaxSize_m) {
            m_ctx.error(*r.get("base_height", false), r.fieldPath("base_height"),
                        r.fieldPath("base_height") + " must be at most 1000 m");
        }
        r.finish();
        w.ramps.push_back(std::move(d));
    }

    void press(const Value &v, const std::string &path, WorldDef &w)
    {
        ObjectReader r(v, path, m_ctx);
        if (!r.ok())
            return;
        PressDef p;
        int button = 0;
        r.choice("button", {"B0", "B1", "B2"}, button, true);
        p.button = button;
        r.nonNegative("at", p.at_s, true);
        r.positive("hold", p.hold_s);
        if (p.at_s > 1e6)
            m_ctx.error(*r.get("at", false), r.fieldPath("at"), r.fieldPath("at") + " must be at most 1e6 s");
        r.finish();
        w.presses.push_back(p);
    }

    void robot(const Value &v, const std::string &path, WorldDef &w)
    {
        ObjectReader r(v, path, m_ctx);
        if (!r.ok())
            return;
        for (const DoubleParam &p : kDoubleParams) {
            double value = 0.0;
            if (!r.number(p.name, value))
                continue;
            const Value *at = r.get(p.name, false);
            if (p.mustBePositive && !(value > 0)) {
                m_ctx.error(*at, r.fieldPath(p.name), r.fieldPath(p.name) + " must be greater than 0");
                continue;
            }
            if (std::fabs(value) > 1e6) {
                m_ctx.error(*at, r.fieldPath(p.name), r.fieldPath(p.name) + " is out of range (|value| <= 1e6)");
                continue;
            }
            if (mustBeNonNegative(p.name) && value < 0) {
                m_ctx.error(*at, r.fieldPath(p.name), r.fieldPath(p.name) + " must not be negative");
                continue;
            }
            w.robot.*p.field = value;
        }
        for (const SignalParam &p : kSignalParams) {
            int64_t value = 0;
            if (r.integer(p.name, value, 0, 4095))
                w.robot.*p.field = static_cast<uint16_t>(value);
        }
        r.finish();
        if (w.robot.bodyRadius_m < w.robot.wheelBase_m / 2)
            m_ctx.error(v, path, "robot.bodyRadius_m must be at least half of robot.wheelBase_m");
    }

    void read(const Value &root, WorldDef &w)
    {
        ObjectReader r(root, "", m_ctx);
        if (!r.ok())
            return;
        int64_t version = 0;
        if (const Value *v = r.get("version", true)) {
            if (v->isNumber() && v->number > kFormatVersion && v->number == std::floor(v->number)) {
                m_ctx.error(*v, "version",
                            "world format version " + json::formatNumber(v->number) +
                                " is newer than this Kobuki Studio reads (" +
                                std::to_string(kFormatVersion) + ")",
                            "update Kobuki Studio");
            } else if (r.integer("version", version, 1, kFormatVersion)) {
                w.formatVersion = static_cast<int>(version);
            }
        }
        r.string("name", w.name);
        r.string("title", w.title);
        r.string("description", w.description);
        if (const Value *s = r.get("start", true)) {
            m_start = s;
            ObjectReader sr(*s, "start", m_ctx);
            for (auto [key, field] : {std::pair{"x", &w.start.x_m}, std::pair{"y", &w.start.y_m}}) {
                if (sr.number(key, *field, true) && std::fabs(*field) > kMaxCoordinate_m)
                    m_ctx.error(*sr.get(key, false), sr.fieldPath(key),
                                sr.fieldPath(key) + " must be within +-10000 m");
            }
            double yaw_deg = 0.0;
            if (sr.number("yaw_deg", yaw_deg))
                w.start.yaw_rad = degToRad(yaw_deg);
            sr.finish();
        }
        array(r, "floors", [&](const Value &v, const std::string &path) {
            ObjectReader fr(v, path, m_ctx);
            if (!fr.ok())
                return;
            Polygon p;
            if (region(fr, p))
                w.floors.push_back(std::move(p));
            fr.finish();
        });
        array(r, "obstacles", [&](const Value &v, const std::string &path) { obstacle(v, path, w); });
        array(r, "holes", [&](const Value &v, const std::string &path) { hole(v, path, w); });
        array(r, "ramps", [&](const Value &v, const std::string &path) { ramp(v, path, w); });
        array(r, "presses", [&](const Value &v, const std::string &path) { press(v, path, w); });
        if (const Value *g = r.get("goal", false)) {
            ObjectReader gr(*g, "goal", m_ctx);
            if (gr.ok()) {
                GoalDef goal;
                region(gr, goal.outline);
                gr.nonNegative("within", goal.within_s);
                gr.finish();
                w.goal = std::move(goal);
            }
        }
        if (const Value *rb = r.get("robot", false))
            robot(*rb, "robot", w);
        r.finish();
    }

    /** Warnings about a world that loads but will not behave as its author expects. */
    void check(const WorldDef &w)
    {
        if (!m_start)
            return;
        const Vec2 s{w.start.x_m, w.start.y_m};
        const double r = w.robot.bodyRadius_m;
        auto warn = [&](const std::string &message, const std::string &hint) {
            m_ctx.diagnostics->push_back(
                {Severity::Warning, m_ctx.file, m_start->line, m_start->column, "start", message, hint});
        };
        bool onFloor = w.floors.empty();
        for (const Polygon &f : w.floors)
            onFloor = onFloor || geom::contains(f, s);
        for (const RampDef &rd : w.ramps)
            onFloor = onFloor || geom::contains(rd.outline, s);
        for (const HoleDef &h : w.holes)
            onFloor = onFloor && !geom::contains(h.outline, s);
        if (!onFloor)
            warn("the robot starts off the floor (it falls at once)", "move start onto a floor region");
        for (size_t i = 0; i < w.obstacles.size(); ++i) {
            const ObstacleDef &o = w.obstacles[i];
            // Distance from the start to the obstacle, in the obstacle's frame (boxes exactly,
            // polygons by their bounding box).
            const double c = std::cos(-o.yaw_rad), sn = std::sin(-o.yaw_rad);
            const double lx = c * (s.x - o.center.x) - sn * (s.y - o.center.y);
            const double ly = sn * (s.x - o.center.x) + c * (s.y - o.center.y);
            double d = 0.0;
            if (o.kind == ShapeKind::Circle) {
                d = std::hypot(lx, ly) - o.radius_m;
            } else {
                geom::Box b = o.kind == ShapeKind::Box
                                  ? geom::Box{-o.size.x / 2, -o.size.y / 2, o.size.x / 2, o.size.y / 2}
                                  : geom::bounds(o.points);
                const double dx = std::max({b.minX - lx, 0.0, lx - b.maxX});
                const double dy = std::max({b.minY - ly, 0.0, ly - b.maxY});
                d = std::hypot(dx, dy);
            }
            if (d < r)
                warn("the robot starts overlapping obstacles[" + std::to_string(i) + "]" +
                         (o.name.empty() ? std::string() : " (\"" + o.name + "\")"),
                     "move start at least " + json::formatNumber(r) + " m away from it");
        }
    }

private:
    ReadContext &m_ctx;
    const Value *m_start = nullptr;
};

// ---- writing ----

std::string deg(double rad)
{
    // 12 significant digits: degrees survive a deg -> rad -> deg round trip textually.
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.12g", radToDeg(rad));
    std::string s = buf;
    return s == "-0" ? "0" : s;
}

std::string num(double v) { return json::formatNumber(v); }

std::string point(Vec2 p) { return "[" + num(p.x) + ", " + num(p.y) + "]"; }

std::string points(const Polygon &poly)
{
    std::string s = "[";
    for (size_t i = 0; i < poly.size(); ++i)
        s += (i ? ", " : "") + point(poly[i]);
    return s + "]";
}

/** Collects "key": value lines of one object at an indent. */
class ObjectWriter {
public:
    explicit ObjectWriter(int indent) : m_indent(indent) {}
    void add(const std::string &key, const std::string &raw) { m_lines.push_back(json::quote(key) + ": " + raw); }
    std::string str() const
    {
        if (m_lines.empty())
            return "{}";
        std::string pad(static_cast<size_t>(m_indent + 2), ' ');
        std::string s = "{\n";
        for (size_t i = 0; i < m_lines.size(); ++i)
            s += pad + m_lines[i] + (i + 1 < m_lines.size() ? ",\n" : "\n");
        return s + std::string(static_cast<size_t>(m_indent), ' ') + "}";
    }

private:
    int m_indent;
    std::vector<std::string> m_lines;
};

std::string arrayOf(const std::vector<std::string> &objects, int indent)
{
    std::string pad(static_cast<size_t>(indent + 2), ' ');
    std::string s = "[\n";
    for (size_t i = 0; i < objects.size(); ++i)
        s += pad + objects[i] + (i + 1 < objects.size() ? ",\n" : "\n");
    return s + std::string(static_cast<size_t>(indent), ' ') + "]";
}

} // namespace

std::optional<WorldDef> parseWorld(const std::string &jsonText, const std::string &fileName,
                                   Diagnostics &diagnostics)
{
    json::ParseError perr;
    std::optional<Value> root = json::parse(jsonText, &perr);
    if (!root) {
        diagnostics.push_back({Severity::Error, fileName, perr.line, perr.column, "",
                               "invalid JSON: " + perr.message, ""});
        return std::nullopt;
    }
    ReadContext ctx{fileName, &diagnostics, 0};
    const size_t first = diagnostics.size();
    WorldDef w;
    WorldReader reader(ctx);
    reader.read(*root, w);
    // Report in file order (unknown keys are found only when an object is finished).
    std::stable_sort(diagnostics.begin() + static_cast<std::ptrdiff_t>(first), diagnostics.end(),
                     [](const Diagnostic &a, const Diagnostic &b) {
                         return a.line != b.line ? a.line < b.line : a.column < b.column;
                     });
    if (ctx.errors > 0)
        return std::nullopt;
    reader.check(w);
    if (w.name.empty() && !fileName.empty())
        w.name = fs::path(fileName).stem().string();
    if (w.title.empty())
        w.title = w.name;
    return w;
}

std::optional<WorldDef> loadWorld(const std::string &path, Diagnostics &diagnostics)
{
    std::ifstream in(path, std::ios::binary);
    std::error_code ec;
    if (!in || fs::is_directory(path, ec)) {
        diagnostics.push_back({Severity::Error, path, 0, 0, "", "cannot open the world file",
                               "check the path"});
        return std::nullopt;
    }
    std::stringstream buf;
    buf << in.rdbuf();
    std::optional<WorldDef> w = parseWorld(buf.str(), path, diagnostics);
    if (w)
        w->sourcePath = path;
    return w;
}

std::string worldToJson(const WorldDef &w)
{
    ObjectWriter root(0);
    root.add("version", std::to_string(kFormatVersion));
    root.add("name", json::quote(w.name));
    root.add("title", json::quote(w.title));
    if (!w.description.empty())
        root.add("description", json::quote(w.description));
    {
        ObjectWriter s(2);
        s.add("x", num(w.start.x_m));
        s.add("y", num(w.start.y_m));
        s.add("yaw_deg", deg(w.start.yaw_rad));
        root.add("start", s.str());
    }
    if (!w.floors.empty()) {
        std::vector<std::string> items;
        for (const Polygon &f : w.floors)
            items.push_back("{\"points\": " + points(f) + "}");
        root.add("floors", arrayOf(items, 2));
    }
    if (!w.obstacles.empty()) {
        std::vector<std::string> items;
        for (const ObstacleDef &o : w.obstacles) {
            ObjectWriter ow(4);
            if (!o.name.empty())
                ow.add("name", json::quote(o.name));
            ow.add("shape", o.kind == ShapeKind::Box      ? "\"box\""
                            : o.kind == ShapeKind::Circle ? "\"circle\""
                                                          : "\"polygon\"");
            ow.add("center", point(o.center));
            if (o.yaw_rad != 0.0)
                ow.add("yaw_deg", deg(o.yaw_rad));
            if (o.kind == ShapeKind::Box)
                ow.add("size", point(o.size));
            else if (o.kind == ShapeKind::Circle)
                ow.add("radius", num(o.radius_m));
            else
                ow.add("points", points(o.points));
            if (o.movable) {
                ow.add("movable", "true");
                ow.add("mass", num(o.mass_kg));
            }
            ow.add("height", num(o.height_m));
            items.push_back(ow.str());
        }
        root.add("obstacles", arrayOf(items, 2));
    }
    if (!w.holes.empty()) {
        std::vector<std::string> items;
        for (const HoleDef &h : w.holes) {
            ObjectWriter hw(4);
            if (!h.name.empty())
                hw.add("name", json::quote(h.name));
            hw.add("points", points(h.outline));
            items.push_back(hw.str());
        }
        root.add("holes", arrayOf(items, 2));
    }
    if (!w.ramps.empty()) {
        std::vector<std::string> items;
        for (const RampDef &r : w.ramps) {
            ObjectWriter rw(4);
            if (!r.name.empty())
                rw.add("name", json::quote(r.name));
            rw.add("points", points(r.outline));
            rw.add("slope_deg", num(r.slope_deg));
            rw.add("uphill_deg", deg(r.direction_rad));
            rw.add("base_height", num(r.baseHeight_m));
            items.push_back(rw.str());
        }
        root.add("ramps", arrayOf(items, 2));
    }
    if (w.goal) {
        ObjectWriter gw(2);
        gw.add("points", points(w.goal->outline));
        gw.add("within", num(w.goal->within_s));
        root.add("goal", gw.str());
    }
    if (!w.presses.empty()) {
        std::vector<std::string> items;
        for (const PressDef &p : w.presses)
            items.push_back("{\"button\": \"B" + std::to_string(p.button) + "\", \"at\": " +
                            num(p.at_s) + ", \"hold\": " + num(p.hold_s) + "}");
        root.add("presses", arrayOf(items, 2));
    }
    {
        const RobotParams defaults;
        ObjectWriter rw(2);
        for (const DoubleParam &p : kDoubleParams)
            if (w.robot.*p.field != defaults.*p.field)
                rw.add(p.name, num(w.robot.*p.field));
        for (const SignalParam &p : kSignalParams)
            if (w.robot.*p.field != defaults.*p.field)
                rw.add(p.name, std::to_string(w.robot.*p.field));
        std::string s = rw.str();
        if (s != "{}")
            root.add("robot", s);
    }
    return root.str() + "\n";
}

std::optional<WorldDef> resolveWorld(const std::string &nameOrPath, Diagnostics &diagnostics)
{
    std::error_code ec;
    const bool looksLikePath = nameOrPath.find('/') != std::string::npos ||
                               nameOrPath.find('\\') != std::string::npos ||
                               fs::path(nameOrPath).extension() == ".json";
    if (looksLikePath || fs::is_regular_file(nameOrPath, ec))
        return loadWorld(nameOrPath, diagnostics);
    const fs::path bundled = fs::path(resourcesDir()) / "worlds" / (nameOrPath + ".json");
    if (!nameOrPath.empty() && fs::is_regular_file(bundled, ec))
        return loadWorld(bundled.string(), diagnostics);
    std::vector<std::string> names;
    for (const auto &e : fs::directory_iterator(fs::path(resourcesDir()) / "worlds", ec))
        if (e.path().extension() == ".json")
            names.push_back(e.path().stem().string());
    std::string near = json::nearest(nameOrPath, names);
    diagnostics.push_back({Severity::Error, "", 0, 0, "",
                           "no bundled world named '" + nameOrPath + "' and no such file",
                           near.empty() ? "see 'kobuki-studio list worlds'"
                                        : "did you mean '" + near + "'? (see 'kobuki-studio list worlds')"});
    return std::nullopt;
}

bool parsePress(const std::string &text, PressDef &out, std::string *error)
{
    const auto fail = [&](const std::string &why) {
        if (error)
            *error = "--press '" + text + "': " + why;
        return false;
    };
    if (text.size() < 4 || (text[0] != 'B' && text[0] != 'b') || text[1] < '0' || text[1] > '2' ||
        text[2] != '@')
        return fail("expected B0@SECONDS or B0@SECONDS:HOLD (buttons B0..B2, e.g. B0@1.0)");
    const char *begin = text.c_str() + 3;
    char *end = nullptr;
    const double at = std::strtod(begin, &end);
    if (end == begin || !std::isfinite(at) || at < 0.0)
        return fail("'" + text.substr(3) + "' is not a time in seconds >= 0 (expected B0@SECONDS)");
    double hold = 0.25;
    if (*end == ':') {
        const char *holdText = end + 1;
        hold = std::strtod(holdText, &end);
        if (end == holdText || !std::isfinite(hold) || hold <= 0.0)
            return fail("the hold time after ':' must be seconds > 0 (e.g. B0@1.0:0.5)");
    }
    if (*end)
        return fail("unexpected '" + std::string(end) + "' (expected B0@SECONDS or B0@SECONDS:HOLD)");
    out = PressDef{text[1] - '0', at, hold};
    return true;
}

} // namespace ks::sim
