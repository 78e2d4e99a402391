// student_compile_test.cpp - the student compile rule (ks/student_flags.h) builds a course-style
// controller unchanged: for the host, and for ARM linked against the ARM runtime libraries.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "ks/student_flags.h"

namespace {

const std::string kController = std::string(KS_TEST_SOURCE_DIR) +
                                "/tests/nav/data/course_style_controller.c";

// Runs a shell command; returns its exit code and combined output.
std::pair<int, std::string> sh(const std::string &cmd)
{
    std::string out;
    FILE *p = popen((cmd + " 2>&1").c_str(), "r");
    if (!p)
        return {-1, "popen failed"};
    char buf[512];
    while (fgets(buf, sizeof(buf), p))
        out += buf;
    const int status = pclose(p);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// True when readelf says: an ARM ELF file without a dynamic section (statically linked).
bool isStaticArm(const std::string &path)
{
    if (std::string(KS_ARM_READELF).empty())
        return false;
    auto [hcode, header] = sh(std::string(KS_ARM_READELF) + " -h " + path);
    auto [dcode, dynamic] = sh(std::string(KS_ARM_READELF) + " -d " + path);
    const size_t machine = header.find("Machine:");
    return hcode == 0 && machine != std::string::npos &&
           header.find("ARM", machine) < header.find('\n', machine) &&
           dynamic.find("There is no dynamic section") != std::string::npos;
}

std::string includes()
{
    return std::string(" -I") + KS_NAV_INCLUDE_DIR + " -I" + KS_NAV_COMPAT_INCLUDE_DIR + " ";
}

TEST(navStudentCompile, CourseStyleControllerCompilesOnTheHost)
{
    const std::string obj = std::string(KS_TEST_BINARY_DIR) + "/nav_student_host.o";
    auto [code, out] = sh(std::string(KS_HOST_CC) + " " + KS_STUDENT_C_FLAGS +
                          " -Wall -Wextra -Werror" + includes() + "-c " + kController + " -o " + obj);
    EXPECT_EQ(code, 0) << "a course-style controller must compile with the student flags:\n" << out;
}

TEST(navStudentCompile, WithoutTheForcedIncludesTypeMacrosBreakTheBuild)
{
    // Why the rule has "-include stdint.h": `#define int16_t short` before <stdint.h> would turn
    // its typedef into `typedef ... short;`.
    const std::string obj = std::string(KS_TEST_BINARY_DIR) + "/nav_student_noinc.o";
    auto [code, out] = sh(std::string(KS_HOST_CC) + " -std=gnu99" + includes() + "-c " +
                          kController + " -o " + obj);
    EXPECT_NE(code, 0) << "the course file was expected to need the forced includes";
}

TEST(navStudentCompile, CourseStyleControllerLinksForArmAndRuns)
{
    ASSERT_FALSE(std::string(KS_ARM_CC).empty())
        << "arm-linux-gnueabi-gcc was not found when CMake configured: the ARM build cannot be "
           "tested (install gcc-arm-linux-gnueabi and libc6-dev-armel-cross)";
    const std::string exe = std::string(KS_TEST_BINARY_DIR) + "/nav_student_robot_arm";
    const std::string cmd = std::string(KS_ARM_CC) + " " + KS_STUDENT_C_FLAGS + " " +
                            KS_ARM_C_FLAGS + " -Wall -Wextra -Werror" + includes() + kController +
                            " " + KS_ARM_LINK_FLAGS + " -L" + KS_ARM_BUILD_DIR + " " + KS_ARM_LIBS +
                            " -o " + exe;
    auto [code, out] = sh(cmd);
    ASSERT_EQ(code, 0) << "the ARM link of a course-style controller failed:\n" << cmd << "\n" << out;
    EXPECT_TRUE(isStaticArm(exe)) << exe << " must be a static ARM executable";
    ASSERT_FALSE(std::string(KS_QEMU_ARM).empty()) << "qemu-arm was not found (install qemu-user)";
    auto [hcode, help] = sh(std::string(KS_QEMU_ARM) + " -cpu cortex-a9 " + exe + " --help");
    EXPECT_EQ(hcode, 0) << help;
    EXPECT_NE(help.find("Usage: kobuki-robot"), std::string::npos)
        << "the linked program must be the robot runtime around the student's function:\n" << help;
}

}  // namespace

namespace {

TEST(navArmBuild, KobukiRobotIsAStaticArmv7SoftFloatBinary)
{
    ASSERT_FALSE(std::string(KS_ARM_ROBOT).empty())
        << "the ARM kobuki-robot was not built (arm-linux-gnueabi-gcc missing at configure time)";
    ASSERT_FALSE(std::string(KS_ARM_READELF).empty()) << "arm-linux-gnueabi-readelf not found";
    auto [code, attrs] = sh(std::string(KS_ARM_READELF) + " -A " + KS_ARM_ROBOT);
    ASSERT_EQ(code, 0) << attrs;
    EXPECT_NE(attrs.find("Tag_CPU_arch: v7"), std::string::npos)
        << "kobuki-robot must target ARMv7-A (the myRIO's Cortex-A9):\n" << attrs;
    EXPECT_NE(attrs.find("Tag_FP_arch: VFPv3"), std::string::npos) << attrs;
    EXPECT_EQ(attrs.find("Tag_ABI_VFP_args"), std::string::npos)
        << "kobuki-robot must use the soft-float calling convention (softfp), as NI's libraries:\n"
        << attrs;
    EXPECT_TRUE(isStaticArm(KS_ARM_ROBOT))
        << "kobuki-robot must be statically linked: a dynamic binary cannot start on NI Linux "
           "RT's old glibc";
}

}  // namespace
