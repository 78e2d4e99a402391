// cli_build_robot.h - the robot-program build of the CLI ('build-robot', and 'deploy' before its upload):
// ks::student_build::buildRobotProgram, in every build (also KS_BUILD_DEPLOY=OFF, which has no libssh).
#pragma once

#include <string>

#include "cli_args.h"
#include "ks/student_build/build.h"

namespace ks::app {

/** --cc, --sysroot, --cflags, --myrio-lib, --nav-dir, --no-siblings. */
void addToolchainOptions(ArgParser &p);

/**
 * Builds `controller` (a .c, or a chart: its generated C) into `output` per the toolchain options;
 * prints the compiler's messages (FILE:LINE:COLUMN: error: ...) and what failed to stderr.
 * False on failure.
 */
bool buildRobotFromArgs(const ArgParser &p, const std::string &controller, const std::string &output,
                        ks::student_build::RobotProgramBuild &result);

} // namespace ks::app
