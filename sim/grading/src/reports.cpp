// reports.cpp - formats GradeReports: the human table, JUnit XML, Gradescope results.json, JSON, CSV.
#include "ks/sim/grading/reports.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "ks/sim/json.h"
#include "monitor_support.h"

namespace ks::sim {
namespace {

using grading::num;

std::string poseText(const Pose &p)
{
    return "(" + num(p.x_m, 2) + " m, " + num(p.y_m, 2) + " m, " + num(grading::toDeg(p.yaw_rad), 0) + " deg)";
}

/** "obstacle-front, seed 2, t = 12.34 s, pose (...), state DRIVE (4)". */
std::string momentText(const GradeReport &report, const FailureRef &f)
{
    std::string s = f.scenario + ", seed " + std::to_string(f.seed) + ", " + grading::formatTime(f.evidence.t_s) +
                    ", pose " + poseText(f.evidence.pose);
    if (f.evidence.state >= 0)
        s += ", state " + report.stateLabel(f.evidence.state);
    return s;
}

struct Cell {
    int counted = 0, passed = 0, failed = 0;
};

Cell cellOf(const GradeReport &report, const std::string &scenario, const std::string &id)
{
    Cell c;
    for (const RunRecord *run : report.runsOf(scenario)) {
        for (const auto &r : run->results) {
            if (r.id != id)
                continue;
            ++c.counted;
            c.passed += r.verdict == Verdict::Pass;
            c.failed += r.verdict == Verdict::Fail;
        }
    }
    return c;
}

std::string pad(std::string s, size_t width)
{
    if (s.size() < width)
        s.append(width - s.size(), ' ');
    return s;
}

std::string titleOf(const std::string &id)
{
    const MonitorInfo *m = findMonitor(id);
    return m ? m->title : id;
}

/** Output text of a requirement for autograders: the hint and the moment, or why it passed. */
std::string requirementOutput(const GradeReport &report, const RequirementSummary &r)
{
    if (!report.compiled)
        return "not graded: the controller did not compile";
    if (r.verdict == Verdict::Fail && r.firstFailure) {
        const auto &f = *r.firstFailure;
        return f.evidence.hint + "\nfirst failing moment: " + momentText(report, f) + "\n" + f.evidence.detail +
               "\nfailed in " + std::to_string(r.failed) + " of " + std::to_string(r.passed + r.failed) +
               " runs that exercised it\nreproduce: " + reproduceCommand(report, f.scenario, f.seed);
    }
    if (r.verdict == Verdict::NotExercised)
        return "not exercised: no run got into the situation this requirement is about "
               "(e.g. the robot never reached the obstacle, edge or hole)";
    return "passed in all " + std::to_string(r.passed) + " runs that exercised it";
}

std::string failureSummaryOf(const GradeReport &report, const std::string &scenario, const std::string &id)
{
    std::string out;
    for (const RunRecord *run : report.runsOf(scenario)) {
        for (const auto &r : run->results) {
            if (r.id != id || r.verdict != Verdict::Fail || !r.failure)
                continue;
            out += "seed " + std::to_string(run->seed) + ": " + grading::formatTime(r.failure->t_s) + ", pose " +
                   poseText(r.failure->pose) +
                   (r.failure->state >= 0 ? ", state " + report.stateLabel(r.failure->state) : std::string()) +
                   ": " + r.failure->detail + "\n    reproduce: " + reproduceCommand(report, scenario, run->seed) +
                   "\n";
        }
    }
    return out;
}

std::string csvField(const std::string &s)
{
    if (s.find_first_of(",\"\n\r") == std::string::npos)
        return s;
    std::string out = "\"";
    for (char c : s)
        out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
}

std::string firstDiagnostic(const GradeReport &r)
{
    for (const auto &d : r.diagnostics) {
        if (d.severity == Severity::Error)
            return d.format();
    }
    return r.diagnostics.empty() ? std::string() : r.diagnostics.front().format();
}

} // namespace

std::string xmlEscape(const std::string &text)
{
    std::string out;
    out.reserve(text.size());
    for (unsigned char c : text) {
        switch (c) {
        case '&': out += "&amp;"; break;
        case '<': out += "&lt;"; break;
        case '>': out += "&gt;"; break;
        case '"': out += "&quot;"; break;
        case '\'': out += "&apos;"; break;
        case '\n': case '\t': case '\r': out += char(c); break;
        default:
            // XML 1.0 forbids other control characters even as references: replace them.
            out += c < 0x20 ? '?' : char(c);
        }
    }
    return out;
}

std::string formatSummary(const GradeReport &report)
{
    std::ostringstream out;
    out << "Grading " << (report.sourcePath.empty() ? report.submission : report.sourcePath)
        << " against suite '" << report.suiteName << "'\n";
    if (!report.compiled) {
        out << "\nThe controller did not compile:\n";
        for (const auto &d : report.diagnostics)
            out << "  " << d.format() << "\n";
        out << "\nScore: 0 / " << num(report.maxScore, 1) << "\n";
        return out.str();
    }
    size_t runs = report.runs.size();
    out << report.scenarios.size() << " scenarios, " << runs << " runs\n\n";
    for (size_t i = 0; i < report.scenarios.size(); ++i)
        out << "  S" << (i + 1) << " " << report.scenarios[i].name << " (" << report.scenarios[i].seeds
            << " seeds)\n";
    out << "\n" << pad("requirement", 32);
    for (size_t i = 0; i < report.scenarios.size(); ++i)
        out << pad("S" + std::to_string(i + 1), 7);
    out << pad("verdict", 15) << "points\n";
    for (const auto &r : report.requirements) {
        out << pad(r.id + " " + r.title, 32).substr(0, 32);
        for (const auto &sc : report.scenarios) {
            Cell c = cellOf(report, sc.name, r.id);
            std::string cell;
            if (c.counted == 0)
                cell = "";
            else if (c.failed)
                cell = "F" + std::to_string(c.failed) + "/" + std::to_string(c.counted);
            else if (c.passed)
                cell = "ok";
            else
                cell = "-";
            out << pad(cell, 7);
        }
        out << pad(verdictName(r.verdict), 15) << num(r.points, 1) << "/" << num(r.maxPoints, 1) << "\n";
    }
    out << "\n(ok = passed in every seed that exercised it, Fn/m = failed in n of m seeds,"
           " - = not exercised, blank = not counted)\n";
    bool header = false;
    for (const auto &r : report.requirements) {
        if (r.verdict != Verdict::Fail || !r.firstFailure)
            continue;
        if (!header)
            out << "\nFailures (first failing moment):\n";
        header = true;
        out << "  " << r.id << " " << r.title << ": " << momentText(report, *r.firstFailure) << "\n"
            << "      " << r.firstFailure->evidence.detail << "\n"
            << "      hint: " << r.firstFailure->evidence.hint << "\n"
            << "      reproduce: " << reproduceCommand(report, r.firstFailure->scenario, r.firstFailure->seed) << "\n";
    }
    header = false;
    for (const auto &r : report.requirements) {
        if (r.verdict != Verdict::NotExercised)
            continue;
        if (!header)
            out << "\nNot exercised in any run (no points):\n";
        header = true;
        out << "  " << r.id << " " << r.title << "\n";
    }
    header = false;
    for (const auto &run : report.runs) {
        if (run.end == RunEnd::Completed)
            continue;
        if (!header)
            out << "\nRuns that ended early:\n";
        header = true;
        out << "  " << run.scenario << " seed " << run.seed << ": " << run.message << "\n";
    }
    out << "\nCoverage over the suite (" << report.runs.size() << " runs):\n"
        << coverageText(report.coverage, report.chart ? &*report.chart : nullptr, "  ");
    int passed = 0;
    for (const auto &r : report.requirements)
        passed += r.verdict == Verdict::Pass;
    out << "\nScore: " << num(report.score, 1) << " / " << num(report.maxScore, 1) << "  (" << passed << " of "
        << report.requirements.size() << " checks passed; wall " << num(report.wall_s, 2) << " s)\n";
    return out.str();
}

namespace {

/** A scenario's coverage (its runs merged) and the suite's, as JUnit <properties>. */
std::string coverageProperties(const GradeReport &rep, const std::vector<const RunRecord *> &runs)
{
    if (rep.stateNames.empty())
        return {};
    Coverage c;
    c.stateNames = rep.stateNames;
    c.initialState = rep.initialState;
    for (const RunRecord *run : runs)
        c.merge(run->coverage);
    auto property = [](const std::string &name, const std::string &value) {
        return "      <property name=\"" + name + "\" value=\"" + xmlEscape(value) + "\"/>\n";
    };
    std::string out = "    <properties>\n" + property("states_entered", std::to_string(c.statesEntered())) +
                      property("states_declared", std::to_string(c.statesDeclared())) +
                      property("suite_states_entered", std::to_string(rep.coverage.statesEntered()));
    std::string never;
    for (const auto &n : rep.coverage.neverEntered())
        never += (never.empty() ? "" : " ") + n;
    out += property("suite_states_never_entered", never);
    if (rep.chart) {
        out += property("transitions_taken", std::to_string(transitionCoverage(c, *rep.chart).takenCount())) +
               property("transitions_total", std::to_string(rep.chart->transitions.size())) +
               property("suite_transitions_taken", std::to_string(transitionCoverage(rep.coverage, *rep.chart).takenCount()));
    }
    return out + "    </properties>\n";
}

} // namespace

std::string toJUnitXml(const std::vector<GradeReport> &reports)
{
    std::ostringstream body;
    int tests = 0, failures = 0, errors = 0, skipped = 0;
    double time = 0.0;
    for (const auto &rep : reports) {
        time += rep.wall_s;
        if (!rep.compiled) {
            ++tests;
            ++errors;
            body << "  <testsuite name=\"" << xmlEscape(rep.submission + ".compile") << "\" tests=\"1\" failures=\"0\""
                 << " errors=\"1\" skipped=\"0\" time=\"" << num(rep.compile_s, 3) << "\">\n"
                 << "    <testcase name=\"compile\" classname=\"" << xmlEscape(rep.suiteName + ".compile")
                 << "\" time=\"" << num(rep.compile_s, 3) << "\">\n"
                 << "      <error message=\"" << xmlEscape(firstDiagnostic(rep)) << "\" type=\"compile\">"
                 << xmlEscape(rep.compilerOutput) << "</error>\n"
                 << "    </testcase>\n  </testsuite>\n";
            continue;
        }
        for (const auto &sc : rep.scenarios) {
            std::ostringstream cases;
            int t = 0, f = 0, e = 0, s = 0;
            double st = 0.0;
            const auto runs = rep.runsOf(sc.name);
            bool workerError = false;
            std::string workerMessage;
            for (const RunRecord *run : runs) {
                st += run->wall_s;
                if (run->end == RunEnd::WorkerError) {
                    workerError = true;
                    workerMessage = run->message;
                }
            }
            for (const auto &id : sc.monitors) {
                ++t;
                Cell c = cellOf(rep, sc.name, id);
                cases << "    <testcase name=\"" << xmlEscape(id + " " + titleOf(id)) << "\" classname=\""
                      << xmlEscape(rep.suiteName + "." + sc.name) << "\" time=\""
                      << num(runs.empty() ? 0.0 : st / double(sc.monitors.size()), 3) << "\"";
                if (workerError) {
                    ++e;
                    cases << ">\n      <error message=\"" << xmlEscape(workerMessage) << "\" type=\"worker\"/>\n"
                          << "    </testcase>\n";
                } else if (c.failed) {
                    ++f;
                    const std::string detail = failureSummaryOf(rep, sc.name, id);
                    std::string hint;
                    for (const RunRecord *run : runs)
                        for (const auto &r : run->results)
                            if (r.id == id && r.failure && hint.empty())
                                hint = r.failure->hint;
                    cases << ">\n      <failure message=\"" << xmlEscape(hint + " (failed in " + std::to_string(c.failed) +
                                                                     " of " + std::to_string(c.counted) + " seeds)")
                          << "\" type=\"" << xmlEscape(id) << "\">" << xmlEscape(detail) << "</failure>\n"
                          << "    </testcase>\n";
                } else if (!c.passed) {
                    ++s;
                    cases << ">\n      <skipped message=\"not exercised in this scenario\"/>\n    </testcase>\n";
                } else {
                    cases << "/>\n";
                }
            }
            tests += t;
            failures += f;
            errors += e;
            skipped += s;
            body << "  <testsuite name=\"" << xmlEscape(rep.submission + "." + sc.name) << "\" tests=\"" << t
                 << "\" failures=\"" << f << "\" errors=\"" << e << "\" skipped=\"" << s << "\" time=\""
                 << num(st, 3) << "\">\n"
                 << coverageProperties(rep, runs) << cases.str() << "  </testsuite>\n";
        }
    }
    std::ostringstream out;
    out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
        << "<testsuites name=\"" << xmlEscape("kobuki-studio grade " + (reports.empty() ? std::string() : reports[0].suiteName))
        << "\" tests=\"" << tests << "\" failures=\"" << failures << "\" errors=\"" << errors << "\" skipped=\""
        << skipped << "\" time=\"" << num(time, 3) << "\">\n"
        << body.str() << "</testsuites>\n";
    return out.str();
}

std::string toGradescopeJson(const GradeReport &report)
{
    std::ostringstream out;
    std::string overall;
    if (!report.compiled) {
        overall = "The controller did not compile:\n";
        for (const auto &d : report.diagnostics)
            overall += d.format() + "\n";
    } else {
        int passed = 0;
        for (const auto &r : report.requirements)
            passed += r.verdict == Verdict::Pass;
        overall = std::to_string(passed) + " of " + std::to_string(report.requirements.size()) +
                  " requirements passed in suite '" + report.suiteName + "' (" +
                  std::to_string(report.runs.size()) + " simulated runs).\nCoverage over the suite:\n" +
                  coverageText(report.coverage, report.chart ? &*report.chart : nullptr, "  ");
    }
    out << "{\n  \"score\": " << json::formatNumber(report.score) << ",\n"
        << "  \"execution_time\": " << json::formatNumber(std::max(0.0, report.wall_s)) << ",\n"
        << "  \"output\": " << json::quote(overall) << ",\n"
        << "  \"visibility\": \"visible\",\n"
        << "  \"stdout_visibility\": \"hidden\",\n"
        << "  \"tests\": [";
    bool first = true;
    for (const auto &r : report.requirements) {
        out << (first ? "\n" : ",\n");
        first = false;
        const bool pass = report.compiled && r.verdict == Verdict::Pass;
        out << "    {\"name\": " << json::quote(r.id + " " + r.title) << ", \"number\": " << json::quote(r.id)
            << ", \"score\": " << json::formatNumber(r.points) << ", \"max_score\": "
            << json::formatNumber(r.maxPoints) << ", \"status\": \"" << (pass ? "passed" : "failed")
            << "\", \"output\": " << json::quote(requirementOutput(report, r))
            << ", \"visibility\": \"visible\"}";
    }
    out << "\n  ]\n}\n";
    return out.str();
}

namespace {
std::string evidenceJson(const Evidence &e)
{
    std::ostringstream s;
    s << "{\"t_s\": " << json::formatNumber(e.t_s) << ", \"x_m\": " << json::formatNumber(e.pose.x_m)
      << ", \"y_m\": " << json::formatNumber(e.pose.y_m) << ", \"yaw_deg\": "
      << json::formatNumber(grading::toDeg(e.pose.yaw_rad)) << ", \"state\": " << e.state
      << ", \"hint\": " << json::quote(e.hint) << ", \"detail\": " << json::quote(e.detail) << "}";
    return s.str();
}
} // namespace

std::string runResultsJson(const RunRecord &run)
{
    std::ostringstream out;
    out << "[";
    for (size_t k = 0; k < run.results.size(); ++k) {
        const auto &r = run.results[k];
        out << (k ? ", " : "") << "{\"id\": " << json::quote(r.id) << ", \"verdict\": "
            << json::quote(verdictName(r.verdict));
        if (r.failure)
            out << ", \"failure\": " << evidenceJson(*r.failure);
        if (!r.note.empty())
            out << ", \"note\": " << json::quote(r.note);
        out << "}";
    }
    out << "]";
    return out.str();
}

std::string toJson(const GradeReport &report)
{
    std::ostringstream out;
    const auto evidence = evidenceJson;
    out << "{\n  \"format\": 1,\n  \"submission\": " << json::quote(report.submission)
        << ",\n  \"source\": " << json::quote(report.sourcePath) << ",\n  \"suite\": " << json::quote(report.suiteName)
        << ",\n  \"compiled\": " << (report.compiled ? "true" : "false") << ",\n  \"diagnostics\": [";
    for (size_t i = 0; i < report.diagnostics.size(); ++i)
        out << (i ? ", " : "") << json::quote(report.diagnostics[i].format());
    out << "],\n  \"score\": " << json::formatNumber(report.score) << ",\n  \"max_score\": "
        << json::formatNumber(report.maxScore) << ",\n  \"all_passed\": " << (report.allPassed() ? "true" : "false")
        << ",\n  \"wall_s\": " << json::formatNumber(report.wall_s) << ",\n  \"requirements\": [";
    for (size_t i = 0; i < report.requirements.size(); ++i) {
        const auto &r = report.requirements[i];
        out << (i ? ",\n" : "\n") << "    {\"id\": " << json::quote(r.id) << ", \"title\": " << json::quote(r.title)
            << ", \"verdict\": " << json::quote(verdictName(r.verdict)) << ", \"passed\": " << r.passed
            << ", \"failed\": " << r.failed << ", \"not_exercised\": " << r.notExercised
            << ", \"points\": " << json::formatNumber(r.points) << ", \"max_points\": "
            << json::formatNumber(r.maxPoints);
        if (r.firstFailure)
            out << ", \"first_failure\": {\"scenario\": " << json::quote(r.firstFailure->scenario)
                << ", \"seed\": " << r.firstFailure->seed << ", \"evidence\": " << evidence(r.firstFailure->evidence)
                << "}";
        out << "}";
    }
    out << "\n  ],\n  \"runs\": [";
    for (size_t i = 0; i < report.runs.size(); ++i) {
        const auto &run = report.runs[i];
        const char *end = run.end == RunEnd::Completed             ? "completed"
                          : run.end == RunEnd::AbnormalTermination ? "abnormal termination"
                          : run.end == RunEnd::StoppedAtBreak      ? "stopped at break"
                                                                   : "worker error";
        out << (i ? ",\n" : "\n") << "    {\"scenario\": " << json::quote(run.scenario) << ", \"seed\": " << run.seed
            << ", \"end\": " << json::quote(end) << ", \"message\": " << json::quote(run.message)
            << ", \"end_time_s\": " << json::formatNumber(run.endTime_s) << ", \"ticks\": " << run.ticks
            << ", \"wall_s\": " << json::formatNumber(run.wall_s) << ", \"results\": " << runResultsJson(run)
            << ", \"coverage\": " << coverageJson(run.coverage, report.chart ? &*report.chart : nullptr);
        if (run.end != RunEnd::WorkerError)
            out << ", \"reproduce\": " << json::quote(reproduceCommand(report, run.scenario, run.seed));
        out << "}";
    }
    out << "\n  ],\n  \"coverage\": " << coverageJson(report.coverage, report.chart ? &*report.chart : nullptr)
        << "\n}\n";
    return out.str();
}

std::string toClassCsv(const std::vector<GradeReport> &reports, const SuiteDef &suite)
{
    const auto ids = suite.monitorIds();
    std::ostringstream out;
    out << "student,status,score,max_score";
    for (const auto &id : ids)
        out << "," << csvField(id);
    out << ",note\n";
    for (const auto &rep : reports) {
        std::string status = !rep.compiled ? (rep.sourcePath.empty() ? "missing" : "compile error")
                             : rep.allPassed() ? "passed"
                                               : "failed";
        double maxScore = 0.0;
        for (const auto &id : ids) {
            auto it = suite.points.find(id);
            maxScore += it == suite.points.end() ? 0.0 : it->second;
        }
        out << csvField(rep.submission) << "," << status << "," << num(rep.score, 2) << "," << num(maxScore, 2);
        for (const auto &id : ids) {
            auto it = std::find_if(rep.requirements.begin(), rep.requirements.end(),
                                   [&](const RequirementSummary &r) { return r.id == id; });
            out << "," << num(it == rep.requirements.end() ? 0.0 : it->points, 2);
        }
        std::string note;
        if (!rep.compiled)
            note = firstDiagnostic(rep);
        for (const auto &run : rep.runs) {
            if (run.end != RunEnd::Completed && note.empty())
                note = run.scenario + " seed " + std::to_string(run.seed) + ": " + run.message;
        }
        out << "," << csvField(note) << "\n";
    }
    return out.str();
}

bool writeTextFile(const std::string &path, const std::string &text, std::string *error)
{
    const std::string tmp = path + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out << text;
        out.flush();
        if (!out) {
            if (error)
                *error = "cannot write '" + path + "'";
            std::remove(tmp.c_str());
            return false;
        }
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        if (error)
            *error = "cannot write '" + path + "'";
        std::remove(tmp.c_str());
        return false;
    }
    return true;
}

} // namespace ks::sim
