// ks-sim-worker: loads one student controller and simulates it, writing rows and console to shared memory.
//
// The caller (runIsolated / InteractiveRun) creates the region, fills its spec and starts this
// program with the region at fd 3 (and a command socket at fd 4 in interactive mode). Everything
// the caller needs after a crash lives in the region: rows so far, console lines, the inputs of
// the controller call in progress, the fault signal. See sim/isolation/src/shm_layout.h.
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <climits>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <dlfcn.h>
#include <fcntl.h>
#include <pthread.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

#include "ks/sim/debug/state_probe.h"
#include "sandbox.h"
#include "shm_layout.h"
#include "worker_driver.h"

using namespace ks::sim;
using namespace ks::sim::isolation;

namespace {

ShmHeader *g_hdr = nullptr;
KsControllerFn g_student = nullptr;
uint32_t g_tick = 0;
double g_time_s = 0.0;

// ---- console: stdout/stderr become streams into the region's console ring ----

int64_t g_rateSecond = -1;
int g_rateCount = 0;

void commitLine(const char *text, size_t len)
{
    ShmHeader *h = g_hdr;
    const int64_t second = int64_t(std::floor(g_time_s));
    if (second != g_rateSecond) {
        g_rateSecond = second;
        g_rateCount = 0;
    }
    const uint64_t w = h->consoleWritten.load(std::memory_order_relaxed);
    const uint64_t r = h->consoleRead.load(std::memory_order_acquire);
    if ((h->spec.maxConsoleLinesPerSecond > 0 && g_rateCount >= h->spec.maxConsoleLinesPerSecond) ||
        w - r >= h->consoleCapacity) {
        h->droppedConsole.fetch_add(1, std::memory_order_relaxed);
        return;
    }
    ++g_rateCount;
    ShmConsoleLine &slot = shmConsole(h)[w % h->consoleCapacity];
    slot.t_s = g_time_s;
    slot.length = uint32_t(std::min(len, kConsoleLineBytes));
    std::memcpy(slot.text, text, slot.length);
    h->consoleWritten.store(w + 1, std::memory_order_release);
}

ssize_t consoleWrite(void *, const char *buf, size_t size)
{
    ShmHeader *h = g_hdr;
    for (size_t i = 0; i < size; ++i) {
        const char c = buf[i];
        if (c == '\n') {
            commitLine(h->partialLine, h->partialLength);
            h->partialLength = 0;
        } else if (c != '\r' && h->partialLength < kConsoleLineBytes) {
            h->partialLine[h->partialLength++] = c;
        }
    }
    return ssize_t(size);
}

void captureConsole()
{
    cookie_io_functions_t io{};
    io.write = consoleWrite;
    FILE *out = fopencookie(nullptr, "w", io);
    FILE *err = fopencookie(nullptr, "w", io);
    // Unbuffered streams: each printf reaches consoleWrite at once, which assembles lines in the
    // region itself, so text printed just before a crash is kept (and still no system call).
    if (out) {
        setvbuf(out, nullptr, _IONBF, 0);
        stdout = out;
    }
    if (err) {
        setvbuf(err, nullptr, _IONBF, 0);
        stderr = err;
    }
    // Raw write(1/2, ...) from student code goes nowhere; KS_WORKER_DEBUG keeps fd 2 for diagnosis.
    int devnull = open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (devnull >= 0) {
        dup2(devnull, 1);
        if (!std::getenv("KS_WORKER_DEBUG"))
            dup2(devnull, 2);
        close(devnull);
    }
}

// ---- faults ----

uintptr_t g_stackLow = 0;
alignas(16) char g_altStack[1 << 16];

void onFault(int sig, siginfo_t *si, void *)
{
    ShmHeader *h = g_hdr;
    h->faultSignal = sig;
    const auto addr = uintptr_t(si ? si->si_addr : nullptr);
    h->faultAddress = addr;
    // A fault at or below the stack's lowest mapped page (up to 1 GiB below) is a stack overflow,
    // also when one huge local array jumped past the guard gap.
    if (sig == SIGSEGV && g_stackLow && addr < g_stackLow + 65536 && addr + (1ull << 30) > g_stackLow)
        h->stackOverflow = 1;
    // At the memory limit malloc returns NULL (or new throws): the crash that follows is the limit's.
    if ((sig == SIGSEGV || sig == SIGBUS || sig == SIGABRT) && !h->stackOverflow &&
        sandbox::addressSpaceExhausted())
        h->memoryLimitHit = 1;
    std::atomic_signal_fence(std::memory_order_seq_cst);
    raise(sig);   // SA_RESETHAND | SA_NODEFER: the default action ends the process
}

void installFaultHandlers()
{
    stack_t ss{};
    ss.ss_sp = g_altStack;
    ss.ss_size = sizeof g_altStack;
    sigaltstack(&ss, nullptr);
    struct sigaction sa{};
    sa.sa_sigaction = onFault;
    sa.sa_flags = SA_SIGINFO | SA_ONSTACK | SA_RESETHAND | SA_NODEFER;
    sigemptyset(&sa.sa_mask);
    for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGTRAP, SIGSYS})
        sigaction(sig, &sa, nullptr);

    pthread_attr_t attr;
    if (pthread_getattr_np(pthread_self(), &attr) == 0) {
        void *addr = nullptr;
        size_t size = 0;
        if (pthread_attr_getstack(&attr, &addr, &size) == 0)
            g_stackLow = uintptr_t(addr);
        pthread_attr_destroy(&attr);
    }
    rlimit noCore{0, 0};
    setrlimit(RLIMIT_CORE, &noCore);
}

