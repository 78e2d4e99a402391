// DebugSession: the timeline, breakpoint checks per tick, and deterministic rewind.
#include "ks/sim/debug/session.h"

namespace ks::sim::debug {

DebugSession::DebugSession(Recording recording, SourceFactory factory, ExprOptions options)
    : m_recording(std::move(recording)), m_factory(std::move(factory)), m_breakpoints(std::move(options))
{
    m_source = m_factory(m_recording);
}

void DebugSession::setButton(int button, bool down)
{
    m_recording.addInput(nextTick(), button, down);
}

std::vector<BreakHit> DebugSession::tickOnce()
{
    const uint32_t k = nextTick();
    for (const InputEvent &e : m_recording.inputs)
        if (e.tick == k)
            m_source->setButton(e.button, e.down);
    m_rows.push_back(m_source->tick());
    m_previousValues.swap(m_values);
    m_source->readVariables(&m_values);
    TickContext context;
    context.variables = m_values;
    context.previousVariables = m_previousValues;
    const TraceRow *prev = m_rows.size() > 1 ? &m_rows[m_rows.size() - 2] : nullptr;
    return m_breakpoints.check(prev, m_rows.back(), context);
}

std::vector<BreakHit> DebugSession::run(uint32_t maxTicks)
{
    for (uint32_t n = 0; n < maxTicks; ++n) {
        auto hits = tickOnce();
        if (!hits.empty())
            return hits;
    }
    return {};
}

std::vector<BreakHit> DebugSession::step() { return tickOnce(); }

bool DebugSession::rewindTo(uint32_t tick, const std::function<void(TickSource &)> &atSwitch,
                            LaterInputs later)
{
    if (tick >= nextTick())
        return false;
    if (later == LaterInputs::Drop)
        m_recording.inputs = m_recording.inputsThrough(tick);
    m_source = m_factory(m_recording);
    m_rows = replayThrough(m_recording, tick, *m_source);
    m_previousValues.clear();
    m_values.clear();
    m_source->readVariables(&m_values);
    if (atSwitch)
        atSwitch(*m_source);
    return true;
}

} // namespace ks::sim::debug
