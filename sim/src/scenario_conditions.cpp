// scenario_conditions.cpp - the condition probe of a generated chart: which transition conditions
// each controller call evaluated and which held (guards never true; transitions taken exactly).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "ks/sim/scenario_test.h"

namespace ks::sim {
namespace {

std::vector<std::string> splitLines(const std::string &text)
{
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
        lines.push_back(line);
    return lines;
}

} // namespace

std::optional<ConditionProbe> instrumentConditions(const std::string &generatedC, const ChartModel &model,
                                                   std::string *error)
{
    std::vector<std::string> lines = splitLines(generatedC);
    ConditionProbe probe;
    probe.transitions = model.transitions.size();
    for (size_t ti = 0; ti < model.transitions.size(); ++ti) {
        const ChartTransition &t = model.transitions[ti];
        if (t.condition.empty() || t.conditionLine <= 0)
            continue;
        // The probed part: the whole condition of a state's transition; after "KS_IN_X(state) && "
        // for a superstate's (a bare "KS_IN_X(state)" has no condition).
        std::string part = t.condition, prefix;
        if (part.rfind("KS_IN_", 0) == 0) {
            const size_t amp = part.find("(state) && ");
            if (amp == std::string::npos)
                continue;
            prefix = part.substr(0, amp + 11);
            part = part.substr(amp + 11);
        }
        const size_t li = size_t(t.conditionLine - 1);
        const std::string whole = "(" + t.condition + ") {";
        const size_t at = li < lines.size() ? lines[li].find(whole) : std::string::npos;
        if (at == std::string::npos) {
            if (error)
                *error = "line " + std::to_string(t.conditionLine) + " does not test the condition of " + t.id;
            return std::nullopt;
        }
        const size_t k = probe.transitionOfBit.size();
        probe.transitionOfBit.push_back(int(ti));
        lines[li].replace(at, whole.size(),
                          "(" + prefix + "ks_probe(" + std::to_string(k) + "u, (" + part + ") ? 1 : 0)) {");
    }
    if (probe.transitionOfBit.empty()) {
        probe.source = generatedC;
        return probe;
    }
    const size_t words = (probe.transitionOfBit.size() + 31) / 32;
    std::string decl =
        "/* ---- Kobuki Studio condition probe (kobuki-studio test, not part of the chart): bit k of\n"
        "   ks_probeEvaluated<k/32> / ks_probeHeld<k/32> says this call evaluated / found true condition k ---- */\n";
    std::string body, reset;
    for (size_t w = 0; w < words; ++w) {
        const std::string n = std::to_string(w);
        probe.variables.push_back("ks_probeEvaluated" + n);
        probe.variables.push_back("ks_probeHeld" + n);
        decl += "uint32_t ks_probeEvaluated" + n + " = 0;\nuint32_t ks_probeHeld" + n + " = 0;\n";
        body += "    case " + n + "u:\n        ks_probeEvaluated" + n + " |= bit;\n        if (held)\n"
                "            ks_probeHeld" + n + " |= bit;\n        break;\n";
        reset += "    ks_probeEvaluated" + n + " = 0;\n    ks_probeHeld" + n + " = 0;\n";
    }
    decl += "static int ks_probe(unsigned k, int held)\n{\n    const uint32_t bit = 1u << (k % 32u);\n"
            "    switch (k / 32u) {\n" + body + "    default:\n        break;\n    }\n    return held;\n}\n\n";
    std::string out;
    bool declared = false, cleared = false;
    for (const std::string &line : lines) {
        if (!declared && line.rfind("void KobukiNavigationStatechart(", 0) == 0) {
            out += decl;
            declared = true;
        }
        out += line + "\n";
        if (!cleared && line.find("/* ---- Transitions") != std::string::npos) {
            out += reset;
            cleared = true;
        }
    }
    if (!declared || !cleared) {
        if (error)
            *error = "the generated C has no KobukiNavigationStatechart definition or no transitions section";
        return std::nullopt;
    }
    probe.source = std::move(out);
    return probe;
}

void addConditionProbe(Coverage &coverage, const ConditionProbe &probe, std::span<const TraceRow> rows,
                       const std::vector<std::string> &names, std::span<const RowVariables> values)
{
    std::vector<int> column;
    for (const auto &v : probe.variables) {
        const auto it = std::find(names.begin(), names.end(), v);
        if (it == names.end())
            return;
        column.push_back(int(it - names.begin()));
    }
    if (coverage.conditionEvaluated.size() < probe.transitions) {
        coverage.conditionEvaluated.resize(probe.transitions, 0);
        coverage.conditionHeld.resize(probe.transitions, 0);
        coverage.conditionProbed.resize(probe.transitions, false);
    }
    for (int ti : probe.transitionOfBit)
        coverage.conditionProbed[size_t(ti)] = true;
    int32_t prev = coverage.initialState;
    for (size_t r = 0; r < rows.size() && r < values.size(); ++r) {
        bool explained = false;
        for (size_t k = 0; k < probe.transitionOfBit.size(); ++k) {
            const size_t word = k / 32, bit = k % 32;
            const size_t ce = size_t(column[2 * word]), ch = size_t(column[2 * word + 1]);
            if (ce >= values[r].size() || ch >= values[r].size() || !std::isfinite(values[r][ce]))
                continue;
            const auto evaluated = uint64_t(values[r][ce]), held = uint64_t(values[r][ch]);
            const size_t ti = size_t(probe.transitionOfBit[k]);
            coverage.conditionEvaluated[ti] += (evaluated >> bit) & 1u;
            if ((held >> bit) & 1u) {
                ++coverage.conditionHeld[ti];
                explained = true;
            }
        }
        const int32_t cur = rows[r].state;
        if (cur >= 0) {
            if (explained && prev >= 0 && cur != prev)
                ++coverage.changesByProbe[{prev, cur}];
            prev = cur;
        }
    }
}

} // namespace ks::sim
