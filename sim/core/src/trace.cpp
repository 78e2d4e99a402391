// trace.cpp - CSV export of trace rows and the determinism hash over them.
#include "ks/sim/trace.h"
#include "ks/sim/events.h"

#include <cstdio>
#include <cstring>
#include <fstream>

#include "ks/sim/json.h"

namespace ks::sim {

namespace {

/** Visits every semantic field of a row in CSV column order (names, then values). */
template <typename Visitor>
void visitRow(const TraceRow &r, Visitor &&v)
{
    const KobukiSensors_t &s = r.sensors;
    v("t_s", r.t_s);
    v("tick", r.tick);
    v("x_m", r.pose.x_m);
    v("y_m", r.pose.y_m);
    v("yaw_rad", r.pose.yaw_rad);
    v("z_m", r.z_m);
    v("pitch_rad", r.pitch_rad);
    v("roll_rad", r.roll_rad);
    v("forwardSpeed_m_s", r.forwardSpeed_m_s);
    v("yawRate_rad_s", r.yawRate_rad_s);
    v("wheeldropLeft", s.bumps_wheelDrops.wheeldropLeft);
    v("wheeldropRight", s.bumps_wheelDrops.wheeldropRight);
    v("bumpLeft", s.bumps_wheelDrops.bumpLeft);
    v("bumpCenter", s.bumps_wheelDrops.bumpCenter);
    v("bumpRight", s.bumps_wheelDrops.bumpRight);
    v("cliffLeft", s.cliffLeft);
    v("cliffCenter", s.cliffCenter);
    v("cliffRight", s.cliffRight);
    v("cliffLeftSignal", s.cliffLeftSignal);
    v("cliffCenterSignal", s.cliffCenterSignal);
    v("cliffRightSignal", s.cliffRightSignal);
    v("B0", s.buttons.B0);
    v("B1", s.buttons.B1);
    v("B2", s.buttons.B2);
    v("LeftWheelEncoder", s.LeftWheelEncoder);
    v("RightWheelEncoder", s.RightWheelEncoder);
    v("LeftWheelCurrent", s.LeftWheelCurrent);
    v("RightWheelCurrent", s.RightWheelCurrent);
    v("LeftWheelPWM", s.LeftWheelPWM);
    v("RightWheelPWM", s.RightWheelPWM);
    v("LeftWheelOverCurrent", s.LeftWheelOverCurrent);
    v("RightWheelOverCurrent", s.RightWheelOverCurrent);
    v("TimeStamp", s.TimeStamp);
    v("BatteryVoltage", s.BatteryVoltage);
    v("chargingState", static_cast<int32_t>(s.chargingState));
    v("Angle", s.Angle);
    v("AngleRate", s.AngleRate);
    v("netDistance", r.netDistance);
    v("netAngle", r.netAngle);
    v("accelX", r.accel.x);
    v("accelY", r.accel.y);
    v("accelZ", r.accel.z);
    v("leftCmd_mm_s", r.leftCmd_mm_s);
    v("rightCmd_mm_s", r.rightCmd_mm_s);
    v("baseSpeed_mm_s", r.baseSpeed_mm_s);
    v("baseRadius_mm", r.baseRadius_mm);
    v("state", r.state);
    v("events", r.events);
    v("faults", r.faults);
    v("contactObstacle", r.contactObstacle);
}

struct NameCollector {
    std::vector<std::string> &out;
    template <typename T>
    void operator()(const char *name, const T &) { out.emplace_back(name); }
};

struct CsvWriter {
    std::string &line;
    bool first = true;
    void sep()
    {
        if (!first)
            line += ',';
        first = false;
    }
    void operator()(const char *, double v) { sep(); line += json::formatNumber(v); }
    void operator()(const char *, bool v) { sep(); line += v ? '1' : '0'; }
    template <typename T>
    void operator()(const char *, T v) { sep(); line += std::to_string(static_cast<long long>(v)); }
};

struct Hasher {
    uint64_t h = 0xcbf29ce484222325ull;
    void bytes(const void *p, size_t n)
    {
        const auto *b = static_cast<const unsigned char *>(p);
        for (size_t i = 0; i < n; ++i) {
            h ^= b[i];
            h *= 0x100000001b3ull;
        }
    }
    void operator()(const char *, double v)
    {
        // Canonical bits: fold -0 into 0, little-endian order on every host.
        if (v == 0.0)
            v = 0.0;
        uint64_t bits;
        std::memcpy(&bits, &v, sizeof bits);
        unsigned char le[8];
        for (int i = 0; i < 8; ++i)
            le[i] = static_cast<unsigned char>(bits >> (8 * i));
        bytes(le, 8);
    }
    void operator()(const char *, bool v)
    {
        unsigned char b = v ? 1 : 0;
        bytes(&b, 1);
    }
    template <typename T>
    void operator()(const char *, T v)
    {
        const int64_t x = static_cast<int64_t>(v);
        unsigned char le[8];
        for (int i = 0; i < 8; ++i)
            le[i] = static_cast<unsigned char>(static_cast<uint64_t>(x) >> (8 * i));
        bytes(le, 8);
    }
};

} // namespace

uint32_t sensorEvents(const KobukiSensors_t &s, const KobukiSensors_t &prev)
{
    uint32_t e = 0;
    const auto &b = s.bumps_wheelDrops;
    if (b.bumpLeft || b.bumpCenter || b.bumpRight)
        e |= kEventBump;
    if (s.cliffLeft || s.cliffCenter || s.cliffRight)
        e |= kEventCliff;
    if (b.wheeldropLeft || b.wheeldropRight)
        e |= kEventWheelDrop;
    if (s.buttons.B0 && !prev.buttons.B0)
        e |= kEventPressB0;
    if (!s.buttons.B0 && prev.buttons.B0)
        e |= kEventReleaseB0;
    return e;
}

std::vector<std::string> traceCsvColumns()
{
    std::vector<std::string> names;
    visitRow(TraceRow{}, NameCollector{names});
    return names;
}

bool writeTraceCsv(const std::string &path, const std::vector<TraceRow> &rows, std::string *error)
{
    std::ofstream out(path, std::ios::binary);
    if (!out) {
        if (error)
            *error = "cannot write the trace file " + path;
        return false;
    }
    std::string line;
    for (const std::string &c : traceCsvColumns())
        line += (line.empty() ? "" : ",") + c;
    out << line << '\n';
    for (const TraceRow &r : rows) {
        line.clear();
        visitRow(r, CsvWriter{line});
        out << line << '\n';
    }
    out.flush();
    if (!out) {
        if (error)
            *error = "error while writing the trace file " + path;
        return false;
    }
    return true;
}

uint64_t traceHash(const std::vector<TraceRow> &rows)
{
    Hasher h;
    for (const TraceRow &r : rows)
        visitRow(r, h);
    return h.h;
}

} // namespace ks::sim
