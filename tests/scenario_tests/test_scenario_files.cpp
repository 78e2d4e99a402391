// test_scenario_files.cpp - scenario files: every loader error names file, line and field (with a
// "did you mean"), steps are judged over rows as documented, and injections reach the controller.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <unistd.h>

#include "ks/sim/debug/state_probe.h"
#include "ks/sim/scenario_propose.h"
#include "ks/sim/scenario_test.h"

namespace fs = std::filesystem;
using namespace ks::sim;

namespace {

const std::string kSrc = KS_TEST_SOURCE_DIR;

/** A scenario document around `steps` (a JSON list), with optional extra top-level members. */
std::string doc(const std::string &steps, const std::string &extra = "")
{
    return "{\n  \"format\": \"kobuki-studio-scenario\",\n  \"version\": 1,\n  \"name\": \"t\",\n"
           "  \"duration_s\": 5,\n" +
           extra + "  \"steps\": " + steps + "\n}\n";
}

/** Parses text that must fail; returns the single (first) diagnostic. */
Diagnostic firstError(const std::string &text)
{
    Diagnostics d;
    auto sc = parseTestScenario(text, "my.scenario.json", d, false);
    EXPECT_FALSE(sc.has_value()) << "the scenario loaded although it is wrong:\n" << text;
    if (d.empty()) {
        ADD_FAILURE() << "no diagnostic for:\n" << text;
        return {};
    }
    EXPECT_EQ(d.front().file, "my.scenario.json");
    return d.front();
}

TEST(ScenarioLoader, ReadsEveryStepKind)
{
    Diagnostics d;
    auto sc = parseTestScenario(doc(R"([
    {"id": "play", "press": "B0", "at_ms": 1000, "hold_ms": 250},
    {"release": "B1", "at_ms": 3000},
    {"id": "bump", "after": "play", "at_ms": 500, "inject": "bumpLeft", "for_ms": 200},
    {"inject": "pickUp"},
    {"accel": {"x": 0.5, "y": 0, "z": 0.8}, "for_ms": 2000},
    {"id": "turns", "after": "bump", "expect": "state == 3", "within_ms": 500},
    {"after": "turns", "expect": "netAngle > 80", "always_ms": 100},
    {"expect": "sensors.cliffLeft", "never": true}
  ])", "  \"profile\": \"cybersim\",\n  \"seed\": 7,\n"), "my.scenario.json", d, false);
    ASSERT_TRUE(sc) << (d.empty() ? "" : d.front().format());
    ASSERT_EQ(sc->steps.size(), 8u);
    EXPECT_EQ(sc->profile, KS_PROFILE_CYBERSIM);
    EXPECT_EQ(sc->seed, 7u);
    EXPECT_EQ(sc->steps[0].kind, StepKind::Press);
    EXPECT_DOUBLE_EQ(sc->steps[0].at_s, 1.0);
    EXPECT_DOUBLE_EQ(sc->steps[0].hold_s, 0.25);
    EXPECT_EQ(sc->steps[1].kind, StepKind::Release);
    EXPECT_EQ(sc->steps[1].button, 1);
    EXPECT_EQ(sc->steps[1].id, "step 2");
    EXPECT_EQ(sc->steps[2].inject, InjectKind::BumpLeft);
    EXPECT_EQ(sc->steps[2].afterIndex, 0);
    EXPECT_DOUBLE_EQ(sc->steps[2].for_s, 0.2);
    EXPECT_EQ(sc->steps[3].inject, InjectKind::PickUp);
    EXPECT_EQ(sc->steps[4].inject, InjectKind::Accel);
    EXPECT_DOUBLE_EQ(sc->steps[4].accel.x, 0.5);
    EXPECT_EQ(sc->steps[5].mode, ExpectMode::Within);
    EXPECT_DOUBLE_EQ(sc->steps[5].window_s, 0.5);
    EXPECT_EQ(sc->steps[6].mode, ExpectMode::Always);
    EXPECT_EQ(sc->steps[7].mode, ExpectMode::Never);
    EXPECT_LT(sc->steps[7].window_s, 0.0);
    EXPECT_EQ(sc->expectations(), 3);
}

TEST(ScenarioLoader, UnknownStepKindSaysDidYouMean)
{
    const Diagnostic e = firstError(doc("[\n    {\"expcet\": \"state == 1\", \"within_ms\": 100}\n  ]"));
    EXPECT_EQ(e.line, 7);
    EXPECT_EQ(e.field, "steps[0]");
    EXPECT_NE(e.hint.find("did you mean \"expect\"?"), std::string::npos) << e.format();
}

