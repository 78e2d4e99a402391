// test_debug.cpp - the debugger in the IDE: stop at a bump, step, why not, scrub back, continue from here.
#include "gui_test_support.h"

#include "chart_editor.h"
#include "chart_scene.h"
#include "code/code_editor.h"
#include "gui/breakpoint_panel.h"
#include "gui/console_panel.h"
#include "gui/debug_controller.h"
#include "gui/debug_panel.h"
#include "gui/main_window.h"
#include "gui/run_controller.h"
#include "gui/sim_view.h"
#include "gui/source_debugger.h"
#include "gui/timeline_widget.h"
#include "gui/world_document.h"

#include "ks/sim/grading/monitors.h"

#include <gtest/gtest.h>

#include <QLineEdit>
#include <QTemporaryDir>
#include <QTest>

#include <cmath>

using namespace ks::app;
using ks::app::test::waitFor;
using ks::sim::TraceRow;

namespace {

constexpr const char *kBumpCondition = "sensors.bumps_wheelDrops.bumpLeft";
constexpr const char *kBumpWorld = "obstacle-left";   // the template drives its left bumper into the box at ~7 s

struct DebugFixture {
    explicit DebugFixture(bool chart)
    {
        window = ks::app::test::makeTestWindow();
        EXPECT_TRUE(window->newFromTemplate(dir.filePath("ws")));
        EXPECT_TRUE(window->selectWorld(kBumpWorld)) << "no bundled world " << kBumpWorld;
        if (chart) {
            EXPECT_TRUE(window->newChartFromTemplate());
        }
        window->setSpeed(5.0);   // until Play: the bump comes a few simulated seconds after the press
    }
    RunController *run() const { return window->runController(); }
    DebugController *debug() const { return window->debugController(); }
    std::string console() const { return window->consolePanel()->plainText().toStdString(); }
    void startAndPlay()
    {
        window->buildAndRun();
        ASSERT_TRUE(waitFor([&] { return run()->phase() == RunController::Phase::Running; }, 60000))
            << "the controller did not build and start; console: " << console();
        ASSERT_TRUE(waitFor([&] { return run()->rows().size() > 5; }, 20000)) << "the simulation does not advance";
        ks::app::test::clickPlay(window->simView());
        window->setSpeed(0.0);   // as fast as the worker goes: it runs far ahead of what is shown
    }
    bool waitStopped(int ms = 30000)
    {
        return waitFor([&] { return run()->phase() == RunController::Phase::Paused && !run()->resyncing(); }, ms);
    }
    /**
     * The same run without any breakpoint: a fresh worker given the IDE's recorded button
     * presses at their ticks, `ticks` rows long.
     */
    std::vector<TraceRow> uninterruptedRun(uint32_t ticks) const
    {
        ks::sim::InteractiveRun reference(run()->lastBuild(), run()->runSpec());
        std::string error;
        EXPECT_TRUE(reference.start(&error)) << error;
        std::vector<TraceRow> rows;
        uint64_t asked = 0;
        for (const auto &input : run()->inputs()) {
            if (input.tick > ticks)
                break;
            reference.advance(static_cast<uint32_t>(input.tick - asked));
            asked = input.tick;
            reference.setButton(input.button, input.down);
        }
        reference.advance(static_cast<uint32_t>(ticks - asked));
        waitFor([&] {
            auto more = reference.poll();
            rows.insert(rows.end(), more.begin(), more.end());
            return rows.size() >= ticks || reference.ended();
        }, 30000);
        return rows;
    }
    QTemporaryDir dir;
    std::unique_ptr<MainWindow> window;
};

bool sameRow(const TraceRow &a, const TraceRow &b)
{
    return a.tick == b.tick && a.t_s == b.t_s && a.pose.x_m == b.pose.x_m && a.pose.y_m == b.pose.y_m &&
           a.pose.yaw_rad == b.pose.yaw_rad && a.netDistance == b.netDistance && a.netAngle == b.netAngle &&
           a.leftCmd_mm_s == b.leftCmd_mm_s && a.rightCmd_mm_s == b.rightCmd_mm_s && a.state == b.state &&
           a.events == b.events;
}

bool bumpHolds(const TraceRow &r)
{
    const ks::sim::debug::ExprOptions options;
    static const auto expr = ks::sim::debug::Expr::compile(kBumpCondition, options);
    return expr && expr->holds(ks::sim::debug::ExprEnv(&r));
}

} // namespace

