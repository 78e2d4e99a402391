// import_equivalence_test.cpp - the proof of the C import: every corpus controller the import
// accepts (tests/fixtures/controllers/import/ and the bundled template) and the C generated from
// its chart (saved and loaded again) run the whole navigation suite in isolated workers, and the
// traces agree tick by tick (wheel commands and pose, bit for bit). Refused files must name the
// line and the reason.
#include "ks/codegen/codegen.h"
#include "ks/codegen/import_c.h"
#include "ks/editor/chart_file.h"
#include "ks/sim/isolation/isolated_run.h"
#include "ks/sim/grading/suite.h"
#include "ks/sim/world.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <thread>

namespace fs = std::filesystem;
using namespace ks;

namespace {

const QString kCorpus = QStringLiteral(KS_TEST_SOURCE_DIR "/tests/fixtures/controllers/import");

/** The files the import must refuse, with the line it must name and a word of its reason. */
struct Refused {
    const char *file;
    int line;
    const char *reason;
};
const Refused kRefused[] = {
    {"refuse_impure_guard.c", 40, "countBump(&sensors)"},
    {"refuse_state_value.c", 31, "uses `state`"},
    {"refuse_early_return.c", 26, "leaves the function early"},
    {"refuse_state_in_helper.c", 10, "`robotState_t`"},
    {"refuse_sequential_reads.c", 44, "reads `d0`"},
};

bool isRefused(const QString &name)
{
    return std::any_of(std::begin(kRefused), std::end(kRefused),
                       [&](const Refused &r) { return name == QLatin1String(r.file); });
}

QStringList corpusFiles()
{
    QStringList files;
    for (const QString &f : QDir(kCorpus).entryList({QStringLiteral("*.c")}, QDir::Files, QDir::Name))
        files << kCorpus + QLatin1Char('/') + f;
    return files;
}

std::string tempDir()
{
    std::string t = (fs::temp_directory_path() / "ks-import-eq-XXXXXX").string();
    return mkdtemp(t.data()) ? t : std::string();
}

/** One controller pair to compare. */
struct Pair {
    std::string name;
    sim::ControllerBuild original, generated;
};

/** One scenario of the suite, world written for seed 1. */
struct Case {
    std::string scenario;
    sim::RunSpec spec;
};

} // namespace

TEST(ImportCorpus, HasAtLeastTenAcceptedCourseShapedFilesAndTheRefusedOnesNameTheirLine)
{
    int accepted = 0;
    for (const QString &path : corpusFiles()) {
        const QString name = QFileInfo(path).fileName();
        const codegen::ImportResult r = codegen::importCFile(path);
        if (!isRefused(name)) {
            EXPECT_TRUE(r.ok) << name.toStdString() << " should import: "
                              << (r.diagnostics.isEmpty() ? std::string("?")
                                                          : r.diagnostics.first().format().toStdString());
            accepted += r.ok ? 1 : 0;
            continue;
        }
        const Refused &want = *std::find_if(std::begin(kRefused), std::end(kRefused),
                                            [&](const Refused &x) { return name == QLatin1String(x.file); });
        ASSERT_FALSE(r.ok) << name.toStdString() << " must be refused";
        ASSERT_FALSE(r.diagnostics.isEmpty());
        const editor::ChartDiagnostic &d = r.diagnostics.first();
        EXPECT_EQ(d.line, want.line) << d.format().toStdString();
        EXPECT_EQ(d.file, path);
        EXPECT_TRUE(d.format().startsWith(path + QStringLiteral(":%1:").arg(want.line)))
            << "the message starts with file:line: " << d.format().toStdString();
        EXPECT_TRUE(d.message.contains(QLatin1String(want.reason)))
            << "the reason should mention `" << want.reason << "`: " << d.format().toStdString();
        EXPECT_TRUE(r.chart.nodes.isEmpty()) << "a refused import gives no chart";
    }
    EXPECT_GE(accepted, 10) << "the corpus needs at least ten accepted controllers";
}

