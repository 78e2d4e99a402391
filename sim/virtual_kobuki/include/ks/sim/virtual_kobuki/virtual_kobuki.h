// ks/sim/virtual_kobuki.h - a simulated Kobuki that speaks the serial protocol on a pty (hardware in the loop).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "ks/sim/simulation.h"
#include "ks/sim/trace.h"
#include "ks/sim/world.h"

namespace ks::sim {

/** How the virtual Kobuki runs. */
struct VirtualKobukiConfig {
    WorldDef world;
    /** Seed, noise, presses (PressDef::at_s counts from the clock start, see waitForRobot). */
    SimConfig sim;
    std::string linkPath;        ///< a symlink to the pty's device (e.g. /tmp/kobuki); empty = none
    double duration_s = 0.0;     ///< simulated seconds after the clock start; 0 = until stop()
    /** The clock (and the presses) start at the first command received, so Play at 2 s means
     *  2 s after kobuki-robot started talking; before that the initial packet streams unchanged. */
    bool waitForRobot = true;
    double maxWait_s = 120.0;    ///< give up when no command arrived by then (waitForRobot)
};

/** One command received from the robot program. */
struct ReceivedCommand {
    double t_s = 0.0;            ///< simulated time it took effect
    int16_t speed_mm_s = 0;
    int16_t radius_mm = 0;
};

/** Link statistics. */
struct VirtualKobukiStats {
    uint64_t packetsSent = 0;
    uint64_t packetsDropped = 0;   ///< nobody read the pty fast enough (its buffer was full)
    uint64_t framesReceived = 0;
    uint64_t checksumErrors = 0;
    uint64_t otherCommands = 0;    ///< sound, LEDs, ...: accepted and ignored
    double connectedAfter_s = -1;  ///< wall time from start to the first command, -1 never
};

/**
 * Streams 50 Hz feedback frames (nav's codec) on a pty master, decodes base-control commands
 * from it and applies them to a Simulation without a controller. Real time: the simulation
 * advances 20 ms per feedback packet on the wall clock. run() blocks; stop() and press() may be
 * called from other threads (or stop() from a signal handler).
 */
class VirtualKobuki {
public:
    explicit VirtualKobuki(VirtualKobukiConfig config);
    ~VirtualKobuki();
    VirtualKobuki(const VirtualKobuki &) = delete;
    VirtualKobuki &operator=(const VirtualKobuki &) = delete;

    /** Creates the pty (and the symlink). False with a sentence in error. */
    bool open(std::string *error);
    /** The pty's device (/dev/pts/N); the symlink points here. */
    const std::string &devicePath() const;

    /** Runs until the duration, stop() or the wait limit; false with error when no robot spoke. */
    bool run(std::string *error);
    /** Asks run() to return after the current packet. */
    void stop() { m_stop.store(true); }
    /** Presses a button now for hold_s (the IDE's Play button), from any thread. */
    void press(int button, double hold_s = 0.25);

    /** True once a robot program sent its first command (any thread). */
    bool connected() const { return m_connected.load(); }
    /** The latest row and command, safe to call from another thread while run() runs. */
    TraceRow latestRow() const;
    ReceivedCommand latestCommand() const;
    size_t commandCount() const;

    /** One row per feedback packet since the clock start (pose, packet, applied command). */
    const std::vector<TraceRow> &trace() const { return m_trace; }
    /** Every base-control command received, in order. */
    const std::vector<ReceivedCommand> &commands() const { return m_commands; }
    const VirtualKobukiStats &stats() const { return m_stats; }

    /** Writes commands() as CSV "t_s,speed_mm_s,radius_mm". */
    bool writeCommandsCsv(const std::string &path, std::string *error) const;

private:
    struct Link;
    VirtualKobukiConfig m_config;
    std::unique_ptr<Link> m_link;
    std::vector<TraceRow> m_trace;
    std::vector<ReceivedCommand> m_commands;
    VirtualKobukiStats m_stats;
    std::atomic<bool> m_stop{false};
    std::atomic<bool> m_connected{false};
    mutable std::mutex m_latestMutex;
    TraceRow m_latestRow;
    ReceivedCommand m_latestCommand;
    size_t m_commandCount = 0;
    std::atomic<int> m_pressButton{-1};
    std::atomic<int> m_pressHold_ms{250};
};

} // namespace ks::sim
