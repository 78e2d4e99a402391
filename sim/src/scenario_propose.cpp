// scenario_propose.cpp - scenario skeletons along the shortest event paths to never-entered states
// and never-taken transitions (breadth-first over the chart read from its generated C).
//
// Sections: guards | paths | writing skeletons | proposals.
#include "ks/sim/scenario_propose.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <string_view>

#include "ks/sim/json.h"

namespace ks::sim {
namespace {

constexpr double kInputDelay_s = 0.2;   ///< an input comes this long after the previous expectation held
constexpr double kFirstInput_s = 1.0;   ///< ... or after the start
constexpr double kUnknownWindow_s = 20.0;

std::string_view trim(std::string_view t)
{
    while (!t.empty() && std::isspace(static_cast<unsigned char>(t.front())))
        t.remove_prefix(1);
    while (!t.empty() && std::isspace(static_cast<unsigned char>(t.back())))
        t.remove_suffix(1);
    return t;
}

/** Index of the ')' closing the '(' at `open`, npos if none. */
size_t closing(std::string_view t, size_t open)
{
    int depth = 0;
    for (size_t i = open; i < t.size(); ++i) {
        if (t[i] == '(')
            ++depth;
        else if (t[i] == ')' && --depth == 0)
            return i;
    }
    return std::string_view::npos;
}

std::string_view stripParens(std::string_view t)
{
    t = trim(t);
    while (t.size() >= 2 && t.front() == '(' && closing(t, 0) == t.size() - 1)
        t = trim(t.substr(1, t.size() - 2));
    return t;
}

/** Splits at `op` ("||", "&&") outside parentheses. */
std::vector<std::string_view> splitTop(std::string_view t, std::string_view op)
{
    std::vector<std::string_view> out;
    int depth = 0;
    size_t from = 0;
    for (size_t i = 0; i + op.size() <= t.size(); ++i) {
        if (t[i] == '(')
            ++depth;
        else if (t[i] == ')')
            --depth;
        else if (depth == 0 && t.compare(i, op.size(), op) == 0) {
            out.push_back(t.substr(from, i - from));
            from = i + op.size();
            i += op.size() - 1;
        }
    }
    out.push_back(t.substr(from));
    return out;
}

/** A sensor name a scenario can set: a button (0..2) or an injection. */
struct Settable {
    int button = -1;
    InjectKind inject = InjectKind::BumpCenter;
};

std::optional<Settable> settable(std::string_view name)
{
    for (int b = 0; b < 3; ++b)
        if (name == "sensors.buttons.B" + std::to_string(b))
            return Settable{b};
    static const std::vector<std::pair<std::string, InjectKind>> sensors = {
        {"sensors.bumps_wheelDrops.bumpLeft", InjectKind::BumpLeft},
        {"sensors.bumps_wheelDrops.bumpCenter", InjectKind::BumpCenter},
        {"sensors.bumps_wheelDrops.bumpRight", InjectKind::BumpRight},
        {"sensors.bumps_wheelDrops.wheeldropLeft", InjectKind::WheelDropLeft},
        {"sensors.bumps_wheelDrops.wheeldropRight", InjectKind::WheelDropRight},
        {"sensors.cliffLeft", InjectKind::CliffLeft},
        {"sensors.cliffCenter", InjectKind::CliffCenter},
        {"sensors.cliffRight", InjectKind::CliffRight},
    };
    for (const auto &[n, k] : sensors)
        if (name == n)
            return Settable{-1, k};
    return std::nullopt;
}

/** One conjunct: a settable name, true or negated; false when not understood. */
bool addAtom(std::string_view atom, GuardInputs &g)
{
    atom = stripParens(atom);
    if (atom == "true" || atom == "1")
        return true;
    bool positive = true;
    while (!atom.empty() && atom.front() == '!' && (atom.size() < 2 || atom[1] != '=')) {
        positive = !positive;
        atom = stripParens(atom.substr(1));
    }
    // NAME == 1 / true, NAME != 0 / false (and the opposites).
    for (std::string_view op : {std::string_view(" == "), std::string_view(" != ")}) {
        const size_t k = atom.find(op);
        if (k == std::string_view::npos)
            continue;
        const std::string_view rhs = trim(atom.substr(k + op.size()));
        const bool one = rhs == "1" || rhs == "true", zero = rhs == "0" || rhs == "false";
        if (!one && !zero)
            return false;
        if ((op == " == ") != one)
            positive = !positive;
        atom = trim(atom.substr(0, k));
        break;
    }
    const std::optional<Settable> s = settable(atom);
    if (!s)
        return false;
    if (s->button >= 0) {
        (positive ? g.press : g.release).push_back(s->button);
        return true;
    }
    if (positive)
        g.inject.push_back(s->inject);
    return true;   // a negated bump, cliff or drop holds when nothing is injected
}

} // namespace

// ---- guards ----

GuardInputs inputsForGuard(const std::string &guard)
{
    const std::string_view g = stripParens(guard);
    if (g.empty())
        return GuardInputs{true, {}, {}, {}};
    for (std::string_view alternative : splitTop(g, "||")) {
        GuardInputs in;
        in.known = true;
        for (std::string_view part : splitTop(stripParens(alternative), "&&"))
            in.known = in.known && addAtom(part, in);
        for (int b : in.press)
            in.known = in.known && std::find(in.release.begin(), in.release.end(), b) == in.release.end();
        if (in.known)
            return in;
    }
    return GuardInputs{};
}

namespace {

// ---- paths ----

/** A breadth-first node: the leaf and what each history holds. */
struct Node {
    int32_t leaf = -1;
    std::vector<int32_t> history;
    int parent = -1;
    int via = -1;   ///< transition index that led here
};

struct Search {
    std::vector<Node> nodes;
    std::map<int32_t, int> firstAtLeaf;   ///< leaf -> first node
};

Search breadthFirst(const ChartModel &chart, int32_t initial)
{
    std::map<std::string, size_t> historyIndex;
    Node start;
    start.leaf = initial;
    for (const auto &s : chart.superstates) {
        if (s.historyVariable.empty())
            continue;
        historyIndex[s.historyVariable] = start.history.size();
        start.history.push_back(s.historyDefault);
    }
    auto has = [](const std::vector<int32_t> &v, int32_t id) { return std::find(v.begin(), v.end(), id) != v.end(); };
    Search out;
    std::set<std::pair<int32_t, std::vector<int32_t>>> seen{{start.leaf, start.history}};
    out.nodes.push_back(start);
    out.firstAtLeaf[start.leaf] = 0;
    constexpr size_t kMaxNodes = 20000;   // histories multiply the nodes; far more than a course chart has
    for (size_t i = 0; i < out.nodes.size() && out.nodes.size() < kMaxNodes; ++i) {
        for (size_t ti = 0; ti < chart.transitions.size(); ++ti) {
            const ChartTransition &t = chart.transitions[ti];
            const Node &from = out.nodes[i];
            if (t.neverFires || !has(t.from, from.leaf))
                continue;
            Node next;
            next.history = from.history;
            for (const auto &h : t.savesHistory)
                if (auto it = historyIndex.find(h); it != historyIndex.end())
                    next.history[it->second] = from.leaf;
            if (t.targetLeaf >= 0)
                next.leaf = t.targetLeaf;
            else if (auto it = historyIndex.find(t.targetHistory); it != historyIndex.end())
                next.leaf = next.history[it->second];
            else if (t.to.size() == 1)
                next.leaf = t.to[0];
            if (next.leaf < 0 || !seen.insert({next.leaf, next.history}).second)
                continue;
            next.parent = int(i);
            next.via = int(ti);
            out.firstAtLeaf.emplace(next.leaf, int(out.nodes.size()));
            out.nodes.push_back(std::move(next));
        }
    }
    return out;
}

/** (transition index, leaf it enters) from the start to `node`. */
std::vector<std::pair<int, int32_t>> pathTo(const Search &s, int node)
{
    std::vector<std::pair<int, int32_t>> path;
    for (int n = node; n > 0; n = s.nodes[size_t(n)].parent)
        path.push_back({s.nodes[size_t(n)].via, s.nodes[size_t(n)].leaf});
    std::reverse(path.begin(), path.end());
    return path;
}

// ---- writing skeletons ----

std::string msText(double s)
{
    return json::formatNumber(std::round(s * 1000.0));
}

const char *profileName(KsProfile p)
{
    return p == KS_PROFILE_CYBERSIM ? "cybersim" : "robot";
}

/** Builds one file's steps. */
class Skeleton {
public:
    explicit Skeleton(const ProposeOptions &o) : m_o(o) {}

