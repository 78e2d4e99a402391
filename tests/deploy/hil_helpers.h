// hil_helpers.h - hardware-in-the-loop test helpers: a virtual Kobuki on a thread, waiting, paths.
#pragma once

#include <chrono>
#include <functional>
#include <string>
#include <thread>

#include "ks/sim/virtual_kobuki/virtual_kobuki.h"

namespace ks::test {

/** Runs a VirtualKobuki's run() on its own thread; stops and joins on destruction. */
class VirtualKobukiThread {
public:
    explicit VirtualKobukiThread(ks::sim::VirtualKobukiConfig cfg) : vk(std::move(cfg)) {}
    ~VirtualKobukiThread() { finish(); }

    /** Opens the pty; error is empty on success. */
    std::string start()
    {
        std::string err;
        if (!vk.open(&err))
            return err;
        m_thread = std::thread([this] { m_ok = vk.run(&m_error); });
        return {};
    }
    /** Stops run() and waits for it; true when it ended without error. */
    bool finish()
    {
        vk.stop();
        if (m_thread.joinable())
            m_thread.join();
        return m_ok;
    }
    const std::string &error() const { return m_error; }

    ks::sim::VirtualKobuki vk;

private:
    std::thread m_thread;
    bool m_ok = false;
    std::string m_error;
};

/** Polls cond every 10 ms for up to timeout_s; true when it held. */
inline bool waitFor(const std::function<bool()> &cond, double timeout_s)
{
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
        if (cond())
            return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return cond();
}

/** Distance between two poses' positions, m. */
inline double distance(const ks::sim::Pose &a, const ks::sim::Pose &b)
{
    const double dx = a.x_m - b.x_m, dy = a.y_m - b.y_m;
    return std::sqrt(dx * dx + dy * dy);
}

} // namespace ks::test
