// Linux implementation of the worker's sandbox: Landlock, rlimits and a libseccomp allow-list.
//
// Sections: Landlock (confineFiles) | the SIGSYS handler (describing or replaying a blocked call)
// | the allow-list and rlimits (confineSystemCalls) | addressSpaceExhausted.
#include "sandbox.h"

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>

#include <dlfcn.h>
#include <fcntl.h>
#include <linux/landlock.h>
#include <sched.h>
#include <spawn.h>
#include <seccomp.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/random.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <ucontext.h>
#include <unistd.h>

// Landlock constants newer than the kernel headers of the build machine (Debian 12: 6.1).
#ifndef LANDLOCK_ACCESS_FS_TRUNCATE
#define LANDLOCK_ACCESS_FS_TRUNCATE (1ULL << 14)
#endif
#ifndef LANDLOCK_ACCESS_FS_IOCTL_DEV
#define LANDLOCK_ACCESS_FS_IOCTL_DEV (1ULL << 15)
#endif
#ifndef LANDLOCK_ACCESS_NET_BIND_TCP
#define LANDLOCK_ACCESS_NET_BIND_TCP (1ULL << 0)
#define LANDLOCK_ACCESS_NET_CONNECT_TCP (1ULL << 1)
#endif
#ifndef LANDLOCK_SCOPE_ABSTRACT_UNIX_SOCKET
#define LANDLOCK_SCOPE_ABSTRACT_UNIX_SOCKET (1ULL << 0)
#define LANDLOCK_SCOPE_SIGNAL (1ULL << 1)
#endif

