// WorkerSource: DebugSession's ticks come from an InteractiveRun, one round trip per tick.
#include "ks/sim/debug/worker_source.h"

#include <chrono>
#include <thread>

namespace ks::sim::debug {

WorkerSource::WorkerSource(const ControllerBuild &build, const RunSpec &spec)
    : m_run(std::make_unique<InteractiveRun>(build, spec))
{
    if (!m_run->start(&m_error) && m_error.empty())
        m_error = "the simulator worker did not start";
}

WorkerSource::~WorkerSource() = default;

bool WorkerSource::ok() const
{
    return m_error.empty() && !m_run->ended();
}

std::string WorkerSource::error() const
{
    if (!m_error.empty())
        return m_error;
    return m_run->ended() ? m_run->outcome().message : std::string();
}

TraceRow WorkerSource::tick()
{
    auto failed = [&](const std::string &why) {
        if (m_error.empty())
            m_error = why;
        TraceRow row = m_last;
        row.events |= kEventFault;
        return row;
    };
    if (!m_error.empty())
        return failed(m_error);
    std::vector<RowVariables> values;
    std::vector<TraceRow> rows = m_run->advance(1, &values);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(m_tickTimeout_s);
    while (rows.empty()) {
        if (m_run->ended()) {
            rows = m_run->poll(&values);
            if (rows.empty())
                return failed(m_run->outcome().message);
            break;
        }
        if (std::chrono::steady_clock::now() > deadline)
            return failed("the worker did not produce a tick within 10 s");
        // Yield the core at once: on a 2-core machine the worker may need this one.
        std::this_thread::sleep_for(std::chrono::microseconds(20));
        rows = m_run->poll(&values);
    }
    m_last = rows.back();
    m_values = values.empty() ? RowVariables{} : values.back();
    return m_last;
}

void WorkerSource::tickMany(uint32_t n, std::vector<TraceRow> *rows)
{
    if (n == 0)
        return;
    if (!m_error.empty() || n == 1) {
        rows->push_back(tick());
        if (n > 1)
            tickMany(n - 1, rows);
        return;
    }
    std::vector<RowVariables> values;
    std::vector<TraceRow> got = m_run->advance(n, &values);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(m_tickTimeout_s);
    while (got.size() < n) {
        std::vector<RowVariables> v;
        std::vector<TraceRow> more = m_run->poll(&v);
        got.insert(got.end(), more.begin(), more.end());
        values.insert(values.end(), v.begin(), v.end());
        if (got.size() >= n)
            break;
        if (m_run->ended() || std::chrono::steady_clock::now() > deadline) {
            more = m_run->poll(&v);
            got.insert(got.end(), more.begin(), more.end());
            values.insert(values.end(), v.begin(), v.end());
            if (got.size() >= n)
                break;
            m_error = m_run->ended() ? m_run->outcome().message : "the worker did not produce the ticks within 10 s";
            if (!got.empty()) {
                m_last = got.back();
                m_values = values.empty() ? RowVariables{} : values.back();
            }
            rows->insert(rows->end(), got.begin(), got.end());
            for (size_t k = got.size(); k < n; ++k)
                rows->push_back(tick());   // fault rows (see tick())
            return;
        }
        std::this_thread::sleep_for(std::chrono::microseconds(50));
    }
    m_last = got.back();
    m_values = values.empty() ? RowVariables{} : values.back();
    rows->insert(rows->end(), got.begin(), got.end());
}

void WorkerSource::setButton(int button, bool down)
{
    m_run->setButton(button, down);
}

void WorkerSource::readVariables(std::vector<double> *values)
{
    *values = m_values;
}

bool WorkerSource::swapController(const ControllerBuild &newBuild, std::string *report)
{
    return m_run->swapController(newBuild, report);
}

} // namespace ks::sim::debug
