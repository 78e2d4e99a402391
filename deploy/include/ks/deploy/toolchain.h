// ks/deploy/toolchain.h - ARM cross compilers for the myRIO: detection, settings, diagnostics parsing.
#pragma once

#include <string>
#include <vector>

namespace ks::deploy {

/** Which family a compiler belongs to (changes only defaults, never the flags' meaning). */
enum class ToolchainKind {
    Debian,   ///< Debian/Ubuntu gcc-arm-linux-gnueabi (with libc6-dev-armel-cross)
    NiLinuxRt,///< NI's arm-nilrt-linux-gnueabi-gcc with its cortexa9-vfpv3 sysroot
    Custom,   ///< any other compiler the user named
    Host,     ///< this machine's own C compiler: a robot program for the virtual Kobuki here
};

/** A cross compiler setting: everything configurable about it. */
struct Toolchain {
    ToolchainKind kind = ToolchainKind::Custom;
    std::string compiler;                ///< path or command name of the C compiler
    std::string sysroot;                 ///< --sysroot value, empty for none
    std::vector<std::string> extraFlags; ///< appended after the standard flags (e.g. "-DMYRIO")
    std::string label;                   ///< human name, e.g. "Debian arm-linux-gnueabi-gcc 12.2"

    bool valid() const { return !compiler.empty(); }
};

/** The myRIO 1900's target flags: ARMv7-A, Cortex-A9, VFPv3, soft-float ABI. */
std::vector<std::string> myRioTargetFlags();

/**
 * Finds installed cross compilers, best first: KS_ARM_CC (with KS_ARM_SYSROOT) when set, then
 * arm-linux-gnueabi-gcc and arm-nilrt-linux-gnueabi-gcc on PATH, then NI's usual install folders
 * (/usr/local/oecore-x86_64/..., C:/build/<year>/arm/...). Never runs the compilers.
 */
std::vector<Toolchain> detectToolchains();

/** The first detected toolchain, or an invalid one. */
Toolchain defaultToolchain();

/**
 * This machine's C compiler (env CC, else cc/gcc on PATH) as a Host toolchain: buildRobot() then
 * leaves out the myRIO flags and -static, so the program runs here against the virtual Kobuki.
 * Invalid when no compiler is found.
 */
Toolchain hostToolchain();

/** Severity of a compiler message. */
enum class MessageSeverity { Error, Warning, Note };

/** One compiler or linker message, clickable: file, 1-based line and column (0 = unknown). */
struct CompilerMessage {
    MessageSeverity severity = MessageSeverity::Error;
    std::string file;
    int line = 0;
    int column = 0;
    std::string message;

    /** "file:line:column: error: message", the form editors and terminals make clickable. */
    std::string format() const;
};

/**
 * Parses gcc/ld output into messages: "file:line:col: error|warning|note: text", "file:line: ...",
 * linker "file.c:(.text+0x1c): undefined reference to `f'" and "collect2"/"ld" errors without a
 * location. Context lines (source excerpts, carets, "In function") are skipped. The linker names
 * sources by base name: sources (full paths of the compiled files) resolves them, and the line of
 * an undefined symbol's first use is looked up in that file.
 */
std::vector<CompilerMessage> parseCompilerOutput(const std::string &output,
                                                 const std::vector<std::string> &sources = {});

} // namespace ks::deploy
