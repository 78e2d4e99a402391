// test_world.cpp - world files: loader errors name file, line and field; bundled worlds; round trip.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "ks/sim/debug_draw.h"
#include "ks/sim/world.h"
#include "sim_test_util.h"

using namespace ks::sim;

namespace {

/** Parses text expected to fail; returns the first diagnostic. */
Diagnostic firstError(const std::string &text, const std::string &file = "worlds/x.json")
{
    Diagnostics d;
    const auto w = parseWorld(text, file, d);
    EXPECT_FALSE(w.has_value()) << "should be rejected:\n" << text;
    EXPECT_FALSE(d.empty());
    return d.empty() ? Diagnostic{} : d.front();
}

const char *kMinimal = R"({
  "version": 1,
  "start": {"x": 0, "y": 0}
})";

} // namespace

TEST(WorldLoader, MinimalWorldLoadsWithDefaults)
{
    Diagnostics d;
    const auto w = parseWorld(kMinimal, "worlds/minimal.json", d);
    ASSERT_TRUE(w.has_value()) << (d.empty() ? "" : d[0].format());
    EXPECT_EQ(w->name, "minimal") << "the name defaults to the file stem";
    EXPECT_TRUE(w->floors.empty()) << "no floors means an infinite floor";
    EXPECT_EQ(w->robot.wheelBase_m, RobotParams{}.wheelBase_m);
}

TEST(WorldLoader, SyntaxErrorNamesFileLineAndColumn)
{
    const Diagnostic e = firstError("{\n  \"version\": 1,\n  \"start\": {\"x\": 0 \"y\": 0}\n}");
    EXPECT_EQ(e.file, "worlds/x.json");
    EXPECT_EQ(e.line, 3);
    EXPECT_EQ(e.column, 20);
    EXPECT_NE(e.message.find("invalid JSON"), std::string::npos) << e.format();
    EXPECT_EQ(e.format().rfind("worlds/x.json:3:20: error: ", 0), 0u) << e.format();
}

TEST(WorldLoader, WrongTypeNamesTheField)
{
    const Diagnostic e = firstError(R"({
  "version": 1,
  "start": {"x": 0, "y": 0},
  "obstacles": [
    {"shape": "box", "center": [1, 1], "size": [0.1, 0.1]},
    {"shape": "box", "center": [2, 1], "size": [0.1, 0.1]},
    {"shape": "box", "center": [3, 1], "size": "big"}
  ]
})");
    EXPECT_EQ(e.line, 7);
    EXPECT_EQ(e.column, 48);
    EXPECT_EQ(e.field, "obstacles[2].size");
    EXPECT_EQ(e.format(), "worlds/x.json:7:48: error: obstacles[2].size must be two positive numbers "
                          "[width, depth] (m) [obstacles[2].size]");
}

TEST(WorldLoader, UnknownKeyGetsAHintWithTheNearestKey)
{
    const Diagnostic e = firstError(R"({
  "version": 1,
  "start": {"x": 0, "y": 0},
  "obstacels": []
})");
    EXPECT_EQ(e.line, 4);
    EXPECT_EQ(e.column, 3);
    EXPECT_EQ(e.field, "obstacels");
    EXPECT_NE(e.message.find("unknown key"), std::string::npos);
    EXPECT_EQ(e.hint, "did you mean \"obstacles\"?");

    const Diagnostic r = firstError(R"({"version": 1, "start": {"x": 0, "y": 0}, "robot": {"wheelbase_m": 0.2}})");
    EXPECT_EQ(r.field, "robot.wheelbase_m");
    EXPECT_EQ(r.hint, "did you mean \"wheelBase_m\"?");
}

TEST(WorldLoader, MissingRequiredFieldIsReportedAtItsObject)
{
    const Diagnostic e = firstError(R"({
  "version": 1,
  "start": {"x": 0, "y": 0},
  "obstacles": [
    {"shape": "circle", "center": [1, 1]}
  ]
})");
    EXPECT_EQ(e.line, 5);
    EXPECT_EQ(e.column, 5);
    EXPECT_EQ(e.field, "obstacles[0].radius");
    EXPECT_NE(e.message.find("missing required field \"radius\""), std::string::npos) << e.format();

    const Diagnostic v = firstError(R"({"start": {"x": 0, "y": 0}})");
    EXPECT_EQ(v.field, "version");
}

