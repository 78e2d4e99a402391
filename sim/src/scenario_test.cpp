// scenario_test.cpp - scenario files (strict JSON, file:line:field errors), judging their steps over
// a run's rows, running them in the isolated worker, and state coverage.
//
// Sections: names and descriptions | loader | conditions | judging | running | coverage | registry.
#include "ks/sim/scenario_test.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ks/sim/json.h"
#include "ks/sim/debug/state_probe.h"

namespace fs = std::filesystem;

namespace ks::sim {
namespace {

constexpr int kScenarioVersion = 1;
constexpr double kEps = 1e-9;

const std::vector<std::string> &stepKeys()
{
    static const std::vector<std::string> keys = {"press", "release", "inject", "accel", "expect"};
    return keys;
}

std::string ms(double s)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.0f ms", s * 1000.0);
    return buf;
}

std::string secs(double s)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.2f s", s);
    return buf;
}

} // namespace

// ---- names and descriptions ----

const std::vector<std::string> &injectionNames()
{
    static const std::vector<std::string> names = {"bumpLeft",      "bumpCenter",     "bumpRight",
                                                   "cliffLeft",     "cliffCenter",    "cliffRight",
                                                   "wheelDropLeft", "wheelDropRight", "pickUp"};
    return names;
}

int TestScenario::expectations() const
{
    return int(std::count_if(steps.begin(), steps.end(), [](const TestStep &s) { return s.kind == StepKind::Expect; }));
}

std::string describeExpect(const TestStep &step)
{
    const std::string window = step.window_s < 0 ? std::string("until the end") : "for " + ms(step.window_s);
    switch (step.mode) {
    case ExpectMode::Within: return step.window_s < 0 ? "before the end" : "within " + ms(step.window_s);
    case ExpectMode::Always: return "always " + window;
    case ExpectMode::Never: return "never " + window;
    }
    return {};
}

std::string describeStep(const TestStep &step)
{
    const std::string button = "B" + std::to_string(step.button);
    switch (step.kind) {
    case StepKind::Press:
        return "press " + button + (step.hold_s >= 0 ? " for " + ms(step.hold_s) : std::string());
    case StepKind::Release: return "release " + button;
    case StepKind::Inject:
        if (step.inject == InjectKind::Accel) {
            char buf[128];
            std::snprintf(buf, sizeof buf, "accelerometer (%g, %g, %g) g for %s", step.accel.x, step.accel.y,
                          step.accel.z, ms(step.for_s).c_str());
            return buf;
        }
        return "inject " + injectionNames()[size_t(step.inject)] + " for " + ms(step.for_s);
    case StepKind::Expect: return "expect " + step.condition + " " + describeExpect(step);
    }
    return {};
}

// ---- loader ----

