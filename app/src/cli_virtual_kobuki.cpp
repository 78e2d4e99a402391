// cli_virtual_kobuki.cpp - 'virtual-kobuki': a simulated Kobuki speaking the serial protocol on a pty.
#include "cli.h"
#include "cli_args.h"

#include <csignal>
#include <cstdio>
#include <iostream>

#include "ks/sim/trace.h"
#include "ks/sim/virtual_kobuki/virtual_kobuki.h"
#include "ks/sim/world.h"

namespace ks::app {
namespace {
ks::sim::VirtualKobuki *g_virtualKobuki = nullptr;
void onVirtualKobukiSignal(int)
{
    if (g_virtualKobuki)
        g_virtualKobuki->stop();   // an atomic store: safe in a signal handler
}

int virtualKobukiError(const std::string &msg)
{
    std::cerr << "kobuki-studio virtual-kobuki: " << msg << '\n';
    return kExitUsage;
}
} // namespace

int cmdVirtualKobuki(const Args &args)
{
    ArgParser p("virtual-kobuki");
    p.description(
        "Simulates a Kobuki in a world and speaks its serial protocol on a pseudo-terminal:\n"
        "50 Hz feedback frames out, base-control commands in. Point kobuki-robot at it:\n"
        "  kobuki-studio virtual-kobuki --link /tmp/kobuki --press B0@2 --trace run.csv &\n"
        "  qemu-arm -cpu cortex-a9 ./kobuki-robot --serial /tmp/kobuki\n"
        "The clock (and --press, --duration) starts when the robot program sends its first\n"
        "command. SIGINT/SIGTERM end it; the trace is written then.");
    p.value("--world", "W", "bundled world name or world file (default: empty)");
    p.value("--link", "PATH", "symlink to the pty's device (default: only print the device)");
    p.value("--duration", "S", "simulated seconds after the robot connected (default: until stopped)");
    p.value("--press", "B0@S", "press a button S seconds after the start (B0@S:HOLD to hold)", true);
    p.value("--trace", "FILE", "write one CSV row per feedback packet (pose, packet, command)");
    p.value("--commands", "FILE", "write every received command as CSV (t_s,speed_mm_s,radius_mm)");
    p.value("--seed", "N", "noise seed (default 1)");
    p.flag("--no-noise", "perfect sensors");
    p.flag("--no-wait", "start the clock at once, not at the robot's first command");
    p.value("--max-wait", "S", "give up when no robot program spoke within S seconds (default 120)");
    if (!p.parse(args))
        return virtualKobukiError(p.error());
    if (p.helpRequested()) {
        std::cout << p.help();
        return kExitOk;
    }
    ks::sim::VirtualKobukiConfig cfg;
    ks::sim::Diagnostics diags;
    auto world = ks::sim::resolveWorld(p.get("--world").value_or("empty"), diags);
    if (!world) {
        for (const auto &d : diags)
            std::cerr << d.format() << '\n';
        return kExitUsage;
    }
    cfg.world = *world;
    long long seed = 1;
    double maxWait = 120;
    if (!p.getDouble("--duration", cfg.duration_s) || !p.getInt("--seed", seed) ||
        !p.getDouble("--max-wait", maxWait))
        return virtualKobukiError(p.error());
    cfg.sim.seed = uint64_t(seed);
    cfg.sim.noise = !p.has("--no-noise");
    cfg.maxWait_s = maxWait;
    cfg.waitForRobot = !p.has("--no-wait");
    for (const std::string &text : p.all("--press")) {
        ks::sim::PressDef press;
        std::string err;
        if (!ks::sim::parsePress(text, press, &err))
            return virtualKobukiError(err);
        cfg.sim.presses.push_back(press);
    }
    cfg.sim.useWorldPresses = false;
    cfg.linkPath = p.get("--link").value_or("");

    ks::sim::VirtualKobuki vk(cfg);
    std::string err;
    if (!vk.open(&err))
        return virtualKobukiError(err);
    std::printf("virtual Kobuki on %s%s%s, world %s; waiting for a robot program\n",
                vk.devicePath().c_str(), cfg.linkPath.empty() ? "" : " (link ",
                cfg.linkPath.empty() ? "" : (cfg.linkPath + ")").c_str(), cfg.world.name.c_str());
    std::fflush(stdout);
    g_virtualKobuki = &vk;
    auto oldInt = std::signal(SIGINT, onVirtualKobukiSignal);
    auto oldTerm = std::signal(SIGTERM, onVirtualKobukiSignal);
    const bool ok = vk.run(&err);
    std::signal(SIGINT, oldInt);
    std::signal(SIGTERM, oldTerm);
    g_virtualKobuki = nullptr;

    const auto &st = vk.stats();
    int rc = kExitOk;
    if (!ok) {
        std::cerr << "kobuki-studio virtual-kobuki: " << err << '\n';
        rc = kExitUsage;
    }
    if (auto f = p.get("--trace")) {
        if (!ks::sim::writeTraceCsv(*f, vk.trace(), &err))
            return virtualKobukiError(err);
    }
    if (auto f = p.get("--commands")) {
        if (!vk.writeCommandsCsv(*f, &err))
            return virtualKobukiError(err);
    }
    const auto &tr = vk.trace();
    std::printf("%llu packets sent (%llu dropped), %zu base-control commands received",
                (unsigned long long)st.packetsSent, (unsigned long long)st.packetsDropped,
                vk.commands().size());
    if (!vk.commands().empty())
        std::printf(", last: speed %d mm/s radius %d mm at t=%.2f s", vk.commands().back().speed_mm_s,
                    vk.commands().back().radius_mm, vk.commands().back().t_s);
    std::printf("\n");
    if (!tr.empty())
        std::printf("simulated %.2f s: robot at (%.3f, %.3f) m, heading %.1f deg\n", tr.back().t_s,
                    tr.back().pose.x_m, tr.back().pose.y_m, tr.back().pose.yaw_rad * 57.29577951308232);
    return rc;
}

} // namespace ks::app
