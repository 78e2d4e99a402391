// runIsolated and InteractiveRun: start ks-sim-worker on a shared region, supervise it, explain how it ended.
#include "ks/sim/isolation/isolated_run.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include <unistd.h>

extern "C" {
#include "ks/loop.h"
}
#include "shm_layout.h"
#include "worker_process.h"

namespace fs = std::filesystem;

namespace ks::sim {
namespace iso = isolation;
namespace {

static_assert(iso::kMaxInjections == kMaxInjections, "the shared region holds every injection of a spec");

constexpr double kInteractiveCallLimit_s = 3.0;   ///< wall time one call may block in the GUI

std::string fixed2(double v)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.2f", v);
    return buf;
}

std::string describeSignal(int sig, bool stackOverflow)
{
    switch (sig) {
    case SIGSEGV:
        return stackOverflow ? "SIGSEGV: stack overflow" : "SIGSEGV: segmentation fault";
    case SIGABRT: return "SIGABRT: aborted";
    case SIGFPE: return "SIGFPE: arithmetic exception";
    case SIGBUS: return "SIGBUS: bus error";
    case SIGILL: return "SIGILL: illegal instruction";
    default: return iso::signalName(sig);
    }
}

/** Creates and fills the region for one run. */
bool prepareRegion(iso::SharedRegion &region, const ControllerBuild &build, const RunSpec &spec,
                   iso::WorkerMode mode, const std::string &swapDir, std::string *error)
{
    const double period = controlPeriod(spec.config.profile);
    const uint64_t inputs = spec.inputRows ? spec.inputRows->size() : 0;
    // A replay ends after its last row (half a period later: the next call would be past it).
    const double duration = inputs == 0 ? spec.duration_s
                            : spec.duration_s > 0 ? std::min(spec.duration_s, spec.inputRows->back().t_s + period / 2)
                                                  : spec.inputRows->back().t_s + period / 2;
    uint64_t rows = 0, console = 0;
    if (mode == iso::WorkerMode::Batch) {
        rows = std::max(uint64_t(std::ceil(std::max(duration, 0.0) / period)), inputs) + 4;
        console = spec.maxConsoleLinesPerSecond > 0
                      ? uint64_t(spec.maxConsoleLinesPerSecond) * uint64_t(std::ceil(duration) + 1) + 16
                      : 65536;
        console = std::min<uint64_t>(console, 65536);
    } else {
        rows = 16384;
        console = 4096;
    }
    size_t rowOffset = 0, valuesOffset = 0, consoleOffset = 0, inputOffset = 0;
    const size_t bytes = iso::shmBytes(rows, console, &rowOffset, &valuesOffset, &consoleOffset, inputs,
                                       &inputOffset);
    if (!region.create(bytes, error))
        return false;
    auto *h = new (region.data()) iso::ShmHeader();   // zeroed memory; atomics start at 0
    h->magic = iso::kShmMagic;
    h->version = iso::kShmVersion;
    h->totalBytes = bytes;
    h->rowCapacity = rows;
    h->rowOffset = rowOffset;
    h->consoleCapacity = console;
    h->consoleOffset = consoleOffset;
    h->valuesOffset = valuesOffset;
    h->inputOffset = inputOffset;
    if (inputs > 0)
        std::memcpy(reinterpret_cast<char *>(h) + inputOffset, spec.inputRows->data(), inputs * sizeof(TraceRow));
    h->period_s = period;
    iso::ShmSpec &s = h->spec;
    if (build.modulePath.size() >= sizeof s.modulePath || spec.worldPath.size() >= sizeof s.worldPath ||
        swapDir.size() >= sizeof s.swapDir) {
        *error = "path too long";
        return false;
    }
    std::strcpy(s.modulePath, build.modulePath.c_str());
    std::strcpy(s.worldPath, spec.worldPath.c_str());
    std::strcpy(s.swapDir, swapDir.c_str());
    // The state probe is best effort: a path too long for the spec just means "state unknown".
    if (build.sourcePath.size() < sizeof s.sourcePath)
        std::strcpy(s.sourcePath, build.sourcePath.c_str());
    s.mode = uint32_t(mode);
    s.profile = int32_t(spec.config.profile);
    s.seed = spec.config.seed;
    s.physicsStep_s = spec.config.physicsStep_s;
    s.noise = spec.config.noise ? 1 : 0;
    s.useWorldPresses = spec.config.useWorldPresses ? 1 : 0;
    s.pressCount = uint32_t(std::min(spec.config.presses.size(), iso::kMaxPresses));
    for (uint32_t i = 0; i < s.pressCount; ++i) {
        const PressDef &p = spec.config.presses[i];
        s.presses[i] = iso::ShmPress{p.button, p.at_s, p.hold_s};
    }
    s.defaultPress = spec.config.defaultPress ? 1 : 0;
    if (spec.config.injections.size() > iso::kMaxInjections) {
        *error = "too many sensor injections (at most " + std::to_string(iso::kMaxInjections) + ")";
        return false;
    }
    s.injectionCount = uint32_t(spec.config.injections.size());
    for (uint32_t i = 0; i < s.injectionCount; ++i) {
        const SensorInjection &in = spec.config.injections[i];
        s.injections[i] = iso::ShmInjection{int32_t(in.kind), in.from_s, in.to_s, in.accel.x, in.accel.y, in.accel.z};
    }
    s.duration_s = duration;
    s.inputCount = inputs;
    s.inputMaxWheelSpeed = spec.inputMaxWheelSpeed;
    s.inputIsSimulator = spec.inputIsSimulator ? 1 : 0;
    // Under a debugger a call may sit at a breakpoint or single-step for any time.
    const bool debuggable = spec.debuggable && mode == iso::WorkerMode::Interactive;
    s.watchdog_s = debuggable ? 0.0 : spec.watchdog_s;
    s.debuggable = debuggable ? 1 : 0;
    s.maxConsoleLinesPerSecond = spec.maxConsoleLinesPerSecond;
    s.memoryLimit_MiB = uint32_t(std::max(spec.memoryLimit_MiB, 0));
    s.reportVariables = spec.reportVariables ? 1 : 0;
    s.requestedCount = uint32_t(std::min(spec.variables.size(), iso::kMaxVariables));
    for (uint32_t j = 0; j < s.requestedCount; ++j)
        std::snprintf(s.requested[j], iso::kNameBytes, "%s", spec.variables[j].c_str());
    return true;
}

bool spawnWorker(iso::WorkerProcess &proc, const iso::SharedRegion &region, bool interactive,
                 std::string *error)
{
    const std::string exe = workerExecutable();
    if (access(exe.c_str(), X_OK) != 0) {
        *error = "the simulator worker " + exe + " is missing or not executable (set KS_WORKER)";
        return false;
    }
    // A sanitized worker must leave faults to its own handlers and not report student leaks.
    // At the memory limit malloc must return NULL as in a plain build (the sandbox reports it),
    // and LeakSanitizer must not run at exit (it would need ptrace and clone, which the sandbox blocks).
    std::string asan = "handle_segv=0:handle_sigbus=0:handle_sigfpe=0:handle_abort=0:handle_sigill=0:"
                       "allow_user_segv_handler=1:detect_leaks=0:allocator_may_return_null=1";
    if (const char *old = std::getenv("ASAN_OPTIONS"); old && *old)
        asan = std::string(old) + ":" + asan;
    std::vector<std::string> env = {"ASAN_OPTIONS=" + asan};
    return proc.spawn(exe, {"--parent", std::to_string(getpid())}, env, region, interactive, error);
}

/** Copies new rows (and their variables, when `values`) out of the ring and marks them read. */
void drainRows(iso::ShmHeader *h, std::vector<TraceRow> *out, std::vector<RowVariables> *values)
{
    const uint64_t w = h->rowsWritten.load(std::memory_order_acquire);
    uint64_t r = h->rowsRead.load(std::memory_order_relaxed);
    const TraceRow *rows = iso::shmRows(h);
    const iso::ShmValues *slots = iso::shmValues(h);
    for (; r < w; ++r) {
        out->push_back(rows[r % h->rowCapacity]);
        if (values) {
            const iso::ShmValues &v = slots[r % h->rowCapacity];
            values->emplace_back(v.v, v.v + std::min<size_t>(v.count, iso::kMaxVariables));
        }
    }
    h->rowsRead.store(r, std::memory_order_release);
}

/** Names of the value columns published so far (call after draining rows). */
void readVariableNames(iso::ShmHeader *h, std::vector<std::string> *names)
{
    const uint32_t n = std::min<uint32_t>(h->variableCount.load(std::memory_order_acquire),
                                          uint32_t(iso::kMaxVariables));
    for (size_t j = names->size(); j < n; ++j)
        names->emplace_back(h->variableNames[j], strnlen(h->variableNames[j], iso::kNameBytes));
}

void drainConsole(iso::ShmHeader *h, std::vector<ConsoleLine> *out)
{
    const uint64_t w = h->consoleWritten.load(std::memory_order_acquire);
    uint64_t r = h->consoleRead.load(std::memory_order_relaxed);
    const iso::ShmConsoleLine *lines = iso::shmConsole(h);
    for (; r < w; ++r) {
        const iso::ShmConsoleLine &l = lines[r % h->consoleCapacity];
        out->push_back(ConsoleLine{l.t_s, std::string(l.text, std::min<size_t>(l.length, iso::kConsoleLineBytes))});
    }
    h->consoleRead.store(r, std::memory_order_release);
}

/** After the worker ended: how, in the course's words. `lastRowTime_s` < 0 when no row exists. */
void classify(iso::ShmHeader *h, const iso::ExitStatus &st, bool killedByGuard, double guard_s,
              double lastRowTime_s, const RunSpec &spec, RunOutcome *o)
{
    const bool inCall = h->inController.load(std::memory_order_relaxed) != 0;
    const auto status = iso::WorkerStatus(h->status.load(std::memory_order_acquire));
    const double callTime = h->call.t_s;
    o->endTime_s = std::max(lastRowTime_s, 0.0);
    o->signal = st.signal;
    auto abnormal = [&](FaultKind kind, const std::string &why, double t) {
        o->end = RunEnd::AbnormalTermination;
        o->fault = kind;
        o->endTime_s = t;
        // A sandbox or memory fault is a sentence of its own; the others name a cause in brackets.
        if (kind == FaultKind::Sandbox || kind == FaultKind::MemoryLimit)
            o->message = "abnormal termination at t = " + fixed2(t) + " s: " + why;
        else
            o->message = "abnormal termination at t = " + fixed2(t) + " s (" + why + ")";
        if (kind != FaultKind::LoopFault) {
            TraceRow r = h->call;
            r.leftCmd_mm_s = r.rightCmd_mm_s = 0;
            o->faultRow = r;
        }
    };
    auto workerError = [&](const std::string &why) {
        o->end = RunEnd::WorkerError;
        o->fault = FaultKind::None;
        o->message = why;
    };

    if (killedByGuard) {
        if (inCall)
            abnormal(FaultKind::WallTimeout,
                     "the controller did not return for " + fixed2(guard_s) +
                         " s of wall time: sleeping or waiting in KobukiNavigationStatechart?",
                     callTime);
        else
            workerError("the simulator worker did not finish within " + fixed2(guard_s) + " s");
        return;
    }
    if (status == iso::WorkerStatus::Finished && st.exited && st.code == 0) {
        switch (iso::EndReason(h->endReason.load(std::memory_order_relaxed))) {
        case iso::EndReason::LoopFault:
            o->loopFaults = h->loopFaults;
            abnormal(FaultKind::LoopFault, ks_fault_describe(h->loopFaults), o->endTime_s);
            return;
        default:
            o->end = RunEnd::Completed;
            if (lastRowTime_s >= 0)
                o->endTime_s = lastRowTime_s + h->period_s;   // the end of the last tick
            o->message = "completed at t = " + fixed2(o->endTime_s) + " s";
            return;
        }
    }
    if (h->sandboxViolation.load(std::memory_order_acquire)) {
        const std::string what(h->sandboxMessage, strnlen(h->sandboxMessage, sizeof h->sandboxMessage));
        if (h->sandboxCaller == 0)   // sandbox::Caller::Worker
            workerError(what + " - stopped by the sandbox; this is a Kobuki Studio bug, please report it");
        else
            abnormal(FaultKind::Sandbox, what + " (not allowed in the simulator)", callTime);
        return;
    }
    if (status == iso::WorkerStatus::Error) {
        workerError(std::string("cannot run the controller: ") +
                    std::string(h->error, strnlen(h->error, sizeof h->error)));
        return;
    }
    if (h->watchdogFired.load(std::memory_order_relaxed)) {
        // By SIGXCPU, or by _exit when the controller blocked that signal.
        char ms[32];
        std::snprintf(ms, sizeof ms, "%g", spec.watchdog_s * 1000.0);
        abnormal(FaultKind::Watchdog,
                 std::string("watchdog: one call of KobukiNavigationStatechart ran for more than ") +
                     ms + " ms of CPU time - an endless loop?",
                 callTime);
        return;
    }
    if (st.signal) {
        if (inCall && h->memoryLimitHit) {
            abnormal(FaultKind::MemoryLimit,
                     "memory limit of " + std::to_string(spec.memoryLimit_MiB) +
                         " MiB exceeded (malloc returned NULL, then " +
                         describeSignal(st.signal, false) + ")",
                     callTime);
        } else if (inCall && st.signal == SIGSYS) {
            // The controller unblocked or ignored SIGSYS, so the kernel ended it without a report.
            abnormal(FaultKind::Sandbox, "the controller made a system call that is not allowed in "
                                         "the simulator (SIGSYS)", callTime);
        } else if (inCall) {
            abnormal(FaultKind::Signal, describeSignal(st.signal, h->stackOverflow != 0), callTime);
        } else {
            workerError("the simulator worker crashed (" + describeSignal(st.signal, false) +
                        ") outside the controller; this is a Kobuki Studio bug, please report it");
        }
        return;
    }
    if (st.exited) {
        if (inCall) {
            o->exitCode = st.code;
            abnormal(FaultKind::Exit, "the controller called exit(" + std::to_string(st.code) + ")",
                     callTime);
        } else {
            workerError("the simulator worker exited unexpectedly (code " + std::to_string(st.code) + ")");
        }
    }
}

/** A private folder for one interactive run's hot-swapped modules. */
bool makeSwapDir(std::string *dir, std::string *error)
{
    std::error_code ec;
    std::string t = (fs::temp_directory_path(ec) / "ks-swap-XXXXXX").string();
    if (ec || !mkdtemp(t.data())) {
        *error = "cannot create a folder for hot-swapped controllers in " + t + ": " + std::strerror(errno);
        return false;
    }
    *dir = t;
    return true;
}

/** Copies a new build's module (and source, for the state probe) into the swap folder. */
bool copyForSwap(const std::string &swapDir, uint32_t seq, const ControllerBuild &build,
                 std::string *modulePath, std::string *sourcePath, std::string *error)
{
    std::error_code ec;
    const fs::path dir = fs::path(swapDir) / std::to_string(seq);
    fs::create_directories(dir, ec);
    const fs::path module = dir / fs::path(build.modulePath).filename();
    if (!ec)
        fs::copy_file(build.modulePath, module, fs::copy_options::overwrite_existing, ec);
    if (ec) {
        *error = "cannot load the new controller: cannot read " + build.modulePath + ": " + ec.message();
        return false;
    }
    *modulePath = module.string();
    sourcePath->clear();
    if (!build.sourcePath.empty()) {
        const fs::path source = dir / fs::path(build.sourcePath).filename();
        if (fs::copy_file(build.sourcePath, source, fs::copy_options::overwrite_existing, ec))
            *sourcePath = source.string();   // else: no state probe for the new module, as before
    }
    return modulePath->size() < iso::kPathBytes && sourcePath->size() < iso::kPathBytes;
}

void appendPartialLine(iso::ShmHeader *h, RunOutcome *o)
{
    const uint32_t n = std::min<uint32_t>(h->partialLength, iso::kConsoleLineBytes);
    if (n > 0)
        o->console.push_back(ConsoleLine{h->call.t_s, std::string(h->partialLine, n)});
    o->droppedConsoleLines = h->droppedConsole.load(std::memory_order_relaxed);
}

} // namespace

