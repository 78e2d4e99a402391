// test_fixtures.cpp - the grader proven right: every fixture controller through the real grading
// path (compile + isolated runs of the bundled suites), asserting every requirement's verdict.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>

#include "fixture_copy.h"
#include "ks/sim/grading/grade.h"
#include "ks/sim/grading/reports.h"
#include "ks/sim/grading/suite.h"

using namespace ks::sim;
namespace fs = std::filesystem;

namespace {

const std::string kFixtures = std::string(KS_TEST_SOURCE_DIR) + "/tests/fixtures/controllers/grading/";

/** What a fixture must do in a suite: the checks it fails and the ones never exercised; all others pass. */
struct Expectation {
    std::string fixture;                 ///< folder under tests/fixtures/controllers/grading, or "template"
    std::string suite;
    std::set<std::string> fail;
    std::set<std::string> notExercised;
    std::string breaks;                  ///< the one requirement the fault breaks ("" = none or many)
    std::set<std::string> consequences;  ///< other requirements it fails, each explained in docs/grading.md
};

/** How ctest names a case (instead of a byte dump of the struct). */
void PrintTo(const Expectation &e, std::ostream *os) { *os << e.fixture << " in " << e.suite; }

std::string sourceOf(const std::string &fixture)
{
    if (fixture == "template")
        return std::string(KS_TEST_SOURCE_DIR) + "/resources/controllers/template.c";
    return ks::test::selfContainedFixture(kFixtures, fixture);
}

std::string formatTimeForTest(double t_s)
{
    return "t=" + std::to_string(t_s);
}

std::string describe(const GradeReport &r)
{
    std::string s;
    for (const auto &q : r.requirements) {
        s += "  " + q.id + " " + verdictName(q.verdict) + " (" + std::to_string(q.passed) + " pass, " +
             std::to_string(q.failed) + " fail, " + std::to_string(q.notExercised) + " n/e)";
        if (q.firstFailure)
            s += " first: " + q.firstFailure->scenario + " seed " + std::to_string(q.firstFailure->seed) + " " +
                 formatTimeForTest(q.firstFailure->evidence.t_s) + " " + q.firstFailure->evidence.detail;
        s += "\n";
    }
    return s;
}

class FixtureVerdicts : public ::testing::TestWithParam<Expectation> {};

} // namespace

TEST_P(FixtureVerdicts, FailsExactlyTheRequirementsItBreaks)
{
    const Expectation &e = GetParam();
    Diagnostics d;
    auto suite = resolveSuite(e.suite, d);
    ASSERT_TRUE(suite) << (d.empty() ? "" : d.front().format());
    GradeOptions opts;
    opts.jobs = 2;
    // KS_GRADING_SEEDS=10 checks the matrix with more seeds than CI's suite default (3).
    if (const char *seeds = std::getenv("KS_GRADING_SEEDS"))
        opts.seeds = std::max(0, std::atoi(seeds));
    GradeReport r = gradeSource(sourceOf(e.fixture), *suite, opts);
    ASSERT_TRUE(r.compiled) << e.fixture << " did not compile: " << r.compilerOutput;
    for (const auto &run : r.runs)
        EXPECT_NE(run.end, RunEnd::WorkerError) << run.scenario << " seed " << run.seed << ": " << run.message;
    for (const auto &q : r.requirements) {
        Verdict want = e.fail.count(q.id)           ? Verdict::Fail
                       : e.notExercised.count(q.id) ? Verdict::NotExercised
                                                    : Verdict::Pass;
        EXPECT_EQ(q.verdict, want) << e.fixture << " in suite " << e.suite << ": " << q.id << " should "
                                   << verdictName(want) << " but did " << verdictName(q.verdict) << "\n"
                                   << describe(r);
    }
    // A faulty fixture fails the requirement it breaks, the course checks that mirror it, and
    // only the documented consequences.
    if (!e.breaks.empty()) {
        for (const auto &id : e.fail) {
            const MonitorInfo *m = findMonitor(id);
            ASSERT_TRUE(m) << id;
            EXPECT_TRUE(id == e.breaks || m->twinOf == e.breaks || e.consequences.count(id))
                << e.fixture << " breaks " << e.breaks << " but is expected to fail " << id
                << ", which is neither that requirement, a course check mirroring it, nor a documented consequence";
        }
        bool breaksIt = false;
        for (const auto &id : e.fail)
            breaksIt = breaksIt || id == e.breaks || findMonitor(id)->twinOf == e.breaks;
        EXPECT_TRUE(breaksIt) << e.fixture << " must fail " << e.breaks << " or a course check mirroring it";
    }
    for (const auto &id : e.fail) {
        bool known = false;
        for (const auto &q : r.requirements)
            known = known || q.id == id;
        EXPECT_TRUE(known) << "the expectation names " << id << ", which the suite does not count";
    }
}