// The "done when": stop the moment the bumper hits, see why the expected transition did
// not fire, scrub back two seconds, continue from there (the same rows again), continue on.
TEST(Debugger, StopsAtTheBumpStepsExplainsScrubsBackAndContinuesFromThere)
{
    DebugFixture f(true);
    QString error;
    ASSERT_GT(f.debug()->addCondition(kBumpCondition, &error), 0) << error.toStdString();
    f.startAndPlay();
    ASSERT_TRUE(f.waitStopped()) << "the run never stopped at " << kBumpCondition << "; console: " << f.console();

    const auto rows = f.run()->rows();
    const TraceRow hit = rows.back();
    EXPECT_TRUE(bumpHolds(hit)) << "the run stopped on a row where the condition does not hold";
    for (size_t i = 0; i + 1 < rows.size(); ++i)
        ASSERT_FALSE(bumpHolds(rows[i])) << "the condition already held at tick " << rows[i].tick
                                         << ", before the stop at tick " << hit.tick;
    const auto reference = f.uninterruptedRun(hit.tick + 40);
    ASSERT_GT(reference.size(), size_t(hit.tick + 1)) << "the reference run ended early";
    size_t first = 0;
    while (first < reference.size() && !bumpHolds(reference[first]))
        ++first;
    ASSERT_LT(first, reference.size()) << "the uninterrupted run never bumps";
    EXPECT_TRUE(sameRow(hit, reference[first]))
        << "the stop is at tick " << hit.tick << " but the uninterrupted run first bumps at tick " << first;
    EXPECT_EQ(f.window->simView()->row().tick, hit.tick) << "the world view does not show the hit tick";
    EXPECT_NE(f.console().find("Stopped"), std::string::npos) << "the console does not report the stop";

    // Why not? The active state's outgoing transitions with their guards evaluated on the hit row.
    const WhyNotView why = f.window->whyNotPanel()->view();
    EXPECT_EQ(why.state, f.debug()->stateName(hit.state)) << "why-not names another state than the active one";
    const auto outgoing = [&] {
        const auto &chart = *f.debug()->chart();
        const QString leaf = f.debug()->chartStateId(hit.state);
        int n = 0;
        for (const QString &s : chart.ancestors(leaf) + QStringList{leaf})
            n += int(chart.outgoing(s).size());
        return n;
    }();
    ASSERT_EQ(why.lines.size(), outgoing) << "why-not does not list every outgoing transition of " << why.state.toStdString();
    // The chart variable the guard compares with comes from the worker, with this tick's value.
    const auto &names = f.run()->variableNames();
    const auto at = std::find(names.begin(), names.end(), std::string("distanceAtManeuverStart"));
    ASSERT_NE(at, names.end()) << "the worker does not report distanceAtManeuverStart";
    ASSERT_GT(f.run()->rowVariables().size(), size_t(hit.tick)) << "no variables for the hit row";
    const double start = f.run()->rowVariables()[hit.tick][size_t(at - names.begin())];
    bool sawNetDistance = false;
    for (const auto &line : why.lines) {
        EXPECT_FALSE(line.verdict.isEmpty()) << line.transition.toStdString() << " has no verdict";
        if (line.guard.contains("netDistance")) {
            sawNetDistance = line.values.contains(QStringLiteral("netDistance = %1").arg(hit.netDistance));
            EXPECT_TRUE(line.values.contains(QStringLiteral("distanceAtManeuverStart = %1").arg(start)))
                << "the guard's values lack distanceAtManeuverStart = " << start << ": " << line.values.toStdString();
            const bool expected = std::abs(hit.netDistance - int(start)) >= 250;
            EXPECT_EQ(line.fires, expected) << "DRIVE -> TURN is said to " << (line.fires ? "fire" : "not fire")
                                            << " with netDistance = " << hit.netDistance
                                            << " and distanceAtManeuverStart = " << start;
        }
        if (line.guard.contains("sensors.buttons.B0") && !line.guard.contains('!')) {
            EXPECT_FALSE(line.fires) << "the pause transition is said to fire although B0 is up";
        }
    }
    if (why.state == "DRIVE") {
        EXPECT_TRUE(sawNetDistance) << "the DRIVE -> TURN guard does not show netDistance = " << hit.netDistance;
    }

    // Step advances exactly one control tick, to the tick the uninterrupted run had next.
    f.window->stepTick();
    ASSERT_TRUE(waitFor([&] { return f.run()->rows().size() == rows.size() + 1; }, 10000))
        << "Step (F10) did not add exactly one tick";
    QTest::qWait(200);
    EXPECT_EQ(f.run()->rows().size(), rows.size() + 1) << "Step added more than one tick";
    EXPECT_TRUE(sameRow(f.run()->rows().back(), reference[hit.tick + 1]))
        << "the stepped tick differs from the uninterrupted run (the worker was not resynchronised)";
    const auto original = f.run()->rows();

    // Scrub back two seconds: the world view shows the robot at that row's pose.
    size_t back = 0;
    while (back + 1 < original.size() && original[back].t_s < hit.t_s - 2.0)
        ++back;
    ASSERT_GT(hit.t_s, 2.0) << "the bump came too early to scrub back 2 s";
    TimelineWidget *timeline = f.window->timelinePanel()->timeline();
    QTest::mouseClick(timeline, Qt::LeftButton, {}, QPoint(int(std::lround(timeline->xOfRow(back))), timeline->height() / 2));
    ASSERT_GE(f.window->shownRow(), 0) << "clicking the timeline did not scrub";
    const TraceRow &shown = original[size_t(f.window->shownRow())];
    EXPECT_NEAR(shown.t_s, hit.t_s - 2.0, 0.1) << "the scrub landed at t = " << shown.t_s;
    EXPECT_EQ(f.window->simView()->row().tick, shown.tick) << "the world view does not show the scrubbed tick";
    EXPECT_DOUBLE_EQ(f.window->simView()->row().pose.x_m, shown.pose.x_m) << "the robot is not drawn at the scrubbed pose";
    EXPECT_DOUBLE_EQ(f.window->simView()->row().pose.y_m, shown.pose.y_m);

    // Continue from here: a fresh worker replays to the scrubbed tick and runs on; with the same
    // code and inputs it meets the same bump on the same tick, with the same rows all the way.
    ASSERT_TRUE(f.window->continueFromHere());
    ASSERT_TRUE(f.waitStopped()) << "continue from here did not run into the bump again; console: " << f.console();
    const auto &again = f.run()->rows();
    ASSERT_EQ(again.size(), rows.size()) << "after continue from here the run stopped at another tick";
    for (size_t i = 0; i < again.size(); ++i)
        ASSERT_TRUE(sameRow(again[i], original[i])) << "continue from here diverged from the original at tick " << i;
    EXPECT_EQ(f.run()->replayMismatches(), 0u) << "a replayed tick differed from the recorded one";

    // Continue runs on past the bump.
    f.window->debugContinue();
    EXPECT_TRUE(waitFor([&] { return f.run()->rows().size() > original.size() + 20; }, 20000))
        << "Continue did not run on (rows: " << f.run()->rows().size() << ")";
}

