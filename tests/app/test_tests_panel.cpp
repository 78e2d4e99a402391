// test_tests_panel.cpp - the Tests dock: scenario files listed and run (pass/fail per expectation,
// a bad file's file:line:field error), a double-click on a failure opens its moment, and the
// coverage of a test run and of a normal run on the template chart.
#include "gui_test_support.h"

#include "chart_editor.h"
#include "chart_scene.h"
#include "gui/debug_controller.h"
#include "gui/main_window.h"
#include "gui/run_controller.h"
#include "gui/tests_panel.h"
#include "gui/timeline_widget.h"
#include "gui/world_document.h"

#include <gtest/gtest.h>

#include <QAction>
#include <QDir>
#include <QFile>
#include <QPushButton>
#include <QSignalSpy>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTest>
#include <QTreeWidget>

#include "ks/editor/chart_document.h"
#include "ks/sim/debug/state_probe.h"
#include "ks/sim/scenario_test.h"

using namespace ks::app;
using ks::app::test::waitFor;

namespace {

/** Expects DRIVE right after Play: the template turns after 1 m, so `never TURN` fails at the first turn. */
const char *kFailing = R"({
  "format": "kobuki-studio-scenario",
  "version": 1,
  "name": "never-turns",
  "world": "empty",
  "profile": "robot",
  "duration_s": 20,
  "seed": 3,
  "steps": [
    {"id": "play", "press": "B0", "at_ms": 500, "hold_ms": 250},
    {"id": "drives", "after": "play", "expect": "state == DRIVE", "within_ms": 600},
    {"id": "no-turn", "after": "drives", "expect": "state == TURN", "never_ms": 15000}
  ]
}
)";

/** A typo in a step's key: the loader names the file, the line and the field. */
const char *kBad = R"({
  "format": "kobuki-studio-scenario",
  "version": 1,
  "name": "typo",
  "world": "empty",
  "duration_s": 5,
  "steps": [
    {"id": "play", "press": "B0", "at_ms": 500},
    {"id": "x", "expect": "state == DRIVE", "withinn_ms": 600}
  ]
}
)";

const TestFileRow *rowOf(TestsPanel *panel, const QString &name)
{
    static TestFileRow found;
    for (const TestFileRow &r : panel->files())
        if (r.name == name) {
            found = r;
            return &found;
        }
    return nullptr;
}

/** A real double-click on a tree row (scrolled into view first). */
void doubleClick(QTreeWidget *tree, QTreeWidgetItem *item)
{
    tree->scrollToItem(item);
    const QPoint at = tree->visualItemRect(item).center();
    QTest::mouseClick(tree->viewport(), Qt::LeftButton, {}, at);
    QTest::mouseDClick(tree->viewport(), Qt::LeftButton, {}, at);
}

bool runAndWait(MainWindow &w, const QStringList &paths = {}, bool click = false)
{
    QSignalSpy finished(&w, &MainWindow::testsFinished);
    if (click)
        QTest::mouseClick(w.testsPanel()->runAllButton(), Qt::LeftButton);
    else
        w.runTests(paths);
    if (!waitFor([&] { return finished.count() == 1; }, 240000)) {
        ADD_FAILURE() << "the test run never finished";
        return false;
    }
    return true;
}

} // namespace