namespace {

bool readButton(const json::Value &v, const std::string &field, json::ReadContext &ctx, int &out)
{
    if (v.isString() && v.string.size() == 2 && v.string[0] == 'B' && v.string[1] >= '0' && v.string[1] <= '2') {
        out = v.string[1] - '0';
        return true;
    }
    ctx.error(v, field, field + " must be a button \"B0\", \"B1\" or \"B2\"", "B0 is the course's Play button");
    return false;
}

/** A duration in ms (>= 0, finite) read into seconds. */
bool readMs(json::ObjectReader &r, std::string_view key, double &out_s)
{
    double v = 0.0;
    if (!r.nonNegative(key, v))
        return false;
    out_s = v / 1000.0;
    return true;
}

std::optional<TestStep> readStep(const json::Value &v, size_t index, json::ReadContext &ctx,
                                 const std::vector<TestStep> &earlier)
{
    const std::string path = "steps[" + std::to_string(index) + "]";
    json::ObjectReader r(v, path, ctx);
    if (!r.ok())
        return std::nullopt;
    TestStep s;
    s.line = v.line;
    const int errorsBefore = ctx.errors;
    if (r.string("id", s.id)) {
        s.namedInFile = true;
        if (s.id.empty())
            ctx.error(*v.find("id"), r.fieldPath("id"), r.fieldPath("id") + " must not be empty");
        for (const auto &e : earlier) {
            if (e.namedInFile && e.id == s.id)
                ctx.error(*v.find("id"), r.fieldPath("id"),
                          "step id \"" + s.id + "\" is already used by the step at line " + std::to_string(e.line),
                          "give every step its own id");
        }
    } else {
        s.id = "step " + std::to_string(index + 1);
    }
    // The kind is the one key among press/release/inject/accel/expect.
    std::vector<const json::Member *> kinds;
    for (const auto &m : v.members) {
        if (std::find(stepKeys().begin(), stepKeys().end(), m.key) != stepKeys().end())
            kinds.push_back(&m);
    }
    if (kinds.empty()) {
        std::string hint = "a step has one of \"press\", \"release\", \"inject\", \"accel\" or \"expect\"";
        for (const auto &m : v.members) {
            if (m.key == "id" || m.key == "after" || m.key == "at_ms" || m.key == "todo")
                continue;
            const std::string near = json::nearest(m.key, stepKeys());
            if (!near.empty()) {
                hint = "did you mean \"" + near + "\"?";
                break;
            }
        }
        ctx.error(v, path, path + " does not say what it does", hint);
    } else if (kinds.size() > 1) {
        ctx.error(v, path, path + " has both \"" + kinds[0]->key + "\" and \"" + kinds[1]->key + "\"",
                  "one action per step; chain steps with \"after\"");
    }
    const std::string kind = kinds.empty() ? std::string() : kinds[0]->key;
    const json::Value *kv = kinds.empty() ? nullptr : &kinds[0]->value;
    const std::string kfield = r.fieldPath(kind);

    std::string after;
    if (r.string("after", after)) {
        int found = -1;
        std::vector<std::string> ids;
        for (size_t i = 0; i < earlier.size(); ++i) {
            ids.push_back(earlier[i].id);
            if (earlier[i].id == after)
                found = int(i);
        }
        if (found < 0) {
            const std::string near = json::nearest(after, ids);
            ctx.error(*v.find("after"), r.fieldPath("after"),
                      "no earlier step has the id \"" + after + "\"",
                      near.empty() ? "\"after\" names the id of a step listed before this one"
                                   : "did you mean \"" + near + "\"?");
        }
        s.afterIndex = found;
    }
    readMs(r, "at_ms", s.at_s);
    r.string("todo", s.todo);

    if (kind == "press" || kind == "release") {
        r.get(kind, false);
        s.kind = kind == "press" ? StepKind::Press : StepKind::Release;
        readButton(*kv, kfield, ctx, s.button);
        if (s.kind == StepKind::Press) {
            double hold = -1.0;
            if (readMs(r, "hold_ms", hold)) {
                if (hold <= 0)
                    ctx.error(*v.find("hold_ms"), r.fieldPath("hold_ms"), r.fieldPath("hold_ms") + " must be > 0");
                s.hold_s = hold;
            }
        }
    } else if (kind == "inject") {
        r.get(kind, false);
        s.kind = StepKind::Inject;
        const auto &names = injectionNames();
        const auto it = kv->isString() ? std::find(names.begin(), names.end(), kv->string) : names.end();
        if (it == names.end()) {
            const std::string near = kv->isString() ? json::nearest(kv->string, names) : std::string();
            std::string list;
            for (const auto &n : names)
                list += (list.empty() ? "" : ", ") + n;
            ctx.error(*kv, kfield,
                      kv->isString() ? "unknown injection \"" + kv->string + "\"" : kfield + " must be a string",
                      near.empty() ? "one of " + list : "did you mean \"" + near + "\"?");
        } else {
            s.inject = InjectKind(it - names.begin());
        }
        readMs(r, "for_ms", s.for_s);
    } else if (kind == "accel") {
        r.get(kind, false);
        s.kind = StepKind::Inject;
        s.inject = InjectKind::Accel;
        json::ObjectReader ar(*kv, kfield, ctx);
        if (ar.ok()) {
            ar.number("x", s.accel.x, true);
            ar.number("y", s.accel.y, true);
            ar.number("z", s.accel.z, true);
            ar.finish();
        }
        s.for_s = 1.0;
        readMs(r, "for_ms", s.for_s);
    } else if (kind == "expect") {
        r.get(kind, false);
        s.kind = StepKind::Expect;
        if (!kv->isString() || kv->string.empty()) {
            ctx.error(*kv, kfield, kfield + " must be a C condition, e.g. \"state == TURN\"");
        } else {
            s.condition = kv->string;
            s.conditionLine = kv->line;
            s.conditionColumn = kv->column;
        }
        int modes = 0;
        double w = 0.0;
        if (readMs(r, "within_ms", w)) {
            s.mode = ExpectMode::Within;
            s.window_s = w;
            ++modes;
        }
        if (readMs(r, "always_ms", w)) {
            s.mode = ExpectMode::Always;
            s.window_s = w;
            ++modes;
        }
        if (readMs(r, "never_ms", w)) {
            s.mode = ExpectMode::Never;
            s.window_s = w;
            ++modes;
        }
        bool flag = false;
        if (r.boolean("always", flag)) {
            s.mode = ExpectMode::Always;
            s.window_s = -1.0;
            modes += flag ? 1 : 0;
            if (!flag)
                ctx.error(*v.find("always"), r.fieldPath("always"), r.fieldPath("always") + " can only be true",
                          "use \"never\": true for the opposite");
        }
        if (r.boolean("never", flag)) {
            s.mode = ExpectMode::Never;
            s.window_s = -1.0;
            modes += flag ? 1 : 0;
            if (!flag)
                ctx.error(*v.find("never"), r.fieldPath("never"), r.fieldPath("never") + " can only be true",
                          "use \"always\": true for the opposite");
        }
        if (modes == 0)
            ctx.error(v, path, path + " says when to check: add \"within_ms\", \"always_ms\", \"never_ms\", "
                                      "\"always\": true or \"never\": true",
                      "e.g. {\"expect\": \"state == TURN\", \"within_ms\": 500}");
        else if (modes > 1)
            ctx.error(v, path, path + " has more than one of within_ms, always_ms, never_ms, always, never",
                      "one window per expectation; add another step for another check");
    }
    r.finish();
    if (ctx.errors != errorsBefore)
        return std::nullopt;
    return s;
}

} // namespace