TEST(Debugger, EnterStateBreakpointHighlightsTheStateAndFlashesTheTransition)
{
    DebugFixture f(true);
    const QString target = QStringLiteral("TURN");
    EXPECT_TRUE(f.debug()->toggleEnterState(target));
    f.startAndPlay();
    ASSERT_TRUE(f.waitStopped()) << "the run never entered " << target.toStdString() << "; console: " << f.console();
    const auto &rows = f.run()->rows();
    ASSERT_GE(rows.size(), 2u);
    EXPECT_EQ(f.debug()->stateName(rows.back().state), target) << "stopped in another state";
    for (size_t i = 0; i + 1 < rows.size(); ++i)
        ASSERT_NE(f.debug()->stateName(rows[i].state), target) << "the run was already in TURN at tick " << i;
    ks::editor::ChartEditor *chart = f.window->chartEditor();
    const auto &doc = chart->document()->chart();
    EXPECT_EQ(chart->activeState(), doc.nodeByName(target)) << "the chart does not highlight TURN";
    const auto *fired = doc.transition(chart->flashedTransition());
    ASSERT_NE(fired, nullptr) << "no transition is lit on the chart at the stop";
    EXPECT_EQ(doc.node(fired->target)->name, target) << "the lit transition does not lead into TURN";
    EXPECT_EQ(f.window->stateListPanel()->activeState(), rows.back().state) << "the state list marks another state";
    ASSERT_EQ(f.debug()->breakpoints().size(), 1);
    EXPECT_EQ(f.debug()->breakpoints().front().hits, 1u) << "the hit count is not 1 after the first hit";
    EXPECT_TRUE(chart->scene()->breakpointMarks().contains(doc.nodeByName(target)))
        << "the breakpoint is not marked on the diagram";

    // Disabled, it no longer stops the run.
    f.debug()->setEnabled(f.debug()->breakpoints().front().id, false);
    const size_t at = rows.size();
    f.window->debugContinue();
    EXPECT_TRUE(waitFor([&] { return f.run()->rows().size() > at + 200; }, 20000))
        << "the run did not go on with the breakpoint disabled";
    EXPECT_EQ(f.run()->phase(), RunController::Phase::Running) << "a disabled breakpoint stopped the run";
}

