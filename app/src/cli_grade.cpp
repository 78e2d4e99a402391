// cli_grade.cpp - 'kobuki-studio grade': one controller or a folder of submissions against a suite.
#include "cli.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <mutex>

#include <unistd.h>

#include "cli_args.h"
#include "cli_controller.h"
#include "ks/sim/grading/grade.h"
#include "ks/sim/grading/portability.h"
#include "ks/sim/grading/reports.h"
#include "ks/sim/grading/suite.h"

namespace fs = std::filesystem;

namespace ks::app {
namespace {

bool writeReport(const std::optional<std::string> &path, const std::string &text, const char *what)
{
    if (!path)
        return true;
    std::string error;
    if (!ks::sim::writeTextFile(*path, text, &error)) {
        std::cerr << "kobuki-studio grade: " << error << " (" << what << ")\n";
        return false;
    }
    return true;
}

std::string batchJson(const std::vector<ks::sim::GradeReport> &reports)
{
    std::string out = "[\n";
    for (size_t i = 0; i < reports.size(); ++i)
        out += (i ? ",\n" : "") + ks::sim::toJson(reports[i]);
    return out + "]\n";
}

/** "1 min 20 s", "45 s": a rough remaining time for the progress line. */
std::string roughDuration(double s)
{
    const long secs = static_cast<long>(s + 0.5);
    if (secs >= 60)
        return std::to_string(secs / 60) + " min " + std::to_string(secs % 60) + " s";
    return std::to_string(secs) + " s";
}

/**
 * Progress of a batch: each finished submission prints one line "[n/N] name: score" (a log, a CI
 * job, a pipe); on a terminal a status line below it also says what is still being graded and
 * about how long the rest takes, rewritten in place.
 */
class BatchProgress {
public:
    BatchProgress(const std::vector<ks::sim::Submission> &subs)
        : m_subs(subs), m_done(subs.size(), false), m_start(std::chrono::steady_clock::now()),
          m_tty(isatty(STDERR_FILENO) == 1 && isatty(STDOUT_FILENO) == 1)
    {
        if (m_tty)
            status();
    }
    ~BatchProgress()
    {
        if (m_tty)
            std::fputs("\r\033[K", stderr);
    }
    /** Before the submission's lines: clears the status line; returns the "[n/N] " prefix. */
    std::string begin(const std::string &name)
    {
        ++m_finished;
        for (size_t i = 0; i < m_subs.size(); ++i) {
            if (!m_done[i] && m_subs[i].name == name) {
                m_done[i] = true;
                break;
            }
        }
        if (m_tty)
            std::fputs("\r\033[K", stderr);
        return "[" + std::to_string(m_finished) + "/" + std::to_string(m_subs.size()) + "] ";
    }
    /** After the submission's lines: the status line again (terminal only). */
    void end()
    {
        std::cout.flush();
        if (m_tty)
            status();
    }

private:
    void status()
    {
        std::string line = "grading " + std::to_string(m_finished) + " of " + std::to_string(m_subs.size()) + " done";
        for (size_t i = 0; i < m_subs.size(); ++i) {
            if (!m_done[i]) {
                line += ", now " + m_subs[i].name;
                break;
            }
        }
        if (m_finished > 0 && m_finished < m_subs.size()) {
            const double elapsed =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
            line += ", about " + roughDuration(elapsed / double(m_finished) * double(m_subs.size() - m_finished)) + " left";
        }
        std::fprintf(stderr, "%s", line.c_str());
        std::fflush(stderr);
    }

