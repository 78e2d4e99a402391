// grade.cpp - the grading engine: scenario worlds per seed, a pool of isolated runs, monitors, scores.
#include "ks/sim/grading/grade.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "ks/sim/debug/state_probe.h"
#include "monitor_support.h"

namespace fs = std::filesystem;

namespace ks::sim {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0)
{
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

int resolveJobs(int jobs)
{
    if (jobs > 0)
        return jobs;
    const unsigned hw = std::thread::hardware_concurrency();
    return hw ? int(hw) : 2;
}

/** Calls fn(i) for i in [0, n) on `jobs` threads. */
void parallelFor(size_t n, int jobs, const std::function<void(size_t)> &fn)
{
    std::atomic<size_t> next{0};
    auto worker = [&] {
        for (size_t i = next++; i < n; i = next++)
            fn(i);
    };
    const size_t threads = std::min<size_t>(size_t(std::max(1, jobs)), n);
    std::vector<std::thread> pool;
    for (size_t t = 1; t < threads; ++t)
        pool.emplace_back(worker);
    worker();
    for (auto &t : pool)
        t.join();
}

/** A fresh private directory under the system temp dir. */
std::string makeTempDir()
{
    std::string tmpl = (fs::temp_directory_path() / "ks-grade-XXXXXX").string();
    if (!mkdtemp(tmpl.data()))
        return {};
    return tmpl;
}

std::string safeName(const std::string &s)
{
    std::string out;
    for (char c : s)
        out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
    return out.empty() ? "x" : out;
}

/** One scenario x seed of one submission, ready to run. */
struct Job {
    GradeReport *report = nullptr;
    const ControllerBuild *build = nullptr;
    const SuiteDef *suite = nullptr;
    const ScenarioDef *scenario = nullptr;
    WorldDef world;             ///< with the jittered start applied
    uint64_t seed = 1;
    RunSpec spec;
    size_t slot = 0;            ///< index into report->runs
};

/** Writes the per-seed worlds and fills report->scenarios / runs slots; returns the jobs. */
std::vector<Job> prepareJobs(GradeReport &report, const ControllerBuild &build, const SuiteDef &suite,
                             const GradeOptions &options, const std::string &workDir)
{
    std::vector<Job> jobs;
    for (const auto &sc : suite.scenarios) {
        if (!options.onlyScenarios.empty() &&
            std::find(options.onlyScenarios.begin(), options.onlyScenarios.end(), sc.name) ==
                options.onlyScenarios.end())
            continue;
        ScenarioDef graded = sc;
        if (options.seeds > 0)
            graded.seeds = options.seeds;
        report.scenarios.push_back(graded);
    }
    for (const auto &sc : report.scenarios) {
        Diagnostics d;
        auto world = scenarioWorld(suite, sc, d);
        if (!world) {
            for (auto &x : d)
                report.diagnostics.push_back(x);
            continue;
        }
        for (int s = 1; s <= sc.seeds; ++s) {
            Job job;
            job.report = &report;
            job.build = &build;
            job.suite = &suite;
            job.scenario = &sc;
            job.seed = uint64_t(s);
            ScenarioRun run = scenarioRun(suite, sc, *world, job.seed);
            const std::string path =
                (fs::path(workDir) / (safeName(sc.name) + "-seed" + std::to_string(s) + ".json")).string();
            std::string error;
            if (!writeScenarioWorld(run, path, &error)) {
                report.diagnostics.push_back({Severity::Error, path, 0, 0, "", error,
                                              "check free space and permissions of the work directory"});
                continue;
            }
            job.world = std::move(run.world);
            job.spec = std::move(run.spec);
            job.spec.memoryLimit_MiB = options.memoryLimit_MiB;
            jobs.push_back(std::move(job));
        }
    }
    report.runs.resize(jobs.size());
    for (size_t i = 0; i < jobs.size(); ++i)
        jobs[i].slot = i;
    return jobs;
}

/** The suite as a command line names it: the bundled name, or the file. */
std::string suiteArgOf(const SuiteDef &suite)
{
    std::error_code ec;
    for (const auto &e : bundledSuites()) {
        if (e.name == suite.name && fs::equivalent(e.path, suite.sourcePath, ec))
            return suite.name;
    }
    return suite.sourcePath.empty() ? suite.name : suite.sourcePath;
}

/** Quotes a shell word when it needs it (POSIX single quotes). */
std::string shellWord(const std::string &s)
{
    const bool plain = !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || std::string("-_./=:+@%,").find(c) != std::string::npos;
    });
    if (plain)
        return s;
    std::string out = "'";
    for (char c : s)
        out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

