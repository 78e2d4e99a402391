// Tests of the state probe: enum parsing, ELF symbols, and reading the template's state live.
#include "ks/sim/debug/state_probe.h"

#include "controller_fixture.h"

#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

using namespace ks::sim;
using namespace ks::sim::debug;

namespace {

std::string readText(const std::string &path)
{
    std::ifstream in(path);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

enum TemplateState { INITIAL, PAUSE_WAIT_BUTTON_RELEASE, UNPAUSE_WAIT_BUTTON_PRESS,
                     UNPAUSE_WAIT_BUTTON_RELEASE, DRIVE, TURN };

// Calls the controller once with the given inputs.
void callController(KsControllerFn fn, bool b0, int32_t netDistance = 0, int32_t netAngle = 0)
{
    KobukiSensors_t sensors{};
    sensors.buttons.B0 = b0;
    int16_t left = 0, right = 0;
    fn(200, netDistance, netAngle, sensors, accelerometer_t{0, 0, 1}, &right, &left, true);
}

std::string describe(const Diagnostics &diagnostics)
{
    std::string out;
    for (const Diagnostic &d : diagnostics)
        out += d.format() + "\n";
    return out;
}

} // namespace

TEST(StateProbe, ParsesTheTemplateShapeOfEnums)
{
    const char *source = R"(
/* enum { NOT_THIS } in a comment */
#define BASE 10
typedef enum {
    INITIAL,            // 0
    WAIT = 3,
    GO,                 /* 4 */
    BACK = WAIT + 5,
    HEX = 0x20,
    NEG = -2,
    AFTER_NEG,
    FROM_DEFINE = BASE,
} robotState_t;
enum tagged { A, B };
typedef enum mode { M0 = 1, M1 } mode_t;
const char *s = "enum { X }";
)";
    Diagnostics diags;
    const auto enums = parseEnums(source, "c.c", &diags);
    EXPECT_TRUE(diags.empty()) << describe(diags);
    ASSERT_EQ(enums.size(), 3u) << "three enums outside comments and strings";
    const EnumDef &e = enums[0];
    EXPECT_EQ(e.typeName, "robotState_t");
    EXPECT_EQ(e.line, 4);
    std::vector<std::pair<std::string, int64_t>> got;
    for (const auto &v : e.values)
        got.emplace_back(v.name, v.value);
    const std::vector<std::pair<std::string, int64_t>> want = {
        {"INITIAL", 0}, {"WAIT", 3}, {"GO", 4}, {"BACK", 8}, {"HEX", 32}, {"NEG", -2},
        {"AFTER_NEG", -1}, {"FROM_DEFINE", 10}};
    EXPECT_EQ(got, want);
    EXPECT_EQ(enums[1].tag, "tagged");
    EXPECT_EQ(enums[1].typeName, "");
    EXPECT_EQ(enums[2].tag, "mode");
    EXPECT_EQ(enums[2].typeName, "mode_t");
    EXPECT_EQ(enums[2].values.at(1).value, 2);
}

TEST(StateProbe, WarnsAboutEnumValuesItCannotWorkOut)
{
    Diagnostics diags;
    const auto enums = parseEnums("typedef enum {\n A = sizeof(int),\n B\n} s_t;", "x.c", &diags);
    ASSERT_EQ(enums.size(), 1u);
    ASSERT_EQ(diags.size(), 1u);
    EXPECT_EQ(diags[0].line, 2);
    EXPECT_EQ(diags[0].severity, Severity::Warning);
    EXPECT_EQ(diags[0].message, "cannot work out the value of enumerator 'A'; the debugger numbers it 0");
    EXPECT_EQ(enums[0].values.at(1).value, 1) << "B follows the fallback value of A";
}

