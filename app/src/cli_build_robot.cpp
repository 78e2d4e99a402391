// cli_build_robot.cpp - 'build-robot': a controller cross-compiled with the nav robot runtime
// (ks::student_build::buildRobotProgram, the same shim and rule as the simulator's build).
#include "cli_build_robot.h"

#include "cli.h"
#include "cli_controller.h"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "ks/student_build/flags.h"
#include "ks/student_build/toolchain.h"

namespace ks::app {

namespace sb = ks::student_build;

void addToolchainOptions(ArgParser &p)
{
    p.value("--cc", "PATH", "cross compiler (default: detected arm-linux-gnueabi-gcc or NI's "
                            "arm-nilrt-linux-gnueabi-gcc; env KS_ARM_CC)");
    p.value("--sysroot", "DIR", "sysroot of the compiler (NI's cortexa9-vfpv3 sysroot; env KS_ARM_SYSROOT)");
    p.value("--cflags", "FLAGS", "extra compiler flags, space separated (env KS_ARM_FLAGS)");
    p.value("--myrio-lib", "DIR", "NI's myRIO C support folder (MyRio.h, ...) to compile in instead of "
                                  "the stubs (accelerometer, LEDs)");
    p.value("--nav-dir", "DIR", "the robot runtime's sources (default: installed, or env KS_NAV_DIR)");
    p.flag("--no-siblings", "compile only CONTROLLER, not the other .c files of its folder");
}

bool buildRobotFromArgs(const ArgParser &p, const std::string &controller, const std::string &output,
                        sb::RobotProgramBuild &result)
{
    ControllerSource source; // the robot runs the myRIO loop: the robot profile's 80 ms period
    std::string error;
    if (!source.prepare(controller, KS_PROFILE_ROBOT, &error)) {
        std::cerr << error << '\n';
        return false;
    }
    sb::RobotProgramRequest req;
    req.controller = source.cPath();
    req.output = output;
    if (auto cc = p.get("--cc")) {
        req.toolchain.compiler = *cc;
        req.toolchain.kind = cc->find("nilrt") != std::string::npos ? sb::ToolchainKind::NiLinuxRt
                                                                     : sb::ToolchainKind::Custom;
        req.toolchain.label = *cc;
    } else {
        req.toolchain = sb::defaultToolchain();
    }
    if (auto s = p.get("--sysroot"))
        req.toolchain.sysroot = *s;
    if (auto f = p.get("--cflags")) {
        req.toolchain.extraFlags.clear();
        std::istringstream words(*f);
        for (std::string w; words >> w;)
            req.toolchain.extraFlags.push_back(w);
    }
    req.niLibraryDir = p.get("--myrio-lib").value_or("");
    req.navDir = p.get("--nav-dir").value_or("");
    req.includeSiblings = !p.has("--no-siblings");
    req.objectCacheDir = sb::defaultObjectCacheDir();   // the runtime is compiled once, as in the IDE
    result = sb::buildRobotProgram(req);
    for (const sb::Diagnostic &d : result.diagnostics)
        std::cerr << d.format() << '\n';
    if (!result.ok()) {
        std::cerr << "kobuki-studio: " << result.message;
        if (!result.hint.empty())
            std::cerr << "\n  hint: " << result.hint;
        std::cerr << '\n';
        if (result.diagnostics.empty() && !result.compilerOutput.empty())
            std::cerr << result.compilerOutput;
        return false;
    }
    return true;
}

namespace {

int usageError(const std::string &msg)
{
    std::cerr << "kobuki-studio build-robot: " << msg << '\n';
    return kExitUsage;
}

} // namespace

int cmdBuildRobot(const Args &args)
{
    ArgParser p("build-robot");
    p.description("Cross-compiles a controller with the nav robot runtime into one static ARMv7\n"
                  "(Cortex-A9, VFPv3, soft-float) binary for the NI myRIO: the program that reads the\n"
                  "Kobuki's serial feedback and calls KobukiNavigationStatechart() every 80 ms.\n"
                  "Compiler messages are printed as FILE:LINE:COLUMN: error: ...\n"
                  "The compile is confined (docs/sandbox.md); the program itself is not sandboxed: on the\n"
                  "robot it runs with the rights of the student's own myRIO user.\n"
                  "Run it here with: qemu-arm -cpu cortex-a9 FILE --serial /dev/ttyX");
    p.positional("CONTROLLER", "the .c file that defines KobukiNavigationStatechart(), or a "
                               "statechart (.scxml): its generated C is built", 0, 1);
    p.value("-o", "FILE", "the binary to write (default: kobuki-robot beside CONTROLLER)");
    p.value("--output", "FILE", "same as -o");
    addToolchainOptions(p);
    p.flag("--list-toolchains", "print the detected cross compilers and exit");
    p.flag("--verbose", "print the compiler command");
    // ArgParser takes long options only: map -o to --output.
    Args mapped;
    for (const auto &a : args)
        mapped.push_back(a == "-o" ? "--output" : a);
    if (!p.parse(mapped))
        return usageError(p.error());
    if (p.helpRequested()) {
        std::cout << p.help();
        return kExitOk;
    }
    if (p.has("--list-toolchains")) {
        const auto all = sb::detectToolchains();
        if (all.empty())
            std::cout << "no ARM cross compiler found (install gcc-arm-linux-gnueabi and "
                         "libc6-dev-armel-cross, or NI's Linux RT toolchain)\n";
        for (const auto &t : all)
            std::cout << t.label << (t.sysroot.empty() ? "" : "  sysroot " + t.sysroot) << '\n';
        return kExitOk;
    }
    if (p.positionals().empty())
        return usageError("missing CONTROLLER (see --help)");
    const std::string controller = p.positionals()[0];
    std::string output = p.get("--output").value_or("");
    if (output.empty())
        output = (std::filesystem::absolute(controller).parent_path() / "kobuki-robot").string();
    sb::RobotProgramBuild r;
    if (!buildRobotFromArgs(p, controller, output, r))
        return kExitUsage;
    if (p.has("--verbose")) {
        for (const auto &a : r.command)
            std::cout << a << ' ';
        std::cout << '\n';
    }
    std::error_code ec;
    const auto bytes = std::filesystem::file_size(output, ec);
    std::printf("built %s (%lld KiB, static ARMv7 soft-float) from %zu sources in %.2f s\n", output.c_str(),
                ec ? 0LL : (long long)(bytes / 1024), r.sources.size(), r.elapsed_s);
    return kExitOk;
}

} // namespace ks::app