/** The controller's state names, its initial state and, for generated chart C, the chart (coverage). */
void nameStates(GradeReport &report, const std::string &sourcePath)
{
    report.stateNames = debug::stateNamesOfFile(sourcePath);
    report.initialState = initialStateOf(sourcePath, report.stateNames);
    report.chart = chartModelOfGeneratedC(sourcePath, report.stateNames);
}

void executeJobs(std::vector<Job *> &jobs, int nJobs, const std::function<void(const RunRecord &)> &onRun)
{
    std::mutex mutex;
    parallelFor(jobs.size(), nJobs, [&](size_t i) {
        Job &job = *jobs[i];
        const auto t0 = Clock::now();
        RunOutcome outcome = runIsolated(*job.build, job.spec);
        RunRecord rec = evaluateRun(*job.suite, *job.scenario, job.world, job.seed, outcome);
        rec.wall_s = secondsSince(t0);
        // Read only here: the report's names are set before its jobs start.
        rec.coverage.stateNames = job.report->stateNames;
        rec.coverage.initialState = job.report->initialState;
        rec.coverage.add(outcome.rows);
        std::lock_guard<std::mutex> lock(mutex);
        job.report->runs[job.slot] = std::move(rec);
        if (onRun)
            onRun(job.report->runs[job.slot]);
    });
}

} // namespace

GradeReport gradeBuild(const ControllerBuild &build, const SuiteDef &suite, const GradeOptions &options)
{
    const auto t0 = Clock::now();
    GradeReport report;
    report.sourcePath = build.sourcePath;
    report.submission = fs::path(build.sourcePath).stem().string();
    report.suiteName = suite.name;
    report.suiteArg = suiteArgOf(suite);
    report.compiled = build.ok;
    report.diagnostics = build.diagnostics;
    report.compilerOutput = build.compilerOutput;
    report.compile_s = build.compileTime_s;
    // States are named in reports the way the debugger names them: from the state enum.
    nameStates(report, build.sourcePath);
    std::string workDir = options.workDir;
    const bool ownDir = workDir.empty();
    if (ownDir)
        workDir = makeTempDir();
    if (build.ok) {
        auto jobs = prepareJobs(report, build, suite, options, workDir);
        std::vector<Job *> ptrs;
        for (auto &j : jobs)
            ptrs.push_back(&j);
        executeJobs(ptrs, resolveJobs(options.jobs), options.onRun);
    } else {
        for (const auto &sc : suite.scenarios)
            report.scenarios.push_back(sc);
    }
    summarize(suite, report);
    if (ownDir && !workDir.empty()) {
        std::error_code ec;
        fs::remove_all(workDir, ec);
    }
    report.wall_s = secondsSince(t0) + report.compile_s;
    return report;
}

std::string GradeReport::stateLabel(int32_t state) const
{
    if (state >= 0 && static_cast<size_t>(state) < stateNames.size() && !stateNames[state].empty())
        return stateNames[state] + " (" + std::to_string(state) + ")";
    return std::to_string(state);
}

