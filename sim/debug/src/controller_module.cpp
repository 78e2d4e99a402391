// A fresh private copy of a controller module (dlopen), its load base, and the hot swap's carrying of
// statics from one module to the next. Linux only; elsewhere load() says why it cannot.
#include "ks/sim/debug/state_probe.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <map>

#if defined(__linux__)
#include <dlfcn.h>
#include <link.h>
#include <unistd.h>
#endif

namespace ks::sim::debug {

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

} // namespace ks::sim::debug
