// test_suites_reports.cpp - suite files (bundled ones and error messages) and every report format.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "ks/sim/json.h"
#include "ks/sim/grading/grade.h"
#include "ks/sim/grading/portability.h"
#include "ks/sim/grading/reports.h"
#include "ks/sim/grading/suite.h"
#include "trace_builder.h"
#include "xml_check.h"

using namespace ks::sim;
using ks::test::TraceBuilder;

namespace {

std::string allMessages(const Diagnostics &d)
{
    std::string s;
    for (const auto &x : d)
        s += x.format() + "\n";
    return s;
}

const char *kMinimal = R"({
  "format": 1,
  "name": "mini",
  "points": {"R1": 10, "R2c-iii": 5},
  "scenarios": [
    {"name": "one", "world": "empty", "duration": 10, "presses": [{"at": 1}],
     "monitors": ["R1", "R2c-iii"]}
  ]
})";

} // namespace

// ---- bundled suites ----------------------------------------------------------------------------
TEST(BundledSuites, NavigationAndHillLoadWithoutDiagnostics)
{
    std::set<std::string> names;
    for (const auto &s : bundledSuites()) {
        names.insert(s.name);
        Diagnostics d;
        auto suite = loadSuite(s.path, d);
        EXPECT_TRUE(suite) << "the bundled suite " << s.name << " does not load:\n" << allMessages(d);
    }
    EXPECT_TRUE(names.count("navigation")) << "the navigation suite is not bundled";
    EXPECT_TRUE(names.count("hill")) << "the hill suite is not bundled";
}

TEST(BundledSuites, NavigationCoversTheRequiredScenariosWithThreeSeedsEach)
{
    Diagnostics d;
    auto suite = resolveSuite("navigation", d);
    ASSERT_TRUE(suite) << allMessages(d);
    EXPECT_GE(suite->scenarios.size(), 10u);
    std::set<std::string> worlds;
    for (const auto &sc : suite->scenarios) {
        EXPECT_GE(sc.seeds, 3) << "scenario " << sc.name << " runs fewer than 3 seeds";
        EXPECT_FALSE(sc.monitors.empty());
        worlds.insert(sc.world);
        Diagnostics wd;
        EXPECT_TRUE(scenarioWorld(*suite, sc, wd)) << sc.name << ": " << allMessages(wd);
    }
    for (const char *w : {"empty", "obstacle-front", "obstacle-left", "obstacle-right", "two-obstacles", "corner",
                          "table-edge", "angled-edge", "wheel-drop-hole", "obstacle-course"})
        EXPECT_TRUE(worlds.count(w)) << "no scenario uses the world " << w;
    bool pauseInAvoidance = false;
    for (const auto &sc : suite->scenarios)
        pauseInAvoidance = pauseInAvoidance || (sc.world == "obstacle-front" && sc.presses.size() >= 3);
    EXPECT_TRUE(pauseInAvoidance) << "no scenario pauses in the middle of an avoidance manoeuvre";
    // Every requirement monitor counts somewhere and carries points.
    for (const char *id : {"R1", "R2a", "R2b", "R2c-i", "R2c-ii", "R2c-iii", "R2c-iv", "R2c-v", "R3", "R4a", "R4b",
                           "R4c", "R4d", "R4e"}) {
        auto ids = suite->monitorIds();
        EXPECT_NE(std::find(ids.begin(), ids.end(), id), ids.end()) << id << " is never counted";
        EXPECT_GT(suite->points[id], 0.0) << id << " carries no points";
    }
}

// ---- suite errors ------------------------------------------------------------------------------
TEST(SuiteErrors, AMinimalSuiteParses)
{
    Diagnostics d;
    auto suite = parseSuite(kMinimal, "mini.json", d);
    ASSERT_TRUE(suite) << allMessages(d);
    ASSERT_EQ(suite->scenarios.size(), 1u);
    EXPECT_EQ(suite->scenarios[0].seeds, 3) << "seeds default to 3";
    EXPECT_DOUBLE_EQ(suite->scenarios[0].presses[0].hold_s, 0.25);
}