// Each faulty fixture fails the requirement it breaks (and the course checks that mirror it:
// P-rebump mirrors R4d, P-goal R4e, P-end-angle R2c-v), nothing else, except where the fault has
// an unavoidable consequence listed in `consequences` and explained in docs/grading.md.
// clang-format off
INSTANTIATE_TEST_SUITE_P(Navigation, FixtureVerdicts, ::testing::Values(
    Expectation{"reference", "navigation", {}, {}, "", {}},
    Expectation{"template", "navigation",
                {"R2b", "R2c-iii", "R2c-v", "R4e", "P-goal", "P-end-angle", "P-circling"},
                {"R2a", "R2c-i", "R2c-ii", "R2c-iv"}, "", {}},
    Expectation{"moves-before-play", "navigation", {"R1"}, {}, "R1", {}},
    Expectation{"ignores-pause", "navigation", {"R3"}, {}, "R3", {}},
    Expectation{"resumes-wrong", "navigation", {"R2a"}, {}, "R2a", {}},
    Expectation{"drives-off-cliffs", "navigation", {"R2c-i"}, {}, "R2c-i", {}},
    Expectation{"ignores-wheel-drops", "navigation", {"R2c-ii"}, {}, "R2c-ii", {}},
    Expectation{"pushes-into-obstacles", "navigation", {"R2c-iii"}, {}, "R2c-iii", {}},
    Expectation{"spins-360", "navigation", {"R4a"}, {}, "R4a", {}},
    Expectation{"chatters", "navigation", {"R4b"}, {}, "R4b", {}},
    Expectation{"crashes", "navigation", {"R4c"}, {}, "R4c", {}},
    Expectation{"hugs-wall", "navigation", {"R4d", "P-rebump"}, {"P-circling"}, "R4d", {}},
    // Driving on 90 deg off the ground orientation never reaches a goal that lies along it.
    Expectation{"never-reorients", "navigation", {"R2c-v", "P-end-angle", "R4e", "P-goal"}, {}, "R2c-v",
                {"R4e", "P-goal"}},
    Expectation{"stalls-in-corner", "navigation", {"R2c-iv"}, {}, "R2c-iv", {}},
    Expectation{"too-slow", "navigation", {"R4e", "P-goal"}, {}, "R4e", {}},
    // Loopholes closed in 0.3.0 (docs/grading.md, "Loopholes closed in 0.3.0"). never-moves stands
    // still after Play: R2b fails (it passed before), R3 is not exercised (it failed with a wrong
    // hint before); standing still also fails R2c-iv (stuck), R4e and P-goal.
    Expectation{"never-moves", "navigation", {"R2b", "R2c-iv", "R4e", "P-goal"},
                {"R3", "R2a", "R2c-i", "R2c-ii", "R2c-iii", "R2c-v", "R4a", "R4b", "R4d", "P-rebump", "P-alternate",
                 "P-stick", "P-circling"}, "", {}},
    // Pushes one tick in four while the bumper stays pressed: passed everything before.
    Expectation{"pushes-in-bursts", "navigation", {"R2c-iii"}, {}, "R2c-iii", {}},
    // 12-15 s of slow back-up and turn: R2c-v failed 80/80 before (the clock started at the bump);
    // being slow still costs the corner (R2c-iv), the goals in time and one course end angle.
    Expectation{"slow-manoeuvre", "navigation", {"R2c-iv", "R4e", "P-goal", "P-end-angle"}, {}, "", {}},
    // 250 mm/s: reached the 10 m table's edge in the course worlds and failed P-end-angle 20/30
    // before they became 30 x 30 m.
    Expectation{"fast-cruise", "navigation", {}, {}, "", {}}
), [](const auto &param) {
    std::string n = param.param.fixture;
    for (char &c : n)
        if (!std::isalnum(static_cast<unsigned char>(c)))
            c = '_';
    return n;
});

INSTANTIATE_TEST_SUITE_P(Hill, FixtureVerdicts, ::testing::Values(
    Expectation{"reference", "hill", {}, {}, "", {}},
    // H-downhill is exercised only at the top, which the template and too-slow never reach.
    Expectation{"template", "hill", {"H-top"}, {"H-uphill", "H-downhill"}, "", {}},
    Expectation{"moves-before-play", "hill", {"R1"}, {}, "R1", {}},
    Expectation{"drives-off-cliffs", "hill", {"R2c-i"}, {}, "R2c-i", {}},
    Expectation{"spins-360", "hill", {"R4a"}, {}, "R4a", {}},
    Expectation{"crashes", "hill", {"R4c"}, {}, "R4c", {}},
    Expectation{"too-slow", "hill", {"H-top"}, {"R2c-i", "H-downhill"}, "R4e", {}}
), [](const auto &param) {
    std::string n = param.param.fixture;
    for (char &c : n)
        if (!std::isalnum(static_cast<unsigned char>(c)))
            c = '_';
    return n;
});
// clang-format on
