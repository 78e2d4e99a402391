// ks/sim/debug/state_probe.h - reads a hand-written controller's state variable (and its other statics).
//
// Works on Linux/ELF64 only: the variable is found in the .so's own symbol table (.symtab, or
// .dynsym for a global), the load base comes from the dynamic loader. On macOS (Mach-O) and Windows
// (PE) attach() returns an error diagnostic and the IDE shows no state for hand-written C.
// Sources (sim/debug/src): c_source_probe.cpp (enums, declarations), elf_symbols.cpp,
// controller_module.cpp (dlopen, hot-swap carry), state_probe.cpp (StateProbe).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

extern "C" {
#include "ks/loop.h"
}
#include "ks/sim/debug/expr.h"
#include "ks/sim/diagnostic.h"

namespace ks::sim::debug {

/** One enumerator. */
struct EnumValue {
    std::string name;
    int64_t value = 0;
};

/** A C enum found in source: `typedef enum [tag] { A, B = 3, C } typeName;` or `enum tag { ... };`. */
struct EnumDef {
    std::string typeName;        ///< typedef name, empty if none
    std::string tag;             ///< enum tag, empty if none
    std::vector<EnumValue> values;
    int line = 0;                ///< 1-based line of the `enum` keyword
};

/**
 * Parses every enum of a C source (comments ignored; values may be literals, earlier enumerators,
 * `NAME +/- literal` or an integer #define). Unparsable values get a Warning in *diagnostics and
 * the C default (previous + 1).
 */
std::vector<EnumDef> parseEnums(std::string_view source, const std::string &file = {},
                                Diagnostics *diagnostics = nullptr);

/** A variable declaration found in source (best effort, not a C parser). */
struct VariableDeclaration {
    std::string name;
    std::string typeName;        ///< "robotState_t", "int32_t", "double", "enum robotState"
    bool isStatic = false;
    int line = 0;
};

/** The first declaration of variable `name` (`[static] T name [= ...];`), if any. */
std::optional<VariableDeclaration> findDeclaration(std::string_view source, std::string_view name);

/**
 * The enum of the controller's `state` variable in `source`: the declared type of `state`, else the
 * only enum, else one whose name contains "state"; nullptr when none (a Warning is added).
 */
const EnumDef *stateEnum(const std::vector<EnumDef> &enums, std::string_view source,
                         const std::string &file, Diagnostics *diagnostics);

/** Dense names by value of `values` (gaps empty; values outside 0..4095 are left out). */
std::vector<std::string> denseNames(const std::vector<EnumValue> &values);

/** The state names of a controller source by value (stateEnum + denseNames); empty when none. */
std::vector<std::string> stateNamesOf(std::string_view source, const std::string &file);
/** The same for a file on disk (empty when it cannot be read). */
std::vector<std::string> stateNamesOfFile(const std::string &path);

/** One symbol of an ELF64 object file. */
struct ElfSymbol {
    std::string name;            ///< as stored: "state", "state.0" (gcc's name for a function-static)
    uint64_t value = 0;          ///< st_value: offset from the load base in a shared object
    uint64_t size = 0;
    bool local = false;          ///< STB_LOCAL
    bool object = false;         ///< STT_OBJECT
    bool defined = false;        ///< in a real section (not UND/ABS/COMMON)
};

/** Reads the symbol table of an ELF64 little-endian file (.symtab, else .dynsym). */
bool readElfSymbols(const std::string &path, std::vector<ElfSymbol> *symbols, std::string *error);

/** The symbol of variable `name`: exactly `name`, or gcc's `name.N`; nullptr when absent. */
const ElfSymbol *findVariableSymbol(const std::vector<ElfSymbol> &symbols, std::string_view name,
                                    int *matches = nullptr);

/**
 * A controller shared object loaded into this process with its own fresh copy of every static
 * (each load maps a private copy of the file), e.g. to re-simulate from tick 0. Linux only.
 */
class ControllerModule {
public:
    /** Loads `path` (a .so exporting KobukiNavigationStatechart); nullptr and *error on failure. */
    static std::unique_ptr<ControllerModule> load(const std::string &path, std::string *error);
    ~ControllerModule();
    ControllerModule(const ControllerModule &) = delete;
    ControllerModule &operator=(const ControllerModule &) = delete;