TEST(ScenarioLoader, UnknownInjectionSaysDidYouMean)
{
    const Diagnostic e = firstError(doc("[\n    {\"inject\": \"bumpleft\"}\n  ]"));
    EXPECT_EQ(e.line, 7);
    EXPECT_EQ(e.field, "steps[0].inject");
    EXPECT_NE(e.message.find("unknown injection \"bumpleft\""), std::string::npos);
    EXPECT_NE(e.hint.find("did you mean \"bumpLeft\"?"), std::string::npos) << e.format();
}

TEST(ScenarioLoader, UnknownAfterIdSaysDidYouMean)
{
    const Diagnostic e = firstError(doc(
        "[\n    {\"id\": \"play\", \"press\": \"B0\"},\n    {\"after\": \"pley\", \"expect\": \"1\", \"within_ms\": 1}\n  ]"));
    EXPECT_EQ(e.line, 8);
    EXPECT_EQ(e.field, "steps[1].after");
    EXPECT_NE(e.hint.find("did you mean \"play\"?"), std::string::npos) << e.format();
}

TEST(ScenarioLoader, AfterMustNameAnEarlierStep)
{
    const Diagnostic e = firstError(doc(
        "[\n    {\"after\": \"later\", \"press\": \"B0\"},\n    {\"id\": \"later\", \"press\": \"B0\"}\n  ]"));
    EXPECT_EQ(e.line, 7);
    EXPECT_EQ(e.field, "steps[0].after");
}

TEST(ScenarioLoader, UnknownKeyInAStepSaysDidYouMean)
{
    const Diagnostic e = firstError(doc("[\n    {\"press\": \"B0\", \"hold\": 250}\n  ]"));
    EXPECT_EQ(e.line, 7);
    EXPECT_EQ(e.field, "steps[0].hold");
    EXPECT_NE(e.hint.find("hold_ms"), std::string::npos) << e.format();
}

TEST(ScenarioLoader, BadButtonAndMissingWindow)
{
    Diagnostic e = firstError(doc("[\n    {\"press\": \"B3\"}\n  ]"));
    EXPECT_EQ(e.field, "steps[0].press");
    EXPECT_EQ(e.line, 7);
    e = firstError(doc("[\n    {\"expect\": \"state == 1\"}\n  ]"));
    EXPECT_EQ(e.field, "steps[0]");
    EXPECT_NE(e.message.find("within_ms"), std::string::npos);
    e = firstError(doc("[\n    {\"expect\": \"1\", \"within_ms\": 5, \"always\": true}\n  ]"));
    EXPECT_NE(e.message.find("more than one"), std::string::npos);
}

TEST(ScenarioLoader, TopLevelErrors)
{
    Diagnostic e = firstError("{\"format\": \"kobuki-studio-scenario\", \"version\": 2, \"name\": \"x\", "
                              "\"duration_s\": 1, \"steps\": []}");
    EXPECT_EQ(e.field, "version");
    e = firstError(doc("[]", "  \"profle\": \"robot\",\n"));
    EXPECT_EQ(e.field, "profle");
    EXPECT_EQ(e.line, 6);
    EXPECT_NE(e.hint.find("profile"), std::string::npos);
    e = firstError("{\"format\": \"kobuki-studio-scenario\", \"version\": 1, \"name\": \"x\", \"steps\": []}");
    EXPECT_NE(e.message.find("duration_s"), std::string::npos) << e.format();
    e = firstError("{\"format\": \"kobuki-studio-scenario\",\n \"version\": 1,,}");
    EXPECT_EQ(e.line, 2);
}

TEST(ScenarioLoader, UnknownWorld)
{
    Diagnostics d;
    EXPECT_FALSE(parseTestScenario(doc("[]", "  \"world\": \"emptyy\",\n"), "w.json", d, true));
    ASSERT_FALSE(d.empty());
    EXPECT_EQ(d.front().field, "world");
    EXPECT_EQ(d.front().line, 6);
}

