// suite.cpp - reads grading suites (versioned JSON) into SuiteDef, with file/line/field diagnostics.
#include "ks/sim/grading/suite.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ks/sim/json.h"
#include "monitor_support.h"

namespace fs = std::filesystem;

namespace ks::sim {
namespace {

constexpr int kSuiteFormat = 1;

std::vector<std::string> monitorIdList()
{
    std::vector<std::string> ids;
    for (const auto &m : monitorRegistry())
        ids.push_back(m.id);
    return ids;
}

bool readPoint(const json::Value &v, const std::string &path, json::ReadContext &ctx, Vec2 &out)
{
    if (!v.isArray() || v.items.size() != 2 || !v.items[0].isNumber() || !v.items[1].isNumber()) {
        ctx.error(v, path, path + " must be a point [x, y] (m)");
        return false;
    }
    out = {v.items[0].number, v.items[1].number};
    return true;
}

/** "goal": {"points": [[x,y],...]} or {"box": [x0, y0, x1, y1]}, plus "within" (s). */
std::optional<GoalDef> readGoal(const json::Value &v, const std::string &path, json::ReadContext &ctx)
{
    json::ObjectReader r(v, path, ctx);
    if (!r.ok())
        return std::nullopt;
    GoalDef g;
    r.nonNegative("within", g.within_s);
    const json::Value *outline = r.get("points", false);
    const json::Value *box = r.get("box", false);
    if (outline && box)
        ctx.error(v, path, path + " has both \"points\" and \"box\"", "keep one of them");
    if (outline) {
        if (!outline->isArray() || outline->items.size() < 3) {
            ctx.error(*outline, r.fieldPath("points"),
                      r.fieldPath("points") + " must be a list of at least 3 points [x, y] (m)");
        } else {
            for (size_t i = 0; i < outline->items.size(); ++i) {
                Vec2 p;
                if (readPoint(outline->items[i], r.fieldPath("points") + "[" + std::to_string(i) + "]",
                              ctx, p))
                    g.outline.push_back(p);
            }
        }
    } else if (box) {
        bool ok = box->isArray() && box->items.size() == 4;
        for (size_t i = 0; ok && i < 4; ++i)
            ok = box->items[i].isNumber();
        if (!ok || box->items[0].number >= box->items[2].number ||
            box->items[1].number >= box->items[3].number) {
            ctx.error(*box, r.fieldPath("box"),
                      r.fieldPath("box") + " must be [x_min, y_min, x_max, y_max] (m) with min < max");
        } else {
            const double x0 = box->items[0].number, y0 = box->items[1].number;
            const double x1 = box->items[2].number, y1 = box->items[3].number;
            g.outline = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
        }
    } else {
        ctx.error(v, path, path + " needs \"points\" (an outline) or a \"box\"");
    }
    r.finish();
    return g;
}

/** "thresholds": {"R3": {"stopAfter_s": 0.6}, ...} validated against the registry. */
void readThresholds(const json::Value &v, const std::string &path, json::ReadContext &ctx,
                    std::map<std::string, Thresholds> &out)
{
    if (!v.isObject()) {
        ctx.error(v, path, path + " must be an object {\"MONITOR\": {\"NAME\": value}}");
        return;
    }
    for (const auto &m : v.members) {
        const std::string mpath = path + "." + m.key;
        const MonitorInfo *info = findMonitor(m.key);
        if (!info) {
            std::string near = json::nearest(m.key, monitorIdList());
            json::Value at;
            at.line = m.line;
            at.column = m.column;
            ctx.error(at, mpath, "unknown monitor \"" + m.key + "\"",
                      near.empty() ? "see 'kobuki-studio list monitors'" : "did you mean \"" + near + "\"?");
            continue;
        }
        if (!m.value.isObject()) {
            ctx.error(m.value, mpath, mpath + " must be an object of threshold values");
            continue;
        }
        std::vector<std::string> names;
        for (const auto &t : info->thresholds)
            names.push_back(t.name);
        for (const auto &t : m.value.members) {
            const std::string tpath = mpath + "." + t.key;
            if (std::find(names.begin(), names.end(), t.key) == names.end()) {
                std::string near = json::nearest(t.key, names);
                json::Value at;
                at.line = t.line;
                at.column = t.column;
                ctx.error(at, tpath, "monitor " + m.key + " has no threshold \"" + t.key + "\"",
                          near.empty() ? "see 'kobuki-studio list monitors'" : "did you mean \"" + near + "\"?");
                continue;
            }
            if (!t.value.isNumber()) {
                ctx.error(t.value, tpath, tpath + " must be a number");
                continue;
            }
            out[m.key][t.key] = t.value.number;
        }
    }
}

bool readProfile(json::ObjectReader &r, KsProfile &out)
{
    int idx = 0;
    if (!r.choice("profile", {"robot", "cybersim"}, idx))
        return false;
    out = idx == 0 ? KS_PROFILE_ROBOT : KS_PROFILE_CYBERSIM;
    return true;
}

void readPresses(const json::Value &v, const std::string &path, json::ReadContext &ctx,
                 std::vector<PressDef> &out)
{
    if (!v.isArray()) {
        ctx.error(v, path, path + " must be a list of presses {\"at\": s, \"hold\": s}");
        return;
    }
    for (size_t i = 0; i < v.items.size(); ++i) {
        const std::string ppath = path + "[" + std::to_string(i) + "]";
        json::ObjectReader r(v.items[i], ppath, ctx);
        if (!r.ok())
            continue;
        PressDef p;
        r.nonNegative("at", p.at_s, true);
        r.positive("hold", p.hold_s);
        int64_t button = 0;
        if (r.integer("button", button, 0, 2))
            p.button = int(button);
        r.finish();
        if (!out.empty() && p.at_s < out.back().at_s + out.back().hold_s)
            ctx.error(v.items[i], ppath + ".at",
                      ppath + ".at is before the previous press was released",
                      "list presses in time order, each after the previous release");
        out.push_back(p);
    }
}

ScenarioDef readScenario(const json::Value &v, const std::string &path, json::ReadContext &ctx,
                         KsProfile defProfile, int defSeeds)
{
    ScenarioDef s;
    s.line = v.line;
    s.profile = defProfile;
    s.seeds = defSeeds;
    json::ObjectReader r(v, path, ctx);
    if (!r.ok())
        return s;
    r.string("name", s.name, true);
    r.string("title", s.title);
    r.string("world", s.world, true);
    if (const json::Value *st = r.get("start", false)) {
        json::ObjectReader sr(*st, r.fieldPath("start"), ctx);
        Pose p;
        double yaw_deg = 0.0;
        sr.number("x", p.x_m, true);
        sr.number("y", p.y_m, true);
        sr.number("yaw_deg", yaw_deg, true);
        p.yaw_rad = yaw_deg * grading::kRadPerDeg;
        sr.finish();
        s.start = p;
    }
    if (const json::Value *j = r.get("jitter", false)) {
        json::ObjectReader jr(*j, r.fieldPath("jitter"), ctx);
        jr.nonNegative("xy", s.jitterXY_m);
        jr.nonNegative("yaw_deg", s.jitterYaw_deg);
        jr.finish();
    }
    if (const json::Value *p = r.get("presses", false))
        readPresses(*p, r.fieldPath("presses"), ctx, s.presses);
    r.positive("duration", s.duration_s, true);
    if (const json::Value *g = r.get("goal", false))
        s.goal = readGoal(*g, r.fieldPath("goal"), ctx);
    readProfile(r, s.profile);
    int64_t seeds = s.seeds;
    if (r.integer("seeds", seeds, 1, 100))
        s.seeds = int(seeds);
    if (const json::Value *m = r.get("monitors", true)) {
        if (!m->isArray() || m->items.empty()) {
            ctx.error(*m, r.fieldPath("monitors"), r.fieldPath("monitors") + " must be a non-empty list of monitor ids");
        } else {
            for (size_t i = 0; i < m->items.size(); ++i) {
                const auto &item = m->items[i];
                const std::string ipath = r.fieldPath("monitors") + "[" + std::to_string(i) + "]";
                if (!item.isString()) {
                    ctx.error(item, ipath, ipath + " must be a monitor id such as \"R3\"");
                } else if (!findMonitor(item.string)) {
                    std::string near = json::nearest(item.string, monitorIdList());
                    ctx.error(item, ipath, "unknown monitor \"" + item.string + "\"",
                              near.empty() ? "see 'kobuki-studio list monitors'" : "did you mean \"" + near + "\"?");
                } else if (std::find(s.monitors.begin(), s.monitors.end(), item.string) != s.monitors.end()) {
                    ctx.error(item, ipath, "monitor \"" + item.string + "\" is listed twice");
                } else {
                    s.monitors.push_back(item.string);
                }
            }
        }
    }
    if (const json::Value *t = r.get("thresholds", false))
        readThresholds(*t, r.fieldPath("thresholds"), ctx, s.thresholds);
    r.finish();
    if (s.goal && s.goal->within_s > 0.0 && !s.presses.empty() &&
        s.presses.front().at_s + s.goal->within_s > s.duration_s + 1e-9)
        ctx.error(v, r.fieldPath("goal.within"),
                  "the goal budget ends after the run (" + grading::num(s.presses.front().at_s + s.goal->within_s, 1) +
                      " s > duration " + grading::num(s.duration_s, 1) + " s)",
                  "make duration at least the first press time plus goal.within");
    return s;
}

} // namespace

Thresholds SuiteDef::thresholdsFor(const ScenarioDef &scenario, const std::string &monitorId) const
{
    Thresholds out;
    if (auto it = thresholds.find(monitorId); it != thresholds.end())
        out = it->second;
    if (auto it = scenario.thresholds.find(monitorId); it != scenario.thresholds.end()) {
        for (const auto &[k, v] : it->second)
            out[k] = v;
    }
    return out;
}

std::vector<std::string> SuiteDef::monitorIds() const
{
    std::vector<std::string> out;
    for (const auto &m : monitorRegistry()) {
        for (const auto &s : scenarios) {
            if (std::find(s.monitors.begin(), s.monitors.end(), m.id) != s.monitors.end()) {
                out.push_back(m.id);
                break;
            }
        }
    }
    return out;
}

std::optional<SuiteDef> parseSuite(const std::string &jsonText, const std::string &fileName,
                                   Diagnostics &diagnostics, bool checkWorlds)
{
    json::ParseError perr;
    auto doc = json::parse(jsonText, &perr);
    if (!doc) {
        diagnostics.push_back({Severity::Error, fileName, perr.line, perr.column, "", perr.message,
                               "the suite must be valid JSON"});
        return std::nullopt;
    }
    json::ReadContext ctx{fileName, &diagnostics, 0};
    json::ObjectReader r(*doc, "", ctx);
    if (!r.ok())
        return std::nullopt;
    SuiteDef suite;
    suite.sourcePath = fileName;
    int64_t format = 0;
    if (r.integer("format", format, 1, 1000, true) && format != kSuiteFormat)
        ctx.error(*doc->find("format"), "format",
                  "suite format " + std::to_string(format) + " is not supported (this version reads " +
                      std::to_string(kSuiteFormat) + ")",
                  "update Kobuki Studio or rewrite the suite in format 1");
    suite.formatVersion = int(format);
    r.string("name", suite.name, true);
    r.string("title", suite.title);
    r.string("description", suite.description);
    KsProfile profile = KS_PROFILE_ROBOT;
    readProfile(r, profile);
    int64_t seeds = 3;
    r.integer("seeds", seeds, 1, 100);
    if (const json::Value *p = r.get("points", false)) {
        if (!p->isObject()) {
            ctx.error(*p, "points", "points must be an object {\"R1\": 10, ...}");
        } else {
            for (const auto &m : p->members) {
                json::Value at;
                at.line = m.line;
                at.column = m.column;
                if (!findMonitor(m.key)) {
                    std::string near = json::nearest(m.key, monitorIdList());
                    ctx.error(at, "points." + m.key, "unknown monitor \"" + m.key + "\"",
                              near.empty() ? "see 'kobuki-studio list monitors'" : "did you mean \"" + near + "\"?");
                } else if (!m.value.isNumber() || m.value.number < 0.0) {
                    ctx.error(m.value, "points." + m.key, "points." + m.key + " must be a number >= 0");
                } else {
                    suite.points[m.key] = m.value.number;
                }
            }
        }
    }
    if (const json::Value *t = r.get("thresholds", false))
        readThresholds(*t, "thresholds", ctx, suite.thresholds);
    if (const json::Value *sc = r.get("scenarios", true)) {
        if (!sc->isArray() || sc->items.empty()) {
            ctx.error(*sc, "scenarios", "scenarios must be a non-empty list");
        } else {
            for (size_t i = 0; i < sc->items.size(); ++i) {
                ScenarioDef s = readScenario(sc->items[i], "scenarios[" + std::to_string(i) + "]", ctx,
                                             profile, int(seeds));
                for (const auto &prev : suite.scenarios) {
                    if (!s.name.empty() && prev.name == s.name)
                        ctx.error(sc->items[i], "scenarios[" + std::to_string(i) + "].name",
                                  "scenario name \"" + s.name + "\" is used twice");
                }
                suite.scenarios.push_back(std::move(s));
            }
        }
    }
    r.finish();
    if (ctx.errors == 0 && checkWorlds) {
        for (size_t i = 0; i < suite.scenarios.size(); ++i) {
            Diagnostics wd;
            if (!scenarioWorld(suite, suite.scenarios[i], wd)) {
                const json::Value &item = doc->find("scenarios")->items[i];
                const json::Value *w = item.find("world");
                ctx.error(w ? *w : item, "scenarios[" + std::to_string(i) + "].world",
                          "world \"" + suite.scenarios[i].world + "\" cannot be loaded" +
                              (wd.empty() ? std::string() : ": " + wd.front().message),
                          "use a bundled world ('kobuki-studio list worlds') or a path relative to the suite");
            }
        }
    }
    if (ctx.errors)
        return std::nullopt;
    return suite;
}

std::optional<SuiteDef> loadSuite(const std::string &path, Diagnostics &diagnostics, bool checkWorlds)
{
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        diagnostics.push_back({Severity::Error, path, 0, 0, "", "cannot open the suite file",
                               "check the path, or use a bundled suite ('kobuki-studio list suites')"});
        return std::nullopt;
    }
    std::ostringstream ss;
    ss << in.rdbuf();
    return parseSuite(ss.str(), path, diagnostics, checkWorlds);
}