TEST(TestsPanel, ListsRunsAndShowsEachExpectationAndABadFilesError)
{
    QTemporaryDir dir;
    auto w = ks::app::test::makeTestWindow();
    ASSERT_TRUE(w->newFromTemplate(dir.filePath("ws")));
    ks::app::test::writeText(dir.filePath("ws/never-turns.scenario.json"), QString::fromUtf8(kFailing));
    QDir().mkpath(dir.filePath("ws/scenarios"));
    ks::app::test::writeText(dir.filePath("ws/scenarios/typo.scenario.json"), QString::fromUtf8(kBad));
    w->reloadTests();
    TestsPanel *panel = w->testsPanel();
    // The workspace's two files and the template's bundled ones.
    ASSERT_NE(rowOf(panel, "never-turns"), nullptr);
    ASSERT_NE(rowOf(panel, "typo"), nullptr);
    int bundled = 0;
    for (const auto &r : panel->files())
        bundled += r.bundled && r.name.startsWith(QStringLiteral("template-"));
    EXPECT_EQ(bundled, 3) << "the template's three bundled scenarios are not listed";
    // The bad file: its error says file, line and field, and it shows in the tree.
    const TestFileRow *typo = rowOf(panel, "typo");
    EXPECT_EQ(typo->status, TestFileRow::Status::Error);
    EXPECT_TRUE(typo->error.contains(QStringLiteral("typo.scenario.json:9:"))) << typo->error.toStdString();
    EXPECT_TRUE(typo->error.contains(QStringLiteral("withinn_ms"))) << typo->error.toStdString();
    EXPECT_TRUE(typo->error.contains(QStringLiteral("within_ms"))) << "no 'did you mean': " << typo->error.toStdString();
    QTreeWidgetItem *typoItem = panel->itemFor(typo->path);
    ASSERT_NE(typoItem, nullptr);
    ASSERT_GE(typoItem->childCount(), 1);
    EXPECT_TRUE(typoItem->child(0)->text(1).contains(QStringLiteral(":9:"))) << typoItem->child(0)->text(1).toStdString();

    ASSERT_TRUE(runAndWait(*w, {}, true));
    // The bundled template scenarios pass; every expectation row says ok.
    for (const auto &r : panel->files()) {
        if (!r.bundled)
            continue;
        EXPECT_EQ(r.status, TestFileRow::Status::Passed) << r.name.toStdString() << ": " << r.summary.toStdString();
        for (const auto &e : r.expectations)
            EXPECT_EQ(e.status, TestExpectationRow::Status::Passed) << r.name.toStdString() << " " << e.id.toStdString();
    }
    // The failing file: 'drives' held, 'no-turn' failed at a time with the state TURN.
    const TestFileRow *failing = rowOf(panel, "never-turns");
    ASSERT_EQ(failing->status, TestFileRow::Status::Failed) << failing->summary.toStdString();
    ASSERT_EQ(failing->expectations.size(), 2);
    EXPECT_EQ(failing->expectations[0].status, TestExpectationRow::Status::Passed);
    const TestExpectationRow &noTurn = failing->expectations[1];
    ASSERT_EQ(noTurn.status, TestExpectationRow::Status::Failed);
    EXPECT_GT(noTurn.failTime_s, 1.0);
    EXPECT_EQ(noTurn.state, QStringLiteral("TURN"));
    QTreeWidgetItem *noTurnItem = panel->itemFor(failing->path, noTurn.step);
    ASSERT_NE(noTurnItem, nullptr);
    EXPECT_TRUE(noTurnItem->text(1).startsWith(QStringLiteral("FAIL at t = %1 s").arg(noTurn.failTime_s, 0, 'f', 2)))
        << noTurnItem->text(1).toStdString();
    // The bad file still shows its error after the run; the totals say what happened.
    EXPECT_EQ(rowOf(panel, "typo")->status, TestFileRow::Status::Error);
    EXPECT_TRUE(panel->notice().contains(QStringLiteral("1 failed"))) << panel->notice().toStdString();

    // Running one file alone (the context menu's action) runs only that one.
    const TestFileRow *square = nullptr;
    for (const auto &r : panel->files())
        if (r.name == QStringLiteral("template-square"))
            square = rowOf(panel, r.name);
    ASSERT_NE(square, nullptr);
    QSignalSpy finished(w.get(), &MainWindow::testsFinished);
    emit panel->runRequested(square->path);
    ASSERT_TRUE(waitFor([&] { return finished.count() == 1; }, 240000));
    EXPECT_EQ(finished.front().at(1).toInt(), 0) << "template-square alone must pass";
    EXPECT_GT(finished.front().at(0).toInt(), 0);
}