TEST(WorldLoader, BadPolygonsAreRejectedWithTheReason)
{
    const Diagnostic cross = firstError(R"({
  "version": 1,
  "start": {"x": 0, "y": 0},
  "floors": [
    {"points": [[0, 0], [2, 2], [2, 0], [0, 2]]}
  ]
})");
    EXPECT_EQ(cross.line, 5);
    EXPECT_EQ(cross.field, "floors[0].points");
    EXPECT_NE(cross.message.find("crosses itself"), std::string::npos) << cross.format();

    const Diagnostic few = firstError(R"({"version": 1, "start": {"x": 0, "y": 0},
  "holes": [{"points": [[0, 0], [1, 0]]}]})");
    EXPECT_NE(few.message.find("at least 3 points"), std::string::npos) << few.format();
    EXPECT_EQ(few.line, 2);

    const Diagnostic flat = firstError(R"({"version": 1, "start": {"x": 0, "y": 0},
  "ramps": [{"points": [[0, 0], [1, 0], [2, 0]], "slope_deg": 5}]})");
    EXPECT_NE(flat.message.find("no area"), std::string::npos) << flat.format();

    const Diagnostic concave = firstError(R"({"version": 1, "start": {"x": 0, "y": 0},
  "obstacles": [{"shape": "polygon", "center": [0, 0],
                 "points": [[0, 0], [2, 0], [1, 0.5], [2, 2], [0, 2]]}]})");
    EXPECT_NE(concave.message.find("convex"), std::string::npos) << concave.format();
}

TEST(WorldLoader, OtherSemanticErrors)
{
    EXPECT_NE(firstError(R"({"version": 2, "start": {"x": 0, "y": 0}})").message.find("newer"),
              std::string::npos);
    EXPECT_EQ(firstError(R"({"version": 1, "start": {"x": 0, "y": 0},
      "obstacles": [{"shape": "box", "center": [0, 0], "size": [1, 1], "mass": 3}]})").field,
              "obstacles[0].mass");
    EXPECT_EQ(firstError(R"({"version": 1, "start": {"x": 0, "y": 0},
      "obstacles": [{"shape": "boxx", "center": [0, 0], "size": [1, 1]}]})").hint,
              "did you mean \"box\"?");
    EXPECT_EQ(firstError(R"({"version": 1, "start": {"x": 0, "y": 0},
      "presses": [{"button": "B0", "at": -1}]})").field, "presses[0].at");
    EXPECT_EQ(firstError(R"({"version": 1, "start": {"x": 0, "y": 0}, "robot": {"mass_kg": 0}})").field,
              "robot.mass_kg");
    EXPECT_EQ(firstError("[1, 2]").message, "the document must be an object, not an array");
}

TEST(WorldLoader, StartOffTheFloorOrInsideAnObstacleIsAWarning)
{
    Diagnostics d;
    const auto w = parseWorld(R"({
  "version": 1,
  "start": {"x": 5, "y": 0},
  "floors": [{"center": [0, 0], "size": [4, 4]}],
  "obstacles": [{"name": "post", "shape": "circle", "center": [5.1, 0], "radius": 0.05}]
})", "w.json", d);
    ASSERT_TRUE(w.has_value()) << "warnings do not reject a world";
    ASSERT_EQ(d.size(), 2u);
    EXPECT_EQ(d[0].severity, Severity::Warning);
    EXPECT_EQ(d[0].line, 3);
    EXPECT_EQ(d[0].field, "start");
    EXPECT_NE(d[0].message.find("off the floor"), std::string::npos) << d[0].format();
    EXPECT_NE(d[1].message.find("overlapping obstacles[0] (\"post\")"), std::string::npos) << d[1].format();
}

TEST(WorldLoader, MissingFileIsADiagnosticNotACrash)
{
    Diagnostics d;
    EXPECT_FALSE(loadWorld("/nonexistent/w.json", d).has_value());
    ASSERT_EQ(d.size(), 1u);
    EXPECT_EQ(d[0].file, "/nonexistent/w.json");
    Diagnostics d2;
    EXPECT_FALSE(resolveWorld("obstacle-frnt", d2).has_value());
    ASSERT_EQ(d2.size(), 1u);
    EXPECT_NE(d2[0].hint.find("obstacle-front"), std::string::npos) << d2[0].format();
}