// ---- watchdog: fires when one controller call used watchdog_s of CPU time ----
//
// CPU-time timers (ITIMER_PROF, CLOCK_THREAD_CPUTIME_ID timers) only expire on scheduler ticks
// (4 ms here), too coarse for a 10 ms limit; a one-shot timer per call costs two system calls
// per tick (bench_isolation); a sampling signal would cut the student's sleep()s short. So a
// watchdog thread wakes every `interval` (limit / 10, at most 1 ms) and reads the main thread's
// CPU clock. From its first look inside a call, the CPU time since then is a lower bound of what
// the call used: the watchdog never fires before the limit and fires within one interval after.
// Nothing is done per controller call except two stores.
// Over the limit, the thread signals the main thread once; the handler runs on the interrupted
// stack and compares its depth with the call's: more than 1 MB deeper means a recursion on its
// way to a stack overflow (8 MB of fresh stack pages take ~30 ms of CPU here), which gets 20x the
// limit to end in SIGSEGV; anything else ends the run now.

double g_wdLimit_s = 0.0;
double g_wdInterval_s = 0.0;
pthread_t g_mainThread;
clockid_t g_mainCpuClock;
std::atomic<uint32_t> g_wdIdle{0};        ///< interactive worker waiting for a command
std::atomic<uint32_t> g_wdRecursing{0};   ///< set by the handler: the call is recursing
std::atomic<uint64_t> g_wdAskedCall{0};   ///< call the thread asked the handler about (0 = none)
constexpr uintptr_t kRecursionDepth = 1024 * 1024;
constexpr double kRecursionGrace = 20.0;

double cpuSeconds(clockid_t clock)
{
    timespec ts{};
    clock_gettime(clock, &ts);
    return double(ts.tv_sec) + double(ts.tv_nsec) * 1e-9;
}

[[noreturn]] void fireWatchdog(double used_s)
{
    g_hdr->watchdogCpu_s = used_s;
    g_hdr->watchdogFired.store(1, std::memory_order_relaxed);
    std::atomic_signal_fence(std::memory_order_seq_cst);
    signal(SIGXCPU, SIG_DFL);
    kill(getpid(), SIGXCPU);
    _exit(125);
}

