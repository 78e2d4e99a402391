// gdb/MI: a session attached to an isolated worker (gdb spawned over pipes, breakpoints, stepping,
// frames and variables). The MI output parser is in mi_parser.cpp.
#include "ks/sim/debug/gdb_mi.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <deque>
#include <thread>

#if defined(__linux__)
#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
extern char **environ;
#endif

#include "ks/student_build/include_shim.h"   // kRenamedController

namespace ks::sim::debug {

// ---------------------------------------------------------------------------------------------
// GdbSession

struct GdbSession::Impl {
    int pid = -1;            ///< gdb
    int in = -1;             ///< gdb's stdin (we write)
    int out = -1;            ///< gdb's stdout (we read, non-blocking)
    std::string buffer;
    uint64_t nextToken = 1;
    bool running = false;    ///< the inferior runs
    bool exited = false;     ///< the inferior or gdb is gone
    /**
     * Interrupts we sent to run a command (insert a breakpoint while running) whose stop has not
     * come yet. Their stops are never reported: inside the pause they end it; one that comes late
     * (the worker stopped for a real reason first, the SIGINT stayed pending) is continued at once.
     */
    int ownInterrupts = 0;
    bool pausing = false;          ///< inside pauseForCommand
    bool pauseWasOurs = false;     ///< the pause ended with our own interrupt's stop
    std::deque<GdbStop> stops;
    std::vector<std::string> console;
    std::map<int, int> hits;
    std::map<int, GdbFrame> locations;
    double startTime_s = 0.0;
    std::string thread = "1";   ///< thread of the last stop (the worker's main thread)

    /** MI's frame selection: --frame needs --thread. */
    std::string frameOption(int level) const
    {
        return "--thread " + thread + " --frame " + std::to_string(level);
    }

    ~Impl()
    {
#if defined(__linux__)
        if (in >= 0)
            close(in);
        if (out >= 0)
            close(out);
        if (pid > 0) {
            int status = 0;
            for (int k = 0; k < 100; ++k) {
                if (waitpid(pid, &status, WNOHANG) == pid) {
                    pid = -1;
                    break;
                }
                std::this_thread::sleep_for(std::chrono::milliseconds(10));
            }
            if (pid > 0) {
                kill(pid, SIGKILL);
                waitpid(pid, &status, 0);
            }
        }
#endif
    }

    bool send(const std::string &line)
    {
#if defined(__linux__)
        const std::string text = line + "\n";
        size_t done = 0;
        while (done < text.size()) {
            const ssize_t n = write(in, text.data() + done, text.size() - done);
            if (n < 0 && errno == EINTR)
                continue;
            if (n <= 0) {
                exited = true;
                return false;
            }
            done += size_t(n);
        }
        return true;
#else
        (void)line;
        return false;
#endif
    }

    static GdbFrame frameOf(const MiValue &f)
    {
        GdbFrame frame;
        frame.level = std::atoi(f.str("level", "0").c_str());
        frame.function = f.str("func");
        frame.file = f.str("fullname", f.str("file"));
        frame.line = std::atoi(f.str("line", "0").c_str());
        return frame;
    }

    void noteBreakpoint(const MiValue &bkpt)
    {
        const int number = std::atoi(bkpt.str("number", "0").c_str());
        if (number <= 0)
            return;
        hits[number] = std::atoi(bkpt.str("times", "0").c_str());
        GdbFrame where;
        where.file = bkpt.str("fullname", bkpt.str("file"));
        where.line = std::atoi(bkpt.str("line", "0").c_str());
        where.function = bkpt.str("func");
        // A pending breakpoint has no location yet; a multi-location one lists them in `locations`.
        if (where.file.empty())
            if (const MiValue *locs = bkpt.get("locations"); locs && !locs->items.empty()) {
                where.file = locs->items[0].str("fullname", locs->items[0].str("file"));
                where.line = std::atoi(locs->items[0].str("line", "0").c_str());
            }
        if (!where.file.empty())
            locations[number] = where;
    }