    const std::vector<ks::sim::Submission> &m_subs;
    std::vector<bool> m_done;
    size_t m_finished = 0;
    std::chrono::steady_clock::time_point m_start;
    bool m_tty;
};

} // namespace

int cmdGrade(const Args &args)
{
    ArgParser p("grade");
    p.description(
        "Grades a controller against a requirement suite: compiles it once, runs every scenario x seed\n"
        "in an isolated worker (in parallel), checks each requirement with its monitor and prints a\n"
        "requirement x scenario table with the first failing moment and a hint for each failure.\n"
        "Given a folder (or several), grades every submission in it - each sub-folder holds one\n"
        "student's .c plus any .h/.c beside it - and writes a class CSV; a broken submission\n"
        "never stops the batch.\n"
        "\n"
        "Student code is compiled and run confined (docs/sandbox.md): a submission that includes a\n"
        "file outside its folder does not compile (the report names file:line, never the file's\n"
        "contents); one that opens files or sockets or starts processes fails R4c.\n"
        "\n"
        "--profiles robot,cybersim grades one controller in both profiles (the robot's odometry:\n"
        "netDistance travelled, netAngle wrapped to [-180, 180); CyberSim's: signed, cumulative) and\n"
        "lists each requirement that passes in one and fails in the other, where the two runs first\n"
        "diverge, and source lines that rely on one profile's odometry. Report files describe the\n"
        "first profile; the exit code is 1 when the profiles disagree.\n"
        "\n"
        "exit codes: 0 every requirement passed, 1 some requirement failed or was not exercised\n"
        "(batch: for some student), 2 bad input or usage (a single controller that does not compile).");
    p.positional("CONTROLLER.c|SUBMISSIONS_DIR...", "the controller (.c or statechart .scxml) to grade, or folders of submissions", 1, -1);
    p.value("--suite", "NAME|FILE", "suite to grade against (default: navigation; see 'kobuki-studio list suites')");
    p.value("--seeds", "N", "runs per scenario, overriding the suite's seed counts");
    p.value("--jobs", "N", "parallel worker runs (default: the number of cores)");
    p.value("--scenario", "NAME", "grade only this scenario", true);
    p.value("--junit", "FILE", "write JUnit XML (one testcase per scenario x requirement)");
    p.value("--gradescope", "FILE", "write Gradescope results.json (one test per requirement)");
    p.value("--json", "FILE", "write every run and verdict as JSON");
    p.value("--csv", "FILE", "batch: write the class CSV (one row per student, one column per requirement)");
    p.value("--memory-mib", "N", "memory each run's controller may allocate, MiB (default: 1024; 0 = no limit)");
    p.flag("--quiet", "print only the score line (batch: one line per student)");
    p.value("--profiles", "A,B", "portability check: grade in both profiles (robot,cybersim) and compare");
    if (!p.parse(args)) {
        std::cerr << "kobuki-studio grade: " << p.error() << "\n";
        return kExitUsage;
    }
    if (p.helpRequested()) {
        std::cout << p.help();
        return kExitOk;
    }
    long long seeds = 0, jobs = 0, memoryMiB = 1024;
    if (!p.getInt("--seeds", seeds) || !p.getInt("--jobs", jobs) || !p.getInt("--memory-mib", memoryMiB)) {
        std::cerr << "kobuki-studio grade: " << p.error() << "\n";
        return kExitUsage;
    }
    if (seeds < 0 || seeds > 100 || jobs < 0 || jobs > 256) {
        std::cerr << "kobuki-studio grade: --seeds must be 1..100 and --jobs 1..256\n";
        return kExitUsage;
    }
    if (memoryMiB < 0 || memoryMiB > 1024 * 1024) {
        std::cerr << "kobuki-studio grade: --memory-mib must be 0 (no limit) .. 1048576\n";
        return kExitUsage;
    }
    ks::sim::Diagnostics diags;
    auto suite = ks::sim::resolveSuite(p.get("--suite").value_or("navigation"), diags);
    if (!suite) {
        for (const auto &d : diags)
            std::cerr << d.format() << "\n";
        return kExitUsage;
    }
    ks::sim::GradeOptions opts;
    opts.seeds = int(seeds);
    opts.jobs = int(jobs);
    opts.memoryLimit_MiB = int(memoryMiB);
    // --scenario narrows the suite itself, so scores, columns and reports describe what was graded.
    if (p.has("--scenario")) {
        std::vector<ks::sim::ScenarioDef> kept;
        for (const auto &name : p.all("--scenario")) {
            auto it = std::find_if(suite->scenarios.begin(), suite->scenarios.end(),
                                   [&](const ks::sim::ScenarioDef &sc) { return sc.name == name; });
            if (it == suite->scenarios.end()) {
                std::cerr << "kobuki-studio grade: suite '" << suite->name << "' has no scenario '" << name
                          << "' (it has:";
                for (const auto &sc : suite->scenarios)
                    std::cerr << " " << sc.name;
                std::cerr << ")\n";
                return kExitUsage;
            }
            kept.push_back(*it);
        }
        suite->scenarios = kept;
    }
    const bool quiet = p.has("--quiet");

    std::error_code ec;
    const auto &inputs = p.positionals();
    const bool batch = inputs.size() > 1 || fs::is_directory(inputs[0], ec);
    if (!batch) {
        if (!fs::is_regular_file(inputs[0], ec)) {
            std::cerr << "kobuki-studio grade: no such file '" << inputs[0] << "'\n";
            return kExitUsage;
        }
        if (p.has("--csv")) {
            std::cerr << "kobuki-studio grade: --csv needs a folder of submissions\n";
            return kExitUsage;
        }
        // A statechart is generated first (robot control period for its timers), then graded.
        ControllerSource prepared;
        std::string chartError;
        if (!prepared.prepare(inputs[0], KS_PROFILE_ROBOT, &chartError)) {
            std::cerr << chartError << '\n';
            return kExitUsage;
        }
        const std::string &source = prepared.cPath();
        if (auto profiles = p.get("--profiles")) {
            const size_t comma = profiles->find(',');
            auto parse = [](const std::string &name, KsProfile &out) {
                if (name == "robot")
                    out = KS_PROFILE_ROBOT;
                else if (name == "cybersim")
                    out = KS_PROFILE_CYBERSIM;
                else
                    return false;
                return true;
            };
            KsProfile a = KS_PROFILE_ROBOT, b = KS_PROFILE_CYBERSIM;
            if (comma == std::string::npos || !parse(profiles->substr(0, comma), a) ||
                !parse(profiles->substr(comma + 1), b) || a == b) {
                std::cerr << "kobuki-studio grade: --profiles '" << *profiles
                          << "': expected two different profiles, e.g. robot,cybersim\n";
                return kExitUsage;
            }
            ks::sim::ControllerBuild build = ks::sim::buildController(source, opts.build);
            ks::sim::PortabilityReport port = ks::sim::compareProfiles(build, *suite, a, b, opts);
            ks::sim::discardBuild(build);
            ks::sim::GradeReport &report = port.firstReport;
            if (!quiet)
                std::cout << ks::sim::formatSummary(report) << "\n";
            std::cout << ks::sim::formatPortability(port);
            bool ok = writeReport(p.get("--junit"), ks::sim::toJUnitXml({report}), "--junit");
            ok = writeReport(p.get("--gradescope"), ks::sim::toGradescopeJson(report), "--gradescope") && ok;
            ok = writeReport(p.get("--json"), ks::sim::toJson(report), "--json") && ok;
            if (!ok || !report.compiled)
                return kExitUsage;
            return report.allPassed() && port.differences.empty() ? kExitOk : kExitFailed;
        }
        ks::sim::GradeReport report = ks::sim::gradeSource(source, *suite, opts);
        if (source != inputs[0])
            report.submission = fs::path(inputs[0]).stem().string();
        if (quiet)
            std::cout << report.submission << ": " << report.score << " / " << report.maxScore << "\n";
        else
            std::cout << ks::sim::formatSummary(report);
        bool ok = writeReport(p.get("--junit"), ks::sim::toJUnitXml({report}), "--junit");
        ok = writeReport(p.get("--gradescope"), ks::sim::toGradescopeJson(report), "--gradescope") && ok;
        ok = writeReport(p.get("--json"), ks::sim::toJson(report), "--json") && ok;
        if (!ok || !report.compiled)
            return kExitUsage;
        return report.allPassed() ? kExitOk : kExitFailed;
    }

    if (p.has("--profiles")) {
        std::cerr << "kobuki-studio grade: --profiles checks one controller, not a folder\n";
        return kExitUsage;
    }
    if (p.has("--gradescope")) {
        std::cerr << "kobuki-studio grade: --gradescope grades one controller, not a folder\n";
        return kExitUsage;
    }
    std::vector<ks::sim::Submission> subs;
    for (const auto &dir : inputs) {
        if (!fs::is_directory(dir, ec)) {
            std::cerr << "kobuki-studio grade: '" << dir << "' is not a folder of submissions\n";
            return kExitUsage;
        }
        for (auto &s : ks::sim::findSubmissions(dir))
            subs.push_back(std::move(s));
    }
    if (subs.empty()) {
        std::cerr << "kobuki-studio grade: no submissions found in " << inputs[0] << "\n";
        return kExitUsage;
    }
    std::mutex printMutex;
    BatchProgress progress(subs);
    auto reports = ks::sim::gradeBatch(subs, *suite, opts, [&](const ks::sim::GradeReport &r) {
        std::lock_guard<std::mutex> lock(printMutex);
        std::cout << progress.begin(r.submission) << r.submission << ": ";
        if (!r.compiled)
            std::cout << (r.sourcePath.empty() ? "no submission" : "does not compile") << " - "
                      << (r.diagnostics.empty() ? std::string() : r.diagnostics.front().format());
        else
            std::cout << r.score << " / " << r.maxScore << (r.allPassed() ? " (all passed)" : "");
        std::cout << "\n";
        if (!quiet && r.compiled && !r.allPassed()) {
            for (const auto &req : r.requirements) {
                if (req.verdict == ks::sim::Verdict::Fail && req.firstFailure)
                    std::cout << "    " << req.id << " " << req.title << ": " << req.firstFailure->scenario
                              << " seed " << req.firstFailure->seed << " at t = " << req.firstFailure->evidence.t_s
                              << " s - " << req.firstFailure->evidence.hint << "\n";
                else if (req.verdict == ks::sim::Verdict::NotExercised)
                    std::cout << "    " << req.id << " " << req.title << ": not exercised\n";
            }
        }
        progress.end();
    });
    bool ok = writeReport(p.get("--csv"), ks::sim::toClassCsv(reports, *suite), "--csv");
    ok = writeReport(p.get("--junit"), ks::sim::toJUnitXml(reports), "--junit") && ok;
    ok = writeReport(p.get("--json"), batchJson(reports), "--json") && ok;
    if (!ok)
        return kExitUsage;
    for (const auto &r : reports) {
        if (!r.allPassed())
            return kExitFailed;
    }
    return kExitOk;
}

} // namespace ks::app