TEST(StateProbe, FindsDeclarationsNotUses)
{
    const char *source = "int f(int state) { return state; }\n"
                         "void g(void) {\n  static robotState_t state = INITIAL;\n  state = DRIVE;\n}\n";
    const auto decl = findDeclaration(source, "state");
    ASSERT_TRUE(decl.has_value());
    EXPECT_EQ(decl->line, 3);
    EXPECT_EQ(decl->typeName, "robotState_t");
    EXPECT_TRUE(decl->isStatic);
    EXPECT_FALSE(findDeclaration(source, "missing").has_value());
}

TEST(StateProbe, ReadsTheTemplateStateThroughAWholeSquare)
{
    std::string log;
    const std::string so = ks::test::buildModule(ks::test::templateSourcePath(), "-O1", &log);
    ASSERT_FALSE(so.empty()) << "the template should compile: " << log;
    std::string error;
    auto module = ControllerModule::load(so, &error);
    ASSERT_TRUE(module) << error;

    Diagnostics diags;
    auto probe = StateProbe::attach(ks::test::templateSourcePath(), so, module->handle(), &diags);
    ASSERT_TRUE(probe.has_value()) << describe(diags);
    EXPECT_TRUE(diags.empty()) << describe(diags);
    EXPECT_EQ(probe->enumTypeName(), "robotState_t");
    EXPECT_EQ(probe->names(), (std::vector<std::string>{"INITIAL", "PAUSE_WAIT_BUTTON_RELEASE",
                                                        "UNPAUSE_WAIT_BUTTON_PRESS",
                                                        "UNPAUSE_WAIT_BUTTON_RELEASE", "DRIVE", "TURN"}));
    EXPECT_EQ(probe->name(probe->read()), "INITIAL") << "before the first call the state is INITIAL";

    std::vector<std::string> seen;
    auto step = [&](bool b0, int32_t dist, int32_t angle) {
        callController(module->controller(), b0, dist, angle);
        seen.push_back(probe->name(probe->read()));
    };
    step(false, 0, 0);      // INITIAL -> wait for press
    step(true, 0, 0);       // pressed
    step(false, 0, 0);      // released: start driving
    step(false, 100, 0);    // still driving
    step(false, 250, 0);    // 250 mm: turn
    step(false, 250, -90);  // 90 degrees: drive again
    step(true, 260, -90);   // pause
    step(false, 260, -90);  // released: wait for press
    const std::vector<std::string> want = {
        "UNPAUSE_WAIT_BUTTON_PRESS", "UNPAUSE_WAIT_BUTTON_RELEASE", "DRIVE", "DRIVE", "TURN", "DRIVE",
        "PAUSE_WAIT_BUTTON_RELEASE", "UNPAUSE_WAIT_BUTTON_PRESS"};
    EXPECT_EQ(seen, want) << "the probe should follow the template's states press by press";

    // The template's other statics are readable too (for "why not").
    std::vector<double> values;
    probe->readVariables(&values);
    std::vector<std::string> names;
    for (const auto &v : probe->variables())
        names.push_back(v.name);
    ASSERT_EQ(names.size(), 3u) << "unpausedState, distanceAtManeuverStart, angleAtManeuverStart";
    for (size_t k = 0; k < names.size(); ++k) {
        if (names[k] == "distanceAtManeuverStart") {
            EXPECT_EQ(values[k], 250.0) << "the second drive started at 250 mm";
        } else if (names[k] == "angleAtManeuverStart") {
            EXPECT_EQ(values[k], -90.0) << "the second drive started at -90 degrees";
        } else {
            EXPECT_EQ(names[k], "unpausedState");
            EXPECT_EQ(values[k], static_cast<double>(DRIVE)) << "paused while driving";
        }
    }
}

