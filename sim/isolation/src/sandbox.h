// sandbox.h - how ks-sim-worker confines itself before student code runs (seam; Linux: sandbox_linux.cpp).
//
// Two steps, because Landlock binds the calling thread and the threads it creates later, while the
// system-call filter is synchronised onto every thread at once:
//   1. confineFiles()        no new privileges, Landlock (read-only access to the listed paths;
//                            no writes anywhere, no TCP, no signals or abstract sockets outside)
//   2. (the worker starts its watchdog thread)
//   3. confineSystemCalls()  rlimits (address space, file size, core, open files, processes) and
//                            the seccomp allow-list; everything else traps into a SIGSYS handler.
// Student code that makes a blocked call ends the run: the handler describes the attempt ("the
// controller tried to open /etc/passwd") and hands it to Policy::onViolation, which never returns.
// The worker's own file reads after step 3 (the world, the module and its symbols, a hot-swapped
// module) are replayed by the handler with a per-run key the filter lets through; Landlock still
// limits them to the listed paths. See docs/sandbox.md for the policy.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ks::sim::isolation::sandbox {

/** Who made a blocked system call (answered by the worker from its shared-memory state). */
enum class Caller {
    Worker,       ///< the simulator's own code (file reads are replayed, the rest is a bug)
    Loading,      ///< the module is being loaded: the loader's reads, or its constructors (student code)
    Controller,   ///< inside KobukiNavigationStatechart: student code
};

struct Policy {
    /** Files and folders the worker may still read (files: that file; folders: the files beneath). */
    std::vector<std::string> readable;
    /** While Caller::Loading, reads of these files or beneath these folders are the loader's. */
    std::vector<std::string> loadable;
    /** Address space the worker may add after confinement, bytes (0 = no limit). */
    uint64_t memoryLimit_bytes = 0;
    /** Which code is running now; called from the SIGSYS handler (async-signal-safe). */
    Caller (*caller)() = nullptr;
    /**
     * Called from the SIGSYS handler with a sentence naming the attempt ("the controller tried to
     * open /etc/passwd") and who made it; must end the process (if it returns, the sandbox exits).
     */
    void (*onViolation)(Caller who, const char *what) = nullptr;
};

/** What a step could not set up on this kernel; empty when everything is in place. */
struct Notes {
    std::vector<std::string> missing;   ///< e.g. "Landlock (kernel without it): files are confined by the system-call filter only"
};

/** Step 1: no new privileges and Landlock. Call on the main thread before any other thread exists. */
void confineFiles(const Policy &policy, Notes *notes);

/** Step 3: rlimits and the system-call filter (on every thread). `policy` must outlive the process. */
void confineSystemCalls(const Policy &policy, Notes *notes);

/**
 * True when the address space is (nearly) used up: called from a fault handler to tell "the
 * controller crashed because an allocation failed at the memory limit" from any other crash.
 */
bool addressSpaceExhausted();

} // namespace ks::sim::isolation::sandbox
