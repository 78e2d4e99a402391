// Recording (snapshot + input log), deterministic replay through a tick, and continue-from-here.
#include "ks/sim/debug/recording.h"

#include <algorithm>

namespace ks::sim::debug {

void Recording::addInput(uint32_t tick, int button, bool down)
{
    const auto at = std::upper_bound(inputs.begin(), inputs.end(), tick,
                                     [](uint32_t t, const InputEvent &e) { return t < e.tick; });
    inputs.insert(at, InputEvent{tick, button, down});
}

std::vector<InputEvent> Recording::inputsThrough(uint32_t lastTick) const
{
    std::vector<InputEvent> out;
    for (const InputEvent &e : inputs)
        if (e.tick <= lastTick)
            out.push_back(e);
    return out;
}

namespace {

// Runs ticks [first, last] on source, applying each input just before the tick it belongs to.
void runTicks(const std::vector<InputEvent> &inputs, uint32_t first, uint64_t last, TickSource &source,
              std::vector<TraceRow> *rows)
{
    auto next = std::lower_bound(inputs.begin(), inputs.end(), first,
                                 [](const InputEvent &e, uint32_t t) { return e.tick < t; });
    for (uint64_t k = first; k <= last;) {
        while (next != inputs.end() && next->tick == k) {
            source.setButton(next->button, next->down);
            ++next;
        }
        // Every tick up to the next input (or the end) in one go.
        const uint64_t until = next != inputs.end() && next->tick <= last ? next->tick : last + 1;
        source.tickMany(static_cast<uint32_t>(until - k), rows);
        k = until;
    }
}

} // namespace

std::vector<TraceRow> replayThrough(const Recording &recording, uint32_t lastTick, TickSource &source)
{
    std::vector<TraceRow> rows;
    rows.reserve(static_cast<size_t>(lastTick) + 1);
    runTicks(recording.inputs, 0, lastTick, source, &rows);
    return rows;
}

ContinueResult continueFrom(const Recording &recording, uint32_t fromTick, TickSource &source,
                            const std::function<void()> &atSwitch, uint32_t extraTicks,
                            const std::vector<InputEvent> &newInputs, LaterInputs later)
{
    ContinueResult result;
    result.recording = recording;
    if (later == LaterInputs::Drop)
        result.recording.inputs = recording.inputsThrough(fromTick);
    for (const InputEvent &e : newInputs)
        if (e.tick > fromTick)   // the past cannot change
            result.recording.addInput(e.tick, e.button, e.down);
    result.rows = replayThrough(result.recording, fromTick, source);
    if (atSwitch)
        atSwitch();
    if (extraTicks > 0)
        runTicks(result.recording.inputs, fromTick + 1, uint64_t{fromTick} + extraTicks, source, &result.rows);
    return result;
}

} // namespace ks::sim::debug
