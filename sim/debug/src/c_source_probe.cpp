// What the state probe reads from a hand-written controller's C source: enums (the state enum and
// its names) and variable declarations. Best effort, not a C parser: comments and literals are
// blanked, then simple tokens; enumerator values are evaluated with the file's #defines.
#include "ks/sim/debug/state_probe.h"

#include <algorithm>
#include <cstring>
#include <map>

#include "read_file.h"

namespace ks::sim::debug {

namespace {

// ---------------------------------------------------------------------------------------------
// C source scanning: comments and literals blanked (newlines kept), then simple tokens.

struct CToken {
    std::string text;
    int line = 1;
    bool ident = false;
    bool number = false;
};

bool identStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool identChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

std::string blankCommentsAndLiterals(std::string_view src)
{
    std::string out(src);
    size_t i = 0;
    auto blank = [&](size_t at) {
        if (out[at] != '\n')
            out[at] = ' ';
    };
    while (i < out.size()) {
        if (out.compare(i, 2, "/*") == 0) {
            size_t end = out.find("*/", i + 2);
            end = end == std::string::npos ? out.size() : end + 2;
            for (size_t k = i; k < end; ++k)
                blank(k);
            i = end;
        } else if (out.compare(i, 2, "//") == 0) {
            while (i < out.size() && out[i] != '\n')
                blank(i++);
        } else if (out[i] == '"' || out[i] == '\'') {
            const char quote = out[i];
            blank(i++);
            while (i < out.size() && out[i] != quote && out[i] != '\n') {
                if (out[i] == '\\' && i + 1 < out.size())
                    blank(i++);
                blank(i++);
            }
            if (i < out.size() && out[i] == quote)
                blank(i++);
        } else {
            ++i;
        }
    }
    return out;
}

struct Scanned {
    std::vector<CToken> tokens;
    std::map<std::string, std::string> defines;   // #define NAME <rest of line>
};

Scanned scan(std::string_view source)
{
    Scanned s;
    const std::string text = blankCommentsAndLiterals(source);
    int line = 1;
    size_t i = 0;
    bool lineStart = true;
    while (i < text.size()) {
        const char c = text[i];
        if (c == '\n') {
            ++line;
            lineStart = true;
            ++i;
            continue;
        }
        if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
            ++i;
            continue;
        }
        if (c == '#' && lineStart) {
            // A preprocessor line (with continuations): remember simple #defines, emit no tokens.
            size_t end = i;
            while (end < text.size() && !(text[end] == '\n' && text[end - 1] != '\\'))
                ++end;
            std::istringstream directive(text.substr(i + 1, end - i - 1));
            std::string word, name, rest;
            directive >> word >> name;
            std::getline(directive, rest);
            if (word == "define" && !name.empty() && name.find('(') == std::string::npos)
                s.defines[name] = rest;
            for (size_t k = i; k < end; ++k)
                if (text[k] == '\n')
                    ++line;
            i = end;
            continue;
        }
        lineStart = false;
        CToken tok;
        tok.line = line;
        const size_t start = i;
        if (identStart(c)) {
            while (i < text.size() && identChar(text[i]))
                ++i;
            tok.ident = true;
        } else if (std::isdigit(static_cast<unsigned char>(c))) {
            while (i < text.size() && (identChar(text[i]) || text[i] == '.'))
                ++i;
            tok.number = true;
        } else if ((c == '-' && i + 1 < text.size() && text[i + 1] == '>') ||
                   (c == '<' && i + 1 < text.size() && text[i + 1] == '<') ||
                   (c == '>' && i + 1 < text.size() && text[i + 1] == '>')) {
            i += 2;
        } else {
            ++i;
        }
        tok.text = text.substr(start, i - start);
        s.tokens.push_back(std::move(tok));
    }
    return s;
}

bool parseCInteger(const std::string &text, int64_t *value)
{
    std::string digits = text;
    while (!digits.empty() && std::strchr("uUlL", digits.back()))
        digits.pop_back();
    if (digits.empty())
        return false;
    try {
        size_t used = 0;
        const long long v = std::stoll(digits, &used, 0);   // base 0: 0x.., 0.., decimal, as in C
        if (used != digits.size())
            return false;
        *value = v;
        return true;
    } catch (...) {
        return false;
    }
}

// Evaluates an enumerator's value: terms joined by + and -, each [-]number, name or (expr).
class ValueEval {
public:
    ValueEval(const std::vector<CToken> &toks, const std::map<std::string, int64_t> &known,
              const std::map<std::string, std::string> &defines, int *budget)
        : m_toks(toks), m_known(known), m_defines(defines), m_budget(budget)
    {
    }

