// ks/student_build/build.h - the three student builds: simulator module, robot program, compile check.
#pragma once

#include <string>
#include <vector>

#include "ks/student_build/diagnostic.h"
#include "ks/student_build/toolchain.h"

namespace ks::student_build {

// ---- the simulator's module (host compiler, loaded by ks-sim-worker) ----------------------------

/** Result of compiling a controller into a loadable module. ks::sim::ControllerBuild is this type. */
struct ModuleBuild {
    bool ok = false;
    std::string sourcePath;            ///< the student's .c (diagnostics point here, never at copies)
    std::vector<std::string> sources;  ///< every student .c compiled (the controller first)
    std::string modulePath;            ///< built shared object, owned by the build dir
    std::string buildDir;
    bool ownsBuildDir = false;         ///< true when buildModule made a temp dir (discardBuild removes it)
    Diagnostics diagnostics;           ///< file:line:column errors, warnings and the adapter's notes
    std::string compilerOutput;        ///< raw, for the console
    std::string commandLine;           ///< the compiler invocation, for the console
    double compileTime_s = 0.0;
    bool adapted = false;              ///< called through a generated parameter adapter
};

/** How to build a module. ks::sim::BuildOptions is this type. */
struct ModuleOptions {
    std::string compiler;              ///< empty = env KS_CC, else "cc"
    std::vector<std::string> extraFlags;
    std::string buildDir;              ///< empty = a fresh temp dir
    std::string navDir;                ///< empty = navRuntimeDir()
};

/**
 * Compiles `source` (+ the helper .c files beside it, see findSubmission) through the shim
 * (include_shim.h) with the student rule, -O1 -g -fPIC -shared, the myRIO stubs linked when the
 * code uses them. A file without the controller gets the compiler's own errors when it has any
 * (an unfinished file), else a diagnostic naming the prototype.
 */
ModuleBuild buildModule(const std::string &source, const ModuleOptions &options = {});

/** Removes the temp dir of a build made by buildModule (no-op for a caller-given dir). */
void discardBuild(ModuleBuild &build);

// ---- the robot program (cross compiler, static ARMv7 softfp; or the host for the virtual Kobuki) --

/** What to build. */
struct RobotProgramRequest {
    std::string controller;      ///< the student's .c that defines KobukiNavigationStatechart
    std::string output;          ///< binary to write
    Toolchain toolchain;         ///< invalid = defaultToolchain()
    std::string navDir;          ///< nav runtime folder; empty = navRuntimeDir()
    bool includeSiblings = true; ///< compile the helper .c files of the student's folder too
    /** Optional NI "C Support for myRIO" folder (MyRio.h, MyRio.c, NiFpga.c): compiled in
     *  instead of the stubs, so the accelerometer and LEDs work on the robot. */
    std::string niLibraryDir;
    int timeout_ms = 120000;     ///< compiler time limit
    /**
     * Folder for compiled nav runtime objects: compiled once per toolchain and flags (in
     * parallel) and reused, so a build compiles only the student's files. Empty = compile
     * everything in one call each time.
     */
    std::string objectCacheDir;
};

/** Why a robot build failed. */
enum class RobotBuildFailure { None, LocalFile, Usage, Toolchain, Timeout, CompileFailed };

/** What the robot build did. */
struct RobotProgramBuild {
    RobotBuildFailure failure = RobotBuildFailure::None;
    std::string message;                 ///< one line: what failed (empty on success)
    std::string hint;                    ///< how to fix it
    Diagnostics diagnostics;             ///< parsed compiler messages and the adapter's notes
    std::string compilerOutput;          ///< raw compiler output
    std::vector<std::string> command;    ///< argv of the final compiler call
    std::vector<std::string> sources;    ///< every .c compiled (student's, then the runtime's)
    double elapsed_s = 0.0;
    int cachedObjects = 0;               ///< nav objects reused from objectCacheDir
    bool adapted = false;

    bool ok() const { return failure == RobotBuildFailure::None; }
};

/**
 * Builds the robot program: the student's files through the same shim and rule as buildModule,
 * -O2, myRioTargetFlags() and -static (none of these for a Host toolchain), linked with the nav
 * runtime (src/, port/myrio/, compat/ stubs or NI's library) and -lm. Never throws.
 */
RobotProgramBuild buildRobotProgram(const RobotProgramRequest &request);

// ---- the compile check (generated C, -fsyntax-only) ---------------------------------------------

/** Result of a syntax-only compile. */
struct SyntaxCheck {
    bool started = false;      ///< false when the compiler could not be run
    bool ok = false;           ///< the compiler accepted the file
    Diagnostics diagnostics;
    std::string output;
};

/**
 * `compiler <rule> -fsyntax-only extraFlags -I includeDirs... file` (the same rule as every
 * student build); diagnostics as parsed by parseCompilerOutput.
 */
SyntaxCheck checkSyntax(const std::string &file, const std::string &compiler,
                        const std::vector<std::string> &extraFlags,
                        const std::vector<std::string> &includeDirs, int timeout_ms = 60000);

} // namespace ks::student_build