TEST(TestsPanel, DoubleClickOnAFailedExpectationOpensTheScenarioAtItsMoment)
{
    QTemporaryDir dir;
    auto w = ks::app::test::makeTestWindow();
    ASSERT_TRUE(w->newFromTemplate(dir.filePath("ws")));
    const QString path = QFileInfo(dir.filePath("ws/never-turns.scenario.json")).absoluteFilePath();
    ks::app::test::writeText(path, QString::fromUtf8(kFailing));
    w->reloadTests();
    ASSERT_TRUE(runAndWait(*w, {path}));
    TestsPanel *panel = w->testsPanel();
    const TestFileRow *failing = rowOf(panel, "never-turns");
    ASSERT_NE(failing, nullptr);
    ASSERT_EQ(failing->expectations.size(), 2);
    const TestExpectationRow failure = failing->expectations[1];
    ASSERT_EQ(failure.status, TestExpectationRow::Status::Failed);

    ASSERT_TRUE(w->selectWorld(QStringLiteral("obstacle-front")));   // elsewhere first: the world is seen to change
    QTreeWidgetItem *item = panel->itemFor(path, failure.step);
    ASSERT_NE(item, nullptr);
    doubleClick(panel->tree(), item);
    RunController *run = w->runController();
    ASSERT_TRUE(waitFor(
        [&] {
            return run->phase() == RunController::Phase::Paused && !w->debugController()->stopAtTimePending() &&
                   w->timelinePanel()->timeline()->cursorRow() >= 0;
        },
        180000))
        << "the reproduction did not stop at the failing moment (phase " << int(run->phase()) << ")";
    const int cursor = w->timelinePanel()->timeline()->cursorRow();
    const auto &rows = run->rows();
    ASSERT_LT(size_t(cursor), rows.size());
    EXPECT_LE(std::abs(rows[size_t(cursor)].t_s - failure.failTime_s), 0.080 + 1e-6)
        << "the timeline is at " << rows[size_t(cursor)].t_s << " s, the failure at " << failure.failTime_s << " s";
    // The moment shows the failing state: the state enum's TURN on that row.
    const auto names = ks::sim::debug::stateNamesOfFile(run->lastBuild().sourcePath);
    ASSERT_GT(names.size(), size_t(rows[size_t(cursor)].state));
    EXPECT_EQ(names[size_t(rows[size_t(cursor)].state)], "TURN");
    // The scenario's world, seed, profile and press.
    EXPECT_EQ(w->worldDocument()->world().name, "empty");
    EXPECT_EQ(run->runSpec().config.seed, 3u);
    EXPECT_EQ(run->runSpec().config.profile, KS_PROFILE_ROBOT);
    ASSERT_EQ(run->runSpec().config.presses.size(), 1u);
    EXPECT_NEAR(run->runSpec().config.presses[0].at_s, 0.5, 1e-9);
    const QString status = w->statusBar()->currentMessage();
    EXPECT_TRUE(status.contains(QStringLiteral("step 'no-turn'"))) << status.toStdString();
    EXPECT_TRUE(panel->notice().contains(QStringLiteral("failed at t = %1 s").arg(failure.failTime_s, 0, 'f', 2)))
        << panel->notice().toStdString();
}