TEST(ScenarioConditions, UnknownNameIsAnErrorAtTheConditionWithDidYouMean)
{
    Diagnostics d;
    auto sc = parseTestScenario(doc("[\n    {\"expect\": \"state == TUR\", \"within_ms\": 100}\n  ]"), "c.json", d, false);
    ASSERT_TRUE(sc);
    debug::ExprOptions names;
    names.stateNames = {"DRIVE", "TURN"};
    EXPECT_FALSE(checkConditions(*sc, names, d));
    ASSERT_EQ(d.size(), 1u);
    EXPECT_EQ(d[0].file, "c.json");
    EXPECT_EQ(d[0].line, 7);
    EXPECT_EQ(d[0].field, "steps[0].expect");
    EXPECT_NE(d[0].message.find("did you mean TURN"), std::string::npos) << d[0].format();
    EXPECT_EQ(d[0].column, 26) << "the column of TUR in the file";
}

/** Rows 0.1 s apart whose state follows `states`. */
std::vector<TraceRow> rowsOfStates(const std::vector<int32_t> &states)
{
    std::vector<TraceRow> rows;
    for (size_t i = 0; i < states.size(); ++i) {
        TraceRow r;
        r.tick = uint32_t(i);
        r.t_s = 0.1 * double(i);
        r.state = states[i];
        rows.push_back(r);
    }
    return rows;
}

TEST(ScenarioJudge, WithinAlwaysNeverAndChaining)
{
    Diagnostics d;
    auto sc = parseTestScenario(doc(R"([
    {"id": "a", "expect": "state == 1", "within_ms": 250},
    {"id": "b", "after": "a", "expect": "state == 2", "within_ms": 150},
    {"id": "c", "after": "a", "expect": "state != 0", "always_ms": 300},
    {"id": "d", "after": "b", "expect": "state == 0", "never_ms": 200},
    {"id": "e", "after": "a", "expect": "state == 3", "within_ms": 200},
    {"after": "e", "expect": "1", "within_ms": 100}
  ])"), "j.json", d, false);
    ASSERT_TRUE(sc) << d.front().format();
    debug::ExprOptions names;
    auto conds = checkConditions(*sc, names, d);
    ASSERT_TRUE(conds);
    // t: 0.0 0.1 0.2 0.3 0.4 0.5 0.6 0.7 0.8
    const auto rows = rowsOfStates({0, 0, 1, 1, 2, 2, 2, 0, 0});
    const auto out = judgeSteps(*sc, *conds, rows, {}, {"IDLE", "A", "B", "C"}, 0.1, "");
    ASSERT_EQ(out.size(), 6u);
    EXPECT_EQ(out[0].status, StepStatus::Passed);
    EXPECT_NEAR(out[0].moment_s, 0.2, 1e-9);
    EXPECT_EQ(out[1].status, StepStatus::Failed) << "state 2 comes 0.2 s after a, not within 150 ms";
    EXPECT_NEAR(out[1].failTime_s, 0.3, 1e-9);
    EXPECT_EQ(out[1].state, "A");
    ASSERT_FALSE(out[1].values.empty());
    EXPECT_EQ(out[1].values[0].name, "state");
    EXPECT_EQ(out[2].status, StepStatus::Passed);
    EXPECT_EQ(out[3].status, StepStatus::Skipped);   // b failed
    EXPECT_EQ(out[4].status, StepStatus::Failed);
    EXPECT_EQ(out[5].status, StepStatus::Skipped);
    EXPECT_NE(out[5].message.find("'e' failed"), std::string::npos);
}

TEST(ScenarioJudge, AlwaysReportsTheFirstTickThatBreaksIt)
{
    Diagnostics d;
    auto sc = parseTestScenario(doc(R"([{"expect": "state != 0", "at_ms": 200, "always": true}])"), "j.json", d, false);
    ASSERT_TRUE(sc);
    debug::ExprOptions names;
    auto conds = checkConditions(*sc, names, d);
    const auto rows = rowsOfStates({0, 0, 1, 1, 2, 0, 2});
    const auto out = judgeSteps(*sc, *conds, rows, {}, {"IDLE", "A", "B"}, 0.1, "");
    ASSERT_EQ(out[0].status, StepStatus::Failed);
    EXPECT_NEAR(out[0].failTime_s, 0.5, 1e-9);
    EXPECT_EQ(out[0].failTick, 5u);
    EXPECT_EQ(out[0].state, "IDLE");
}

