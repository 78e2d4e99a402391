// Toolchain detection, compiler-output parsing and the ARM robot build (real cross compiler + qemu).
#include <gtest/gtest.h>

#include <QDir>
#include <QFile>
#include <QTemporaryDir>

#include <cstdlib>

#include "ks/deploy/robot_build.h"
#include "ks/deploy/toolchain.h"
#include "loopback_sshd.h"

using namespace ks::deploy;

TEST(CompilerOutput, GccDiagnosticsBecomeClickableMessages)
{
    const std::string out =
        "/home/s/ctl.c: In function 'KobukiNavigationStatechart':\n"
        "/home/s/ctl.c:42:17: error: 'speeed' undeclared (first use in this function)\n"
        "   42 |     *pLeft = speeed;\n"
        "      |              ^~~~~~\n"
        "/home/s/ctl.c:42:17: note: each undeclared identifier is reported only once\n"
        "/home/s/filter.h:7:1: warning: data definition has no type or storage class\n"
        "/home/s/ctl.c:3:10: fatal error: myheader.h: No such file or directory\n"
        "compilation terminated.\n";
    auto msgs = parseCompilerOutput(out);
    ASSERT_EQ(msgs.size(), 4u);
    EXPECT_EQ(msgs[0].format(), "/home/s/ctl.c:42:17: error: 'speeed' undeclared (first use in this function)");
    EXPECT_EQ(msgs[1].severity, MessageSeverity::Note);
    EXPECT_EQ(msgs[2].severity, MessageSeverity::Warning);
    EXPECT_EQ(msgs[2].file, "/home/s/filter.h");
    EXPECT_EQ(msgs[3].severity, MessageSeverity::Error) << "a fatal error is an error";
    EXPECT_EQ(msgs[3].line, 3);
}

TEST(CompilerOutput, LinkerErrorsPointAtTheFirstUseOfTheSymbol)
{
    QTemporaryDir dir;
    const QString src = dir.path() + "/ctl.c";
    QFile f(src);
    f.open(QIODevice::WriteOnly);
    f.write("void a(void);\nvoid KobukiNavigationStatechart(void)\n{\n    helper(1);\n}\n");
    f.close();
    // The linker names the source by its base name only.
    const std::string out = "/usr/bin/ld: /tmp/ccX.o: in function `KobukiNavigationStatechart':\n"
                            "ctl.c:(.text+0x1c): undefined reference to `helper'\n"
                            "collect2: error: ld returned 1 exit status\n";
    auto msgs = parseCompilerOutput(out, {"/elsewhere/other.c", src.toStdString()});
    ASSERT_EQ(msgs.size(), 1u) << "the collect2 summary is dropped when a located error exists";
    EXPECT_EQ(msgs[0].file, src.toStdString());
    EXPECT_EQ(msgs[0].line, 4) << "the undefined symbol's first use is on line 4";
    EXPECT_NE(msgs[0].message.find("helper"), std::string::npos);
}

TEST(Toolchains, DebianCrossCompilerIsDetectedAndKsArmCcComesFirst)
{
    auto all = detectToolchains();
    ASSERT_FALSE(all.empty()) << "arm-linux-gnueabi-gcc is installed on this machine (ks.sh)";
    EXPECT_EQ(all.front().kind, ToolchainKind::Debian);
    EXPECT_NE(all.front().compiler.find("arm-linux-gnueabi-gcc"), std::string::npos);

    setenv("KS_ARM_CC", "/opt/ni/arm-nilrt-linux-gnueabi-gcc", 1);
    setenv("KS_ARM_SYSROOT", "/opt/ni/sysroot", 1);
    setenv("KS_ARM_FLAGS", "-DMYRIO -O3", 1);
    auto withEnv = detectToolchains();
    unsetenv("KS_ARM_CC");
    unsetenv("KS_ARM_SYSROOT");
    unsetenv("KS_ARM_FLAGS");
    ASSERT_GE(withEnv.size(), 2u);
    EXPECT_EQ(withEnv.front().compiler, "/opt/ni/arm-nilrt-linux-gnueabi-gcc");
    EXPECT_EQ(withEnv.front().kind, ToolchainKind::NiLinuxRt);
    EXPECT_EQ(withEnv.front().sysroot, "/opt/ni/sysroot");
    EXPECT_EQ(withEnv.front().extraFlags, (std::vector<std::string>{"-DMYRIO", "-O3"}));
}

