// portability.cpp - grades a controller in two profiles and explains where the verdicts part.
#include "ks/sim/grading/portability.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "monitor_support.h"

namespace fs = std::filesystem;

namespace ks::sim {
namespace {

/** The text with comments blanked (newlines kept, so line numbers stay). */
std::string withoutComments(const std::string &s)
{
    std::string out = s;
    enum { Code, Line, Block, Str, Chr } st = Code;
    for (size_t i = 0; i < out.size(); ++i) {
        const char c = out[i], n = i + 1 < out.size() ? out[i + 1] : '\0';
        switch (st) {
        case Code:
            if (c == '/' && n == '/') {
                st = Line;
                out[i] = ' ';
            } else if (c == '/' && n == '*') {
                st = Block;
                out[i] = out[i + 1] = ' ';
                ++i;
            } else if (c == '"') {
                st = Str;
            } else if (c == '\'') {
                st = Chr;
            }
            break;
        case Line:
            if (c == '\n')
                st = Code;
            else
                out[i] = ' ';
            break;
        case Block:
            if (c == '*' && n == '/') {
                out[i] = out[i + 1] = ' ';
                ++i;
                st = Code;
            } else if (c != '\n') {
                out[i] = ' ';
            }
            break;
        case Str:
        case Chr:
            if (c == '\\')
                ++i;
            else if ((st == Str && c == '"') || (st == Chr && c == '\'') || c == '\n')
                st = Code;
            break;
        }
    }
    return out;
}

std::string trim(const std::string &s)
{
    const size_t a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
    return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

/** First time the two runs' true poses differ by > 5 cm or > 5 deg (b sampled at a's times). */
double divergence(const std::vector<TraceRow> &a, const std::vector<TraceRow> &b)
{
    size_t j = 0;
    for (const TraceRow &ra : a) {
        while (j + 1 < b.size() && b[j + 1].t_s <= ra.t_s + 1e-9)
            ++j;
        if (b.empty() || b[j].t_s > ra.t_s + 1e-9)
            continue;
        const TraceRow &rb = b[j];
        const double d = std::hypot(ra.pose.x_m - rb.pose.x_m, ra.pose.y_m - rb.pose.y_m);
        const double yaw = std::fabs(grading::toDeg(grading::wrapRad(ra.pose.yaw_rad - rb.pose.yaw_rad)));
        if (d > 0.05 || yaw > 5.0)
            return ra.t_s;
    }
    return -1.0;
}

const MonitorResult *resultOf(const RunRecord &run, const std::string &id)
{
    for (const auto &r : run.results)
        if (r.id == id)
            return &r;
    return nullptr;
}

/** Reruns one scenario x seed in `profileSuite` and returns its rows (empty on failure). */
std::vector<TraceRow> rerun(const ControllerBuild &build, const SuiteDef &profileSuite, const std::string &scenario,
                            uint64_t seed, const std::string &dir)
{
    Diagnostics d;
    auto run = scenarioRun(profileSuite, scenario, seed, d);
    std::string error;
    if (!run || !writeScenarioWorld(*run, (fs::path(dir) / (scenario + "-" + std::to_string(seed) + "-" +
                                                           profileName(run->scenario.profile) + ".json"))
                                              .string(),
                                    &error))
        return {};
    return runIsolated(build, run->spec).rows;
}

} // namespace

const char *profileName(KsProfile profile) { return profile == KS_PROFILE_CYBERSIM ? "cybersim" : "robot"; }

std::vector<OdometryHint> odometryHints(const std::string &sourceText)
{
    std::vector<OdometryHint> out;
    const std::string code = withoutComments(sourceText);
    std::istringstream lines(code), original(sourceText);
    // netDistance on the line and a comparison with a negated value ("<= -backup", "< -100", "< 0").
    const std::regex mentionsDist(R"(\bnetDistance\b)"), cmpNegative(R"((<=?|>=?|==)\s*-\s*[\w(])"),
        negDist(R"(-\s*[0-9]+\s*(<=?|>=?|==)\s*netDistance\b)"), distBelowZero(R"(\bnetDistance\s*<\s*0\b)");
    const std::regex angleCmp(R"(\bnetAngle\s*(?:<=?|>=?|==|!=)\s*(-?\s*[0-9]+))"),
        cmpAngle(R"((-?\s*[0-9]+)\s*(?:<=?|>=?|==|!=)\s*netAngle\b)");
    std::string line, orig;
    int number = 0;
    while (std::getline(lines, line)) {
        std::getline(original, orig);
        ++number;
        if ((std::regex_search(line, mentionsDist) && std::regex_search(line, cmpNegative)) ||
            std::regex_search(line, negDist) || std::regex_search(line, distBelowZero))
            out.push_back({"", number, trim(orig),
                           "compares netDistance with a negative value: on the robot netDistance is the distance "
                           "travelled and never goes below 0 (CyberSim's was signed)"});
        std::smatch m;
        std::string rest = line;
        bool flagged = false;
        for (const std::regex *re : {&angleCmp, &cmpAngle}) {
            if (!flagged && std::regex_search(rest, m, *re)) {
                std::string v = m[1].str();
                v.erase(std::remove(v.begin(), v.end(), ' '), v.end());
                if (std::abs(std::atol(v.c_str())) > 180) {
                    out.push_back({"", number, trim(orig),
                                   "expects netAngle beyond +-180 (" + v + "): on the robot netAngle is wrapped to "
                                   "[-180, 180) (CyberSim's was cumulative)"});
                    flagged = true;
                }
            }
        }
    }
    return out;
}

SuiteDef withProfile(const SuiteDef &suite, KsProfile profile)
{
    SuiteDef s = suite;
    for (auto &sc : s.scenarios)
        sc.profile = profile;
    return s;
}

PortabilityReport compareProfiles(const ControllerBuild &build, const SuiteDef &suite, KsProfile a, KsProfile b,
                                  const GradeOptions &options)
{
    PortabilityReport rep;
    rep.first = a;
    rep.second = b;
    const SuiteDef sa = withProfile(suite, a), sb = withProfile(suite, b);
    rep.firstReport = gradeBuild(build, sa, options);
    rep.secondReport = gradeBuild(build, sb, options);
    rep.firstReport.profileArg = profileName(a);    // its reproduce lines must name the profile
    rep.secondReport.profileArg = profileName(b);
    {
        // The source and the local headers it includes (a fixture's logic may live in one).
        auto read = [](const fs::path &path) {
            std::ifstream in(path, std::ios::binary);
            std::ostringstream ss;
            ss << in.rdbuf();
            return ss.str();
        };
        const fs::path src = build.sourcePath;
        const std::string text = read(src);
        std::vector<fs::path> files = {src};
        const std::regex include(R"re(#\s*include\s*"([^"]+)")re");
        for (std::sregex_iterator it(text.begin(), text.end(), include), end; it != end; ++it) {
            std::error_code ec;
            const fs::path h = src.parent_path() / (*it)[1].str();
            if (fs::is_regular_file(h, ec))
                files.push_back(h);
        }
        for (const auto &f : files) {
            for (auto h : odometryHints(f == src ? text : read(f))) {
                h.file = f.lexically_normal().string();
                rep.hints.push_back(std::move(h));
            }
        }
    }
    if (!build.ok)
        return rep;
    for (const auto &req : rep.firstReport.requirements) {
        for (size_t i = 0; i < rep.firstReport.runs.size() && i < rep.secondReport.runs.size(); ++i) {
            const RunRecord &ra = rep.firstReport.runs[i], &rb = rep.secondReport.runs[i];
            const MonitorResult *va = resultOf(ra, req.id), *vb = resultOf(rb, req.id);
            // Fails in exactly one profile (passes, or never gets into the situation, in the other).
            if (!va || !vb || (va->verdict == Verdict::Fail) == (vb->verdict == Verdict::Fail))
                continue;
            ProfileDifference d;
            d.requirement = req.id;
            d.scenario = ra.scenario;
            d.seed = ra.seed;
            d.first = va->verdict;
            d.second = vb->verdict;
            d.failure = va->verdict == Verdict::Fail ? va->failure : vb->failure;
            rep.differences.push_back(std::move(d));
        }
    }
    // Where the two runs part: rerun the first few differing scenario x seed pairs in both profiles.
    std::string dir = (fs::temp_directory_path() / "ks-portability-XXXXXX").string();
    if (!rep.differences.empty() && mkdtemp(dir.data())) {
        std::map<std::pair<std::string, uint64_t>, double> seen;
        for (auto &d : rep.differences) {
            const auto key = std::make_pair(d.scenario, d.seed);
            auto it = seen.find(key);
            if (it == seen.end()) {
                if (seen.size() >= 8)
                    continue;
                const double t = divergence(rerun(build, sa, d.scenario, d.seed, dir),
                                            rerun(build, sb, d.scenario, d.seed, dir));
                it = seen.emplace(key, t).first;
            }
            d.divergedAt_s = it->second;
            d.divergenceChecked = true;
        }
        std::error_code ec;
        fs::remove_all(dir, ec);
    }
    return rep;
}

std::string formatPortability(const PortabilityReport &r)
{
    std::ostringstream out;
    const std::string a = profileName(r.first), b = profileName(r.second);
    out << "Portability check: the '" << a << "' and the '" << b << "' profile\n"
        << "  " << a << ": score " << grading::num(r.firstReport.score, 1) << " / "
        << grading::num(r.firstReport.maxScore, 1) << "\n"
        << "  " << b << ": score " << grading::num(r.secondReport.score, 1) << " / "
        << grading::num(r.secondReport.maxScore, 1) << "\n";
    if (r.differences.empty()) {
        out << "Every requirement has the same verdict in both profiles.\n";
    } else {
        out << "\nRequirements that pass in one profile and fail in the other:\n";
        for (const auto &d : r.differences) {
            const MonitorInfo *m = findMonitor(d.requirement);
            const bool failsSecond = d.second == Verdict::Fail;
            out << "  " << d.requirement << " " << (m ? m->title : std::string()) << ": " << d.scenario << " seed "
                << d.seed << ": " << ((failsSecond ? d.first : d.second) == Verdict::Pass ? "passes in " : "not exercised in ")
                << (failsSecond ? a : b) << ", FAILS in " << (failsSecond ? b : a);
            if (d.failure)
                out << " at " << grading::formatTime(d.failure->t_s) << " (" << d.failure->detail << ")";
            out << "\n      reproduce: " << reproduceCommand(failsSecond ? r.secondReport : r.firstReport, d.scenario, d.seed)
                << "\n";
            if (d.divergedAt_s >= 0.0)
                out << "      the two runs first diverge at " << grading::formatTime(d.divergedAt_s)
                    << " (true pose > 5 cm or 5 deg apart)\n";
            else if (d.divergenceChecked)
                out << "      the two runs' paths stay within 5 cm / 5 deg of each other\n";
        }
    }
    // The lines are a textual scan (an #ifdef'd-out line counts too): shown only to explain a difference.
    if (!r.hints.empty() && !r.differences.empty()) {
        out << "\nLikely causes in the source:\n";
        for (const auto &h : r.hints)
            out << "  " << h.file << ":" << h.line << ": " << h.code << "\n      " << h.why << "\n";
    }
    out << "\nThe robot's netDistance counts the distance travelled (never negative) and wraps netAngle to\n"
           "[-180, 180); CyberSim's netDistance was signed and its netAngle cumulative (docs/student-guide.md).\n";
    return out.str();
}

} // namespace ks::sim