TEST(TestsPanel, CoverageDimsWhatTheRunNeverReachedOnTheTemplateChart)
{
    QTemporaryDir dir;
    auto w = ks::app::test::makeTestWindow();
    const QString chart = dir.filePath("template.scxml");
    ASSERT_TRUE(QFile::copy(QString::fromStdString(ks::sim::resourcesDir()) + QStringLiteral("/charts/template.scxml"), chart));
    ASSERT_TRUE(w->openChart(chart));
    ASSERT_TRUE(w->chartEditor());
    w->editorTabs()->setCurrentWidget(w->chartEditor());
    w->reloadTests();
    TestsPanel *panel = w->testsPanel();
    QString square;
    int bundled = 0;
    for (const auto &r : panel->files()) {
        bundled += r.bundled;
        if (r.name == QStringLiteral("template-square"))
            square = r.path;
    }
    ASSERT_EQ(bundled, 3);
    ASSERT_FALSE(square.isEmpty());
    ks::editor::ChartScene *scene = w->chartEditor()->scene();
    const auto &doc = w->chartEditor()->document()->chart();
    auto idOf = [&](const char *name) { return doc.nodeByName(QString::fromLatin1(name)); };

    // The square alone never pauses: the pause states stay dimmed, their transitions thin.
    ASSERT_TRUE(runAndWait(*w, {square}));
    const QSet<QString> dimmed = scene->uncovered();
    EXPECT_TRUE(dimmed.contains(idOf("PAUSE_WAIT_BUTTON_RELEASE"))) << "a never-entered state is not dimmed";
    EXPECT_FALSE(dimmed.contains(idOf("DRIVE"))) << "DRIVE was entered but is dimmed";
    EXPECT_FALSE(dimmed.contains(idOf("TURN")));
    EXPECT_TRUE(dimmed.contains(QStringLiteral("T8"))) << "the untaken pause transition is not drawn thin";
    EXPECT_FALSE(dimmed.contains(QStringLiteral("T9"))) << "DRIVE -> TURN was taken";
    EXPECT_TRUE(panel->coverage().contains(QStringLiteral("never"))) << panel->coverage().toStdString();
    // View > Show coverage off shows everything normally; on again brings it back.
    QAction *toggle = w->findChild<QAction *>(QStringLiteral("coverageAction"));
    ASSERT_NE(toggle, nullptr);
    toggle->trigger();
    EXPECT_TRUE(scene->uncovered().isEmpty());
    toggle->trigger();
    EXPECT_EQ(scene->uncovered(), dimmed);

    // All three bundled scenarios cover the whole chart (issue #19's done-when): nothing dimmed.
    ASSERT_TRUE(runAndWait(*w));
    EXPECT_TRUE(scene->uncovered().isEmpty()) << "still dimmed: " << scene->uncovered().values().join(' ').toStdString();
    EXPECT_TRUE(panel->coverage().contains(QStringLiteral("states entered 7 of 7"))) << panel->coverage().toStdString();
    EXPECT_TRUE(panel->coverage().contains(QStringLiteral("transitions taken 7 of 7"))) << panel->coverage().toStdString();

    // A normal run (F5), paused after a while: what it entered is bright, the rest dimmed.
    w->setSpeed(0.0);
    w->buildAndRun();
    RunController *run = w->runController();
    ASSERT_TRUE(waitFor([&] { return run->phase() == RunController::Phase::Running && run->rows().size() > 20; }, 90000));
    w->togglePause();
    ASSERT_TRUE(waitFor([&] { return run->phase() == RunController::Phase::Paused; }, 20000));
    ASSERT_TRUE(waitFor([&] { return !scene->uncovered().isEmpty(); }, 20000)) << "a normal run's coverage is not shown";
    const auto names = ks::sim::debug::stateNamesOfFile(run->lastBuild().sourcePath);
    QSet<QString> visited;
    for (const auto &row : run->rows())
        if (row.state >= 0 && size_t(row.state) < names.size())
            visited.insert(QString::fromStdString(names[size_t(row.state)]));
    ASSERT_FALSE(visited.isEmpty());
    int dimmedLeaves = 0;
    for (const auto &n : doc.nodes) {
        if (n.kind != ks::editor::NodeKind::State || doc.isComposite(n.id) || n.name == QStringLiteral("INITIAL"))
            continue;
        EXPECT_EQ(scene->uncovered().contains(n.id), !visited.contains(n.name))
            << n.name.toStdString() << (visited.contains(n.name) ? " was entered but is dimmed" : " was never entered but is not dimmed");
        dimmedLeaves += scene->uncovered().contains(n.id);
    }
    EXPECT_GT(dimmedLeaves, 0);
    EXPECT_TRUE(panel->coverage().contains(QStringLiteral("the last run"))) << panel->coverage().toStdString();
}