namespace {

/** A minimal nav runtime layout (real nav headers, a tiny main) so the builder is tested alone. */
struct FakeNav {
    QTemporaryDir dir;
    FakeNav()
    {
        QDir d(dir.path());
        d.mkpath("src");
        d.mkpath("port/myrio");
        QFile::link(QStringLiteral(KS_TEST_SOURCE_DIR) + "/nav/include", dir.path() + "/include");
        QFile m(dir.path() + "/port/myrio/main.c");
        m.open(QIODevice::WriteOnly);
        m.write("#include <stdio.h>\n#include \"kobukiNavigationStatechart.h\"\n"
                "int main(void) {\n  KobukiSensors_t s = {0}; accelerometer_t a = {0, 0, 1};\n"
                "  int16_t l = 0, r = 0;\n"
                "  KobukiNavigationStatechart(200, 0, 0, s, a, &r, &l, false);\n"
                "  printf(\"left=%d right=%d\\n\", l, r);\n  return 0;\n}\n");
    }
};

std::string writeController(const QString &dir, const QString &name, const QByteArray &body)
{
    QFile f(dir + "/" + name);
    f.open(QIODevice::WriteOnly);
    f.write(body);
    return (dir + "/" + name).toStdString();
}

const QByteArray kGoodController =
    "#include \"KobukiNavigationStateChart.h\"\n"   // wrong case, as on Windows
    "#include \"filter.h\"\n"
    "void KobukiNavigationStatechart(const int16_t maxWheelSpeed, const int32_t netDistance,\n"
    "    const int32_t netAngle, const KobukiSensors_t sensors, const accelerometer_t accelAxes,\n"
    "    int16_t *const pRightWheelSpeed, int16_t *const pLeftWheelSpeed, const bool isSimulator)\n"
    "{\n  (void)netDistance; (void)netAngle; (void)sensors; (void)accelAxes; (void)isSimulator;\n"
    "  *pLeftWheelSpeed = half(maxWheelSpeed); *pRightWheelSpeed = -half(maxWheelSpeed);\n}\n";

} // namespace

TEST(RobotBuild, BuildsAStaticArmBinaryThatRunsUnderQemuCortexA9)
{
    FakeNav nav;
    QTemporaryDir student;
    const std::string ctl = writeController(student.path(), "ctl.c", kGoodController);
    writeController(student.path(), "filter.h", "int16_t half(int16_t v);\n");
    writeController(student.path(), "filter.c", "#include \"filter.h\"\nint16_t half(int16_t v) { return (int16_t)(v / 2); }\n");
    writeController(student.path(), "other_controller.c", "void KobukiNavigationStatechart(void) {}\n");

    RobotBuildRequest req;
    req.controller = ctl;
    req.output = (student.path() + "/out/robot").toStdString();
    req.navDir = nav.dir.path().toStdString();
    RobotBuildResult r = buildRobot(req);
    ASSERT_TRUE(r.status.ok()) << r.status.describe() << "\n" << r.compilerOutput;
    EXPECT_EQ(std::count_if(r.sources.begin(), r.sources.end(),
                            [](const std::string &s) { return s.find("other_controller") != std::string::npos; }),
              0) << "another controller beside the student's file is not linked in";
    EXPECT_EQ(std::count_if(r.sources.begin(), r.sources.end(),
                            [](const std::string &s) { return s.find("filter.c") != std::string::npos; }),
              1) << "the student's helper .c beside the controller is linked in";

    std::string file = ks::test::runProgram("file", {QString::fromStdString(req.output)});
    EXPECT_NE(file.find("ARM"), std::string::npos) << file;
    EXPECT_NE(file.find("statically linked"), std::string::npos) << file;
    int rc = 0;
    std::string out = ks::test::runProgram("qemu-arm", {"-cpu", "cortex-a9", QString::fromStdString(req.output)}, &rc);
    EXPECT_EQ(rc, 0) << out;
    EXPECT_EQ(out, "left=100 right=-100\n") << "the controller ran on the emulated Cortex-A9";
}

TEST(RobotBuild, CompileErrorsComeBackWithTheStudentsFileLineAndColumn)
{
    FakeNav nav;
    QTemporaryDir student;
    QByteArray bad = kGoodController;
    bad.replace("*pLeftWheelSpeed = half", "*pLeftWheelSpeed = halff");
    const std::string ctl = writeController(student.path(), "ctl.c", bad);
    writeController(student.path(), "filter.h", "int16_t half(int16_t v);\n");
    RobotBuildRequest req;
    req.controller = ctl;
    req.output = (student.path() + "/robot").toStdString();
    req.navDir = nav.dir.path().toStdString();
    RobotBuildResult r = buildRobot(req);
    ASSERT_EQ(r.status.kind, ErrorKind::CompileFailed) << r.compilerOutput;
    bool found = false;
    for (const auto &m : r.messages)
        found = found || (m.file == ctl && m.line == 8 && m.column > 0);
    EXPECT_TRUE(found) << "an error at " << ctl << ":8 must be reported; got:\n" << r.compilerOutput;
}