/** On the main thread, asked by the watchdog thread: recursion gets a grace period, else fire. */
void onWatchdogAsk(int)
{
    volatile char here = 0;
    const auto sp = uintptr_t(&here);
    const uintptr_t callSp = g_hdr->callStackDepth;
    if (!g_wdRecursing.load() && callSp > sp && callSp - sp > kRecursionDepth) {
        g_wdRecursing.store(1);
        g_wdAskedCall.store(0);   // the thread asks again at the end of the grace
        return;
    }
    fireWatchdog(cpuSeconds(g_mainCpuClock));
}

void *watchdogThread(void *)
{
    ShmHeader *h = g_hdr;
    uint64_t call = 0;
    bool inCall = false;
    double first = 0.0;
    for (;;) {
        const double nap = g_wdIdle.load(std::memory_order_relaxed) ? 0.02 : g_wdInterval_s;
        timespec ts{time_t(nap), long(std::fmod(nap, 1.0) * 1e9)};
        nanosleep(&ts, nullptr);
        if (h->inController.load(std::memory_order_relaxed) != 1) {
            inCall = false;
            continue;
        }
        const uint64_t c = h->calls.load(std::memory_order_relaxed);
        const double cpu = cpuSeconds(g_mainCpuClock);
        if (!inCall || c != call) {
            inCall = true;
            call = c;
            first = cpu;
            g_wdRecursing.store(0);
            continue;
        }
        const double limit = g_wdRecursing.load() ? kRecursionGrace * g_wdLimit_s : g_wdLimit_s;
        if (cpu - first >= 1.5 * kRecursionGrace * g_wdLimit_s)
            fireWatchdog(cpu - first);   // the handler never answered (SIGPROF blocked or ignored)
        if (cpu - first >= limit && g_wdAskedCall.load() != c) {
            g_wdAskedCall.store(c);
            h->watchdogCpu_s = cpu - first;
            pthread_kill(g_mainThread, SIGPROF);
        }
    }
    return nullptr;
}

void startWatchdog(double limit_s)
{
    if (limit_s <= 0)
        return;
    g_wdLimit_s = limit_s;
    g_wdInterval_s = std::clamp(limit_s / 10.0, 1e-4, 1e-3);
    g_mainThread = pthread_self();
    if (pthread_getcpuclockid(g_mainThread, &g_mainCpuClock) != 0)
        return;   // no watchdog; the caller's wall-clock guard still ends endless loops
    struct sigaction sa{};
    sa.sa_handler = onWatchdogAsk;
    sa.sa_flags = SA_RESTART;   // not SA_ONSTACK: the handler measures the interrupted stack
    sigemptyset(&sa.sa_mask);
    sigaction(SIGPROF, &sa, nullptr);
    // The thread must not take the fault signals meant for student code: it blocks everything.
    sigset_t all, old;
    sigfillset(&all);
    pthread_sigmask(SIG_SETMASK, &all, &old);
    pthread_attr_t attr;
    pthread_attr_init(&attr);
    pthread_attr_setstacksize(&attr, 64 * 1024);
    pthread_t thread;
    if (pthread_create(&thread, &attr, watchdogThread, nullptr) == 0)
        pthread_detach(thread);
    pthread_attr_destroy(&attr);
    pthread_sigmask(SIG_SETMASK, &old, nullptr);
}

void armWatchdog(bool on)
{
    g_wdIdle.store(on ? 0 : 1, std::memory_order_relaxed);
}

// ---- the controller call, seen from the worker ----