std::string workerExecutable()
{
    if (const char *env = std::getenv("KS_WORKER"); env && *env)
        return env;
    std::error_code ec;
    fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        fs::path beside = exe.parent_path() / "ks-sim-worker";
        if (fs::is_regular_file(beside, ec))
            return beside.string();
    }
#ifdef KS_BUILD_WORKER_PATH
    return KS_BUILD_WORKER_PATH;
#else
    return "ks-sim-worker";
#endif
}

RunOutcome runIsolated(const ControllerBuild &build, const RunSpec &spec)
{
    RunOutcome o;
    if (!build.ok) {
        o.end = RunEnd::WorkerError;
        o.message = "the controller did not compile";
        return o;
    }
    const double t0 = iso::monotonicSeconds();
    iso::SharedRegion region;
    iso::WorkerProcess proc;
    std::string error;
    if (!prepareRegion(region, build, spec, iso::WorkerMode::Batch, std::string(), &error) ||
        !spawnWorker(proc, region, false, &error)) {
        o.end = RunEnd::WorkerError;
        o.message = error;
        return o;
    }
    auto *h = static_cast<iso::ShmHeader *>(region.data());
    const double guard = spec.wallTimeout_s > 0 ? spec.wallTimeout_s : 5.0 + 0.05 * spec.duration_s;
    iso::ExitStatus st;
    bool killed = false;
    if (!proc.wait(guard, &st)) {
        proc.kill(&st);
        killed = true;
    }
    o.wall_s = iso::monotonicSeconds() - t0;
    drainRows(h, &o.rows, spec.reportVariables ? &o.variables : nullptr);
    readVariableNames(h, &o.variableNames);
    if (o.variableNames.empty())
        o.variables.clear();   // nothing was reported: no vector of empty vectors
    drainConsole(h, &o.console);
    appendPartialLine(h, &o);
    classify(h, st, killed, guard, o.rows.empty() ? -1.0 : o.rows.back().t_s, spec, &o);
    return o;
}