TEST(Debugger, MonitorBreakpointStopsOnTheTickTheRequirementFails)
{
    DebugFixture f(false);
    // Find a requirement this template fails in this world, from an uninterrupted run.
    f.startAndPlay();
    ASSERT_TRUE(waitFor([&] { return f.run()->rows().size() > 600; }, 30000));
    f.run()->pause();
    ks::sim::MonitorContext context;
    context.world = &f.window->worldDocument()->world();
    context.goal = context.world->goal;
    context.controlPeriod_s = ks::sim::controlPeriod(f.run()->runSpec().config.profile);
    context.duration_s = 1e9;
    std::string failing;
    double failedAt = 0;
    for (const auto &info : ks::sim::monitorRegistry()) {
        if (info.group != "requirement")
            continue;
        ks::sim::MonitorSet set;
        std::string error;
        set.add(info.id, {}, &error);
        set.start(context);
        for (const auto &row : f.run()->rows())
            set.observe(row);
        const auto r = set.results().front();
        if (r.verdict == ks::sim::Verdict::Fail && r.failure) {
            failing = info.id;
            failedAt = r.failure->t_s;
            break;
        }
    }
    ASSERT_FALSE(failing.empty()) << "the template fails no requirement in " << kBumpWorld << " within 600 ticks";
    QString error;
    ASSERT_GT(f.debug()->addMonitor(QString::fromStdString(failing), &error), 0) << error.toStdString();
    ASSERT_TRUE(f.run()->rewindTo(0, true));
    ASSERT_TRUE(f.waitStopped()) << "the monitor breakpoint on " << failing << " never stopped the run";
    EXPECT_NEAR(f.run()->rows().back().t_s, failedAt, 1e-9)
        << failing << " failed at t = " << failedAt << " s but the run stopped at t = " << f.run()->rows().back().t_s;
    EXPECT_NE(f.debug()->lastStopText().indexOf(QString::fromStdString(failing)), -1)
        << "the stop message does not name " << failing << ": " << f.debug()->lastStopText().toStdString();
}