std::vector<SuiteEntry> bundledSuites()
{
    std::vector<SuiteEntry> out;
    std::error_code ec;
    for (const auto &e : fs::directory_iterator(fs::path(resourcesDir()) / "suites", ec)) {
        if (e.path().extension() != ".json")
            continue;
        SuiteEntry s{e.path().stem().string(), "", fs::absolute(e.path()).string()};
        Diagnostics d;
        if (auto def = loadSuite(s.path, d, false))
            s.title = def->title;
        out.push_back(std::move(s));
    }
    std::sort(out.begin(), out.end(), [](const auto &a, const auto &b) { return a.name < b.name; });
    return out;
}

std::optional<SuiteDef> resolveSuite(const std::string &nameOrPath, Diagnostics &diagnostics)
{
    std::error_code ec;
    if (fs::is_regular_file(nameOrPath, ec))
        return loadSuite(nameOrPath, diagnostics);
    for (const auto &s : bundledSuites()) {
        if (s.name == nameOrPath)
            return loadSuite(s.path, diagnostics);
    }
    std::vector<std::string> names;
    for (const auto &s : bundledSuites())
        names.push_back(s.name);
    std::string near = json::nearest(nameOrPath, names);
    std::string list;
    for (const auto &n : names)
        list += (list.empty() ? "" : ", ") + n;
    diagnostics.push_back({Severity::Error, nameOrPath, 0, 0, "--suite",
                           "no suite file or bundled suite named '" + nameOrPath + "'",
                           near.empty() ? "bundled suites: " + list : "did you mean '" + near + "'?"});
    return std::nullopt;
}