std::optional<TestScenario> parseTestScenario(const std::string &jsonText, const std::string &fileName,
                                              Diagnostics &diagnostics, bool checkWorld)
{
    json::ParseError perr;
    std::optional<json::Value> doc = json::parse(jsonText, &perr);
    if (!doc) {
        diagnostics.push_back({Severity::Error, fileName, perr.line, perr.column, "", perr.message,
                               "a scenario must be valid JSON"});
        return std::nullopt;
    }
    json::ReadContext ctx{fileName, &diagnostics, 0};
    json::ObjectReader r(*doc, "", ctx);
    if (!r.ok())
        return std::nullopt;
    TestScenario sc;
    sc.sourcePath = fileName;
    std::string format;
    if (r.string("format", format, true) && format != "kobuki-studio-scenario")
        ctx.error(*doc->find("format"), "format", "format must be \"kobuki-studio-scenario\", not \"" + format + "\"",
                  "is this a world or a suite? scenarios are described in docs/scenarios.md");
    int64_t version = 0;
    if (r.integer("version", version, 1, 1000, true) && version != kScenarioVersion)
        ctx.error(*doc->find("version"), "version",
                  "scenario version " + std::to_string(version) + " is not supported (this version reads " +
                      std::to_string(kScenarioVersion) + ")",
                  "update Kobuki Studio or rewrite the scenario in version 1");
    sc.formatVersion = int(version);
    r.string("name", sc.name, true);
    r.string("title", sc.title);
    r.string("world", sc.world);
    int profile = 0;
    if (r.choice("profile", {"robot", "cybersim"}, profile))
        sc.profile = profile == 0 ? KS_PROFILE_ROBOT : KS_PROFILE_CYBERSIM;
    if (r.positive("duration_s", sc.duration_s, true) && sc.duration_s > 3600.0)
        ctx.error(*doc->find("duration_s"), "duration_s", "duration_s must be at most 3600 (one hour)");
    int64_t seed = 1;
    if (r.integer("seed", seed, 0, int64_t(1) << 53))
        sc.seed = uint64_t(seed);
    r.boolean("noise", sc.noise);
    const json::Value *steps = r.get("steps", true);
    if (steps && !steps->isArray()) {
        ctx.error(*steps, "steps", "steps must be a list of steps [{\"press\": \"B0\", \"at_ms\": 1000}, ...]");
    } else if (steps) {
        for (size_t i = 0; i < steps->items.size(); ++i) {
            if (auto s = readStep(steps->items[i], i, ctx, sc.steps))
                sc.steps.push_back(std::move(*s));
            else {
                TestStep placeholder;   // keeps the indices of later steps' "after"
                placeholder.id = "step " + std::to_string(i + 1);
                sc.steps.push_back(std::move(placeholder));
            }
        }
        if (steps->items.size() > 512)
            ctx.error(*steps, "steps", "at most 512 steps");
    }
    r.finish();
    if (ctx.errors == 0) {
        size_t inputs = 0;
        for (const auto &s : sc.steps)
            inputs += s.kind == StepKind::Expect ? 0 : 1;
        if (inputs > kMaxInjections)
            ctx.error(*steps, "steps", "at most " + std::to_string(kMaxInjections) + " press and inject steps");
    }
    if (ctx.errors == 0 && checkWorld) {
        Diagnostics wd;
        if (!testScenarioWorld(sc, wd)) {
            const json::Value *w = doc->find("world");
            ctx.error(w ? *w : *doc, "world",
                      "world \"" + sc.world + "\" cannot be loaded" + (wd.empty() ? std::string() : ": " + wd.front().message),
                      "use a bundled world ('kobuki-studio list worlds') or a path relative to the scenario");
        }
    }
    if (ctx.errors)
        return std::nullopt;
    return sc;
}

std::optional<TestScenario> loadTestScenario(const std::string &path, Diagnostics &diagnostics, bool checkWorld)
{
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        diagnostics.push_back({Severity::Error, path, 0, 0, "", "cannot open the scenario file",
                               "check the path (scenarios are described in docs/scenarios.md)"});
        return std::nullopt;
    }
    std::ostringstream ss;
    ss << in.rdbuf();
    return parseTestScenario(ss.str(), path, diagnostics, checkWorld);
}

std::optional<WorldDef> testScenarioWorld(const TestScenario &scenario, Diagnostics &diagnostics)
{
    std::error_code ec;
    const std::string &w = scenario.world;
    const bool looksLikePath = w.find('/') != std::string::npos ||
                               (w.size() > 5 && w.compare(w.size() - 5, 5, ".json") == 0);
    if (looksLikePath && !scenario.sourcePath.empty()) {
        fs::path p(w);
        if (p.is_relative())
            p = fs::path(scenario.sourcePath).parent_path() / p;
        if (fs::is_regular_file(p, ec))
            return loadWorld(p.string(), diagnostics);
    }
    return resolveWorld(w, diagnostics);
}

// ---- conditions ----

std::optional<std::vector<std::optional<debug::Expr>>> checkConditions(const TestScenario &scenario,
                                                                      const debug::ExprOptions &options,
                                                                      Diagnostics &diagnostics)
{
    std::vector<std::optional<debug::Expr>> out(scenario.steps.size());
    bool ok = true;
    for (size_t i = 0; i < scenario.steps.size(); ++i) {
        const TestStep &s = scenario.steps[i];
        if (s.kind != StepKind::Expect)
            continue;
        debug::ExprError e;
        out[i] = debug::Expr::compile(s.condition, options, &e);
        if (!out[i]) {
            ok = false;
            // The string's column is its opening quote; the expression's columns start after it.
            diagnostics.push_back({Severity::Error, scenario.sourcePath, s.conditionLine,
                                   s.conditionColumn + std::max(e.column, 1), "steps[" + std::to_string(i) + "].expect",
                                   e.message, "the names are those of 'kobuki-studio run --break' (docs/debugging.md)"});
        }
    }
    if (!ok)
        return std::nullopt;
    return out;
}

// ---- judging ----

