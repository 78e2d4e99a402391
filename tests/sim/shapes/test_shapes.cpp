// The shapes course files take: each builds through ks::student_build for the simulator (and runs
// there with the right values) and for the robot (static ARMv7 softfp, right values on an ARM
// harness under qemu-arm -cpu cortex-a9, and on the host); unfinished files fail alike in both.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "ks/sim/isolation/isolated_run.h"
#include "ks/sim/world.h"
#include "ks/student_build/build.h"
#include "ks/student_build/process.h"
#include "ks/student_build/toolchain.h"

namespace fs = std::filesystem;
namespace sb = ks::student_build;
using namespace ks::sim;

namespace {

const fs::path kShapes = fs::path(KS_TEST_SOURCE_DIR) / "tests/fixtures/controllers/shapes";

/** One submission shape: its folder, its controller file and what the tool does with it. */
struct Shape {
    const char *folder;
    const char *controller;
    int warnings;        ///< C4028-style warnings expected (one per differing parameter)
    bool adapted;        ///< called through the generated parameter adapter
    bool console;        ///< prints on the first call
};

/**
 * Every shape's controller computes, from the course inputs: right = maxWheelSpeed / 2 (100; the
 * 7-parameter one writes 100), left = 50 in the simulator, else 70 + (netAngle < 0) +
 * 2 * (netDistance > 1000): the harness calls it with (200, 1234, -45, ..., false) -> left 73.
 */
const Shape kShapeList[] = {
    {"own_sensor_header", "kobukiNavigationStatechart.c", 0, false, false},
    {"modified_statechart_header", "KobukiNavigationStatechart.c", 0, false, false},
    {"redefined_sensor_types", "kobukiNavigationStatechart.c", 0, false, false},
    {"sensor_header_lowercase", "controller.c", 0, false, false},
    {"myrio_from_header", "kobukiNavigationStatechart.c", 0, false, false},
    {"myrio_include_paths", "statechart.c", 0, false, false},
    {"int_width_params", "kobukiNavigationStatechart.c", 1, true, false},
    {"int_width_pointers", "kobukiNavigationStatechart.c", 5, true, false},
    {"seven_params", "kobukiNavigationStatechart.c", 0, true, false},
    {"windows_crlf", "kobukiNavigationStatechart.c", 0, false, false},
    {"type_macros", "kobukiNavigationStatechart.c", 0, false, false},
    {"upper_case_headers", "KobukiNavigationStatechart.c", 0, false, false},
    {"printf_without_stdio", "kobukiNavigationStatechart.c", 0, false, true},
};

std::string pathOf(const Shape &s)
{
    return (kShapes / s.folder / s.controller).string();
}

std::string listed(const sb::Diagnostics &d, const std::string &raw = {})
{
    std::string out;
    for (const auto &x : d)
        out += x.format() + "\n";
    return out + raw;
}

int countOf(const sb::Diagnostics &d, sb::Severity s)
{
    return int(std::count_if(d.begin(), d.end(), [&](const sb::Diagnostic &x) { return x.severity == s; }));
}

/** A temp folder removed at the end of the test. */
struct TempFolder {
    fs::path path;
    TempFolder()
    {
        std::string t = (fs::temp_directory_path() / "ks-shapes-XXXXXX").string();
        path = mkdtemp(t.data());
    }
    ~TempFolder() { fs::remove_all(path); }
};

/**
 * A nav folder whose "runtime" is a harness main(): it calls the controller once with fixed
 * inputs and prints the outputs and a guard word after them (an int written through an int16_t
 * pointer would overwrite it). The course headers and the myRIO layer are the real ones.
 */
struct HarnessNav {
    TempFolder dir;
    HarnessNav()
    {
        const fs::path nav = fs::path(KS_TEST_SOURCE_DIR) / "nav";
        fs::create_directory_symlink(nav / "include", dir.path / "include");
        fs::create_directory_symlink(nav / "compat", dir.path / "compat");
        fs::create_directories(dir.path / "port/myrio");
        std::ofstream(dir.path / "port/myrio/harness_main.c")
            << "#include <stdio.h>\n#include <string.h>\n#include \"kobukiNavigationStatechart.h\"\n"
               "int main(void)\n{\n"
               "    KobukiSensors_t s;\n    accelerometer_t a = {0.0, 0.0, 1.0};\n"
               "    struct { int16_t right, left, guard; } out = {-1, -1, 12345};\n"
               "    memset(&s, 0, sizeof s);\n    s.bumps_wheelDrops.bumpLeft = true;\n"
               "    KobukiNavigationStatechart(200, 1234, -45, s, a, &out.right, &out.left, false);\n"
               "    printf(\"right=%d left=%d guard=%d\\n\", out.right, out.left, out.guard);\n"
               "    return 0;\n}\n";
    }
};

const char *kHarnessExpected = "right=100 left=73 guard=12345\n";

std::string armTool(const char *name)
{
    return sb::findExecutable(name);
}

std::string objectCache()
{
    return (fs::path(KS_TEST_BINARY_DIR) / "test-shape-objects").string();
}

class ShapeTest : public ::testing::TestWithParam<Shape> {};

TEST_P(ShapeTest, BuildsForTheSimulatorAndRunsWithTheRightValues)
{
    const Shape &shape = GetParam();
    ControllerBuild b = buildController(pathOf(shape));
    ASSERT_TRUE(b.ok) << shape.folder << " must build for the simulator:\n"
                      << listed(b.diagnostics, b.compilerOutput);
    EXPECT_EQ(b.adapted, shape.adapted) << listed(b.diagnostics);
    EXPECT_EQ(countOf(b.diagnostics, sb::Severity::Warning), shape.warnings) << listed(b.diagnostics);
    for (const auto &d : b.diagnostics)
        EXPECT_EQ(d.file, pathOf(shape)) << "a diagnostic names another file: " << d.format();
    RunSpec spec;
    spec.worldPath = (fs::path(resourcesDir()) / "worlds" / "empty.json").string();
    spec.duration_s = 2.0;
    RunOutcome o = runIsolated(b, spec);
    discardBuild(b);
    ASSERT_EQ(o.end, RunEnd::Completed) << shape.folder << ": " << o.message;
    ASSERT_FALSE(o.rows.empty());
    EXPECT_EQ(o.rows.back().rightCmd_mm_s, 100) << shape.folder << ": right = maxWheelSpeed / 2";
    EXPECT_EQ(o.rows.back().leftCmd_mm_s, 50) << shape.folder << ": left = 50 when isSimulator";
    if (shape.console) {
        ASSERT_FALSE(o.console.empty()) << "printf without <stdio.h> must reach the console";
        EXPECT_EQ(o.console.front().text, "first call: max 200 mm/s");
    }
}

TEST_P(ShapeTest, BuildsForTheRobotAsAStaticArmv7SoftFloatProgram)
{
    const Shape &shape = GetParam();
    const sb::Toolchain arm = sb::defaultToolchain();
    ASSERT_TRUE(arm.valid()) << "arm-linux-gnueabi-gcc is installed on this machine (ks.sh)";
    TempFolder out;
    sb::RobotProgramRequest req;
    req.controller = pathOf(shape);
    req.output = (out.path / "kobuki-robot").string();
    req.toolchain = arm;
    req.objectCacheDir = objectCache();
    const sb::RobotProgramBuild r = sb::buildRobotProgram(req);
    ASSERT_TRUE(r.ok()) << shape.folder << " must build for the robot: " << r.message << "\n"
                        << listed(r.diagnostics, r.compilerOutput);
    EXPECT_EQ(r.adapted, shape.adapted);
    EXPECT_EQ(countOf(r.diagnostics, sb::Severity::Warning), shape.warnings)
        << "the robot build must warn exactly as the simulator's:\n" << listed(r.diagnostics);
    const std::string readelf = armTool("arm-linux-gnueabi-readelf");
    ASSERT_FALSE(readelf.empty()) << "arm-linux-gnueabi-readelf not found";
    const auto attrs = sb::runProcess({readelf, "-h", "-A", "-d", req.output});
    ASSERT_TRUE(attrs.ok()) << attrs.output;
    EXPECT_NE(attrs.output.find("Machine:                           ARM"), std::string::npos) << attrs.output;
    EXPECT_NE(attrs.output.find("Tag_CPU_arch: v7"), std::string::npos) << attrs.output;
    EXPECT_NE(attrs.output.find("Tag_FP_arch: VFPv3"), std::string::npos) << attrs.output;
    EXPECT_EQ(attrs.output.find("Tag_ABI_VFP_args"), std::string::npos)
        << "soft-float calling convention (softfp) expected:\n" << attrs.output;
    EXPECT_NE(attrs.output.find("There is no dynamic section"), std::string::npos)
        << "the robot program must be statically linked";
}

TEST_P(ShapeTest, ComputesTheRightValuesOnAnArmHarnessAndOnTheHost)
{
    const Shape &shape = GetParam();
    const std::string qemu = armTool("qemu-arm");
    ASSERT_FALSE(qemu.empty()) << "qemu-arm not found (install qemu-user)";
    HarnessNav nav;
    for (const sb::Toolchain &tc : {sb::defaultToolchain(), sb::hostToolchain()}) {
        ASSERT_TRUE(tc.valid());
        sb::RobotProgramRequest req;
        req.controller = pathOf(shape);
        req.output = (nav.dir.path / (tc.kind == sb::ToolchainKind::Host ? "host" : "arm")).string();
        req.toolchain = tc;
        req.navDir = nav.dir.path.string();
        const sb::RobotProgramBuild r = sb::buildRobotProgram(req);
        ASSERT_TRUE(r.ok()) << shape.folder << " with " << tc.label << ": " << r.message << "\n"
                            << listed(r.diagnostics, r.compilerOutput);
        std::vector<std::string> argv = {req.output};
        if (tc.kind != sb::ToolchainKind::Host)
            argv = {qemu, "-cpu", "cortex-a9", req.output};
        const auto run = sb::runProcess(argv, 60000);
        EXPECT_TRUE(run.ok()) << run.output;
        const std::string expected = kHarnessExpected;
        const std::string last = run.output.size() >= expected.size()
                                     ? run.output.substr(run.output.size() - expected.size())
                                     : run.output;
        EXPECT_EQ(last, expected)
            << shape.folder << " computed other values with " << tc.label
            << " (inputs 200, 1234 mm, -45 deg, isSimulator false)";
    }
}

INSTANTIATE_TEST_SUITE_P(Shapes, ShapeTest, ::testing::ValuesIn(kShapeList),
                         [](const ::testing::TestParamInfo<Shape> &i) { return std::string(i.param.folder); });

/** An unfinished file: where the first error must be. */
struct Unfinished {
    const char *folder;
    int line;
    const char *message;   ///< part of the compiler's own message
};

class UnfinishedTest : public ::testing::TestWithParam<Unfinished> {};

std::vector<std::string> errorsOf(const sb::Diagnostics &d)
{
    std::vector<std::string> out;
    for (const auto &x : d) {
        if (x.severity == sb::Severity::Error)
            out.push_back(x.format());
    }
    return out;
}

TEST_P(UnfinishedTest, FailsWithTheCompilersMessageAtTheStudentsLineIdenticallyInBothBuilds)
{
    const Unfinished &u = GetParam();
    const std::string file = (kShapes / u.folder / "kobukiNavigationStatechart.c").string();
    ControllerBuild host = buildController(file);
    discardBuild(host);
    ASSERT_FALSE(host.ok);
    const std::vector<std::string> hostErrors = errorsOf(host.diagnostics);
    ASSERT_FALSE(hostErrors.empty()) << host.compilerOutput;
    const sb::Diagnostic &first = *std::find_if(host.diagnostics.begin(), host.diagnostics.end(),
                                                [](const sb::Diagnostic &d) { return d.severity == sb::Severity::Error; });
    EXPECT_EQ(first.file, file) << "the error must name the student's file: " << first.format();
    EXPECT_EQ(first.line, u.line) << first.format();
    EXPECT_GT(first.column, 0) << first.format();
    EXPECT_NE(first.message.find(u.message), std::string::npos) << first.format();
    for (const auto &d : host.diagnostics)
        EXPECT_EQ(d.file, file) << "never another file's line: " << d.format();

    TempFolder out;
    sb::RobotProgramRequest req;
    req.controller = file;
    req.output = (out.path / "robot").string();
    req.objectCacheDir = objectCache();
    const sb::RobotProgramBuild arm = sb::buildRobotProgram(req);
    ASSERT_FALSE(arm.ok());
    EXPECT_EQ(arm.failure, sb::RobotBuildFailure::CompileFailed) << arm.message;
    EXPECT_EQ(errorsOf(arm.diagnostics), hostErrors)
        << "the robot build must report the same errors as the simulator's";
    EXPECT_NE(arm.message.find(first.format()), std::string::npos) << arm.message;
}

INSTANTIATE_TEST_SUITE_P(
    Shapes, UnfinishedTest,
    ::testing::Values(Unfinished{"unfinished_brace", 13, "expected declaration or statement at end of input"},
                      Unfinished{"unfinished_statement", 11, "expected expression"},
                      Unfinished{"unfinished_signature", 7, "expected"}),
    [](const ::testing::TestParamInfo<Unfinished> &i) { return std::string(i.param.folder); });

} // namespace