namespace ks::sim::isolation::sandbox {
namespace {

const Policy *g_policy = nullptr;
uint64_t g_key = 0;              ///< arg 5 of a replayed file call (the filter lets it through)
uint64_t g_baseline_bytes = 0;   ///< address space when confineFiles ran
uint64_t g_memoryLimit_bytes = 0;

/** The ruleset attribute of Landlock ABI 6 (the header of the build machine may be older). */
struct RulesetAttr {
    uint64_t handledAccessFs;
    uint64_t handledAccessNet;
    uint64_t scoped;
};

uint64_t addressSpaceBytes()
{
    FILE *f = std::fopen("/proc/self/statm", "re");
    unsigned long pages = 0;
    if (f) {
        if (std::fscanf(f, "%lu", &pages) != 1)
            pages = 0;
        std::fclose(f);
    }
    return uint64_t(pages) * uint64_t(sysconf(_SC_PAGESIZE));
}

void landlock(const Policy &policy, Notes *notes)
{
    const long abi = syscall(SYS_landlock_create_ruleset, nullptr, 0, LANDLOCK_CREATE_RULESET_VERSION);
    if (abi < 1) {
        notes->missing.push_back(std::string("Landlock (") + std::strerror(errno) +
                                 "): files are confined by the system-call filter only");
        return;
    }
    RulesetAttr attr{};
    attr.handledAccessFs = (LANDLOCK_ACCESS_FS_MAKE_SYM << 1) - 1;   // every ABI 1 right
    if (abi >= 2)
        attr.handledAccessFs |= LANDLOCK_ACCESS_FS_REFER;
    if (abi >= 3)
        attr.handledAccessFs |= LANDLOCK_ACCESS_FS_TRUNCATE;
    if (abi >= 5)
        attr.handledAccessFs |= LANDLOCK_ACCESS_FS_IOCTL_DEV;
    size_t size = sizeof(uint64_t);
    if (abi >= 4) {
        attr.handledAccessNet = LANDLOCK_ACCESS_NET_BIND_TCP | LANDLOCK_ACCESS_NET_CONNECT_TCP;
        size = 2 * sizeof(uint64_t);
    } else {
        notes->missing.push_back("Landlock TCP rules (kernel ABI " + std::to_string(abi) +
                                 " < 4): sockets are blocked by the system-call filter only");
    }
    if (abi >= 6) {
        attr.scoped = LANDLOCK_SCOPE_ABSTRACT_UNIX_SOCKET | LANDLOCK_SCOPE_SIGNAL;
        size = sizeof attr;
    } else {
        notes->missing.push_back("Landlock signal scoping (kernel ABI " + std::to_string(abi) +
                                 " < 6): signals to other processes are blocked by the system-call filter only");
    }
    const int ruleset = int(syscall(SYS_landlock_create_ruleset, &attr, size, 0));
    if (ruleset < 0) {
        notes->missing.push_back(std::string("Landlock ruleset (") + std::strerror(errno) +
                                 "): files are confined by the system-call filter only");
        return;
    }
    for (const std::string &path : policy.readable) {
        const int fd = open(path.c_str(), O_PATH | O_CLOEXEC);
        if (fd < 0)
            continue;   // a path that does not exist needs no rule
        struct stat st{};
        fstat(fd, &st);
        landlock_path_beneath_attr rule{};
        rule.allowed_access = LANDLOCK_ACCESS_FS_READ_FILE;
        if (S_ISDIR(st.st_mode))
            rule.allowed_access |= LANDLOCK_ACCESS_FS_READ_DIR;
        rule.parent_fd = fd;
        syscall(SYS_landlock_add_rule, ruleset, LANDLOCK_RULE_PATH_BENEATH, &rule, 0);
        close(fd);
    }
    if (syscall(SYS_landlock_restrict_self, ruleset, 0) != 0)
        notes->missing.push_back(std::string("Landlock (") + std::strerror(errno) +
                                 "): files are confined by the system-call filter only");
    close(ruleset);
}

// ---- the SIGSYS handler ----

/** The six arguments and the result register of the trapped call. */
struct TrappedCall {
    long nr = 0;
    long a[6] = {};
};

#if defined(__x86_64__)
constexpr bool kFilterSupported = true;
void readArgs(const ucontext_t *uc, TrappedCall *c)
{
    const greg_t *g = uc->uc_mcontext.gregs;
    const int regs[6] = {REG_RDI, REG_RSI, REG_RDX, REG_R10, REG_R8, REG_R9};
    for (int i = 0; i < 6; ++i)
        c->a[i] = long(g[regs[i]]);
}
void setResult(ucontext_t *uc, long r) { uc->uc_mcontext.gregs[REG_RAX] = greg_t(r); }
#elif defined(__aarch64__)
constexpr bool kFilterSupported = true;
void readArgs(const ucontext_t *uc, TrappedCall *c)
{
    for (int i = 0; i < 6; ++i)
        c->a[i] = long(uc->uc_mcontext.regs[i]);
}
void setResult(ucontext_t *uc, long r) { uc->uc_mcontext.regs[0] = (unsigned long long)r; }
#else
constexpr bool kFilterSupported = false;
void readArgs(const ucontext_t *, TrappedCall *) {}
void setResult(ucontext_t *, long) {}
#endif

constexpr int kWriteFlags = O_ACCMODE | O_CREAT | O_TRUNC | O_APPEND | (O_TMPFILE & ~O_DIRECTORY);

/** A path argument of student code, bounded (an invalid pointer faults: reported as a crash). */
void copyPath(long arg, char *out, size_t size)
{
    const char *p = reinterpret_cast<const char *>(arg);
    if (!p) {
        std::snprintf(out, size, "(null)");
        return;
    }
    size_t i = 0;
    for (; i + 1 < size && p[i]; ++i)
        out[i] = p[i];
    out[i] = 0;
    if (i + 1 == size && i >= 4)
        std::memcpy(out + i - 3, "...", 3);
}

/** The path a file call names, or nullptr when the call names none. */
long pathArg(const TrappedCall &c)
{
    switch (c.nr) {
#ifdef SYS_open
    case SYS_open:
    case SYS_creat:
    case SYS_stat:
    case SYS_lstat:
    case SYS_access:
    case SYS_readlink:
#endif
    case SYS_execve:
        return c.a[0];
    case SYS_openat:
    case SYS_openat2:
    case SYS_newfstatat:
    case SYS_statx:
    case SYS_faccessat:
    case SYS_faccessat2:
    case SYS_readlinkat:
    case SYS_execveat:
        return c.a[1];
    default:
        return 0;
    }
}

/** Calls the simulator replays for its own code: reads of files and folders (Landlock decides). */
bool replayable(long nr)
{
    switch (nr) {
    case SYS_openat:
    case SYS_newfstatat:
    case SYS_statx:
    case SYS_faccessat:
    case SYS_faccessat2:
    case SYS_readlinkat:
    case SYS_getdents64:
        return true;
    default:
        return false;
    }
}

bool opensForWriting(const TrappedCall &c)
{
    switch (c.nr) {
#ifdef SYS_open
    case SYS_open: return (c.a[1] & kWriteFlags) != 0;
    case SYS_creat: return true;
#endif
    case SYS_openat: return (c.a[2] & kWriteFlags) != 0;
    default: return false;
    }
}

/** The path is one of `list` or beneath one of its folders. */
bool listed(const std::vector<std::string> &list, const char *path)
{
    const size_t n = std::strlen(path);
    for (const std::string &entry : list) {
        if (n < entry.size() || std::memcmp(path, entry.data(), entry.size()) != 0)
            continue;
        if (n == entry.size() || path[entry.size()] == '/' || entry.back() == '/')
            return true;
    }
    return false;
}

std::string signalText(long sig)
{
    if (sig == 0)
        return "signal 0 (a probe)";
    const char *abbrev = sigabbrev_np(int(sig));
    return abbrev ? std::string("SIG") + abbrev : "signal " + std::to_string(sig);
}

std::string processText(long pid)
{
    if (pid == -1)
        return "every process it may signal";
    if (pid == 0)
        return "its process group";
    if (pid < -1)
        return "process group " + std::to_string(-pid);
    std::string text = "process " + std::to_string(pid);
    if (pid == getppid())
        text += " (the program that started the simulator)";
    return text;
}

std::string prctlText(long option)
{
    switch (option) {
    case PR_SET_PDEATHSIG: return "PR_SET_PDEATHSIG";
    case PR_SET_DUMPABLE: return "PR_SET_DUMPABLE";
    case PR_SET_NAME: return "PR_SET_NAME";
    case PR_SET_SECCOMP: return "PR_SET_SECCOMP";
    case PR_SET_NO_NEW_PRIVS: return "PR_SET_NO_NEW_PRIVS";
    case PR_SET_PTRACER: return "PR_SET_PTRACER";
    case PR_CAPBSET_DROP: return "PR_CAPBSET_DROP";
    default: return "option " + std::to_string(option);
    }
}

/** "tried to open /etc/passwd": what the blocked call attempted, in a student's words. */
std::string describe(const TrappedCall &c)
{
    char path[256];
    const long p = pathArg(c);
    if (p)
        copyPath(p, path, sizeof path);
    switch (c.nr) {
#ifdef SYS_open
    case SYS_open:
    case SYS_creat:
#endif
    case SYS_openat:
    case SYS_openat2:
        return std::string("tried to open ") + path + (opensForWriting(c) ? " for writing" : "");
#ifdef SYS_open
    case SYS_stat:
    case SYS_lstat:
    case SYS_access:
    case SYS_readlink:
#endif
    case SYS_newfstatat:
    case SYS_statx:
    case SYS_faccessat:
    case SYS_faccessat2:
    case SYS_readlinkat:
        return std::string("tried to look up the file ") + path;
    case SYS_getdents64:
        return "tried to list a folder";
    case SYS_execve:
    case SYS_execveat:
        return std::string("tried to run the program ") + path;
#ifdef SYS_fork
    case SYS_fork:
    case SYS_vfork:
#endif
        return "tried to start a new process (fork)";
    case SYS_clone:
        return (c.a[0] & CLONE_THREAD) ? "tried to start a thread"
                                       : "tried to start a new process (fork, system or popen)";
    case SYS_clone3: {
        const auto *flags = reinterpret_cast<const uint64_t *>(c.a[0]);
        return (flags && (*flags & CLONE_THREAD)) ? "tried to start a thread"
                                                  : "tried to start a new process (fork, system or popen)";
    }
    case SYS_socket:
    case SYS_socketpair:
        return c.a[0] == AF_UNIX ? "tried to open a local (Unix) socket"
               : c.a[0] == AF_INET || c.a[0] == AF_INET6 ? "tried to open a network socket"
                                                         : "tried to open a socket";
    case SYS_connect:
    case SYS_bind:
    case SYS_listen:
    case SYS_accept:
    case SYS_accept4:
    case SYS_sendto:
    case SYS_sendmsg:
    case SYS_recvfrom:
    case SYS_recvmsg:
        return "tried to use a network connection";
    case SYS_kill:
        return "tried to send " + signalText(c.a[1]) + " to " + processText(c.a[0]);
    case SYS_tgkill:
        return "tried to send " + signalText(c.a[2]) + " to " + processText(c.a[0]);
    case SYS_tkill:
        return "tried to send " + signalText(c.a[1]) + " to thread " + std::to_string(c.a[0]);
    case SYS_ptrace:
        return "tried to use ptrace (to debug or control another process)";
    case SYS_process_vm_readv:
    case SYS_process_vm_writev:
        return "tried to read or write another process's memory";
    case SYS_prctl:
        return "tried to call prctl (" + prctlText(c.a[0]) + ")";
#ifdef SYS_setrlimit
    case SYS_setrlimit:
#endif
    case SYS_prlimit64:
        return "tried to change its resource limits (setrlimit)";
    case SYS_rt_sigaction:
        return "tried to take over SIGSYS, the signal that reports blocked system calls";
    case SYS_write:
    case SYS_writev:
    case SYS_pwrite64:
        return "tried to write to file descriptor " + std::to_string(c.a[0]);
    case SYS_ioctl:
        return "tried to call ioctl on file descriptor " + std::to_string(c.a[0]);
    case SYS_seccomp:
        return "tried to change its system-call filter";
    default: {
        // (libseccomp allocates the name; a blocked call is the end of the process anyway.)
        char *name = seccomp_syscall_resolve_num_arch(SCMP_ARCH_NATIVE, int(c.nr));
        std::string text = std::string("tried to call ") + (name ? name : "system call") +
                           " (system call " + std::to_string(c.nr) + ")";
        std::free(name);
        return text;
    }
    }
}

/**
 * fstat's form of newfstatat/statx: AT_EMPTY_PATH with an empty (or NULL) path, so the kernel
 * looks nothing up and only reads an open descriptor. The string is read here, in the handler:
 * no other thread of student code exists that could change it before the replay.
 */
bool statOfOpenDescriptor(const TrappedCall &c)
{
    long flags = 0;
    if (c.nr == SYS_newfstatat)
        flags = c.a[3];
    else if (c.nr == SYS_statx)
        flags = c.a[2];
    else
        return false;
    const char *path = reinterpret_cast<const char *>(c.a[1]);
    return (flags & AT_EMPTY_PATH) != 0 && (!path || path[0] == 0);
}

void onSigsys(int, siginfo_t *si, void *context)
{
    auto *uc = static_cast<ucontext_t *>(context);
    TrappedCall c;
    c.nr = si->si_syscall;
    readArgs(uc, &c);
    const Caller who = g_policy->caller ? g_policy->caller() : Caller::Controller;
    bool replay = statOfOpenDescriptor(c);
    if (!replay && replayable(c.nr) && !opensForWriting(c)) {
        if (who == Caller::Worker) {
            replay = true;
        } else if (who == Caller::Loading && pathArg(c)) {
            char path[4096];
            copyPath(pathArg(c), path, sizeof path);
            replay = listed(g_policy->loadable, path);
        }
    }
    if (replay) {
        const int saved = errno;
        const long r = syscall(c.nr, c.a[0], c.a[1], c.a[2], c.a[3], c.a[4], g_key);
        setResult(uc, r == -1 ? -errno : r);
        errno = saved;
        return;
    }
    g_policy->onViolation(who, describe(c).c_str());
    _exit(126);
}

// ---- the allow-list ----

void allow(scmp_filter_ctx ctx, int nr, unsigned count = 0, const scmp_arg_cmp *args = nullptr)
{
    if (nr < 0)
        return;   // not a system call of this architecture
    seccomp_rule_add_array(ctx, SCMP_ACT_ALLOW, nr, count, args);
}

void allow(scmp_filter_ctx ctx, int nr, scmp_arg_cmp a)
{
    allow(ctx, nr, 1, &a);
}

void allowList(scmp_filter_ctx ctx)
{
    // Memory, time, waiting, the worker's own signals, reading its open descriptors, exit.
    for (int nr : {SCMP_SYS(read), SCMP_SYS(readv), SCMP_SYS(pread64), SCMP_SYS(lseek),
                   SCMP_SYS(close), SCMP_SYS(fstat), SCMP_SYS(fcntl), SCMP_SYS(mmap),
                   SCMP_SYS(munmap), SCMP_SYS(mprotect), SCMP_SYS(mremap), SCMP_SYS(brk),
                   SCMP_SYS(madvise), SCMP_SYS(mincore), SCMP_SYS(futex), SCMP_SYS(nanosleep),
                   SCMP_SYS(clock_nanosleep), SCMP_SYS(clock_gettime), SCMP_SYS(clock_getres),
                   SCMP_SYS(gettimeofday), SCMP_SYS(time), SCMP_SYS(sched_yield),
                   SCMP_SYS(sched_getaffinity), SCMP_SYS(getcpu), SCMP_SYS(getpid),
                   SCMP_SYS(gettid), SCMP_SYS(getppid), SCMP_SYS(getuid), SCMP_SYS(geteuid),
                   SCMP_SYS(getgid), SCMP_SYS(getegid), SCMP_SYS(getrusage), SCMP_SYS(times),
                   SCMP_SYS(sysinfo), SCMP_SYS(uname), SCMP_SYS(getrandom), SCMP_SYS(getrlimit),
                   SCMP_SYS(rt_sigprocmask), SCMP_SYS(rt_sigreturn), SCMP_SYS(sigaltstack),
                   SCMP_SYS(rt_sigpending), SCMP_SYS(rt_sigtimedwait), SCMP_SYS(rt_sigsuspend),
                   SCMP_SYS(pause), SCMP_SYS(poll), SCMP_SYS(ppoll), SCMP_SYS(select),
                   SCMP_SYS(pselect6), SCMP_SYS(restart_syscall), SCMP_SYS(set_robust_list),
                   SCMP_SYS(rseq), SCMP_SYS(exit), SCMP_SYS(exit_group)})
        allow(ctx, nr);
    // Writing to descriptors already open: stdout/stderr (/dev/null or a KS_WORKER_DEBUG
    // terminal), the region, the command socket. Pipes reach nothing outside the worker (the
    // sanitizers probe memory through one).
    for (int nr : {SCMP_SYS(write), SCMP_SYS(writev), SCMP_SYS(pipe), SCMP_SYS(pipe2)})
        allow(ctx, nr);
    // Signals to itself only (raise, abort, the watchdog); SIGSYS stays with the sandbox.
    const auto self = scmp_datum_t(getpid());
    allow(ctx, SCMP_SYS(kill), SCMP_A0(SCMP_CMP_EQ, self));
    allow(ctx, SCMP_SYS(tgkill), SCMP_A0(SCMP_CMP_EQ, self));
    allow(ctx, SCMP_SYS(rt_sigaction), SCMP_A0(SCMP_CMP_NE, SIGSYS));
    // Reading limits (pthread_getattr_np), never setting them.
    allow(ctx, SCMP_SYS(prlimit64), SCMP_A2(SCMP_CMP_EQ, 0));
    // fstat (newfstatat/statx with AT_EMPTY_PATH) traps too: the filter cannot see whether the
    // path is empty (a non-empty path is looked up despite the flag); the handler replays the
    // empty-path form (onSigsys, statOfOpenDescriptor) and reports any other.
    allow(ctx, SCMP_SYS(ioctl), SCMP_A1(SCMP_CMP_EQ, TCGETS));   // isatty()
    // The simulator's own file reads, replayed by the SIGSYS handler with the run's key.
    const scmp_arg_cmp readOnly[2] = {SCMP_A5(SCMP_CMP_EQ, g_key),
                                      SCMP_A2(SCMP_CMP_MASKED_EQ, scmp_datum_t(kWriteFlags), 0)};
    allow(ctx, SCMP_SYS(openat), 2, readOnly);
    for (int nr : {SCMP_SYS(newfstatat), SCMP_SYS(statx), SCMP_SYS(faccessat), SCMP_SYS(faccessat2),
                   SCMP_SYS(readlinkat), SCMP_SYS(getdents64)})
        allow(ctx, nr, SCMP_A5(SCMP_CMP_EQ, g_key));
}

void setLimit(int resource, rlim_t value)
{
    rlimit r{value, value};
    setrlimit(resource, &r);
}

} // namespace

void confineFiles(const Policy &policy, Notes *notes)
{
    g_baseline_bytes = addressSpaceBytes();
    if (prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0)
        notes->missing.push_back(std::string("no_new_privs (") + std::strerror(errno) + ")");
    landlock(policy, notes);
}

void confineSystemCalls(const Policy &policy, Notes *notes)
{
    g_policy = &policy;
    // The address space grows from what the simulator mapped by now (a sanitized worker has
    // terabytes of shadow reserved), so the limit is what the controller may add.
    if (policy.memoryLimit_bytes > 0) {
        g_memoryLimit_bytes = policy.memoryLimit_bytes;
        setLimit(RLIMIT_AS, rlim_t(g_baseline_bytes + policy.memoryLimit_bytes));
    }
    setLimit(RLIMIT_FSIZE, 0);
    setLimit(RLIMIT_CORE, 0);
    setLimit(RLIMIT_NOFILE, 32);
    setLimit(RLIMIT_NPROC, 0);   // root is exempt: the filter is what stops fork there

    if (!kFilterSupported) {
        notes->missing.push_back("system-call filter (not built for this processor)");
        return;
    }
    while (g_key == 0) {
        if (getrandom(&g_key, sizeof g_key, 0) != ssize_t(sizeof g_key))
            g_key = uint64_t(getpid()) * 0x9e3779b97f4a7c15ull ^ uint64_t(time(nullptr));
    }
    struct sigaction sa{};
    sa.sa_sigaction = onSigsys;
    sa.sa_flags = SA_SIGINFO | SA_ONSTACK;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGSYS, &sa, nullptr);

