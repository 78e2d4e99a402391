// The virtual Kobuki with the real kobuki-robot (host build) on a pty, and against the in-process sim.
#include <gtest/gtest.h>

#include <QFile>
#include <QFileInfo>
#include <QProcess>
#include <QTemporaryDir>

#include <cmath>
#include <cstdio>

#include "hil_helpers.h"
#include "ks/sim/simulation.h"

extern "C" void KobukiNavigationStatechart(const int16_t maxWheelSpeed, const int32_t netDistance,
                                           const int32_t netAngle, const KobukiSensors_t sensors,
                                           const accelerometer_t accelAxes,
                                           int16_t *const pRightWheelSpeed,
                                           int16_t *const pLeftWheelSpeed, const bool isSimulator);

using namespace ks::sim;
using ks::test::VirtualKobukiThread;
using ks::test::waitFor;

namespace {

VirtualKobukiConfig config(const std::string &link, double pressAt_s, double duration_s)
{
    VirtualKobukiConfig cfg;
    Diagnostics d;
    cfg.world = *resolveWorld("empty", d);
    cfg.sim.presses = {PressDef{0, pressAt_s, 0.25}};
    cfg.sim.useWorldPresses = false;
    cfg.linkPath = link;
    cfg.duration_s = duration_s;
    cfg.maxWait_s = 30;
    return cfg;
}

} // namespace

TEST(VirtualKobuki, RejectsBadPressText)
{
    PressDef p;
    std::string err;
    EXPECT_TRUE(parsePress("B0@2.5", p, &err));
    EXPECT_EQ(p.button, 0);
    EXPECT_DOUBLE_EQ(p.at_s, 2.5);
    EXPECT_TRUE(parsePress("B2@1:0.5", p, &err));
    EXPECT_DOUBLE_EQ(p.hold_s, 0.5);
    EXPECT_FALSE(parsePress("B3@1", p, &err));
    EXPECT_FALSE(parsePress("B0", p, &err));
    EXPECT_NE(err.find("B0@SECONDS"), std::string::npos) << "the error shows the expected form";
}

TEST(VirtualKobuki, HostRobotWaitsForPlayThenDrivesAndSigtermLeavesZeroSpeed)
{
    QTemporaryDir dir;
    const std::string link = (dir.path() + "/kobuki").toStdString();
    VirtualKobukiThread vk(config(link, 1.0, 0));
    ASSERT_EQ(vk.start(), "");
    QProcess robot;
    robot.setProcessChannelMode(QProcess::MergedChannels);
    robot.start(KS_HOST_ROBOT, {"--serial", QString::fromStdString(link)});
    ASSERT_TRUE(robot.waitForStarted(5000));
    ASSERT_TRUE(waitFor([&] { return vk.vk.connected(); }, 10)) << "kobuki-robot must talk to the pty";
    const Pose start = vk.vk.latestRow().pose;

    ASSERT_TRUE(waitFor([&] { return vk.vk.latestRow().t_s >= 0.9; }, 5));
    EXPECT_LT(ks::test::distance(vk.vk.latestRow().pose, start), 0.001)
        << "before Play the robot must not move";
    EXPECT_EQ(vk.vk.latestCommand().speed_mm_s, 0) << "before Play the command is zero speed";

    ASSERT_TRUE(waitFor([&] { return vk.vk.latestRow().t_s >= 3.0; }, 5));
    EXPECT_GT(ks::test::distance(vk.vk.latestRow().pose, start), 0.1)
        << "after Play the template drives: the simulated Kobuki must have moved";
    EXPECT_NE(vk.vk.latestCommand().speed_mm_s, 0);

    robot.terminate();   // SIGTERM, as Deployer::stop sends
    ASSERT_TRUE(robot.waitForFinished(5000));
    const std::string out = robot.readAll().toStdString();
    EXPECT_EQ(robot.exitCode(), 0) << out;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ASSERT_TRUE(vk.finish()) << vk.error();
    ASSERT_FALSE(vk.vk.commands().empty());
    const ReceivedCommand last = vk.vk.commands().back();
    EXPECT_EQ(last.speed_mm_s, 0) << "after SIGTERM the last command must be zero speed; robot said:\n" << out;
    EXPECT_EQ(last.radius_mm, 0);
    EXPECT_EQ(vk.vk.stats().checksumErrors, 0u);
}