TEST(BundledWorlds, EveryOneLoadsAndRoundTrips)
{
    const std::vector<WorldEntry> worlds = bundledWorlds();
    const std::vector<std::string> expected = {
        "angled-edge", "corner", "empty", "hill", "obstacle-course", "obstacle-east-right",
        "obstacle-front", "obstacle-left", "obstacle-right", "obstacle-south-left",
        "obstacle-south-right", "ramp", "short-obstacle-front", "short-obstacle-left",
        "short-obstacle-right", "table-edge", "two-obstacles", "wheel-drop-hole"};
    std::vector<std::string> names;
    for (const WorldEntry &e : worlds)
        names.push_back(e.name);
    for (const std::string &n : expected)
        EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << "bundled world " << n << " is missing";
    for (const WorldEntry &e : worlds) {
        Diagnostics d;
        const auto w = loadWorld(e.path, d);
        ASSERT_TRUE(w.has_value()) << e.path << ": " << (d.empty() ? "" : d[0].format());
        EXPECT_TRUE(d.empty()) << e.name << " should load without warnings: " << d[0].format();
        EXPECT_EQ(w->name, e.name) << "a world's name should be its file stem";
        EXPECT_FALSE(e.title.empty()) << e.name << " needs a title for 'list worlds'";
        const std::string once = worldToJson(*w);
        Diagnostics d2;
        const auto again = parseWorld(once, e.name + " (written)", d2);
        ASSERT_TRUE(again.has_value()) << once << (d2.empty() ? "" : d2[0].format());
        EXPECT_EQ(worldToJson(*again), once) << e.name << ": writing, reading, writing should be stable";
        EXPECT_EQ(again->obstacles.size(), w->obstacles.size());
        EXPECT_NEAR(again->start.yaw_rad, w->start.yaw_rad, 1e-12);
        // The robot starts on the floor in every bundled world.
        ks::sim::test::g_command = {0, 0};
        Simulation sim(*w, SimConfig{}, ks::sim::test::constantController);
        const TraceRow &r = sim.tick();
        EXPECT_FALSE(r.events & (kEventCliff | kEventFell | kEventBump | kEventWheelDrop))
            << e.name << ": the robot should start on clear floor";
    }
}

TEST(BundledWorlds, CourseObstacleWorldsKeepTheCourseGeometry)
{
    Diagnostics d;
    const auto front = resolveWorld("obstacle-front", d);
    ASSERT_TRUE(front.has_value());
    EXPECT_NEAR(front->start.yaw_rad, ks::sim::test::kPi / 2, 1e-12)
        << "course yaw 0 faces +y: the wall at (5, 3) is straight ahead";
    ASSERT_EQ(front->obstacles.size(), 1u);
    EXPECT_EQ(front->obstacles[0].center.y, 3.0);
    EXPECT_TRUE(front->goal.has_value()) << "obstacle worlds have a goal beyond the wall";
    ks::sim::test::g_command = {150, 150};
    const auto rows = ks::sim::test::driveFor(*front, {150, 150}, 6.0);
    const TraceRow *hit = ks::sim::test::firstWhere(rows, [](const TraceRow &r) {
        return r.sensors.bumps_wheelDrops.bumpCenter;
    });
    EXPECT_NE(hit, nullptr) << "driving straight in 'obstacle-front' should hit the wall with the centre bumper";
}

TEST(WorldWriter, OutputIsDeterministicAndComplete)
{
    WorldDef w = ks::sim::test::openWorld();
    w.name = "t";
    w.title = "T";
    ObstacleDef o = ks::sim::test::box(1, 2, 0.3, 0.4, true);
    o.mass_kg = 3;
    w.obstacles.push_back(o);
    w.robot.wheelBase_m = 0.25;
    w.presses.push_back({1, 2.0, 0.5});
    w.goal = GoalDef{ks::sim::test::rect(3, 3, 1, 1), 20};
    const std::string a = worldToJson(w);
    EXPECT_EQ(a, worldToJson(w));
    EXPECT_NE(a.find("\"wheelBase_m\": 0.25"), std::string::npos) << a;
    EXPECT_EQ(a.find("wheelRadius_m"), std::string::npos) << "only overridden robot fields are written";
    Diagnostics d;
    const auto back = parseWorld(a, "t.json", d);
    ASSERT_TRUE(back.has_value()) << (d.empty() ? "" : d[0].format());
    EXPECT_EQ(back->robot.wheelBase_m, 0.25);
    EXPECT_TRUE(back->obstacles[0].movable);
    EXPECT_EQ(back->obstacles[0].mass_kg, 3);
    EXPECT_EQ(back->presses[0].button, 1);
    EXPECT_EQ(back->goal->within_s, 20);
}

TEST(WorldDocs, TheExampleInDocsWorldsMdLoads)
{
    std::ifstream in(std::string(KS_TEST_SOURCE_DIR) + "/docs/worlds.md");
    ASSERT_TRUE(in) << "docs/worlds.md should exist";
    std::stringstream buf;
    buf << in.rdbuf();
    const std::string doc = buf.str();
    const size_t start = doc.find("```json\n");
    ASSERT_NE(start, std::string::npos) << "docs/worlds.md should have a JSON example";
    const size_t end = doc.find("```", start + 8);
    const std::string example = doc.substr(start + 8, end - start - 8);
    Diagnostics d;
    const auto w = parseWorld(example, "docs/worlds.md example", d);
    ASSERT_TRUE(w.has_value()) << (d.empty() ? "" : d[0].format());
    EXPECT_EQ(w->obstacles.size(), 4u);
    EXPECT_EQ(w->holes.size(), 1u);
    EXPECT_EQ(w->ramps.size(), 1u);
    EXPECT_TRUE(w->goal.has_value());
    EXPECT_EQ(w->robot.mountTiltX_deg, 2.0);
}