    bool run(int64_t *value)
    {
        if (!sum(value, 0))
            return false;
        return m_pos == m_toks.size();
    }

private:
    bool sum(int64_t *value, int depth)
    {
        if (depth > 16 || !term(value, depth))
            return false;
        while (m_pos < m_toks.size() && (m_toks[m_pos].text == "+" || m_toks[m_pos].text == "-")) {
            const bool plus = m_toks[m_pos++].text == "+";
            int64_t rhs = 0;
            if (!term(&rhs, depth))
                return false;
            const auto a = static_cast<uint64_t>(*value), b = static_cast<uint64_t>(rhs);
            *value = static_cast<int64_t>(plus ? a + b : a - b);   // wraps instead of UB
        }
        return true;
    }

    bool term(int64_t *value, int depth)
    {
        if (m_pos >= m_toks.size())
            return false;
        const CToken &t = m_toks[m_pos++];
        if (t.text == "-") {
            if (!term(value, depth + 1))
                return false;
            *value = static_cast<int64_t>(0 - static_cast<uint64_t>(*value));
            return true;
        }
        if (t.text == "(") {
            if (!sum(value, depth + 1) || m_pos >= m_toks.size() || m_toks[m_pos].text != ")")
                return false;
            ++m_pos;
            return true;
        }
        if (t.number)
            return parseCInteger(t.text, value);
        if (t.ident) {
            if (auto it = m_known.find(t.text); it != m_known.end()) {
                *value = it->second;
                return true;
            }
            // Macro expansion is bounded in depth and in total work (`#define A A+A` must not hang).
            if (auto it = m_defines.find(t.text); it != m_defines.end() && depth < 8 && --*m_budget > 0) {
                const Scanned sub = scan(it->second);
                ValueEval inner(sub.tokens, m_known, m_defines, m_budget);
                return inner.run(value);
            }
        }
        return false;
    }

    const std::vector<CToken> &m_toks;
    const std::map<std::string, int64_t> &m_known;
    const std::map<std::string, std::string> &m_defines;
    int *m_budget;
    size_t m_pos = 0;
};

} // namespace

// ---------------------------------------------------------------------------------------------
// Enums

std::vector<EnumDef> parseEnums(std::string_view source, const std::string &file, Diagnostics *diagnostics)
{
    const Scanned s = scan(source);
    const auto &t = s.tokens;
    std::vector<EnumDef> out;
    std::map<std::string, int64_t> known;   // all enumerators so far (C: one namespace)
    for (size_t i = 0; i < t.size(); ++i) {
        if (t[i].text != "enum")
            continue;
        EnumDef def;
        def.line = t[i].line;
        const bool isTypedef = i > 0 && t[i - 1].text == "typedef";
        size_t k = i + 1;
        if (k < t.size() && t[k].ident)
            def.tag = t[k++].text;
        if (k >= t.size() || t[k].text != "{")
            continue;   // a use such as `enum robotState s;`
        ++k;
        int64_t next = 0;
        while (k < t.size() && t[k].text != "}") {
            if (!t[k].ident) {
                ++k;
                continue;
            }
            EnumValue v;
            v.name = t[k].text;
            const int line = t[k].line;
            ++k;
            v.value = next;
            if (k < t.size() && t[k].text == "=") {
                ++k;
                std::vector<CToken> expr;
                int depth = 0;
                while (k < t.size() && !(depth == 0 && (t[k].text == "," || t[k].text == "}"))) {
                    depth += t[k].text == "(" ? 1 : t[k].text == ")" ? -1 : 0;
                    expr.push_back(t[k++]);
                }
                int64_t value = 0;
                int budget = 256;
                ValueEval eval(expr, known, s.defines, &budget);
                if (eval.run(&value)) {
                    v.value = value;
                } else if (diagnostics) {
                    Diagnostic d;
                    d.severity = Severity::Warning;
                    d.file = file;
                    d.line = line;
                    d.message = "cannot work out the value of enumerator '" + v.name +
                                "'; the debugger numbers it " + std::to_string(next);
                    d.hint = "use a number or an earlier enumerator, e.g. " + v.name + " = 3";
                    diagnostics->push_back(d);
                }
            }
            next = static_cast<int64_t>(static_cast<uint64_t>(v.value) + 1);
            known[v.name] = v.value;
            def.values.push_back(std::move(v));
            if (k < t.size() && t[k].text == ",")
                ++k;
        }
        if (k < t.size() && t[k].text == "}")
            ++k;
        if (isTypedef && k < t.size() && t[k].ident)
            def.typeName = t[k].text;
        out.push_back(std::move(def));
        i = k > i ? k - 1 : i;
    }
    return out;
}