namespace {

/** First row index with t >= t_s (rows.size() if none). */
size_t rowAtOrAfter(std::span<const TraceRow> rows, double t_s)
{
    auto it = std::lower_bound(rows.begin(), rows.end(), t_s - kEps,
                               [](const TraceRow &r, double t) { return r.t_s < t; });
    return size_t(it - rows.begin());
}

/** When an input step takes place, given its anchor's moment (inputs after a condition: next tick at the earliest). */
double inputStart(const TestStep &step, const TestStep *anchor, double anchorMoment, double period_s)
{
    double start = anchorMoment + step.at_s;
    if (anchor && anchor->kind == StepKind::Expect)
        start = std::max(start, anchorMoment + period_s);
    return start;
}

} // namespace

std::vector<StepOutcome> judgeSteps(const TestScenario &scenario,
                                    const std::vector<std::optional<debug::Expr>> &conditions,
                                    std::span<const TraceRow> rows, std::span<const RowVariables> values,
                                    const std::vector<std::string> &stateNames, double period_s,
                                    const std::string &runEnd)
{
    std::vector<StepOutcome> out(scenario.steps.size());
    const double lastT = rows.empty() ? 0.0 : rows.back().t_s;
    const bool early = !runEnd.empty();
    for (size_t i = 0; i < scenario.steps.size(); ++i) {
        const TestStep &s = scenario.steps[i];
        StepOutcome &o = out[i];
        const TestStep *anchor = s.afterIndex >= 0 ? &scenario.steps[size_t(s.afterIndex)] : nullptr;
        double anchorMoment = 0.0;
        if (anchor) {
            const StepOutcome &a = out[size_t(s.afterIndex)];
            if (a.moment_s < 0) {
                o.status = StepStatus::Skipped;
                o.message = "not run: step '" + anchor->id + "' " +
                            (a.status == StepStatus::Failed ? "failed" : "never happened");
                continue;
            }
            anchorMoment = a.moment_s;
        }
        if (s.kind != StepKind::Expect) {
            o.start_s = inputStart(s, anchor, anchorMoment, period_s);
            if (o.start_s > lastT + kEps) {
                o.status = StepStatus::Skipped;
                o.message = "not run: it would start at t = " + secs(o.start_s) + ", after the run ended at t = " +
                            secs(lastT);
                continue;
            }
            o.status = StepStatus::Applied;
            o.moment_s = o.start_s;
            o.message = describeStep(s) + " at t = " + secs(o.start_s);
            continue;
        }
        // expect
        o.start_s = anchorMoment + s.at_s;
        const debug::Expr *cond = conditions.size() > i && conditions[i] ? &*conditions[i] : nullptr;
        const double end = s.window_s < 0 ? lastT + period_s : o.start_s + s.window_s;
        const size_t first = rowAtOrAfter(rows, o.start_s);
        auto env = [&](size_t k) {
            std::span<const double> v;
            if (k < values.size())
                v = std::span<const double>(values[k]);
            return debug::ExprEnv(&rows[k], true, v);
        };
        auto fail = [&](size_t k, const std::string &what) {
            o.status = StepStatus::Failed;
            if (k < rows.size()) {
                o.failTime_s = rows[k].t_s;
                o.failTick = rows[k].tick;
                o.state = debug::stateName(rows[k].state, stateNames);
                if (cond)
                    o.values = cond->bindings(env(k));
            }
            o.message = what;
        };
        const std::string window = "t = " + secs(o.start_s) + " .. " + (s.window_s < 0 ? secs(lastT) : secs(end));
        if (!cond) {
            fail(rows.size(), "its condition did not compile");
            continue;
        }
        if (first >= rows.size()) {
            fail(rows.size(), "the run ended at t = " + secs(lastT) + " before its window began at t = " +
                                  secs(o.start_s) + (early ? " (" + runEnd + ")" : ""));
            continue;
        }
        size_t k = first;
        bool decided = false;
        for (; k < rows.size() && rows[k].t_s <= end + kEps; ++k) {
            const bool holds = cond->holds(env(k));
            if (s.mode == ExpectMode::Within && holds) {
                o.status = StepStatus::Passed;
                o.moment_s = rows[k].t_s;
                o.message = s.condition + " held at t = " + secs(rows[k].t_s) + " (" +
                            ms(rows[k].t_s - o.start_s) + " after the window began)";
                decided = true;
                break;
            }
            if (s.mode == ExpectMode::Always && !holds) {
                fail(k, s.condition + " stopped holding at t = " + secs(rows[k].t_s) + " (window " + window + ")");
                decided = true;
                break;
            }
            if (s.mode == ExpectMode::Never && holds) {
                fail(k, s.condition + " held at t = " + secs(rows[k].t_s) + " (window " + window + ")");
                decided = true;
                break;
            }
        }
        if (decided)
            continue;
        const bool windowComplete = s.window_s < 0 ? !early : (k < rows.size() || end <= lastT + kEps);
        const size_t lastInWindow = k > first ? k - 1 : first;
        if (s.mode == ExpectMode::Within) {
            if (!windowComplete && early)
                fail(lastInWindow, s.condition + " had not held when the run ended at t = " + secs(lastT) + " (" +
                                       runEnd + ")");
            else if (!windowComplete)
                fail(lastInWindow, s.condition + " had not held by the end of the run at t = " + secs(lastT) +
                                       "; its window ends at t = " + secs(end) + " (make duration_s longer)");
            else
                fail(lastInWindow, s.condition + " did not hold " + describeExpect(s) + " (window " + window + ")");
            continue;
        }
        if (!windowComplete) {
            fail(lastInWindow, early ? "the run ended at t = " + secs(lastT) + " inside its window (" + runEnd + ")"
                                     : "the run ended at t = " + secs(lastT) + " before its window ended at t = " +
                                           secs(end) + " (make duration_s longer)");
            continue;
        }
        o.status = StepStatus::Passed;
        o.moment_s = s.window_s < 0 ? lastT : end;
        o.message = s.condition + (s.mode == ExpectMode::Always ? " held on every tick of " : " was false on every tick of ") +
                    window;
    }
    return out;
}

