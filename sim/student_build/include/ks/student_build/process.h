// ks/student_build/process.h - runs compilers from an argv (no shell), with a time limit.
#pragma once

#include <string>
#include <vector>

#include "ks/student_build/confine.h"

namespace ks::student_build {

/** How one process ended and what it printed (stdout and stderr merged). */
struct ProcessResult {
    bool started = false;    ///< false when the program could not be run (not found, not executable)
    bool timedOut = false;   ///< killed after the time limit
    int exitCode = -1;       ///< exit status when it exited normally, else -1
    int signal = 0;          ///< terminating signal, 0 if none
    std::string output;
    bool confined = false;          ///< ran under Landlock (see confine.h)
    std::string confinementNote;    ///< why a confined run was not (no Landlock here), else empty

    bool ok() const { return started && !timedOut && exitCode == 0; }
};

/**
 * Runs argv[0] (looked up on PATH) with argv, stdin from /dev/null, stdout and stderr into one
 * pipe. Kills it after timeout_ms (0 = no limit). With a confinement the child restricts itself
 * to it (Landlock) before exec and gets TMPDIR = its first writable folder; on a kernel without
 * Landlock it runs unconfined and confinementNote says so. Never throws; thread-safe.
 */
ProcessResult runProcess(const std::vector<std::string> &argv, int timeout_ms = 120000,
                         const Confinement *confinement = nullptr);

/** Runs several argvs, at most `parallel` at once; results in the order given. */
std::vector<ProcessResult> runProcesses(const std::vector<std::vector<std::string>> &argvs,
                                        int parallel, int timeout_ms = 120000,
                                        const Confinement *confinement = nullptr);

} // namespace ks::student_build