TEST(SuiteErrors, NameTheFileLineAndFieldOfAnUnknownKeyWithASuggestion)
{
    std::string text = kMinimal;
    text.replace(text.find("\"duration\""), 10, "\"duratoin\"");
    Diagnostics d;
    EXPECT_FALSE(parseSuite(text, "mini.json", d));
    const std::string all = allMessages(d);
    EXPECT_NE(all.find("mini.json:6:"), std::string::npos) << "the error should point at line 6:\n" << all;
    EXPECT_NE(all.find("scenarios[0].duratoin"), std::string::npos) << all;
    EXPECT_NE(all.find("did you mean \"duration\""), std::string::npos) << all;
}

TEST(SuiteErrors, RejectUnknownMonitorsAndThresholds)
{
    std::string text = kMinimal;
    text.replace(text.find("\"R2c-iii\"]"), 9, "\"R2c-iiii\"");
    Diagnostics d;
    EXPECT_FALSE(parseSuite(text, "mini.json", d));
    EXPECT_NE(allMessages(d).find("did you mean \"R2c-iii\""), std::string::npos) << allMessages(d);

    std::string t2 = kMinimal;
    t2.replace(t2.find("\"monitors\""), 10, "\"thresholds\": {\"R3\": {\"stopAfter\": 1}}, \"monitors\"");
    Diagnostics d2;
    EXPECT_FALSE(parseSuite(t2, "mini.json", d2));
    EXPECT_NE(allMessages(d2).find("has no threshold \"stopAfter\""), std::string::npos) << allMessages(d2);
    EXPECT_NE(allMessages(d2).find("stopAfter_s"), std::string::npos) << allMessages(d2);
}

TEST(SuiteErrors, ReportBadJsonMissingWorldsAndBadGoals)
{
    Diagnostics d;
    EXPECT_FALSE(parseSuite("{\n  \"format\": 1,\n  \"name\": \"x\",,\n}", "bad.json", d));
    EXPECT_NE(allMessages(d).find("bad.json:3:"), std::string::npos) << allMessages(d);

    std::string noWorld = kMinimal;
    noWorld.replace(noWorld.find("\"empty\""), 7, "\"no-such-world\"");
    Diagnostics d2;
    EXPECT_FALSE(parseSuite(noWorld, "mini.json", d2));
    EXPECT_NE(allMessages(d2).find("scenarios[0].world"), std::string::npos) << allMessages(d2);

    std::string badGoal = kMinimal;
    badGoal.replace(badGoal.find("\"monitors\""), 10, "\"goal\": {\"box\": [1, 1, 0, 2]}, \"monitors\"");
    Diagnostics d3;
    EXPECT_FALSE(parseSuite(badGoal, "mini.json", d3));
    EXPECT_NE(allMessages(d3).find("scenarios[0].goal.box"), std::string::npos) << allMessages(d3);

    Diagnostics d4;
    EXPECT_FALSE(resolveSuite("navigaton", d4));
    EXPECT_NE(allMessages(d4).find("did you mean 'navigation'"), std::string::npos) << allMessages(d4);
}

TEST(SuiteJitter, IsDeterministicPerSeedAndWithinItsBounds)
{
    ScenarioDef sc;
    sc.name = "x";
    sc.jitterXY_m = 0.02;
    sc.jitterYaw_deg = 2.0;
    Pose base{1.0, 2.0, 0.5};
    std::set<double> xs;
    for (uint64_t seed = 1; seed <= 20; ++seed) {
        Pose a = jitteredStart(sc, base, seed), b = jitteredStart(sc, base, seed);
        EXPECT_EQ(a.x_m, b.x_m) << "the same seed must give the same start";
        EXPECT_LE(std::fabs(a.x_m - 1.0), 0.02);
        EXPECT_LE(std::fabs(a.y_m - 2.0), 0.02);
        EXPECT_LE(std::fabs(a.yaw_rad - 0.5), 2.0 * 3.14159265 / 180.0 + 1e-12);
        xs.insert(a.x_m);
    }
    EXPECT_GT(xs.size(), 15u) << "different seeds should give different starts";
}

