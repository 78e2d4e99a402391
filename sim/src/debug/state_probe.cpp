// State probe for hand-written C: enum parsing, ELF64 symbol reading, fresh module loading.
//
// Sections: C source scanning · enums · declarations · ELF64 · modules (Linux) · StateProbe.
#include "ks/sim/debug/state_probe.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#if defined(__linux__)
#include <dlfcn.h>
#include <link.h>
#include <unistd.h>
#endif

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

std::string baseName(std::string_view symbol) { return symbolBaseName(symbol); }

bool readFile(const std::string &path, std::string *out)
{
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return false;
    std::ostringstream ss;
    ss << in.rdbuf();
    *out = ss.str();
    return true;
}

} // namespace

std::string symbolBaseName(std::string_view symbol)
{
    // gcc names a function-static `x` as `x.N` (N decimal).
    const size_t dot = symbol.find('.');
    if (dot == std::string_view::npos)
        return std::string(symbol);
    const std::string_view suffix = symbol.substr(dot + 1);
    if (suffix.empty() || !std::all_of(suffix.begin(), suffix.end(),
                                       [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
        return {};
    return std::string(symbol.substr(0, dot));
}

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
    return readFile(path, &source) ? stateNamesOf(source, path) : std::vector<std::string>{};
}

// ---------------------------------------------------------------------------------------------
// ELF64 (little-endian), read without <elf.h> so the reader itself is portable.

namespace {

template <typename T> bool readAt(const std::string &data, uint64_t offset, T *out)
{
    if (offset > data.size() || data.size() - offset < sizeof(T))
        return false;
    std::memcpy(out, data.data() + offset, sizeof(T));
    return true;
}

struct Elf64Shdr {
    uint32_t name, type;
    uint64_t flags, addr, offset, size;
    uint32_t link, info;
    uint64_t addralign, entsize;
};
static_assert(sizeof(Elf64Shdr) == 64);

struct Elf64Sym {
    uint32_t name;
    unsigned char info, other;
    uint16_t shndx;
    uint64_t value, size;
};
static_assert(sizeof(Elf64Sym) == 24);

constexpr uint32_t kShtSymtab = 2;
constexpr uint32_t kShtDynsym = 11;

} // namespace

bool readElfSymbols(const std::string &path, std::vector<ElfSymbol> *symbols, std::string *error)
{
    symbols->clear();
    std::string data;
    if (!readFile(path, &data)) {
        *error = "cannot read " + path;
        return false;
    }
    if (data.size() < 64 || data.compare(0, 4, "\x7f" "ELF") != 0) {
        *error = path + " is not an ELF file (the state probe works on Linux shared objects only)";
        return false;
    }
    if (data[4] != 2 || data[5] != 1) {
        *error = path + " is not a 64-bit little-endian ELF file";
        return false;
    }
    uint64_t shoff = 0;
    uint16_t shentsize = 0, shnum = 0;
    readAt(data, 0x28, &shoff);
    readAt(data, 0x3A, &shentsize);
    readAt(data, 0x3C, &shnum);
    if (shentsize != sizeof(Elf64Shdr) || shnum == 0) {
        *error = path + " has no section table";
        return false;
    }
    std::vector<Elf64Shdr> sections(shnum);
    for (uint16_t k = 0; k < shnum; ++k) {
        if (!readAt(data, shoff + uint64_t(k) * sizeof(Elf64Shdr), &sections[k])) {
            *error = path + " is truncated (section table)";
            return false;
        }
    }
    for (uint32_t wanted : {kShtSymtab, kShtDynsym}) {
        for (const Elf64Shdr &sh : sections) {
            if (sh.type != wanted || sh.link >= shnum || sh.entsize != sizeof(Elf64Sym))
                continue;
            const Elf64Shdr &strtab = sections[sh.link];
            for (uint64_t off = 0; off + sizeof(Elf64Sym) <= sh.size; off += sizeof(Elf64Sym)) {
                Elf64Sym sym;
                if (!readAt(data, sh.offset + off, &sym))
                    break;
                if (sym.name >= strtab.size)
                    continue;
                const uint64_t nameOffset = strtab.offset + sym.name;
                if (nameOffset >= data.size())
                    continue;
                const char *start = data.data() + nameOffset;
                const size_t maxLen = static_cast<size_t>(
                    std::min<uint64_t>(strtab.size - sym.name, data.size() - nameOffset));
                ElfSymbol out;
                out.name.assign(start, strnlen(start, maxLen));
                out.value = sym.value;
                out.size = sym.size;
                out.local = (sym.info >> 4) == 0;          // STB_LOCAL
                out.object = (sym.info & 0xf) == 1;        // STT_OBJECT
                out.defined = sym.shndx != 0 && sym.shndx < 0xff00;
                if (!out.name.empty())
                    symbols->push_back(std::move(out));
            }
        }
        if (!symbols->empty())
            return true;
    }
    *error = path + " has no symbol table (was it stripped?)";
    return false;
}

const ElfSymbol *findVariableSymbol(const std::vector<ElfSymbol> &symbols, std::string_view name, int *matches)
{
    const ElfSymbol *best = nullptr;
    int count = 0;
    for (const ElfSymbol &sym : symbols) {
        if (!sym.object || !sym.defined || baseName(sym.name) != name)
            continue;
        ++count;
        // A global of exactly that name wins over function-statics; otherwise the first one.
        if (!best || (!sym.local && best->local))
            best = &sym;
    }
    if (matches)
        *matches = count;
    return best;
}

// ---------------------------------------------------------------------------------------------
// Modules (Linux: dlopen of a private copy, load base from the link map)

uintptr_t moduleLoadBase(void *dlHandle, std::string *error)
{
#if defined(__linux__)
    struct link_map *map = nullptr;
    if (dlHandle == nullptr || dlinfo(dlHandle, RTLD_DI_LINKMAP, &map) != 0 || map == nullptr) {
        *error = "cannot find where the controller was loaded (dlinfo failed)";
        return 0;
    }
    return static_cast<uintptr_t>(map->l_addr);
#else
    (void)dlHandle;
    *error = "reading controller variables is supported on Linux only";
    return 0;
#endif
}

std::unique_ptr<ControllerModule> ControllerModule::load(const std::string &path, std::string *error)
{
#if defined(__linux__)
    std::unique_ptr<ControllerModule> module(new ControllerModule);
    module->m_path = path;
    std::string symbolError;
    readElfSymbols(path, &module->m_symbols, &symbolError);   // optional: only variables need it
    // A private copy: dlopen of the same file again would share the statics of the first load.
    std::string copy = (std::filesystem::temp_directory_path() / "ks-controller-XXXXXX.so").string();
    const int fd = mkstemps(copy.data(), 3);
    if (fd < 0) {
        *error = "cannot create a temporary copy of " + path;
        return nullptr;
    }
    close(fd);
    std::error_code ec;
    std::filesystem::copy_file(path, copy, std::filesystem::copy_options::overwrite_existing, ec);
    if (ec) {
        std::filesystem::remove(copy, ec);
        *error = "cannot copy " + path + ": " + ec.message();
        return nullptr;
    }
    module->m_handle = dlopen(copy.c_str(), RTLD_NOW | RTLD_LOCAL);
    std::filesystem::remove(copy, ec);   // the mapping stays valid
    if (!module->m_handle) {
        const char *msg = dlerror();
        *error = "cannot load " + path + ": " + (msg ? msg : "unknown error");
        return nullptr;
    }
    module->m_controller = reinterpret_cast<KsControllerFn>(dlsym(module->m_handle, "KobukiNavigationStatechart"));
    if (!module->m_controller) {
        *error = path + " has no function KobukiNavigationStatechart (check its spelling and that it "
                        "is not static)";
        return nullptr;
    }
    module->m_base = moduleLoadBase(module->m_handle, error);
    return module;
#else
    (void)path;
    *error = "loading controller modules in-process is supported on Linux only";
    return nullptr;
#endif
}

ControllerModule::~ControllerModule()
{
#if defined(__linux__)
    if (m_handle)
        dlclose(m_handle);
#endif
}

void *ControllerModule::variableAddress(std::string_view name, size_t *size) const
{
    const ElfSymbol *sym = findVariableSymbol(m_symbols, name);
    if (!sym || m_base == 0)
        return nullptr;
    if (size)
        *size = static_cast<size_t>(sym->size);
    return reinterpret_cast<void *>(m_base + static_cast<uintptr_t>(sym->value));
}

std::vector<std::string> ControllerModule::copyVariablesFrom(const ControllerModule &other,
                                                             const std::vector<std::string> &names)
{
    std::vector<std::string> copied;
    for (const std::string &name : names) {
        size_t mine = 0, theirs = 0;
        void *to = variableAddress(name, &mine);
        const void *from = other.variableAddress(name, &theirs);
        if (to && from && mine == theirs && mine > 0) {
            std::memcpy(to, from, mine);
            copied.push_back(name);
        }
    }
    return copied;
}

namespace {

/** Variables a hot swap carries: the module's own data objects, not the toolchain's. */
bool carriable(const ElfSymbol &s)
{
    if (!s.object || !s.defined || s.size == 0 || s.name.empty() || s.name[0] == '_')
        return false;
    const std::string c = symbolBaseName(s.name);
    return !c.empty() && !(c == "completed" && s.local && s.size == 1);   // crtstuff's flag
}

} // namespace

CarryReport carryStatics(const std::vector<ElfSymbol> &from, uintptr_t fromBase,
                         const std::vector<ElfSymbol> &to, uintptr_t toBase)
{
    CarryReport report;
    std::map<std::string, int> fromCount, toCount;
    for (const ElfSymbol &s : from)
        if (carriable(s))
            ++fromCount[symbolBaseName(s.name)];
    for (const ElfSymbol &s : to)
        if (carriable(s))
            ++toCount[symbolBaseName(s.name)];
    std::vector<const ElfSymbol *> used;
    for (const ElfSymbol &t : to) {
        if (!carriable(t))
            continue;
        const std::string c = symbolBaseName(t.name);
        const ElfSymbol *match = nullptr;
        for (const ElfSymbol &f : from)
            if (carriable(f) && f.name == t.name)
                match = &f;
        if (!match && fromCount[c] == 1 && toCount[c] == 1)
            for (const ElfSymbol &f : from)
                if (carriable(f) && symbolBaseName(f.name) == c)
                    match = &f;
        if (!match) {
            report.notCarried.push_back(c + ": new variable (starts at its initial value)");
            continue;
        }
        used.push_back(match);
        if (match->size != t.size) {
            report.notCarried.push_back(c + ": size changed (" + std::to_string(match->size) + " -> " +
                                        std::to_string(t.size) + " bytes; starts at its initial value)");
            continue;
        }
        if (fromBase == 0 || toBase == 0)
            continue;
        std::memcpy(reinterpret_cast<void *>(toBase + static_cast<uintptr_t>(t.value)),
                    reinterpret_cast<const void *>(fromBase + static_cast<uintptr_t>(match->value)),
                    static_cast<size_t>(t.size));
        report.carried.push_back(c);
    }
    for (const ElfSymbol &f : from)
        if (carriable(f) && std::find(used.begin(), used.end(), &f) == used.end())
            report.notCarried.push_back(symbolBaseName(f.name) + ": gone from the new code");
    return report;
}

// ---------------------------------------------------------------------------------------------
// StateProbe

namespace {

bool basicType(const std::string &type, const std::vector<EnumDef> &enums, ExprType *kind, bool *isUnsigned)
{
    static const char *const kInts[] = {"char", "short", "int", "long", "signed", "unsigned",
                                        "int8_t", "int16_t", "int32_t", "int64_t", "uint8_t",
                                        "uint16_t", "uint32_t", "uint64_t", "bool", "_Bool",
                                        "size_t", "chargerState_t"};
    std::istringstream words(type);
    std::string w;
    bool any = false;
    *kind = ExprType::Int;
    *isUnsigned = false;
    while (words >> w) {
        if (w == "double" || w == "float") {
            *kind = ExprType::Double;
            any = true;
        } else if (std::find(std::begin(kInts), std::end(kInts), w) != std::end(kInts)) {
            any = true;
            if (w == "unsigned" || w[0] == 'u' || w == "bool" || w == "_Bool" || w == "size_t")
                *isUnsigned = true;
        } else if (w == "enum") {
            any = true;
        } else if (std::any_of(enums.begin(), enums.end(),
                               [&](const EnumDef &e) { return e.typeName == w || e.tag == w; })) {
            any = true;
        } else {
            return false;   // a struct, pointer typedef or unknown type
        }
    }
    return any;
}

int64_t readInteger(const void *address, size_t size, bool isUnsigned)
{
    // Note: `cond ? uint32_t : int32_t` would be unsigned; convert each branch to int64_t.
    switch (size) {
    case 1: {
        uint8_t v;
        std::memcpy(&v, address, 1);
        return isUnsigned ? int64_t{v} : int64_t{static_cast<int8_t>(v)};
    }
    case 2: {
        uint16_t v;
        std::memcpy(&v, address, 2);
        return isUnsigned ? int64_t{v} : int64_t{static_cast<int16_t>(v)};
    }
    case 4: {
        uint32_t v;
        std::memcpy(&v, address, 4);
        return isUnsigned ? int64_t{v} : int64_t{static_cast<int32_t>(v)};
    }
    case 8: {
        int64_t v;
        std::memcpy(&v, address, 8);
        return v;
    }
    default:
        return 0;
    }
}

Diagnostic error(const std::string &file, int line, std::string message, std::string hint = {})
{
    Diagnostic d;
    d.file = file;
    d.line = line;
    d.message = std::move(message);
    d.hint = std::move(hint);
    return d;
}

} // namespace

std::optional<StateProbe> StateProbe::attach(const std::string &sourcePath, const std::string &modulePath,
                                             void *dlHandle, Diagnostics *diagnostics)
{
    std::string source;
    if (!readFile(sourcePath, &source)) {
        diagnostics->push_back(error(sourcePath, 0, "cannot read the controller source"));
        return std::nullopt;
    }
    return attachSource(source, sourcePath, modulePath, dlHandle, diagnostics);
}

std::optional<StateProbe> StateProbe::attachSource(std::string_view source, const std::string &sourcePath,
                                                   const std::string &modulePath, void *dlHandle,
                                                   Diagnostics *diagnostics)
{
    std::vector<ElfSymbol> symbols;
    std::string why;
    if (!readElfSymbols(modulePath, &symbols, &why)) {
        diagnostics->push_back(error(modulePath, 0, why, "build the controller with -g and do not strip it"));
        return std::nullopt;
    }
    const uintptr_t base = moduleLoadBase(dlHandle, &why);
    if (base == 0) {
        diagnostics->push_back(error(modulePath, 0, why));
        return std::nullopt;
    }
    int matches = 0;
    const ElfSymbol *sym = findVariableSymbol(symbols, "state", &matches);
    const auto decl = findDeclaration(source, "state");
    if (!sym) {
        diagnostics->push_back(error(sourcePath, decl ? decl->line : 0,
                                     "no variable named 'state' in the compiled controller",
                                     "keep the template's `static robotState_t state = INITIAL;` so the "
                                     "debugger can show the active state"));
        return std::nullopt;
    }
    if (sym->size == 0 || sym->size > 8) {
        diagnostics->push_back(error(sourcePath, decl ? decl->line : 0,
                                     "the variable 'state' is not an enum or integer (" +
                                     std::to_string(sym->size) + " bytes)"));
        return std::nullopt;
    }
    StateProbe probe;
    probe.m_address = reinterpret_cast<const void *>(base + static_cast<uintptr_t>(sym->value));
    probe.m_size = static_cast<size_t>(sym->size);
    probe.m_symbol = sym->name;
    if (matches > 1) {
        Diagnostic d = error(sourcePath, decl ? decl->line : 0,
                             "several static variables are named 'state'; the debugger shows " + sym->name);
        d.severity = Severity::Warning;
        d.hint = "give helper functions' statics other names";
        diagnostics->push_back(d);
    }

    // Name the values from the state's enum.
    const std::vector<EnumDef> enums = parseEnums(source, sourcePath, diagnostics);
    if (const EnumDef *chosen = stateEnum(enums, source, sourcePath, diagnostics)) {
        probe.m_enumType = chosen->typeName.empty() ? "enum " + chosen->tag : chosen->typeName;
        probe.m_values = chosen->values;
        probe.m_names = denseNames(chosen->values);
    }

    // The controller's other statics and globals that the source declares with a basic type.
    probe.m_variables = scalarVariables(symbols, source, enums, base);
    return probe;
}

std::vector<ProbedVariable> scalarVariables(const std::vector<ElfSymbol> &symbols, std::string_view source,
                                            const std::vector<EnumDef> &enums, uintptr_t base)
{
    std::vector<ProbedVariable> out;
    std::vector<std::string> seen{"state"};
    for (const ElfSymbol &s : symbols) {
        if (!s.object || !s.defined || s.size == 0 || s.size > 8)
            continue;
        const std::string name = baseName(s.name);
        if (name.empty() || std::find(seen.begin(), seen.end(), name) != seen.end())
            continue;
        const auto d = findDeclaration(source, name);
        ExprType kind = ExprType::Int;
        bool isUnsigned = false;
        if (!d || !basicType(d->typeName, enums, &kind, &isUnsigned))
            continue;
        if (kind == ExprType::Double && s.size != 4 && s.size != 8)
            continue;
        seen.push_back(name);
        ProbedVariable v;
        v.name = name;
        v.type = kind;
        v.isUnsigned = isUnsigned;
        v.address = base ? reinterpret_cast<const void *>(base + static_cast<uintptr_t>(s.value)) : nullptr;
        v.size = static_cast<size_t>(s.size);
        out.push_back(v);
    }
    return out;
}

std::vector<VariableDecl> declaredVariables(const std::string &sourcePath, const std::string &modulePath,
                                            std::string *error)
{
    std::string source;
    if (!readFile(sourcePath, &source)) {
        *error = "cannot read " + sourcePath;
        return {};
    }
    std::vector<ElfSymbol> symbols;
    if (!readElfSymbols(modulePath, &symbols, error))
        return {};
    std::vector<VariableDecl> out;
    for (const ProbedVariable &v : scalarVariables(symbols, source, parseEnums(source, sourcePath), 0))
        out.push_back({v.name, v.type});
    return out;
}

int32_t StateProbe::read() const
{
    if (!m_address)
        return -1;
    return static_cast<int32_t>(readInteger(m_address, m_size, false));
}

int32_t StateProbe::readThunk(void *ctx) { return static_cast<const StateProbe *>(ctx)->read(); }

std::string StateProbe::name(int32_t value) const
{
    for (const EnumValue &v : m_values)
        if (v.value == value)
            return v.name;
    return std::to_string(value);
}

std::vector<VariableDecl> StateProbe::variableDecls() const
{
    std::vector<VariableDecl> out;
    for (const ProbedVariable &v : m_variables)
        out.push_back({v.name, v.type});
    return out;
}

double readProbedVariable(const ProbedVariable &v)
{
    if (v.type == ExprType::Double) {
        if (v.size == 4) {
            float f;
            std::memcpy(&f, v.address, 4);
            return f;
        }
        double d;
        std::memcpy(&d, v.address, 8);
        return d;
    }
    return static_cast<double>(readInteger(v.address, v.size, v.isUnsigned));
}

void StateProbe::readVariables(std::vector<double> *out) const
{
    out->resize(m_variables.size());
    for (size_t k = 0; k < m_variables.size(); ++k)
        (*out)[k] = readProbedVariable(m_variables[k]);
}

std::vector<std::string> StateProbe::allVariableNames() const
{
    std::vector<std::string> out{"state"};
    for (const ProbedVariable &v : m_variables)
        out.push_back(v.name);
    return out;
}

} // namespace ks::sim::debug