// ---------------------------------------------------------------------------------------------

struct InteractiveRun::Impl {
    ControllerBuild build;
    RunSpec spec;
    iso::SharedRegion region;
    iso::WorkerProcess proc;
    iso::ShmHeader *h = nullptr;
    bool started = false;
    bool ended = false;
    RunOutcome outcome;
    std::vector<TraceRow> rows;          ///< drained, not yet handed out
    std::vector<RowVariables> values;    ///< parallel to rows
    std::vector<std::string> names;      ///< value columns published so far
    std::vector<ConsoleLine> console;
    uint32_t swapSeq = 0;
    uint64_t requested = 0;
    double lastRowTime_s = -1.0;
    uint64_t watchedCall = 0;
    double watchedSince_s = 0.0;
    /**
     * Folder of hot-swapped modules (and their sources): the sandboxed worker may read it and
     * nothing new elsewhere, so swapController copies each new build in under a fresh name.
     */
    std::string swapDir;

    ~Impl()
    {
        std::error_code ec;
        if (!swapDir.empty())
            fs::remove_all(swapDir, ec);
    }

    void drain()
    {
        const size_t before = rows.size();
        drainRows(h, &rows, &values);
        if (rows.size() > before)
            lastRowTime_s = rows.back().t_s;
        readVariableNames(h, &names);
        drainConsole(h, &console);
    }