// ---- reports -----------------------------------------------------------------------------------
namespace {

/** A graded report without the simulator: two scenarios, synthetic traces, one failure. */
GradeReport syntheticReport(const std::string &scenarioName = "push & <shove>")
{
    Diagnostics d;
    auto suite = parseSuite(kMinimal, "mini.json", d);
    EXPECT_TRUE(suite) << allMessages(d);
    SuiteDef s = *suite;
    s.scenarios[0].name = "calm";
    ScenarioDef push = s.scenarios[0];
    push.name = scenarioName;
    s.scenarios.push_back(push);

    GradeReport report;
    report.submission = "student \"A\"";
    report.sourcePath = "/tmp/a.c";
    report.suiteName = s.name;
    report.compiled = true;
    report.scenarios = s.scenarios;
    WorldDef world;
    for (uint64_t seed = 1; seed <= 3; ++seed) {
        TraceBuilder calm;
        calm.run(1.0, 0, 0).press().run(2.0, 100, 100).run(0.3, -100, -100, ks::test::bumpCenter);
        RunOutcome o;
        o.rows = calm.rows();
        report.runs.push_back(evaluateRun(s, s.scenarios[0], world, seed, o));
    }
    for (uint64_t seed = 1; seed <= 3; ++seed) {
        TraceBuilder b;
        b.run(1.0, 0, 0).press().run(2.0, 100, 100).run(seed == 2 ? 1.0 : 0.3, 100, 100, ks::test::bumpCenter);
        RunOutcome o;
        o.rows = b.rows();
        report.runs.push_back(evaluateRun(s, s.scenarios[1], world, seed, o));
    }
    summarize(s, report);
    return report;
}

} // namespace

TEST(Reports, TheSummaryShowsTheTableTheFirstFailingMomentAndTheScore)
{
    GradeReport r = syntheticReport("pushy");
    const std::string text = formatSummary(r);
    EXPECT_NE(text.find("R2c-iii objects"), std::string::npos) << text;
    EXPECT_NE(text.find("F1/3"), std::string::npos) << "one of three seeds failed:\n" << text;
    EXPECT_NE(text.find("pushy, seed 2, t = "), std::string::npos) << text;
    EXPECT_NE(text.find("hint: on a bump, change course at once"), std::string::npos) << text;
    // R1 passed everywhere (10 points), R2c-iii passed 5 of 6 runs (5 x 5/6 points).
    EXPECT_NEAR(r.score, 10.0 + 5.0 * 5.0 / 6.0, 1e-9);
    EXPECT_NE(text.find("Score: 14.2 / 15.0"), std::string::npos) << text;
    EXPECT_FALSE(r.allPassed());
}

TEST(Reports, FailingMomentsNameTheStateFromTheControllersEnum)
{
    GradeReport r = syntheticReport("pushy");
    RequirementSummary *failed = nullptr;
    for (auto &q : r.requirements)
        if (q.firstFailure)
            failed = &q;
    ASSERT_NE(failed, nullptr) << "the synthetic report has a failure";
    failed->firstFailure->evidence.state = 4;
    EXPECT_NE(formatSummary(r).find("state 4"), std::string::npos)
        << "without the enum the state is shown by number:\n" << formatSummary(r);
    r.stateNames = {"INITIAL", "PAUSE_WAIT_BUTTON_RELEASE", "UNPAUSE_WAIT_BUTTON_PRESS",
                    "UNPAUSE_WAIT_BUTTON_RELEASE", "DRIVE", "TURN"};
    EXPECT_NE(formatSummary(r).find("state DRIVE (4)"), std::string::npos)
        << "with the enum the failing moment names the state:\n" << formatSummary(r);
    EXPECT_NE(toGradescopeJson(r).find("state DRIVE (4)"), std::string::npos)
        << "the autograder's output names the state too";
}

