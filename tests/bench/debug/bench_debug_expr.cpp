// bench_debug_expr.cpp - prints the cost of compiling and evaluating breakpoint conditions.
#include "ks/sim/debug/expr.h"

#include <chrono>
#include <cstdio>

using namespace ks::sim;
using namespace ks::sim::debug;

int main()
{
    const char *const texts[] = {
        "sensors.bumps_wheelDrops.bumpLeft && netAngle < -45",
        "state == DRIVE && abs(netDistance - distanceAtManeuverStart) >= 250",
        "t > 2.5 ? fabs(accelAxes.x) > 0.3 : sensors.cliffLeft || sensors.cliffRight || "
        "sensors.bumps_wheelDrops.wheeldropLeft",
    };
    ExprOptions options;
    options.stateNames = {"INITIAL", "PAUSE_WAIT_BUTTON_RELEASE", "UNPAUSE_WAIT_BUTTON_PRESS",
                          "UNPAUSE_WAIT_BUTTON_RELEASE", "DRIVE", "TURN"};
    options.variables = {{"distanceAtManeuverStart", ExprType::Int}};
    const double vars[] = {40};
    using Clock = std::chrono::steady_clock;
    for (const char *text : texts) {
        constexpr int kCompiles = 20000;
        const auto c0 = Clock::now();
        for (int k = 0; k < kCompiles; ++k)
            (void)Expr::compile(text, options);
        const auto c1 = Clock::now();
        const Expr expr = *Expr::compile(text, options);
        TraceRow row;
        row.state = 4;
        constexpr int kEvals = 2000000;
        long long holds = 0;
        const auto e0 = Clock::now();
        for (int k = 0; k < kEvals; ++k) {
            row.netDistance = k & 511;
            row.netAngle = -(k & 63);
            row.sensors.bumps_wheelDrops.bumpLeft = (k & 8) != 0;
            row.t_s = (k & 7) * 1.0;
            holds += expr.holds(ExprEnv(&row, true, vars));
        }
        const auto e1 = Clock::now();
        const double compile_us = std::chrono::duration<double, std::micro>(c1 - c0).count() / kCompiles;
        const double eval_ns = std::chrono::duration<double, std::nano>(e1 - e0).count() / kEvals;
        std::printf("compile %6.2f us, evaluate %6.1f ns/tick (held %lld of %d): %s\n", compile_us,
                    eval_ns, holds, kEvals, text);
    }
    return 0;
}
