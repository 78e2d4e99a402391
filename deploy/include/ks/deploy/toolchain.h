// ks/deploy/toolchain.h - ARM cross compilers for the myRIO and clickable compiler messages.
#pragma once

#include <string>
#include <vector>

#include "ks/student_build/flags.h"
#include "ks/student_build/toolchain.h"

namespace ks::deploy {

// The toolchains and the myRIO flags belong to the student build (sim/student_build), so build-robot works
// without deploy; deploy keeps its names.
using ks::student_build::Toolchain;
using ks::student_build::ToolchainKind;
using ks::student_build::detectToolchains;   ///< KS_ARM_CC first, then PATH, then NI's folders
using ks::student_build::defaultToolchain;   ///< the first detected one, or an invalid one
using ks::student_build::hostToolchain;      ///< this machine's compiler, for the virtual Kobuki
using ks::student_build::myRioTargetFlags;   ///< ARMv7-A, Cortex-A9, VFPv3, soft-float ABI

/** Severity of a compiler message. */
enum class MessageSeverity { Error, Warning, Note };

/** One compiler or linker message, clickable: file, 1-based line and column (0 = unknown). */
struct CompilerMessage {
    MessageSeverity severity = MessageSeverity::Error;
    std::string file;
    int line = 0;
    int column = 0;
    std::string message;   ///< the compiler's text, then " (how to fix it)" when there is a hint

    /** "file:line:column: error: message", the form editors and terminals make clickable. */
    std::string format() const;
};

/**
 * ks::student_build::parseCompilerOutput as CompilerMessages: gcc/ld output with source excerpts,
 * carets and the "ld returned" summary skipped; the linker's base names resolved against
 * sources, an undefined symbol at the line of its first use.
 */
std::vector<CompilerMessage> parseCompilerOutput(const std::string &output,
                                                 const std::vector<std::string> &sources = {});

} // namespace ks::deploy