TEST(Reports, CoverageOverTheSuiteIsInEveryReport)
{
    GradeReport r = syntheticReport("pushy");
    r.stateNames = {"INITIAL", "DRIVE", "TURN", "BACK_UP"};
    r.initialState = 0;
    // calm's runs drive, pushy's drive and turn; nothing backs up.
    for (auto &run : r.runs) {
        std::vector<TraceRow> rows(3);
        rows[0].state = rows[1].state = 1;
        rows[2].state = run.scenario == "pushy" ? 2 : 1;
        run.coverage.stateNames = r.stateNames;
        run.coverage.initialState = r.initialState;
        run.coverage.add(rows);
    }
    Diagnostics d;
    SuiteDef suite = *parseSuite(kMinimal, "mini.json", d);
    summarize(suite, r);
    EXPECT_EQ(r.coverage.statesEntered(), 3u);
    EXPECT_EQ(r.coverage.changes.at({1, 2}), 3u) << "three pushy runs turned";
    const std::string text = formatSummary(r);
    EXPECT_NE(text.find("Coverage over the suite (6 runs):\n  states entered: 3 of 4 (75 %); never entered: BACK_UP\n"),
              std::string::npos) << text;
    EXPECT_NE(text.find("DRIVE -> TURN x3"), std::string::npos) << text;
    EXPECT_NE(toGradescopeJson(r).find("states entered: 3 of 4 (75 %); never entered: BACK_UP"), std::string::npos)
        << "the autograder's output has it too";
    const std::string xml = toJUnitXml({r});
    std::string error;
    auto root = ks::test::XmlReader(xml).parse(&error);
    ASSERT_TRUE(root) << error << "\n" << xml;
    EXPECT_EQ(ks::test::checkJUnit(*root), "") << xml;
    EXPECT_NE(xml.find("<property name=\"suite_states_never_entered\" value=\"BACK_UP\"/>"), std::string::npos) << xml;
    // calm's own runs entered INITIAL and DRIVE only.
    const size_t calm = xml.find(".calm\" tests=");
    ASSERT_NE(calm, std::string::npos) << xml;
    EXPECT_EQ(xml.find("<property name=\"states_entered\" value=\"2\"/>", calm),
              xml.find("<property name=\"states_entered\"", calm)) << xml;
    json::ParseError e;
    const auto v = json::parse(toJson(r), &e);
    ASSERT_TRUE(v) << e.message;
    EXPECT_EQ(v->find("coverage")->find("states_entered")->number, 3);
    EXPECT_EQ(v->find("runs")->items.at(0).find("coverage")->find("states_entered")->number, 2);
}

TEST(Reports, JUnitXmlFollowsTheSurefireSchemaAndEscapesNames)
{
    GradeReport r = syntheticReport();
    GradeReport broken;
    broken.submission = "bob";
    broken.suiteName = "mini";
    broken.compiled = false;
    broken.compilerOutput = "a.c:3:1: error: expected ';' before '}' token & <more>";
    broken.diagnostics.push_back({Severity::Error, "a.c", 3, 1, "", "expected ';' before '}' token", ""});
    const std::string xml = toJUnitXml({r, broken});
    std::string error;
    auto root = ks::test::XmlReader(xml).parse(&error);
    ASSERT_TRUE(root) << "the JUnit report is not well-formed XML: " << error << "\n" << xml;
    EXPECT_EQ(ks::test::checkJUnit(*root), "") << xml;
    // One testcase per scenario x requirement: 2 scenarios x 2 monitors + the compile error.
    EXPECT_EQ(root->attrs["tests"], "5");
    EXPECT_EQ(root->attrs["failures"], "1");
    EXPECT_EQ(root->attrs["errors"], "1");
    bool sawEscapedName = false;
    for (const auto &suite : root->children)
        sawEscapedName = sawEscapedName || suite->attrs["name"] == "student \"A\".push & <shove>";
    EXPECT_TRUE(sawEscapedName) << "names with & < > \" must round-trip through XML escaping";
}

TEST(Reports, GradescopeResultsHaveTheDocumentedKeysAndTypes)
{
    GradeReport r = syntheticReport();
    r.wall_s = 0.5;
    ks::sim::json::ParseError perr;
    auto doc = ks::sim::json::parse(toGradescopeJson(r), &perr);
    ASSERT_TRUE(doc) << "results.json is not JSON: " << perr.message;
    ASSERT_TRUE(doc->isObject());
    for (const char *k : {"score", "execution_time"}) {
        ASSERT_TRUE(doc->find(k)) << "results.json lacks " << k;
        EXPECT_TRUE(doc->find(k)->isNumber()) << k << " must be a number";
    }
    ASSERT_TRUE(doc->find("output") && doc->find("output")->isString());
    ASSERT_TRUE(doc->find("visibility") && doc->find("visibility")->isString());
    const auto *tests = doc->find("tests");
    ASSERT_TRUE(tests && tests->isArray());
    ASSERT_EQ(tests->items.size(), 2u) << "one test per requirement";
    const std::set<std::string> visibilities = {"visible", "hidden", "after_due_date", "after_published"};
    double sum = 0.0;
    for (const auto &t : tests->items) {
        ASSERT_TRUE(t.isObject());
        for (const char *k : {"name", "status", "output", "visibility"}) {
            ASSERT_TRUE(t.find(k)) << "a test lacks " << k;
            EXPECT_TRUE(t.find(k)->isString()) << k << " must be a string";
        }
        for (const char *k : {"score", "max_score"}) {
            ASSERT_TRUE(t.find(k)) << "a test lacks " << k;
            EXPECT_TRUE(t.find(k)->isNumber()) << k << " must be a number";
        }
        EXPECT_TRUE(t.find("status")->string == "passed" || t.find("status")->string == "failed");
        EXPECT_TRUE(visibilities.count(t.find("visibility")->string));
        EXPECT_LE(t.find("score")->number, t.find("max_score")->number);
        sum += t.find("score")->number;
        if (t.find("status")->string == "failed") {
            EXPECT_NE(t.find("output")->string.find("first failing moment"), std::string::npos)
                << "a failed test's output should give the moment: " << t.find("output")->string;
        }
    }
    EXPECT_NEAR(doc->find("score")->number, sum, 1e-9) << "the total is the sum of the tests";
}