// ---------------------------------------------------------------------------------------------
// Declarations

std::optional<VariableDeclaration> findDeclaration(std::string_view source, std::string_view name)
{
    const Scanned s = scan(source);
    const auto &t = s.tokens;
    static const char *const kNotTypes[] = {"return", "case", "else", "do", "goto", "sizeof", "if",
                                            "while", "for", "switch", "break", "continue", "default"};
    static const char *const kQualifiers[] = {"static", "const", "volatile", "register", "extern"};
    for (size_t i = 1; i + 1 < t.size(); ++i) {
        if (!t[i].ident || t[i].text != name)
            continue;
        const std::string &after = t[i + 1].text;
        if (after != "=" && after != ";" && after != "[" && after != ",")
            continue;
        if (!t[i - 1].ident)
            continue;   // `x = state;`, `*state`, `s.state`
        std::vector<std::string> words;
        size_t k = i;
        while (k > 0 && t[k - 1].ident)
            words.insert(words.begin(), t[--k].text);
        if (std::any_of(words.begin(), words.end(), [](const std::string &w) {
                return std::find(std::begin(kNotTypes), std::end(kNotTypes), w) != std::end(kNotTypes);
            }))
            continue;
        VariableDeclaration decl;
        decl.name = std::string(name);
        decl.line = t[i].line;
        for (const std::string &w : words) {
            if (w == "static")
                decl.isStatic = true;
            if (std::find(std::begin(kQualifiers), std::end(kQualifiers), w) != std::end(kQualifiers))
                continue;
            decl.typeName += (decl.typeName.empty() ? "" : " ") + w;
        }
        if (decl.typeName.empty())
            continue;
        return decl;
    }
    return std::nullopt;
}

const EnumDef *stateEnum(const std::vector<EnumDef> &enums, std::string_view source,
                         const std::string &file, Diagnostics *diagnostics)
{
    const auto decl = findDeclaration(source, "state");
    if (decl) {
        std::string type = decl->typeName;
        if (type.starts_with("enum "))
            type = type.substr(5);
        for (const EnumDef &e : enums)
            if (!type.empty() && (e.typeName == type || e.tag == type))
                return &e;
    }
    if (enums.size() == 1)
        return &enums.front();
    for (const EnumDef &e : enums) {
        std::string lower = e.typeName + " " + e.tag;
        std::transform(lower.begin(), lower.end(), lower.begin(),
                       [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        if (lower.find("state") != std::string::npos)
            return &e;
    }
    if (diagnostics) {
        Diagnostic d;
        d.severity = Severity::Warning;
        d.file = file;
        d.line = decl ? decl->line : 0;
        d.message = "no enum found for the variable 'state'; states show as numbers";
        d.hint = "declare the states as `typedef enum { INITIAL, ... } robotState_t;`";
        diagnostics->push_back(d);
    }
    return nullptr;
}

std::vector<std::string> denseNames(const std::vector<EnumValue> &values)
{
    int64_t maxValue = -1;
    for (const EnumValue &v : values)
        if (v.value >= 0 && v.value < 4096)
            maxValue = std::max(maxValue, v.value);
    std::vector<std::string> names(static_cast<size_t>(maxValue + 1));
    for (const EnumValue &v : values)
        if (v.value >= 0 && v.value < 4096 && names[static_cast<size_t>(v.value)].empty())
            names[static_cast<size_t>(v.value)] = v.name;
    return names;
}

std::vector<std::string> stateNamesOf(std::string_view source, const std::string &file)
{
    const std::vector<EnumDef> enums = parseEnums(source, file);
    const EnumDef *e = stateEnum(enums, source, file, nullptr);
    return e ? denseNames(e->values) : std::vector<std::string>{};
}

std::vector<std::string> stateNamesOfFile(const std::string &path)
{
    std::string source;
    return readWholeFile(path, &source) ? stateNamesOf(source, path) : std::vector<std::string>{};
}

} // namespace ks::sim::debug