ScenarioRun scenarioRun(const SuiteDef &suite, const ScenarioDef &scenario, const WorldDef &world, uint64_t seed)
{
    (void)suite;  // thresholds and points do not change the run; kept so callers pass the pair
    ScenarioRun run;
    run.scenario = scenario;
    run.seed = seed;
    run.world = world;
    run.world.start = jitteredStart(scenario, scenario.start.value_or(world.start), seed);
    if (scenario.goal)
        run.world.goal = scenario.goal;
    run.spec.config.profile = scenario.profile;
    run.spec.config.seed = seed;
    run.spec.config.presses = scenario.presses;
    run.spec.config.useWorldPresses = true;
    run.spec.duration_s = scenario.duration_s;
    return run;
}

std::optional<ScenarioRun> scenarioRun(const SuiteDef &suite, const std::string &name, uint64_t seed,
                                       Diagnostics &diagnostics)
{
    const std::string file = suite.sourcePath.empty() ? suite.name : suite.sourcePath;
    auto it = std::find_if(suite.scenarios.begin(), suite.scenarios.end(),
                           [&](const ScenarioDef &s) { return s.name == name; });
    if (it == suite.scenarios.end()) {
        std::string names;
        for (const auto &s : suite.scenarios)
            names += (names.empty() ? "" : ", ") + s.name;
        diagnostics.push_back({Severity::Error, file, 0, 0, "", "suite '" + suite.name + "' has no scenario '" + name + "'",
                               "its scenarios: " + names});
        return std::nullopt;
    }
    if (seed < 1) {
        diagnostics.push_back({Severity::Error, file, it->line, 0, "", "seed " + std::to_string(seed) + " is not a grading seed",
                               "grading runs use seeds 1.." + std::to_string(it->seeds)});
        return std::nullopt;
    }
    auto world = scenarioWorld(suite, *it, diagnostics);
    if (!world)
        return std::nullopt;
    return scenarioRun(suite, *it, *world, seed);
}

bool writeScenarioWorld(ScenarioRun &run, const std::string &path, std::string *error)
{
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << worldToJson(run.world);
    out.flush();
    if (!out) {
        if (error)
            *error = "cannot write the scenario world '" + path + "'";
        return false;
    }
    run.spec.worldPath = path;
    return true;
}

std::string reproduceCommand(const GradeReport &report, const std::string &scenario, uint64_t seed)
{
    const std::string suite = report.suiteArg.empty() ? report.suiteName : report.suiteArg;
    return "kobuki-studio run " + shellWord(report.sourcePath) + " --suite " + shellWord(suite) + " --scenario " +
           shellWord(scenario) + " --seed " + std::to_string(seed) +
           (report.profileArg.empty() ? std::string() : " --profile " + report.profileArg);
}

GradeReport gradeSource(const std::string &source, const SuiteDef &suite, const GradeOptions &options)
{
    ControllerBuild build = buildController(source, options.build);
    GradeReport report = gradeBuild(build, suite, options);
    discardBuild(build);   // removes the temp build folder (a caller-given one is kept)
    return report;
}

std::vector<Submission> findSubmissions(const std::string &dir)
{
    std::vector<Submission> out;
    std::error_code ec;
    auto examine = [](const fs::path &folder, const std::string &name) {
        Submission s;
        s.name = name;
        s.folder = folder.string();
        std::vector<fs::path> cFiles, defining;
        std::error_code e2;
        for (const auto &f : fs::directory_iterator(folder, e2)) {
            if (!f.is_regular_file(e2) || f.path().extension() != ".c")
                continue;
            cFiles.push_back(f.path());
            std::ifstream in(f.path(), std::ios::binary);
            std::ostringstream ss;
            ss << in.rdbuf();
            if (definesController(ss.str()))
                defining.push_back(f.path());
        }
        std::sort(cFiles.begin(), cFiles.end());
        if (defining.size() == 1) {
            s.source = defining.front().string();
        } else if (defining.size() > 1) {
            s.problem = "more than one .c file defines KobukiNavigationStatechart (" +
                        defining[0].filename().string() + ", " + defining[1].filename().string() + ")";
        } else if (cFiles.size() == 1) {
            s.source = cFiles.front().string();  // the compiler will say what is missing
        } else {
            s.problem = cFiles.empty() ? "no .c file in the folder"
                                       : "no .c file defines KobukiNavigationStatechart";
        }
        return s;
    };
    std::vector<fs::path> folders;
    bool hasC = false;
    for (const auto &e : fs::directory_iterator(dir, ec)) {
        if (e.is_directory(ec))
            folders.push_back(e.path());
        else if (e.path().extension() == ".c")
            hasC = true;
    }
    if (folders.empty() && hasC) {
        out.push_back(examine(fs::path(dir), fs::path(dir).filename().string()));
        return out;
    }
    std::sort(folders.begin(), folders.end());
    for (const auto &f : folders)
        out.push_back(examine(f, f.filename().string()));
    return out;
}