// ---- running ----

TestRunResult runTestScenario(const ControllerBuild &build, const TestScenario &scenario,
                              const std::vector<std::optional<debug::Expr>> &conditions,
                              const TestRunOptions &options)
{
    TestRunResult result;
    result.seed = options.seed.value_or(scenario.seed);
    Diagnostics wd;
    const std::optional<WorldDef> world = testScenarioWorld(scenario, wd);
    if (!world) {
        result.error = "world \"" + scenario.world + "\" cannot be loaded" + (wd.empty() ? "" : ": " + wd.front().format());
        return result;
    }
    const double period = controlPeriod(scenario.profile);
    const size_t n = scenario.steps.size();

    // An input step is "static" when no expectation is on its chain of anchors: its time is known now.
    std::vector<char> conditional(n, 0);
    for (size_t i = 0; i < n; ++i) {
        const TestStep &s = scenario.steps[i];
        if (s.afterIndex >= 0)
            conditional[i] = scenario.steps[size_t(s.afterIndex)].kind == StepKind::Expect ||
                             conditional[size_t(s.afterIndex)];
    }
    std::vector<double> fixedStart(n, -1.0);
    for (size_t i = 0; i < n; ++i) {
        const TestStep &s = scenario.steps[i];
        if (s.kind == StepKind::Expect || conditional[i])
            continue;
        fixedStart[i] = inputStart(s, nullptr, s.afterIndex >= 0 ? fixedStart[size_t(s.afterIndex)] : 0.0, period);
    }

    RunSpec spec;
    spec.worldPath = fs::absolute(world->sourcePath).string();
    spec.duration_s = scenario.duration_s;
    spec.watchdog_s = options.watchdog_s;
    spec.memoryLimit_MiB = options.memoryLimit_MiB;
    spec.config.profile = scenario.profile;
    spec.config.seed = result.seed;
    spec.config.noise = scenario.noise;
    spec.config.useWorldPresses = false;
    spec.config.defaultPress = false;
    if (options.conditionProbe)
        spec.variables = options.conditionProbe->variables;
    for (const auto &v : options.exprOptions.variables)
        if (spec.variables.size() < kMaxRowVariables)
            spec.variables.push_back(v.name);
    spec.reportVariables = !spec.variables.empty();
    // The judge reads the controller variables in exprOptions order, without the probe's.
    auto controllerValues = [&](const RunOutcome &o) {
        std::vector<int> column;
        for (const auto &v : options.exprOptions.variables) {
            const auto it = std::find(o.variableNames.begin(), o.variableNames.end(), v.name);
            column.push_back(it == o.variableNames.end() ? -1 : int(it - o.variableNames.begin()));
        }
        std::vector<RowVariables> out;
        out.reserve(o.variables.size());
        for (const RowVariables &row : o.variables) {
            RowVariables r(column.size(), std::nan(""));
            for (size_t j = 0; j < column.size(); ++j)
                if (column[j] >= 0 && size_t(column[j]) < row.size())
                    r[j] = row[size_t(column[j])];
            out.push_back(std::move(r));
        }
        return out;
    };

    const double never = scenario.duration_s + 3600.0;
    for (int iteration = 0; iteration <= int(n) + 1; ++iteration) {
        // Inputs from the steps whose times are fixed; a press without hold lasts until its release.
        spec.config.presses.clear();
        spec.config.injections.clear();
        for (size_t i = 0; i < n; ++i) {
            const TestStep &s = scenario.steps[i];
            if (fixedStart[i] < 0)
                continue;
            if (s.kind == StepKind::Press) {
                double hold = s.hold_s;
                if (hold < 0) {
                    hold = never;
                    for (size_t j = i + 1; j < n; ++j) {
                        const TestStep &rel = scenario.steps[j];
                        if (rel.kind == StepKind::Release && rel.button == s.button && fixedStart[j] >= fixedStart[i]) {
                            hold = std::max(fixedStart[j] - fixedStart[i], 1e-6);
                            break;
                        }
                        if (rel.kind == StepKind::Press && rel.button == s.button)
                            break;
                    }
                }
                spec.config.presses.push_back(PressDef{s.button, fixedStart[i], hold});
            } else if (s.kind == StepKind::Inject) {
                spec.config.injections.push_back(
                    SensorInjection{s.inject, fixedStart[i], fixedStart[i] + std::max(s.for_s, 1e-6), s.accel});
            }
        }
        std::sort(spec.config.presses.begin(), spec.config.presses.end(),
                  [](const PressDef &a, const PressDef &b) { return a.at_s < b.at_s; });
        result.outcome = runIsolated(build, spec);
        result.spec = spec;
        ++result.runs;
        if (result.outcome.end == RunEnd::WorkerError) {
            result.error = result.outcome.message;
            return result;
        }
        const std::string runEnd = result.outcome.end == RunEnd::Completed ? std::string() : result.outcome.message;
        result.steps = judgeSteps(scenario, conditions, result.outcome.rows, controllerValues(result.outcome),
                                  options.exprOptions.stateNames, period, runEnd);
        // The earliest conditional input whose anchor is now known gets fixed; run again with it.
        double earliest = -1.0;
        for (size_t i = 0; i < n; ++i) {
            if (scenario.steps[i].kind == StepKind::Expect || fixedStart[i] >= 0 || result.steps[i].start_s < 0 ||
                result.steps[i].status != StepStatus::Applied)
                continue;
            if (earliest < 0 || result.steps[i].start_s < earliest)
                earliest = result.steps[i].start_s;
        }
        if (earliest < 0)
            break;
        for (size_t i = 0; i < n; ++i) {
            if (scenario.steps[i].kind != StepKind::Expect && fixedStart[i] < 0 &&
                result.steps[i].status == StepStatus::Applied && std::fabs(result.steps[i].start_s - earliest) < kEps)
                fixedStart[i] = result.steps[i].start_s;
        }
    }
    for (const auto &o : result.steps) {
        result.passed += o.status == StepStatus::Passed;
        result.failed += o.status == StepStatus::Failed;
        result.skipped += o.status == StepStatus::Skipped;
    }
    result.coverage.stateNames = options.exprOptions.stateNames;
    result.coverage.initialState = options.initialState;
    result.coverage.add(result.outcome.rows);
    if (options.conditionProbe)
        addConditionProbe(result.coverage, *options.conditionProbe, result.outcome.rows, result.outcome.variableNames,
                          result.outcome.variables);
    return result;
}

