// Tests of the breakpoint/guard condition language: C precedence, C types, fields, errors.
#include "ks/sim/debug/expr.h"

#include <gtest/gtest.h>

using namespace ks::sim;
using namespace ks::sim::debug;

namespace {

// Compiles or fails the test with the compiler's message.
Expr mustCompile(const std::string &text, const ExprOptions &options = {})
{
    ExprError error;
    auto expr = Expr::compile(text, options, &error);
    EXPECT_TRUE(expr.has_value()) << "'" << text << "' should compile but gave: " << error.message;
    if (!expr)
        return *Expr::compile("0");
    return *expr;
}

ExprValue eval(const std::string &text, const TraceRow &row = {}, const ExprOptions &options = {},
               std::span<const double> vars = {})
{
    const Expr e = mustCompile(text, options);
    ExprEnv env(&row, true, vars);
    const ExprResult r = e.evaluate(env);
    EXPECT_TRUE(r.ok) << "'" << text << "' should evaluate without fault but gave: " << r.error;
    return r.value;
}

int64_t evalInt(const std::string &text, const TraceRow &row = {})
{
    const ExprValue v = eval(text, row);
    EXPECT_EQ(v.type, ExprType::Int) << "'" << text << "' should have C type int";
    return v.i;
}

double evalDouble(const std::string &text, const TraceRow &row = {})
{
    const ExprValue v = eval(text, row);
    EXPECT_EQ(v.type, ExprType::Double) << "'" << text << "' should have C type double";
    return v.d;
}

std::string compileError(const std::string &text, const ExprOptions &options = {}, int *column = nullptr)
{
    ExprError error;
    auto expr = Expr::compile(text, options, &error);
    EXPECT_FALSE(expr.has_value()) << "'" << text << "' should be rejected";
    if (column)
        *column = error.column;
    return error.message;
}

} // namespace

TEST(Expr, FollowsCPrecedenceAndAssociativity)
{
    EXPECT_EQ(evalInt("1 + 2 * 3"), 7) << "* binds tighter than +";
    EXPECT_EQ(evalInt("(1 + 2) * 3"), 9);
    EXPECT_EQ(evalInt("10 - 4 - 3"), 3) << "- is left-associative";
    EXPECT_EQ(evalInt("1 << 2 + 1"), 8) << "+ binds tighter than <<";
    EXPECT_EQ(evalInt("1 | 2 ^ 3 & 1"), 3) << "& before ^ before |";
    EXPECT_EQ(evalInt("1 < 2 == 1"), 1) << "< binds tighter than ==";
    EXPECT_EQ(evalInt("0 || 1 && 0"), 0) << "&& binds tighter than ||";
    EXPECT_EQ(evalInt("1 ? 2 : 0 ? 3 : 4"), 2) << "?: is right-associative";
    EXPECT_EQ(evalInt("0 ? 2 : 0 ? 3 : 4"), 4);
    EXPECT_EQ(evalInt("-3 * -2"), 6);
    EXPECT_EQ(evalInt("!0 + !5"), 1);
    EXPECT_EQ(evalInt("~0"), -1);
    EXPECT_EQ(evalInt("- - 4"), 4);
    EXPECT_EQ(evalInt("+7"), 7);
    EXPECT_EQ(evalInt("0x1F & 0xf"), 15);
    EXPECT_EQ(evalInt("-16 >> 2"), -4) << ">> is arithmetic for negative ints, as in gcc";
}

TEST(Expr, UsesCIntegerAndDoubleSemantics)
{
    EXPECT_EQ(evalInt("7 / 2"), 3) << "int / int truncates";
    EXPECT_EQ(evalInt("-7 / 2"), -3) << "int division truncates toward zero";
    EXPECT_EQ(evalInt("-7 % 3"), -1) << "% takes the sign of the dividend";
    EXPECT_DOUBLE_EQ(evalDouble("7 / 2.0"), 3.5) << "an int and a double give a double";
    EXPECT_DOUBLE_EQ(evalDouble("1e2 + .5"), 100.5);
    EXPECT_DOUBLE_EQ(evalDouble("2.5f"), 2.5);
    EXPECT_EQ(evalInt("abs(-5)"), 5);
    EXPECT_EQ(evalInt("abs(-2.7)"), 2) << "abs() takes an int in C, so a double argument is truncated";
    EXPECT_DOUBLE_EQ(evalDouble("fabs(-2.5)"), 2.5);
    EXPECT_EQ(evalInt("1.5 < 2"), 1) << "comparisons give int 0/1";
    EXPECT_EQ(evalInt("0.0 || 0.1"), 1) << "doubles are truthy when non-zero";
    EXPECT_EQ(evalInt("!0.0"), 1);
    EXPECT_DOUBLE_EQ(evalDouble("1 ? 2 : 3.5"), 2.0) << "?: converts both branches to the common type";
    EXPECT_EQ(evalInt("true + true"), 2);
    EXPECT_EQ(evalInt("10u + 5L"), 15) << "C integer suffixes are accepted";
}

