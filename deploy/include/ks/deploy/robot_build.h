// ks/deploy/robot_build.h - build a student controller + the nav robot runtime into a static ARM binary.
#pragma once

#include <string>
#include <vector>

#include "ks/deploy/status.h"
#include "ks/deploy/toolchain.h"

namespace ks::deploy {

/** What to build. */
struct RobotBuildRequest {
    std::string controller;   ///< the student's .c that defines KobukiNavigationStatechart
    std::string output;       ///< binary to write
    Toolchain toolchain;      ///< invalid = defaultToolchain()
    std::string navDir;       ///< nav runtime folder; empty = findNavRuntime()
    /** Other .c files of the student's folder that do not define the statechart are compiled too. */
    bool includeSiblings = true;
    /** Optional NI myRIO C library folder (MyRio.c, NiFpga.c, ...): compiled in instead of the stubs. */
    std::string myRioLibraryDir;
    int timeout_ms = 120000;  ///< compiler time limit
};

/** What the build did. */
struct RobotBuildResult {
    Status status;
    std::vector<CompilerMessage> messages;   ///< parsed diagnostics (errors and warnings)
    std::string compilerOutput;              ///< raw compiler output
    std::vector<std::string> command;        ///< argv of the compiler call
    std::vector<std::string> sources;        ///< every .c compiled
    double elapsed_s = 0.0;
};

/**
 * The nav runtime's folder (with include/, src/, port/myrio/, compat/): env KS_NAV_DIR, else an
 * installed <prefix>/share/kobuki-studio/nav next to the executable, else the source tree.
 * Empty when none has include/ks/loop.h.
 */
std::string findNavRuntime();

/** The nav sources linked into the robot binary: the .c files of src/, port/myrio/, compat/ (sorted). */
std::vector<std::string> navRuntimeSources(const std::string &navDir);

/**
 * Compiles directly with the toolchain: -std=gnu11 -O2 + myRioTargetFlags() -static, the student
 * rules (-include stdint.h -include stdbool.h, the student's folder first on the include path) and
 * links -lm. Never throws; compile errors come back as CompileFailed with parsed messages.
 */
RobotBuildResult buildRobot(const RobotBuildRequest &request);

} // namespace ks::deploy