    void finish(const iso::ExitStatus &st, bool killedByGuard)
    {
        drain();
        appendPartialLine(h, &outcome);
        classify(h, st, killedByGuard, kInteractiveCallLimit_s, lastRowTime_s, spec, &outcome);
        console.insert(console.end(), outcome.console.begin(), outcome.console.end());
        outcome.console.clear();
        ended = true;
    }

    /** Ends a worker stuck inside one call for too long (wall clock; the CPU watchdog misses sleeps). */
    void guard()
    {
        if (spec.debuggable)
            return;   // a worker at a breakpoint is not stuck
        if (h->inController.load(std::memory_order_relaxed) != 1) {   // not in a call (or loading)
            watchedCall = 0;
            return;
        }
        const uint64_t call = h->calls.load(std::memory_order_relaxed);
        const double now = iso::monotonicSeconds();
        if (call != watchedCall) {
            watchedCall = call;
            watchedSince_s = now;
        } else if (now - watchedSince_s > kInteractiveCallLimit_s) {
            iso::ExitStatus st;
            proc.kill(&st);
            finish(st, true);
        }
    }

    /** Collects what the worker produced and notices its end; never blocks. */
    void pump()
    {
        if (!started || ended)
            return;
        drain();
        iso::ExitStatus st;
        if (proc.poll(&st))
            finish(st, false);
        else
            guard();
    }
};