std::vector<GradeReport> gradeBatch(const std::vector<Submission> &submissions, const SuiteDef &suite,
                                    const GradeOptions &options,
                                    const std::function<void(const GradeReport &)> &onReport)
{
    const auto t0 = Clock::now();
    const int nJobs = resolveJobs(options.jobs);
    std::string workDir = options.workDir;
    const bool ownDir = workDir.empty();
    if (ownDir)
        workDir = makeTempDir();
    std::vector<ControllerBuild> builds(submissions.size());
    std::vector<std::string> dirs(submissions.size());
    for (size_t i = 0; i < submissions.size(); ++i) {
        dirs[i] = (fs::path(workDir) / (std::to_string(i) + "-" + safeName(submissions[i].name))).string();
        std::error_code ec;
        fs::create_directories(fs::path(dirs[i]) / "build", ec);
    }
    // Compile every submission in the pool first.
    parallelFor(submissions.size(), nJobs, [&](size_t i) {
        if (submissions[i].source.empty())
            return;
        BuildOptions bo = options.build;
        bo.buildDir = (fs::path(dirs[i]) / "build").string();
        builds[i] = buildController(submissions[i].source, bo);
    });
    std::vector<GradeReport> reports(submissions.size());
    std::vector<std::vector<Job>> jobs(submissions.size());
    std::vector<Job *> all;
    for (size_t i = 0; i < submissions.size(); ++i) {
        GradeReport &rep = reports[i];
        rep.submission = submissions[i].name;
        rep.sourcePath = submissions[i].source;
        rep.suiteName = suite.name;
        rep.suiteArg = suiteArgOf(suite);
        if (submissions[i].source.empty()) {
            rep.diagnostics.push_back({Severity::Error, submissions[i].folder, 0, 0, "", submissions[i].problem,
                                       "put the student's kobukiNavigationStatechart.c in the folder"});
            for (const auto &sc : suite.scenarios)
                rep.scenarios.push_back(sc);
            continue;
        }
        rep.compiled = builds[i].ok;
        rep.diagnostics = builds[i].diagnostics;
        rep.compilerOutput = builds[i].compilerOutput;
        rep.compile_s = builds[i].compileTime_s;
        if (!rep.compiled) {
            for (const auto &sc : suite.scenarios)
                rep.scenarios.push_back(sc);
            continue;
        }
        nameStates(rep, builds[i].sourcePath);
        jobs[i] = prepareJobs(rep, builds[i], suite, options, dirs[i]);
        for (auto &j : jobs[i])
            all.push_back(&j);
    }
    executeJobs(all, nJobs, options.onRun);
    for (auto &rep : reports) {
        summarize(suite, rep);
        rep.wall_s = secondsSince(t0);
        if (onReport)
            onReport(rep);
    }
    if (ownDir && !workDir.empty()) {
        std::error_code ec;
        fs::remove_all(workDir, ec);
    }
    return reports;
}

} // namespace ks::sim
