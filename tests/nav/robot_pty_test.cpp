// robot_pty_test.cpp - kobuki-robot (host build and ARM build under qemu-arm) against a simulated
// Kobuki on a pseudo-terminal: feedback at 50 Hz, B0 press/release, the template's square, stops.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <termios.h>
#undef B0   // termios' "0 baud" macro would hide KobukiButtons_t::B0
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "ks/codec.h"
#include "ks/drive.h"
#include "ks/kobuki.h"

extern char **environ;

namespace {

using Clock = std::chrono::steady_clock;

// One base-control command as the simulated Kobuki received it.
struct Received {
    double t_s;            // since the robot program was started
    int16_t speed;
    int16_t radius;
    double distance_mm;    // the simulated robot's travelled distance (signed) when it arrived
    double heading_deg;    // the simulated robot's heading (CCW positive) when it arrived
};

// What happens during a run, in seconds since the start.
struct Script {
    double press_s = 1.0;          // B0 down
    double release_s = 1.3;        // B0 up
    double feedback_until_s = 1e9; // stop streaming feedback here (feedback timeout test)
    double sigterm_s = 1e9;        // send SIGTERM here
    double close_pty_s = 1e9;      // close the pty master here (serial error test)
    double give_up_s = 20.0;       // kill the program if it is still running
};

struct RunResult {
    std::vector<Received> commands;
    double release_sent_s = -1.0;  // first feedback with B0 up after the press
    double sigterm_sent_s = -1.0;
    double feedback_stopped_s = -1.0;
    double exit_s = -1.0;
    int exit_code = -1;            // -1: did not exit by itself
    std::string log;
    std::string error;             // set when the harness itself failed
};

// The simulated Kobuki: wheel speeds from the last base-control command, encoders integrated.
struct SimKobuki {
    KsDecoder dec;
    KsBaseControl cmd{0, 0};
    double left_ticks = 65000.0;   // start near the wrap so the runtime sees 65535 -> 0
    double right_ticks = 300.0;
    double distance_mm = 0.0;
    double heading_deg = 0.0;
    double now_s = 0.0;
    std::vector<Received> *out = nullptr;

    static void onFrame(void *user, const uint8_t *payload, size_t len)
    {
        SimKobuki *k = static_cast<SimKobuki *>(user);
        KsCommandList list;
        if (!ks_command_parse(payload, len, &list))
            return;
        for (size_t i = 0; i < list.count; i++) {
            const KsCommand &c = list.cmd[i];
            if (c.id != KS_CMD_BASE_CONTROL || !c.known)
                continue;
            k->cmd.speed_mm_s = c.u.base.speed_mm_s;
            k->cmd.radius_mm = c.u.base.radius_mm;
            k->out->push_back({k->now_s, c.u.base.speed_mm_s, c.u.base.radius_mm, k->distance_mm,
                               k->heading_deg});
        }
    }

    void step(double dt_s)
    {
        double l, r;
        ks_drive_to_wheels(cmd, &l, &r);
        left_ticks += l * dt_s * KS_TICKS_PER_MM;
        right_ticks += r * dt_s * KS_TICKS_PER_MM;
        distance_mm += (l + r) / 2.0 * dt_s;
        heading_deg += (r - l) / KS_WHEEL_BASE_MM * dt_s * 180.0 / M_PI;
    }

