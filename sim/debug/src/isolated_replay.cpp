// Exact replay of a Recording on an isolated worker, and --break driving a worker in chunks.
#include "ks/sim/debug/isolated_replay.h"

#include <algorithm>
#include <chrono>
#include <thread>

namespace ks::sim::debug {
namespace {

double secondsSince(std::chrono::steady_clock::time_point t0)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

} // namespace

InputEvent inputAt(const InteractiveRun &run, int button, bool down)
{
    return InputEvent{static_cast<uint32_t>(run.ticksRequested()), button, down};
}

RunSpec replaySpec(const Recording &recording, const RunSpec &base)
{
    RunSpec spec = base;
    spec.worldPath = recording.world.sourcePath;
    spec.config = recording.config;
    spec.duration_s = 0.0;
    return spec;
}

ReplayResult replayIsolated(InteractiveRun &run, const Recording &recording, uint32_t lastTick,
                            double timeout_s)
{
    ReplayResult result;
    std::string error;
    if (!run.start(&error)) {
        result.error = "cannot start the worker: " + error;
        return result;
    }
    const uint64_t wanted = uint64_t(lastTick) + 1;
    auto collect = [&](std::vector<TraceRow> rows, std::vector<RowVariables> &values) {
        result.rows.insert(result.rows.end(), rows.begin(), rows.end());
        result.values.insert(result.values.end(), values.begin(), values.end());
    };
    std::vector<RowVariables> values;
    // Each input applies just before the tick it names: ask for the ticks before it, then set it.
    // (Commands reach the worker in order, so no waiting is needed between them.)
    for (const InputEvent &e : recording.inputs) {
        if (e.tick > lastTick)
            break;
        const uint64_t before = run.ticksRequested();
        if (e.tick > before)
            collect(run.advance(uint32_t(e.tick - before), &values), values);
        run.setButton(e.button, e.down);
    }
    if (run.ticksRequested() < wanted)
        collect(run.advance(uint32_t(wanted - run.ticksRequested()), &values), values);
    const auto t0 = std::chrono::steady_clock::now();
    while (result.rows.size() < wanted) {
        collect(run.poll(&values), values);
        if (result.rows.size() >= wanted)
            break;
        if (run.ended()) {
            collect(run.poll(&values), values);
            if (result.rows.size() >= wanted)
                break;
            result.error = "the run ended at tick " + std::to_string(result.rows.size()) +
                           " before the replay reached tick " + std::to_string(lastTick) + ": " +
                           run.outcome().message;
            return result;
        }
        if (secondsSince(t0) > timeout_s) {
            result.error = "the replay did not reach tick " + std::to_string(lastTick) + " within " +
                           std::to_string(int(timeout_s)) + " s";
            return result;
        }
        std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    result.ok = true;
    return result;
}

IsolatedBreak runIsolatedUntilBreak(const ControllerBuild &build, const RunSpec &spec,
                                    const Expr &condition, uint32_t chunkTicks)
{
    IsolatedBreak out;
    InteractiveRun run(build, spec);
    std::string error;
    if (!run.start(&error)) {
        out.outcome.end = RunEnd::WorkerError;
        out.outcome.message = error;
        return out;
    }
    chunkTicks = std::max<uint32_t>(chunkTicks, 1);
    std::vector<RowVariables> values;   // parallel to out.rows
    auto take = [&](std::vector<TraceRow> rows, std::vector<RowVariables> &v) {
        out.rows.insert(out.rows.end(), rows.begin(), rows.end());
        v.resize(rows.size());
        values.insert(values.end(), v.begin(), v.end());
    };
    size_t scanned = 0;
    auto scan = [&] {
        for (; scanned < out.rows.size(); ++scanned) {
            ++out.stop.rowsSeen;
            out.stop.row = out.rows[scanned];
            const ExprResult r = condition.evaluate(ExprEnv(&out.stop.row, true, values[scanned]));
            if (!r.ok) {
                if (out.stop.faults.empty())
                    out.stop.faults = r.error + " (first at tick " + std::to_string(out.stop.row.tick) + ")";
            } else if (r.value.truthy()) {
                out.stop.hit = true;
                return true;
            }
        }
        return false;
    };
    std::vector<RowVariables> v;
    auto stopAtHit = [&] {
        run.stop();
        take(run.poll(&v), v);
        out.ticksSimulated = out.rows.size();
        out.rows.resize(scanned + 1);
        out.values = values[scanned];
        out.variableNames = run.variableNames();
        out.outcome = run.outcome();
        out.outcome.end = RunEnd::StoppedAtBreak;
    };
    for (;;) {
        // Scan what arrived before asking for more: at most two chunks are ever in flight past
        // the last row scanned, so the worker stops within two chunks of the hit.
        take(run.poll(&v), v);
        if (scan()) {
            stopAtHit();
            return out;
        }
        const bool ended = run.ended();
        if (ended) {
            take(run.poll(&v), v);
            if (scan()) {
                stopAtHit();
                return out;
            }
            out.ticksSimulated = out.rows.size();
            out.outcome = run.outcome();
            out.variableNames = run.variableNames();
            if (!values.empty())
                out.values = values.back();
            return out;
        }
        if (run.pendingTicks() < chunkTicks)
            take(run.advance(chunkTicks, &v), v);   // scanned at the top of the loop
        else
            std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
}

} // namespace ks::sim::debug