    /** Inputs for `t`, then the expectation that the run is in `leaf`. */
    void step(const ChartTransition &t, int32_t leaf)
    {
        const GuardInputs in = inputsForGuard(t.guard);
        const std::string anchor = m_lastExpect;
        std::string lastInput;
        auto input = [&](const std::string &id, const std::string &action) {
            lastInput = unique(t.id + "-" + id);
            std::string s = "{\"id\": " + json::quote(lastInput);
            if (!anchor.empty())
                s += ", \"after\": " + json::quote(anchor);
            s += ", \"at_ms\": " + msText(anchor.empty() ? kFirstInput_s : kInputDelay_s) + ", " + action + "}";
            m_steps.push_back(s);
        };
        if (in.known) {
            for (int b : in.press)
                if (m_held.insert(b).second)
                    input("press-B" + std::to_string(b), "\"press\": \"B" + std::to_string(b) + "\"");
            for (int b : in.release)
                if (m_held.erase(b))
                    input("release-B" + std::to_string(b), "\"release\": \"B" + std::to_string(b) + "\"");
            for (InjectKind k : in.inject) {
                const std::string n = injectionNames()[size_t(k)];
                input(n, "\"inject\": " + json::quote(n) + ", \"for_ms\": " + msText(std::max(0.1, 1.5 * m_o.period_s)));
            }
        }
        double window = std::max(0.5, 6.0 * m_o.period_s);
        if (t.after_s >= 0)
            window += t.after_s;
        std::string todo;
        if (!in.known) {
            window = std::max(window, kUnknownWindow_s);
            todo = t.id + " (" + t.label + ") needs " + t.guard +
                   ": add the steps that make it true before this one, then shorten within_ms";
            ++m_todos;
        }
        const std::string name = m_o.stateNames.at(size_t(leaf));
        m_lastExpect = unique("in-" + name);
        std::string s = "{\"id\": " + json::quote(m_lastExpect);
        const std::string from = lastInput.empty() ? anchor : lastInput;
        if (!from.empty())
            s += ", \"after\": " + json::quote(from);
        s += ", \"expect\": " + json::quote("state == " + name) + ", \"within_ms\": " + msText(window);
        if (!todo.empty())
            s += ", \"todo\": " + json::quote(todo);
        m_steps.push_back(s + "}");
        m_duration_s += window + (lastInput.empty() ? 0.0 : (anchor.empty() ? kFirstInput_s : kInputDelay_s));
    }