TEST(Expr, ReportsRuntimeFaultsInsteadOfCrashing)
{
    const TraceRow row;
    for (const char *text : {"1 / 0", "5 % (2 - 2)", "1 << 64", "1 >> -1"}) {
        const Expr e = mustCompile(text);
        const ExprResult r = e.evaluate({&row});
        EXPECT_FALSE(r.ok) << "'" << text << "' should report a fault";
        EXPECT_FALSE(e.holds({&row})) << "a faulting condition never holds";
    }
    const ExprResult r = mustCompile("netDistance / 0").evaluate({&row});
    EXPECT_EQ(r.error, "integer division by zero at column 13");
    EXPECT_EQ(mustCompile("1.0 / 0").evaluate({&row}).value.format(), "inf")
        << "double division by zero is IEEE infinity, as in C";
    EXPECT_EQ(evalInt("-9223372036854775807 - 1 < 0"), 1);
    EXPECT_EQ(evalInt("abs(-9223372036854775807 - 1) != 0"), 1) << "abs of the minimum wraps";
}

TEST(Expr, ReadsSensorFieldsAsKobukiSensorsSpellsThem)
{
    TraceRow row;
    row.tick = 155;
    row.t_s = 12.4;
    row.sensors.bumps_wheelDrops.bumpLeft = true;
    row.sensors.bumps_wheelDrops.wheeldropRight = true;
    row.sensors.cliffLeft = true;
    row.sensors.cliffRightSignal = 4000;
    row.sensors.buttons.B0 = true;
    row.sensors.Angle = -4500;
    row.sensors.LeftWheelPWM = -20;
    row.sensors.chargingState = ADAPTER_CHARGING;
    row.netDistance = 120;
    row.netAngle = -50;
    row.accel = {0.01, -0.02, 0.98};
    row.state = 4;

    EXPECT_EQ(evalInt("sensors.bumps_wheelDrops.bumpLeft && netAngle < -45", row), 1);
    EXPECT_EQ(evalInt("sensors.bumps_wheelDrops.bumpRight", row), 0);
    EXPECT_EQ(evalInt("sensors.bumps_wheelDrops.wheeldropRight", row), 1);
    EXPECT_EQ(evalInt("sensors.cliffLeft + sensors.cliffCenter", row), 1);
    EXPECT_EQ(evalInt("sensors.cliffRightSignal", row), 4000);
    EXPECT_EQ(evalInt("sensors.buttons.B0", row), 1);
    EXPECT_EQ(evalInt("sensors.Angle", row), -4500);
    EXPECT_EQ(evalInt("sensors.LeftWheelPWM", row), -20) << "int8_t fields keep their sign";
    EXPECT_EQ(evalInt("sensors.chargingState == ADAPTER_CHARGING", row), 1);
    EXPECT_EQ(evalInt("tick", row), 155);
    EXPECT_DOUBLE_EQ(evalDouble("t", row), 12.4);
    EXPECT_DOUBLE_EQ(evalDouble("accelAxes.z", row), 0.98);
    EXPECT_EQ(evalInt("accelAxes.y < 0", row), 1);
    EXPECT_EQ(evalInt("isSimulator", row), 1);
    EXPECT_EQ(evalInt("abs(netDistance - 0) >= 250", row), 0);

    const Expr e = mustCompile("isSimulator");
    EXPECT_FALSE(e.holds({&row, false})) << "isSimulator comes from the environment, false on the robot";
}

TEST(Expr, KnowsStateNamesAndChartVariables)
{
    ExprOptions options;
    options.stateNames = {"INITIAL", "PAUSE_WAIT_BUTTON_RELEASE", "UNPAUSE_WAIT_BUTTON_PRESS",
                          "UNPAUSE_WAIT_BUTTON_RELEASE", "DRIVE", "TURN"};
    options.variables = {{"distanceAtManeuverStart", ExprType::Int}, {"gain", ExprType::Double}};
    TraceRow row;
    row.state = 4;
    row.netDistance = 300;
    const double vars[] = {40, 0.5};
    const Expr e = mustCompile("state == DRIVE && abs(netDistance - distanceAtManeuverStart) >= 250",
                               options);
    EXPECT_TRUE(e.holds({&row, true, vars}));
    row.state = 5;
    EXPECT_FALSE(e.holds({&row, true, vars})) << "in TURN the DRIVE condition is false";
    EXPECT_EQ(eval("gain * 2", row, options, vars).type, ExprType::Double);
    EXPECT_DOUBLE_EQ(eval("gain * 2", row, options, vars).d, 1.0);
    EXPECT_EQ(eval("distanceAtManeuverStart", row, options, {}).i, 0)
        << "a variable without a value reads 0";

    const auto bindings = e.bindings({&row, true, vars});
    ASSERT_EQ(bindings.size(), 3u) << "state, netDistance and distanceAtManeuverStart are read";
    EXPECT_EQ(bindings[0].name, "state");
    EXPECT_EQ(bindings[0].value, "TURN") << "state prints by name when a name table is given";
    EXPECT_EQ(bindings[1].name, "netDistance");
    EXPECT_EQ(bindings[1].value, "300");
    EXPECT_EQ(bindings[2].name, "distanceAtManeuverStart");
    EXPECT_EQ(bindings[2].value, "40");
}

