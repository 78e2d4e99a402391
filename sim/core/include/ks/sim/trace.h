// ks/sim/trace.h - one row per control tick: the common currency of runs, monitors, plots and replay.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

extern "C" {
#include "KobukiSensorType.h"
}

namespace ks::sim {

/** True planar pose in the world frame: metres, radians (CCW from +x). */
struct Pose {
    double x_m = 0.0;
    double y_m = 0.0;
    double yaw_rad = 0.0;
};

/** Event bits of one tick (TraceRow::events). */
enum TraceEvent : uint32_t {
    kEventBump = 1u << 0,          ///< a bumper is pressed in this tick's packet
    kEventCliff = 1u << 1,
    kEventWheelDrop = 1u << 2,
    kEventPressB0 = 1u << 3,       ///< B0 went down since the previous tick (scripted or clicked)
    kEventReleaseB0 = 1u << 4,
    kEventFell = 1u << 5,          ///< the robot's centre is beyond a floor edge (it fell)
    kEventFault = 1u << 6,         ///< the loop reported KS_FAULTS_FATAL (run ends)
    kEventWarnAboveMax = 1u << 7,  ///< a wheel speed above maxWheelSpeed was requested
};

/** Everything known at the end of one control tick. POD: it travels through shared memory. */
struct TraceRow {
    uint32_t tick = 0;             ///< 0-based control tick
    double t_s = 0.0;              ///< simulated time at the controller call
    Pose pose;                     ///< true pose after the tick's physics
    double z_m = 0.0;              ///< height of the robot's centre above the base floor
    double pitch_rad = 0.0;        ///< nose-up positive
    double roll_rad = 0.0;         ///< left-side-up positive
    double forwardSpeed_m_s = 0.0; ///< true body speed along the heading
    double yawRate_rad_s = 0.0;    ///< true body yaw rate, CCW positive
    KobukiSensors_t sensors{};     ///< the packet the controller saw
    int32_t netDistance = 0;       ///< controller inputs (per profile)
    int32_t netAngle = 0;
    accelerometer_t accel{};       ///< filtered accelerometer the controller saw, g
    int16_t leftCmd_mm_s = 0;      ///< validated wheel commands
    int16_t rightCmd_mm_s = 0;
    int16_t baseSpeed_mm_s = 0;    ///< base-control command sent to the Kobuki
    int16_t baseRadius_mm = 0;
    int32_t state = -1;            ///< controller state id when known (chart or enum), -1 unknown
    uint32_t events = 0;           ///< TraceEvent bits
    uint32_t faults = 0;           ///< KS_FAULT_* bits from the loop
    int32_t contactObstacle = -1;  ///< index of the obstacle touching the bumper, -1 none
};

/** Column names of the CSV trace, in the order writeTraceCsv prints them. */
std::vector<std::string> traceCsvColumns();

/** Writes rows as CSV with a header line; returns false and sets error on I/O failure. */
bool writeTraceCsv(const std::string &path, const std::vector<TraceRow> &rows, std::string *error);

/** A stable 64-bit FNV-1a hash over the semantic fields of the rows (determinism guard). */
uint64_t traceHash(const std::vector<TraceRow> &rows);

} // namespace ks::sim