TEST(RobotBuild, BadInputsAreExplained)
{
    RobotBuildRequest req;
    req.controller = "/no/such/ctl.c";
    req.output = "/tmp/x";
    EXPECT_EQ(buildRobot(req).status.kind, ErrorKind::LocalFile);
    QTemporaryDir student;
    req.controller = writeController(student.path(), "empty.c", "int x;\n");
    RobotBuildResult r = buildRobot(req);
    EXPECT_EQ(r.status.kind, ErrorKind::Usage);
    EXPECT_NE(r.status.message.find("KobukiNavigationStatechart"), std::string::npos) << r.status.message;
    Toolchain missing;
    missing.compiler = "/no/such/arm-gcc";
    req.controller = writeController(student.path(), "ctl.c", kGoodController);
    req.toolchain = missing;
    req.navDir = KS_TEST_SOURCE_DIR "/nav";
    EXPECT_EQ(buildRobot(req).status.kind, ErrorKind::Toolchain);
}

TEST(RobotBuild, NiMyRioLibraryReplacesTheStubsAndTheStubHooks)
{
    // A stand-in for NI's "C Support for myRIO" folder, made from nav's compat headers.
    QTemporaryDir ni;
    const QString compat = QStringLiteral(KS_TEST_SOURCE_DIR) + "/nav/compat";
    for (const char *h : {"MyRio.h", "MyRio1900.h", "NiFpga.h"})
        ASSERT_TRUE(QFile::copy(compat + "/" + h, ni.path() + "/" + h));
    ASSERT_TRUE(QFile::copy(compat + "/nifpga_stub.c", ni.path() + "/MyRio.c"));
    writeController(ni.path(), "NiFpga.c", "/* NI's FPGA interface would be here */\n");
    QTemporaryDir student;
    RobotBuildRequest req;
    req.controller = writeController(student.path(), "ctl.c",
                                     QByteArray(kGoodController).replace("#include \"filter.h\"\n", "")
                                         .replace("half(maxWheelSpeed)", "maxWheelSpeed"));
    req.output = (student.path() + "/robot").toStdString();
    req.myRioLibraryDir = ni.path().toStdString();
    RobotBuildResult r = buildRobot(req);
    ASSERT_TRUE(r.status.ok()) << r.status.describe() << "\n" << r.compilerOutput;
    auto has = [&](const char *part) {
        return std::any_of(r.sources.begin(), r.sources.end(),
                           [&](const std::string &s) { return s.find(part) != std::string::npos; });
    };
    EXPECT_TRUE(has("myrio_hooks_ni.c")) << "with NI's library the real hardware hooks are built";
    EXPECT_FALSE(has("myrio_hooks_stub.c")) << "and the stub hooks are not";
    EXPECT_FALSE(has("nav/compat/")) << "NI's MyRio.c replaces nav's stand-ins";
    EXPECT_TRUE(has((ni.path() + "/MyRio.c").toStdString().c_str()));

    req.myRioLibraryDir = student.path().toStdString();
    r = buildRobot(req);
    EXPECT_EQ(r.status.kind, ErrorKind::LocalFile);
    EXPECT_NE(r.status.message.find("MyRio.h"), std::string::npos)
        << "a wrong NI folder names the missing file: " << r.status.message;
}

TEST(RobotBuild, ObjectCacheCompilesTheRuntimeOnceAndAHostBuildRunsHere)
{
    const Toolchain host = hostToolchain();
    ASSERT_TRUE(host.valid()) << "a host C compiler (gcc) must be installed";
    EXPECT_EQ(host.kind, ToolchainKind::Host);
    QTemporaryDir dir;
    RobotBuildRequest req;
    req.controller = KS_TEST_SOURCE_DIR "/resources/controllers/template.c";
    req.toolchain = host;
    req.includeSiblings = false;
    req.objectCacheDir = (dir.path() + "/cache").toStdString();
    req.output = (dir.path() + "/first").toStdString();
    const RobotBuildResult first = buildRobot(req);
    ASSERT_TRUE(first.status.ok()) << first.status.describe() << '\n' << first.compilerOutput;
    EXPECT_EQ(first.cachedObjects, 0) << "an empty cache reuses nothing";
    const size_t runtimeSources = first.sources.size() - 1;
    EXPECT_EQ(size_t(QDir(dir.path() + "/cache").entryList({"*.o"}, QDir::Files).size()), runtimeSources)
        << "every runtime source must leave one object in the cache (and no temporary file)";

    req.output = (dir.path() + "/second").toStdString();
    const RobotBuildResult second = buildRobot(req);
    ASSERT_TRUE(second.status.ok()) << second.status.describe();
    EXPECT_EQ(size_t(second.cachedObjects), runtimeSources) << "a second build must reuse every runtime object";
    int rc = 0;
    const std::string help = ks::test::runProgram(QString::fromStdString(req.output), {"--help"}, &rc);
    EXPECT_EQ(rc, 0) << "the host build must run on this machine: " << help;
    EXPECT_NE(help.find("--serial"), std::string::npos) << help;

    req.toolchain.extraFlags = {"-DKS_TEST_OTHER_FLAGS=1"};
    req.output = (dir.path() + "/third").toStdString();
    const RobotBuildResult third = buildRobot(req);
    ASSERT_TRUE(third.status.ok()) << third.status.describe();
    EXPECT_EQ(third.cachedObjects, 0) << "other flags must not reuse objects compiled with different ones";
}
