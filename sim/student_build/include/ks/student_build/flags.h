// ks/student_build/flags.h - the one student compile rule, the myRIO target flags and the nav runtime's layout.
#pragma once

#include <string>
#include <vector>

namespace ks::student_build {

/**
 * Flags before every student C file, for the simulator's module, the robot program and the
 * compile check alike (nav/CMakeLists.txt, KS_STUDENT_C_FLAGS): -std=gnu99 -include stdint.h
 * -include stdbool.h -include stdio.h, so `#define int16_t short` at the top of a course file and
 * printf without <stdio.h> build. Only the target flags and the runtime linked differ per target.
 */
std::vector<std::string> studentRuleFlags();

/** The myRIO 1900's target flags: ARMv7-A, Cortex-A9, VFPv3, soft-float ABI. */
std::vector<std::string> myRioTargetFlags();

/** How a robot program is linked for the myRIO: -static (NI Linux RT's glibc is too old). */
std::vector<std::string> myRioLinkFlags();

/**
 * Folder with the course headers (include/), the myRIO compatibility layer (compat/) and the
 * robot runtime's sources (src/, port/myrio/): env KS_NAV_DIR, else KS_RESOURCES_DIR/nav or
 * KS_RESOURCES_DIR/../nav, else an installed <prefix>/share/kobuki-studio/nav (or
 * <prefix>/resources/nav) beside the executable, else the source tree's nav/.
 */
std::string navRuntimeDir();

/** True when dir holds the course headers (include/kobukiNavigationStatechart.h). */
bool hasCourseHeaders(const std::string &dir);

/** True when dir holds the robot runtime as well (include/ks/loop.h). */
bool hasRobotRuntime(const std::string &dir);

/**
 * The nav sources linked into the robot program: the .c files of src/, port/myrio/ and compat/.
 * Hardware hooks come in two flavours: *_stub.c by default, *_ni.c (and no compat/ stubs) with
 * NI's myRIO library.
 */
std::vector<std::string> navRuntimeSources(const std::string &navDir, bool withNiLibrary = false);

/**
 * Where compiled nav runtime objects are kept between robot builds:
 * $XDG_CACHE_HOME/kobuki-studio/robot-objects, else ~/.cache/kobuki-studio/robot-objects.
 */
std::string defaultObjectCacheDir();

} // namespace ks::student_build
