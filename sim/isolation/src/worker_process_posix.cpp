// POSIX (Linux first) implementation of the isolation seam: memfd region, posix_spawn, pidfd waits.
#include "worker_process.h"

#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstring>
#include <ctime>

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include "shm_layout.h"

extern char **environ;

namespace ks::sim::isolation {
namespace {

std::string errnoText(const char *what)
{
    return std::string(what) + ": " + std::strerror(errno);
}

/** Moves fd to a number >= 10 with close-on-exec, so dup2 onto 3/4 in the child always copies. */
int highFd(int fd)
{
    if (fd < 0)
        return fd;
    int moved = fcntl(fd, F_DUPFD_CLOEXEC, 10);
    close(fd);
    return moved;
}

ExitStatus decode(int wstatus)
{
    ExitStatus s;
    if (WIFEXITED(wstatus)) {
        s.exited = true;
        s.code = WEXITSTATUS(wstatus);
    } else if (WIFSIGNALED(wstatus)) {
        s.signal = WTERMSIG(wstatus);
    }
    return s;
}

} // namespace

double monotonicSeconds()
{
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return double(ts.tv_sec) + double(ts.tv_nsec) * 1e-9;
}

std::string signalName(int signal)
{
    switch (signal) {
    case SIGSEGV: return "SIGSEGV";
    case SIGABRT: return "SIGABRT";
    case SIGFPE: return "SIGFPE";
    case SIGBUS: return "SIGBUS";
    case SIGILL: return "SIGILL";
    case SIGKILL: return "SIGKILL";
    case SIGTERM: return "SIGTERM";
    case SIGXCPU: return "SIGXCPU";
    case SIGPIPE: return "SIGPIPE";
    case SIGTRAP: return "SIGTRAP";
    case SIGSYS: return "SIGSYS";
    default: return "signal " + std::to_string(signal);
    }
}

SharedRegion::~SharedRegion()
{
    if (m_data)
        munmap(m_data, m_size);
    if (m_fd >= 0)
        close(m_fd);
}

bool SharedRegion::create(size_t bytes, std::string *error)
{
    int fd = -1;
#ifdef __linux__
    fd = int(syscall(SYS_memfd_create, "ks-sim-run", 1u /* MFD_CLOEXEC */));
#endif
    if (fd < 0) {
        // Portable fallback: an unlinked temp file.
        char name[] = "/tmp/ks-sim-run-XXXXXX";
        fd = mkstemp(name);
        if (fd >= 0)
            unlink(name);
    }
    fd = highFd(fd);
    if (fd < 0) {
        *error = errnoText("cannot create shared memory");
        return false;
    }
    if (ftruncate(fd, off_t(bytes)) != 0) {
        *error = errnoText("cannot size shared memory");
        close(fd);
        return false;
    }
    void *p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
    if (p == MAP_FAILED) {
        *error = errnoText("cannot map shared memory");
        close(fd);
        return false;
    }
    m_fd = fd;
    m_data = p;
    m_size = bytes;
    return true;
}

WorkerProcess::~WorkerProcess()
{
    if (running()) {
        ExitStatus ignored;
        kill(&ignored);
    }
    closeCommands();
    if (m_pidfd >= 0)
        close(m_pidfd);
}

bool WorkerProcess::spawn(const std::string &exe, const std::vector<std::string> &args,
                          const std::vector<std::string> &extraEnv, const SharedRegion &region,
                          bool commandPipe, std::string *error)
{
    int sv[2] = {-1, -1};
    if (commandPipe) {
        // A socket pair, not a pipe: send(MSG_NOSIGNAL) never raises SIGPIPE in the caller.
        if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) {
            *error = errnoText("cannot create the command channel");
            return false;
        }
        sv[0] = highFd(sv[0]);
        sv[1] = highFd(sv[1]);
    }

    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, region.fd(), kShmFd);
    if (commandPipe)
        posix_spawn_file_actions_adddup2(&actions, sv[1], kCmdFd);

    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t all, none;
    sigfillset(&all);
    sigemptyset(&none);
    posix_spawnattr_setsigdefault(&attr, &all);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setpgroup(&attr, 0);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK |
                                        POSIX_SPAWN_SETPGROUP);

    std::vector<std::string> env;
    for (char **e = environ; e && *e; ++e) {
        std::string entry = *e;
        bool overridden = false;
        for (const auto &x : extraEnv) {
            auto eq = x.find('=');
            if (entry.compare(0, eq + 1, x, 0, eq + 1) == 0)
                overridden = true;
        }
        if (!overridden)
            env.push_back(entry);
    }
    env.insert(env.end(), extraEnv.begin(), extraEnv.end());
    std::vector<char *> envp;
    for (auto &e : env)
        envp.push_back(e.data());
    envp.push_back(nullptr);

    std::vector<std::string> argStore;
    argStore.push_back(exe);
    argStore.insert(argStore.end(), args.begin(), args.end());
    std::vector<char *> argv;
    for (auto &a : argStore)
        argv.push_back(a.data());
    argv.push_back(nullptr);

    pid_t pid = -1;
    int rc = posix_spawn(&pid, exe.c_str(), &actions, &attr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
    if (commandPipe)
        close(sv[1]);
    if (rc != 0) {
        errno = rc;
        *error = errnoText(("cannot start the simulator worker " + exe).c_str());
        if (commandPipe)
            close(sv[0]);
        return false;
    }
    m_pid = pid;
    m_reaped = false;
    m_cmdFd = commandPipe ? sv[0] : -1;
#ifdef SYS_pidfd_open
    m_pidfd = int(syscall(SYS_pidfd_open, pid, 0));
#endif
    return true;
}

