// scenario_coverage.cpp - coverage for people and for machines (test and grade reports, the IDE):
// states entered, state changes, chart superstates and transitions, guards never true.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <sstream>

#include "ks/sim/json.h"
#include "ks/sim/scenario_test.h"

namespace ks::sim {
namespace {

std::string num(double v, int decimals)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, std::isfinite(v) ? v : 0.0);
    return buf;
}

std::string percent(size_t part, size_t whole)
{
    if (whole == 0)
        return "-";
    return num(100.0 * double(part) / double(whole), 0) + " %";
}

std::string stateLabel(int32_t id, const std::vector<std::string> &names)
{
    return debug::stateName(id, names);
}

/** Chart superstates with a leaf entered, and those without (`chart` null: hand-written C, none). */
void superstatesEntered(const Coverage &c, const ChartModel *chart, std::vector<std::string> *entered,
                        std::vector<std::string> *never)
{
    if (!chart)
        return;
    for (const auto &sup : chart->superstates) {
        const bool in = std::any_of(sup.leaves.begin(), sup.leaves.end(), [&](int32_t id) { return c.entered.count(id) > 0; });
        (in ? entered : never)->push_back(sup.name);
    }
}

} // namespace

std::string conditionText(const ChartTransition &t)
{
    std::string timer = t.after_s >= 0 ? "after " + num(t.after_s * 1000.0, 0) + " ms" : std::string();
    if (t.guard.empty())
        return timer;
    return timer.empty() ? t.guard : timer + " and " + t.guard;
}

std::vector<std::string> guardsNeverTrue(const Coverage &c, const ChartModel &chart, size_t *probed)
{
    std::vector<std::string> out;
    size_t n = 0;
    for (size_t i = 0; i < chart.transitions.size() && i < c.conditionProbed.size(); ++i) {
        if (!c.conditionProbed[i])
            continue;
        ++n;
        if (c.conditionHeld[i])
            continue;
        const ChartTransition &t = chart.transitions[i];
        out.push_back(t.id + " " + t.label + " (" + conditionText(t) + "): " +
                      (c.conditionEvaluated[i] ? "evaluated " + std::to_string(c.conditionEvaluated[i]) + " times, never true"
                                               : std::string("never evaluated (its source state was never active)")));
    }
    if (probed)
        *probed = n;
    return out;
}

namespace {

/** Human-readable coverage lines (indented). */
void printCoverage(std::ostream &out, const Coverage &c, const ChartModel *chart, const std::string &indent)
{
    const size_t declared = c.statesDeclared();
    if (declared == 0) {
        out << indent << "coverage: the controller's states are not known (no state enum found)\n";
        return;
    }
    std::vector<std::string> supIn, supNever;
    superstatesEntered(c, chart, &supIn, &supNever);
    const size_t enteredAll = c.statesEntered() + supIn.size(), declaredAll = declared + supIn.size() + supNever.size();
    out << indent << "states entered: " << enteredAll << " of " << declaredAll << " ("
        << percent(enteredAll, declaredAll) << ")";
    auto never = c.neverEntered();
    never.insert(never.end(), supNever.begin(), supNever.end());
    if (!never.empty()) {
        out << "; never entered:";
        for (const auto &n : never)
            out << ' ' << n;
    }
    out << '\n' << indent << "state changes taken: " << c.changes.size();
    if (!c.changes.empty()) {
        out << " (";
        bool first = true;
        for (const auto &[k, v] : c.changes) {
            out << (first ? "" : ", ") << stateLabel(k.first, c.stateNames) << " -> " << stateLabel(k.second, c.stateNames)
                << " x" << v;
            first = false;
        }
        out << ")";
    }
    out << '\n';
    if (chart) {
        const TransitionCoverage t = transitionCoverage(c, *chart);
        out << indent << "chart transitions taken: " << t.takenCount() << " of " << chart->transitions.size() << " ("
            << percent(t.takenCount(), chart->transitions.size()) << ")";
        std::string notTaken;
        for (size_t i = 0; i < t.taken.size(); ++i)
            if (!t.taken[i])
                notTaken += (notTaken.empty() ? "" : ", ") + chart->transitions[i].id + " " + chart->transitions[i].label;
        if (!notTaken.empty())
            out << "; never taken: " << notTaken;
        out << '\n';
        for (const auto &a : t.ambiguous)
            out << indent << "  (a state change two transitions explain, counted for neither: " << a << ")\n";
        size_t probed = 0;
        const auto falseGuards = guardsNeverTrue(c, *chart, &probed);
        if (probed) {
            out << indent << "guards never true: " << falseGuards.size() << " of " << probed
                << " (conditions checked at every call that evaluated them)\n";
            for (const auto &g : falseGuards)
                out << indent << "  " << g << '\n';
        }
    }
}

} // namespace