TEST(ImportCorpus, EveryAcceptedControllerAndItsChartDriveTheNavigationSuiteIdentically)
{
    const auto t0 = std::chrono::steady_clock::now();
    const std::string work = tempDir();
    ASSERT_FALSE(work.empty());

    // the controllers: each accepted corpus file and the bundled template, with the C of its chart
    QStringList sources = corpusFiles();
    sources << QStringLiteral(KS_TEST_SOURCE_DIR "/resources/controllers/template.c");
    std::vector<Pair> pairs;
    for (const QString &path : sources) {
        const QString name = QFileInfo(path).completeBaseName();
        if (isRefused(QFileInfo(path).fileName()))
            continue;
        const codegen::ImportResult r = codegen::importCFile(path);
        ASSERT_TRUE(r.ok) << path.toStdString() << ": " << r.diagnostics.first().format().toStdString();
        // through the file format: what is saved is what runs
        const editor::ChartLoadResult back = editor::parseChart(editor::serializeChart(r.chart, r.layout));
        ASSERT_TRUE(back.ok) << name.toStdString() << ": the saved chart does not load";
        ASSERT_EQ(back.chart, r.chart) << name.toStdString() << ": the chart changed through save and load";
        const codegen::GeneratedCode g = codegen::generateC(back.chart);
        ASSERT_TRUE(g.ok) << name.toStdString() << ": no C from the imported chart";
        const fs::path dir = fs::path(work) / name.toStdString();
        fs::create_directories(dir);
        const std::string genPath = (dir / "kobukiNavigationStatechart.c").string();
        std::ofstream(genPath, std::ios::binary) << g.text.toStdString();
        Pair p;
        p.name = name.toStdString();
        p.original = sim::buildController(path.toStdString());
        ASSERT_TRUE(p.original.ok) << p.name << " (original) does not compile:\n" << p.original.compilerOutput;
        p.generated = sim::buildController(genPath);
        ASSERT_TRUE(p.generated.ok) << p.name << ": the generated C does not compile:\n"
                                    << p.generated.compilerOutput << "\n" << g.text.toStdString();
        pairs.push_back(std::move(p));
    }
    ASSERT_GE(pairs.size(), 11u);

    // the whole navigation suite, seed 1 of every scenario
    sim::Diagnostics diags;
    const auto suite = sim::resolveSuite("navigation", diags);
    ASSERT_TRUE(suite) << "the navigation suite does not load";
    std::vector<Case> cases;
    for (const auto &sc : suite->scenarios) {
        auto world = sim::scenarioWorld(*suite, sc, diags);
        ASSERT_TRUE(world) << sc.name;
        world->start = sim::jitteredStart(sc, sc.start.value_or(world->start), 1);
        if (sc.goal)
            world->goal = sc.goal;
        Case c;
        c.scenario = sc.name;
        c.spec.worldPath = (fs::path(work) / (sc.name + ".json")).string();
        std::ofstream(c.spec.worldPath, std::ios::binary) << sim::worldToJson(*world);
        c.spec.config.profile = sc.profile;
        c.spec.config.seed = 1;
        c.spec.config.presses = sc.presses;
        c.spec.config.useWorldPresses = true;
        c.spec.duration_s = sc.duration_s;
        c.spec.reportVariables = false;
        cases.push_back(std::move(c));
    }
    ASSERT_EQ(cases.size(), suite->scenarios.size());

    // every (controller, scenario) twice, on as many workers as there are cores
    struct Job {
        size_t pair, scenario;
    };
    std::vector<Job> jobs;
    for (size_t p = 0; p < pairs.size(); ++p)
        for (size_t s = 0; s < cases.size(); ++s)
            jobs.push_back({p, s});
    std::mutex mutex;
    std::vector<std::string> failures;
    std::vector<std::set<std::pair<int, int>>> commands(pairs.size());
    std::atomic<size_t> next{0};
    size_t ticks = 0;
    const auto worker = [&] {
        for (size_t i = next++; i < jobs.size(); i = next++) {
            const Pair &p = pairs[jobs[i].pair];
            const Case &c = cases[jobs[i].scenario];
            const sim::RunOutcome a = sim::runIsolated(p.original, c.spec);
            const sim::RunOutcome b = sim::runIsolated(p.generated, c.spec);
            std::string why;
            if (a.end != b.end || a.message != b.message)
                why = "the runs ended differently: \"" + a.message + "\" vs \"" + b.message + "\"";
            else if (a.end == sim::RunEnd::WorkerError)
                why = "worker error: " + a.message;
            for (size_t t = 0; why.empty() && t < std::min(a.rows.size(), b.rows.size()); ++t) {
                const sim::TraceRow &x = a.rows[t], &y = b.rows[t];
                if (x.leftCmd_mm_s != y.leftCmd_mm_s || x.rightCmd_mm_s != y.rightCmd_mm_s ||
                    x.pose.x_m != y.pose.x_m || x.pose.y_m != y.pose.y_m || x.pose.yaw_rad != y.pose.yaw_rad)
                    why = "tick " + std::to_string(x.tick) + " (t = " + std::to_string(x.t_s) +
                          " s): original wheels " + std::to_string(x.leftCmd_mm_s) + "/" +
                          std::to_string(x.rightCmd_mm_s) + " mm/s, chart " +
                          std::to_string(y.leftCmd_mm_s) + "/" + std::to_string(y.rightCmd_mm_s) +
                          " mm/s; x " + std::to_string(x.pose.x_m) + " vs " + std::to_string(y.pose.x_m);
            }
            if (why.empty() && a.rows.size() != b.rows.size())
                why = "the traces have " + std::to_string(a.rows.size()) + " and " +
                      std::to_string(b.rows.size()) + " ticks";
            if (why.empty() && a.rows.empty())
                why = "no ticks ran";
            std::lock_guard<std::mutex> lock(mutex);
            ticks += a.rows.size();
            for (const auto &r : a.rows)
                commands[jobs[i].pair].insert({r.leftCmd_mm_s, r.rightCmd_mm_s});
            if (!why.empty())
                failures.push_back(p.name + " in " + c.scenario + ": " + why);
        }
    };
    const unsigned n = std::max(2u, std::thread::hardware_concurrency());
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < n; ++t)
        pool.emplace_back(worker);
    worker();
    for (auto &t : pool)
        t.join();

    for (const auto &f : failures)
        ADD_FAILURE() << f;
    // each controller must do something worth comparing: stand still, drive and steer
    for (size_t p = 0; p < pairs.size(); ++p)
        EXPECT_GE(commands[p].size(), 3u) << pairs[p].name << " only ever sent " << commands[p].size()
                                          << " different wheel commands: it does not drive and react";
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "[ figures  ] " << pairs.size() << " controllers x " << cases.size()
              << " scenarios x 2 runs, " << ticks << " ticks compared per side, " << wall_s << " s wall\n";
    for (auto &p : pairs) {
        sim::discardBuild(p.original);
        sim::discardBuild(p.generated);
    }
    std::error_code ec;
    fs::remove_all(work, ec);
}
