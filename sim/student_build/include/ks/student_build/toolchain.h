// ks/student_build/toolchain.h - C compilers for the robot program: the myRIO cross compilers and the host's.
#pragma once

#include <string>
#include <vector>

namespace ks::student_build {

/** Which family a compiler belongs to (changes only defaults, never the flags' meaning). */
enum class ToolchainKind {
    Debian,   ///< Debian/Ubuntu gcc-arm-linux-gnueabi (with libc6-dev-armel-cross)
    NiLinuxRt,///< NI's arm-nilrt-linux-gnueabi-gcc with its cortexa9-vfpv3 sysroot
    Custom,   ///< any other compiler the user named
    Host,     ///< this machine's own C compiler: a robot program for the virtual Kobuki here
};

/** A compiler setting: everything configurable about it. */
struct Toolchain {
    ToolchainKind kind = ToolchainKind::Custom;
    std::string compiler;                ///< path or command name of the C compiler
    std::string sysroot;                 ///< --sysroot value, empty for none
    std::vector<std::string> extraFlags; ///< appended after the standard flags (e.g. "-DMYRIO")
    std::string label;                   ///< human name, e.g. "Debian arm-linux-gnueabi-gcc 12.2"

    bool valid() const { return !compiler.empty(); }
};

/**
 * Finds installed cross compilers, best first: KS_ARM_CC (with KS_ARM_SYSROOT, KS_ARM_FLAGS)
 * when set, then arm-linux-gnueabi-gcc and arm-nilrt-linux-gnueabi-gcc on PATH, then NI's usual
 * install folders (/usr/local/oecore-x86_64/..., C:/build/<year>/arm/...). Never runs them.
 */
std::vector<Toolchain> detectToolchains();

/** The first detected cross toolchain, or an invalid one. */
Toolchain defaultToolchain();

/**
 * This machine's C compiler (env CC, else cc/gcc on PATH) as a Host toolchain: the robot program
 * is then built without the myRIO flags and -static, to run here against the virtual Kobuki.
 * Invalid when no compiler is found.
 */
Toolchain hostToolchain();

/** Full path of an executable: name as is when it contains a '/', else looked up on PATH; empty if none. */
std::string findExecutable(const std::string &name);

} // namespace ks::student_build