    /** Handles one record; returns it when it is the result for `token`. */
    std::optional<MiRecord> handle(const MiRecord &r, uint64_t token)
    {
        switch (r.type) {
        case MiRecord::Type::ConsoleStream:
        case MiRecord::Type::TargetStream:
        case MiRecord::Type::LogStream:
            console.push_back(r.results.text);
            break;
        case MiRecord::Type::ExecAsync:
            if (r.klass == "running") {
                running = true;
            } else if (r.klass == "stopped") {
                running = false;
                GdbStop stop;
                stop.reason = r.results.str("reason");
                if (const MiValue *f = r.results.get("frame")) {
                    const GdbFrame frame = frameOf(*f);
                    stop.file = frame.file;
                    stop.line = frame.line;
                    stop.function = frame.function;
                }
                stop.breakpoint = std::atoi(r.results.str("bkptno", "0").c_str());
                stop.signal = r.results.str("signal-name");
                thread = r.results.str("thread-id", thread);
                if (stop.reason.rfind("exited", 0) == 0)
                    exited = true;
                // -exec-interrupt stops with SIGINT (all-stop) or with no reason (non-stop).
                const bool interruptStop = stop.reason.empty() ||
                                           (stop.reason == "signal-received" && stop.signal == "SIGINT");
                if (interruptStop && ownInterrupts > 0 && !exited) {
                    --ownInterrupts;
                    if (pausing)
                        pauseWasOurs = true;
                    else
                        resumeQuietly();   // late: the student never asked for this stop
                } else {
                    stops.push_back(stop);
                }
            }
            break;
        case MiRecord::Type::NotifyAsync:
            if (r.klass == "breakpoint-modified" || r.klass == "breakpoint-created") {
                if (const MiValue *b = r.results.get("bkpt"))
                    noteBreakpoint(*b);
            } else if (r.klass == "thread-group-exited") {
                exited = true;
            }
            break;
        case MiRecord::Type::Result:
            if (r.klass == "exit")
                exited = true;
            if (r.klass == "running")
                running = true;   // *running may come later; the target runs from now on
            if (r.token && *r.token == token)
                return r;
            break;
        default:
            break;
        }
        return std::nullopt;
    }

    /** Reads what gdb printed within `wait_ms`; returns the result record for `token` if it came. */
    std::optional<MiRecord> pump(int wait_ms, uint64_t token)
    {
#if defined(__linux__)
        pollfd p{out, POLLIN, 0};
        if (::poll(&p, 1, wait_ms) > 0) {
            char chunk[65536];
            for (;;) {
                const ssize_t n = read(out, chunk, sizeof chunk);
                if (n > 0) {
                    buffer.append(chunk, size_t(n));
                    continue;
                }
                if (n == 0) {
                    exited = true;   // gdb ended
                }
                break;
            }
        }
        std::optional<MiRecord> answer;
        size_t nl;
        while ((nl = buffer.find('\n')) != std::string::npos) {
            const std::string line = buffer.substr(0, nl);
            buffer.erase(0, nl + 1);
            std::string why;
            if (auto rec = parseMiLine(line, &why)) {
                if (auto r = handle(*rec, token); r && !answer)
                    answer = r;
            } else if (!line.empty()) {
                console.push_back(line + "\n");   // not MI (e.g. the inferior's own output)
            }
        }
        return answer;
#else
        (void)wait_ms;
        (void)token;
        return std::nullopt;
#endif
    }

    /** Sends one MI command and waits (at most timeout_s) for its result record. */
    /** gdb may be slow (reading debug information, writing its index cache) on a loaded machine. */
    static constexpr double kTimeout_s = 15.0;

    std::optional<MiRecord> command(const std::string &cmd, double timeout_s = kTimeout_s)
    {
        const uint64_t token = nextToken++;
        if (exited && cmd != "-gdb-exit")
            return std::nullopt;
        if (!send(std::to_string(token) + cmd))
            return std::nullopt;
        const auto deadline = std::chrono::steady_clock::now() +
                              std::chrono::duration<double>(timeout_s);
        while (std::chrono::steady_clock::now() < deadline) {
            if (auto r = pump(20, token))
                return r;
            if (exited && pid < 0)
                break;
        }
        return std::nullopt;
    }

    /** Stops a running inferior for a command that needs it stopped; true if it was running. */
    bool pauseForCommand()
    {
        if (!running || exited)
            return false;
        pausing = true;
        pauseWasOurs = false;
        ++ownInterrupts;
        command("-exec-interrupt");
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(kTimeout_s);
        while (running && !exited && std::chrono::steady_clock::now() < deadline)
            pump(20, 0);
        pausing = false;
        // A real stop (a breakpoint hit just before the interrupt) ended the pause: it is reported
        // and the worker stays stopped; the pending interrupt's own stop is continued when it comes.
        return pauseWasOurs;
    }

    void resumeAfterCommand(bool wasRunning)
    {
        if (wasRunning && !exited)
            command("-exec-continue");
    }

