// runProcess on POSIX: posix_spawnp (or fork + Landlock + execve when confined) with a merged
// stdout/stderr pipe, poll() for the time limit.
#include "ks/student_build/process.h"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "confine_ruleset.h"
#include "ks/student_build/toolchain.h"

extern char **environ;

namespace ks::student_build {
namespace {

struct Child {
    pid_t pid = -1;
    int fd = -1;
    size_t index = 0;
    std::chrono::steady_clock::time_point deadline;
};

/** What a confined spawn needs, made in the parent (the child may only make system calls). */
struct Prepared {
    int ruleset = -1;                     ///< Landlock ruleset, -1 = not confined
    std::vector<std::string> env;         ///< environ with TMPDIR set to the build folder
    std::vector<char *> envp;
    ~Prepared()
    {
        if (ruleset >= 0)
            close(ruleset);
    }
};

void prepare(const Confinement *c, Prepared *p, std::string *note)
{
    if (!c)
        return;
    p->ruleset = detail::makeRuleset(*c, note);
    for (char **e = environ; *e; ++e) {
        if (std::strncmp(*e, "TMPDIR=", 7) != 0)
            p->env.emplace_back(*e);
    }
    if (!c->writable.empty())
        p->env.push_back("TMPDIR=" + c->writable.front());   // gcc's temporary .s and .o files
    for (auto &e : p->env)
        p->envp.push_back(e.data());
    p->envp.push_back(nullptr);
}

/** fork, Landlock, execve: errno of a failed exec comes back through a close-on-exec pipe. */
pid_t forkConfined(const std::string &exe, char *const *args, const Prepared &p, int out, int *error)
{
    int status[2];
    if (pipe2(status, O_CLOEXEC) != 0) {
        *error = errno;
        return -1;
    }
    const pid_t pid = fork();
    if (pid == 0) {
        int err = 0;
        const int devnull = open("/dev/null", O_RDONLY);
        if (devnull < 0 || dup2(devnull, 0) < 0 || dup2(out, 1) < 0 || dup2(out, 2) < 0)
            err = errno;
        else if (p.ruleset >= 0 && !detail::restrictToRuleset(p.ruleset))
            err = errno ? errno : EPERM;
        if (err == 0) {
            execve(exe.c_str(), args, p.envp.data());
            err = errno;
        }
        (void)!write(status[1], &err, sizeof err);
        _exit(127);
    }
    close(status[1]);
    if (pid < 0) {
        *error = errno;
        close(status[0]);
        return -1;
    }
    int err = 0;
    ssize_t got;
    while ((got = read(status[0], &err, sizeof err)) < 0 && errno == EINTR) {
    }
    close(status[0]);
    if (got == ssize_t(sizeof err)) {
        while (waitpid(pid, nullptr, 0) < 0 && errno == EINTR) {
        }
        *error = err;
        return -1;
    }
    return pid;
}

bool spawn(const std::vector<std::string> &argv, const Prepared *confined, Child *child, ProcessResult *result)
{
    if (argv.empty())
        return false;
    int pipefd[2];
    if (pipe2(pipefd, O_CLOEXEC) != 0) {
        result->output = std::string("cannot create a pipe: ") + std::strerror(errno);
        return false;
    }
    std::vector<char *> args;
    for (const auto &a : argv)
        args.push_back(const_cast<char *>(a.c_str()));
    args.push_back(nullptr);
    pid_t pid = -1;
    int rc = 0;
    if (confined) {
        const std::string exe = findExecutable(argv[0]);
        rc = exe.empty() ? ENOENT : 0;
        if (rc == 0) {
            pid = forkConfined(exe, args.data(), *confined, pipefd[1], &rc);
            result->confined = confined->ruleset >= 0;
        }
    } else {
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
        posix_spawn_file_actions_adddup2(&actions, pipefd[1], 1);
        posix_spawn_file_actions_adddup2(&actions, pipefd[1], 2);
        rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
        posix_spawn_file_actions_destroy(&actions);
    }
    close(pipefd[1]);
    if (rc != 0) {
        close(pipefd[0]);
        result->output = "cannot run '" + argv[0] + "': " + std::strerror(rc);
        return false;
    }
    child->pid = pid;
    child->fd = pipefd[0];
    result->started = true;
    return true;
}

void reap(Child &c, ProcessResult &r, bool kill)
{
    if (kill) {
        ::kill(c.pid, SIGKILL);
        r.timedOut = true;
    }
    int status = 0;
    while (waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (WIFEXITED(status) && !r.timedOut)
        r.exitCode = WEXITSTATUS(status);
    else if (WIFSIGNALED(status))
        r.signal = WTERMSIG(status);
    close(c.fd);
    c.fd = -1;
}

} // namespace

std::vector<ProcessResult> runProcesses(const std::vector<std::vector<std::string>> &argvs,
                                        int parallel, int timeout_ms, const Confinement *confinement)
{
    std::vector<ProcessResult> results(argvs.size());
    Prepared prepared;
    std::string note;
    prepare(confinement, &prepared, &note);
    for (auto &r : results)
        r.confinementNote = note;
    std::vector<Child> running;
    size_t next = 0;
    parallel = parallel < 1 ? 1 : parallel;
    while (next < argvs.size() || !running.empty()) {
        while (next < argvs.size() && int(running.size()) < parallel) {
            Child c;
            c.index = next;
            c.deadline = std::chrono::steady_clock::now() +
                         std::chrono::milliseconds(timeout_ms > 0 ? timeout_ms : 24 * 3600 * 1000);
            if (spawn(argvs[next], confinement ? &prepared : nullptr, &c, &results[next]))
                running.push_back(c);
            ++next;
        }
        if (running.empty())
            continue;
        std::vector<pollfd> fds;
        for (const auto &c : running)
            fds.push_back({c.fd, POLLIN, 0});
        auto now = std::chrono::steady_clock::now();
        auto soonest = running.front().deadline;
        for (const auto &c : running)
            soonest = std::min(soonest, c.deadline);
        const long wait_ms = std::max<long>(
            0, long(std::chrono::duration_cast<std::chrono::milliseconds>(soonest - now).count()) + 1);
        const int n = poll(fds.data(), fds.size(), int(std::min<long>(wait_ms, 1000)));
        if (n < 0 && errno != EINTR)
            break;
        now = std::chrono::steady_clock::now();
        for (size_t i = 0; i < running.size();) {
            Child &c = running[i];
            ProcessResult &r = results[c.index];
            bool done = false;
            if (fds[i].revents & (POLLIN | POLLHUP | POLLERR)) {
                char buf[8192];
                const ssize_t got = read(c.fd, buf, sizeof buf);
                if (got > 0)
                    r.output.append(buf, size_t(got));
                else if (got == 0 || errno != EINTR) {
                    reap(c, r, false);
                    done = true;
                }
            }
            if (!done && now >= c.deadline) {
                reap(c, r, true);
                done = true;
            }
            if (done) {
                running.erase(running.begin() + long(i));
                fds.erase(fds.begin() + long(i));
            } else {
                ++i;
            }
        }
    }
    return results;
}

ProcessResult runProcess(const std::vector<std::string> &argv, int timeout_ms, const Confinement *confinement)
{
    return runProcesses({argv}, 1, timeout_ms, confinement).front();
}

} // namespace ks::student_build