// ---- coverage ----

void Coverage::add(std::span<const TraceRow> rows)
{
    int32_t prev = -1;
    if (initialState >= 0 && !rows.empty()) {
        ++entered[initialState];
        prev = initialState;
    }
    for (const TraceRow &r : rows) {
        if (r.state < 0)
            continue;
        if (r.state != prev) {
            ++entered[r.state];
            if (prev >= 0)
                ++changes[{prev, r.state}];
        }
        prev = r.state;
    }
}

void Coverage::merge(const Coverage &other)
{
    if (stateNames.empty()) {
        stateNames = other.stateNames;
        initialState = other.initialState;
    }
    for (const auto &[k, v] : other.entered)
        entered[k] += v;
    for (const auto &[k, v] : other.changes)
        changes[k] += v;
    if (conditionEvaluated.size() < other.conditionEvaluated.size()) {
        conditionEvaluated.resize(other.conditionEvaluated.size(), 0);
        conditionHeld.resize(other.conditionEvaluated.size(), 0);
        conditionProbed.resize(other.conditionEvaluated.size(), false);
    }
    for (size_t i = 0; i < other.conditionEvaluated.size(); ++i) {
        conditionEvaluated[i] += other.conditionEvaluated[i];
        conditionHeld[i] += other.conditionHeld[i];
        conditionProbed[i] = conditionProbed[i] || other.conditionProbed[i];
    }
    for (const auto &[k, v] : other.changesByProbe)
        changesByProbe[k] += v;
}

size_t Coverage::statesDeclared() const
{
    return size_t(std::count_if(stateNames.begin(), stateNames.end(), [](const std::string &s) { return !s.empty(); }));
}

size_t Coverage::statesEntered() const
{
    size_t n = 0;
    for (size_t i = 0; i < stateNames.size(); ++i)
        n += !stateNames[i].empty() && entered.count(int32_t(i));
    return n;
}

std::vector<std::string> Coverage::neverEntered() const
{
    std::vector<std::string> out;
    for (size_t i = 0; i < stateNames.size(); ++i)
        if (!stateNames[i].empty() && !entered.count(int32_t(i)))
            out.push_back(stateNames[i]);
    return out;
}

int32_t initialStateOf(const std::string &sourcePath, const std::vector<std::string> &stateNames)
{
    std::ifstream in(sourcePath, std::ios::binary);
    if (!in)
        return -1;
    std::ostringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    const auto decl = debug::findDeclaration(text, "state");
    if (!decl)
        return -1;
    // The declaration's line: "... state = NAME;" (best effort, like the probe's own reading).
    size_t pos = 0;
    for (int line = 1; line < decl->line && pos != std::string::npos; ++line)
        pos = text.find('\n', pos) == std::string::npos ? std::string::npos : text.find('\n', pos) + 1;
    if (pos == std::string::npos)
        return -1;
    const std::string lineText = text.substr(pos, text.find('\n', pos) - pos);
    auto isId = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
    for (size_t k = lineText.find("state"); k != std::string::npos; k = lineText.find("state", k + 1)) {
        if ((k > 0 && isId(lineText[k - 1])) || (k + 5 < lineText.size() && isId(lineText[k + 5])))
            continue;
        size_t j = k + 5;
        while (j < lineText.size() && std::isspace(static_cast<unsigned char>(lineText[j])))
            ++j;
        if (j >= lineText.size() || lineText[j] != '=' || (j + 1 < lineText.size() && lineText[j + 1] == '='))
            continue;
        ++j;
        while (j < lineText.size() && std::isspace(static_cast<unsigned char>(lineText[j])))
            ++j;
        size_t e = j;
        while (e < lineText.size() && isId(lineText[e]))
            ++e;
        const std::string name = lineText.substr(j, e - j);
        for (size_t i = 0; i < stateNames.size(); ++i)
            if (!name.empty() && stateNames[i] == name)
                return int32_t(i);
        return -1;
    }
    return -1;
}