TEST(Reports, TheClassCsvHasOneRowPerStudentAndOneColumnPerRequirement)
{
    GradeReport r = syntheticReport();
    GradeReport broken;
    broken.submission = "bob";
    broken.sourcePath = "bob/a.c";
    broken.compiled = false;
    broken.diagnostics.push_back({Severity::Error, "bob/a.c", 3, 1, "", "expected ';', got '}'", ""});
    Diagnostics d;
    auto suite = parseSuite(kMinimal, "mini.json", d);
    ASSERT_TRUE(suite);
    const std::string csv = toClassCsv({r, broken}, *suite);
    EXPECT_EQ(csv.substr(0, csv.find('\n')), "student,status,score,max_score,R1,R2c-iii,note");
    EXPECT_NE(csv.find("\"student \"\"A\"\"\",failed,14.17,15.00,10.00,4.17,"), std::string::npos) << csv;
    EXPECT_NE(csv.find("bob,compile error,0.00,15.00,0.00,0.00,\"bob/a.c:3:1: error: expected ';', got '}'"),
              std::string::npos)
        << csv;
}

TEST(Reports, TheJsonReportCarriesEveryRunAndVerdict)
{
    GradeReport r = syntheticReport();
    ks::sim::json::ParseError perr;
    auto doc = ks::sim::json::parse(toJson(r), &perr);
    ASSERT_TRUE(doc) << perr.message;
    ASSERT_TRUE(doc->find("runs"));
    EXPECT_EQ(doc->find("runs")->items.size(), 6u);
    EXPECT_EQ(doc->find("requirements")->items.size(), 2u);
}

TEST(GradingDocs, DocumentEveryMonitorThresholdWithItsDefault)
{
    std::ifstream in(std::string(KS_TEST_SOURCE_DIR) + "/docs/grading.md");
    std::ostringstream ss;
    ss << in.rdbuf();
    const std::string doc = ss.str();
    ASSERT_FALSE(doc.empty()) << "docs/grading.md is missing";
    for (const auto &m : monitorRegistry()) {
        for (const auto &t : m.thresholds) {
            char def[32];
            std::snprintf(def, sizeof def, "%g", t.value);
            const std::string row = "| " + m.id + " | " + m.title + " | `" + t.name + "` | " + def + " |";
            EXPECT_NE(doc.find(row), std::string::npos)
                << "docs/grading.md's threshold table lacks (or has a stale) row: " << row;
        }
    }
}

// ---- one grading run, reproducible (0.3.0) --------------------------------------------------------
TEST(BundledSuites, ScenariosThatCountRobustnessCountItsPartsToo)
{
    // R2c-iv charges a cliff, drop or push failure only when that part is not judged alongside it;
    // in the bundled suite every multi-obstacle scenario counts the parts, so each failure is
    // charged once (docs/grading.md).
    Diagnostics d;
    auto suite = resolveSuite("navigation", d);
    ASSERT_TRUE(suite) << allMessages(d);
    int robustness = 0;
    for (const auto &sc : suite->scenarios) {
        const auto has = [&](const char *id) {
            return std::find(sc.monitors.begin(), sc.monitors.end(), id) != sc.monitors.end();
        };
        if (!has("R2c-iv"))
            continue;
        ++robustness;
        for (const char *part : {"R2c-i", "R2c-ii", "R2c-iii"})
            EXPECT_TRUE(has(part)) << sc.name << " counts R2c-iv but not " << part;
    }
    EXPECT_GE(robustness, 3);
}

