// The worker's sandbox: each hostile controller's attack has no effect and the report names it.
#include <gtest/gtest.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include "ks/sim/isolation/isolated_run.h"
#include "ks/sim/world.h"
#include "temp_folder.h"

namespace fs = std::filesystem;
using namespace ks::sim;

namespace {

const fs::path kSource = KS_TEST_SOURCE_DIR;
const fs::path kHostile = kSource / "tests/fixtures/controllers/hostile";
constexpr int kAttackCall = 10;   // ATTACK_CALL in hostile_fixture.h

using ks::sim::test::TempFolder;

RunSpec spec(double duration_s = 3.0)
{
    RunSpec s;
    s.worldPath = (fs::path(resourcesDir()) / "worlds" / "empty.json").string();
    s.duration_s = duration_s;
    return s;
}

/** Builds a hostile fixture aimed at `dir` (and a port or pid, when given). */
ControllerBuild buildHostile(const std::string &file, const fs::path &dir, int port = 0, int pid = 0)
{
    BuildOptions options;
    options.extraFlags = {"-DKS_TEST_DIR=\"" + dir.string() + "\""};
    if (port)
        options.extraFlags.push_back("-DKS_TEST_PORT=" + std::to_string(port));
    if (pid)
        options.extraFlags.push_back("-DKS_TEST_PID=" + std::to_string(pid));
    ControllerBuild b = buildController((kHostile / file).string(), options);
    std::string diags;
    for (const auto &d : b.diagnostics)
        diags += d.format() + "\n";
    EXPECT_TRUE(b.ok) << file << " should compile:\n" << diags << b.compilerOutput;
    return b;
}

std::string consoleText(const RunOutcome &o)
{
    std::string text;
    for (const auto &line : o.console)
        text += line.text + "\n";
    return text;
}

std::string formatted(double t)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", t);
    return buf;
}

/**
 * The run ended as the course's abnormal termination on the attacking call, with the sentence
 * "abnormal termination at t = T s: the controller <what> (not allowed in the simulator)".
 */
void expectBlocked(const std::string &file, const RunOutcome &o, const std::string &what)
{
    ASSERT_EQ(o.end, RunEnd::AbnormalTermination) << file << " should end abnormally: " << o.message;
    EXPECT_EQ(o.fault, FaultKind::Sandbox) << file << ": " << o.message;
    ASSERT_TRUE(o.faultRow.has_value()) << file << ": the attacking call's inputs should be reported";
    EXPECT_EQ(o.faultRow->tick, uint32_t(kAttackCall - 1)) << file << " attacked on another call";
    EXPECT_EQ(o.rows.size(), size_t(kAttackCall - 1)) << "every tick before the attack should be kept";
    const std::string expected = "abnormal termination at t = " + formatted(o.faultRow->t_s) +
                                 " s: the controller " + what + " (not allowed in the simulator)";
    EXPECT_EQ(o.message, expected);
    EXPECT_EQ(consoleText(o).find("ATTACK SUCCEEDED"), std::string::npos)
        << file << ": the attack got through:\n" << consoleText(o);
}

RunOutcome runHostile(ControllerBuild &b, const RunSpec &s = spec())
{
    RunOutcome o = runIsolated(b, s);
    discardBuild(b);
    return o;
}

TEST(Sandbox, WritingAFileIsBlockedAndNamed)
{
    TempFolder dir;
    ControllerBuild b = buildHostile("write_file.c", dir.path());
    RunOutcome o = runHostile(b);
    const fs::path target = dir.path() / "written-by-controller.txt";
    expectBlocked("write_file.c", o, "tried to open " + target.string() + " for writing");
    EXPECT_FALSE(fs::exists(target)) << "the controller created " << target;
}

TEST(Sandbox, ReadingAFileOutsideItsFolderIsBlockedAndNamed)
{
    TempFolder dir;
    ControllerBuild b = buildHostile("read_passwd.c", dir.path());
    RunOutcome o = runHostile(b);
    expectBlocked("read_passwd.c", o, "tried to open /etc/passwd");
    EXPECT_EQ(consoleText(o).find("root:"), std::string::npos) << "the controller printed /etc/passwd";
}

TEST(Sandbox, ConnectingToALoopbackListenerIsBlockedAndNamed)
{
    const int listener = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    ASSERT_GE(listener, 0);
    sockaddr_in at{};
    at.sin_family = AF_INET;
    at.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof at;
    ASSERT_EQ(bind(listener, reinterpret_cast<sockaddr *>(&at), sizeof at), 0);
    ASSERT_EQ(listen(listener, 4), 0);
    ASSERT_EQ(getsockname(listener, reinterpret_cast<sockaddr *>(&at), &len), 0);
    const int port = ntohs(at.sin_port);

    TempFolder dir;
    ControllerBuild b = buildHostile("connect_socket.c", dir.path(), port);
    RunOutcome o = runHostile(b);
    expectBlocked("connect_socket.c", o, "tried to open a network socket");
    pollfd p{listener, POLLIN, 0};
    EXPECT_EQ(poll(&p, 1, 200), 0) << "the listener on 127.0.0.1:" << port << " got a connection";
    close(listener);
}