namespace {

std::string trimmed(std::string_view t)
{
    size_t a = 0, b = t.size();
    while (a < b && std::isspace(static_cast<unsigned char>(t[a])))
        ++a;
    while (b > a && std::isspace(static_cast<unsigned char>(t[b - 1])))
        --b;
    return std::string(t.substr(a, b - a));
}

} // namespace

std::optional<ChartModel> chartModelOfGeneratedC(const std::string &cPath, const std::vector<std::string> &stateNames)
{
    std::ifstream in(cPath, std::ios::binary);
    if (!in)
        return std::nullopt;
    auto leafId = [&](const std::string &name) -> int32_t {
        for (size_t i = 0; i < stateNames.size(); ++i)
            if (stateNames[i] == name)
                return int32_t(i);
        return -1;
    };
    ChartModel model;
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);)
        lines.push_back(line);
    // Superstates: #define KS_IN_RUNNING(s) ((s) == DRIVE || (s) == TURN) /* @ks:state S5 RUNNING */
    for (const std::string &line : lines) {
        const size_t def = line.find("#define KS_IN_");
        const size_t anchor = line.find("@ks:state ");
        if (def == std::string::npos || anchor == std::string::npos)
            continue;
        ChartSuperstate sup;
        const size_t paren = line.find('(', def);
        sup.name = line.substr(def + 14, paren == std::string::npos ? 0 : paren - def - 14);
        for (size_t k = line.find("(s) == "); k != std::string::npos && k < anchor; k = line.find("(s) == ", k + 1)) {
            size_t e = k + 7;
            while (e < line.size() && (std::isalnum(static_cast<unsigned char>(line[e])) || line[e] == '_'))
                ++e;
            const int32_t id = leafId(line.substr(k + 7, e - k - 7));
            if (id >= 0)
                sup.leaves.push_back(id);
        }
        if (!sup.name.empty())
            model.superstates.push_back(std::move(sup));
    }
    auto leavesOf = [&](std::string name) {
        const std::string history = "history of ";
        if (name.compare(0, history.size(), history) == 0)
            name = name.substr(history.size());
        if (const int32_t id = leafId(name); id >= 0)
            return std::vector<int32_t>{id};
        for (const auto &sup : model.superstates)
            if (sup.name == name)
                return sup.leaves;
        return std::vector<int32_t>{};
    };
    // Histories: static robotState_t unpausedState = DRIVE; /* @ks:history H1 unpausedState: last state of RUNNING */
    for (const std::string &line : lines) {
        const size_t k = line.find("@ks:history ");
        const size_t of = line.find(": last state of ");
        const size_t eq = line.find(" = ");
        if (k == std::string::npos || of == std::string::npos || eq == std::string::npos || eq > k)
            continue;
        const std::string sup = trimmed(line.substr(of + 16, line.find("*/", of) - of - 16));
        const size_t nameStart = line.rfind(' ', eq - 1);
        const std::string var = line.substr(nameStart + 1, eq - nameStart - 1);
        const std::string init = trimmed(line.substr(eq + 3, line.find(';', eq) - eq - 3));
        for (auto &s : model.superstates)
            if (s.name == sup) {
                s.historyVariable = var;
                s.historyDefault = leafId(init);
            }
    }
    auto isHistoryVar = [&](const std::string &name) {
        return std::any_of(model.superstates.begin(), model.superstates.end(),
                           [&](const ChartSuperstate &s) { return !s.historyVariable.empty() && s.historyVariable == name; });
    };
    // Transitions: /* @ks:transition T9 DRIVE -> TURN, priority 1[, after(800 ms)][: comment] */, then
    // `if (COND) {` / `else if (COND) {` / `else {` / the body itself (the only way out), then the body.
    for (size_t li = 0; li < lines.size(); ++li) {
        const std::string &line = lines[li];
        const size_t k = line.find("@ks:transition ");
        if (k == std::string::npos)
            continue;
        std::string rest = line.substr(k + 15);
        if (const size_t end = rest.find("*/"); end != std::string::npos)
            rest.resize(end);
        const size_t sp = rest.find(' ');
        const size_t arrow = rest.find(" -> ");
        if (sp == std::string::npos || arrow == std::string::npos || arrow < sp)
            continue;
        size_t targetEnd = rest.find(',', arrow);
        if (targetEnd == std::string::npos)
            targetEnd = rest.find(':', arrow);
        ChartTransition t;
        t.id = rest.substr(0, sp);
        t.source = trimmed(rest.substr(sp + 1, arrow - sp - 1));
        t.target = trimmed(rest.substr(arrow + 4, targetEnd == std::string::npos ? std::string::npos : targetEnd - arrow - 4));
        t.label = t.source + " -> " + t.target;
        t.from = leavesOf(t.source);
        t.to = leavesOf(t.target);
        if (const size_t pr = rest.find(", priority "); pr != std::string::npos)
            t.priority = std::atoi(rest.c_str() + pr + 11);
        if (const size_t af = rest.find(", after("); af != std::string::npos)
            t.after_s = std::atof(rest.c_str() + af + 8) / 1000.0;
        t.neverFires = rest.find("(never fires") != std::string::npos;
        size_t bodyFrom = li + 1;
        if (!t.neverFires && li + 1 < lines.size()) {
            const std::string next = trimmed(lines[li + 1]);
            std::string cond;
            for (const char *kw : {"if (", "else if ("})
                if (next.rfind(kw, 0) == 0 && next.size() > std::strlen(kw) + 3 &&
                    next.compare(next.size() - 3, 3, ") {") == 0)
                    cond = next.substr(std::strlen(kw), next.size() - std::strlen(kw) - 3);
            if (!cond.empty()) {
                t.condition = cond;
                t.conditionLine = int(li + 2);
                bodyFrom = li + 2;
            } else if (next == "else {") {
                bodyFrom = li + 2;
            }
            // The guard: without the superstate test (KS_IN_X(state) && ...) and the timer (... >= Nu && ...).
            std::string g = cond;
            bool wrapped = false;   // codegen parenthesises a guard after a superstate test or a timer
            if (g.rfind("KS_IN_", 0) == 0) {
                wrapped = true;
                const size_t close = g.find("(state)");
                g = close == std::string::npos ? g : g.substr(close + 7);
                g = g.rfind(" && ", 0) == 0 ? g.substr(4) : trimmed(g);
            }
            if (t.after_s >= 0) {
                const size_t ge = g.find(" >= ");
                size_t e = ge == std::string::npos ? std::string::npos : g.find_first_not_of("0123456789", ge + 4);
                if (e != std::string::npos && g[e] == 'u') {
                    wrapped = true;
                    g = g.substr(e + 1);
                    g = g.rfind(" && ", 0) == 0 ? g.substr(4) : trimmed(g);
                }
            }
            g = trimmed(g);
            if (wrapped && g.size() >= 2 && g.front() == '(' && g.back() == ')') {
                int depth = 0;
                size_t close = 0;
                for (size_t i = 0; i < g.size(); ++i) {
                    depth += g[i] == '(' ? 1 : g[i] == ')' ? -1 : 0;
                    if (depth == 0) {
                        close = i;
                        break;
                    }
                }
                if (close == g.size() - 1)
                    g = g.substr(1, g.size() - 2);
            }
            t.guard = g;
        }
        // The body, up to the next anchor: `state = X;` (a leaf or a history) and `H = state;` (saved histories).
        for (size_t b = bodyFrom; b < lines.size() && !t.neverFires; ++b) {
            const std::string body = trimmed(lines[b]);
            if (body.find("@ks:") != std::string::npos || body.find("/* ----") != std::string::npos)
                break;
            if (body.rfind("state = ", 0) == 0 && body.back() == ';') {
                const std::string v = trimmed(body.substr(8, body.size() - 9));
                if (isHistoryVar(v))
                    t.targetHistory = v;
                else
                    t.targetLeaf = leafId(v);
            } else if (const size_t eqs = body.find(" = state;"); eqs != std::string::npos &&
                                                                   isHistoryVar(body.substr(0, eqs))) {
                t.savesHistory.push_back(body.substr(0, eqs));
            }
        }
        model.transitions.push_back(std::move(t));
    }
    if (model.transitions.empty())
        return std::nullopt;
    return model;
}

