// ks/sim/debug/gdb_mi.h - source-level breakpoints in the student's C: gdb's MI on the isolated worker (Linux).
//
// GdbSession runs `gdb --interpreter=mi3` attached to an InteractiveRun's worker (started with
// RunSpec::debuggable), so a breakpoint at file:line in the student's own .c stops the worker
// process while the IDE keeps running. Linux with gdb only; lldb-mi (macOS) is not implemented.
// Everything is non-blocking except start/attach: poll() from a timer.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ks::sim::debug {

// ---- MI output parser --------------------------------------------------------------------

struct MiField;

/** An MI value: a c-string, a tuple {a=..,b=..} or a list [..] (of values or of results). */
struct MiValue {
    enum class Kind { String, Tuple, List };
    Kind kind = Kind::String;
    std::string text;                                           ///< String: unescaped
    std::vector<MiField> fields;                                ///< Tuple, or List of results (name=value)
    std::vector<MiValue> items;                                 ///< List of values

    /** Tuple field (or result in a list) by name; nullptr when absent. */
    const MiValue *get(std::string_view name) const;
    /** String value of field `name`, or `fallback`. */
    std::string str(std::string_view name, std::string fallback = {}) const;
};

/** One `name=value` result of a tuple or list. */
struct MiField {
    std::string name;
    MiValue value;
};

/** One line of MI output. */
struct MiRecord {
    enum class Type {
        Result,        ///< ^done / ^running / ^connected / ^error / ^exit
        ExecAsync,     ///< *stopped, *running
        StatusAsync,   ///< +...
        NotifyAsync,   ///< =breakpoint-created, =library-loaded, ...
        ConsoleStream, ///< ~"text"
        TargetStream,  ///< @"text"
        LogStream,     ///< &"text"
        Prompt,        ///< (gdb)
    };
    Type type = Type::Prompt;
    std::optional<uint64_t> token;   ///< the command token echoed on results
    std::string klass;               ///< "done", "error", "stopped", "breakpoint-created", ...
    MiValue results;                 ///< Tuple of the record's results (for streams: text)
};

/** Parses one MI output line (without the newline); nullopt with *error on malformed input. */
std::optional<MiRecord> parseMiLine(std::string_view line, std::string *error = nullptr);

/** Quotes `text` as an MI c-string argument ("a \"b\"\\n"). */
std::string miQuote(std::string_view text);

// ---- session -----------------------------------------------------------------------------

/** One stack frame of a stopped worker. */
struct GdbFrame {
    int level = 0;
    std::string function;
    std::string file;        ///< full path as gdb knows it (the student's real .c through #line)
    int line = 0;
};

/** A variable read while stopped. */
struct GdbVariable {
    std::string name;
    std::string value;       ///< gdb's rendering ("42", "DRIVE", "{x = 1, y = 2}")
    std::string type;
};

/** Where and why the worker stopped. */
struct GdbStop {
    std::string reason;      ///< "breakpoint-hit", "end-stepping-range", "signal-received", "exited", ...
    std::string file;        ///< full path
    int line = 0;
    std::string function;
    int breakpoint = 0;      ///< breakpoint number for breakpoint-hit
    std::string signal;      ///< signal name for signal-received
    /** "stopped at /home/s/ctl.c:42 (breakpoint 1)" */
    std::string describe() const;
};

/** Options for GdbSession::attach. */
struct GdbOptions {
    std::string gdbPath = "/usr/bin/gdb";
    double startTimeout_s = 10.0;    ///< attach + first prompt
};

/**
 * gdb/MI on an isolated worker. Breakpoints are identified by the student's file path and line
 * (1-based, as in the editor); gdb places a breakpoint on the next line with code.
 */
class GdbSession {
public:
    /**
     * Starts gdb and attaches it to process `pid` (InteractiveRun::workerPid() of a run with
     * RunSpec::debuggable), then lets the worker run on. Blocks until gdb is ready (~0.3-1 s).
     * nullptr with *error when gdb is missing or may not attach (ptrace permission).
     */
    static std::unique_ptr<GdbSession> attach(int pid, const GdbOptions &options, std::string *error);
    /** Detaches (the worker runs on without breakpoints) and ends gdb. */
    ~GdbSession();
    GdbSession(const GdbSession &) = delete;
    GdbSession &operator=(const GdbSession &) = delete;

    /** Inserts a breakpoint at file:line; returns its gdb number (> 0), or 0 with *error. Blocks briefly. */
    int insertBreakpoint(const std::string &file, int line, std::string *error = nullptr);
    /** Removes breakpoint `number`. */
    bool removeBreakpoint(int number);
    /** Enables or disables breakpoint `number`. */
    bool enableBreakpoint(int number, bool enabled);
    /** Where gdb placed breakpoint `number` (the line may move to the next line with code). */
    std::optional<GdbFrame> breakpointLocation(int number) const;
    /** Hit counts of breakpoints so far. */
    int hitCount(int number) const;

    /** Non-blocking: reads gdb's output; returns a stop when the worker stopped since the last call. */
    std::optional<GdbStop> poll();
    /** True while the worker is stopped (at a breakpoint or after a step). */
    bool stopped() const;
    /** Resumes the stopped worker. */
    bool continueRun();
    /** Steps over one source line (into no function calls); the stop arrives through poll(). */
    bool stepOver();
    /** Steps into the next line (entering called functions). */
    bool stepInto();
    /** Stops a running worker (e.g. one in an endless loop); the stop arrives through poll(). */
    bool interrupt();

    /** Stack of the stopped worker, innermost first. Blocks briefly. */
    std::vector<GdbFrame> frames();
    /** Locals (and arguments) of frame `level` of the stopped worker. Blocks briefly. */
    std::vector<GdbVariable> locals(int level = 0);
    /** Value of any C expression in frame `level` (e.g. a static: "state", "angleAtManeuverStart"). */
    std::optional<GdbVariable> evaluate(const std::string &expression, int level = 0,
                                        std::string *error = nullptr);
    /**
     * The controller's statics `names` (e.g. InteractiveRun::variableNames() plus "state"), each
     * evaluated in the innermost frame, else as a function-static of KobukiNavigationStatechart
     * (`KobukiNavigationStatechart::state`), so both file-scope and function statics read from
     * any frame. Names gdb cannot evaluate are left out. (Asking gdb for every variable of the
     * process would scan the whole worker's debug information: seconds.)
     */
    std::vector<GdbVariable> statics(const std::vector<std::string> &names);

    /** Everything gdb printed on its console streams (for a debugger console pane). */
    std::vector<std::string> takeConsole();
    /** False once gdb has exited or the worker is gone. */
    bool alive() const;
    /** Wall time from attach() to gdb ready, s. */
    double startTime_s() const;

private:
    GdbSession();
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

} // namespace ks::sim::debug
