// fuzz_scenario.cpp - libFuzzer target for the scenario loader: any bytes give a scenario or
// diagnostics (each with a line); an accepted scenario's conditions compile or say where they
// fail, and its steps are judged over a short synthetic run without crashing.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "ks/sim/scenario_test.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const std::string text(reinterpret_cast<const char *>(data), size);
    ks::sim::Diagnostics diagnostics;
    std::optional<ks::sim::TestScenario> scenario =
        ks::sim::parseTestScenario(text, "fuzz.scenario.json", diagnostics, false);
    if (!scenario) {
        if (diagnostics.empty())
            std::abort();   // a rejected scenario must say why
        for (const auto &d : diagnostics)
            if (d.line < 1 || d.message.empty())
                std::abort();   // ... and where
        return 0;
    }
    for (const auto &s : scenario->steps) {
        if (s.afterIndex >= int(scenario->steps.size()) || s.at_s < 0)
            std::abort();   // the loader resolved every "after" to an earlier step
        (void)ks::sim::describeStep(s);
    }
    ks::sim::debug::ExprOptions names;
    names.stateNames = {"INITIAL", "DRIVE", "TURN"};
    ks::sim::debug::VariableDecl turns;
    turns.name = "turns";
    names.variables.push_back(turns);
    ks::sim::Diagnostics conditionErrors;
    auto conditions = ks::sim::checkConditions(*scenario, names, conditionErrors);
    if (!conditions) {
        if (conditionErrors.empty())
            std::abort();
        return 0;
    }
    std::vector<ks::sim::TraceRow> rows(40);
    std::vector<ks::sim::RowVariables> values(rows.size());
    for (size_t i = 0; i < rows.size(); ++i) {
        rows[i].tick = uint32_t(i);
        rows[i].t_s = 0.08 * double(i + 1);
        rows[i].state = int32_t(i / 10 % 3);
        rows[i].netAngle = int32_t(i * 7);
        rows[i].sensors.bumps_wheelDrops.bumpLeft = i % 13 == 0;
        values[i] = {double(i / 10)};
    }
    const auto outcomes = ks::sim::judgeSteps(*scenario, *conditions, rows, values, names.stateNames, 0.08, "");
    if (outcomes.size() != scenario->steps.size())
        std::abort();
    return 0;
}