    KsControllerFn controller() const { return m_controller; }
    const std::string &path() const { return m_path; }
    /** The dlopen handle (for StateProbe::attach). */
    void *handle() const { return m_handle; }
    const std::vector<ElfSymbol> &symbols() const { return m_symbols; }
    /** Address and size of variable `name` in this instance, nullptr when absent. */
    void *variableAddress(std::string_view name, size_t *size) const;
    /**
     * Copies the named statics from `other` (same names and sizes), e.g. to continue a run with an
     * edited controller from the old one's state. Returns the names copied.
     */
    std::vector<std::string> copyVariablesFrom(const ControllerModule &other,
                                               const std::vector<std::string> &names);

private:
    ControllerModule() = default;
    std::string m_path;
    void *m_handle = nullptr;
    uintptr_t m_base = 0;
    KsControllerFn m_controller = nullptr;
    std::vector<ElfSymbol> m_symbols;
};

/** The C name of a symbol: "state" for "state" and gcc's function-static "state.0"; empty otherwise. */
std::string symbolBaseName(std::string_view symbol);

/** What carryStatics() copied. */
struct CarryReport {
    std::vector<std::string> carried;      ///< C names copied
    std::vector<std::string> notCarried;   ///< "name: why" (new variable, size changed, gone)
};

/**
 * Hot swap: copies every variable (statics, function-statics, globals) of an old controller
 * module into the new module's variable of the same name when the sizes match. Symbols match by
 * exact name ("state.0"), else by C name when that is unique in both modules (gcc renumbers
 * function-statics when code changes). Toolchain symbols (leading '_', crtstuff's completed.N)
 * are left alone. `fromBase`/`toBase` are load bases (moduleLoadBase).
 */
CarryReport carryStatics(const std::vector<ElfSymbol> &from, uintptr_t fromBase,
                         const std::vector<ElfSymbol> &to, uintptr_t toBase);

/** Load base of a dlopen'ed object (its link map's l_addr); 0 and *error if unknown. */
uintptr_t moduleLoadBase(void *dlHandle, std::string *error);

/** A static of the controller the probe can read (besides the state). */
struct ProbedVariable {
    std::string name;
    ExprType type = ExprType::Int;
    bool isUnsigned = false;
    const void *address = nullptr;
    size_t size = 0;
};

/**
 * The scalar statics and globals of a controller (what StateProbe::variables() reports): symbols
 * of the module whose C name the source declares with an integer, enum, bool or floating type,
 * the state variable left out. Addresses are base + symbol value (nullptr when base is 0).
 */
std::vector<ProbedVariable> scalarVariables(const std::vector<ElfSymbol> &symbols, std::string_view source,
                                            const std::vector<EnumDef> &enums, uintptr_t base);

/**
 * The same names and types without loading the module (no student code runs): from its ELF
 * symbols and the source, in the order the worker reports them. Empty with *error on failure.
 */
std::vector<VariableDecl> declaredVariables(const std::string &sourcePath, const std::string &modulePath,
                                            std::string *error);

/** The current value of a probed variable, as a double (integers exactly up to 2^53). */
double readProbedVariable(const ProbedVariable &variable);

/**
 * Reads the controller's current state and its names. The worker calls read() after each
 * controller call to fill TraceRow::state; the GUI shows name(state).
 */
class StateProbe {
public:
    /**
     * Finds the state variable of `sourcePath` (function-static `state` in
     * KobukiNavigationStatechart, or a global `state`) in the shared object `modulePath` loaded as
     * `dlHandle`, and names it from its enum. Returns nullopt with error diagnostics when the
     * variable cannot be found; warnings (e.g. no enum) still give a probe that reads numbers.
     */
    static std::optional<StateProbe> attach(const std::string &sourcePath, const std::string &modulePath,
                                            void *dlHandle, Diagnostics *diagnostics);
    /** Same, with the source text given (sourcePath is used in diagnostics). */
    static std::optional<StateProbe> attachSource(std::string_view source, const std::string &sourcePath,
                                                  const std::string &modulePath, void *dlHandle,
                                                  Diagnostics *diagnostics);

    /** The state variable's current value (-1 if it cannot be read). */
    int32_t read() const;
    /** Callback shape of Simulation::setStateProbe: `ctx` is a `const StateProbe *`. */
    static int32_t readThunk(void *ctx);

    /** Dense names by value (names()[v] is the enumerator with value v; gaps are empty). */
    const std::vector<std::string> &names() const { return m_names; }
    /** The enumerator of `value`, or the number. */
    std::string name(int32_t value) const;
    const std::string &enumTypeName() const { return m_enumType; }
    /** The symbol the probe reads ("state" or "state.0"). */
    const std::string &symbolName() const { return m_symbol; }

    /** Other statics of the controller found in the source and the module (for "why not" and panels). */
    const std::vector<ProbedVariable> &variables() const { return m_variables; }
    /** Declarations of variables() for ExprOptions. */
    std::vector<VariableDecl> variableDecls() const;
    /** Current values of variables() into `out` (resized). */
    void readVariables(std::vector<double> *out) const;
    /** Names of the state variable and variables(), for ControllerModule::copyVariablesFrom. */
    std::vector<std::string> allVariableNames() const;

private:
    StateProbe() = default;
    const void *m_address = nullptr;
    size_t m_size = 0;
    std::string m_symbol;
    std::string m_enumType;
    std::vector<EnumValue> m_values;
    std::vector<std::string> m_names;
    std::vector<ProbedVariable> m_variables;
};

} // namespace ks::sim::debug
