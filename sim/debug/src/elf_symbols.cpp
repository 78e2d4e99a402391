// ELF64 symbol tables (little-endian), read without <elf.h> so the reader itself is portable: how
// the state probe and the hot swap find a controller's statics in its module.
#include "ks/sim/debug/state_probe.h"

#include <algorithm>
#include <cctype>
#include <cstring>

#include "read_file.h"

namespace ks::sim::debug {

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
    if (!readWholeFile(path, &data)) {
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
        if (!sym.object || !sym.defined || symbolBaseName(sym.name) != name)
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

} // namespace ks::sim::debug