void trampoline(const int16_t maxWheelSpeed, const int32_t netDistance, const int32_t netAngle,
                const KobukiSensors_t sensors, const accelerometer_t accelAxes,
                int16_t *const pRightWheelSpeed, int16_t *const pLeftWheelSpeed,
                const bool isSimulator)
{
    ShmHeader *h = g_hdr;
    TraceRow &c = h->call;
    c.tick = g_tick;
    c.t_s = g_time_s;
    c.sensors = sensors;
    c.netDistance = netDistance;
    c.netAngle = netAngle;
    c.accel = accelAxes;
    volatile char here = 0;
    h->callStackDepth = uintptr_t(&here);   // for the watchdog's recursion check
    h->calls.store(h->calls.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    h->inController.store(1, std::memory_order_relaxed);
    std::atomic_signal_fence(std::memory_order_seq_cst);
    g_student(maxWheelSpeed, netDistance, netAngle, sensors, accelAxes, pRightWheelSpeed,
              pLeftWheelSpeed, isSimulator);
    std::atomic_signal_fence(std::memory_order_seq_cst);
    h->inController.store(0, std::memory_order_relaxed);
}

[[noreturn]] void finish(EndReason reason)
{
    fflush(stdout);
    fflush(stderr);
    g_hdr->endReason.store(uint32_t(reason), std::memory_order_relaxed);
    g_hdr->status.store(uint32_t(WorkerStatus::Finished), std::memory_order_release);
    _exit(0);
}

[[noreturn]] void fail(const std::string &message)
{
    std::snprintf(g_hdr->error, sizeof g_hdr->error, "%s", message.c_str());
    g_hdr->status.store(uint32_t(WorkerStatus::Error), std::memory_order_release);
    _exit(2);
}

// ---- the sandbox: who is calling, what a blocked call tried ----

sandbox::Caller sandboxCaller()
{
    switch (g_hdr->inController.load(std::memory_order_relaxed)) {
    case 0: return sandbox::Caller::Worker;
    case kLoadingController: return sandbox::Caller::Loading;
    default: return sandbox::Caller::Controller;
    }
}

[[noreturn]] void onSandboxViolation(sandbox::Caller who, const char *what)
{
    ShmHeader *h = g_hdr;
    const char *subject = who == sandbox::Caller::Worker ? "the simulator worker" : "the controller";
    const char *when = who == sandbox::Caller::Loading ? " while its module was being loaded" : "";
    std::snprintf(h->sandboxMessage, sizeof h->sandboxMessage, "%s %s%s", subject, what, when);
    h->sandboxCaller = uint32_t(who);
    h->sandboxViolation.store(1, std::memory_order_release);
    syscall(SYS_exit_group, 126);
    _exit(126);
}

sandbox::Policy g_policy;   ///< must outlive the process (the SIGSYS handler reads it)

/** What the worker reads after confinement: its inputs and the system's shared libraries. */
void fillPolicy(const ShmSpec &spec)
{
    auto add = [](std::vector<std::string> &list, const char *path) {
        if (path[0])
            list.emplace_back(path);
    };
    for (const char *lib : {"/lib", "/lib64", "/usr/lib", "/usr/lib64", "/usr/local/lib", "/etc/ld.so.cache"}) {
        add(g_policy.readable, lib);
        add(g_policy.loadable, lib);
    }
    for (const char *path : {spec.modulePath, spec.swapDir}) {
        add(g_policy.readable, path);
        add(g_policy.loadable, path);
    }
    add(g_policy.readable, spec.sourcePath);
    add(g_policy.readable, spec.worldPath);
    g_policy.memoryLimit_bytes = uint64_t(spec.memoryLimit_MiB) << 20;
    g_policy.caller = sandboxCaller;
    g_policy.onViolation = onSandboxViolation;
}

/** Says once per run, on the console at t = 0, which parts of the sandbox this kernel lacks. */
void reportMissing(const sandbox::Notes &notes)
{
    if (notes.missing.empty())
        return;
    std::string text = "[sandbox] not available here:";
    for (size_t i = 0; i < notes.missing.size(); ++i)
        text += (i ? "; " : " ") + notes.missing[i];
    commitLine(text.c_str(), text.size());
    if (std::getenv("KS_WORKER_DEBUG"))
        dprintf(2, "ks-sim-worker: %s\n", text.c_str());
}

// ---- controller modules: the loaded one, its state probe, the reported variables, hot swap ----

struct Module {
    void *handle = nullptr;
    uintptr_t base = 0;
    std::vector<debug::ElfSymbol> symbols;
    std::optional<debug::StateProbe> probe;
};

std::vector<std::unique_ptr<Module>> g_modules;   ///< every module loaded (never unloaded); back() runs
std::vector<std::string> g_columnNames;            ///< = ShmHeader::variableNames
std::vector<const debug::ProbedVariable *> g_columns;   ///< current module's variable, nullptr = NaN

/** dlopen's `path` as student code (a fault while loading is the controller's, at t = 0). */
void *loadStudentModule(const char *path)
{
    g_hdr->inController.store(kLoadingController, std::memory_order_relaxed);
    void *handle = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    g_hdr->inController.store(0, std::memory_order_relaxed);
    return handle;
}

/** Attaches the state probe and reads the module's symbols (both best effort). */
void attachModule(Module &m, const char *sourcePath, const char *modulePath)
{
    std::string error;
    debug::readElfSymbols(modulePath, &m.symbols, &error);
    m.base = debug::moduleLoadBase(m.handle, &error);
    if (sourcePath[0]) {
        Diagnostics ignored;
        m.probe = debug::StateProbe::attach(sourcePath, modulePath, m.handle, &ignored);
    }
}

/** Maps the value columns onto the current module's variables; new ones are appended. */
void mapColumns(bool appendNew)
{
    ShmHeader *h = g_hdr;
    if (!h->spec.reportVariables)
        return;
    const Module &m = *g_modules.back();
    auto find = [&](const std::string &name) -> const debug::ProbedVariable * {
        if (!m.probe)
            return nullptr;
        for (const debug::ProbedVariable &v : m.probe->variables())
            if (v.name == name)
                return &v;
        return nullptr;
    };
    g_columns.assign(g_columnNames.size(), nullptr);
    for (size_t j = 0; j < g_columnNames.size(); ++j)
        g_columns[j] = find(g_columnNames[j]);
    if (appendNew && m.probe) {
        for (const debug::ProbedVariable &v : m.probe->variables()) {
            if (g_columnNames.size() >= kMaxVariables)
                break;
            if (std::find(g_columnNames.begin(), g_columnNames.end(), v.name) != g_columnNames.end())
                continue;
            std::snprintf(h->variableNames[g_columnNames.size()], kNameBytes, "%s", v.name.c_str());
            g_columnNames.push_back(v.name);
            g_columns.push_back(&v);
        }
    }
    h->variableCount.store(uint32_t(g_columnNames.size()), std::memory_order_release);
}

/** The first module's columns: the requested names, or every scalar static the probe found. */
void initColumns()
{
    ShmHeader *h = g_hdr;
    const uint32_t n = std::min<uint32_t>(h->spec.requestedCount, kMaxVariables);
    for (uint32_t j = 0; j < n; ++j) {
        g_columnNames.emplace_back(h->spec.requested[j], strnlen(h->spec.requested[j], kNameBytes));
        std::memcpy(h->variableNames[j], h->spec.requested[j], kNameBytes);
    }
    mapColumns(n == 0);
}

/** Appends a row and the controller's variables, waiting while the ring is full (interactive callers drain it). */
void publishRow(const TraceRow &row)
{
    ShmHeader *h = g_hdr;
    const uint64_t w = h->rowsWritten.load(std::memory_order_relaxed);
    while (w - h->rowsRead.load(std::memory_order_acquire) >= h->rowCapacity)
        usleep(500);
    const uint64_t slot = w % h->rowCapacity;
    shmRows(h)[slot] = row;
    ShmValues &values = shmValues(h)[slot];
    values.count = uint32_t(g_columns.size());
    for (size_t j = 0; j < g_columns.size(); ++j)
        values.v[j] = g_columns[j] ? debug::readProbedVariable(*g_columns[j]) : NAN;
    h->rowsWritten.store(w + 1, std::memory_order_release);
}

/** Hot swap at a tick boundary: load the new module, carry the statics, call it from now on. */
void swapModule(WorkerDriver &driver, uint32_t seq)
{
    ShmHeader *h = g_hdr;
    std::string report;
    bool ok = false;
    const std::string path(h->swapModulePath, strnlen(h->swapModulePath, kPathBytes));
    const std::string source(h->swapSourcePath, strnlen(h->swapSourcePath, kPathBytes));
    const std::string loadPath = path;
    // The same file again would share the loaded module's statics. The caller copies every new
    // module into the run's swap folder under a fresh name (the sandbox lets the worker read that
    // folder and write nowhere), so this only catches a caller that did not.
    if (void *already = dlopen(path.c_str(), RTLD_NOW | RTLD_NOLOAD)) {
        dlclose(already);
        report = "error the new controller module " + path + " is already loaded\n";
    }
    auto m = std::make_unique<Module>();
    KsControllerFn fn = nullptr;
    if (report.empty()) {
        m->handle = loadStudentModule(loadPath.c_str());
        if (!m->handle)
            report = std::string("error cannot load the new controller: ") + dlerror() + "\n";
        else if (!(fn = reinterpret_cast<KsControllerFn>(dlsym(m->handle, "KobukiNavigationStatechart"))))
            report = "error the new controller module has no function KobukiNavigationStatechart\n";
    }
    if (fn) {
        attachModule(*m, source.c_str(), loadPath.c_str());
        const Module &old = *g_modules.back();
        const debug::CarryReport carry = debug::carryStatics(old.symbols, old.base, m->symbols, m->base);
        for (const std::string &name : carry.carried)
            report += "carried " + name + "\n";
        for (const std::string &why : carry.notCarried)
            report += "kept " + why + "\n";
        g_student = fn;
        g_modules.push_back(std::move(m));
        const Module &now = *g_modules.back();
        if (now.probe)
            driver.setStateProbe(&debug::StateProbe::readThunk, const_cast<debug::StateProbe *>(&*now.probe));
        else
            driver.setStateProbe(nullptr, nullptr);
        mapColumns(h->spec.requestedCount == 0);
        ok = true;
    }
    std::snprintf(h->swapReport, kSwapReportBytes, "%s", report.c_str());
    h->swapOk = ok ? 1 : 0;
    h->swapTick = driver.tickCount();
    h->swapDone.store(seq, std::memory_order_release);
}

/** One tick; false when the run must end (a fatal loop fault). */
bool step(WorkerDriver &driver)
{
    g_tick = driver.tickCount();
    g_time_s = driver.nextCallTime_s();
    const TraceRow &row = driver.tick();
    publishRow(row);
    if (row.events & kEventFault) {
        g_hdr->loopFaults = row.faults;
        return false;
    }
    return true;
}

[[noreturn]] void runBatch(WorkerDriver &driver)
{
    const double end = g_hdr->spec.duration_s - 1e-9;
    while (driver.nextCallTime_s() < end) {
        if (!step(driver))
            finish(EndReason::LoopFault);
    }
    finish(EndReason::Duration);
}

[[noreturn]] void runInteractive(WorkerDriver &driver)
{
    const double duration = g_hdr->spec.duration_s;
    for (;;) {
        Command cmd{};
        size_t got = 0;
        armWatchdog(false);   // idle: no samples while waiting for the caller
        while (got < sizeof cmd) {
            ssize_t n = read(kCmdFd, reinterpret_cast<char *>(&cmd) + got, sizeof cmd - got);
            if (n == 0)
                finish(EndReason::Quit);   // the caller went away
            if (n < 0) {
                if (errno == EINTR)
                    continue;
                finish(EndReason::Quit);
            }
            got += size_t(n);
        }
        armWatchdog(true);
        switch (CommandKind(cmd.kind)) {
        case CommandKind::Advance:
            for (uint32_t i = 0; i < cmd.ticks; ++i) {
                if (duration > 0 && driver.nextCallTime_s() >= duration - 1e-9)
                    finish(EndReason::Duration);
                if (!step(driver))
                    finish(EndReason::LoopFault);
            }
            break;
        case CommandKind::Button:
            driver.setButton(cmd.button, cmd.down != 0);
            break;
        case CommandKind::Quit:
            finish(EndReason::Quit);
        case CommandKind::Swap:
            swapModule(driver, cmd.ticks);
            break;
        }
    }
}

} // namespace

