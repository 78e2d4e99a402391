// json.cpp - strict JSON parsing with positions, number/string formatting, schema field reader.
//
// Sections: Parser (values, numbers, strings with unicode escapes, arrays, objects) | formatNumber /
// quote | editDistance / nearest (hints) | ReadContext / ObjectReader (schema errors).
#include "ks/sim/json.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>

namespace ks::sim::json {

const char *typeName(Type type)
{
    switch (type) {
    case Type::Null: return "null";
    case Type::Bool: return "a boolean";
    case Type::Number: return "a number";
    case Type::String: return "a string";
    case Type::Array: return "an array";
    case Type::Object: return "an object";
    }
    return "a value";
}

const Value *Value::find(std::string_view key) const
{
    for (const Member &m : members)
        if (m.key == key)
            return &m.value;
    return nullptr;
}

namespace {

constexpr int kMaxDepth = 64;

class Parser {
public:
    explicit Parser(std::string_view text) : m_text(text) {}

    std::optional<Value> run(ParseError *error)
    {
        Value v;
        skipSpace();
        bool ok = parseValue(v, 0);
        if (ok) {
            skipSpace();
            if (m_pos < m_text.size())
                ok = fail("unexpected text after the end of the document");
        }
        if (!ok) {
            if (error)
                *error = m_error;
            return std::nullopt;
        }
        return v;
    }

private:
    std::string_view m_text;
    size_t m_pos = 0;
    int m_line = 1;
    int m_column = 1;
    ParseError m_error;

    bool fail(const std::string &message)
    {
        m_error = {m_line, m_column, message};
        return false;
    }

    bool atEnd() const { return m_pos >= m_text.size(); }
    char peek() const { return atEnd() ? '\0' : m_text[m_pos]; }

    void advance()
    {
        if (m_text[m_pos] == '\n') {
            ++m_line;
            m_column = 1;
        } else if ((static_cast<unsigned char>(m_text[m_pos]) & 0xC0) != 0x80) {
            ++m_column;   // columns count characters, not UTF-8 continuation bytes
        }
        ++m_pos;
    }

    void skipSpace()
    {
        while (!atEnd()) {
            char c = m_text[m_pos];
            if (c == ' ' || c == '\t' || c == '\n' || c == '\r')
                advance();
            else
                break;
        }
    }

    static std::string describe(char c)
    {
        if (c == '\0')
            return "the end of the file";
        if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7F)
            return "a control or non-ASCII character";
        return std::string("'") + c + "'";
    }

    bool parseValue(Value &v, int depth)
    {
        if (depth > kMaxDepth)
            return fail("nesting deeper than 64 levels");
        v.line = m_line;
        v.column = m_column;
        char c = peek();
        switch (c) {
        case '{': return parseObject(v, depth);
        case '[': return parseArray(v, depth);
        case '"': v.type = Type::String; return parseString(v.string);
        case 't': v.type = Type::Bool; v.boolean = true; return literal("true");
        case 'f': v.type = Type::Bool; v.boolean = false; return literal("false");
        case 'n': v.type = Type::Null; return literal("null");
        default:
            if (c == '-' || (c >= '0' && c <= '9'))
                return parseNumber(v);
            if (c == '}' || c == ']')
                return fail("expected a value before " + describe(c) +
                            " (a trailing comma is not allowed in JSON)");
            if (c == '\'')
                return fail("strings must use double quotes");
            if (c == '/')
                return fail("comments are not allowed in JSON");
            return fail("expected a value but found " + describe(c));
        }
    }

    bool literal(const char *word)
    {
        size_t n = std::strlen(word);
        if (m_text.substr(m_pos, n) != word)
            return fail(std::string("invalid literal (expected '") + word + "')");
        for (size_t i = 0; i < n; ++i)
            advance();
        return true;
    }

