// "Why not" report: guards of the active state's transitions evaluated and explained.
#include "ks/sim/debug/why_not.h"

#include <algorithm>

namespace ks::sim::debug {

namespace {

std::string joinBindings(const std::vector<ExprBinding> &bindings)
{
    std::string out;
    for (const ExprBinding &b : bindings)
        out += (out.empty() ? "" : ", ") + b.name + " = " + b.value;
    return out;
}

} // namespace

std::string WhyNotReport::text() const
{
    if (entries.empty())
        return state + " has no outgoing transitions\n";
    std::string out;
    for (const WhyNotEntry &e : entries)
        out += e.line + "\n";
    return out;
}

WhyNotReport whyNot(const std::string &activeState, std::vector<OutgoingTransition> transitions,
                    const ExprEnv &env, const ExprOptions &options)
{
    std::stable_sort(transitions.begin(), transitions.end(),
                     [](const OutgoingTransition &a, const OutgoingTransition &b) { return a.priority < b.priority; });
    WhyNotReport report;
    report.state = activeState;
    std::string firing;   // "DRIVE -> STOP [priority 1]" once one fires
    for (const OutgoingTransition &t : transitions) {
        WhyNotEntry e;
        e.transition = t;
        const std::string head = activeState + " -> " + t.target + " [priority " + std::to_string(t.priority) + "]";
        bool isTrue = false;
        std::string detail;
        if (t.guard.find_first_not_of(" \t\r\n") == std::string::npos) {
            isTrue = true;
            detail = "no guard";
        } else {
            ExprError error;
            const auto expr = Expr::compile(t.guard, options, &error);
            if (!expr) {
                e.verdict = GuardVerdict::Invalid;
                e.error = error.message;
                e.line = head + ": guard '" + t.guard + "' does not compile: " + error.message;
                report.entries.push_back(std::move(e));
                continue;
            }
            e.bindings = expr->bindings(env);
            const ExprResult r = expr->evaluate(env);
            const std::string values = e.bindings.empty() ? "" : " (" + joinBindings(e.bindings) + ")";
            if (!r.ok) {
                e.verdict = GuardVerdict::Fault;
                e.error = r.error;
                e.line = head + ": " + t.guard + " cannot be evaluated: " + r.error + values;
                report.entries.push_back(std::move(e));
                continue;
            }
            isTrue = r.value.truthy();
            if (!isTrue) {
                const auto parts = expr->conjuncts();
                if (parts.size() > 1) {
                    for (const std::string &part : parts) {
                        const auto sub = Expr::compile(part, options);
                        if (sub && !sub->holds(env))
                            e.falseConjuncts.push_back(part);
                    }
                }
            }
            detail = t.guard + " is " + (isTrue ? "true" : "false");
            if (!e.falseConjuncts.empty()) {
                detail += " because ";
                for (size_t k = 0; k < e.falseConjuncts.size(); ++k)
                    detail += (k ? ", " : "") + e.falseConjuncts[k];
                detail += e.falseConjuncts.size() > 1 ? " are false" : " is false";
            }
            detail += values;
        }
        if (!isTrue) {
            e.verdict = GuardVerdict::False;
            e.line = head + ": " + detail;
        } else if (firing.empty()) {
            e.verdict = GuardVerdict::Fires;
            e.line = head + ": " + detail + ": fires";
            firing = head;
        } else {
            e.verdict = GuardVerdict::Shadowed;
            e.line = head + ": " + detail + ", but " + firing + " fires first";
        }
        report.entries.push_back(std::move(e));
    }
    return report;
}

} // namespace ks::sim::debug