TEST(ScenarioJudge, WindowPastTheEndOfTheRunFails)
{
    Diagnostics d;
    auto sc = parseTestScenario(doc(R"([{"expect": "state == 9", "within_ms": 5000}])"), "j.json", d, false);
    ASSERT_TRUE(sc);
    debug::ExprOptions names;
    auto conds = checkConditions(*sc, names, d);
    const auto out = judgeSteps(*sc, *conds, rowsOfStates({0, 0, 0}), {}, {}, 0.1, "");
    EXPECT_EQ(out[0].status, StepStatus::Failed);
    EXPECT_NE(out[0].message.find("duration_s"), std::string::npos) << out[0].message;
}

TEST(ScenarioCoverage, CountsInitialStateEntriesAndChanges)
{
    Coverage c;
    c.stateNames = {"INITIAL", "A", "B", "NEVER"};
    c.initialState = 0;
    const auto rows = rowsOfStates({1, 1, 2, 1, 2});
    c.add(rows);
    EXPECT_EQ(c.statesEntered(), 3u);
    EXPECT_EQ(c.statesDeclared(), 4u);
    ASSERT_EQ(c.neverEntered().size(), 1u);
    EXPECT_EQ(c.neverEntered()[0], "NEVER");
    EXPECT_EQ((c.changes[{0, 1}]), 1u);
    EXPECT_EQ((c.changes[{1, 2}]), 2u);
    EXPECT_EQ((c.changes[{2, 1}]), 1u);
    EXPECT_EQ(initialStateOf(kSrc + "/resources/controllers/template.c",
                             debug::stateNamesOfFile(kSrc + "/resources/controllers/template.c")),
              0);
}

TEST(ScenarioInjection, TheControllerSeesTheInjectedSensors)
{
    KobukiSensors_t s{};
    accelerometer_t a{0, 0, 1};
    const std::vector<SensorInjection> in = {{InjectKind::BumpLeft, 1.0, 1.2, {}},
                                             {InjectKind::PickUp, 2.0, 2.5, {}},
                                             {InjectKind::Accel, 3.0, 4.0, {0.5, 0.0, 0.8}}};
    applyInjections(in, 0.9, s, a);
    EXPECT_FALSE(s.bumps_wheelDrops.bumpLeft);
    applyInjections(in, 1.0, s, a);
    EXPECT_TRUE(s.bumps_wheelDrops.bumpLeft);
    s = {};
    applyInjections(in, 1.2, s, a);
    EXPECT_FALSE(s.bumps_wheelDrops.bumpLeft) << "the window is [from, to)";
    applyInjections(in, 2.1, s, a);
    EXPECT_TRUE(s.bumps_wheelDrops.wheeldropLeft && s.bumps_wheelDrops.wheeldropRight);
    EXPECT_TRUE(s.cliffLeft && s.cliffCenter && s.cliffRight);
    applyInjections(in, 3.5, s, a);
    EXPECT_DOUBLE_EQ(a.x, 0.5);
}

} // namespace

namespace {

TEST(ScenarioChartModel, ReadsSuperstatesAndTransitionsFromTheGeneratedAnchors)
{
    const std::string c = kSrc + "/tests/editor/golden/template.c";
    const auto names = debug::stateNamesOfFile(c);
    const auto model = chartModelOfGeneratedC(c, names);
    ASSERT_TRUE(model);
    ASSERT_EQ(model->superstates.size(), 1u);
    EXPECT_EQ(model->superstates[0].name, "RUNNING");
    EXPECT_EQ(model->superstates[0].leaves.size(), 2u);
    ASSERT_EQ(model->transitions.size(), 7u);
    const ChartTransition *t7 = nullptr;
    for (const auto &t : model->transitions)
        if (t.id == "T7")
            t7 = &t;
    ASSERT_TRUE(t7);
    EXPECT_EQ(t7->label, "UNPAUSE_WAIT_BUTTON_RELEASE -> history of RUNNING");
    EXPECT_EQ(t7->to.size(), 2u) << "the history may resume DRIVE or TURN";
    // Hand-written C has no anchors: no chart model.
    EXPECT_FALSE(chartModelOfGeneratedC(kSrc + "/resources/controllers/template.c", names));

    Coverage cov;
    cov.stateNames = names;
    cov.changes[{4, 5}] = 2;   // DRIVE -> TURN
    const TransitionCoverage tc = transitionCoverage(cov, *model);
    EXPECT_EQ(tc.takenCount(), 1u);
}

} // namespace

