// grade_report.cpp - what a grade is made of: monitors over one run, summaries per requirement, scores.
#include <algorithm>

#include "ks/sim/grading/grade.h"

namespace ks::sim {

bool GradeReport::allPassed() const
{
    if (!compiled || requirements.empty())
        return false;
    for (const auto &r : requirements) {
        if (r.verdict != Verdict::Pass)
            return false;
    }
    for (const auto &run : runs) {
        if (run.end == RunEnd::WorkerError)
            return false;
    }
    return true;
}

std::vector<const RunRecord *> GradeReport::runsOf(const std::string &scenario) const
{
    std::vector<const RunRecord *> out;
    for (const auto &r : runs) {
        if (r.scenario == scenario)
            out.push_back(&r);
    }
    return out;
}

RunRecord evaluateRun(const SuiteDef &suite, const ScenarioDef &scenario, const WorldDef &world,
                      uint64_t seed, const RunOutcome &outcome)
{
    RunRecord rec;
    rec.scenario = scenario.name;
    rec.seed = seed;
    rec.start = world.start;
    rec.end = outcome.end;
    rec.message = outcome.message;
    rec.ticks = outcome.rows.size();
    rec.endTime_s = outcome.rows.empty() ? outcome.endTime_s : outcome.rows.back().t_s;
    if (outcome.end == RunEnd::WorkerError) {
        for (const auto &id : scenario.monitors)
            rec.results.push_back(MonitorResult{id, Verdict::NotExercised, true, std::nullopt,
                                                "not judged: the worker failed (" + outcome.message + ")"});
        return rec;
    }
    MonitorContext ctx;
    ctx.world = &world;
    ctx.goal = scenario.goal ? scenario.goal : world.goal;
    ctx.controlPeriod_s = controlPeriod(scenario.profile);
    ctx.duration_s = scenario.duration_s;
    MonitorSet set;
    for (const auto &id : scenario.monitors) {
        std::string error;
        // Contract: suites are validated against the registry when loaded.
        set.add(id, suite.thresholdsFor(scenario, id), &error);
    }
    set.start(ctx);
    for (const auto &row : outcome.rows)
        set.observe(row);
    RunEndInfo end;
    end.t_s = rec.endTime_s;
    end.abnormal = outcome.end == RunEnd::AbnormalTermination;
    end.message = outcome.message;
    set.finish(end);
    rec.results = set.results();
    return rec;
}

void summarize(const SuiteDef &suite, GradeReport &report)
{
    report.coverage = Coverage{};
    report.coverage.stateNames = report.stateNames;
    report.coverage.initialState = report.initialState;
    for (const auto &run : report.runs)
        report.coverage.merge(run.coverage);
    report.requirements.clear();
    report.score = report.maxScore = 0.0;
    for (const auto &info : monitorRegistry()) {
        RequirementSummary sum;
        sum.id = info.id;
        sum.title = info.title;
        bool counted = false;
        for (const auto &sc : report.scenarios) {
            if (std::find(sc.monitors.begin(), sc.monitors.end(), info.id) != sc.monitors.end())
                counted = true;
        }
        if (!counted)
            continue;
        for (const auto &run : report.runs) {
            for (const auto &r : run.results) {
                if (r.id != info.id)
                    continue;
                if (r.verdict == Verdict::Pass) {
                    ++sum.passed;
                } else if (r.verdict == Verdict::Fail) {
                    ++sum.failed;
                    if (!sum.firstFailure)
                        sum.firstFailure = FailureRef{run.scenario, run.seed, *r.failure};
                } else {
                    ++sum.notExercised;
                }
            }
        }
        sum.verdict = sum.failed ? Verdict::Fail : sum.passed ? Verdict::Pass : Verdict::NotExercised;
        auto pit = suite.points.find(info.id);
        sum.maxPoints = pit == suite.points.end() ? 0.0 : pit->second;
        if (report.compiled && sum.passed + sum.failed > 0)
            sum.points = sum.maxPoints * double(sum.passed) / double(sum.passed + sum.failed);
        report.score += sum.points;
        report.maxScore += sum.maxPoints;
        report.requirements.push_back(std::move(sum));
    }
}

} // namespace ks::sim