TEST(Debugger, ATypoInAConditionIsReportedWithItsColumnAndNothingIsAdded)
{
    DebugFixture f(false);
    BreakpointPanel *panel = f.window->breakpointPanel();
    panel->conditionEdit()->setText("netAngle < -45 && sensors.bumpLeft");
    EXPECT_FALSE(panel->addTypedCondition());
    EXPECT_TRUE(panel->conditionError().contains("column 19")) << "the error does not give the column: "
                                                               << panel->conditionError().toStdString();
    EXPECT_TRUE(f.debug()->breakpoints().isEmpty()) << "a condition that does not compile was added";
    panel->conditionEdit()->setText("netAngle < -45 && sensors.bumps_wheelDrops.bumpLeft");
    EXPECT_TRUE(panel->addTypedCondition()) << panel->conditionError().toStdString();
    EXPECT_EQ(f.debug()->breakpoints().size(), 1);
}

TEST(Debugger, F9OnACaseLineBreaksOnEnteringThatStateAndMarksTheMargin)
{
    DebugFixture f(false);
    ks::editor::CodeEditor *editor = f.window->editor();
    int caseLine = 0;
    QString state;
    for (int i = 0; i < editor->lines() && !caseLine; ++i) {
        const QString text = editor->text(i).trimmed();
        if (text.startsWith("case ") && text.endsWith(':')) {
            caseLine = i + 1;
            state = text.mid(5, text.size() - 6).trimmed();
        }
    }
    ASSERT_GT(caseLine, 0) << "the template has no `case STATE:` line";
    editor->goToLine(caseLine);
    f.window->toggleBreakpointAtCursor();
    ASSERT_EQ(f.debug()->breakpoints().size(), 1) << "F9 on `case " << state.toStdString() << ":` added no breakpoint";
    EXPECT_EQ(f.debug()->breakpoints().front().stateName, state);
    f.window->buildAndRun();
    ASSERT_TRUE(waitFor([&] { return f.run()->phase() == RunController::Phase::Running; }, 60000)) << f.console();
    EXPECT_TRUE(editor->debugMarkLines().contains(caseLine)) << "the margin does not mark line " << caseLine;
}

// "Change the guard, and continue from there": the past stays, the edited chart takes over with
// the old run's variables.
TEST(Debugger, AfterEditingAGuardContinueFromHereKeepsThePastAndRunsTheNewCode)
{
    DebugFixture f(true);
    QString error;
    ASSERT_GT(f.debug()->addCondition(kBumpCondition, &error), 0) << error.toStdString();
    f.startAndPlay();
    ASSERT_TRUE(f.waitStopped()) << "the run never bumped; console: " << f.console();
    const auto original = f.run()->rows();
    const TraceRow hit = original.back();
    size_t back = 0;
    while (back + 1 < original.size() && original[back].t_s < hit.t_s - 2.0)
        ++back;
    // From there, the first tick where it drives towards the box (it may still be turning).
    while (back + 1 < original.size() && f.debug()->stateName(original[back].state) != "DRIVE")
        ++back;
    ASSERT_LT(back + 5, original.size()) << "the robot was not driving shortly before the bump";
    f.window->scrubTo(int(back));

    // Turn after 50 mm instead of the side length, then continue from the scrubbed tick.
    ks::editor::ChartEditor *chart = f.window->chartEditor();
    ks::editor::ChartDocument *doc = chart->document();
    QString turn;
    for (const auto &t : doc->chart().transitions)
        if (doc->chart().node(t.target)->name == "TURN" && doc->chart().node(t.source)->name == "DRIVE")
            turn = t.id;
    ASSERT_FALSE(turn.isEmpty()) << "the template chart has no DRIVE -> TURN transition";
    ASSERT_TRUE(doc->setField(turn, ks::editor::ChartField::Guard, "abs(netDistance - distanceAtManeuverStart) >= 50"));
    for (const auto &bp : f.debug()->breakpoints())
        f.debug()->remove(bp.id);
    f.debug()->toggleEnterState("TURN");
    ASSERT_TRUE(f.window->continueFromHere());
    ASSERT_TRUE(waitFor([&] { return !f.run()->lastSwapReport().isEmpty() && !f.run()->resyncing() &&
                                     f.run()->phase() == RunController::Phase::Paused &&
                                     f.run()->rows().size() > back + 1; }, 60000))
        << "the edited chart never entered TURN; console: " << f.console();
    const auto &rows = f.run()->rows();
    for (size_t i = 0; i <= back; ++i)
        ASSERT_TRUE(sameRow(rows[i], original[i])) << "the past changed at tick " << i << " after continue from here";
    EXPECT_EQ(f.debug()->stateName(rows.back().state), "TURN");
    EXPECT_LT(rows.size(), original.size()) << "the edited guard did not turn before the original run bumped";
    EXPECT_NE(f.debug()->stateName(original[rows.size() - 1].state), "TURN")
        << "the original run was turning at that tick too: the edit made no difference";
    EXPECT_TRUE(f.run()->lastSwapReport().contains("distanceAtManeuverStart"))
        << "the hot swap did not carry the chart variable over: " << f.run()->lastSwapReport().toStdString();
    EXPECT_NE(f.console().find("Edited controller runs from tick " + std::to_string(original[back].tick + 1)),
              std::string::npos)
        << "the console does not say from which tick the edited chart runs: " << f.console();
}

