// Tests of the "why didn't this transition fire?" report: right guard values, priorities, errors.
#include "ks/sim/debug/why_not.h"

#include <gtest/gtest.h>

using namespace ks::sim;
using namespace ks::sim::debug;

namespace {

ExprOptions templateOptions()
{
    ExprOptions options;
    options.stateNames = {"INITIAL", "PAUSE_WAIT_BUTTON_RELEASE", "UNPAUSE_WAIT_BUTTON_PRESS",
                          "UNPAUSE_WAIT_BUTTON_RELEASE", "DRIVE", "TURN"};
    options.variables = {{"distanceAtManeuverStart", ExprType::Int}};
    return options;
}

} // namespace

TEST(WhyNot, ShowsEachGuardWithTheValuesItRead)
{
    TraceRow row;
    row.netDistance = 120;
    const double vars[] = {0};
    const auto report = whyNot("DRIVE",
                               {{"TURN", "abs(netDistance - distanceAtManeuverStart) >= 250", 1},
                                {"PAUSE_WAIT_BUTTON_RELEASE", "sensors.buttons.B0", 2}},
                               ExprEnv(&row, true, vars), templateOptions());
    ASSERT_EQ(report.entries.size(), 2u);
    EXPECT_EQ(report.entries[0].verdict, GuardVerdict::False);
    EXPECT_EQ(report.entries[0].line,
              "DRIVE -> TURN [priority 1]: abs(netDistance - distanceAtManeuverStart) >= 250 is false "
              "(netDistance = 120, distanceAtManeuverStart = 0)");
    EXPECT_EQ(report.entries[1].line,
              "DRIVE -> PAUSE_WAIT_BUTTON_RELEASE [priority 2]: sensors.buttons.B0 is false "
              "(sensors.buttons.B0 = 0)");
    EXPECT_EQ(report.text(), report.entries[0].line + "\n" + report.entries[1].line + "\n");
}

TEST(WhyNot, NamesTheFalsePartsOfAConjunction)
{
    TraceRow row;
    row.sensors.bumps_wheelDrops.bumpLeft = true;
    row.netAngle = -30;
    const auto report = whyNot("TURN", {{"DRIVE", "sensors.bumps_wheelDrops.bumpLeft && netAngle < -45", 1}},
                               ExprEnv(&row), templateOptions());
    ASSERT_EQ(report.entries.size(), 1u);
    EXPECT_EQ(report.entries[0].falseConjuncts, (std::vector<std::string>{"netAngle < -45"}));
    EXPECT_EQ(report.entries[0].line,
              "TURN -> DRIVE [priority 1]: sensors.bumps_wheelDrops.bumpLeft && netAngle < -45 is false "
              "because netAngle < -45 is false (sensors.bumps_wheelDrops.bumpLeft = 1, netAngle = -30)");
}

TEST(WhyNot, HigherPriorityTransitionsShadowLowerOnes)
{
    TraceRow row;
    row.sensors.bumps_wheelDrops.bumpCenter = true;
    row.netDistance = 300;
    const double vars[] = {0};
    // Given out of order: the report sorts by priority.
    const auto report = whyNot("DRIVE",
                               {{"TURN", "netDistance - distanceAtManeuverStart >= 250", 2},
                                {"BACK_UP", "sensors.bumps_wheelDrops.bumpCenter", 1},
                                {"STOP", "", 3}},
                               ExprEnv(&row, true, vars), templateOptions());
    ASSERT_EQ(report.entries.size(), 3u);
    EXPECT_EQ(report.entries[0].transition.target, "BACK_UP");
    EXPECT_EQ(report.entries[0].verdict, GuardVerdict::Fires);
    EXPECT_EQ(report.entries[0].line, "DRIVE -> BACK_UP [priority 1]: sensors.bumps_wheelDrops.bumpCenter is "
                                      "true (sensors.bumps_wheelDrops.bumpCenter = 1): fires");
    EXPECT_EQ(report.entries[1].verdict, GuardVerdict::Shadowed);
    EXPECT_EQ(report.entries[1].line,
              "DRIVE -> TURN [priority 2]: netDistance - distanceAtManeuverStart >= 250 is true "
              "(netDistance = 300, distanceAtManeuverStart = 0), but DRIVE -> BACK_UP [priority 1] fires first");
    EXPECT_EQ(report.entries[2].verdict, GuardVerdict::Shadowed) << "an empty guard is always true";
    EXPECT_EQ(report.entries[2].line, "DRIVE -> STOP [priority 3]: no guard, but DRIVE -> BACK_UP [priority 1] "
                                      "fires first");
}

