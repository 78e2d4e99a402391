// bench_isolation: how fast student code compiles, starts and runs isolated (prints figures only).
//
// Usage: bench_isolation [SIMULATED_SECONDS]   (KS_RESOURCES_DIR may point at the source tree)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string>

#include <dlfcn.h>
#include <signal.h>
#include <sys/resource.h>

#include "ks/sim/debug_draw.h"
#include "ks/sim/isolation/isolated_run.h"
#include "ks/sim/simulation.h"
#include "ks/sim/world.h"

namespace fs = std::filesystem;
using namespace ks::sim;

namespace {

double now_s()
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

const fs::path kSource = KS_BENCH_SOURCE_DIR;

/** CPU seconds (user + system) used by this process's reaped children so far. */
double childCpu_s()
{
    rusage ru{};
    getrusage(RUSAGE_CHILDREN, &ru);
    return double(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
           double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-6;
}

double processCpu_s()
{
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + double(ts.tv_nsec) * 1e-9;
}

/** A speed figure measured two ways: per wall second (this busy machine) and per CPU second (one core). */
struct Factor {
    double wall = 0.0;
    double cpu = 0.0;
};

/** The richest bundled world: obstacle-course if present, else the one with most obstacles. */
std::string benchWorld(std::string *name)
{
    Diagnostics d;
    std::string best;
    size_t most = 0;
    for (const auto &w : bundledWorlds()) {
        if (w.name == "obstacle-course") {
            *name = w.name;
            return w.path;
        }
        if (auto def = loadWorld(w.path, d); def && def->obstacles.size() >= most) {
            most = def->obstacles.size();
            best = w.path;
            *name = w.name;
        }
    }
    return best;
}

RunSpec runSpec(const std::string &world, double duration_s, double watchdog_s)
{
    RunSpec s;
    s.worldPath = world;
    s.duration_s = duration_s;
    s.watchdog_s = watchdog_s;
    s.config.presses = {PressDef{0, 1.0, 0.25}};
    return s;
}

/** Best of `n` isolated runs: simulated seconds per wall second and per worker CPU second. */
Factor isolatedFactor(const ControllerBuild &b, const RunSpec &spec, int n, RunOutcome *last)
{
    Factor best;
    for (int i = 0; i < n; ++i) {
        const double cpu0 = childCpu_s();
        *last = runIsolated(b, spec);
        const double cpu = childCpu_s() - cpu0;
        if (last->end != RunEnd::Completed) {
            std::printf("  run failed: %s\n", last->message.c_str());
            return best;
        }
        best.wall = std::max(best.wall, last->endTime_s / last->wall_s);
        best.cpu = std::max(best.cpu, last->endTime_s / cpu);
    }
    return best;
}

/** The same simulation in this process (no isolation), for the overhead figure. */
Factor inProcessFactor(const ControllerBuild &b, const std::string &world, double duration_s, int n)
{
    Factor best;
    Diagnostics d;
    auto w = loadWorld(world, d);
    for (int i = 0; i < n && w; ++i) {
        // A fresh copy of the module per run, so the controller's static state starts anew.
        const fs::path copy = fs::path(b.buildDir) / ("inprocess" + std::to_string(i) + ".so");
        fs::copy_file(b.modulePath, copy, fs::copy_options::overwrite_existing);
        void *m = dlopen(copy.c_str(), RTLD_NOW | RTLD_LOCAL);
        auto fn = m ? reinterpret_cast<KsControllerFn>(dlsym(m, "KobukiNavigationStatechart")) : nullptr;
        if (!fn)
            return best;
        SimConfig cfg;
        cfg.presses = {PressDef{0, 1.0, 0.25}};
        Simulation sim(*w, cfg, fn);
        const double t0 = now_s(), c0 = processCpu_s();
        while (sim.time_s() < duration_s - 1e-9)
            sim.tick();
        best.wall = std::max(best.wall, sim.time_s() / (now_s() - t0));
        best.cpu = std::max(best.cpu, sim.time_s() / (processCpu_s() - c0));
    }
    return best;
}

/** Cost of arming and disarming a one-shot thread-CPU timer, as a per-call watchdog would. */
double oneShotTimerCost_us(int n)
{
    timer_t timer;
    sigevent sev{};
    sev.sigev_notify = SIGEV_NONE;
    if (timer_create(CLOCK_THREAD_CPUTIME_ID, &sev, &timer) != 0)
        return -1.0;
    itimerspec arm{}, off{};
    arm.it_value.tv_nsec = 10 * 1000 * 1000;
    const double t0 = now_s();
    for (int i = 0; i < n; ++i) {
        timer_settime(timer, 0, &arm, nullptr);
        timer_settime(timer, 0, &off, nullptr);
    }
    const double dt = now_s() - t0;
    timer_delete(timer);
    return dt / n * 1e6;
}

} // namespace

int main(int argc, char **argv)
{
    const double duration = argc > 1 ? std::atof(argv[1]) : 600.0;
    const fs::path tpl = kSource / "resources/controllers/template.c";
    const fs::path bump = kSource / "tests/fixtures/controllers/bump_turn.c";

    std::printf("== compile + start (template.c) ==\n");
    double compileBest = 1e9, compileSum = 0.0, startBest = 1e9, startSum = 0.0;
    double compileCpu = 0.0, startCpu = 0.0;
    const int n = 8;
    ControllerBuild b;
    std::string emptyWorld = (fs::path(resourcesDir()) / "worlds/empty.json").string();
    for (int i = 0; i < n; ++i) {
        if (i > 0)
            discardBuild(b);
        double c0 = childCpu_s();
        b = buildController(tpl.string());
        compileCpu += childCpu_s() - c0;
        if (!b.ok) {
            std::printf("template does not compile: %s\n", b.compilerOutput.c_str());
            return 1;
        }
        compileBest = std::min(compileBest, b.compileTime_s);
        compileSum += b.compileTime_s;
        // One tick: worker start, module load, world load, first controller call, exit.
        c0 = childCpu_s();
        RunOutcome o = runIsolated(b, runSpec(emptyWorld, 0.08, 0.010));
        startCpu += childCpu_s() - c0;
        startBest = std::min(startBest, o.wall_s);
        startSum += o.wall_s;
    }
    std::printf("  wall time on this machine (load average counts; CPU = children's user+sys)\n");
    std::printf("  compile (cc -O1 -g, %d runs)     best %6.1f ms   mean %6.1f ms   CPU %6.1f ms\n", n,
                compileBest * 1e3, compileSum / n * 1e3, compileCpu / n * 1e3);
    std::printf("  worker start + 1 tick           best %6.1f ms   mean %6.1f ms   CPU %6.1f ms\n",
                startBest * 1e3, startSum / n * 1e3, startCpu / n * 1e3);
    std::printf("  compile + start                 best %6.1f ms   mean %6.1f ms   CPU %6.1f ms"
                "   (goal < 500 ms)\n", (compileBest + startBest) * 1e3, (compileSum + startSum) / n * 1e3,
                (compileCpu + startCpu) / n * 1e3);
    discardBuild(b);

    std::string worldName;
    const std::string world = benchWorld(&worldName);
    std::printf("\n== real-time factor, world '%s', %.0f simulated s per run, best of 3 ==\n",
                worldName.c_str(), duration);
    for (const fs::path &c : {tpl, bump}) {
        ControllerBuild cb = buildController(c.string());
        if (!cb.ok) {
            std::printf("%s does not compile\n", c.c_str());
            return 1;
        }
        RunOutcome o;
        const Factor isolated = isolatedFactor(cb, runSpec(world, duration, 0.010), 3, &o);
        const Factor noWatchdog = isolatedFactor(cb, runSpec(world, duration, 0.0), 3, &o);
        const Factor inProcess = inProcessFactor(cb, world, duration, 3);
        const double ticks = double(o.rows.size());
        auto us = [&](double f) { return f > 0 ? duration / f / ticks * 1e6 : 0.0; };
        std::printf("  %s (%zu ticks, %zu bytes per row through shared memory)\n", c.filename().c_str(),
                    o.rows.size(), sizeof(TraceRow));
        std::printf("    isolated, watchdog on   %8.0fx per CPU s (%5.1f us/tick)   %8.0fx per wall s\n",
                    isolated.cpu, us(isolated.cpu), isolated.wall);
        std::printf("    isolated, watchdog off  %8.0fx per CPU s (%5.1f us/tick)   %8.0fx per wall s\n",
                    noWatchdog.cpu, us(noWatchdog.cpu), noWatchdog.wall);
        std::printf("    in-process (reference)  %8.0fx per CPU s (%5.1f us/tick)   %8.0fx per wall s\n",
                    inProcess.cpu, us(inProcess.cpu), inProcess.wall);
        discardBuild(cb);
    }
    std::printf("  (goal >= 5000x on one core)\n");

    std::printf("\n== watchdog ==\n");
    const double oneShot = oneShotTimerCost_us(200000);
    std::printf("  one-shot CLOCK_THREAD_CPUTIME_ID timer, arm + disarm per call: %.2f us per call\n",
                oneShot);
    std::printf("  used instead: a watchdog thread reading the main thread's CPU clock every 1 ms\n"
                "  (no system call per controller call); its cost = watchdog on vs off above\n");
    return 0;
}
