// worker_process.h - the platform seam of isolation: a shared memory region and a supervised child process.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace ks::sim::isolation {

/** An anonymous shared memory region that a child inherits as a file descriptor. */
class SharedRegion {
public:
    SharedRegion() = default;
    ~SharedRegion();
    SharedRegion(const SharedRegion &) = delete;
    SharedRegion &operator=(const SharedRegion &) = delete;

    /** Creates a zero-filled region of `bytes`; false with error set on failure. */
    bool create(size_t bytes, std::string *error);
    void *data() const { return m_data; }
    size_t size() const { return m_size; }
    int fd() const { return m_fd; }

private:
    void *m_data = nullptr;
    size_t m_size = 0;
    int m_fd = -1;
};

/** How a child ended. */
struct ExitStatus {
    bool exited = false;   ///< normal exit (code valid)
    int code = 0;
    int signal = 0;        ///< terminating signal, 0 if it exited
};

/**
 * A child process in its own process group, with the region at fd kShmFd and, when asked, the
 * read end of a command pipe at kCmdFd. The child dies with the parent (Linux) and is killed
 * and reaped on destruction, so no call ever leaves a worker behind.
 */
class WorkerProcess {
public:
    WorkerProcess() = default;
    ~WorkerProcess();
    WorkerProcess(const WorkerProcess &) = delete;
    WorkerProcess &operator=(const WorkerProcess &) = delete;

    /** Starts `exe args...` with extra environment entries ("NAME=value"). */
    bool spawn(const std::string &exe, const std::vector<std::string> &args,
               const std::vector<std::string> &extraEnv, const SharedRegion &region,
               bool commandPipe, std::string *error);
    /** Non-blocking: true once the child has ended (status filled). */
    bool poll(ExitStatus *status);
    /** Waits up to timeout_s; true when the child ended (status filled). */
    bool wait(double timeout_s, ExitStatus *status);
    /** SIGKILL to the child's process group, then reaps it. */
    void kill(ExitStatus *status);
    /** Writes one message on the command pipe without blocking; false if the pipe is full or closed. */
    bool send(const void *message, size_t bytes);
    /** Closes the command pipe (the worker reads end-of-file and quits). */
    void closeCommands();
    bool running() const { return m_pid > 0 && !m_reaped; }
    /** The child's process id (-1 before spawn). */
    int pid() const { return m_pid; }

private:
    int m_pid = -1;
    int m_pidfd = -1;
    int m_cmdFd = -1;
    bool m_reaped = false;
    ExitStatus m_status;
};

/** Seconds on a monotonic clock. */
double monotonicSeconds();

/** "SIGSEGV", "SIGABRT", ... */
std::string signalName(int signal);

} // namespace ks::sim::isolation