namespace {

const ChartTransition *transition(const ChartModel &m, const std::string &id)
{
    for (const auto &t : m.transitions)
        if (t.id == id)
            return &t;
    return nullptr;
}

TEST(ScenarioChartModel, ReadsGuardsTimersTargetsAndHistoriesFromTheGeneratedC)
{
    const std::string c = kSrc + "/tests/editor/golden/template.c";
    const auto names = debug::stateNamesOfFile(c);
    const auto model = chartModelOfGeneratedC(c, names);
    ASSERT_TRUE(model);
    EXPECT_EQ(model->superstates[0].historyVariable, "unpausedState");
    EXPECT_EQ(debug::stateName(model->superstates[0].historyDefault, names), "DRIVE");
    const ChartTransition *t8 = transition(*model, "T8"), *t7 = transition(*model, "T7"), *t4 = transition(*model, "T4"),
                          *t9 = transition(*model, "T9");
    ASSERT_TRUE(t8 && t7 && t4 && t9);
    EXPECT_EQ(t8->source, "RUNNING");
    EXPECT_EQ(t8->guard, "sensors.buttons.B0") << "the superstate test is not part of the guard";
    EXPECT_EQ(t8->condition, "KS_IN_RUNNING(state) && (sensors.buttons.B0)");
    EXPECT_GT(t8->conditionLine, 0);
    EXPECT_EQ(t8->savesHistory, std::vector<std::string>{"unpausedState"});
    EXPECT_EQ(debug::stateName(t8->targetLeaf, names), "PAUSE_WAIT_BUTTON_RELEASE");
    EXPECT_EQ(t7->guard, "!sensors.buttons.B0");
    EXPECT_EQ(t7->targetHistory, "unpausedState");
    EXPECT_EQ(t7->targetLeaf, -1);
    EXPECT_EQ(t4->guard, "") << "INITIAL's only way out has no condition";
    EXPECT_EQ(t4->condition, "");
    EXPECT_EQ(debug::stateName(t4->targetLeaf, names), "UNPAUSE_WAIT_BUTTON_PRESS");
    EXPECT_EQ(t9->guard, "abs(netDistance - distanceAtManeuverStart) >= SIDE_LENGTH_MM");

    const std::string pr = kSrc + "/tests/editor/golden/pause_resume.c";
    const auto prNames = debug::stateNamesOfFile(pr);
    const auto prModel = chartModelOfGeneratedC(pr, prNames);
    ASSERT_TRUE(prModel);
    const ChartTransition *backUp = transition(*prModel, "T7"), *giveUp = transition(*prModel, "T9");
    ASSERT_TRUE(backUp && giveUp);
    EXPECT_DOUBLE_EQ(backUp->after_s, 0.8);
    EXPECT_EQ(backUp->guard, "") << "an after(800 ms) timer alone is no guard";
    EXPECT_EQ(backUp->condition, "timeInState_ms >= 800u");
    EXPECT_DOUBLE_EQ(giveUp->after_s, 3.0);
    EXPECT_EQ(giveUp->priority, 2);
}

TEST(ScenarioPropose, ReadsTheInputsAGuardNeeds)
{
    GuardInputs g = inputsForGuard("sensors.buttons.B0");
    EXPECT_TRUE(g.known);
    EXPECT_EQ(g.press, std::vector<int>{0});
    g = inputsForGuard("!(sensors.buttons.B2)");
    EXPECT_TRUE(g.known);
    EXPECT_EQ(g.release, std::vector<int>{2});
    g = inputsForGuard("sensors.bumps_wheelDrops.bumpLeft || sensors.bumps_wheelDrops.bumpCenter");
    ASSERT_TRUE(g.known);
    ASSERT_EQ(g.inject.size(), 1u) << "the first alternative is enough";
    EXPECT_EQ(g.inject[0], InjectKind::BumpLeft);
    g = inputsForGuard("(sensors.cliffRight == true) && sensors.buttons.B1 && !sensors.bumps_wheelDrops.wheeldropLeft");
    ASSERT_TRUE(g.known);
    EXPECT_EQ(g.inject, std::vector<InjectKind>{InjectKind::CliffRight});
    EXPECT_EQ(g.press, std::vector<int>{1});
    // Not inputs a scenario sets: not known (the skeleton marks it todo), never a guess.
    EXPECT_FALSE(inputsForGuard("abs(netAngle - angleAtTurnStart) >= TURN_AWAY_DEG").known);
    EXPECT_FALSE(inputsForGuard("sensors.buttons.B0 && turns > 3").known);
    EXPECT_FALSE(inputsForGuard("sensors.buttons.B0 && !sensors.buttons.B0").known);
    EXPECT_FALSE(inputsForGuard("sensors.buttons.B0 == 2").known);
    // An alternative that is understood wins over one that is not.
    g = inputsForGuard("netAngle > 80 || sensors.bumps_wheelDrops.bumpRight");
    ASSERT_TRUE(g.known);
    EXPECT_EQ(g.inject, std::vector<InjectKind>{InjectKind::BumpRight});
}

TEST(ScenarioPropose, ShortestPathsOverTheTemplateChartGiveLoadableSkeletons)
{
    const std::string c = kSrc + "/tests/editor/golden/template.c";
    const auto names = debug::stateNamesOfFile(c);
    const auto model = chartModelOfGeneratedC(c, names);
    ASSERT_TRUE(model);
    ProposeOptions o;
    o.stateNames = names;
    o.initialState = initialStateOf(c, names);
    ASSERT_EQ(debug::stateName(o.initialState, names), "INITIAL");
    Coverage none;
    none.stateNames = names;
    const ProposeResult r = proposeScenarios(*model, none, o);
    EXPECT_TRUE(r.unreachable.empty());
    std::map<std::string, std::vector<std::string>> paths;
    for (const auto &p : r.scenarios)
        paths[p.name] = p.path;
    // Every state but the initial one, then the transitions no path took.
    EXPECT_EQ(paths.size(), 7u);
    EXPECT_EQ(paths["reach-UNPAUSE_WAIT_BUTTON_PRESS"], (std::vector<std::string>{"T4"}));
    EXPECT_EQ(paths["reach-DRIVE"], (std::vector<std::string>{"T4", "T6", "T7"})) << "the history's default";
    EXPECT_EQ(paths["reach-PAUSE_WAIT_BUTTON_RELEASE"], (std::vector<std::string>{"T4", "T6", "T7", "T8"}));
    EXPECT_EQ(paths["take-T5"], (std::vector<std::string>{"T4", "T6", "T7", "T8", "T5"}));
    EXPECT_EQ(paths["take-T10"], (std::vector<std::string>{"T4", "T6", "T7", "T9", "T10"}));
    EXPECT_FALSE(paths.count("reach-INITIAL")) << "every run enters the initial state";
    debug::ExprOptions exprNames;
    exprNames.stateNames = names;
    for (const auto &p : r.scenarios) {
        Diagnostics d;
        const auto sc = parseTestScenario(p.json, p.name + ".scenario.json", d);
        ASSERT_TRUE(sc) << p.json << (d.empty() ? "" : d[0].format());
        EXPECT_EQ(sc->name, p.name);
        EXPECT_TRUE(checkConditions(*sc, exprNames, d)) << p.json;
        int todos = 0;
        for (const auto &s : sc->steps)
            todos += !s.todo.empty();
        EXPECT_EQ(todos, p.todos) << p.json;
        EXPECT_EQ(sc->steps.back().condition.rfind("state == ", 0), 0u) << "a path ends on its goal";
    }
    // reach-PAUSE_WAIT_BUTTON_RELEASE: press B0, release it, press again; no guesses.
    for (const auto &p : r.scenarios) {
        if (p.name != "reach-PAUSE_WAIT_BUTTON_RELEASE")
            continue;
        {
            EXPECT_EQ(p.todos, 0);
            Diagnostics d;
            const auto sc = parseTestScenario(p.json, "x.json", d);
            ASSERT_TRUE(sc);
            std::string kinds;
            for (const auto &s : sc->steps)
                kinds += s.kind == StepKind::Press ? "P" : s.kind == StepKind::Release ? "R" : "e";
            EXPECT_EQ(kinds, "ePeRePe");
        }
    }
    // The square's guards read netDistance and netAngle: marked todo.
    for (const auto &p : r.scenarios) {
        if (p.name == "take-T10") {
            EXPECT_EQ(p.todos, 2);
        }
    }

    // Everything covered: nothing to propose.
    Coverage all = none;
    for (size_t i = 0; i < names.size(); ++i)
        all.entered[int32_t(i)] = 1;
    for (const auto &t : model->transitions)
        all.changes[{t.from[0], t.to[0]}] = 1;
    const ProposeResult full = proposeScenarios(*model, all, o);
    EXPECT_TRUE(full.scenarios.empty()) << full.scenarios.size() << " proposed, first " << full.scenarios[0].name;
}

TEST(ScenarioPropose, HandWrittenCGetsOneTodoExpectationPerNeverEnteredState)
{
    const std::string c = kSrc + "/resources/controllers/template.c";
    const auto names = debug::stateNamesOfFile(c);
    ProposeOptions o;
    o.stateNames = names;
    o.initialState = initialStateOf(c, names);
    Coverage cov;
    cov.stateNames = names;
    cov.entered[o.initialState] = 1;
    const ProposeResult r = proposeForStates(cov, o);
    ASSERT_EQ(r.scenarios.size(), names.size() - 1);
    for (const auto &p : r.scenarios) {
        Diagnostics d;
        const auto sc = parseTestScenario(p.json, "x.json", d);
        ASSERT_TRUE(sc) << p.json;
        ASSERT_EQ(sc->steps.size(), 1u);
        EXPECT_NE(sc->steps[0].todo.find("hand-written C"), std::string::npos);
    }
}

} // namespace

