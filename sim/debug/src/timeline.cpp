// Timeline data: state band segments and event marks derived from trace rows.
#include "ks/sim/debug/timeline.h"

#include <algorithm>

#include "ks/sim/debug/expr.h"

namespace ks::sim::debug {

std::vector<StateSpan> stateSpans(std::span<const TraceRow> rows)
{
    std::vector<StateSpan> spans;
    for (const TraceRow &r : rows) {
        if (!spans.empty() && spans.back().state == r.state) {
            spans.back().lastTick = r.tick;
            spans.back().end_s = r.t_s;
            continue;
        }
        spans.push_back({r.state, r.tick, r.tick, r.t_s, r.t_s});
    }
    return spans;
}

namespace {

// Names of the set sides, e.g. "left, centre".
std::string sides(bool left, bool centre, bool right)
{
    std::string out;
    for (auto [on, name] : {std::pair{left, "left"}, std::pair{centre, "centre"}, std::pair{right, "right"}})
        if (on)
            out += (out.empty() ? "" : ", ") + std::string(name);
    return out;
}

} // namespace

std::vector<TimelineMark> timelineMarks(std::span<const TraceRow> rows, const std::vector<std::string> &stateNames)
{
    std::vector<TimelineMark> marks;
    const TraceRow *prev = nullptr;
    for (const TraceRow &r : rows) {
        const KobukiBumps_WheelDrops_t &b = r.sensors.bumps_wheelDrops;
        const KobukiBumps_WheelDrops_t pb = prev ? prev->sensors.bumps_wheelDrops : KobukiBumps_WheelDrops_t{};
        auto add = [&](MarkKind kind, std::string label) { marks.push_back({kind, r.tick, r.t_s, std::move(label)}); };
        const std::string bumps = sides(b.bumpLeft && !pb.bumpLeft, b.bumpCenter && !pb.bumpCenter,
                                        b.bumpRight && !pb.bumpRight);
        if (!bumps.empty())
            add(MarkKind::Bump, "bump " + bumps);
        const bool pcl = prev && prev->sensors.cliffLeft, pcc = prev && prev->sensors.cliffCenter,
                   pcr = prev && prev->sensors.cliffRight;
        const std::string cliffs = sides(r.sensors.cliffLeft && !pcl, r.sensors.cliffCenter && !pcc,
                                         r.sensors.cliffRight && !pcr);
        if (!cliffs.empty())
            add(MarkKind::Cliff, "cliff " + cliffs);
        const std::string drops = sides(b.wheeldropLeft && !pb.wheeldropLeft, false,
                                        b.wheeldropRight && !pb.wheeldropRight);
        if (!drops.empty())
            add(MarkKind::WheelDrop, "wheel drop " + drops);
        const bool b0 = r.sensors.buttons.B0, pb0 = prev && prev->sensors.buttons.B0;
        if (b0 && !pb0)
            add(MarkKind::PressB0, "B0 pressed");
        if (!b0 && pb0)
            add(MarkKind::ReleaseB0, "B0 released");
        const uint32_t pe = prev ? prev->events : 0;
        if ((r.events & kEventFell) && !(pe & kEventFell))
            add(MarkKind::Fell, "fell off the floor");
        if ((r.events & kEventFault) && !(pe & kEventFault))
            add(MarkKind::Fault, "controller fault");
        if (prev && prev->state != r.state)
            add(MarkKind::StateChange, stateName(prev->state, stateNames) + " -> " + stateName(r.state, stateNames));
        prev = &r;
    }
    return marks;
}

size_t rowAtTime(std::span<const TraceRow> rows, double t_s)
{
    const auto it = std::upper_bound(rows.begin(), rows.end(), t_s,
                                     [](double t, const TraceRow &r) { return t < r.t_s; });
    return it == rows.begin() ? 0 : static_cast<size_t>(it - rows.begin()) - 1;
}

} // namespace ks::sim::debug