    bool parseNumber(Value &v)
    {
        size_t start = m_pos;
        auto digits = [&]() {
            size_t n = 0;
            while (!atEnd() && peek() >= '0' && peek() <= '9') {
                advance();
                ++n;
            }
            return n;
        };
        if (peek() == '-')
            advance();
        if (peek() == '0') {
            advance();
            if (peek() >= '0' && peek() <= '9')
                return fail("numbers must not have leading zeros");
        } else if (digits() == 0) {
            return fail("expected digits in a number");
        }
        if (peek() == '.') {
            advance();
            if (digits() == 0)
                return fail("expected digits after the decimal point");
        }
        if (peek() == 'e' || peek() == 'E') {
            advance();
            if (peek() == '+' || peek() == '-')
                advance();
            if (digits() == 0)
                return fail("expected digits in the exponent");
        }
        const char *first = m_text.data() + start;
        const char *last = m_text.data() + m_pos;
        double value = 0.0;
        auto [ptr, ec] = std::from_chars(first, last, value);
        if (ec != std::errc() || ptr != last || !std::isfinite(value))
            return fail("number out of range");
        v.type = Type::Number;
        v.number = value;
        return true;
    }

    int hexDigit(char c)
    {
        if (c >= '0' && c <= '9') return c - '0';
        if (c >= 'a' && c <= 'f') return c - 'a' + 10;
        if (c >= 'A' && c <= 'F') return c - 'A' + 10;
        return -1;
    }

    bool parseHex4(uint32_t &out)
    {
        out = 0;
        for (int i = 0; i < 4; ++i) {
            int d = hexDigit(peek());
            if (d < 0)
                return fail("expected four hex digits after \\u");
            out = out * 16 + static_cast<uint32_t>(d);
            advance();
        }
        return true;
    }

    static void appendUtf8(std::string &s, uint32_t cp)
    {
        if (cp < 0x80) {
            s += static_cast<char>(cp);
        } else if (cp < 0x800) {
            s += static_cast<char>(0xC0 | (cp >> 6));
            s += static_cast<char>(0x80 | (cp & 0x3F));
        } else if (cp < 0x10000) {
            s += static_cast<char>(0xE0 | (cp >> 12));
            s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
            s += static_cast<char>(0x80 | (cp & 0x3F));
        } else {
            s += static_cast<char>(0xF0 | (cp >> 18));
            s += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
            s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
            s += static_cast<char>(0x80 | (cp & 0x3F));
        }
    }

    bool parseString(std::string &out)
    {
        advance(); // opening quote
        while (true) {
            if (atEnd())
                return fail("unterminated string");
            char c = peek();
            if (c == '"') {
                advance();
                return true;
            }
            if (static_cast<unsigned char>(c) < 0x20)
                return fail(c == '\n' ? "unterminated string (newline inside a string)"
                                      : "control character inside a string");
            if (c != '\\') {
                out += c;
                advance();
                continue;
            }
            advance();
            char e = peek();
            switch (e) {
            case '"': out += '"'; break;
            case '\\': out += '\\'; break;
            case '/': out += '/'; break;
            case 'b': out += '\b'; break;
            case 'f': out += '\f'; break;
            case 'n': out += '\n'; break;
            case 'r': out += '\r'; break;
            case 't': out += '\t'; break;
            case 'u': {
                advance();
                uint32_t cp = 0;
                if (!parseHex4(cp))
                    return false;
                if (cp >= 0xD800 && cp <= 0xDBFF) {
                    if (peek() != '\\')
                        return fail("unpaired UTF-16 surrogate in \\u escape");
                    advance();
                    if (peek() != 'u')
                        return fail("unpaired UTF-16 surrogate in \\u escape");
                    advance();
                    uint32_t lo = 0;
                    if (!parseHex4(lo))
                        return false;
                    if (lo < 0xDC00 || lo > 0xDFFF)
                        return fail("invalid UTF-16 surrogate pair in \\u escape");
                    cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
                } else if (cp >= 0xDC00 && cp <= 0xDFFF) {
                    return fail("unpaired UTF-16 surrogate in \\u escape");
                }
                appendUtf8(out, cp);
                continue;
            }
            default:
                return fail("invalid escape sequence in a string");
            }
            advance();
        }
    }

    bool parseArray(Value &v, int depth)
    {
        v.type = Type::Array;
        advance();
        skipSpace();
        if (peek() == ']') {
            advance();
            return true;
        }
        while (true) {
            skipSpace();
            v.items.emplace_back();
            if (!parseValue(v.items.back(), depth + 1))
                return false;
            skipSpace();
            char c = peek();
            if (c == ',') {
                advance();
                continue;
            }
            if (c == ']') {
                advance();
                return true;
            }
            return fail("expected ',' or ']' in an array but found " + describe(c));
        }
    }