    /** A lone expectation (hand-written C: the way there is not known). */
    void todoExpect(const std::string &state, const std::string &todo)
    {
        m_steps.push_back("{\"id\": " + json::quote(unique("in-" + state)) + ", \"expect\": " +
                          json::quote("state == " + state) + ", \"within_ms\": " + msText(kUnknownWindow_s) +
                          ", \"todo\": " + json::quote(todo) + "}");
        m_duration_s += kUnknownWindow_s;
        ++m_todos;
    }

    int todos() const { return m_todos; }

    std::string json(const std::string &name, const std::string &title) const
    {
        const double duration = std::min(3600.0, std::ceil(m_duration_s + 1.0));
        std::string out = "{\n  \"format\": \"kobuki-studio-scenario\",\n  \"version\": 1,\n  \"name\": " +
                          json::quote(name) + ",\n  \"title\": " + json::quote(title) + ",\n  \"world\": " +
                          json::quote(m_o.world) + ",\n  \"profile\": \"" + profileName(m_o.profile) +
                          "\",\n  \"duration_s\": " + json::formatNumber(duration) +
                          ",\n  \"seed\": " + std::to_string(m_o.seed) + ",\n  \"steps\": [";
        for (size_t i = 0; i < m_steps.size(); ++i)
            out += std::string(i ? "," : "") + "\n    " + m_steps[i];
        return out + "\n  ]\n}\n";
    }

private:
    std::string unique(const std::string &id)
    {
        std::string u = id;
        for (int n = 2; m_ids.count(u); ++n)
            u = id + "-" + std::to_string(n);
        m_ids.insert(u);
        return u;
    }

