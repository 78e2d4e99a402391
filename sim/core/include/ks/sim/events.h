// ks/sim/events.h - the TraceEvent bits a sensor packet implies (shared by the simulation and log replays).
#pragma once

#include "ks/sim/trace.h"

namespace ks::sim {

/** TraceEvent bits of a packet: bump, cliff, wheel drop, and B0's press/release against `previous`. */
uint32_t sensorEvents(const KobukiSensors_t &now, const KobukiSensors_t &previous);

} // namespace ks::sim