    bool parseObject(Value &v, int depth)
    {
        v.type = Type::Object;
        advance();
        skipSpace();
        if (peek() == '}') {
            advance();
            return true;
        }
        while (true) {
            skipSpace();
            if (peek() != '"') {
                if (peek() == '}')
                    return fail("expected a key before '}' (a trailing comma is not allowed in JSON)");
                return fail("expected a double-quoted key but found " + describe(peek()));
            }
            Member m;
            m.line = m_line;
            m.column = m_column;
            if (!parseString(m.key))
                return false;
            for (const Member &other : v.members) {
                if (other.key == m.key) {
                    m_line = m.line;
                    m_column = m.column;
                    return fail("duplicate key \"" + m.key + "\" (first at line " +
                                std::to_string(other.line) + ")");
                }
            }
            skipSpace();
            if (peek() != ':')
                return fail("expected ':' after the key \"" + m.key + "\"");
            advance();
            skipSpace();
            if (!parseValue(m.value, depth + 1))
                return false;
            v.members.push_back(std::move(m));
            skipSpace();
            char c = peek();
            if (c == ',') {
                advance();
                continue;
            }
            if (c == '}') {
                advance();
                return true;
            }
            return fail("expected ',' or '}' in an object but found " + describe(c));
        }
    }
};

} // namespace

std::optional<Value> parse(std::string_view text, ParseError *error)
{
    return Parser(text).run(error);
}

std::string formatNumber(double value)
{
    if (value == 0.0)
        return "0";   // also folds -0
    char buf[64];
    auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, value);
    if (ec != std::errc())
        return "0";
    return std::string(buf, ptr);
}

std::string quote(std::string_view text)
{
    std::string out = "\"";
    for (char c : text) {
        switch (c) {
        case '"': out += "\\\""; break;
        case '\\': out += "\\\\"; break;
        case '\n': out += "\\n"; break;
        case '\r': out += "\\r"; break;
        case '\t': out += "\\t"; break;
        default:
            if (static_cast<unsigned char>(c) < 0x20) {
                static const char *hex = "0123456789abcdef";
                out += "\\u00";
                out += hex[(c >> 4) & 0xF];
                out += hex[c & 0xF];
            } else {
                out += c;
            }
        }
    }
    out += '"';
    return out;
}