    const ProposeOptions &m_o;
    std::vector<std::string> m_steps;
    std::set<std::string> m_ids;
    std::set<int> m_held;
    std::string m_lastExpect;
    double m_duration_s = 0.0;
    int m_todos = 0;
};

std::string todoNote(int todos)
{
    return todos == 0 ? std::string()
                      : "; " + std::to_string(todos) + " expectation" + (todos == 1 ? "" : "s") +
                            " marked todo (inputs not inferred)";
}

} // namespace

// ---- proposals ----

ProposeResult proposeScenarios(const ChartModel &chart, const Coverage &covered, const ProposeOptions &options)
{
    ProposeResult out;
    const Search search = breadthFirst(chart, options.initialState);
    const std::string initialName = debug::stateName(options.initialState, options.stateNames);
    std::set<int> onPaths;   // transitions some proposal takes
    auto propose = [&](const std::string &name, const std::string &goal,
                       const std::vector<std::pair<int, int32_t>> &path) {
        Skeleton sk(options);
        ProposedScenario p;
        p.name = name;
        p.goal = goal;
        for (const auto &[ti, leaf] : path) {
            sk.step(chart.transitions[size_t(ti)], leaf);
            p.path.push_back(chart.transitions[size_t(ti)].id);
            onPaths.insert(ti);
        }
        p.todos = sk.todos();
        std::string via;
        for (const auto &id : p.path)
            via += (via.empty() ? "" : ", ") + id;
        p.json = sk.json(name, "Proposed by kobuki-studio test --propose: " + goal + " (path " + via + " from " +
                                   initialName + ")" + todoNote(p.todos));
        out.scenarios.push_back(std::move(p));
    };
    for (size_t id = 0; id < options.stateNames.size(); ++id) {
        const std::string &name = options.stateNames[id];
        if (name.empty() || int32_t(id) == options.initialState || covered.entered.count(int32_t(id)))
            continue;
        const auto it = search.firstAtLeaf.find(int32_t(id));
        if (it == search.firstAtLeaf.end()) {
            out.unreachable.push_back(name + ": no path of transitions from " + initialName + " enters it");
            continue;
        }
        propose("reach-" + name, "reach " + name, pathTo(search, it->second));
    }
    const TransitionCoverage taken = transitionCoverage(covered, chart);
    for (size_t ti = 0; ti < chart.transitions.size(); ++ti) {
        const ChartTransition &t = chart.transitions[ti];
        if (taken.taken[ti] || onPaths.count(int(ti)))
            continue;
        if (t.neverFires) {
            out.unreachable.push_back(t.id + " (" + t.label + "): never fires, an earlier transition of " + t.source +
                                      " has no guard");
            continue;
        }
        int best = -1;
        for (size_t n = 0; n < search.nodes.size() && best < 0; ++n)
            if (std::find(t.from.begin(), t.from.end(), search.nodes[n].leaf) != t.from.end())
                best = int(n);
        if (best < 0) {
            out.unreachable.push_back(t.id + " (" + t.label + "): no path of transitions from " + initialName +
                                      " reaches " + t.source);
            continue;
        }
        // The path to its source, then the transition itself (its target as the search resolves it).
        auto path = pathTo(search, best);
        int32_t target = t.targetLeaf;
        if (target < 0 && t.to.size() == 1)
            target = t.to[0];
        if (target < 0) {
            // A history target: what the history holds after this transition saved the histories it leaves.
            const Node &src = search.nodes[size_t(best)];
            std::vector<int32_t> h = src.history;
            size_t hi = 0;
            for (const auto &s : chart.superstates) {
                if (s.historyVariable.empty())
                    continue;
                if (std::find(t.savesHistory.begin(), t.savesHistory.end(), s.historyVariable) != t.savesHistory.end())
                    h[hi] = src.leaf;
                if (s.historyVariable == t.targetHistory)
                    target = h[hi];
                ++hi;
            }
        }
        if (target < 0) {
            out.unreachable.push_back(t.id + " (" + t.label + "): its target is not known");
            continue;
        }
        path.push_back({int(ti), target});
        propose("take-" + t.id, "take " + t.id + " (" + t.label + ")", path);
    }
    return out;
}

ProposeResult proposeForStates(const Coverage &covered, const ProposeOptions &options)
{
    ProposeResult out;
    for (size_t id = 0; id < options.stateNames.size(); ++id) {
        const std::string &name = options.stateNames[id];
        if (name.empty() || int32_t(id) == options.initialState || covered.entered.count(int32_t(id)))
            continue;
        Skeleton sk(options);
        sk.todoExpect(name, "hand-written C has no transition list: add the presses and injections that lead to " +
                                name + " before this expectation, then shorten within_ms");
        ProposedScenario p;
        p.name = "reach-" + name;
        p.goal = "reach " + name;
        p.todos = sk.todos();
        p.json = sk.json(p.name, "Proposed by kobuki-studio test --propose: reach " + name +
                                     " (hand-written C: the inputs are to be written)");
        out.scenarios.push_back(std::move(p));
    }
    return out;
}

} // namespace ks::sim
