// fuzz_expr.cpp - libFuzzer target: any text as a condition (compiled, evaluated) and as C source
// for the state probe's enum and declaration scanner.
#include "ks/sim/debug/expr.h"
#include "ks/sim/debug/state_probe.h"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>

using namespace ks::sim;
using namespace ks::sim::debug;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    // The first bytes, when present, seed the row so evaluation sees varied values.
    TraceRow row;
    if (size >= 8) {
        int32_t a = 0;
        int32_t b = 0;
        std::memcpy(&a, data, 4);
        std::memcpy(&b, data + 4, 4);
        row.netDistance = a;
        row.netAngle = b;
        row.state = a & 7;
        row.sensors.Angle = static_cast<int16_t>(b);
        row.sensors.bumps_wheelDrops.bumpLeft = (a & 1) != 0;
        row.accel.x = static_cast<double>(b) / 3.0;
    }
    ExprOptions options;
    options.stateNames = {"INITIAL", "DRIVE", "TURN"};
    options.variables = {{"count", ExprType::Int}, {"gain", ExprType::Double}};
    const double values[] = {static_cast<double>(row.netAngle), 0.5};

    const std::string_view text(reinterpret_cast<const char *>(data), size);
    Diagnostics diagnostics;
    (void)parseEnums(text, "fuzz.c", &diagnostics);
    (void)findDeclaration(text, "state");
    ExprError error;
    const auto expr = Expr::compile(text, options, &error);
    if (!expr) {
        // Every rejection says where.
        if (error.message.empty())
            __builtin_trap();
        return 0;
    }
    const ExprEnv env(&row, true, values);
    (void)expr->evaluate(env);
    (void)expr->holds(env);
    (void)expr->bindings(env);
    (void)expr->conjuncts();
    return 0;
}
