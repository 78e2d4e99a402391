// The compile of student code is confined: an include (or .incbin) of a file outside the
// submission never shows that file's lines - not in the build's diagnostics, not in `run`, not in
// `grade`'s table, JUnit or Gradescope output - and the error names the file and line.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "ks/sim/isolation/isolated_run.h"
#include "ks/student_build/build.h"
#include "ks/student_build/confine.h"
#include "ks/student_build/flags.h"
#include "ks/student_build/process.h"
#include "temp_folder.h"

namespace fs = std::filesystem;
namespace sb = ks::student_build;
using ks::sim::test::TempFolder;

namespace {

const fs::path kCompileFixtures = fs::path(KS_TEST_SOURCE_DIR) / "tests/fixtures/controllers/hostile/compile";

std::string readText(const fs::path &p)
{
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string listed(const sb::Diagnostics &d)
{
    std::string out;
    for (const auto &x : d)
        out += x.format() + "\n";
    return out;
}

/**
 * A class folder with one student whose controller is a hostile fixture, and a secret file
 * beside the class (outside every submission) holding a random marker the test looks for.
 */
struct Attack {
    TempFolder tmp;
    std::string marker;
    fs::path secret, student, controller;

    explicit Attack(const std::string &fixture)
    {
        std::random_device rd;
        marker = "KS_SECRET_" + std::to_string(rd()) + std::to_string(rd());
        // Lines a compiler would quote in its errors: the marker is on every one.
        secret = tmp.write("secret.h", marker + " is the password;\nroot:" + marker + ":0:0\n");
        student = tmp.path() / "class" / "alice";
        std::string text = readText(kCompileFixtures / fixture);
        for (size_t at; (at = text.find("@SECRET@")) != std::string::npos;)
            text.replace(at, 8, secret.string());
        controller = tmp.write("class/alice/kobukiNavigationStatechart.c", text);
        fs::copy_file(secret, tmp.path() / "class" / "secret.h");   // what ../secret.h reaches
    }
};

void expectRefused(const std::string &fixture, int line, const std::string &message)
{
    SCOPED_TRACE(fixture);
    Attack a(fixture);
    if (fixture == "include_link.c")
        fs::create_symlink(a.secret, a.student / "helpers.h");
    ::setenv("KS_COMPILE_TEST_MARKER", a.marker.c_str(), 1);   // what /proc/self/environ would show
    sb::ModuleBuild b = sb::buildModule(a.controller.string());
    const std::string all = listed(b.diagnostics) + b.compilerOutput;
    EXPECT_FALSE(b.ok) << all;
    ASSERT_FALSE(b.diagnostics.empty());
    EXPECT_EQ(b.diagnostics.front().file, a.controller.string()) << all;
    EXPECT_EQ(b.diagnostics.front().line, line) << all;
    EXPECT_NE(b.diagnostics.front().message.find(message), std::string::npos) << all;
    EXPECT_EQ(all.find(a.marker), std::string::npos) << "the secret leaked:\n" << all;
    sb::discardBuild(b);
    ::unsetenv("KS_COMPILE_TEST_MARKER");
}

} // namespace

// The attacks are real: the same file given to an unconfined compiler prints the secret's lines.
TEST(CompileSandbox, TheFixturesLeakTheSecretWithoutTheSandbox)
{
    for (const char *fixture : {"include_absolute.c", "include_parent.c", "include_computed.c", "include_spliced.c"}) {
        SCOPED_TRACE(fixture);
        Attack a(fixture);
        const auto r = sb::runProcess({"cc", "-fsyntax-only", "-I", (fs::path(sb::navRuntimeDir()) / "include").string(),
                                       a.controller.string()},
                                      60000);
        ASSERT_TRUE(r.started) << r.output;
        EXPECT_NE(r.output.find(a.marker), std::string::npos) << r.output;
    }
}

TEST(CompileSandbox, AnAbsoluteIncludeOutsideTheFolderIsRefusedWithFileAndLine)
{
    expectRefused("include_absolute.c", 4, "reads a file outside the submission folder");
}

TEST(CompileSandbox, AParentPathIncludeIsRefused)
{
    expectRefused("include_parent.c", 4, "#include \"../secret.h\" reads a file outside the submission folder (a ../ path)");
}

TEST(CompileSandbox, ALinkToAHeaderOutsideTheFolderIsRefused)
{
    // helpers.h is read by the shim itself (outside the compiler): it is refused before any copy.
    Attack a("include_link.c");
    fs::create_symlink(a.secret, a.student / "helpers.h");
    sb::ModuleBuild b = sb::buildModule(a.controller.string());
    const std::string all = listed(b.diagnostics) + b.compilerOutput;
    EXPECT_FALSE(b.ok);
    ASSERT_FALSE(b.diagnostics.empty());
    EXPECT_EQ(b.diagnostics.front().file, (a.student / "helpers.h").string()) << all;
    EXPECT_NE(b.diagnostics.front().message.find("a link to a file outside the submission folder"),
              std::string::npos) << all;
    EXPECT_EQ(all.find(a.marker), std::string::npos) << all;
    sb::discardBuild(b);
}

TEST(CompileSandbox, AControllerThatIsALinkOutsideIsRefused)
{
    Attack a("include_link.c");
    fs::remove(a.controller);
    fs::create_symlink(a.secret, a.controller);
    sb::ModuleBuild b = sb::buildModule(a.controller.string());
    const std::string all = listed(b.diagnostics) + b.compilerOutput;
    EXPECT_FALSE(b.ok);
    ASSERT_FALSE(b.diagnostics.empty());
    EXPECT_NE(b.diagnostics.front().message.find("a link to a file outside the submission folder"),
              std::string::npos) << all;
    EXPECT_EQ(all.find(a.marker), std::string::npos) << all;
    sb::discardBuild(b);
}

TEST(CompileSandbox, TheProcessEnvironmentIsNotIncluded)
{
    expectRefused("include_environ.c", 4, "#include \"/proc/self/environ\" reads a file outside the submission folder");
}

TEST(CompileSandbox, ASplicedIncludeIsRefused)
{
    expectRefused("include_spliced.c", 5, "an #include split over lines with a backslash cannot be checked");
}

TEST(CompileSandbox, AnAssemblerIncbinIsRefused)
{
    expectRefused("incbin.c", 4, "the assembler directive '.incbin' reads a file");
}

// A computed include passes the shim's line check: the confined compiler (Landlock) cannot open it.
TEST(CompileSandbox, TheConfinedCompilerCannotReadAComputedInclude)
{
    if (!sb::compilerConfinementAvailable())
        GTEST_SKIP() << sb::compilerConfinementNote();
    Attack a("include_computed.c");
    sb::ModuleBuild b = sb::buildModule(a.controller.string());
    const std::string all = listed(b.diagnostics) + b.compilerOutput;
    EXPECT_FALSE(b.ok) << all;
    bool named = false;
    for (const auto &d : b.diagnostics)
        named = named || (d.file == a.controller.string() && (d.line == 4 || d.line == 5) &&   // the macro or its use
                          d.message.find("Permission denied") != std::string::npos);
    EXPECT_TRUE(named) << all;
    EXPECT_EQ(all.find(a.marker), std::string::npos) << all;
    sb::discardBuild(b);

    // The compile check (editor/codegen) and the robot build run the same confined compiler.
    const sb::SyntaxCheck check =
        sb::checkSyntax(a.controller.string(), "cc", {}, {(fs::path(sb::navRuntimeDir()) / "include").string()});
    EXPECT_TRUE(check.started);
    EXPECT_FALSE(check.ok) << check.output;
    EXPECT_NE(check.output.find("Permission denied"), std::string::npos) << check.output;
    EXPECT_EQ(check.output.find(a.marker), std::string::npos) << check.output;

    sb::RobotProgramRequest req;
    req.controller = a.controller.string();
    req.output = (a.tmp.path() / "robot").string();
    req.toolchain = sb::hostToolchain();
    const sb::RobotProgramBuild robot = sb::buildRobotProgram(req);
    EXPECT_EQ(robot.failure, sb::RobotBuildFailure::CompileFailed) << robot.message;
    EXPECT_NE(robot.compilerOutput.find("Permission denied"), std::string::npos) << robot.compilerOutput;
    EXPECT_EQ((robot.message + robot.compilerOutput + listed(robot.diagnostics)).find(a.marker), std::string::npos);
    EXPECT_FALSE(fs::exists(req.output));
}

// Without Landlock (an older kernel, simulated) the shim refuses computed includes itself.
TEST(CompileSandbox, WithoutLandlockAComputedIncludeIsRefused)
{
    ::setenv("KS_TEST_COMPILER_NO_LANDLOCK", "1", 1);
    EXPECT_FALSE(sb::compilerConfinementAvailable());
    EXPECT_NE(sb::compilerConfinementNote().find("without Landlock"), std::string::npos);
    expectRefused("include_computed.c", 5, "a computed #include (a macro name) cannot be checked on this system");
    ::unsetenv("KS_TEST_COMPILER_NO_LANDLOCK");
}

// The confinement is not in the way of a normal build: system headers, libm, the linker, and the
// robot program (written into the build folder, then copied out).
TEST(CompileSandbox, AConfinedBuildOfANormalControllerWorks)
{
    TempFolder tmp;
    const fs::path c = tmp.write("ok/kobukiNavigationStatechart.c",
                                 "#include <math.h>\n#include <stdio.h>\n#include \"kobukiNavigationStatechart.h\"\n"
                                 "#include \"helpers.h\"\n"
                                 "void KobukiNavigationStatechart(const int16_t maxWheelSpeed, const int32_t netDistance,\n"
                                 "    const int32_t netAngle, const KobukiSensors_t sensors, const accelerometer_t accelAxes,\n"
                                 "    int16_t *const pRightWheelSpeed, int16_t *const pLeftWheelSpeed, const bool isSimulator)\n"
                                 "{ *pRightWheelSpeed = (int16_t)(HALF * sqrt((double)maxWheelSpeed));\n"
                                 "  *pLeftWheelSpeed = 0; }\n");
    tmp.write("ok/helpers.h", "#define HALF 0.5\n");
    sb::ModuleBuild b = sb::buildModule(c.string());
    EXPECT_TRUE(b.ok) << listed(b.diagnostics) << b.compilerOutput;
    EXPECT_TRUE(fs::is_regular_file(b.modulePath));
    sb::discardBuild(b);

    sb::RobotProgramRequest req;
    req.controller = c.string();
    req.output = (tmp.path() / "out" / "robot").string();
    req.toolchain = sb::hostToolchain();
    const sb::RobotProgramBuild robot = sb::buildRobotProgram(req);
    EXPECT_TRUE(robot.ok()) << robot.message << "\n" << robot.compilerOutput;
    EXPECT_TRUE(fs::is_regular_file(req.output));
    EXPECT_NE(fs::status(req.output).permissions() & fs::perms::owner_exec, fs::perms::none);
}

// Through the real binary: `run` and `grade` (single, batch; table, JUnit, Gradescope, CSV) say
// what was refused and where, and never show the secret.
TEST(CompileSandbox, RunAndGradeReportsNameTheRefusalAndNeverShowTheSecret)
{
    Attack a("include_absolute.c");
    const std::string exe = KS_CLI_EXE;
    const fs::path out = a.tmp.path() / "reports";
    fs::create_directories(out);
    const std::string where = a.controller.string() + ":4:";

    const auto run = sb::runProcess({exe, "run", a.controller.string(), "--duration", "2"}, 300000);
    ASSERT_TRUE(run.started) << run.output;
    EXPECT_EQ(run.exitCode, 2) << run.output;
    EXPECT_NE(run.output.find(where), std::string::npos) << run.output;
    EXPECT_NE(run.output.find("reads a file outside the submission folder"), std::string::npos) << run.output;
    EXPECT_EQ(run.output.find(a.marker), std::string::npos) << run.output;

    const auto single = sb::runProcess({exe, "grade", a.controller.string(), "--scenario", "open-floor", "--seeds", "1",
                                        "--junit", (out / "single.xml").string(), "--gradescope",
                                        (out / "single.json").string()},
                                       300000);
    ASSERT_TRUE(single.started) << single.output;
    EXPECT_EQ(single.exitCode, 2) << single.output;
    EXPECT_NE(single.output.find(where), std::string::npos) << single.output;
    EXPECT_EQ(single.output.find(a.marker), std::string::npos) << single.output;

    const auto batch = sb::runProcess({exe, "grade", (a.tmp.path() / "class").string(), "--scenario", "open-floor",
                                       "--seeds", "1", "--junit", (out / "batch.xml").string(), "--json",
                                       (out / "batch.json").string(), "--csv", (out / "class.csv").string()},
                                      300000);
    ASSERT_TRUE(batch.started) << batch.output;
    EXPECT_EQ(batch.exitCode, 1) << batch.output;
    EXPECT_NE(batch.output.find("alice"), std::string::npos) << batch.output;
    EXPECT_EQ(batch.output.find(a.marker), std::string::npos) << batch.output;
    int reports = 0;
    for (const auto &e : fs::recursive_directory_iterator(out)) {
        if (!e.is_regular_file())
            continue;
        ++reports;
        const std::string text = readText(e.path());
        EXPECT_EQ(text.find(a.marker), std::string::npos) << e.path() << ":\n" << text;
    }
    // The batch's reports exist and say why alice scored nothing.
    EXPECT_GE(reports, 5);
    ASSERT_TRUE(fs::exists(out / "batch.json"));
    EXPECT_NE(readText(out / "batch.json").find("outside the submission folder"), std::string::npos)
        << readText(out / "batch.json");
}
