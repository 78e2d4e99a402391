// gdb/MI output: a parser for gdb's machine interface records (results, async records, stream
// output), C-string quoting for commands, and how a stop is described. Pure text, no process.
#include "ks/sim/debug/gdb_mi.h"

#include <algorithm>
#include <cstring>

namespace ks::sim::debug {

// ---------------------------------------------------------------------------------------------
// MI parser

const MiValue *MiValue::get(std::string_view name) const
{
    for (const MiField &f : fields)
        if (f.name == name)
            return &f.value;
    return nullptr;
}

std::string MiValue::str(std::string_view name, std::string fallback) const
{
    const MiValue *v = get(name);
    return v && v->kind == Kind::String ? v->text : fallback;
}

namespace {

class MiParser {
public:
    explicit MiParser(std::string_view text) : m_s(text) {}

    bool fail(const std::string &why)
    {
        if (m_error.empty())
            m_error = why + " at column " + std::to_string(m_pos + 1);
        return false;
    }
    const std::string &error() const { return m_error; }
    bool atEnd() const { return m_pos >= m_s.size(); }
    char peek() const { return atEnd() ? '\0' : m_s[m_pos]; }
    bool eat(char c)
    {
        if (peek() != c)
            return false;
        ++m_pos;
        return true;
    }

    bool cstring(std::string *out)
    {
        if (!eat('"'))
            return fail("expected '\"'");
        out->clear();
        while (!atEnd()) {
            char c = m_s[m_pos++];
            if (c == '"')
                return true;
            if (c != '\\') {
                out->push_back(c);
                continue;
            }
            if (atEnd())
                break;
            c = m_s[m_pos++];
            switch (c) {
            case 'n': out->push_back('\n'); break;
            case 't': out->push_back('\t'); break;
            case 'r': out->push_back('\r'); break;
            case 'a': out->push_back('\a'); break;
            case 'b': out->push_back('\b'); break;
            case 'f': out->push_back('\f'); break;
            case 'v': out->push_back('\v'); break;
            case 'e': out->push_back('\x1b'); break;
            default:
                if (c >= '0' && c <= '7') {
                    int v = c - '0';
                    for (int k = 0; k < 2 && peek() >= '0' && peek() <= '7'; ++k)
                        v = v * 8 + (m_s[m_pos++] - '0');
                    out->push_back(static_cast<char>(v));
                } else {
                    out->push_back(c);   // \" \\ and anything else: the character itself
                }
            }
        }
        return fail("unterminated string");
    }

    bool name(std::string *out)
    {
        const size_t start = m_pos;
        while (!atEnd() && (std::isalnum(static_cast<unsigned char>(peek())) || peek() == '_' ||
                            peek() == '-' || peek() == '.'))
            ++m_pos;
        if (m_pos == start)
            return fail("expected a name");
        out->assign(m_s.substr(start, m_pos - start));
        return true;
    }

    bool result(MiField *out, int depth)
    {
        return name(&out->name) && (eat('=') || fail("expected '='")) && value(&out->value, depth);
    }

    bool value(MiValue *out, int depth)
    {
        if (depth > 64)
            return fail("nested too deeply");
        if (peek() == '"') {
            out->kind = MiValue::Kind::String;
            return cstring(&out->text);
        }
        if (eat('{')) {
            out->kind = MiValue::Kind::Tuple;
            if (eat('}'))
                return true;
            do {
                out->fields.emplace_back();
                if (!result(&out->fields.back(), depth + 1))
                    return false;
            } while (eat(','));
            return eat('}') || fail("expected '}'");
        }
        if (eat('[')) {
            out->kind = MiValue::Kind::List;
            if (eat(']'))
                return true;
            const bool results = peek() != '"' && peek() != '{' && peek() != '[';
            do {
                if (results) {
                    out->fields.emplace_back();
                    if (!result(&out->fields.back(), depth + 1))
                        return false;
                } else {
                    out->items.emplace_back();
                    if (!value(&out->items.back(), depth + 1))
                        return false;
                }
            } while (eat(','));
            return eat(']') || fail("expected ']'");
        }
        return fail("expected a value");
    }

    size_t pos() const { return m_pos; }
    void skip(size_t n) { m_pos += n; }

private:
    std::string_view m_s;
    size_t m_pos = 0;
    std::string m_error;
};

} // namespace

std::optional<MiRecord> parseMiLine(std::string_view line, std::string *error)
{
    while (!line.empty() && (line.back() == '\r' || line.back() == '\n'))
        line.remove_suffix(1);
    MiRecord rec;
    if (line == "(gdb)" || line == "(gdb) ") {
        rec.type = MiRecord::Type::Prompt;
        return rec;
    }
    size_t i = 0;
    while (i < line.size() && std::isdigit(static_cast<unsigned char>(line[i])))
        ++i;
    if (i > 0) {
        if (i > 19) {
            if (error)
                *error = "token too long";
            return std::nullopt;
        }
        rec.token = std::stoull(std::string(line.substr(0, i)));
    }
    if (i >= line.size()) {
        if (error)
            *error = "empty record";
        return std::nullopt;
    }
    const char kind = line[i];
    MiParser p(line.substr(i + 1));
    switch (kind) {
    case '~': case '@': case '&': {
        rec.type = kind == '~' ? MiRecord::Type::ConsoleStream
                   : kind == '@' ? MiRecord::Type::TargetStream : MiRecord::Type::LogStream;
        rec.results.kind = MiValue::Kind::String;
        if (!p.cstring(&rec.results.text) || !p.atEnd()) {
            if (error)
                *error = p.error().empty() ? "text after the string" : p.error();
            return std::nullopt;
        }
        return rec;
    }
    case '^': rec.type = MiRecord::Type::Result; break;
    case '*': rec.type = MiRecord::Type::ExecAsync; break;
    case '+': rec.type = MiRecord::Type::StatusAsync; break;
    case '=': rec.type = MiRecord::Type::NotifyAsync; break;
    default:
        if (error)
            *error = std::string("unknown record type '") + kind + "'";
        return std::nullopt;
    }
    rec.results.kind = MiValue::Kind::Tuple;
    if (!p.name(&rec.klass)) {
        if (error)
            *error = p.error();
        return std::nullopt;
    }
    while (p.eat(',')) {
        rec.results.fields.emplace_back();
        if (!p.result(&rec.results.fields.back(), 0)) {
            if (error)
                *error = p.error();
            return std::nullopt;
        }
    }
    if (!p.atEnd()) {
        if (error)
            *error = "unexpected text after the record";
        return std::nullopt;
    }
    return rec;
}

// Like the JSON writer's quote(), but MI strings are C strings (control characters as C escapes).
std::string miQuote(std::string_view text)
{
    std::string out = "\"";
    for (char c : text) {
        switch (c) {
        case '"': out += "\\\""; break;
        case '\\': out += "\\\\"; break;
        case '\n': out += "\\n"; break;
        case '\r': out += "\\r"; break;
        case '\t': out += "\\t"; break;
        default: out += c;
        }
    }
    return out + "\"";
}

std::string GdbStop::describe() const
{
    std::string where = file.empty() ? (function.empty() ? "an unknown place" : function)
                                     : file + ":" + std::to_string(line);
    std::string why = reason;
    if (reason == "breakpoint-hit")
        why = "breakpoint " + std::to_string(breakpoint);
    else if (reason == "end-stepping-range")
        why = "step";
    else if (reason == "signal-received")
        why = signal.empty() ? "signal" : signal;
    return "stopped at " + where + " (" + why + ")";
}
} // namespace ks::sim::debug
