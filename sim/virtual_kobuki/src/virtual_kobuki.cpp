// The virtual Kobuki: a Simulation without a controller, fed by base-control frames from a pty.
#include "ks/sim/virtual_kobuki/virtual_kobuki.h"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <thread>

extern "C" {
#include "ks/codec.h"
#include "ks/kobuki.h"
}

#include "pty_link.h"

namespace ks::sim {

struct VirtualKobuki::Link {
    PtyLink pty;
};

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0)
{
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

/** Collects the base-control commands of the frames in one read. */
struct RxContext {
    std::vector<KsBaseControl> base;
    uint64_t frames = 0;
    uint64_t others = 0;
};

void onFrame(void *user, const uint8_t *payload, size_t len)
{
    auto *rx = static_cast<RxContext *>(user);
    KsCommandList list;
    ++rx->frames;
    ks_command_parse(payload, len, &list);
    for (size_t i = 0; i < list.count; ++i) {
        const KsCommand &c = list.cmd[i];
        if (c.id == KS_CMD_BASE_CONTROL && c.known)
            rx->base.push_back(KsBaseControl{c.u.base.speed_mm_s, c.u.base.radius_mm});
        else
            ++rx->others;
    }
}

} // namespace

VirtualKobuki::VirtualKobuki(VirtualKobukiConfig config)
    : m_config(std::move(config)), m_link(std::make_unique<Link>())
{
}

VirtualKobuki::~VirtualKobuki() = default;

bool VirtualKobuki::open(std::string *error) { return m_link->pty.open(m_config.linkPath, error); }

const std::string &VirtualKobuki::devicePath() const { return m_link->pty.slavePath(); }

void VirtualKobuki::press(int button, double hold_s)
{
    m_pressHold_ms.store(int(hold_s * 1000.0));
    m_pressButton.store(button);
}

bool VirtualKobuki::run(std::string *error)
{
    Simulation sim(m_config.world, m_config.sim, nullptr);
    KsDecoder dec;
    ks_decoder_init(&dec);
    RxContext rx;
    const auto start = Clock::now();
    bool clockRunning = !m_config.waitForRobot;
    Clock::time_point nextPacket = start;
    KobukiSensors_t packet = sim.lastRow().sensors;
    int manualButton = -1;
    double manualRelease_s = 0.0;
    m_trace.clear();
    m_commands.clear();
    m_stats = VirtualKobukiStats{};
    {
        std::lock_guard<std::mutex> lock(m_latestMutex);
        m_latestRow = sim.lastRow();
        m_latestCommand = ReceivedCommand{};
        m_commandCount = 0;
    }
    if (clockRunning)
        m_stats.connectedAfter_s = 0.0;

    unsigned char frame[KS_FRAME_MAX_BYTES];
    unsigned char buf[512];
    while (!m_stop.load()) {
        const auto now = Clock::now();
        if (now >= nextPacket) {
            if (clockRunning) {
                if (int b = m_pressButton.exchange(-1); b >= 0 && b < 3) {
                    sim.setButton(b, true);
                    manualButton = b;
                    manualRelease_s = sim.time_s() + m_pressHold_ms.load() / 1000.0;
                }
                if (manualButton >= 0 && sim.time_s() >= manualRelease_s) {
                    sim.setButton(manualButton, false);
                    manualButton = -1;
                }
                const TraceRow &row = sim.stepPacket();
                m_trace.push_back(row);
                packet = row.sensors;
                std::lock_guard<std::mutex> lock(m_latestMutex);
                m_latestRow = row;
            }
            KsFeedback fb;
            ks_feedback_from_sensors(&packet, &fb);
            const size_t n = ks_encode_feedback(&fb, frame, sizeof frame);
            if (m_link->pty.write(frame, n) == n)
                ++m_stats.packetsSent;
            else
                ++m_stats.packetsDropped;
            nextPacket += std::chrono::milliseconds(KS_FEEDBACK_PERIOD_MS);
            if (Clock::now() - nextPacket > std::chrono::milliseconds(200))
                nextPacket = Clock::now();   // we were suspended: do not burst to catch up
            if (clockRunning && m_config.duration_s > 0 && sim.time_s() >= m_config.duration_s - 1e-9)
                break;
            if (!clockRunning && m_config.maxWait_s > 0 && secondsSince(start) > m_config.maxWait_s) {
                if (error) {
                    char msg[160];
                    std::snprintf(msg, sizeof msg,
                                  "no command from a robot program on %s within %.0f s",
                                  devicePath().c_str(), m_config.maxWait_s);
                    *error = msg;
                }
                return false;
            }
        }
        const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(nextPacket - Clock::now());
        const size_t got = m_link->pty.read(buf, sizeof buf, int(std::max<int64_t>(0, wait.count())));
        if (got == 0)
            continue;
        rx.base.clear();
        ks_decoder_push(&dec, buf, got, onFrame, &rx);
        for (const KsBaseControl &cmd : rx.base) {
            if (!clockRunning) {
                clockRunning = true;
                m_stats.connectedAfter_s = secondsSince(start);
            }
            m_connected.store(true);
            sim.applyBaseControl(cmd);
            m_commands.push_back({sim.time_s(), cmd.speed_mm_s, cmd.radius_mm});
            std::lock_guard<std::mutex> lock(m_latestMutex);
            m_latestCommand = m_commands.back();
            m_commandCount = m_commands.size();
        }
    }
    m_stats.framesReceived = rx.frames;
    m_stats.otherCommands = rx.others;
    m_stats.checksumErrors = dec.stats.checksum_errors;
    return true;
}

TraceRow VirtualKobuki::latestRow() const
{
    std::lock_guard<std::mutex> lock(m_latestMutex);
    return m_latestRow;
}

ReceivedCommand VirtualKobuki::latestCommand() const
{
    std::lock_guard<std::mutex> lock(m_latestMutex);
    return m_latestCommand;
}

size_t VirtualKobuki::commandCount() const
{
    std::lock_guard<std::mutex> lock(m_latestMutex);
    return m_commandCount;
}

bool VirtualKobuki::writeCommandsCsv(const std::string &path, std::string *error) const
{
    std::ofstream out(path);
    if (!out) {
        if (error)
            *error = "cannot write '" + path + "'";
        return false;
    }
    out << "t_s,speed_mm_s,radius_mm\n";
    for (const auto &c : m_commands)
        out << c.t_s << ',' << c.speed_mm_s << ',' << c.radius_mm << '\n';
    return bool(out);
}

} // namespace ks::sim
