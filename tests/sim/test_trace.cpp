// test_trace.cpp - CSV trace columns and contents, trace hash sensitivity, drawing calls.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "ks/sim/debug_draw.h"
#include "sim_test_util.h"

using namespace ks::sim;
using namespace ks::sim::test;

namespace {

/** A DebugDraw sink that counts calls by role. */
class RecordingDraw : public DebugDraw {
public:
    std::map<DrawRole, int> count;
    void polygon(const Polygon &, Color, Color, DrawRole role) override { ++count[role]; }
    void circle(Vec2, double, Color, Color, DrawRole role) override { ++count[role]; }
    void segment(Vec2, Vec2, Color, double, DrawRole role) override { ++count[role]; }
    void point(Vec2, double, Color, DrawRole role) override { ++count[role]; }
    void text(Vec2, const std::string &, Color, DrawRole role) override { ++count[role]; }
};

} // namespace

TEST(Trace, CsvHasOneRowPerTickAndEverySensorField)
{
    const auto rows = driveFor(openWorld(), {100, 100}, 1.0);
    const std::string path = std::string(KS_TEST_BINARY_DIR) + "/trace_test.csv";
    std::string error;
    ASSERT_TRUE(writeTraceCsv(path, rows, &error)) << error;
    std::ifstream in(path);
    std::string header, line;
    std::getline(in, header);
    for (const char *col : {"t_s", "x_m", "y_m", "yaw_rad", "bumpLeft", "cliffCenterSignal", "B0",
                            "LeftWheelEncoder", "TimeStamp", "Angle", "AngleRate", "netDistance",
                            "netAngle", "accelX", "leftCmd_mm_s", "baseRadius_mm", "state", "events"})
        EXPECT_NE(header.find(col), std::string::npos) << "the trace should have a column " << col;
    int n = 0;
    std::string last;
    while (std::getline(in, line)) {
        ++n;
        last = line;
    }
    EXPECT_EQ(n, static_cast<int>(rows.size()));
    const size_t commas = static_cast<size_t>(std::count(last.begin(), last.end(), ','));
    EXPECT_EQ(commas + 1, traceCsvColumns().size()) << "every row should have every column";
    EXPECT_FALSE(writeTraceCsv("/nonexistent/dir/t.csv", rows, &error));
    EXPECT_FALSE(error.empty());
}

TEST(Trace, HashChangesWithAnyField)
{
    auto rows = driveFor(openWorld(), {100, 100}, 1.0);
    const uint64_t h = traceHash(rows);
    EXPECT_EQ(h, traceHash(rows));
    rows[3].sensors.cliffRightSignal++;
    EXPECT_NE(h, traceHash(rows)) << "the hash should cover sensor fields";
    rows[3].sensors.cliffRightSignal--;
    rows[5].pose.x_m += 1e-12;
    EXPECT_NE(h, traceHash(rows)) << "the hash should cover the true pose exactly";
}

TEST(Draw, WorldAndRobotProduceTheirParts)
{
    Diagnostics d;
    const auto w = resolveWorld("obstacle-course", d);
    ASSERT_TRUE(w.has_value());
    RecordingDraw rec;
    drawWorld(*w, rec);
    EXPECT_EQ(rec.count[DrawRole::DropOff], 1);
    EXPECT_EQ(rec.count[DrawRole::Floor], 1);
    EXPECT_EQ(rec.count[DrawRole::Obstacle], static_cast<int>(w->obstacles.size()));
    EXPECT_EQ(rec.count[DrawRole::Hole], 1);
    EXPECT_GE(rec.count[DrawRole::Ramp], 1);
    EXPECT_EQ(rec.count[DrawRole::Goal], 1);
    EXPECT_EQ(rec.count[DrawRole::StartPose], 1);
    EXPECT_EQ(rec.count[DrawRole::GroundOrientation], 1);

    TraceRow row;
    row.sensors.bumps_wheelDrops.bumpLeft = true;
    row.sensors.cliffRight = true;
    row.sensors.bumps_wheelDrops.wheeldropLeft = true;
    RecordingDraw robot;
    drawRobot(RobotParams{}, row, robot);
    EXPECT_EQ(robot.count[DrawRole::BumperPressed], 1) << "the pressed bumper sector should be lit";
    EXPECT_EQ(robot.count[DrawRole::Bumper], 2);
    EXPECT_EQ(robot.count[DrawRole::CliffSensorTriggered], 1);
    EXPECT_EQ(robot.count[DrawRole::CliffSensor], 2);
    EXPECT_EQ(robot.count[DrawRole::WheelDrop], 1);
    EXPECT_EQ(robot.count[DrawRole::RobotHeading], 1);

    g_command = {0, 0};
    Simulation sim(*w, SimConfig{}, constantController);
    RecordingDraw live;
    sim.draw(live);
    EXPECT_EQ(live.count[DrawRole::Obstacle], static_cast<int>(w->obstacles.size()));
    EXPECT_EQ(live.count[DrawRole::Robot], 3) << "body and two wheels";
}
