// test_cli_test.cpp - 'kobuki-studio test' end to end through the real binary: the bundled template
// scenarios pass with full state coverage, a broken copy fails the expected expectation at the
// expected time, bad input exits 2 with file:line, and the reports (JSON, JUnit) carry the same facts.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

#include "cli_process.h"
#include "ks/sim/json.h"

namespace fs = std::filesystem;
using ks::sim::json::Value;

namespace {

const std::string kSrc = KS_TEST_SOURCE_DIR;
const std::string kTemplate = kSrc + "/resources/controllers/template.c";
const std::string kBroken = kSrc + "/tests/fixtures/controllers/scenarios/never_stops_turning/kobukiNavigationStatechart.c";
const std::string kScenarios = kSrc + "/resources/scenarios/";

using Result = ks::test::CliResult;

Result run(const std::string &args)
{
    return ks::test::runCli(args);
}

std::string readFile(const fs::path &p)
{
    return ks::test::readWholeFile(p);
}

std::string allTemplateScenarios()
{
    return "'" + kScenarios + "template-square.scenario.json' '" + kScenarios +
           "template-pause-resume.scenario.json' '" + kScenarios + "template-ignores-bumps.scenario.json'";
}

class TestCli : public ::testing::Test {
protected:
    void SetUp() override
    {
        m_dir = fs::temp_directory_path() / ("ks-test-cli-test-" + std::to_string(::getpid()) + "-" +
                                             ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(m_dir);
        fs::create_directories(m_dir);
    }
    void TearDown() override { fs::remove_all(m_dir); }
    Value parseJson(const fs::path &p)
    {
        ks::sim::json::ParseError e;
        auto v = ks::sim::json::parse(readFile(p), &e);
        EXPECT_TRUE(v) << "invalid JSON at line " << e.line << ": " << e.message;
        return v ? *v : Value{};
    }
    fs::path m_dir;
};

const Value *step(const Value &scenario, const std::string &id)
{
    for (const auto &s : scenario.find("steps")->items)
        if (s.find("id")->string == id)
            return &s;
    return nullptr;
}

TEST_F(TestCli, TemplatePassesTheBundledScenariosWithFullStateCoverage)
{
    const fs::path json = m_dir / "r.json", junit = m_dir / "r.xml";
    const Result r = run("test '" + kTemplate + "' " + allTemplateScenarios() + " --json '" + json.string() +
                         "' --junit '" + junit.string() + "'");
    ASSERT_EQ(r.exit, 0) << r.out;
    EXPECT_NE(r.out.find("PASS template-square"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("expectations held (3 scenarios)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("states entered: 6 of 6 (100 %)"), std::string::npos) << r.out;
    const Value v = parseJson(json);
    ASSERT_TRUE(v.isObject());
    EXPECT_EQ(v.find("failed")->number, 0);
    const Value &cov = *v.find("coverage");
    EXPECT_EQ(cov.find("states_entered")->number, 6);
    EXPECT_EQ(cov.find("states_percent")->number, 100);
    EXPECT_TRUE(cov.find("never_entered")->items.empty());
    // Every state change the template can make was taken by the set.
    std::set<std::string> changes;
    for (const auto &c : cov.find("changes")->items)
        changes.insert(c.find("from")->string + "->" + c.find("to")->string);
    for (const char *t : {"INITIAL->UNPAUSE_WAIT_BUTTON_PRESS", "UNPAUSE_WAIT_BUTTON_PRESS->UNPAUSE_WAIT_BUTTON_RELEASE",
                          "UNPAUSE_WAIT_BUTTON_RELEASE->DRIVE", "UNPAUSE_WAIT_BUTTON_RELEASE->TURN", "DRIVE->TURN",
                          "TURN->DRIVE", "DRIVE->PAUSE_WAIT_BUTTON_RELEASE", "TURN->PAUSE_WAIT_BUTTON_RELEASE",
                          "PAUSE_WAIT_BUTTON_RELEASE->UNPAUSE_WAIT_BUTTON_PRESS"})
        EXPECT_TRUE(changes.count(t)) << "state change " << t << " was never taken";
    const std::string xml = readFile(junit);
    EXPECT_NE(xml.find("<testsuite name=\"template-square\""), std::string::npos) << xml;
    EXPECT_EQ(xml.find("<failure"), std::string::npos) << xml;
    EXPECT_NE(xml.find("name=\"states_entered\" value="), std::string::npos);
}

TEST_F(TestCli, TemplateChartCoversEveryStateAndTransitionWithTheBundledScenarios)
{
    const fs::path json = m_dir / "r.json", junit = m_dir / "r.xml";
    const Result r = run("test '" + kSrc + "/resources/charts/template.scxml' " + allTemplateScenarios() + " --json '" +
                         json.string() + "' --junit '" + junit.string() + "'");
    ASSERT_EQ(r.exit, 0) << r.out;
    EXPECT_NE(r.out.find("chart transitions taken: 7 of 7 (100 %)"), std::string::npos) << r.out;
    const Value v = parseJson(json);
    const Value &cov = *v.find("coverage");
    EXPECT_EQ(cov.find("states_percent")->number, 100);
    EXPECT_EQ(cov.find("transitions_total")->number, 7);
    EXPECT_EQ(cov.find("transitions_percent")->number, 100);
    EXPECT_TRUE(cov.find("transitions_never_taken")->items.empty());
    ASSERT_EQ(cov.find("superstates_entered")->items.size(), 1u);
    EXPECT_EQ(cov.find("superstates_entered")->items[0].string, "RUNNING");
    // One scenario alone leaves some out, and says which.
    const Value &square = v.find("scenarios")->items.at(0);
    EXPECT_LT(square.find("coverage")->find("transitions_taken")->number, 7);
    EXPECT_NE(readFile(junit).find("name=\"transitions_total\" value=\"7\""), std::string::npos);
}

TEST_F(TestCli, PauseResumeChartPassesItsScenariosAndItsConditionProbeTellsTheTwoWaysBackToDriveApart)
{
    const fs::path json = m_dir / "r.json";
    const Result r = run("test '" + kSrc + "/resources/charts/pause_resume.scxml' '" + kScenarios +
                         "pause-resume-bump.scenario.json' '" + kScenarios + "pause-resume-history.scenario.json' --json '" +
                         json.string() + "'");
    ASSERT_EQ(r.exit, 0) << r.out;
    const Value v = parseJson(json);
    const Value &cov = *v.find("coverage");
    EXPECT_EQ(cov.find("states_percent")->number, 100);
    EXPECT_EQ(cov.find("transitions_total")->number, 8);
    // T8 (turned far enough) and T9 (after 3 s) both go TURN_AWAY -> DRIVE; the state changes alone
    // cannot tell them apart, the condition probe can: T8 fired each time, T9's timer never ran out.
    EXPECT_EQ(cov.find("transitions_taken")->number, 7);
    EXPECT_TRUE(cov.find("transitions_ambiguous")->items.empty());
    ASSERT_EQ(cov.find("transitions_never_taken")->items.size(), 1u);
    EXPECT_EQ(cov.find("transitions_never_taken")->items[0].string, "T9 TURN_AWAY -> DRIVE");
    EXPECT_EQ(cov.find("guards_probed")->number, 8);
    ASSERT_EQ(cov.find("guards_never_true")->items.size(), 1u);
    const std::string never = cov.find("guards_never_true")->items[0].string;
    EXPECT_EQ(never.rfind("T9 TURN_AWAY -> DRIVE (after 3000 ms): evaluated ", 0), 0u) << never;
    EXPECT_NE(never.find("times, never true"), std::string::npos) << never;
    for (const auto &c : cov.find("conditions")->items) {
        if (c.find("id")->string == "T8") {
            EXPECT_GT(c.find("held")->number, 0) << "T8 fired";
        }
    }
    EXPECT_NE(r.out.find("guards never true: 1 of 8"), std::string::npos) << r.out;
}

TEST_F(TestCli, GuardsNeverTrueSaysWhetherTheSourceWasActive)
{
    const fs::path json = m_dir / "r.json", junit = m_dir / "r.xml";
    const Result r = run("test '" + kSrc + "/resources/charts/template.scxml' '" + kScenarios +
                         "template-square.scenario.json' --json '" + json.string() + "' --junit '" + junit.string() + "'");
    ASSERT_EQ(r.exit, 0) << r.out;
    // The square never presses B0 while driving (T8) and never gets to the pause (T5).
    EXPECT_NE(r.out.find("guards never true: 2 of 6"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("T8 RUNNING -> PAUSE_WAIT_BUTTON_RELEASE (sensors.buttons.B0): evaluated "), std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("T5 PAUSE_WAIT_BUTTON_RELEASE -> UNPAUSE_WAIT_BUTTON_PRESS (!sensors.buttons.B0): never "
                         "evaluated (its source state was never active)"),
              std::string::npos) << r.out;
    const std::string xml = readFile(junit);
    EXPECT_NE(xml.find("<property name=\"guards_never_true\" value=\"2\"/>"), std::string::npos) << xml;
    EXPECT_NE(xml.find("<property name=\"suite_guards_never_true\" value=\"T8 T5\"/>"), std::string::npos) << xml;
    const Value v = parseJson(json);
    EXPECT_EQ(v.find("coverage")->find("guards_never_true")->items.size(), 2u);
}

TEST_F(TestCli, BrokenCopyFailsTheExpectedExpectationAtItsTime)
{
    const fs::path json = m_dir / "r.json", junit = m_dir / "r.xml";
    const Result r = run("test '" + kBroken + "' '" + kScenarios + "template-square.scenario.json' --json '" +
                         json.string() + "' --junit '" + junit.string() + "'");
    ASSERT_EQ(r.exit, 1) << r.out;
    EXPECT_NE(r.out.find("FAIL template-square"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("step 'next-side'"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("state TURN"), std::string::npos) << r.out;
    const Value v = parseJson(json);
    const Value &sc = v.find("scenarios")->items.at(0);
    const Value *turns = step(sc, "turns");
    const Value *next = step(sc, "next-side");
    ASSERT_TRUE(turns && next);
    EXPECT_EQ(turns->find("status")->string, "passed");
    EXPECT_EQ(next->find("status")->string, "failed");
    EXPECT_EQ(v.find("failed")->number, 1) << "only next-side fails";
    // It fails when its 3000 ms window after entering TURN has passed (the last tick in it).
    const double failAt = next->find("fail_t_s")->number, turnedAt = turns->find("moment_s")->number;
    EXPECT_GT(turnedAt, 3.0);
    EXPECT_LT(turnedAt, 5.5);
    EXPECT_GE(failAt, turnedAt + 3.0 - 0.081) << "the 3 s window ends at " << turnedAt + 3.0;
    EXPECT_LE(failAt, turnedAt + 3.0 + 1e-6);
    EXPECT_EQ(next->find("state")->string, "TURN");
    EXPECT_EQ(next->find("values")->find("state")->string, "TURN");
    const std::string xml = readFile(junit);
    EXPECT_NE(xml.find("<failure"), std::string::npos);
    EXPECT_NE(xml.find("next-side"), std::string::npos);
}

TEST_F(TestCli, SameSeedSameResult)
{
    const fs::path a = m_dir / "a.json", b = m_dir / "b.json";
    ASSERT_EQ(run("test '" + kTemplate + "' '" + kScenarios + "template-pause-resume.scenario.json' --seed 5 --json '" +
                  a.string() + "'").exit, 0);
    ASSERT_EQ(run("test '" + kTemplate + "' '" + kScenarios + "template-pause-resume.scenario.json' --seed 5 --json '" +
                  b.string() + "'").exit, 0);
    std::string ja = readFile(a), jb = readFile(b);
    EXPECT_EQ(ja, jb) << "two runs with --seed 5 differ";
    EXPECT_NE(ja.find("\"seed\": 5"), std::string::npos);
}

TEST_F(TestCli, BadInputExitsTwoWithFileLineField)
{
    const fs::path bad = m_dir / "bad.scenario.json";
    std::ofstream(bad) << "{\n  \"format\": \"kobuki-studio-scenario\",\n  \"version\": 1,\n  \"name\": \"bad\",\n"
                          "  \"duration_s\": 5,\n  \"steps\": [\n    {\"inject\": \"bumpleft\"}\n  ]\n}\n";
    Result r = run("test '" + kTemplate + "' '" + bad.string() + "'");
    EXPECT_EQ(r.exit, 2) << r.out;
    EXPECT_NE(r.out.find(bad.string() + ":7:"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("steps[0].inject"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("did you mean \"bumpLeft\"?"), std::string::npos) << r.out;

    const fs::path name = m_dir / "name.scenario.json";
    std::ofstream(name) << "{\n  \"format\": \"kobuki-studio-scenario\",\n  \"version\": 1,\n  \"name\": \"n\",\n"
                           "  \"duration_s\": 5,\n  \"steps\": [\n    {\"expect\": \"state == DRVE\", \"within_ms\": 100}\n"
                           "  ]\n}\n";
    r = run("test '" + kTemplate + "' '" + name.string() + "'");
    EXPECT_EQ(r.exit, 2) << r.out;
    EXPECT_NE(r.out.find(name.string() + ":7:"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("DRIVE"), std::string::npos) << "no did-you-mean for DRVE:\n" << r.out;

    r = run("test '" + kTemplate + "'");
    EXPECT_EQ(r.exit, 2) << r.out;
    r = run("test '" + kTemplate + "' '" + (m_dir / "missing.json").string() + "'");
    EXPECT_EQ(r.exit, 2) << r.out;
}

std::vector<fs::path> scenarioFiles(const fs::path &dir)
{
    std::vector<fs::path> out;
    for (const auto &e : fs::directory_iterator(dir))
        if (e.path().string().size() > 14 && e.path().string().rfind(".scenario.json") == e.path().string().size() - 14)
            out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

std::string quoted(const std::vector<fs::path> &files)
{
    std::string s;
    for (const auto &f : files)
        s += " '" + f.string() + "'";
    return s;
}

TEST_F(TestCli, ProposedSkeletonsForTheTemplateChartLoadAndRaiseItsCoverage)
{
    const std::string chart = kSrc + "/resources/charts/template.scxml";
    // No scenarios at all: nothing is covered, so every state but INITIAL and the transitions no path takes.
    const fs::path dir = m_dir / "proposed";
    Result r = run("test '" + chart + "' --propose '" + dir.string() + "'");
    ASSERT_EQ(r.exit, 0) << r.out;
    const auto files = scenarioFiles(dir);
    ASSERT_EQ(files.size(), 7u) << r.out;
    EXPECT_NE(r.out.find("reach-PAUSE_WAIT_BUTTON_RELEASE.scenario.json: reach PAUSE_WAIT_BUTTON_RELEASE via T4 T6 T7 T8"),
              std::string::npos) << r.out;
    EXPECT_NE(r.out.find("(1 todo)"), std::string::npos) << "T9's guard reads netDistance:\n" << r.out;
    // They load and run: every expectation holds and the chart is covered.
    const fs::path json = m_dir / "r.json";
    r = run("test '" + chart + "'" + quoted(files) + " --json '" + json.string() + "'");
    ASSERT_EQ(r.exit, 0) << r.out;
    EXPECT_NE(r.out.find("TODO: T9 (DRIVE -> TURN) needs abs(netDistance"), std::string::npos) << r.out;
    Value v = parseJson(json);
    EXPECT_EQ(v.find("failed")->number, 0);
    EXPECT_EQ(v.find("coverage")->find("states_percent")->number, 100);
    EXPECT_EQ(v.find("coverage")->find("transitions_percent")->number, 100);

    // After the bundled square: the skeletons fill exactly what it left out.
    const fs::path base = m_dir / "base.json", dir2 = m_dir / "after-square";
    const std::string square = " '" + kScenarios + "template-square.scenario.json'";
    r = run("test '" + chart + "'" + square + " --json '" + base.string() + "' --propose '" + dir2.string() + "'");
    ASSERT_EQ(r.exit, 0) << r.out;
    const Value b = parseJson(base);
    const double statesBefore = b.find("coverage")->find("states_percent")->number;
    const double transitionsBefore = b.find("coverage")->find("transitions_percent")->number;
    ASSERT_LT(transitionsBefore, 100) << "the square alone never pauses";
    const auto more = scenarioFiles(dir2);
    ASSERT_FALSE(more.empty()) << r.out;
    EXPECT_LT(more.size(), files.size()) << "fewer gaps after the square";
    r = run("test '" + chart + "'" + square + quoted(more) + " --json '" + json.string() + "'");
    ASSERT_EQ(r.exit, 0) << r.out;
    v = parseJson(json);
    EXPECT_GE(v.find("coverage")->find("states_percent")->number, statesBefore);
    EXPECT_EQ(v.find("coverage")->find("states_percent")->number, 100);
    EXPECT_GT(v.find("coverage")->find("transitions_percent")->number, transitionsBefore);
    EXPECT_EQ(v.find("coverage")->find("transitions_percent")->number, 100);

    // Proposing again into the same folder keeps what is there (the student may have edited it).
    std::ofstream(files[0], std::ios::app) << " ";
    const std::string edited = readFile(files[0]);
    r = run("test '" + chart + "' --propose '" + dir.string() + "'");
    ASSERT_EQ(r.exit, 0) << r.out;
    EXPECT_EQ(readFile(files[0]), edited);
    EXPECT_EQ(scenarioFiles(dir).size(), 14u) << "new ones beside the old, as NAME-2.scenario.json";
}

TEST_F(TestCli, ProposeForHandWrittenCSaysWhatItCanAndCannotKnow)
{
    const fs::path dir = m_dir / "proposed";
    const Result r = run("test '" + kTemplate + "' --propose '" + dir.string() + "'");
    ASSERT_EQ(r.exit, 0) << r.out;
    EXPECT_NE(r.out.find("is hand-written C: without a chart its transitions are not known"), std::string::npos) << r.out;
    const auto files = scenarioFiles(dir);
    EXPECT_EQ(files.size(), 5u) << "the enum's six states but INITIAL:\n" << r.out;
    for (const auto &f : files) {
        const Value v = parseJson(f);
        ASSERT_EQ(v.find("steps")->items.size(), 1u);
        EXPECT_TRUE(v.find("steps")->items[0].find("todo"));
    }
}

TEST_F(TestCli, GradeReportsStatesAndChartTransitionsCoveredOverTheSuite)
{
    const fs::path json = m_dir / "g.json", junit = m_dir / "g.xml", gradescope = m_dir / "results.json";
    const Result r = run("grade '" + kSrc + "/resources/charts/template.scxml' --seeds 1 --json '" + json.string() +
                         "' --junit '" + junit.string() + "' --gradescope '" + gradescope.string() + "'");
    ASSERT_TRUE(r.exit == 0 || r.exit == 1) << r.out;
    const size_t at = r.out.find("Coverage over the suite (");
    ASSERT_NE(at, std::string::npos) << r.out;
    EXPECT_NE(r.out.find("states entered: 7 of 7 (100 %)", at), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("chart transitions taken: 7 of 7 (100 %)", at), std::string::npos) << r.out;
    const Value v = parseJson(json);
    const Value &cov = *v.find("coverage");
    EXPECT_EQ(cov.find("states_percent")->number, 100);
    EXPECT_EQ(cov.find("transitions_total")->number, 7);
    // Per run too: the runs that never press B0 a second time leave the pause out.
    double least = 7;
    for (const auto &run : v.find("runs")->items)
        least = std::min(least, run.find("coverage")->find("transitions_taken")->number);
    EXPECT_GT(least, 0);
    EXPECT_LT(least, 7);
    const std::string xml = readFile(junit);
    EXPECT_NE(xml.find("<property name=\"suite_transitions_taken\" value=\"7\"/>"), std::string::npos) << xml;
    EXPECT_NE(readFile(gradescope).find("Coverage over the suite:\\n  states entered: 7 of 7 (100 %)"), std::string::npos);
}

TEST_F(TestCli, HelpIsListed)
{
    Result r = run("test --help");
    EXPECT_EQ(r.exit, 0);
    EXPECT_NE(r.out.find("--junit"), std::string::npos);
    EXPECT_NE(r.out.find("Exit codes"), std::string::npos);
    r = run("--help");
    EXPECT_NE(r.out.find("  test "), std::string::npos) << r.out;
}

} // namespace