bool WorkerProcess::poll(ExitStatus *status)
{
    if (m_pid <= 0)
        return false;
    if (m_reaped) {
        *status = m_status;
        return true;
    }
    int ws = 0;
    pid_t r = waitpid(m_pid, &ws, WNOHANG);
    if (r == m_pid) {
        m_reaped = true;
        m_status = decode(ws);
        *status = m_status;
        // Reap anything the controller forked into the worker's group as well.
        ::kill(-m_pid, SIGKILL);
        return true;
    }
    return false;
}

bool WorkerProcess::wait(double timeout_s, ExitStatus *status)
{
    const double deadline = monotonicSeconds() + timeout_s;
    for (;;) {
        if (poll(status))
            return true;
        double left = deadline - monotonicSeconds();
        if (left <= 0)
            return false;
        if (m_pidfd >= 0) {
            pollfd p{m_pidfd, POLLIN, 0};
            int ms = int(std::ceil(std::min(left, 1.0) * 1000.0));
            ::poll(&p, 1, ms);
        } else {
            timespec ts{0, 200000};  // 0.2 ms
            nanosleep(&ts, nullptr);
        }
    }
}

void WorkerProcess::kill(ExitStatus *status)
{
    if (m_pid <= 0)
        return;
    if (!m_reaped) {
        ::kill(-m_pid, SIGKILL);
        ::kill(m_pid, SIGKILL);
        int ws = 0;
        while (waitpid(m_pid, &ws, 0) < 0 && errno == EINTR) {
        }
        m_reaped = true;
        m_status = decode(ws);
    }
    *status = m_status;
}

bool WorkerProcess::send(const void *message, size_t bytes)
{
    if (m_cmdFd < 0)
        return false;
    ssize_t n = ::send(m_cmdFd, message, bytes, MSG_NOSIGNAL | MSG_DONTWAIT);
    return n == ssize_t(bytes);
}

void WorkerProcess::closeCommands()
{
    if (m_cmdFd >= 0) {
        close(m_cmdFd);
        m_cmdFd = -1;
    }
}

} // namespace ks::sim::isolation