std::string coverageJson(const Coverage &c, const ChartModel *chart)
{
    std::ostringstream j;
    j << "{\"states_declared\": " << c.statesDeclared() << ", \"states_entered\": " << c.statesEntered()
      << ", \"states_percent\": " << (c.statesDeclared() ? num(100.0 * double(c.statesEntered()) / double(c.statesDeclared()), 1) : "null")
      << ", \"never_entered\": [";
    const auto never = c.neverEntered();
    for (size_t i = 0; i < never.size(); ++i)
        j << (i ? ", " : "") << json::quote(never[i]);
    j << "], \"entered\": {";
    bool first = true;
    for (const auto &[k, v] : c.entered) {
        j << (first ? "" : ", ") << json::quote(stateLabel(k, c.stateNames)) << ": " << v;
        first = false;
    }
    j << "}, \"changes\": [";
    first = true;
    for (const auto &[k, v] : c.changes) {
        j << (first ? "" : ", ") << "{\"from\": " << json::quote(stateLabel(k.first, c.stateNames))
          << ", \"to\": " << json::quote(stateLabel(k.second, c.stateNames)) << ", \"count\": " << v << "}";
        first = false;
    }
    j << "]";
    std::vector<std::string> supIn, supNever;
    superstatesEntered(c, chart, &supIn, &supNever);
    if (chart) {
        auto list = [](const std::vector<std::string> &v) {
            std::string o = "[";
            for (size_t i = 0; i < v.size(); ++i)
                o += (i ? ", " : "") + json::quote(v[i]);
            return o + "]";
        };
        const TransitionCoverage t = transitionCoverage(c, *chart);
        std::vector<std::string> notTaken, taken;
        for (size_t i = 0; i < t.taken.size(); ++i)
            (t.taken[i] ? taken : notTaken).push_back(chart->transitions[i].id + " " + chart->transitions[i].label);
        j << ", \"superstates_entered\": " << list(supIn) << ", \"superstates_never_entered\": " << list(supNever)
          << ", \"transitions_total\": " << chart->transitions.size() << ", \"transitions_taken\": " << t.takenCount()
          << ", \"transitions_percent\": "
          << (chart->transitions.empty() ? "null" : num(100.0 * double(t.takenCount()) / double(chart->transitions.size()), 1))
          << ", \"transitions_taken_list\": " << list(taken) << ", \"transitions_never_taken\": " << list(notTaken)
          << ", \"transitions_ambiguous\": " << list(t.ambiguous);
        size_t probed = 0;
        const auto falseGuards = guardsNeverTrue(c, *chart, &probed);
        j << ", \"guards_probed\": " << probed << ", \"guards_never_true\": " << list(falseGuards) << ", \"conditions\": [";
        bool firstCond = true;
        for (size_t i = 0; i < chart->transitions.size() && i < c.conditionProbed.size(); ++i) {
            if (!c.conditionProbed[i])
                continue;
            const ChartTransition &tr = chart->transitions[i];
            j << (firstCond ? "" : ", ") << "{\"id\": " << json::quote(tr.id) << ", \"label\": " << json::quote(tr.label)
              << ", \"condition\": " << json::quote(conditionText(tr)) << ", \"evaluated\": " << c.conditionEvaluated[i]
              << ", \"held\": " << c.conditionHeld[i] << "}";
            firstCond = false;
        }
        j << "]";
    }
    j << "}";
    return j.str();
}

std::string coverageText(const Coverage &c, const ChartModel *chart, const std::string &indent)
{
    std::ostringstream out;
    printCoverage(out, c, chart, indent);
    return out.str();
}

} // namespace ks::sim