    scmp_filter_ctx ctx = seccomp_init(SCMP_ACT_TRAP);
    if (!ctx) {
        notes->missing.push_back("system-call filter (libseccomp could not start)");
        return;
    }
    seccomp_attr_set(ctx, SCMP_FLTATR_CTL_TSYNC, 1);   // the watchdog thread too
    allowList(ctx);
    const int rc = seccomp_load(ctx);
    seccomp_release(ctx);
    if (rc != 0)
        notes->missing.push_back(std::string("system-call filter (") + std::strerror(-rc) + ")");
}

} // namespace ks::sim::isolation::sandbox

// ---- libc calls that start processes with every signal blocked ----
//
// system(), popen() and posix_spawn() block all signals around their clone(), so the filter's
// SIGSYS cannot reach the handler and the kernel just ends the worker. The worker exports these
// definitions (see sim/worker/CMakeLists.txt): a controller's call binds here and is reported by
// name. A raw clone() still meets the filter.

namespace {

namespace sb = ks::sim::isolation::sandbox;

[[noreturn]] void processStartBlocked(const std::string &what)
{
    sb::g_policy->onViolation(sb::g_policy->caller ? sb::g_policy->caller() : sb::Caller::Controller,
                              what.c_str());
    _exit(126);
}

template <typename Fn>
Fn next(const char *name)
{
    return reinterpret_cast<Fn>(dlsym(RTLD_NEXT, name));
}

std::string bounded(const char *text)
{
    char buf[200];
    sb::copyPath(reinterpret_cast<long>(text), buf, sizeof buf);
    return buf;
}

} // namespace

