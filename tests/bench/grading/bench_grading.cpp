// bench_grading.cpp - wall time of grading: one controller's navigation suite, and a class batch.
// Usage: bench_grading [--jobs N] [--batch N]   (prints figures; never fails on speed)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <thread>
#include <unistd.h>

#include "../../grading/fixture_copy.h"
#include "ks/sim/grading/grade.h"
#include "ks/sim/grading/suite.h"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

const std::string kRoot = KS_TEST_SOURCE_DIR;
const std::string kFixtures = kRoot + "/tests/fixtures/controllers/grading";

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/** CPU seconds (user + system) of this process and its finished children (workers, compilers). */
double cpuSeconds()
{
    double total = 0.0;
    for (int who : {RUSAGE_SELF, RUSAGE_CHILDREN}) {
        rusage u{};
        getrusage(who, &u);
        total += double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
    }
    return total;
}

double loadAverage()
{
    double l[1] = {0.0};
    return getloadavg(l, 1) == 1 ? l[0] : -1.0;
}

/** Copies a fixture into a self-contained student folder (the shared reference logic beside it). */
void makeSubmission(const fs::path &dir, const std::string &fixture)
{
    ks::test::makeSelfContainedFixture(kFixtures, fixture, dir);
}

} // namespace

int main(int argc, char **argv)
{
    int jobs = int(std::thread::hardware_concurrency());
    int batch = 30;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!std::strcmp(argv[i], "--jobs"))
            jobs = std::atoi(argv[i + 1]);
        else if (!std::strcmp(argv[i], "--batch"))
            batch = std::atoi(argv[i + 1]);
    }
    if (!std::getenv("KS_RESOURCES_DIR"))
        setenv("KS_RESOURCES_DIR", (kRoot + "/resources").c_str(), 1);
    ks::sim::Diagnostics d;
    auto suite = ks::sim::resolveSuite("navigation", d);
    if (!suite) {
        std::fprintf(stderr, "cannot load the navigation suite: %s\n", d.empty() ? "" : d[0].format().c_str());
        return 2;
    }
    std::printf("bench_grading: %d jobs, %zu scenarios, load average %.1f on %u cores\n", jobs,
                suite->scenarios.size(), loadAverage(), std::thread::hardware_concurrency());

    // 1. One controller: compile once, then the suite (three repetitions, best and mean).
    const std::string ref = kFixtures + "/reference/kobukiNavigationStatechart.c";
    auto t0 = Clock::now();
    double c0 = cpuSeconds();
    ks::sim::ControllerBuild build = ks::sim::buildController(ref);
    const double compile_s = since(t0), compileCpu = cpuSeconds() - c0;
    if (!build.ok) {
        std::fprintf(stderr, "the reference does not compile:\n%s\n", build.compilerOutput.c_str());
        return 2;
    }
    ks::sim::GradeOptions opts;
    opts.jobs = jobs;
    double best = 1e9, sum = 0.0, simulated = 0.0, workerWall = 0.0;
    size_t runs = 0, ticks = 0;
    const int reps = 3;
    c0 = cpuSeconds();
    for (int r = 0; r < reps; ++r) {
        t0 = Clock::now();
        ks::sim::GradeReport rep = ks::sim::gradeBuild(build, *suite, opts);
        const double w = since(t0);
        best = std::min(best, w);
        sum += w;
        runs = rep.runs.size();
        simulated = workerWall = 0.0;
        ticks = 0;
        for (const auto &run : rep.runs) {
            simulated += run.endTime_s;
            workerWall += run.wall_s;
            ticks += run.ticks;
        }
    }
    const double suiteCpu = (cpuSeconds() - c0) / reps;
    std::printf("suite 'navigation', reference controller:\n");
    std::printf("  compile            %8.3f s (once per submission)\n", compile_s);
    std::printf("  suite wall         %8.3f s best, %.3f s mean of %d (%zu runs, %.0f simulated s, %zu ticks)\n",
                best, sum / reps, reps, runs, simulated, ticks);
    std::printf("  per run            %8.2f ms worker wall (sum over runs / runs)\n", 1000.0 * workerWall / double(runs));
    std::printf("  speed              %8.0fx real time (simulated s / suite wall)\n", simulated / best);
    std::printf("  compile + suite    %8.3f s\n", compile_s + best);
    std::printf("  CPU                %8.3f s compile, %.3f s suite (workers + grader): %.3f s wall on %d idle cores\n",
                compileCpu, suiteCpu, suiteCpu / jobs, jobs);
    ks::sim::discardBuild(build);

    // 2. A class: `batch` submissions (copies of the fixtures), compiled and graded in one pool.
    const char *names[] = {"reference", "moves-before-play", "ignores-pause", "resumes-wrong", "drives-off-cliffs",
                           "ignores-wheel-drops", "pushes-into-obstacles", "spins-360", "chatters", "crashes",
                           "hugs-wall", "never-reorients", "stalls-in-corner", "too-slow"};
    const size_t nNames = sizeof names / sizeof names[0];
    fs::path tmp = fs::temp_directory_path() / ("ks-bench-grading-" + std::to_string(::getpid()));
    fs::remove_all(tmp);
    for (int i = 0; i < batch; ++i) {
        char folder[64];
        std::snprintf(folder, sizeof folder, "student%02d", i + 1);
        makeSubmission(tmp / folder, names[size_t(i) % nNames]);
    }
    t0 = Clock::now();
    c0 = cpuSeconds();
    auto subs = ks::sim::findSubmissions(tmp.string());
    auto reports = ks::sim::gradeBatch(subs, *suite, opts);
    const double batchWall = since(t0), batchCpu = cpuSeconds() - c0;
    size_t batchRuns = 0, compiled = 0;
    double compileSum = 0.0;
    for (const auto &r : reports) {
        batchRuns += r.runs.size();
        compiled += r.compiled;
        compileSum += r.compile_s;
    }
    std::printf("batch of %d submissions:\n", batch);
    std::printf("  wall               %8.3f s (%zu compiled, %zu runs)\n", batchWall, compiled, batchRuns);
    std::printf("  per submission     %8.3f s (compile %.3f s mean)\n", batchWall / batch, compileSum / double(batch));
    std::printf("  CPU                %8.3f s (%.3f s wall on %d idle cores)\n", batchCpu, batchCpu / jobs, jobs);
    fs::remove_all(tmp);
    return 0;
}