TEST(Expr, ErrorsSayWhatAndWhereWithASuggestion)
{
    int column = 0;
    EXPECT_EQ(compileError("sensors.bumpLeft", {}, &column),
              "unknown field 'sensors.bumpLeft' at column 1; did you mean "
              "sensors.bumps_wheelDrops.bumpLeft?");
    EXPECT_EQ(column, 1);
    EXPECT_EQ(compileError("netAngle < 0 && netDistnace > 5", {}, &column),
              "unknown identifier 'netDistnace' at column 17; did you mean netDistance?");
    EXPECT_EQ(column, 17);
    EXPECT_EQ(compileError("sensors.buttons.b0"),
              "unknown field 'sensors.buttons.b0' at column 1; did you mean sensors.buttons.B0?");
    EXPECT_EQ(compileError("state = DRIVE"),
              "'=' is an assignment at column 7; use '==' to compare");
    EXPECT_EQ(compileError("(1 + 2"), "expected ')' at column 7 to close the '(' at column 1");
    EXPECT_EQ(compileError("a ? 1"), "unknown identifier 'a' at column 1");
    EXPECT_EQ(compileError("t ? 1"), "expected ':' at column 6 for the '?' at column 3");
    EXPECT_EQ(compileError("1 +"), "expression ends early at column 4; expected a value");
    EXPECT_EQ(compileError(""), "empty expression");
    EXPECT_EQ(compileError("1 2"), "unexpected '2' at column 3; expected an operator or the end");
    EXPECT_EQ(compileError("accelAxes.x % 2"),
              "operator '%' at column 13 needs integer operands, as in C (use fmod() in C code for "
              "doubles)");
    EXPECT_EQ(compileError("sqrt(4)"), "unknown function 'sqrt' at column 1; known functions: abs, fabs");
    EXPECT_EQ(compileError("abs(1, 2)"), "abs() takes one argument at column 6");
    EXPECT_EQ(compileError("1 @ 2"), "unexpected character '@' at column 3");
    EXPECT_EQ(compileError("12ab"), "malformed number '12a' at column 1");
    EXPECT_EQ(compileError("99999999999999999999"),
              "integer literal too large '99999999999999999999' at column 1");
    EXPECT_EQ(compileError("DRIVEE", {{"INITIAL", "DRIVE"}, {}}),
              "unknown identifier 'DRIVEE' at column 1; did you mean DRIVE?");
    EXPECT_NE(compileError(std::string(300, '(') + "1" + std::string(300, ')')).find("nested too deeply"),
              std::string::npos);
    std::string chain = "1";
    for (int k = 0; k < 400; ++k)
        chain += "+1";
    EXPECT_NE(compileError(chain).find("nested too deeply"), std::string::npos)
        << "a long operator chain is bounded too (evaluation recursion stays small)";
}

TEST(Expr, SplitsConjunctsAndFormatsValues)
{
    const Expr e = mustCompile("sensors.bumps_wheelDrops.bumpLeft && (netAngle < -45 || t > 2) && tick");
    const auto parts = e.conjuncts();
    ASSERT_EQ(parts.size(), 3u);
    EXPECT_EQ(parts[0], "sensors.bumps_wheelDrops.bumpLeft");
    EXPECT_EQ(parts[1], "(netAngle < -45 || t > 2)");
    EXPECT_EQ(parts[2], "tick");
    EXPECT_EQ(ExprValue::ofDouble(12.4).format(), "12.4");
    EXPECT_EQ(ExprValue::ofDouble(3.0).format(), "3.0");
    EXPECT_EQ(ExprValue::ofInt(-45).format(), "-45");
}

TEST(Expr, ListsEveryRowFieldForTheSensorPanel)
{
    TraceRow row;
    row.sensors.cliffCenter = true;
    row.netAngle = 90;
    const auto fields = rowFields(row);
    auto find = [&](const std::string &name) -> std::string {
        for (const auto &f : fields)
            if (f.name == name)
                return f.value;
        return "<missing>";
    };
    EXPECT_EQ(find("sensors.cliffCenter"), "1");
    EXPECT_EQ(find("netAngle"), "90");
    EXPECT_EQ(find("isSimulator"), "1");
    EXPECT_EQ(find("sensors.AngleRate"), "0");
    // Every listed field is itself a valid expression.
    for (const auto &f : fields)
        EXPECT_TRUE(Expr::compile(f.name).has_value()) << f.name << " is listed but does not compile";
}
