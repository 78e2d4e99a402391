// test_cli_grade.cpp - 'kobuki-studio grade' end to end through the real binary: exit codes,
// the summary, report files (JUnit, Gradescope) and the batch mode's class CSV.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

#include "fixture_copy.h"
#include "ks/sim/json.h"
#include "cli_process.h"
#include "xml_check.h"

namespace fs = std::filesystem;

namespace {

const std::string kSrc = KS_TEST_SOURCE_DIR;
const std::string kRef = kSrc + "/tests/fixtures/controllers/grading/reference/kobukiNavigationStatechart.c";

using Result = ks::test::CliResult;

/** Runs kobuki-studio with args (stderr merged into stdout). */
Result run(const std::string &args)
{
    return ks::test::runCli(args);
}

std::string readFile(const fs::path &p)
{
    return ks::test::readWholeFile(p);
}

class GradeCli : public ::testing::Test {
protected:
    void SetUp() override
    {
        m_dir = fs::temp_directory_path() / ("ks-test-grade-cli-" + std::to_string(::getpid()) + "-" +
                                             ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(m_dir);
        fs::create_directories(m_dir);
    }
    void TearDown() override { fs::remove_all(m_dir); }
    /** A self-contained student folder made from a fixture. */
    void student(const std::string &name, const std::string &fixture)
    {
        const fs::path fx = kSrc + "/tests/fixtures/controllers/grading";
        fs::create_directories(m_dir / "class" / name);
        std::string c = readFile(fx / fixture / "kobukiNavigationStatechart.c");
        const std::string from = "\"../reference/reference_logic.h\"";
        if (auto pos = c.find(from); pos != std::string::npos)
            c.replace(pos, from.size(), "\"reference_logic.h\"");
        std::ofstream(m_dir / "class" / name / "kobukiNavigationStatechart.c") << c;
        fs::copy_file(fx / "reference" / "reference_logic.h", m_dir / "class" / name / "reference_logic.h");
    }
    fs::path m_dir;
};

} // namespace

TEST_F(GradeCli, HelpDescribesTheOptionsAndExitCodes)
{
    Result r = run("grade --help");
    EXPECT_EQ(r.exit, 0) << r.out;
    for (const char *opt : {"--suite", "--seeds", "--jobs", "--junit", "--gradescope", "--json", "--csv"})
        EXPECT_NE(r.out.find(opt), std::string::npos) << "the help does not mention " << opt << ":\n" << r.out;
    EXPECT_NE(r.out.find("exit codes"), std::string::npos) << r.out;
}

TEST_F(GradeCli, TheReferencePassesAndTheReportsValidate)
{
    const fs::path junit = m_dir / "junit.xml", gs = m_dir / "results.json";
    Result r = run("grade '" + kRef + "' --scenario startup-wait --scenario pause-resume --jobs 2 --junit '" +
                   junit.string() + "' --gradescope '" + gs.string() + "'");
    EXPECT_EQ(r.exit, 0) << "the reference should pass every requirement:\n" << r.out;
    EXPECT_NE(r.out.find("Score: 35.0 / 35.0"), std::string::npos) << r.out;
    std::string error;
    const std::string xml = readFile(junit);
    auto root = ks::test::XmlReader(xml).parse(&error);
    ASSERT_TRUE(root) << error << "\n" << xml;
    EXPECT_EQ(ks::test::checkJUnit(*root), "") << xml;
    ks::sim::json::ParseError perr;
    auto doc = ks::sim::json::parse(readFile(gs), &perr);
    ASSERT_TRUE(doc) << perr.message;
    EXPECT_DOUBLE_EQ(doc->find("score")->number, 35.0);
}

TEST_F(GradeCli, TheTemplateFailsWithTheMomentAndAHint)
{
    Result r = run("grade '" + kSrc + "/resources/controllers/template.c' --scenario obstacle-front --jobs 2");
    EXPECT_EQ(r.exit, 1) << r.out;
    EXPECT_NE(r.out.find("Failures (first failing moment):"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("R4e timeliness: obstacle-front, seed 1, t = "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("hint: reach the goal in a timely manner"), std::string::npos) << r.out;
    const size_t r1 = r.out.find("\nR1 startup ");
    ASSERT_NE(r1, std::string::npos) << r.out;
    EXPECT_EQ(r.out.substr(r.out.find_first_not_of(' ', r1 + 11), 2), "ok") << "the template waits for Play:\n" << r.out;
}

TEST_F(GradeCli, BadInputExitsWithTwoAndSaysWhy)
{
    Result suite = run("grade '" + kRef + "' --suite navigaton");
    EXPECT_EQ(suite.exit, 2) << suite.out;
    EXPECT_NE(suite.out.find("did you mean 'navigation'"), std::string::npos) << suite.out;
    Result missing = run("grade " + (m_dir / "nope.c").string());
    EXPECT_EQ(missing.exit, 2) << missing.out;
    Result seeds = run("grade '" + kRef + "' --seeds many");
    EXPECT_EQ(seeds.exit, 2) << seeds.out;
    EXPECT_NE(seeds.out.find("--seeds"), std::string::npos) << seeds.out;

    // A controller that does not compile: exit 2, and Gradescope still gets a results.json with 0.
    std::ofstream(m_dir / "broken.c") << "#include \"kobukiNavigationStatechart.h\"\n"
                                         "void KobukiNavigationStatechart(const int16_t a, const int32_t b,\n"
                                         "  const int32_t c, const KobukiSensors_t s, const accelerometer_t x,\n"
                                         "  int16_t * const r, int16_t * const l, const bool sim) { *r = 0 }\n";
    const fs::path gs = m_dir / "results.json";
    Result broken = run("grade '" + (m_dir / "broken.c").string() + "' --scenario startup-wait --gradescope '" +
                        gs.string() + "'");
    EXPECT_EQ(broken.exit, 2) << broken.out;
    EXPECT_NE(broken.out.find("broken.c:4:"), std::string::npos) << "the error should name the line:\n" << broken.out;
    ks::sim::json::ParseError perr;
    auto doc = ks::sim::json::parse(readFile(gs), &perr);
    ASSERT_TRUE(doc) << perr.message;
    EXPECT_DOUBLE_EQ(doc->find("score")->number, 0.0);
}

TEST_F(GradeCli, ABatchGradesEveryStudentAndSurvivesBrokenSubmissions)
{
    student("alice", "reference");
    student("dave", "moves-before-play");
    fs::create_directories(m_dir / "class" / "bob");
    std::ofstream(m_dir / "class" / "bob" / "kobukiNavigationStatechart.c")
        << "#include \"kobukiNavigationStatechart.h\"\n"
           "void KobukiNavigationStatechart(const int16_t a, const int32_t b, const int32_t c,\n"
           "  const KobukiSensors_t s, const accelerometer_t x, int16_t * const r, int16_t * const l,\n"
           "  const bool sim) { syntax error here }\n";
    fs::create_directories(m_dir / "class" / "carol");
    const fs::path csv = m_dir / "class.csv";
    Result r = run("grade '" + (m_dir / "class").string() + "' --scenario startup-wait --jobs 2 --csv '" +
                   csv.string() + "'");
    EXPECT_EQ(r.exit, 1) << "some students fail, so the batch exits 1:\n" << r.out;
    const std::string text = readFile(csv);
    std::istringstream lines(text);
    std::string header, line;
    std::getline(lines, header);
    EXPECT_EQ(header, "student,status,score,max_score,R1,R4c,note") << text;
    std::map<std::string, std::string> rows;
    while (std::getline(lines, line))
        rows[line.substr(0, line.find(','))] = line;
    ASSERT_EQ(rows.size(), 4u) << "one row per student:\n" << text;
    EXPECT_EQ(rows["alice"].substr(0, 36), "alice,passed,20.00,20.00,10.00,10.00") << text;
    EXPECT_EQ(rows["dave"].substr(0, 34), "dave,failed,10.00,20.00,0.00,10.00") << text;
    EXPECT_NE(rows["bob"].find("bob,compile error,0.00"), std::string::npos) << text;
    EXPECT_NE(rows["bob"].find("kobukiNavigationStatechart.c:4:"), std::string::npos) << text;
    EXPECT_NE(rows["carol"].find("carol,missing,0.00"), std::string::npos) << text;
}

// `run --suite --scenario --seed` is one grading run: the same ticks and verdicts as `grade --json`.
TEST_F(GradeCli, RunWithSuiteAndScenarioReproducesOneGradingRunExactly)
{
    const std::string tmpl = kSrc + "/resources/controllers/template.c";
    const fs::path gradeJson = m_dir / "grade.json";
    auto g = run("grade '" + tmpl + "' --scenario obstacle-front --scenario pause-in-avoidance --seeds 2 --jobs 2 --json '" +
                 gradeJson.string() + "'");
    ASSERT_EQ(g.exit, 1) << g.out;
    // Every failure in the summary says how to reproduce it.
    EXPECT_NE(g.out.find("reproduce: kobuki-studio run " + tmpl + " --suite navigation --scenario "), std::string::npos)
        << g.out;
    ks::sim::json::ParseError perr;
    auto graded = ks::sim::json::parse(readFile(gradeJson), &perr);
    ASSERT_TRUE(graded) << perr.message;
    for (const std::string scenario : {"obstacle-front", "pause-in-avoidance"}) {
        const ks::sim::json::Value *want = nullptr;
        for (const auto &runItem : graded->find("runs")->items)
            if (runItem.find("scenario")->string == scenario && runItem.find("seed")->number == 2)
                want = &runItem;
        ASSERT_TRUE(want) << "grade --json has no " << scenario << " seed 2";
        auto r = run("run '" + tmpl + "' --suite navigation --scenario " + scenario + " --seed 2 --json");
        ASSERT_EQ(r.exit, 0) << r.out;
        auto got = ks::sim::json::parse(r.out, &perr);
        ASSERT_TRUE(got) << perr.message << "\n" << r.out;
        EXPECT_EQ(got->find("ticks")->number, want->find("ticks")->number) << scenario;
        EXPECT_EQ(got->find("scenario")->string, scenario);
        const auto &a = got->find("results")->items, &b = want->find("results")->items;
        ASSERT_EQ(a.size(), b.size()) << scenario;
        int failures = 0;
        for (size_t i = 0; i < a.size(); ++i) {
            EXPECT_EQ(a[i].find("id")->string, b[i].find("id")->string);
            EXPECT_EQ(a[i].find("verdict")->string, b[i].find("verdict")->string) << scenario << " " << a[i].find("id")->string;
            const auto *fa = a[i].find("failure"), *fb = b[i].find("failure");
            ASSERT_EQ(fa == nullptr, fb == nullptr) << scenario << " " << a[i].find("id")->string;
            if (fa) {
                ++failures;
                EXPECT_EQ(fa->find("t_s")->number, fb->find("t_s")->number);
                EXPECT_EQ(fa->find("detail")->string, fb->find("detail")->string);
            }
        }
        if (scenario == "obstacle-front") {
            EXPECT_GT(failures, 0) << "the template fails in obstacle-front: the comparison covers failures";
        }
    }
    // The scenario fixes the world, presses, duration and profile.
    auto clash = run("run '" + tmpl + "' --suite navigation --scenario obstacle-front --world empty");
    EXPECT_EQ(clash.exit, 2) << clash.out;
    EXPECT_NE(clash.out.find("--world does not combine with --suite"), std::string::npos) << clash.out;
    auto unknown = run("run '" + tmpl + "' --suite navigation --scenario obstacle-frnt");
    EXPECT_EQ(unknown.exit, 2) << unknown.out;
    EXPECT_NE(unknown.out.find("obstacle-front"), std::string::npos) << "lists the scenarios:\n" << unknown.out;
}

// The portability check finds the requirement a CyberSim-tuned controller fails on the robot.
TEST_F(GradeCli, ProfilesListWhatPassesInOneProfileAndFailsInTheOther)
{
    const std::string fx = ks::test::selfContainedFixture(kSrc + "/tests/fixtures/controllers/grading", "signed-distance");
    auto r = run("grade '" + fx + "' --profiles robot,cybersim --scenario obstacle-front --seeds 1 --jobs 2 --quiet");
    EXPECT_EQ(r.exit, 1) << r.out;
    EXPECT_NE(r.out.find("Portability check: the 'robot' and the 'cybersim' profile"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("FAILS in robot"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("the two runs first diverge at t = "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("reference_logic.h:"), std::string::npos) << "names the line:\n" << r.out;
    EXPECT_NE(r.out.find("never goes below 0"), std::string::npos) << r.out;

    // The difference's reproduce line names the failing profile, and `run --suite --profile` runs
    // that profile: R4e fails in robot at the reported moment and passes in cybersim.
    const std::string line = "reproduce: kobuki-studio run " + fx + " --suite navigation --scenario obstacle-front --seed 1 --profile robot";
    EXPECT_NE(r.out.find(line), std::string::npos) << r.out;
    auto r4e = [&](const std::string &profile) -> std::string {
        auto one = run("run '" + fx + "' --suite navigation --scenario obstacle-front --seed 1 --profile " + profile + " --json");
        EXPECT_EQ(one.exit, 0) << one.out;
        ks::sim::json::ParseError perr;
        auto got = ks::sim::json::parse(one.out, &perr);
        if (!got || !got->find("results"))
            return "unparsed: " + one.out;
        EXPECT_EQ(got->find("profile")->string, profile);
        for (const auto &res : got->find("results")->items)
            if (res.find("id")->string == "R4e")
                return res.find("verdict")->string;
        return "missing";
    };
    EXPECT_EQ(r4e("robot"), "fail") << "the robot-profile run of the reproduce line must fail R4e as graded";
    EXPECT_EQ(r4e("cybersim"), "pass") << "--profile cybersim must run the scenario in CyberSim's profile";
    auto badProfile = run("run '" + fx + "' --suite navigation --scenario obstacle-front --profile myrio");
    EXPECT_EQ(badProfile.exit, 2) << badProfile.out;
    auto bad = run("grade '" + fx + "' --profiles robot,robot");
    EXPECT_EQ(bad.exit, 2) << bad.out;
}