namespace {

std::string slurp(const std::string &path)
{
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

size_t transitionIndex(const ChartModel &m, const std::string &id)
{
    for (size_t i = 0; i < m.transitions.size(); ++i)
        if (m.transitions[i].id == id)
            return i;
    return m.transitions.size();
}

TEST(ScenarioConditionProbe, WrapsEachConditionWhereTheGeneratedCTestsIt)
{
    const std::string c = kSrc + "/tests/editor/golden/template.c";
    const auto names = debug::stateNamesOfFile(c);
    const auto model = chartModelOfGeneratedC(c, names);
    ASSERT_TRUE(model);
    std::string error;
    const auto probe = instrumentConditions(slurp(c), *model, &error);
    ASSERT_TRUE(probe) << error;
    EXPECT_EQ(probe->transitionOfBit.size(), 6u) << "every transition but INITIAL's unconditional T4";
    EXPECT_EQ(probe->variables, (std::vector<std::string>{"ks_probeEvaluated0", "ks_probeHeld0"}));
    EXPECT_NE(probe->source.find("if (KS_IN_RUNNING(state) && ks_probe(0u, ((sensors.buttons.B0)) ? 1 : 0)) {"),
              std::string::npos) << probe->source;
    EXPECT_NE(probe->source.find("if (ks_probe(1u, (!sensors.buttons.B0) ? 1 : 0)) {"), std::string::npos);
    EXPECT_NE(probe->source.find("/* ---- Transitions: at most one per call; superstates first, then by priority ---- */\n"
                                 "    ks_probeEvaluated0 = 0;\n    ks_probeHeld0 = 0;\n"),
              std::string::npos) << "cleared at the start of each call";
    // A model that does not match the text is refused, not guessed.
    ChartModel wrong = *model;
    wrong.transitions[0].conditionLine += 1;
    EXPECT_FALSE(instrumentConditions(slurp(c), wrong, &error));
    EXPECT_NE(error.find("T8"), std::string::npos) << error;
}

TEST(ScenarioConditionProbe, ChangesNothingInTheRunAndCountsEachFiringExactly)
{
    const std::string golden = kSrc + "/tests/editor/golden/template.c";
    const auto names = debug::stateNamesOfFile(golden);
    const auto model = chartModelOfGeneratedC(golden, names);
    ASSERT_TRUE(model);
    std::string error;
    const auto probe = instrumentConditions(slurp(golden), *model, &error);
    ASSERT_TRUE(probe) << error;
    const fs::path dir = fs::temp_directory_path() / ("ks-probe-test-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir / "plain");
    fs::create_directories(dir / "probe");
    fs::copy_file(golden, dir / "plain" / "kobukiNavigationStatechart.c");
    std::ofstream(dir / "probe" / "kobukiNavigationStatechart.c") << probe->source;
    ControllerBuild plain = buildController((dir / "plain" / "kobukiNavigationStatechart.c").string());
    ControllerBuild probed = buildController((dir / "probe" / "kobukiNavigationStatechart.c").string());
    ASSERT_TRUE(plain.ok && probed.ok);
    Diagnostics d;
    const auto scenario = loadTestScenario(kSrc + "/resources/scenarios/template-pause-resume.scenario.json", d);
    ASSERT_TRUE(scenario);
    TestRunOptions opts;
    opts.exprOptions.stateNames = names;
    opts.initialState = initialStateOf(golden, names);
    const auto conditions = checkConditions(*scenario, opts.exprOptions, d);
    ASSERT_TRUE(conditions);
    const TestRunResult a = runTestScenario(plain, *scenario, *conditions, opts);
    opts.conditionProbe = &*probe;
    const TestRunResult b = runTestScenario(probed, *scenario, *conditions, opts);
    discardBuild(plain);
    discardBuild(probed);
    fs::remove_all(dir);
    ASSERT_TRUE(a.error.empty() && b.error.empty()) << a.error << b.error;
    EXPECT_TRUE(a.ok() && b.ok());
    ASSERT_EQ(a.outcome.rows.size(), b.outcome.rows.size());
    for (size_t i = 0; i < a.outcome.rows.size(); ++i) {
        const TraceRow &x = a.outcome.rows[i], &y = b.outcome.rows[i];
        ASSERT_TRUE(x.state == y.state && x.leftCmd_mm_s == y.leftCmd_mm_s && x.rightCmd_mm_s == y.rightCmd_mm_s &&
                    x.pose.x_m == y.pose.x_m && x.pose.y_m == y.pose.y_m)
            << "the probed controller differs at tick " << x.tick;
    }
    // Every firing of a probed transition is one state change; the unprobed T4 is read off the changes.
    const Coverage &cov = b.coverage;
    ASSERT_EQ(cov.conditionHeld.size(), model->transitions.size());
    const size_t t9 = transitionIndex(*model, "T9"), t8 = transitionIndex(*model, "T8"), t4 = transitionIndex(*model, "T4");
    EXPECT_EQ(cov.conditionHeld[t9], (cov.changes.at({4, 5})));   // DRIVE -> TURN
    EXPECT_GT(cov.conditionHeld[t8], 0u) << "the scenario pauses";
    EXPECT_GT(cov.conditionEvaluated[t8], cov.conditionHeld[t8]) << "B0 is tested at every call in RUNNING";
    EXPECT_FALSE(cov.conditionProbed[t4]);
    const TransitionCoverage exact = transitionCoverage(cov, *model), byChanges = transitionCoverage(a.coverage, *model);
    EXPECT_EQ(exact.taken, byChanges.taken) << "the template's state changes are unambiguous: both ways agree";
    EXPECT_EQ(exact.taken[t4], 1u);
}

TEST(ScenarioConditionProbe, TellsApartTwoTransitionsBetweenTheSameStates)
{
    const std::string c = kSrc + "/tests/editor/golden/pause_resume.c";
    const auto names = debug::stateNamesOfFile(c);
    const auto model = chartModelOfGeneratedC(c, names);
    ASSERT_TRUE(model);
    int32_t turnAway = -1, drive = -1;
    for (size_t i = 0; i < names.size(); ++i) {
        turnAway = names[i] == "TURN_AWAY" ? int32_t(i) : turnAway;
        drive = names[i] == "DRIVE" ? int32_t(i) : drive;
    }
    Coverage cov;
    cov.stateNames = names;
    cov.changes[{turnAway, drive}] = 2;
    TransitionCoverage t = transitionCoverage(cov, *model);
    const size_t t8 = transitionIndex(*model, "T8"), t9 = transitionIndex(*model, "T9");
    EXPECT_EQ(t.taken[t8] + t.taken[t9], 0u) << "state changes alone cannot tell T8 from T9";
    ASSERT_EQ(t.ambiguous.size(), 1u);
    // With the probe: T8's condition held at both changes, T9's never.
    cov.conditionProbed.assign(model->transitions.size(), false);
    cov.conditionEvaluated.assign(model->transitions.size(), 0);
    cov.conditionHeld.assign(model->transitions.size(), 0);
    for (size_t i = 0; i < model->transitions.size(); ++i)
        cov.conditionProbed[i] = !model->transitions[i].condition.empty();
    cov.conditionHeld[t8] = 2;
    cov.conditionEvaluated[t8] = cov.conditionEvaluated[t9] = 30;
    cov.changesByProbe[{turnAway, drive}] = 2;
    t = transitionCoverage(cov, *model);
    EXPECT_EQ(t.taken[t8], 2u);
    EXPECT_EQ(t.taken[t9], 0u);
    EXPECT_TRUE(t.ambiguous.empty());
}

} // namespace