InteractiveRun::InteractiveRun(const ControllerBuild &build, const RunSpec &spec)
    : m_impl(std::make_unique<Impl>())
{
    m_impl->build = build;
    m_impl->spec = spec;
}

InteractiveRun::~InteractiveRun()
{
    stop();
}

bool InteractiveRun::start(std::string *error)
{
    Impl &d = *m_impl;
    std::string err;
    if (d.started) {
        err = "already started";
    } else if (!d.build.ok) {
        err = "the controller did not compile";
    } else if (makeSwapDir(&d.swapDir, &err) &&
               prepareRegion(d.region, d.build, d.spec, iso::WorkerMode::Interactive, d.swapDir, &err) &&
               spawnWorker(d.proc, d.region, true, &err)) {
        d.h = static_cast<iso::ShmHeader *>(d.region.data());
        d.started = true;
        return true;
    }
    if (error)
        *error = err;
    return false;
}

std::vector<TraceRow> InteractiveRun::advance(uint32_t ticks)
{
    return advance(ticks, nullptr);
}

std::vector<TraceRow> InteractiveRun::poll()
{
    return poll(nullptr);
}

std::vector<TraceRow> InteractiveRun::advance(uint32_t ticks, std::vector<RowVariables> *values)
{
    Impl &d = *m_impl;
    if (d.started && !d.ended && ticks > 0) {
        iso::Command c{uint32_t(iso::CommandKind::Advance), ticks, 0, 0};
        if (d.proc.send(&c, sizeof c))
            d.requested += ticks;
    }
    return poll(values);
}

