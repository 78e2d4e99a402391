// The one parser of gcc/clang/ld output (simulator module, robot program, compile check).
#include "ks/student_build/compiler_output.h"

#include <fstream>
#include <regex>
#include <sstream>

namespace ks::student_build {
namespace {

Severity severityOf(const std::string &word)
{
    if (word.find("error") != std::string::npos)
        return Severity::Error;
    if (word == "warning")
        return Severity::Warning;
    return Severity::Note;
}

std::string baseName(const std::string &p)
{
    const size_t slash = p.find_last_of("/\\");
    return slash == std::string::npos ? p : p.substr(slash + 1);
}

bool isIdent(char c)
{
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
}

/** Line of the first use of `symbol(` in a source file, 0 when not found (for linker errors). */
int findSymbolLine(const std::string &file, const std::string &symbol)
{
    std::ifstream in(file, std::ios::binary);
    std::string text;
    for (int n = 1; std::getline(in, text); ++n) {
        size_t at = 0;
        while ((at = text.find(symbol, at)) != std::string::npos) {
            const size_t end = at + symbol.size();
            const bool startOk = at == 0 || !isIdent(text[at - 1]);
            size_t p = end;
            while (p < text.size() && (text[p] == ' ' || text[p] == '\t'))
                ++p;
            if (startOk && p < text.size() && text[p] == '(' && (end >= text.size() || !isIdent(text[end])))
                return n;
            at = end;
        }
    }
    return 0;
}

} // namespace

Diagnostics parseCompilerOutput(const std::string &output, const PathMap &pathMap,
                                const std::vector<std::string> &sources)
{
    static const std::regex withColumn(R"(^(.+?):(\d+):(\d+): (fatal error|error|warning|note): (.*)$)");
    static const std::regex withLine(R"(^(.+?):(\d+): (fatal error|error|warning|note): (.*)$)");
    static const std::regex linkerRef(
        R"(^(?:(.+?):)?(?:(\d+)|\([^)]*\)): (undefined reference to [`']([^']+)'|multiple definition of [`']([^']+)'.*)$)");
    static const std::regex toolError(
        R"(^(?:\S*/)?(?:ld|collect2|[\w.-]*gcc|[\w.-]*cc|clang)(?:\.exe)?: (?:(fatal error|error|warning): )?(.*)$)");
    auto mapPath = [&](const std::string &p) {
        for (const auto &[from, to] : pathMap) {
            if (p == from)
                return to;
        }
        if (p.find('/') == std::string::npos) {
            for (const auto &[from, to] : pathMap) {
                if (baseName(from) == p)
                    return to;
            }
            for (const auto &s : sources) {
                if (baseName(s) == p)
                    return s;
            }
        }
        return p;
    };
    Diagnostics out;
    bool sawLocated = false;
    std::istringstream in(output);
    std::string line;
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r')
            line.pop_back();
        std::smatch m;
        if (std::regex_match(line, m, withColumn)) {
            Diagnostic d;
            d.severity = severityOf(m[4].str());
            d.file = mapPath(m[1].str());
            d.line = std::stoi(m[2].str());
            d.column = std::stoi(m[3].str());
            d.message = m[5].str();
            out.push_back(d);
            sawLocated = true;
        } else if (std::regex_match(line, m, withLine)) {
            Diagnostic d;
            d.severity = severityOf(m[3].str());
            d.file = mapPath(m[1].str());
            d.line = std::stoi(m[2].str());
            d.message = m[4].str();
            out.push_back(d);
            sawLocated = true;
        } else if (std::regex_match(line, m, linkerRef)) {
            Diagnostic d;
            d.file = m[1].str();
            d.line = m[2].matched ? std::stoi(m[2].str()) : 0;
            const bool undefined = m[4].matched;
            const std::string symbol = undefined ? m[4].str() : m[5].str();
            if (const size_t cut = d.file.rfind(": "); cut != std::string::npos)
                d.file = d.file.substr(cut + 2);   // "/usr/bin/ld: ctl.c"
            if (d.file.size() > 2 && d.file.compare(d.file.size() - 2, 2, ".o") == 0)
                d.file.clear();   // an object file or the linker itself: no location to click
            d.file = d.file.empty() ? std::string() : mapPath(d.file);
            if (d.line == 0 && !d.file.empty())
                d.line = findSymbolLine(d.file, symbol);
            if (undefined) {
                d.message = "undefined reference to '" + symbol + "'";
                d.hint = symbol == "main"
                             ? "the robot runtime's nav/port/myrio sources are missing: set "
                               "KS_NAV_DIR to a complete nav folder"
                             : "this function is not defined in your files, the course headers or "
                               "the myRIO stubs; check its spelling";
            } else {
                d.message = "multiple definition of '" + symbol + "'";
                d.hint = "two of the compiled files define it; keep one definition";
            }
            out.push_back(d);
            sawLocated = true;
        } else if (std::regex_match(line, m, toolError)) {
            const std::string text = m[2].str();
            if (text.find(": in function") != std::string::npos || text.rfind("warning: ", 0) == 0)
                continue;
            if (text.find("ld returned") != std::string::npos && sawLocated)
                continue;   // the summary line of errors already listed
            Diagnostic d;
            d.severity = m[1].matched ? severityOf(m[1].str()) : Severity::Error;
            d.message = text;
            out.push_back(d);
        }
    }
    return out;
}

} // namespace ks::student_build