TEST(StateProbe, WorksAtO2AndForAGlobalStateVariable)
{
    std::string source = readText(ks::test::templateSourcePath());
    // Move `state` to file scope (some students declare it there).
    const std::string local = "    static robotState_t state = INITIAL;\n";
    const size_t at = source.find(local);
    ASSERT_NE(at, std::string::npos) << "the template declares a function-static state";
    source.erase(at, local.size());
    source.insert(source.find("void KobukiNavigationStatechart("), "robotState_t state = INITIAL;\n\n");
    const std::string path = ks::test::writeSource("global_state.c", source);
    std::string log;
    const std::string so = ks::test::buildModule(path, "-O2", &log);
    ASSERT_FALSE(so.empty()) << log;
    std::string error;
    auto module = ControllerModule::load(so, &error);
    ASSERT_TRUE(module) << error;
    Diagnostics diags;
    auto probe = StateProbe::attach(path, so, module->handle(), &diags);
    ASSERT_TRUE(probe.has_value()) << describe(diags);
    EXPECT_EQ(probe->symbolName(), "state");
    callController(module->controller(), false);
    callController(module->controller(), true);
    EXPECT_EQ(probe->name(probe->read()), "UNPAUSE_WAIT_BUTTON_RELEASE");
}

TEST(StateProbe, SaysWhatIsMissing)
{
    const std::string path = ks::test::writeSource(
        "no_state.c", "#include \"kobukiNavigationStatechart.h\"\n"
                      "void KobukiNavigationStatechart(const int16_t m, const int32_t d, const int32_t a,\n"
                      "    const KobukiSensors_t s, const accelerometer_t acc, int16_t *const r,\n"
                      "    int16_t *const l, const bool sim)\n"
                      "{ (void)m; (void)d; (void)a; (void)s; (void)acc; (void)sim; *r = 0; *l = 0; }\n");
    std::string log;
    const std::string so = ks::test::buildModule(path, "-O1", &log);
    ASSERT_FALSE(so.empty()) << log;
    std::string error;
    auto module = ControllerModule::load(so, &error);
    ASSERT_TRUE(module) << error;
    Diagnostics diags;
    EXPECT_FALSE(StateProbe::attach(path, so, module->handle(), &diags).has_value());
    ASSERT_EQ(diags.size(), 1u);
    EXPECT_EQ(diags[0].message, "no variable named 'state' in the compiled controller");
    EXPECT_NE(diags[0].hint.find("static robotState_t state"), std::string::npos);

    std::vector<ElfSymbol> symbols;
    EXPECT_FALSE(readElfSymbols(path, &symbols, &error)) << "a .c file is not an ELF object";
    EXPECT_NE(error.find("is not an ELF file"), std::string::npos) << error;
    EXPECT_FALSE(ControllerModule::load(path + ".missing", &error));
}

TEST(StateProbe, EachModuleLoadHasFreshStaticsThatCanBeCopied)
{
    std::string log;
    const std::string so = ks::test::buildModule(ks::test::templateSourcePath(), "-O1", &log);
    ASSERT_FALSE(so.empty()) << log;
    std::string error;
    auto first = ControllerModule::load(so, &error);
    auto second = ControllerModule::load(so, &error);
    ASSERT_TRUE(first && second) << error;
    Diagnostics diags;
    auto probe1 = StateProbe::attach(ks::test::templateSourcePath(), so, first->handle(), &diags);
    auto probe2 = StateProbe::attach(ks::test::templateSourcePath(), so, second->handle(), &diags);
    ASSERT_TRUE(probe1 && probe2) << describe(diags);
    for (bool b0 : {false, true, false})
        callController(first->controller(), b0);
    EXPECT_EQ(probe1->name(probe1->read()), "DRIVE");
    EXPECT_EQ(probe2->name(probe2->read()), "INITIAL") << "the second load must not share the first's statics";
    const auto copied = second->copyVariablesFrom(*first, probe1->allVariableNames());
    EXPECT_EQ(copied.size(), 4u) << "state and the three other statics are copied";
    EXPECT_EQ(probe2->name(probe2->read()), "DRIVE") << "after the copy the second module continues in DRIVE";
}