int main(int argc, char **argv)
{
    long parent = -1;
    for (int i = 1; i + 1 < argc; ++i) {
        if (std::strcmp(argv[i], "--parent") == 0)
            parent = std::strtol(argv[i + 1], nullptr, 10);
    }
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    // The caller died before the death signal was set. (A wrapper such as perf, valgrind or gdb
    // may sit between us and the caller: only a caller that no longer exists counts.)
    if (parent > 0 && getppid() != parent && kill(pid_t(parent), 0) != 0)
        return 2;

    struct stat st{};
    if (fstat(kShmFd, &st) != 0 || size_t(st.st_size) < sizeof(ShmHeader)) {
        std::fprintf(stderr, "ks-sim-worker: no shared memory at fd %d; this program is started by "
                             "kobuki-studio, not by hand\n", kShmFd);
        return 2;
    }
    void *mem = mmap(nullptr, size_t(st.st_size), PROT_READ | PROT_WRITE, MAP_SHARED, kShmFd, 0);
    if (mem == MAP_FAILED)
        return 2;
    g_hdr = static_cast<ShmHeader *>(mem);
    if (g_hdr->magic != kShmMagic || g_hdr->version != kShmVersion) {
        std::fprintf(stderr, "ks-sim-worker: shared memory version mismatch\n");
        return 2;
    }
    g_hdr->status.store(uint32_t(WorkerStatus::Running), std::memory_order_release);

    captureConsole();
    installFaultHandlers();

    // A debugger (GdbSession) may attach: allow it without an ancestor relation (Yama).
    if (g_hdr->spec.debuggable)
        prctl(PR_SET_PTRACER, PR_SET_PTRACER_ANY);

    // The sandbox goes up before the module is loaded: its constructors are student code too.
    // Landlock binds this thread and the ones it starts, the filter is synchronised onto all.
    tzset();   // localtime() in student code must not need /etc/localtime later
    fillPolicy(g_hdr->spec);
    sandbox::Notes notes;
    sandbox::confineFiles(g_policy, &notes);
    startWatchdog(g_hdr->spec.watchdog_s);
    sandbox::confineSystemCalls(g_policy, &notes);
    reportMissing(notes);

    // Loading runs student code too (constructors): a fault now is the controller's, at t = 0.
    void *module = loadStudentModule(g_hdr->spec.modulePath);
    if (!module)
        fail(std::string("cannot load the controller: ") + dlerror());
    g_student = reinterpret_cast<KsControllerFn>(dlsym(module, "KobukiNavigationStatechart"));
    if (!g_student)
        fail("the controller module has no function KobukiNavigationStatechart");

    std::string error;
    std::unique_ptr<WorkerDriver> driver = makeDriver(g_hdr->spec, shmInputs(g_hdr), trampoline, &error);
    if (!driver)
        fail(error);
    g_hdr->period_s = driver->period_s();
    g_time_s = driver->nextCallTime_s();

    // The controller's state (template shape: an enum-typed `state` variable) goes into every row,
    // so monitors, --break and the GUI can name it, and its scalar statics into the value ring.
    // Controllers of another shape just show no state and no variables.
    g_modules.push_back(std::make_unique<Module>());
    g_modules.back()->handle = module;
    attachModule(*g_modules.back(), g_hdr->spec.sourcePath, g_hdr->spec.modulePath);
    if (const auto &probe = g_modules.back()->probe)
        driver->setStateProbe(&debug::StateProbe::readThunk, const_cast<debug::StateProbe *>(&*probe));
    initColumns();

    if (WorkerMode(g_hdr->spec.mode) == WorkerMode::Interactive)
        runInteractive(*driver);
    runBatch(*driver);
}
