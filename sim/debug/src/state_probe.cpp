// StateProbe: reads a hand-written controller's state variable and its other scalar statics from
// its loaded module (the symbol from elf_symbols.cpp, the declaration and enum from c_source_probe.cpp).
#include "ks/sim/debug/state_probe.h"

#include <algorithm>
#include <cstring>

#include "read_file.h"

namespace ks::sim::debug {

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
    if (!readWholeFile(sourcePath, &source)) {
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
        const std::string name = symbolBaseName(s.name);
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
    if (!readWholeFile(sourcePath, &source)) {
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