TEST(WhyNot, ReportsGuardsThatDoNotCompileOrFault)
{
    TraceRow row;
    const auto report = whyNot("DRIVE", {{"TURN", "sensors.bumpLeft", 1}, {"STOP", "netDistance / netAngle", 2}},
                               ExprEnv(&row), templateOptions());
    ASSERT_EQ(report.entries.size(), 2u);
    EXPECT_EQ(report.entries[0].verdict, GuardVerdict::Invalid);
    EXPECT_EQ(report.entries[0].line,
              "DRIVE -> TURN [priority 1]: guard 'sensors.bumpLeft' does not compile: unknown field "
              "'sensors.bumpLeft' at column 1; did you mean sensors.bumps_wheelDrops.bumpLeft?");
    EXPECT_EQ(report.entries[1].verdict, GuardVerdict::Fault);
    EXPECT_EQ(report.entries[1].line,
              "DRIVE -> STOP [priority 2]: netDistance / netAngle cannot be evaluated: integer division by "
              "zero at column 13 (netDistance = 0, netAngle = 0)");
    EXPECT_EQ(whyNot("TURN", {}, ExprEnv(&row)).text(), "TURN has no outgoing transitions\n");
}

#include "controller_fixture.h"
#include "ks/sim/debug/state_probe.h"

TEST(WhyNot, ExplainsTheTemplateWithItsOwnStatics)
{
    std::string log;
    const std::string so = ks::test::buildModule(ks::test::templateSourcePath(), "-O1", &log);
    ASSERT_FALSE(so.empty()) << log;
    std::string error;
    auto module = ControllerModule::load(so, &error);
    ASSERT_TRUE(module) << error;
    Diagnostics diags;
    auto probe = StateProbe::attach(ks::test::templateSourcePath(), so, module->handle(), &diags);
    ASSERT_TRUE(probe.has_value());
    // Play pressed and released at netDistance 30, then driven to 150 mm.
    KobukiSensors_t sensors{};
    int16_t l = 0, r = 0;
    const accelerometer_t flat{0, 0, 1};
    for (bool b0 : {false, true, false}) {
        sensors.buttons.B0 = b0;
        module->controller()(200, 30, 0, sensors, flat, &r, &l, true);
    }
    sensors.buttons.B0 = false;
    module->controller()(200, 150, 0, sensors, flat, &r, &l, true);

    TraceRow row;
    row.netDistance = 150;
    row.state = probe->read();
    ExprOptions options;
    options.stateNames = probe->names();
    options.variables = probe->variableDecls();
    std::vector<double> values;
    probe->readVariables(&values);
    const auto report = whyNot(probe->name(row.state),
                               {{"TURN", "abs(netDistance - distanceAtManeuverStart) >= 250", 1}},
                               ExprEnv(&row, true, values), options);
    ASSERT_EQ(report.entries.size(), 1u);
    EXPECT_EQ(report.entries[0].line,
              "DRIVE -> TURN [priority 1]: abs(netDistance - distanceAtManeuverStart) >= 250 is false "
              "(netDistance = 150, distanceAtManeuverStart = 30)")
        << "the guard reads the controller's real distanceAtManeuverStart (set at the release)";
}