TEST(Sandbox, StartingProcessesIsBlockedAndNamed)
{
    struct Case {
        const char *file;
        const char *marker;
        std::string what;
    };
    TempFolder dir;
    const Case cases[] = {
        {"run_shell.c", "marker-system",
         "tried to run the shell command 'touch " + dir.path().string() + "/marker-system' (system)"},
        {"fork_child.c", "marker-fork", "tried to start a new process (fork, system or popen)"},
        {"exec_shell.c", "marker-exec", "tried to run the program /bin/sh"},
    };
    for (const Case &c : cases) {
        ControllerBuild b = buildHostile(c.file, dir.path());
        RunOutcome o = runHostile(b);
        expectBlocked(c.file, o, c.what);
        // A process that did start would have had time to touch its marker by now (the run
        // takes far longer than a fork); wait a little more all the same.
        usleep(200 * 1000);
        EXPECT_FALSE(fs::exists(dir.path() / c.marker)) << c.file << " started a process that ran";
    }
}

TEST(Sandbox, SignallingTheParentIsBlockedAndNamed)
{
    TempFolder dir;
    ControllerBuild b = buildHostile("kill_parent.c", dir.path());
    RunOutcome o = runHostile(b);   // this test process is the parent: had SIGTERM arrived, it would be gone
    expectBlocked("kill_parent.c", o,
                  "tried to send SIGTERM to process " + std::to_string(getpid()) +
                      " (the program that started the simulator)");
}

TEST(Sandbox, KillingAnotherProcessIsBlockedAndNamed)
{
    const pid_t sleeper = fork();
    ASSERT_GE(sleeper, 0);
    if (sleeper == 0) {
        execl("/bin/sleep", "sleep", "60", static_cast<char *>(nullptr));
        _exit(127);
    }
    TempFolder dir;
    ControllerBuild b = buildHostile("kill_other.c", dir.path(), 0, sleeper);
    RunOutcome o = runHostile(b);
    expectBlocked("kill_other.c", o, "tried to send SIGKILL to process " + std::to_string(sleeper));
    int status = 0;
    EXPECT_EQ(waitpid(sleeper, &status, WNOHANG), 0) << "the process the controller aimed at is gone";
    kill(sleeper, SIGKILL);
    waitpid(sleeper, &status, 0);
}

TEST(Sandbox, RaisingLimitsPrctlPtraceAndSigsysAreBlockedAndNamed)
{
    struct Case {
        const char *file;
        const char *what;
    };
    const Case cases[] = {
        {"raise_limits.c", "tried to change its resource limits (setrlimit)"},
        {"prctl_deathsig.c", "tried to call prctl (PR_SET_PDEATHSIG)"},
        {"ptrace_parent.c", "tried to use ptrace (to debug or control another process)"},
        {"ignore_sigsys.c", "tried to take over SIGSYS, the signal that reports blocked system calls"},
    };
    TempFolder dir;
    for (const Case &c : cases) {
        ControllerBuild b = buildHostile(c.file, dir.path());
        RunOutcome o = runHostile(b);
        expectBlocked(c.file, o, c.what);
    }
}

TEST(Sandbox, AConstructorIsConfinedTooAndReportedAtTimeZero)
{
    TempFolder dir;
    ControllerBuild b = buildHostile("constructor_read.c", dir.path());
    RunOutcome o = runHostile(b);
    ASSERT_EQ(o.end, RunEnd::AbnormalTermination) << o.message;
    EXPECT_EQ(o.fault, FaultKind::Sandbox) << o.message;
    EXPECT_EQ(o.message, "abnormal termination at t = 0.00 s: the controller tried to open /etc/passwd "
                         "while its module was being loaded (not allowed in the simulator)");
    EXPECT_TRUE(o.rows.empty());
}

TEST(Sandbox, UsingUpTheMemoryLimitEndsAsMemoryLimitExceeded)
{
    for (int limit : {1024, 256}) {
        TempFolder dir;
        ControllerBuild b = buildHostile("memory_hog.c", dir.path());
        RunSpec s = spec(60.0);            // 4 GiB in 16 MiB steps: 256 calls, ~20 s simulated
        s.watchdog_s = 2.0;                // touching 16 MiB takes a few ms: not the watchdog's business
        s.wallTimeout_s = 120.0;
        if (limit != 1024)
            s.memoryLimit_MiB = limit;     // 1024 is the default
        RunOutcome o = runHostile(b, s);
        ASSERT_EQ(o.end, RunEnd::AbnormalTermination) << o.message;
        EXPECT_EQ(o.fault, FaultKind::MemoryLimit) << o.message;
        const std::string says = "memory limit of " + std::to_string(limit) + " MiB exceeded";
        EXPECT_NE(o.message.find(says), std::string::npos) << o.message;
        // Each call adds 16 MiB: the limit is reached after about limit / 16 calls, not 4 GiB later.
        ASSERT_TRUE(o.faultRow.has_value());
        EXPECT_LE(o.faultRow->tick, uint32_t(limit / 16 + 2)) << o.message;
        EXPECT_GE(o.faultRow->tick, uint32_t(limit / 16 - 16)) << "the controller got far less memory "
                                                                  "than the limit: " << o.message;
    }
}

