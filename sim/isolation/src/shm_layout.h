// shm_layout.h - the shared-memory region between a caller and ks-sim-worker (POD, one version).
//
// Layout: ShmHeader | TraceRow[rowCapacity] | ShmValues[rowCapacity] | ShmConsoleLine[consoleCapacity]
// | TraceRow[inputCount] (a replay's inputs, e.g. a robot log; none when simulating a world).
// ShmValues slot i holds the controller variables after the tick of row slot i (same counters).
// The caller creates and fills the spec, the worker writes everything else. Rows and console
// lines are single-producer/single-consumer rings: the producer writes the slot, then publishes
// with a release store of the *Written counter; the consumer reads after an acquire load and
// publishes its *Read counter. The region outlives the worker, so a crash keeps what was written.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "ks/sim/trace.h"

namespace ks::sim::isolation {

constexpr uint32_t kShmMagic = 0x4b53574bu;  // "KSWK"
constexpr uint32_t kShmVersion = 6;   // 2: sourcePath for the state probe; 3: variables, swap; 4: sandbox; 5: replay inputs; 6: injections
constexpr size_t kMaxVariables = 32;  ///< = ks::sim::kMaxRowVariables
constexpr size_t kNameBytes = 64;
constexpr size_t kSwapReportBytes = 8192;
constexpr size_t kMaxPresses = 64;
constexpr size_t kMaxInjections = 256;   ///< = ks::sim::kMaxInjections
constexpr size_t kConsoleLineBytes = 200;
constexpr size_t kPathBytes = 4096;
constexpr int kShmFd = 3;   ///< fd number of the region in the worker
constexpr int kCmdFd = 4;   ///< fd number of the command pipe (interactive mode)

/** ShmHeader::inController while the module is loaded (its constructors are student code too). */
constexpr uint32_t kLoadingController = 2;

enum class WorkerMode : uint32_t { Batch = 0, Interactive = 1 };

/** Worker progress; Finished is stored just before the worker's own normal exit. */
enum class WorkerStatus : uint32_t { Starting = 0, Running = 1, Finished = 2, Error = 3 };

/** Why a finished worker stopped. */
enum class EndReason : uint32_t { None = 0, Duration = 1, LoopFault = 2, Quit = 3 };

struct ShmPress {
    int32_t button;
    double at_s;
    double hold_s;
};

/** A scripted sensor override (ks::sim::SensorInjection). */
struct ShmInjection {
    int32_t kind;   ///< InjectKind
    double from_s;
    double to_s;
    double x_g, y_g, z_g;
};

/** What to simulate; written by the caller before the worker starts. */
struct ShmSpec {
    char modulePath[kPathBytes];
    char worldPath[kPathBytes];
    char sourcePath[kPathBytes];   ///< the student's .c, for the state probe; empty = none
    uint32_t mode;                 ///< WorkerMode
    int32_t profile;               ///< KsProfile
    uint64_t seed;
    double physicsStep_s;
    uint32_t noise;
    uint32_t useWorldPresses;
    uint32_t pressCount;
    ShmPress presses[kMaxPresses];
    double duration_s;             ///< 0 = unlimited (interactive)
    double watchdog_s;
    int32_t maxConsoleLinesPerSecond;
    uint32_t reportVariables;      ///< 1: fill ShmValues each tick
    uint32_t requestedCount;       ///< names in requested; 0 = every scalar static found
    char requested[kMaxVariables][kNameBytes];
    uint32_t debuggable;           ///< 1: allow ptrace from any process, no CPU watchdog
    uint32_t memoryLimit_MiB;      ///< address space the controller may add; 0 = unlimited
    char swapDir[kPathBytes];      ///< interactive: folder the caller puts hot-swapped modules in
    uint64_t inputCount;           ///< > 0: replay these input rows instead of simulating the world
    int32_t inputMaxWheelSpeed;    ///< maxWheelSpeed passed to the controller in a replay
    uint32_t inputIsSimulator;     ///< isSimulator passed to the controller in a replay
    uint32_t defaultPress;         ///< 0: no automatic press when pressCount is 0
    uint32_t injectionCount;
    ShmInjection injections[kMaxInjections];
};

/** The controller variables after one tick; index j names ShmHeader::variableNames[j]. */
struct ShmValues {
    uint32_t count;
    double v[kMaxVariables];
};

struct ShmConsoleLine {
    double t_s;
    uint32_t length;
    char text[kConsoleLineBytes];
};

/** Interactive commands, one fixed-size message each on the command pipe. */
enum class CommandKind : uint32_t { Advance = 1, Button = 2, Quit = 3, Swap = 4 };
struct Command {
    uint32_t kind;
    uint32_t ticks;     ///< Advance; Swap: sequence number
    int32_t button;     ///< Button
    int32_t down;
};

struct ShmHeader {
    uint32_t magic;
    uint32_t version;
    uint64_t totalBytes;
    ShmSpec spec;
    uint64_t rowCapacity;
    uint64_t rowOffset;
    uint64_t consoleCapacity;
    uint64_t consoleOffset;
    uint64_t valuesOffset;
    uint64_t inputOffset;                ///< TraceRow[spec.inputCount], written by the caller