    /** Continues without waiting for the answer (called while reading gdb's output). */
    void resumeQuietly()
    {
        running = true;
        send("-exec-continue");
    }
};

GdbSession::GdbSession() : m_impl(std::make_unique<Impl>()) {}

std::unique_ptr<GdbSession> GdbSession::attach(int pid, const GdbOptions &options, std::string *error)
{
    auto fail = [&](const std::string &why) -> std::unique_ptr<GdbSession> {
        if (error)
            *error = why;
        return nullptr;
    };
#if defined(__linux__)
    if (pid <= 0)
        return fail("no worker process to attach to (start the run first)");
    if (access(options.gdbPath.c_str(), X_OK) != 0)
        return fail("gdb was not found at " + options.gdbPath + " (install the gdb package)");
    const auto t0 = std::chrono::steady_clock::now();
    int toGdb[2], fromGdb[2];
    if (pipe2(toGdb, O_CLOEXEC) != 0)
        return fail(std::string("cannot create a pipe: ") + std::strerror(errno));
    if (pipe2(fromGdb, O_CLOEXEC) != 0) {
        close(toGdb[0]);
        close(toGdb[1]);
        return fail(std::string("cannot create a pipe: ") + std::strerror(errno));
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, toGdb[0], 0);
    posix_spawn_file_actions_adddup2(&actions, fromGdb[1], 1);
    posix_spawn_file_actions_adddup2(&actions, fromGdb[1], 2);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    posix_spawnattr_setpgroup(&attr, 0);   // the IDE's Ctrl-C is not gdb's
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
    std::vector<std::string> args = {options.gdbPath, "--interpreter=mi3", "-nx", "-q"};
    std::vector<char *> argv;
    for (auto &a : args)
        argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t child = -1;
    const int rc = posix_spawn(&child, options.gdbPath.c_str(), &actions, &attr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
    close(toGdb[0]);
    close(fromGdb[1]);
    if (rc != 0) {
        close(toGdb[1]);
        close(fromGdb[0]);
        return fail("cannot start " + options.gdbPath + ": " + std::strerror(rc));
    }
    std::unique_ptr<GdbSession> s(new GdbSession);
    Impl &d = *s->m_impl;
    d.pid = child;
    d.in = toGdb[1];
    d.out = fromGdb[0];
    fcntl(d.out, F_SETFL, fcntl(d.out, F_GETFL) | O_NONBLOCK);

    const double budget = options.startTimeout_s;
    // Asynchronous all-stop mode: commands (interrupt) are accepted while the worker runs.
    for (const char *setup : {"-gdb-set mi-async on", "-gdb-set pagination off", "-gdb-set confirm off",
                              "-gdb-set breakpoint pending on", "-gdb-set print pretty off", "-gdb-set index-cache enabled on"}) {
        auto r = d.command(setup, budget);
        if (!r)
            return fail("gdb did not answer (" + std::string(setup) + ")");
    }
    auto r = d.command("-target-attach " + std::to_string(pid), budget);
    if (!r || r->klass != "done") {
        std::string why = r ? r->results.str("msg") : "no answer within " + std::to_string(int(budget)) + " s";
        if (why.find("ptrace") != std::string::npos || why.find("ermission") != std::string::npos)
            why += " (ptrace is not permitted: check /proc/sys/kernel/yama/ptrace_scope or the container's "
                   "CAP_SYS_PTRACE, and that the run was started with RunSpec::debuggable)";
        return fail("gdb cannot attach to the worker " + std::to_string(pid) + ": " + why);
    }
    // Attaching stops the worker; the stop is ours, not the student's.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(budget);
    while (d.stops.empty() && std::chrono::steady_clock::now() < deadline)
        d.pump(20, 0);
    d.stops.clear();
    d.running = false;
    auto c = d.command("-exec-continue", budget);
    if (!c || c->klass != "running")
        return fail("gdb could not resume the worker after attaching");
    d.startTime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return s;
#else
    (void)pid;
    (void)options;
    return fail("source-level debugging needs gdb on Linux; it is not available on this platform");
#endif
}

GdbSession::~GdbSession()
{
    Impl &d = *m_impl;
    if (!d.exited && d.pid > 0) {
        d.pauseForCommand();
        d.command("-target-detach", 2.0);   // removes the breakpoints; the worker runs on
    }
    if (d.pid > 0)
        d.send("-gdb-exit");
}

int GdbSession::insertBreakpoint(const std::string &file, int line, std::string *error)
{
    Impl &d = *m_impl;
    const bool wasRunning = d.pauseForCommand();
    auto r = d.command("-break-insert -f " + miQuote(file + ":" + std::to_string(line)));
    d.resumeAfterCommand(wasRunning);
    if (!r || r->klass != "done") {
        if (error)
            *error = r ? r->results.str("msg") : "gdb did not answer";
        return 0;
    }
    const MiValue *b = r->results.get("bkpt");
    if (!b) {
        if (error)
            *error = "gdb created no breakpoint";
        return 0;
    }
    d.noteBreakpoint(*b);
    return std::atoi(b->str("number", "0").c_str());
}

bool GdbSession::removeBreakpoint(int number)
{
    Impl &d = *m_impl;
    const bool wasRunning = d.pauseForCommand();
    auto r = d.command("-break-delete " + std::to_string(number));
    d.resumeAfterCommand(wasRunning);
    d.locations.erase(number);
    d.hits.erase(number);
    return r && r->klass == "done";
}

bool GdbSession::enableBreakpoint(int number, bool enabled)
{
    Impl &d = *m_impl;
    const bool wasRunning = d.pauseForCommand();
    auto r = d.command((enabled ? "-break-enable " : "-break-disable ") + std::to_string(number));
    d.resumeAfterCommand(wasRunning);
    return r && r->klass == "done";
}

std::optional<GdbFrame> GdbSession::breakpointLocation(int number) const
{
    auto it = m_impl->locations.find(number);
    if (it == m_impl->locations.end())
        return std::nullopt;
    return it->second;
}

int GdbSession::hitCount(int number) const
{
    auto it = m_impl->hits.find(number);
    return it == m_impl->hits.end() ? 0 : it->second;
}

std::optional<GdbStop> GdbSession::poll()
{
    Impl &d = *m_impl;
    d.pump(0, 0);
    if (d.stops.empty())
        return std::nullopt;
    GdbStop s = d.stops.front();
    d.stops.pop_front();
    return s;
}

bool GdbSession::stopped() const
{
    return !m_impl->running && !m_impl->exited;
}

namespace {

/** An execution command's answer: gdb resumed the worker. */
bool resumed(const std::optional<MiRecord> &r) { return r && r->klass == "running"; }

} // namespace

bool GdbSession::continueRun() { return resumed(m_impl->command("-exec-continue")); }
bool GdbSession::stepOver() { return resumed(m_impl->command("-exec-next")); }
bool GdbSession::stepInto() { return resumed(m_impl->command("-exec-step")); }

bool GdbSession::interrupt()
{
    auto r = m_impl->command("-exec-interrupt");
    return r && r->klass == "done";
}

std::vector<GdbFrame> GdbSession::frames()
{
    std::vector<GdbFrame> out;
    auto r = m_impl->command("-stack-list-frames --thread " + m_impl->thread);
    if (!r || r->klass != "done")
        return out;
    if (const MiValue *stack = r->results.get("stack"))
        for (const MiField &f : stack->fields)
            out.push_back(Impl::frameOf(f.value));
    return out;
}

std::vector<GdbVariable> GdbSession::locals(int level)
{
    std::vector<GdbVariable> out;
    auto r = m_impl->command("-stack-list-variables " + m_impl->frameOption(level) + " --all-values");
    if (!r || r->klass != "done")
        return out;
    if (const MiValue *vars = r->results.get("variables"))
        for (const MiValue &v : vars->items)
            out.push_back(GdbVariable{v.str("name"), v.str("value"), v.str("type")});
    return out;
}

std::optional<GdbVariable> GdbSession::evaluate(const std::string &expression, int level, std::string *error)
{
    auto r = m_impl->command("-data-evaluate-expression " + m_impl->frameOption(level) + " " +
                             miQuote(expression));
    if (!r || r->klass != "done") {
        if (error)
            *error = r ? r->klass + ": " + r->results.str("msg") : "gdb did not answer";
        return std::nullopt;
    }
    return GdbVariable{expression, r->results.str("value"), {}};
}

std::vector<GdbVariable> GdbSession::statics(const std::vector<std::string> &names)
{
    std::vector<GdbVariable> out;
    for (const std::string &name : names) {
        auto v = evaluate(name, 0);
        if (!v)
            v = evaluate("KobukiNavigationStatechart::" + name, 0);
        if (!v)   // a controller called through the student build's parameter adapter
            v = evaluate(std::string(ks::student_build::kRenamedController) + "::" + name, 0);
        if (v)
            out.push_back(GdbVariable{name, v->value, {}});
    }
    return out;
}

std::vector<std::string> GdbSession::takeConsole()
{
    m_impl->pump(0, 0);
    std::vector<std::string> out;
    out.swap(m_impl->console);
    return out;
}

bool GdbSession::alive() const
{
    return !m_impl->exited;
}

double GdbSession::startTime_s() const
{
    return m_impl->startTime_s;
}

} // namespace ks::sim::debug