TEST(TestsPanel, RecordScenarioWritesTheRunsPressesAndReproducesTheRun)
{
    QTemporaryDir dir;
    auto w = ks::app::test::makeTestWindow();
    ASSERT_TRUE(w->newFromTemplate(dir.filePath("ws")));
    ASSERT_TRUE(w->selectWorld(QStringLiteral("empty")));
    RunController *run = w->runController();
    const QString path = dir.filePath("ws/recorded.scenario.json");
    QStringList warnings;
    w->setWarner([&](const QString &, const QString &m) { warnings << m; });
    EXPECT_FALSE(w->recordScenario(path)) << "nothing ran yet: there is nothing to record";
    EXPECT_FALSE(QFile::exists(path));
    ASSERT_EQ(warnings.size(), 1);
    EXPECT_TRUE(warnings.front().contains(QStringLiteral("Run the controller first"))) << warnings.front().toStdString();

    w->setSpeed(2.0);
    w->buildAndRun();
    ASSERT_TRUE(waitFor([&] { return run->phase() == RunController::Phase::Running && run->rows().size() > 10; }, 90000));
    ks::app::test::clickPlay(w->simView());   // a real click on the Play button (B0) of the view
    ASSERT_TRUE(waitFor([&] { return run->rows().size() > 80; }, 90000));
    w->togglePause();
    ASSERT_TRUE(waitFor([&] { return run->phase() == RunController::Phase::Paused && run->ticksInFlight() == 0; }, 20000));
    const std::vector<ks::sim::TraceRow> rows = run->rows();
    ASSERT_TRUE(w->recordScenario(path));

    // The file loads with the scenario loader and has the press (and the final-state skeleton).
    ks::sim::Diagnostics d;
    auto scenario = ks::sim::loadTestScenario(path.toStdString(), d);
    ASSERT_TRUE(scenario) << (d.empty() ? std::string() : d.front().format());
    EXPECT_EQ(scenario->world, "empty");
    EXPECT_EQ(scenario->seed, run->runSpec().config.seed);
    int presses = 0, expects = 0;
    for (const auto &s : scenario->steps) {
        presses += s.kind == ks::sim::StepKind::Press && s.button == 0;
        expects += s.kind == ks::sim::StepKind::Expect;
    }
    EXPECT_EQ(presses, 1);
    EXPECT_EQ(expects, 1);
    // It is listed in the Tests panel.
    bool listed = false;
    for (const auto &r : w->testsPanel()->files())
        listed = listed || (r.name == QStringLiteral("recorded") && r.status != TestFileRow::Status::Error);
    EXPECT_TRUE(listed);

    // Run headless, it reproduces the run: B0 down on the same ticks, the same states, and it passes.
    const auto &build = run->lastBuild();
    ks::sim::debug::ExprOptions names;
    names.stateNames = ks::sim::debug::stateNamesOfFile(build.sourcePath);
    auto conditions = ks::sim::checkConditions(*scenario, names, d);
    ASSERT_TRUE(conditions);
    ks::sim::TestRunOptions options;
    options.exprOptions = names;
    const ks::sim::TestRunResult result = ks::sim::runTestScenario(build, *scenario, *conditions, options);
    ASSERT_TRUE(result.error.empty()) << result.error;
    EXPECT_TRUE(result.ok()) << "the final-state expectation of the recorded run fails: "
                             << (result.steps.empty() ? std::string() : result.steps.back().message);
    const auto &again = result.outcome.rows;
    ASSERT_GE(again.size(), rows.size());
    int downTicks = 0;
    for (size_t i = 0; i < rows.size(); ++i) {
        ASSERT_EQ(bool(again[i].sensors.buttons.B0), bool(rows[i].sensors.buttons.B0)) << "B0 differs at tick " << i;
        ASSERT_EQ(again[i].state, rows[i].state) << "the state differs at tick " << i;
        downTicks += rows[i].sensors.buttons.B0;
    }
    EXPECT_GT(downTicks, 0) << "the click on Play never reached the controller";
    EXPECT_NEAR(again[rows.size() - 1].pose.x_m, rows.back().pose.x_m, 1e-9);

    // Never over an existing file without asking: a "no" keeps it.
    const QString before = ks::app::test::readText(path);
    w->setAsker([](const QString &, const QString &) { return false; });
    EXPECT_FALSE(w->recordScenario(path));
    EXPECT_EQ(ks::app::test::readText(path), before);
}