int editDistance(std::string_view a, std::string_view b)
{
    std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j)
        prev[j] = static_cast<int>(j);
    for (size_t i = 1; i <= a.size(); ++i) {
        cur[0] = static_cast<int>(i);
        for (size_t j = 1; j <= b.size(); ++j) {
            int sub = prev[j - 1] + (std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                                             std::tolower(static_cast<unsigned char>(b[j - 1]))
                                         ? 0
                                         : 1);
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
        }
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

std::string nearest(std::string_view key, const std::vector<std::string> &candidates)
{
    // A key missing its unit suffix ("yaw" for "yaw_deg", "wheelBase" for "wheelBase_m").
    if (key.size() >= 3) {
        for (const std::string &c : candidates)
            if (c.size() > key.size() && c.compare(0, key.size(), key) == 0 && c[key.size()] == '_')
                return c;
    }
    std::string best;
    int bestDist = 1 << 30;
    for (const std::string &c : candidates) {
        int d = editDistance(key, c);
        if (d < bestDist) {
            bestDist = d;
            best = c;
        }
    }
    // Plausible typo: at most a third of the longer name differs (at least 1, at most 4 edits).
    int limit = std::clamp(static_cast<int>(std::max(key.size(), best.size()) / 3), 1, 4);
    return bestDist <= limit ? best : std::string();
}

void ReadContext::error(const Value &at, const std::string &field, const std::string &message,
                        const std::string &hint)
{
    ++errors;
    if (diagnostics)
        diagnostics->push_back({Severity::Error, file, at.line, at.column, field, message, hint});
}

ObjectReader::ObjectReader(const Value &object, std::string path, ReadContext &ctx)
    : m_object(object), m_path(std::move(path)), m_ctx(ctx)
{
    m_ok = object.isObject();
    if (!m_ok)
        m_ctx.error(object, m_path,
                    (m_path.empty() ? std::string("the document") : m_path) + " must be an object, not " +
                        typeName(object.type));
}

std::string ObjectReader::fieldPath(std::string_view key) const
{
    return m_path.empty() ? std::string(key) : m_path + "." + std::string(key);
}

const Value *ObjectReader::get(std::string_view key, bool required)
{
    m_known.emplace_back(key);
    if (!m_ok)
        return nullptr;
    const Value *v = m_object.find(key);
    if (!v && required)
        m_ctx.error(m_object, fieldPath(key),
                    "missing required field \"" + std::string(key) + "\"" +
                        (m_path.empty() ? std::string() : " in " + m_path));
    return v;
}

bool ObjectReader::number(std::string_view key, double &out, bool required)
{
    const Value *v = get(key, required);
    if (!v)
        return false;
    if (!v->isNumber()) {
        m_ctx.error(*v, fieldPath(key),
                    fieldPath(key) + " must be a number, not " + typeName(v->type));
        return false;
    }
    out = v->number;
    return true;
}

bool ObjectReader::positive(std::string_view key, double &out, bool required)
{
    double tmp = 0.0;
    if (!number(key, tmp, required))
        return false;
    if (!(tmp > 0.0)) {
        m_ctx.error(*m_object.find(key), fieldPath(key), fieldPath(key) + " must be greater than 0");
        return false;
    }
    out = tmp;
    return true;
}

bool ObjectReader::nonNegative(std::string_view key, double &out, bool required)
{
    double tmp = 0.0;
    if (!number(key, tmp, required))
        return false;
    if (tmp < 0.0) {
        m_ctx.error(*m_object.find(key), fieldPath(key), fieldPath(key) + " must not be negative");
        return false;
    }
    out = tmp;
    return true;
}

bool ObjectReader::integer(std::string_view key, int64_t &out, int64_t min, int64_t max,
                           bool required)
{
    double tmp = 0.0;
    if (!number(key, tmp, required))
        return false;
    if (tmp != std::floor(tmp) || tmp < static_cast<double>(min) || tmp > static_cast<double>(max)) {
        m_ctx.error(*m_object.find(key), fieldPath(key),
                    fieldPath(key) + " must be a whole number from " + std::to_string(min) + " to " +
                        std::to_string(max));
        return false;
    }
    out = static_cast<int64_t>(tmp);
    return true;
}

bool ObjectReader::boolean(std::string_view key, bool &out, bool required)
{
    const Value *v = get(key, required);
    if (!v)
        return false;
    if (v->type != Type::Bool) {
        m_ctx.error(*v, fieldPath(key),
                    fieldPath(key) + " must be true or false, not " + typeName(v->type));
        return false;
    }
    out = v->boolean;
    return true;
}

bool ObjectReader::string(std::string_view key, std::string &out, bool required)
{
    const Value *v = get(key, required);
    if (!v)
        return false;
    if (!v->isString()) {
        m_ctx.error(*v, fieldPath(key),
                    fieldPath(key) + " must be a string, not " + typeName(v->type));
        return false;
    }
    out = v->string;
    return true;
}

bool ObjectReader::choice(std::string_view key, const std::vector<std::string> &choices, int &out,
                          bool required)
{
    std::string s;
    if (!string(key, s, required))
        return false;
    for (size_t i = 0; i < choices.size(); ++i) {
        if (choices[i] == s) {
            out = static_cast<int>(i);
            return true;
        }
    }
    std::string list;
    for (const std::string &c : choices)
        list += (list.empty() ? "" : ", ") + c;
    std::string near = nearest(s, choices);
    m_ctx.error(*m_object.find(key), fieldPath(key),
                fieldPath(key) + " must be one of " + list + ", not \"" + s + "\"",
                near.empty() ? std::string() : "did you mean \"" + near + "\"?");
    return false;
}

void ObjectReader::finish()
{
    if (!m_ok)
        return;
    for (const Member &m : m_object.members) {
        if (std::find(m_known.begin(), m_known.end(), m.key) != m_known.end())
            continue;
        std::string near = nearest(m.key, m_known);
        Value at;
        at.line = m.line;
        at.column = m.column;
        m_ctx.error(at, fieldPath(m.key), "unknown key \"" + m.key + "\"",
                    near.empty() ? std::string() : "did you mean \"" + near + "\"?");
    }
}

} // namespace ks::sim::json
