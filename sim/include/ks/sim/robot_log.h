// ks/sim/robot_log.h - a robot log (kobuki-robot --log) as trace rows: read, summarise, replay in the worker, compare.
//
// The format and its C reader live in nav (ks/robot_log.h, docs/robot-log.md). Here a log becomes
// what every other tool speaks: TraceRow, one per controller call. A replay is an ordinary
// isolated run (RunSpec::inputRows), so student code runs in ks-sim-worker, with its watchdog and
// sandbox, never in the caller; InteractiveRun and debug::WorkerSource take the same spec.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ks/sim/isolation/isolated_run.h"
#include "ks/sim/trace.h"

extern "C" {
#include "ks/robot_log.h"
}

namespace ks::sim {

/** A whole robot log in memory. */
struct RobotLog {
    std::string path;
    KsLogHeader header{};
    std::vector<KsLogPeriod> periods;   ///< every period record, in order (also those without a call)
    uint64_t rawRecords = 0;
    uint64_t rawBytesRx = 0;            ///< serial bytes read from the Kobuki (--log-raw)
    uint64_t rawBytesTx = 0;            ///< serial bytes written to it
    uint64_t fileBytes = 0;
};

/**
 * Reads and checks a whole log. False with *error = "PATH: byte N: what" for a truncated or
 * corrupt file (the first problem; nothing is returned then), or "PATH: cannot open: why".
 */
bool readRobotLog(const std::string &path, RobotLog *log, std::string *error);

/** The same over bytes in memory (error without a path prefix). */
bool parseRobotLog(const uint8_t *data, size_t size, RobotLog *log, std::string *error);

/**
 * One row per period in which the controller was called, tick = 0, 1, ...: t_s (since the
 * program's start), the packet, netDistance, netAngle, accel, the validated outputs (0 after a
 * fatal fault, as the robot sent), the base command, the fault bits, the events (bump, cliff,
 * wheel drop, B0 press/release edges, fault). No pose (the robot does not know it); state -1.
 * `periodOfRow` (optional) gets each row's period index in the log.
 */
std::vector<TraceRow> robotLogRows(const RobotLog &log, std::vector<uint32_t> *periodOfRow = nullptr);

/** What `kobuki-studio replay LOG` prints without a controller. */
struct RobotLogSummary {
    double duration_s = 0.0;            ///< first to last period start
    uint64_t periods = 0;
    uint64_t calls = 0;                 ///< periods with a controller call
    uint32_t missedPeriods = 0;
    int32_t maxJitter_us = 0;
    double meanJitter_us = 0.0;
    int bumps = 0, cliffs = 0, drops = 0, pressesB0 = 0, pressesB1 = 0, pressesB2 = 0;
    int faultPeriods = 0;               ///< periods whose outputs were faulty (wheels stopped, or above maxWheelSpeed)
    uint32_t framesOk = 0, framesBad = 0, resyncs = 0, bytesDropped = 0;   ///< at the last period
    uint32_t maxPacketAge_ms = 0;
    struct Event {
        double t_s;
        uint32_t period;
        std::string what;               ///< "bump left", "cliff center", "B0 pressed", "fault: ..."
    };
    std::vector<Event> events;          ///< rising edges, in order
};

RobotLogSummary summarizeRobotLog(const RobotLog &log);

/**
 * A RunSpec that feeds `rows` to the controller (RunSpec::inputRows) with the log's
 * maxWheelSpeed and isSimulator; other fields from `base` (watchdog, variables, ...).
 */
RunSpec robotLogReplaySpec(const RobotLog &log, std::shared_ptr<const std::vector<TraceRow>> rows,
                           const RunSpec &base = {});

/**
 * Index of the first row whose outputs differ: left/right wheel speeds (validated), the base
 * command, or the fatal fault bits; nullopt when every row of `replayed` matches and it has as
 * many rows as `logged`. A replay that ended early diverges at its first missing row.
 */
std::optional<size_t> firstDivergence(const std::vector<TraceRow> &logged, const std::vector<TraceRow> &replayed);

} // namespace ks::sim