    // --- worker -> caller ---
    std::atomic<uint32_t> status;        ///< WorkerStatus
    std::atomic<uint32_t> endReason;     ///< EndReason
    std::atomic<uint64_t> rowsWritten;
    std::atomic<uint64_t> consoleWritten;
    std::atomic<uint64_t> droppedConsole;
    std::atomic<uint32_t> inController;  ///< 1 while KobukiNavigationStatechart runs, kLoadingController while loading
    std::atomic<uint64_t> calls;         ///< controller calls started
    std::atomic<uint32_t> watchdogFired;
    double watchdogCpu_s;                ///< CPU time of the call when the watchdog fired
    uint64_t callStackDepth;             ///< stack address at the call's start (worker-internal)
    double period_s;                     ///< control period (for the caller's messages)
    /** Inputs of the current (or last) controller call: the last sensor packet at a crash. */
    TraceRow call;
    uint32_t loopFaults;                 ///< KS_FAULT_* of the ending tick (EndReason::LoopFault)
    int32_t faultSignal;                 ///< set by the worker's fault handler
    uint32_t stackOverflow;              ///< the fault address was at or below the stack's end
    uint64_t faultAddress;
    uint32_t partialLength;              ///< console text after the last newline
    char partialLine[kConsoleLineBytes];
    char error[1024];                    ///< worker error (module or world failed to load)
    /** Set by the sandbox's SIGSYS handler before the worker exits: what a blocked call tried. */
    std::atomic<uint32_t> sandboxViolation;
    uint32_t sandboxCaller;              ///< sandbox::Caller of the blocked call
    char sandboxMessage[512];            ///< "the controller tried to open /etc/passwd"
    uint32_t memoryLimitHit;             ///< the fault came with the address space used up
    /** Names of the value columns; count published (release) before the first row using it. */
    std::atomic<uint32_t> variableCount;
    char variableNames[kMaxVariables][kNameBytes];
    /** Swap answer: text lines "carried NAME" / "kept NAME: why" / "error TEXT", then swapDone = seq. */
    std::atomic<uint32_t> swapDone;
    uint32_t swapOk;
    uint32_t swapTick;
    char swapReport[kSwapReportBytes];

    // --- caller -> worker ---
    char swapModulePath[kPathBytes];     ///< written before a Swap command
    char swapSourcePath[kPathBytes];
    std::atomic<uint64_t> rowsRead;
    std::atomic<uint64_t> consoleRead;
};

static_assert(std::atomic<uint64_t>::is_always_lock_free, "shared-memory counters need lock-free atomics");

inline TraceRow *shmRows(ShmHeader *h)
{
    return reinterpret_cast<TraceRow *>(reinterpret_cast<char *>(h) + h->rowOffset);
}

inline ShmValues *shmValues(ShmHeader *h)
{
    return reinterpret_cast<ShmValues *>(reinterpret_cast<char *>(h) + h->valuesOffset);
}

inline ShmConsoleLine *shmConsole(ShmHeader *h)
{
    return reinterpret_cast<ShmConsoleLine *>(reinterpret_cast<char *>(h) + h->consoleOffset);
}

inline const TraceRow *shmInputs(const ShmHeader *h)
{
    return reinterpret_cast<const TraceRow *>(reinterpret_cast<const char *>(h) + h->inputOffset);
}

/** Bytes needed for a region with these capacities (page-rounded); inputs after the console. */
inline size_t shmBytes(uint64_t rowCapacity, uint64_t consoleCapacity, size_t *rowOffset,
                       size_t *valuesOffset, size_t *consoleOffset, uint64_t inputCount = 0,
                       size_t *inputOffset = nullptr)
{
    auto align = [](size_t v, size_t a) { return (v + a - 1) / a * a; };
    size_t rows = align(sizeof(ShmHeader), 64);
    size_t values = align(rows + rowCapacity * sizeof(TraceRow), 64);
    size_t console = align(values + rowCapacity * sizeof(ShmValues), 64);
    size_t inputs = align(console + consoleCapacity * sizeof(ShmConsoleLine), 64);
    size_t total = align(inputs + inputCount * sizeof(TraceRow), 4096);
    if (inputOffset)
        *inputOffset = inputs;
    *rowOffset = rows;
    *valuesOffset = values;
    *consoleOffset = console;
    return total;
}

} // namespace ks::sim::isolation