extern "C" {

int system(const char *command)
{
    if (sb::g_policy)
        processStartBlocked("tried to run the shell command '" + bounded(command) + "' (system)");
    static auto real = next<int (*)(const char *)>("system");
    return real ? real(command) : -1;
}

FILE *popen(const char *command, const char *mode)
{
    if (sb::g_policy)
        processStartBlocked("tried to run the shell command '" + bounded(command) + "' (popen)");
    static auto real = next<FILE *(*)(const char *, const char *)>("popen");
    return real ? real(command, mode) : nullptr;
}

int posix_spawn(pid_t *pid, const char *path, const posix_spawn_file_actions_t *actions,
                const posix_spawnattr_t *attr, char *const argv[], char *const envp[])
{
    if (sb::g_policy)
        processStartBlocked("tried to start the program " + bounded(path) + " (posix_spawn)");
    static auto real = next<int (*)(pid_t *, const char *, const posix_spawn_file_actions_t *,
                                    const posix_spawnattr_t *, char *const[], char *const[])>("posix_spawn");
    return real ? real(pid, path, actions, attr, argv, envp) : ENOSYS;
}

int posix_spawnp(pid_t *pid, const char *file, const posix_spawn_file_actions_t *actions,
                 const posix_spawnattr_t *attr, char *const argv[], char *const envp[])
{
    if (sb::g_policy)
        processStartBlocked("tried to start the program " + bounded(file) + " (posix_spawnp)");
    static auto real = next<int (*)(pid_t *, const char *, const posix_spawn_file_actions_t *,
                                    const posix_spawnattr_t *, char *const[], char *const[])>("posix_spawnp");
    return real ? real(pid, file, actions, attr, argv, envp) : ENOSYS;
}

} // extern "C"

namespace ks::sim::isolation::sandbox {

bool addressSpaceExhausted()
{
    if (g_memoryLimit_bytes == 0)
        return false;
    const size_t probe = size_t(std::min<uint64_t>(64ull << 20, std::max<uint64_t>(g_memoryLimit_bytes / 4, 1ull << 20)));
    void *p = mmap(nullptr, probe, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
    if (p == MAP_FAILED)
        return errno == ENOMEM;
    munmap(p, probe);
    return false;
}

} // namespace ks::sim::isolation::sandbox