std::vector<TraceRow> InteractiveRun::poll(std::vector<RowVariables> *values)
{
    Impl &d = *m_impl;
    d.pump();
    std::vector<TraceRow> out;
    out.swap(d.rows);
    if (values) {
        values->clear();
        values->swap(d.values);
    } else {
        d.values.clear();
    }
    return out;
}

std::vector<std::string> InteractiveRun::variableNames() const
{
    Impl &d = *m_impl;
    d.pump();
    return d.names;
}

uint64_t InteractiveRun::ticksRequested() const
{
    return m_impl->requested;
}

int InteractiveRun::workerPid() const
{
    const Impl &d = *m_impl;
    return d.started && !d.ended ? d.proc.pid() : -1;
}

bool InteractiveRun::swapController(const ControllerBuild &newBuild, std::string *report,
                                    SwapResult *result)
{
    Impl &d = *m_impl;
    SwapResult r;
    const double t0 = iso::monotonicSeconds();
    auto done = [&](bool ok) {
        r.ok = ok;
        r.latency_s = iso::monotonicSeconds() - t0;
        if (report) {
            if (!ok) {
                *report = r.message;
            } else {
                std::string text = "swapped at tick " + std::to_string(r.atTick) + "; carried: ";
                for (size_t k = 0; k < r.carried.size(); ++k)
                    text += (k ? ", " : "") + r.carried[k];
                if (r.carried.empty())
                    text += "(nothing)";
                if (!r.notCarried.empty()) {
                    text += "; not carried: ";
                    for (size_t k = 0; k < r.notCarried.size(); ++k)
                        text += (k ? "; " : "") + r.notCarried[k];
                }
                *report = text;
            }
        }
        if (result)
            *result = r;
        return ok;
    };
    d.pump();
    if (!d.started || d.ended) {
        r.message = "the run has ended; start a new run to swap controllers";
        return done(false);
    }
    if (!newBuild.ok) {
        r.message = "the new controller did not compile";
        return done(false);
    }
    if (newBuild.modulePath.size() >= iso::kPathBytes || newBuild.sourcePath.size() >= iso::kPathBytes) {
        r.message = "path too long: " + newBuild.modulePath;
        return done(false);
    }
    const uint32_t seq = ++d.swapSeq;
    // Into the folder the sandbox lets the worker read, under a name never loaded before (the
    // same file twice would share one module's statics); gdb reads the copy from there too.
    std::string modulePath, sourcePath;
    if (!copyForSwap(d.swapDir, seq, newBuild, &modulePath, &sourcePath, &r.message))
        return done(false);
    std::snprintf(d.h->swapModulePath, iso::kPathBytes, "%s", modulePath.c_str());
    std::snprintf(d.h->swapSourcePath, iso::kPathBytes, "%s", sourcePath.c_str());
    iso::Command c{uint32_t(iso::CommandKind::Swap), seq, 0, 0};
    if (!d.proc.send(&c, sizeof c)) {
        r.message = "cannot reach the simulator worker";
        return done(false);
    }
    // The worker answers after the ticks already asked for; rows keep draining meanwhile.
    constexpr double kSwapTimeout_s = 10.0;
    while (d.h->swapDone.load(std::memory_order_acquire) != seq) {
        d.pump();
        if (d.ended) {
            r.message = "the worker ended before the swap: " + d.outcome.message;
            return done(false);
        }
        if (iso::monotonicSeconds() - t0 > kSwapTimeout_s) {
            r.message = "the worker did not answer the swap within 10 s";
            return done(false);
        }
        usleep(100);
    }
    r.atTick = d.h->swapTick;
    const std::string text(d.h->swapReport, strnlen(d.h->swapReport, iso::kSwapReportBytes));
    size_t at = 0;
    while (at < text.size()) {
        size_t nl = text.find('\n', at);
        if (nl == std::string::npos)
            nl = text.size();
        const std::string line = text.substr(at, nl - at);
        at = nl + 1;
        if (line.rfind("carried ", 0) == 0)
            r.carried.push_back(line.substr(8));
        else if (line.rfind("kept ", 0) == 0)
            r.notCarried.push_back(line.substr(5));
        else if (line.rfind("error ", 0) == 0)
            r.message = line.substr(6);
    }
    d.pump();   // the value columns a new static added
    return done(d.h->swapOk != 0);
}