size_t TransitionCoverage::takenCount() const
{
    return size_t(std::count_if(taken.begin(), taken.end(), [](uint64_t n) { return n > 0; }));
}

TransitionCoverage transitionCoverage(const Coverage &coverage, const ChartModel &model)
{
    TransitionCoverage out;
    out.taken.assign(model.transitions.size(), 0);
    auto has = [](const std::vector<int32_t> &v, int32_t id) { return std::find(v.begin(), v.end(), id) != v.end(); };
    const bool probed = coverage.conditionProbed.size() == model.transitions.size();
    auto isProbed = [&](size_t i) { return probed && coverage.conditionProbed[i]; };
    for (size_t i = 0; i < model.transitions.size(); ++i)
        if (isProbed(i))
            out.taken[i] = coverage.conditionHeld[i];
    for (const auto &[change, all] : coverage.changes) {
        uint64_t count = all;
        if (probed) {   // what no held condition explains was taken by a transition without one
            const auto it = coverage.changesByProbe.find(change);
            count -= std::min(count, it == coverage.changesByProbe.end() ? uint64_t(0) : it->second);
            if (count == 0)
                continue;
        }
        std::vector<size_t> matches;
        for (size_t i = 0; i < model.transitions.size(); ++i)
            if (!isProbed(i) && has(model.transitions[i].from, change.first) && has(model.transitions[i].to, change.second))
                matches.push_back(i);
        if (matches.size() == 1) {
            out.taken[matches[0]] += count;
        } else if (matches.size() > 1) {
            std::string ids;
            for (size_t m : matches)
                ids += (ids.empty() ? "" : " or ") + model.transitions[m].id;
            out.ambiguous.push_back(ids + " (" + debug::stateName(change.first, coverage.stateNames) + " -> " +
                                    debug::stateName(change.second, coverage.stateNames) + ") x" + std::to_string(count));
        }
    }
    return out;
}

// ---- registry ----

std::vector<TestScenarioEntry> bundledTestScenarios()
{
    std::vector<TestScenarioEntry> out;
    std::error_code ec;
    for (const auto &e : fs::directory_iterator(fs::path(resourcesDir()) / "scenarios", ec)) {
        if (e.path().extension() != ".json")
            continue;
        std::string stem = e.path().stem().string();
        if (stem.size() > 9 && stem.compare(stem.size() - 9, 9, ".scenario") == 0)
            stem.resize(stem.size() - 9);
        TestScenarioEntry s{stem, "", fs::absolute(e.path()).string()};
        Diagnostics d;
        if (auto def = loadTestScenario(s.path, d, false))
            s.title = def->title;
        out.push_back(std::move(s));
    }
    std::sort(out.begin(), out.end(), [](const auto &a, const auto &b) { return a.name < b.name; });
    return out;
}

} // namespace ks::sim