TEST(VirtualKobuki, TraceMatchesTheInProcessSimulationUpToSerialTiming)
{
    const double pressAt = 1.0, duration = 8.0;
    QTemporaryDir dir;
    const std::string link = (dir.path() + "/kobuki").toStdString();
    VirtualKobukiThread vk(config(link, pressAt, duration));
    ASSERT_EQ(vk.start(), "");
    QProcess robot;
    robot.start(KS_HOST_ROBOT, {"--serial", QString::fromStdString(link)});
    ASSERT_TRUE(robot.waitForStarted(5000));
    ASSERT_TRUE(waitFor([&] { return vk.vk.latestRow().t_s >= duration - 0.01; }, duration + 15));
    robot.terminate();
    robot.waitForFinished(5000);
    ASSERT_TRUE(vk.finish()) << vk.error();
    const auto &hil = vk.vk.trace();
    ASSERT_GT(hil.size(), 300u);

    // The same world, seed and press with the same controller, called in process every 80 ms.
    VirtualKobukiConfig cfg = config("", pressAt, duration);
    Simulation sim(cfg.world, cfg.sim, KobukiNavigationStatechart);
    std::vector<TraceRow> ref;
    while (sim.time_s() < duration - 1e-9)
        ref.push_back(sim.tick());

    double maxDiff = 0.0, maxAt = 0.0;
    for (const TraceRow &r : ref) {
        // Poses are the state after a tick's physics: r.t_s + 80 ms.
        const double t = r.t_s + 0.080;
        const TraceRow *near = &hil.front();
        for (const TraceRow &h : hil)
            if (std::fabs(h.t_s - t) < std::fabs(near->t_s - t))
                near = &h;
        const double d = ks::test::distance(near->pose, r.pose);
        if (std::getenv("KS_HIL_DEBUG"))
            std::printf("t=%.3f ref (%.4f, %.4f) hil t=%.3f (%.4f, %.4f) cmd %d/%d\n", t, r.pose.x_m,
                        r.pose.y_m, near->t_s, near->pose.x_m, near->pose.y_m, r.baseSpeed_mm_s,
                        near->baseSpeed_mm_s);
        if (d > maxDiff) {
            maxDiff = d;
            maxAt = t;
        }
    }
    const Pose a = hil.back().pose, b = sim.lastRow().pose;
    const double yawDiff = std::fabs(std::remainder(a.yaw_rad - b.yaw_rad, 2 * M_PI)) * 180 / M_PI;
    double travelled = 0.0;
    for (size_t i = 1; i < ref.size(); ++i)
        travelled += ks::test::distance(ref[i].pose, ref[i - 1].pose);
    // Serial timing: a command takes effect at the packet step after it arrived; in process it
    // takes effect exactly at its 80 ms tick. Count the commands that landed in a later 20 ms slot.
    int late = 0, maxLate_ms = 0;
    for (const ReceivedCommand &c : vk.vk.commands()) {
        const int ms = int(std::lround(c.t_s * 1000)) % 80;
        late += ms != 0;
        maxLate_ms = std::max(maxLate_ms, ms);
    }
    std::printf("[ figures  ] %zu commands over the link, %d took effect off the 80 ms grid "
                "(latest +%d ms)\n", vk.vk.commands().size(), late, maxLate_ms);
    std::printf("[ figures  ] HIL vs in-process over %.0f s (%.2f m driven): max position difference "
                "%.1f mm at t=%.2f s, final %.1f mm, final heading %.2f deg\n",
                duration, travelled, maxDiff * 1000, maxAt, ks::test::distance(a, b) * 1000, yawDiff);
    EXPECT_GT(travelled, 0.3) << "the comparison needs a robot that drives and turns";
    EXPECT_LT(maxDiff, 0.05) << "the serial link must change the path only by its timing (< 5 cm)";
    EXPECT_LT(yawDiff, 8.0);
}

TEST(VirtualKobukiCli, CommandWritesTraceAndCommandsAndEndsOnSigterm)
{
    QTemporaryDir dir;
    const QString link = dir.path() + "/kobuki", trace = dir.path() + "/trace.csv",
                  cmds = dir.path() + "/cmds.csv";
    QProcess vk;
    vk.setProcessChannelMode(QProcess::MergedChannels);
    vk.start(KS_STUDIO, {"virtual-kobuki", "--link", link, "--press", "B0@0.5", "--trace", trace,
                         "--commands", cmds, "--max-wait", "20"});
    ASSERT_TRUE(vk.waitForStarted(5000));
    ASSERT_TRUE(waitFor([&] { return QFileInfo::exists(link); }, 10)) << "the pty link must appear";
    QProcess robot;
    robot.start(KS_HOST_ROBOT, {"--serial", link});
    ASSERT_TRUE(robot.waitForStarted(5000));
    std::this_thread::sleep_for(std::chrono::milliseconds(2500));
    robot.terminate();
    ASSERT_TRUE(robot.waitForFinished(5000));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    vk.terminate();   // SIGTERM: the virtual Kobuki ends and writes its files
    ASSERT_TRUE(vk.waitForFinished(5000));
    const std::string out = vk.readAll().toStdString();
    EXPECT_EQ(vk.exitCode(), 0) << out;
    EXPECT_NE(out.find("last: speed 0 mm/s radius 0 mm"), std::string::npos)
        << "the summary names the last command, zero after the robot's SIGTERM:\n" << out;
    QFile t(trace), c(cmds);
    ASSERT_TRUE(t.open(QIODevice::ReadOnly)) << "--trace must be written";
    ASSERT_TRUE(c.open(QIODevice::ReadOnly)) << "--commands must be written";
    const QList<QByteArray> rows = t.readAll().trimmed().split('\n');
    EXPECT_GT(rows.size(), 100) << "about 50 rows per second of the run";
    const QList<QByteArray> lines = c.readAll().trimmed().split('\n');
    ASSERT_GT(lines.size(), 10);
    EXPECT_EQ(lines.front(), "t_s,speed_mm_s,radius_mm");
    EXPECT_TRUE(lines.back().endsWith(",0,0")) << lines.back().toStdString();
    bool drove = false;
    for (const QByteArray &l : lines)
        drove = drove || l.endsWith(",100,0");
    EXPECT_TRUE(drove) << "after Play at 0.5 s the template drives at 100 mm/s";
}