// A source-line breakpoint in hand-written C: gdb on the worker stops at the line; the editor
// shows it, the variables table has the controller's state; Step over and Continue go on.
TEST(Debugger, ASourceLineBreakpointStopsTheControllerUnderGdbAtThatLine)
{
    DebugFixture f(false);
    ks::editor::CodeEditor *editor = f.window->editor();
    int line = 0;
    for (int i = 0; i + 1 < editor->lines() && !line; ++i)
        if (editor->text(i).trimmed() == "case DRIVE:")
            line = i + 2;   // the first statement of DRIVE
    ASSERT_GT(line, 0) << "the template has no `case DRIVE:`";
    editor->toggleBreakpoint(line);
    SourceDebugger *gdb = f.window->sourceDebugger();
    ASSERT_NE(gdb, nullptr) << "this build has no gdb support";
    ASSERT_TRUE(gdb->wanted());
    f.window->buildAndRun();
    ASSERT_TRUE(waitFor([&] { return gdb->isAttached(); }, 60000)) << "gdb did not attach; console: " << f.console();
    ks::app::test::clickPlay(f.window->simView());
    ASSERT_TRUE(waitFor([&] { return gdb->stoppedInSource(); }, 60000))
        << "the controller never stopped at line " << line << "; console: " << f.console();
    EXPECT_EQ(gdb->stopLine(), line) << "stopped at another line";
    EXPECT_EQ(editor->executionLine(), line) << "the editor does not mark the stopped line";
    EXPECT_EQ(f.run()->phase(), RunController::Phase::Paused) << "the run did not pause at the source breakpoint";
    EXPECT_TRUE(f.window->variablesPanel()->value("static state").contains("DRIVE"))
        << "the variables table does not show state = DRIVE: "
        << f.window->variablesPanel()->value("static state").toStdString();
    const size_t rows = f.run()->rows().size();

    f.window->stepTick();   // F10 at a line: step over it
    ASSERT_TRUE(waitFor([&] { return gdb->stoppedInSource(); }, 30000)) << "Step over did not stop again";
    EXPECT_GT(gdb->stopLine(), line) << "Step over did not move past line " << line;

    f.window->debugContinue();   // F5: on to the next tick's stop at the same line
    ASSERT_TRUE(waitFor([&] { return gdb->stoppedInSource() && f.run()->rows().size() > rows; }, 30000))
        << "Continue did not run to the next tick's stop";
    EXPECT_EQ(gdb->stopLine(), line);
    EXPECT_TRUE(f.console().find("gdb attached") != std::string::npos) << "the console does not report gdb";
}
