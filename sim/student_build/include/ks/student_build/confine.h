// ks/student_build/confine.h - the compiler runs confined: it reads only the toolchain, the course
// runtime and the submission, and writes only its build folder (Linux: Landlock; confine_linux.cpp).
//
// A student's file is the compiler's input, so `#include "/etc/shadow"`, a `../` path, a link to a
// file outside the folder or an assembler `.incbin` would make gcc or as read any file the user can
// read and print its lines in error messages (and so in run and grade reports). runProcess applies
// the Confinement in the child before exec: Landlock (no new privileges) with read + execute
// beneath `readable`, everything beneath `writable`, no TCP, no signals out of the compiler's
// processes. The shim (include_shim.h) also refuses such includes itself, with file:line.
#pragma once

#include <string>
#include <vector>

namespace ks::student_build {

/** What a confined compiler may touch. Folders cover what is beneath them; files only themselves. */
struct Confinement {
    std::vector<std::string> readable;   ///< read and execute
    std::vector<std::string> writable;   ///< read, write, create, remove; the first is TMPDIR
};

/**
 * The rules for one compile: the system's toolchain folders (/usr, which holds /lib and /bin on
 * a merged-/usr system, /lib*, /etc/ld.so.cache - not the rest of /etc), the compiler's own
 * install prefix when it lives elsewhere (an NI toolchain in /opt, KS_ARM_CC), folders named by
 * -I/-L/-isystem/--sysroot in `trustedFlags` (toolchain settings, never student input), then
 * `readable` and `writable` as given.
 */
Confinement compilerConfinement(const std::string &compiler, const std::vector<std::string> &trustedFlags,
                                std::vector<std::string> readable, std::vector<std::string> writable);

/**
 * True when this kernel can confine a compiler (Landlock). False on kernels before 5.13 or with
 * Landlock disabled, and when KS_TEST_COMPILER_NO_LANDLOCK=1 (tests of the fallback): the shim's
 * own checks are then the only defence, and it also refuses computed `#include MACRO` lines.
 */
bool compilerConfinementAvailable();

/** Why the compiler is not confined here (empty when it is): for --help and the docs' check. */
std::string compilerConfinementNote();

} // namespace ks::student_build
