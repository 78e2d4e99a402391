// The three student builds on one shim and one rule: simulator module, robot program, compile check.
//
// Sections: helpers · buildModule · object cache · buildRobotProgram · checkSyntax
#include "ks/student_build/build.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <thread>

#include <unistd.h>

#include "ks/student_build/compiler_output.h"
#include "ks/student_build/confine.h"
#include "ks/student_build/flags.h"
#include "ks/student_build/include_shim.h"
#include "ks/student_build/process.h"
#include "ks/student_build/submission.h"

namespace fs = std::filesystem;

namespace ks::student_build {
namespace {

// ---- helpers ------------------------------------------------------------------------------------

double since(std::chrono::steady_clock::time_point t0)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Diagnostic error(const std::string &file, std::string message, std::string hint = {})
{
    Diagnostic d;
    d.file = file;
    d.message = std::move(message);
    d.hint = std::move(hint);
    return d;
}

/** A fresh temp folder; empty on failure. */
std::string makeTempDir(const char *prefix)
{
    std::error_code ec;
    std::string tmpl = (fs::temp_directory_path(ec) / (std::string(prefix) + "XXXXXX")).string();
    return mkdtemp(tmpl.data()) ? tmpl : std::string();
}

/** Removes a temp folder when it goes out of scope. */
struct TempDir {
    std::string path;
    ~TempDir()
    {
        std::error_code ec;
        if (!path.empty())
            fs::remove_all(path, ec);
    }
};

std::string joined(const std::vector<std::string> &argv)
{
    std::string out;
    for (const auto &a : argv)
        out += (out.empty() ? "" : " ") + a;
    return out;
}

template <typename T>
void append(std::vector<T> &to, const std::vector<T> &from)
{
    to.insert(to.end(), from.begin(), from.end());
}

void append(std::vector<std::string> &to, std::initializer_list<std::string> from)
{
    to.insert(to.end(), from.begin(), from.end());
}

/** The student rule, then the shim's forced includes: the same for every target. */
std::vector<std::string> ruleFor(const PreparedSubmission &p)
{
    std::vector<std::string> out = studentRuleFlags();
    for (const auto &f : p.forcedIncludes)
        append(out, {"-include", f});
    append(out, {"-fno-diagnostics-color"});
    return out;
}

std::vector<std::string> includeArgs(const std::vector<std::string> &dirs)
{
    std::vector<std::string> out;
    for (const auto &d : dirs)
        append(out, {"-I", d});
    return out;
}

/**
 * What the compiler of a student build may touch (confine.h): the toolchain, the course runtime,
 * the submission's folder and the shim's include folders to read; the build folder (and `also`)
 * to write. Nothing else: not /etc, /home, /root, /proc or the rest of /tmp.
 */
Confinement studentConfinement(const std::string &compiler, const std::vector<std::string> &trustedFlags,
                               const PreparedSubmission &p, const std::string &navDir,
                               const std::string &buildDir, std::vector<std::string> alsoReadable = {},
                               std::vector<std::string> alsoWritable = {})
{
    std::vector<std::string> readable = p.includeDirs;
    readable.push_back(navDir);
    append(readable, alsoReadable);
    std::vector<std::string> writable = {buildDir};
    append(writable, alsoWritable);
    return compilerConfinement(compiler, trustedFlags, readable, writable);
}

/**
 * A file without the controller may just be unfinished: the compiler's own errors (on the shim,
 * so they name the student's file and line) say more than "no definition".
 */
Diagnostics missingControllerDiagnostics(const PreparedSubmission &p, const std::string &compiler,
                                         const std::vector<std::string> &targetFlags,
                                         const Confinement &confinement, bool *fromCompiler = nullptr)
{
    if (fromCompiler)
        *fromCompiler = false;
    if (p.controllerMissing && !p.units.empty()) {
        std::vector<std::string> argv = {compiler};
        append(argv, ruleFor(p));
        append(argv, targetFlags);
        argv.push_back("-fsyntax-only");
        append(argv, includeArgs(p.includeDirs));
        argv.push_back(p.units.front());
        const ProcessResult r = runProcess(argv, 60000, &confinement);
        Diagnostics d = parseCompilerOutput(r.output, p.pathMap);
        if (r.started && !r.ok() && hasErrors(d)) {
            if (fromCompiler)
                *fromCompiler = true;
            return d;
        }
    }
    return p.diagnostics;
}

} // namespace

// ---- buildModule --------------------------------------------------------------------------------

void discardBuild(ModuleBuild &build)
{
    if (build.ownsBuildDir && !build.buildDir.empty()) {
        std::error_code ec;
        fs::remove_all(build.buildDir, ec);
        build.buildDir.clear();
        build.ownsBuildDir = false;
    }
}

ModuleBuild buildModule(const std::string &source, const ModuleOptions &options)
{
    const auto t0 = std::chrono::steady_clock::now();
    ModuleBuild b;
    b.sourcePath = source;
    auto fail = [&](Diagnostics d) {
        b.diagnostics = std::move(d);
        b.ok = false;
        b.compileTime_s = since(t0);
        return b;
    };
    std::error_code ec;
    if (!fs::is_regular_file(source, ec))
        return fail({error(source, "controller file not found",
                           "give the path of your kobukiNavigationStatechart.c")});

    fs::path dir;
    if (!options.buildDir.empty()) {
        dir = options.buildDir;
        fs::create_directories(dir, ec);
    } else {
        dir = makeTempDir("ks-build-");
        if (dir.empty())
            return fail({error(source, "cannot create a temporary build folder")});
        b.ownsBuildDir = true;
    }
    b.buildDir = dir.string();

    std::string compiler = options.compiler;
    if (compiler.empty()) {
        const char *env = std::getenv("KS_CC");
        compiler = env && *env ? env : "cc";
    }
    const std::string navDir = options.navDir.empty() ? navRuntimeDir() : options.navDir;
    const PreparedSubmission p = prepareSubmission(findSubmission(source), {dir.string(), navDir, ""});
    const Confinement confinement =
        studentConfinement(compiler, {}, p, navDir, dir.string(), {fs::path(source).parent_path().string()});
    if (!p.ok)
        return fail(missingControllerDiagnostics(p, compiler, {}, confinement));
    b.sources = p.sources;
    b.adapted = p.adapted;

    std::vector<std::string> units = p.units;
    // The myRIO stubs, only for code that uses the library (it halves the compile time otherwise).
    if (p.usesMyRio) {
        for (const fs::path &d : {fs::path(navDir) / "compat", fs::path(navDir) / "compat" / "src"}) {
            std::vector<std::string> stubs;
            for (const auto &e : fs::directory_iterator(d, ec)) {
                if (e.path().extension() == ".c")
                    stubs.push_back(e.path().string());
            }
            std::sort(stubs.begin(), stubs.end());
            append(units, stubs);
        }
    }
    b.modulePath = (dir / "controller.so").string();
    fs::remove(b.modulePath, ec);
    std::vector<std::string> argv = {compiler};
    append(argv, ruleFor(p));
    append(argv, {"-O1", "-g", "-fPIC", "-shared"});   // a loadable, debuggable module
    append(argv, includeArgs(p.includeDirs));
    append(argv, options.extraFlags);
    append(argv, units);
    append(argv, {"-o", b.modulePath, "-Wl,--no-undefined", "-lm"});
    b.commandLine = joined(argv);

    const ProcessResult r = runProcess(argv, 120000, &confinement);
    b.compilerOutput = r.output;
    b.diagnostics = p.diagnostics;   // the adapter's warnings and notes first
    append(b.diagnostics, parseCompilerOutput(r.output, p.pathMap, p.sources));
    b.ok = r.ok() && fs::is_regular_file(b.modulePath, ec);
    if (!b.ok && !hasErrors(b.diagnostics)) {
        const std::string msg = !r.started  ? "the C compiler '" + compiler + "' could not be run"
                                : r.timedOut ? "the C compiler did not finish in time"
                                             : "the C compiler failed: " + r.output;
        b.diagnostics.push_back(error(source, msg, "install gcc or set KS_CC to your C compiler"));
    }
    b.compileTime_s = since(t0);
    return b;
}

// ---- object cache -------------------------------------------------------------------------------

namespace {

/** FNV-1a, 64 bit: a stable key for cached objects (not a security hash). */
struct Fnv {
    uint64_t h = 1469598103934665603ull;
    void add(const std::string &s)
    {
        for (unsigned char c : s) {
            h ^= c;
            h *= 1099511628211ull;
        }
        h ^= 0xff;
        h *= 1099511628211ull;
    }
    std::string hex() const
    {
        static const char *digits = "0123456789abcdef";
        std::string out(16, '0');
        for (int i = 0; i < 16; ++i)
            out[size_t(i)] = digits[(h >> (60 - 4 * i)) & 0xf];
        return out;
    }
};

void stamp(Fnv &f, const fs::path &p)
{
    std::error_code ec;
    f.add(fs::absolute(p, ec).string());
    f.add(std::to_string(fs::file_size(p, ec)));
    f.add(std::to_string(fs::last_write_time(p, ec).time_since_epoch().count()));
}

/** Key of a cached object: compiler, flags, the source and every header it could include. */
std::string objectKey(const std::string &compiler, const std::vector<std::string> &flags,
                      const std::string &source, const std::vector<std::string> &headerDirs)
{
    Fnv f;
    f.add(compiler);
    for (const auto &x : flags)
        f.add(x);
    stamp(f, source);
    for (const auto &d : headerDirs) {
        std::vector<fs::path> headers;
        std::error_code ec;
        for (const auto &e : fs::directory_iterator(d, ec)) {
            if (e.path().extension() == ".h")
                headers.push_back(e.path());
        }
        std::sort(headers.begin(), headers.end());
        for (const auto &h : headers)
            stamp(f, h);
    }
    return f.hex();
}

/**
 * Compiles sources missing from cacheDir with `compiler flags -c`, several at a time; returns
 * the objects in source order, or an empty list when one failed (the caller then builds in one
 * call, which reports the error as usual).
 */
std::vector<std::string> cachedObjects(const std::string &compiler, const std::vector<std::string> &flags,
                                       const std::vector<std::string> &sources,
                                       const std::vector<std::string> &headerDirs,
                                       const std::string &cacheDir, int timeout_ms,
                                       const Confinement &confinement, int *reused)
{
    std::error_code ec;
    fs::create_directories(cacheDir, ec);
    std::vector<std::string> objects;
    std::vector<std::vector<std::string>> jobs;
    std::vector<std::pair<std::string, std::string>> renames;   // tmp -> obj
    std::random_device rd;
    for (const auto &src : sources) {
        const std::string obj = (fs::path(cacheDir) / (fs::path(src).stem().string() + "-" +
                                                       objectKey(compiler, flags, src, headerDirs) + ".o"))
                                    .string();
        objects.push_back(obj);
        if (fs::is_regular_file(obj, ec)) {
            ++*reused;
            continue;
        }
        // A private temporary name: two builds (warm-up and deploy) may compile the same object.
        const std::string tmp = obj + "." + std::to_string(getpid()) + "-" + std::to_string(rd()) + ".tmp";
        std::vector<std::string> argv = {compiler};
        append(argv, flags);
        append(argv, {"-c", src, "-o", tmp});
        jobs.push_back(argv);
        renames.emplace_back(tmp, obj);
    }
    const int parallel = int(std::max(1u, std::thread::hardware_concurrency()));
    const auto results = runProcesses(jobs, parallel, timeout_ms, &confinement);
    bool ok = true;
    for (size_t i = 0; i < results.size(); ++i) {
        const auto &[tmp, obj] = renames[i];
        if (!results[i].ok())
            ok = false;
        else {
            fs::rename(tmp, obj, ec);
            if (ec && !fs::is_regular_file(obj, ec))   // another build won the race
                ok = false;
        }
        fs::remove(tmp, ec);   // a half-written object never enters the cache
    }
    return ok ? objects : std::vector<std::string>{};
}

} // namespace

// ---- buildRobotProgram --------------------------------------------------------------------------

RobotProgramBuild buildRobotProgram(const RobotProgramRequest &request)
{
    const auto t0 = std::chrono::steady_clock::now();
    RobotProgramBuild result;
    auto fail = [&](RobotBuildFailure kind, std::string message, std::string hint = {}) {
        result.failure = kind;
        result.message = std::move(message);
        result.hint = std::move(hint);
        result.elapsed_s = since(t0);
        return result;
    };
    std::error_code ec;
    if (!fs::is_regular_file(request.controller, ec))
        return fail(RobotBuildFailure::LocalFile, "controller '" + request.controller + "' does not exist",
                    "give the path of your KobukiNavigationStatechart .c file");
    const Toolchain tc = request.toolchain.valid() ? request.toolchain : defaultToolchain();
    if (!tc.valid())
        return fail(RobotBuildFailure::Toolchain, "no ARM cross compiler found for the myRIO",
                    "install Debian's gcc-arm-linux-gnueabi and libc6-dev-armel-cross, or NI's Linux RT "
                    "toolchain, or set KS_ARM_CC (and KS_ARM_SYSROOT) to your compiler");
    const std::string navDir = request.navDir.empty() ? navRuntimeDir() : request.navDir;
    if (!hasRobotRuntime(navDir))
        return fail(RobotBuildFailure::LocalFile,
                    "the nav robot runtime was not found" + (navDir.empty() ? std::string() : " in '" + navDir + "'"),
                    "set KS_NAV_DIR to the folder with include/ks/loop.h");
    const std::string ni = request.niLibraryDir;
    if (!ni.empty()) {
        for (const char *needed : {"MyRio.h", "MyRio.c", "NiFpga.c"}) {
            if (!fs::is_regular_file(fs::path(ni) / needed, ec))
                return fail(RobotBuildFailure::LocalFile, "'" + ni + "' has no " + needed,
                            "choose the folder of NI's \"C Support for myRIO\" (MyRio.h, MyRio.c, NiFpga.c, ...)");
        }
    }

    TempDir dir{makeTempDir("ks-robot-")};
    if (dir.path.empty())
        return fail(RobotBuildFailure::LocalFile, "cannot create a temporary build folder");
    const PreparedSubmission p =
        prepareSubmission(findSubmission(request.controller, request.includeSiblings), {dir.path, navDir, ni});

    // Target flags: the only difference from the simulator's module (besides the runtime linked).
    std::vector<std::string> target = {"-O2"};
    if (tc.kind != ToolchainKind::Host) {   // a host build runs here, against the virtual Kobuki
        append(target, myRioTargetFlags());
        append(target, myRioLinkFlags());
    }
    if (!tc.sysroot.empty())
        target.push_back("--sysroot=" + tc.sysroot);
    if (!ni.empty())
        append(target, {"-DMyRio_1900", "-DKS_WITH_NI_MYRIO=1"});

    std::vector<std::string> trusted = tc.extraFlags;
    if (!tc.sysroot.empty())
        trusted.push_back("--sysroot=" + tc.sysroot);
    const std::string cacheDir = request.objectCacheDir.empty() ? dir.path + "/objects" : request.objectCacheDir;
    fs::create_directories(cacheDir, ec);
    const Confinement confinement =
        studentConfinement(tc.compiler, trusted, p, navDir, dir.path,
                           {fs::path(request.controller).parent_path().string(), ni, cacheDir}, {cacheDir});
    if (!p.ok) {
        bool compilerSaid = false;
        result.diagnostics = missingControllerDiagnostics(p, tc.compiler, target, confinement, &compilerSaid);
        const Diagnostic &first = result.diagnostics.front();
        return fail(compilerSaid ? RobotBuildFailure::CompileFailed : RobotBuildFailure::Usage,
                    first.format(),
                    "the robot calls the course's KobukiNavigationStatechart(...) every 80 ms: build the .c "
                    "file that defines it");
    }
    result.adapted = p.adapted;

    std::vector<std::string> runtime = navRuntimeSources(navDir, !ni.empty());
    if (!ni.empty())
        append(runtime, {(fs::path(ni) / "MyRio.c").string(), (fs::path(ni) / "NiFpga.c").string()});
    const std::string compat = ni.empty() ? (fs::path(navDir) / "compat").string() : ni;
    std::vector<std::string> runtimeDirs = {(fs::path(navDir) / "include").string()};
    if (fs::is_directory(compat, ec))
        runtimeDirs.push_back(compat);
    if (fs::is_directory(fs::path(navDir) / "port" / "myrio", ec))
        runtimeDirs.push_back((fs::path(navDir) / "port" / "myrio").string());

    std::vector<std::string> common = studentRuleFlags();
    append(common, {"-fno-diagnostics-color"});
    append(common, target);
    // The nav runtime's objects see the same flags, minus the student's shim.
    std::vector<std::string> navFlags = common;
    append(navFlags, includeArgs(runtimeDirs));
    append(navFlags, tc.extraFlags);
    // The runtime is always compiled apart from the student's files: a submission's own headers
    // (a modified prototype, its own sensor types) must not change how the runtime is built.
    std::vector<std::string> compiled = runtime;
    int reused = 0;
    const auto objects = cachedObjects(tc.compiler, navFlags, runtime, runtimeDirs, cacheDir,
                                       request.timeout_ms, confinement, &reused);
    if (!objects.empty())
        compiled = objects;   // else one call compiles everything and reports the error as usual
    if (!request.objectCacheDir.empty())
        result.cachedObjects = reused;
    // The confined compiler writes only its build folder: the program is copied out afterwards.
    const fs::path output = fs::absolute(request.output, ec);
    const std::string built = dir.path + "/robot-program";
    std::vector<std::string> argv = {tc.compiler};
    append(argv, ruleFor(p));
    append(argv, target);
    std::vector<std::string> dirs = p.includeDirs;
    if (fs::is_directory(fs::path(navDir) / "port" / "myrio", ec))
        dirs.push_back((fs::path(navDir) / "port" / "myrio").string());
    append(argv, includeArgs(dirs));
    append(argv, tc.extraFlags);
    append(argv, p.units);
    append(argv, compiled);
    append(argv, {"-o", built, "-lm"});
    if (!ni.empty())
        argv.push_back("-ldl");   // NI's NiFpga.c loads the FPGA interface library at run time
    result.command = argv;
    result.sources = p.sources;
    append(result.sources, runtime);

    const ProcessResult r = runProcess(argv, request.timeout_ms, &confinement);
    if (!r.started)
        return fail(RobotBuildFailure::Toolchain, "could not start the cross compiler '" + tc.compiler + "'",
                    "check the toolchain setting (compiler path) or set KS_ARM_CC");
    if (r.timedOut)
        return fail(RobotBuildFailure::Timeout, "the cross compiler did not finish within " +
                                                     std::to_string(request.timeout_ms / 1000) + " s");
    result.compilerOutput = r.output;
    result.diagnostics = p.diagnostics;
    append(result.diagnostics, parseCompilerOutput(r.output, p.pathMap, result.sources));
    if (!r.ok()) {
        const auto errors = std::count_if(result.diagnostics.begin(), result.diagnostics.end(),
                                          [](const Diagnostic &d) { return d.severity == Severity::Error; });
        std::string first;
        for (const auto &d : result.diagnostics) {
            if (d.severity == Severity::Error) {
                first = d.format();
                break;
            }
        }
        return fail(RobotBuildFailure::CompileFailed,
                    "the robot build failed with " + std::to_string(errors) + " error(s)" +
                        (first.empty() ? std::string() : ": " + first),
                    first.empty() ? "see the compiler output" : "fix the first error and build again");
    }
    fs::create_directories(output.parent_path(), ec);
    fs::copy_file(built, output, fs::copy_options::overwrite_existing, ec);
    if (ec)
        return fail(RobotBuildFailure::LocalFile, "cannot write the robot program '" + output.string() + "': " +
                                                      ec.message(),
                    "choose an output file in a folder you can write");
    result.elapsed_s = since(t0);
    return result;
}

// ---- checkSyntax --------------------------------------------------------------------------------

SyntaxCheck checkSyntax(const std::string &file, const std::string &compiler,
                        const std::vector<std::string> &extraFlags,
                        const std::vector<std::string> &includeDirs, int timeout_ms)
{
    std::vector<std::string> argv = {compiler};
    append(argv, studentRuleFlags());
    append(argv, {"-fno-diagnostics-color", "-fsyntax-only"});
    append(argv, extraFlags);
    append(argv, includeArgs(includeDirs));
    argv.push_back(file);
    std::vector<std::string> readable = includeDirs;
    readable.push_back(fs::path(file).parent_path().string());
    const Confinement confinement = compilerConfinement(compiler, {}, readable, {});
    const ProcessResult r = runProcess(argv, timeout_ms, &confinement);
    SyntaxCheck c;
    c.started = r.started;
    c.ok = r.ok();
    c.output = r.output;
    c.diagnostics = parseCompilerOutput(r.output);
    return c;
}

} // namespace ks::student_build