    size_t feedbackFrame(bool b0, uint16_t timestamp_ms, uint8_t *buf, size_t cap) const
    {
        KsFeedback fb;
        std::memset(&fb, 0, sizeof(fb));
        fb.present = KS_FB_BASIC | KS_FB_INERTIAL | KS_FB_CLIFF | KS_FB_CURRENT;
        fb.basic.timestamp_ms = timestamp_ms;
        fb.basic.left_encoder = uint16_t(int64_t(std::llround(left_ticks)) & 0xFFFF);
        fb.basic.right_encoder = uint16_t(int64_t(std::llround(right_ticks)) & 0xFFFF);
        fb.basic.buttons = b0 ? KS_BUTTON_B0 : 0;
        fb.basic.battery_dv = 160;
        fb.cliff.right = fb.cliff.centre = fb.cliff.left = 750;
        fb.inertial.angle_cdeg = int16_t(std::lround(std::remainder(heading_deg, 360.0) * 100.0));
        return ks_encode_feedback(&fb, buf, cap);
    }
};

std::string readFile(const std::string &path)
{
    std::ifstream f(path);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

void drainMaster(int master, SimKobuki &kobuki)
{
    uint8_t buf[512];
    for (;;) {
        ssize_t n = read(master, buf, sizeof(buf));
        if (n <= 0)
            return;
        ks_decoder_push(&kobuki.dec, buf, size_t(n), SimKobuki::onFrame, &kobuki);
    }
}

// Starts `argv... --serial <pty>` and plays the script against it.
RunResult runRobot(std::vector<std::string> argv, const Script &script)
{
    RunResult res;
    int master = posix_openpt(O_RDWR | O_NOCTTY);
    if (master < 0 || grantpt(master) != 0 || unlockpt(master) != 0) {
        res.error = std::string("cannot create a pseudo-terminal: ") + std::strerror(errno);
        return res;
    }
    const std::string slavePath = ptsname(master);
    // Hold the slave open (else the master reads EIO until the robot opens it) and make it raw,
    // so nothing echoes our feedback back before the robot configures the line itself.
    int slave = open(slavePath.c_str(), O_RDWR | O_NOCTTY);
    if (slave < 0) {
        res.error = "cannot open " + slavePath;
        close(master);
        return res;
    }
    struct termios tio;
    tcgetattr(slave, &tio);
    cfmakeraw(&tio);
    tcsetattr(slave, TCSANOW, &tio);
    fcntl(master, F_SETFL, fcntl(master, F_GETFL) | O_NONBLOCK);

    char logTemplate[] = "/tmp/ks_robot_log_XXXXXX";
    int logFd = mkstemp(logTemplate);
    const std::string logPath = logTemplate;
    argv.push_back("--serial");
    argv.push_back(slavePath);
    std::vector<char *> cargv;
    for (std::string &a : argv)
        cargv.push_back(a.data());
    cargv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, logFd, 1);
    posix_spawn_file_actions_adddup2(&fa, logFd, 2);
    posix_spawn_file_actions_addclose(&fa, master);
    posix_spawn_file_actions_addclose(&fa, slave);
    pid_t pid = -1;
    const Clock::time_point t0 = Clock::now();
    int rc = posix_spawn(&pid, cargv[0], &fa, nullptr, cargv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    close(logFd);
    if (rc != 0) {
        res.error = "cannot start " + argv[0] + ": " + std::strerror(rc);
        close(slave);
        close(master);
        return res;
    }

    SimKobuki kobuki;
    ks_decoder_init(&kobuki.dec);
    kobuki.out = &res.commands;
    const double dt = KS_FEEDBACK_PERIOD_MS / 1000.0;
    bool pressed = false;
    for (int tick = 0;; tick++) {
        std::this_thread::sleep_until(t0 + std::chrono::milliseconds(tick * KS_FEEDBACK_PERIOD_MS));
        const double t = std::chrono::duration<double>(Clock::now() - t0).count();
        kobuki.now_s = t;
        if (master >= 0 && t >= script.close_pty_s) {
            close(master);   // the robot's side of the line hangs up
            master = -1;
        }
        if (master >= 0)
            drainMaster(master, kobuki);
        kobuki.step(dt);

        int status = 0;
        if (waitpid(pid, &status, WNOHANG) == pid) {
            res.exit_s = t;
            res.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
            if (master >= 0)
                drainMaster(master, kobuki);
            break;
        }
        if (t >= script.give_up_s) {
            kill(pid, SIGKILL);
            waitpid(pid, &status, 0);
            break;
        }
        if (t >= script.sigterm_s && res.sigterm_sent_s < 0) {
            kill(pid, SIGTERM);
            res.sigterm_sent_s = t;
        }
        if (master >= 0 && t < script.feedback_until_s) {
            const bool b0 = t >= script.press_s && t < script.release_s;
            pressed = pressed || b0;
            if (pressed && !b0 && res.release_sent_s < 0)
                res.release_sent_s = t;
            uint8_t frame[KS_FRAME_MAX_BYTES];
            const size_t n = kobuki.feedbackFrame(b0, uint16_t(tick * KS_FEEDBACK_PERIOD_MS), frame,
                                                  sizeof(frame));
            if (write(master, frame, n) != ssize_t(n)) {
                // A full pty buffer (the robot not reading yet) only loses feedback frames.
            }
        } else if (res.feedback_stopped_s < 0) {
            res.feedback_stopped_s = t;
        }
    }
    close(slave);
    if (master >= 0)
        close(master);
    res.log = readFile(logPath);
    unlink(logPath.c_str());
    return res;
}

// Consecutive runs of equal commands.
struct Segment {
    int16_t speed, radius;
    size_t first, last;   // indices into commands
};

std::vector<Segment> segments(const std::vector<Received> &cmds, size_t from)
{
    std::vector<Segment> out;
    for (size_t i = from; i < cmds.size(); i++) {
        if (!out.empty() && out.back().speed == cmds[i].speed && out.back().radius == cmds[i].radius)
            out.back().last = i;
        else
            out.push_back({cmds[i].speed, cmds[i].radius, i, i});
    }
    return out;
}

std::string describe(const RunResult &r)
{
    std::ostringstream os;
    os << r.commands.size() << " commands received, exit code " << r.exit_code << " at " << r.exit_s
       << " s; robot log:\n" << r.log;
    return os.str();
}

// The robot programs under test: the host build, and the ARM build under qemu-arm -cpu cortex-a9.
struct RobotBinary {
    const char *name;
    std::vector<std::string> argv;
    std::string missing;   // why it cannot run (the test then fails, it is not skipped)
};

RobotBinary robotBinary(const std::string &which)
{
    if (which == "host")
        return {"host", {KS_HOST_ROBOT}, ""};
    RobotBinary b{"arm", {KS_QEMU_ARM, "-cpu", "cortex-a9", KS_ARM_ROBOT}, ""};
    if (std::string(KS_ARM_ROBOT).empty())
        b.missing = "the ARM kobuki-robot was not built: arm-linux-gnueabi-gcc was not found when "
                    "CMake configured (install gcc-arm-linux-gnueabi and libc6-dev-armel-cross)";
    else if (std::string(KS_QEMU_ARM).empty())
        b.missing = "qemu-arm was not found when CMake configured (install qemu-user)";
    else if (access(KS_ARM_ROBOT, X_OK) != 0)
        b.missing = std::string("the ARM kobuki-robot is missing at ") + KS_ARM_ROBOT;
    return b;
}

class navRobot : public ::testing::TestWithParam<std::string> {};

TEST_P(navRobot, DrivesTheTemplateSquareAfterPlayAndStopsOnSigterm)
{
    const RobotBinary bin = robotBinary(GetParam());
    ASSERT_TRUE(bin.missing.empty()) << bin.missing;
    Script script;
    script.press_s = 1.0;
    script.release_s = 1.3;
    script.sigterm_s = 11.5;   // ~10 s after the release: drive, turn, drive, turn, drive
    const RunResult r = runRobot(bin.argv, script);
    ASSERT_TRUE(r.error.empty()) << r.error;
    ASSERT_GE(r.exit_code, 0) << "kobuki-robot did not exit within 8.5 s of SIGTERM; "
                              << describe(r);

    // Nothing moves until B0 was pressed and released; zero commands keep coming meanwhile.
    size_t firstMove = 0;
    while (firstMove < r.commands.size() && r.commands[firstMove].speed == 0)
        firstMove++;
    ASSERT_LT(firstMove, r.commands.size()) << "the robot never moved after Play; " << describe(r);
    EXPECT_GE(r.commands[firstMove].t_s, r.release_sent_s)
        << "a non-zero drive command (speed " << r.commands[firstMove].speed << ") came at t="
        << r.commands[firstMove].t_s << " s, before B0 was released at " << r.release_sent_s
        << " s; " << describe(r);
    EXPECT_LT(r.commands[firstMove].t_s, r.release_sent_s + 0.5)
        << "the square must start within a few periods of the release";
    EXPECT_GE(firstMove, 5u) << "the robot must send (zero) commands while waiting for Play";
    ASSERT_GE(r.commands.size(), 20u) << describe(r);
    const double span = r.commands.back().t_s - r.commands.front().t_s;
    const double meanPeriodMs = 1000.0 * span / double(r.commands.size() - 1);
    EXPECT_GT(meanPeriodMs, 60.0) << "commands must come once per 80 ms period, not in bursts";
    EXPECT_LT(meanPeriodMs, 110.0) << "commands must be re-sent every 80 ms period (keep-alive)";

    // After the release: straight 100 mm/s, clockwise spin, straight, spin, straight, then stop.
    const std::vector<Segment> segs = segments(r.commands, firstMove);
    ASSERT_GE(segs.size(), 6u) << "expected drive, turn, drive, turn, drive, stop; " << describe(r);
    for (size_t i = 0; i < 5; i++) {
        const bool drive = i % 2 == 0;
        const Segment &s = segs[i];
        const Segment &next = segs[i + 1];
        if (drive) {
            EXPECT_EQ(s.speed, 100) << "segment " << i << " must drive straight at 100 mm/s";
            EXPECT_EQ(s.radius, 0) << "segment " << i << " must be straight";
        } else {
            EXPECT_EQ(s.speed, -100) << "segment " << i << " must be the template's clockwise turn";
            EXPECT_EQ(s.radius, 1) << "segment " << i << " must spin in place";
        }
        if (i == 4)
            break;   // the last drive is cut short by SIGTERM
        // Motion during the segment, measured on the simulated robot.
        const double dist = r.commands[next.first].distance_mm - r.commands[s.first].distance_mm;
        const double turn = r.commands[next.first].heading_deg - r.commands[s.first].heading_deg;
        if (drive)
            EXPECT_NEAR(dist, 258.0, 20.0) << "side " << i / 2 << " of the square must be ~250 mm";
        else
            EXPECT_NEAR(turn, -90.0, 8.0) << "turn " << i / 2 << " must be ~90 deg clockwise";
    }
    const Received &last = r.commands.back();
    EXPECT_EQ(last.speed, 0) << "the last command after SIGTERM must stop the wheels";
    EXPECT_EQ(last.radius, 0);
    EXPECT_GE(last.t_s + 0.05, r.sigterm_sent_s) << "the zero command must follow SIGTERM";
    EXPECT_EQ(r.exit_code, 0) << "SIGTERM is a normal stop (exit code 0); " << describe(r);
    EXPECT_LT(r.exit_s - r.sigterm_sent_s, 2.0) << "kobuki-robot must exit promptly on SIGTERM";
    EXPECT_NE(r.log.find("stopped by SIGTERM"), std::string::npos) << describe(r);
    EXPECT_NE(r.log.find("zero-speed"), std::string::npos) << describe(r);
}

TEST_P(navRobot, FeedbackTimeoutStopsTheWheelsAndExits)
{
    const RobotBinary bin = robotBinary(GetParam());
    ASSERT_TRUE(bin.missing.empty()) << bin.missing;
    Script script;
    script.press_s = 0.6;
    script.release_s = 0.8;
    script.feedback_until_s = 2.0;   // driving at 100 mm/s when the feedback stops
    script.give_up_s = 6.0;
    const RunResult r = runRobot(bin.argv, script);
    ASSERT_TRUE(r.error.empty()) << r.error;
    ASSERT_GE(r.exit_code, 0) << "kobuki-robot kept running without feedback; " << describe(r);
    bool drove = false;
    for (const Received &c : r.commands)
        drove = drove || (c.speed == 100 && c.radius == 0);
    EXPECT_TRUE(drove) << "the robot must have been driving before the feedback stopped; "
                       << describe(r);
    ASSERT_FALSE(r.commands.empty());
    EXPECT_EQ(r.commands.back().speed, 0) << "a feedback timeout must end with a zero command";
    EXPECT_EQ(r.exit_code, 5) << "exit code 5 means feedback timeout; " << describe(r);
    EXPECT_GT(r.exit_s - r.feedback_stopped_s, 0.45) << "it must wait 0.5 s for feedback";
    EXPECT_LT(r.exit_s - r.feedback_stopped_s, 1.5) << "it must give up soon after 0.5 s";
    EXPECT_NE(r.log.find("no valid feedback packet"), std::string::npos) << describe(r);
}

TEST_P(navRobot, SerialHangUpEndsTheProgramWithExitCode4)
{
    const RobotBinary bin = robotBinary(GetParam());
    ASSERT_TRUE(bin.missing.empty()) << bin.missing;
    Script script;
    script.close_pty_s = 1.5;
    script.give_up_s = 6.0;
    const RunResult r = runRobot(bin.argv, script);
    ASSERT_TRUE(r.error.empty()) << r.error;
    ASSERT_GE(r.exit_code, 0) << "kobuki-robot kept running on a dead serial line; " << describe(r);
    EXPECT_EQ(r.exit_code, 4) << "exit code 4 means a serial error; " << describe(r);
    EXPECT_LT(r.exit_s - script.close_pty_s, 1.0) << "a hang-up must be noticed at once";
    EXPECT_NE(r.log.find("/dev/pts/"), std::string::npos) << "the message names the device; "
                                                          << describe(r);
}

INSTANTIATE_TEST_SUITE_P(Builds, navRobot, ::testing::Values("host", "arm"),
                         [](const ::testing::TestParamInfo<std::string> &i) { return i.param; });

TEST(navRobotCli, HelpDocumentsOptionsAndExitCodes)
{
    const std::string cmd = std::string(KS_HOST_ROBOT) + " --help";
    FILE *p = popen(cmd.c_str(), "r");
    ASSERT_NE(p, nullptr);
    std::string out;
    char buf[256];
    while (fgets(buf, sizeof(buf), p))
        out += buf;
    EXPECT_EQ(pclose(p), 0);
    for (const char *word : {"--serial", "--period-ms", "--verbose", "/dev/ttyS1", "Exit codes"})
        EXPECT_NE(out.find(word), std::string::npos) << "--help must mention " << word;
}

TEST(navRobotCli, BadArgumentsAndMissingDeviceAreClearErrors)
{
    auto run = [](const std::string &args) {
        const std::string cmd = std::string(KS_HOST_ROBOT) + " " + args + " 2>&1";
        FILE *p = popen(cmd.c_str(), "r");
        std::string out;
        char buf[256];
        while (p && fgets(buf, sizeof(buf), p))
            out += buf;
        const int status = p ? pclose(p) : -1;
        return std::make_pair(WIFEXITED(status) ? WEXITSTATUS(status) : -1, out);
    };
    auto [code, out] = run("--period-ms 5");
    EXPECT_EQ(code, 2);
    EXPECT_NE(out.find("--period-ms '5'"), std::string::npos) << out;
    std::tie(code, out) = run("--bogus");
    EXPECT_EQ(code, 2);
    EXPECT_NE(out.find("unknown argument '--bogus'"), std::string::npos) << out;
    std::tie(code, out) = run("--serial /nonexistent/ttyKS");
    EXPECT_EQ(code, 3) << "a missing serial device is exit code 3";
    EXPECT_NE(out.find("/nonexistent/ttyKS"), std::string::npos) << "the error names the path";
}

}  // namespace

namespace {

TEST(navRobotFaults, UnwrittenOutputsStopTheWheelsAreLoggedRateLimitedAndTheRobotKeepsRunning)
{
    Script script;
    script.press_s = 0.3;
    script.release_s = 0.5;
    script.sigterm_s = 4.6;
    const RunResult r = runRobot({KS_UNWRITTEN_ROBOT, "--verbose", "--period-ms", "40"}, script);
    ASSERT_TRUE(r.error.empty()) << r.error;
    ASSERT_GE(r.exit_code, 0) << describe(r);
    EXPECT_EQ(r.exit_code, 0) << "a controller fault must not end the program; " << describe(r);
    ASSERT_GE(r.commands.size(), 40u) << "commands must keep coming despite the fault";
    const double meanPeriodMs = 1000.0 * (r.commands.back().t_s - r.commands.front().t_s) /
                                double(r.commands.size() - 1);
    EXPECT_NEAR(meanPeriodMs, 40.0, 12.0) << "--period-ms 40 must send a command every 40 ms";
    for (const Received &c : r.commands)
        ASSERT_EQ(c.speed, 0) << "a controller that writes no outputs must never move the robot";
    size_t lines = 0;
    for (size_t pos = r.log.find("did not write"); pos != std::string::npos;
         pos = r.log.find("did not write", pos + 1))
        lines++;
    EXPECT_GE(lines, 2u) << "the fault must be reported (again after 2 s); " << describe(r);
    EXPECT_LE(lines, 4u) << "~100 faulty periods in 4 s must be rate-limited; " << describe(r);
    EXPECT_NE(r.log.find("similar messages suppressed"), std::string::npos) << describe(r);
    EXPECT_NE(r.log.find("netDistance="), std::string::npos) << "--verbose logs every period";
}

}  // namespace