TEST(ScenarioRuns, AreExactlyWhatGradeRunsForTheScenarioAndSeed)
{
    Diagnostics d;
    auto suite = resolveSuite("navigation", d);
    ASSERT_TRUE(suite) << allMessages(d);
    auto run = scenarioRun(*suite, "pause-in-avoidance", 2, d);
    ASSERT_TRUE(run) << allMessages(d);
    const ScenarioDef &sc = run->scenario;
    EXPECT_EQ(sc.name, "pause-in-avoidance");
    auto world = scenarioWorld(*suite, sc, d);
    ASSERT_TRUE(world);
    const Pose want = jitteredStart(sc, sc.start.value_or(world->start), 2);
    EXPECT_DOUBLE_EQ(run->world.start.x_m, want.x_m);
    EXPECT_DOUBLE_EQ(run->world.start.yaw_rad, want.yaw_rad);
    EXPECT_EQ(run->spec.config.seed, 2u);
    EXPECT_EQ(run->spec.config.profile, sc.profile);
    EXPECT_EQ(run->spec.config.presses.size(), 3u);
    EXPECT_DOUBLE_EQ(run->spec.duration_s, sc.duration_s);
    EXPECT_TRUE(run->spec.worldPath.empty()) << "written only by writeScenarioWorld";
    // A scenario goal replaces the world's.
    auto front = scenarioRun(*suite, "obstacle-front", 1, d);
    ASSERT_TRUE(front && front->world.goal && front->scenario.goal);
    EXPECT_EQ(front->world.goal->outline.size(), front->scenario.goal->outline.size());
    // Unknown names list the scenarios; seeds start at 1.
    Diagnostics bad;
    EXPECT_FALSE(scenarioRun(*suite, "obstacle-frnt", 1, bad));
    ASSERT_FALSE(bad.empty());
    EXPECT_NE(bad.front().format().find("obstacle-front"), std::string::npos) << bad.front().format();
    Diagnostics zero;
    EXPECT_FALSE(scenarioRun(*suite, "obstacle-front", 0, zero));
    EXPECT_FALSE(zero.empty());
}

TEST(Reports, EveryFailureCarriesTheCommandLineThatReproducesIt)
{
    GradeReport r = syntheticReport("pushy");
    r.suiteArg = "navigation";
    const std::string cmd = "kobuki-studio run /tmp/a.c --suite navigation --scenario pushy --seed 2";
    EXPECT_EQ(reproduceCommand(r, "pushy", 2), cmd);
    EXPECT_NE(formatSummary(r).find("reproduce: " + cmd), std::string::npos) << formatSummary(r);
    EXPECT_NE(toJUnitXml({r}).find("reproduce: " + cmd), std::string::npos) << toJUnitXml({r});
    EXPECT_NE(toGradescopeJson(r).find("reproduce: " + cmd), std::string::npos) << toGradescopeJson(r);
    EXPECT_NE(toJson(r).find("\"reproduce\": \"" + cmd + "\""), std::string::npos);
    // Paths with spaces or quotes are shell-quoted.
    r.sourcePath = "/tmp/my lab/it's.c";
    EXPECT_EQ(reproduceCommand(r, "pushy", 1),
              "kobuki-studio run '/tmp/my lab/it'\\''s.c' --suite navigation --scenario pushy --seed 1");
}

// ---- portability check (grade --profiles) --------------------------------------------------------
TEST(Portability, HintsNameLinesThatRelyOnOneProfilesOdometry)
{
    const std::string src = "void f(int32_t netDistance, int32_t netAngle) {\n"
                            "    if (netDistance - start <= -backup) stop();   /* signed */\n"
                            "    if (netAngle > 270) turn();\n"
                            "    // if (netDistance < -5) commented out\n"
                            "    if (abs(netDistance - start) >= backup) ok();\n"
                            "    if (-360 < netAngle) spin();\n"
                            "    if (netAngle > 90) fine();\n"
                            "}\n";
    const auto hints = odometryHints(src);
    ASSERT_EQ(hints.size(), 3u);
    EXPECT_EQ(hints[0].line, 2);
    EXPECT_NE(hints[0].why.find("never goes below 0"), std::string::npos) << hints[0].why;
    EXPECT_EQ(hints[1].line, 3);
    EXPECT_NE(hints[1].why.find("[-180, 180)"), std::string::npos) << hints[1].why;
    EXPECT_EQ(hints[2].line, 6);
    EXPECT_EQ(withProfile(SuiteDef{}, KS_PROFILE_CYBERSIM).scenarios.size(), 0u);
}