std::optional<WorldDef> scenarioWorld(const SuiteDef &suite, const ScenarioDef &scenario,
                                      Diagnostics &diagnostics)
{
    std::error_code ec;
    const bool looksLikePath = scenario.world.find('/') != std::string::npos ||
                               (scenario.world.size() > 5 &&
                                scenario.world.compare(scenario.world.size() - 5, 5, ".json") == 0);
    if (looksLikePath && !suite.sourcePath.empty()) {
        fs::path p = fs::path(scenario.world);
        if (p.is_relative())
            p = fs::path(suite.sourcePath).parent_path() / p;
        if (fs::is_regular_file(p, ec))
            return loadWorld(p.string(), diagnostics);
    }
    return resolveWorld(scenario.world, diagnostics);
}

Pose jitteredStart(const ScenarioDef &scenario, const Pose &base, uint64_t seed)
{
    // splitmix64: a few well-mixed numbers per (scenario, seed), stable across platforms.
    uint64_t state = seed * 0x9E3779B97F4A7C15ull;
    for (char c : scenario.name)
        state = (state ^ uint64_t(uint8_t(c))) * 0x100000001B3ull;
    auto next = [&state] {
        uint64_t z = (state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        z ^= z >> 31;
        return double(z >> 11) / double(1ull << 53) * 2.0 - 1.0;  // [-1, 1)
    };
    Pose p = base;
    p.x_m += scenario.jitterXY_m * next();
    p.y_m += scenario.jitterXY_m * next();
    p.yaw_rad += scenario.jitterYaw_deg * grading::kRadPerDeg * next();
    return p;
}

} // namespace ks::sim