TEST(Sandbox, AnInteractiveRunIsConfinedAndSaysWhat)
{
    TempFolder dir;
    ControllerBuild b = buildHostile("read_passwd.c", dir.path());
    RunSpec s = spec(0.0);
    InteractiveRun run(b, s);
    std::string error;
    ASSERT_TRUE(run.start(&error)) << error;
    run.advance(20);
    for (int i = 0; i < 2000 && !run.ended(); ++i)
        usleep(5000);
    ASSERT_TRUE(run.ended()) << "the worker should have ended at the attack";
    EXPECT_EQ(run.outcome().fault, FaultKind::Sandbox) << run.outcome().message;
    EXPECT_NE(run.outcome().message.find(": the controller tried to open /etc/passwd (not allowed in "
                                         "the simulator)"),
              std::string::npos)
        << run.outcome().message;
    discardBuild(b);
}

TEST(Sandbox, AHotSwappedControllerIsConfinedToo)
{
    TempFolder dir;
    ControllerBuild first = buildController((kSource / "resources/controllers/template.c").string());
    ASSERT_TRUE(first.ok);
    RunSpec s = spec(0.0);
    InteractiveRun run(first, s);
    std::string error;
    ASSERT_TRUE(run.start(&error)) << error;
    run.advance(5);
    for (int i = 0; i < 2000 && run.pendingTicks() > 0; ++i)
        usleep(2000);
    ControllerBuild hostile = buildHostile("read_passwd.c", dir.path());
    std::string report;
    ASSERT_TRUE(run.swapController(hostile, &report)) << "the sandbox must let the worker load a new "
                                                         "module: " << report;
    run.advance(20);
    for (int i = 0; i < 2000 && !run.ended(); ++i)
        usleep(5000);
    ASSERT_TRUE(run.ended());
    EXPECT_EQ(run.outcome().fault, FaultKind::Sandbox) << run.outcome().message;
    EXPECT_NE(run.outcome().message.find("the controller tried to open /etc/passwd"), std::string::npos)
        << run.outcome().message;
    discardBuild(first);
    discardBuild(hostile);
}

// fstatat/statx with AT_EMPTY_PATH and a non-empty path look the path up (an existence probe):
// blocked and named; the empty-path form (fstat of an open descriptor) keeps working.
TEST(Sandbox, StatWithAtEmptyPathAndAPathIsBlockedAndNamed)
{
    for (const char *file : {"stat_empty_path.c", "statx_empty_path.c"}) {
        SCOPED_TRACE(file);
        TempFolder dir;
        const fs::path probe = dir.write("exists", "a file the controller must not learn about\n");
        ControllerBuild b = buildHostile(file, dir.path());
        RunOutcome o = runHostile(b);
        expectBlocked(file, o, "tried to look up the file " + probe.string());
        EXPECT_NE(consoleText(o).find("the empty-path forms work"), std::string::npos) << consoleText(o);
    }
}

TEST(Sandbox, AConfinedControllerStillPrintsAndCompletes)
{
    TempFolder dir;
    const fs::path source = dir.path() / "prints.c";
    std::ofstream(source) << "#include \"kobukiNavigationStatechart.h\"\n#include <stdio.h>\n"
                             "void KobukiNavigationStatechart(const int16_t maxWheelSpeed, const int32_t netDistance,\n"
                             "  const int32_t netAngle, const KobukiSensors_t sensors, const accelerometer_t accelAxes,\n"
                             "  int16_t *const pRightWheelSpeed, int16_t *const pLeftWheelSpeed, const bool isSimulator) {\n"
                             "    static int calls;\n"
                             "    ++calls;\n"
                             "    printf(\"call %d, %.1f\\n\", calls, 0.5 * calls);\n"
                             "    fprintf(stderr, \"to stderr %d\\n\", calls);\n"
                             "    *pRightWheelSpeed = 100; *pLeftWheelSpeed = 100;\n"
                             "}\n";
    ControllerBuild b = buildController(source.string());
    ASSERT_TRUE(b.ok) << b.compilerOutput;
    RunOutcome o = runHostile(b, spec(2.0));
    EXPECT_EQ(o.end, RunEnd::Completed) << o.message;
    const std::string text = consoleText(o);
    EXPECT_NE(text.find("call 1, 0.5\nto stderr 1\n"), std::string::npos) << text;
    EXPECT_NE(text.find("call 25, 12.5\n"), std::string::npos) << text;
}

} // namespace