void InteractiveRun::setButton(int button, bool down)
{
    Impl &d = *m_impl;
    if (d.started && !d.ended) {
        iso::Command c{uint32_t(iso::CommandKind::Button), 0, button, down ? 1 : 0};
        d.proc.send(&c, sizeof c);
    }
}

uint64_t InteractiveRun::pendingTicks() const
{
    const Impl &d = *m_impl;
    if (!d.started || d.ended)
        return 0;
    const uint64_t produced = d.h->rowsWritten.load(std::memory_order_acquire);
    return d.requested > produced ? d.requested - produced : 0;
}

void InteractiveRun::stop()
{
    Impl &d = *m_impl;
    if (!d.started || d.ended)
        return;
    iso::Command c{uint32_t(iso::CommandKind::Quit), 0, 0, 0};
    d.proc.send(&c, sizeof c);
    d.proc.closeCommands();
    iso::ExitStatus st;
    // A worker busy in a long advance() or a stuck controller is killed after a short grace.
    if (!d.proc.wait(0.2, &st))
        d.proc.kill(&st);
    d.finish(st, false);
    if (d.outcome.end != RunEnd::AbnormalTermination || d.outcome.fault != FaultKind::LoopFault) {
        // Ended on request: whatever the worker was doing, this is not a fault.
        d.outcome = RunOutcome{};
        d.outcome.endTime_s = std::max(d.lastRowTime_s, 0.0);
        d.outcome.message = "stopped at t = " + fixed2(d.outcome.endTime_s) + " s";
    }
}

bool InteractiveRun::ended() const
{
    Impl &d = *m_impl;
    d.pump();   // rows stay buffered for the next poll()
    return d.ended;
}

const RunOutcome &InteractiveRun::outcome() const
{
    return m_impl->outcome;
}

std::vector<ConsoleLine> InteractiveRun::takeConsole()
{
    Impl &d = *m_impl;
    d.pump();
    std::vector<ConsoleLine> out;
    out.swap(d.console);
    return out;
}

} // namespace ks::sim
