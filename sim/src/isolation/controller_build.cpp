// buildController: student .c -> shared object with the system C compiler, tolerant of course-style code.
#include "ks/sim/isolated_run.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <sys/wait.h>
#include <unistd.h>

#include "ks/sim/world.h"
#include "ks/student_flags.h"   // the one student compile rule, shared with deploy (nav/CMakeLists.txt)

namespace fs = std::filesystem;

namespace ks::sim {
namespace {

const char *const kExpectedPrototype =
    "void KobukiNavigationStatechart(const int16_t maxWheelSpeed, const int32_t netDistance, "
    "const int32_t netAngle, const KobukiSensors_t sensors, const accelerometer_t accelAxes, "
    "int16_t * const pRightWheelSpeed, int16_t * const pLeftWheelSpeed, const bool isSimulator)";

bool readText(const fs::path &p, std::string *out)
{
    std::ifstream in(p, std::ios::binary);
    if (!in)
        return false;
    std::ostringstream s;
    s << in.rdbuf();
    *out = s.str();
    return true;
}

bool writeText(const fs::path &p, const std::string &text)
{
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out << text;
    return bool(out);
}

std::string lower(std::string s)
{
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

/** Blanks comments and string/char literals (keeps newlines and columns) so scans see only code. */
std::string codeOnly(const std::string &src)
{
    std::string out = src;
    enum { Code, Line, Block, Str, Chr } st = Code;
    for (size_t i = 0; i < out.size(); ++i) {
        char c = src[i], n = i + 1 < src.size() ? src[i + 1] : '\0';
        switch (st) {
        case Code:
            if (c == '/' && n == '/') { st = Line; out[i] = ' '; }
            else if (c == '/' && n == '*') { st = Block; out[i] = ' '; out[++i] = ' '; }
            else if (c == '"') st = Str;
            else if (c == '\'') st = Chr;
            break;
        case Line:
            if (c == '\n') st = Code; else out[i] = ' ';
            break;
        case Block:
            if (c == '*' && n == '/') { out[i] = ' '; out[++i] = ' '; st = Code; }
            else if (c != '\n') out[i] = ' ';
            break;
        case Str:
        case Chr:
            if (c == '\\') { out[i] = ' '; if (i + 1 < out.size() && n != '\n') out[++i] = ' '; }
            else if ((st == Str && c == '"') || (st == Chr && c == '\'')) st = Code;
            else if (c == '\n') st = Code;
            else out[i] = ' ';
            break;
        }
    }
    return out;
}

void lineColumn(const std::string &text, size_t pos, int *line, int *column)
{
    *line = 1 + int(std::count(text.begin(), text.begin() + long(pos), '\n'));
    size_t nl = text.rfind('\n', pos == 0 ? 0 : pos - 1);
    *column = int(pos - (nl == std::string::npos || pos == 0 ? 0 : nl + 1)) + 1;
    if (pos == 0)
        *column = 1;
}

struct FunctionScan {
    bool defined = false;
    int line = 0, column = 0;
    int parameters = 0;
    std::string misspelledAs;   ///< a definition whose name differs only in case
};

/** Finds a definition `name(...) {` in code-only text; counts its parameters. */
FunctionScan scanDefinition(const std::string &code, const std::string &name)
{
    FunctionScan r;
    const std::string lname = lower(name);
    const std::string lcode = lower(code);
    size_t from = 0;
    while ((from = lcode.find(lname, from)) != std::string::npos) {
        size_t at = from;
        from += lname.size();
        auto isIdent = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
        if ((at > 0 && isIdent(code[at - 1])) || (from < code.size() && isIdent(code[from])))
            continue;
        size_t p = from;
        while (p < code.size() && std::isspace(static_cast<unsigned char>(code[p])))
            ++p;
        if (p >= code.size() || code[p] != '(')
            continue;
        int depth = 0, commas = 0;
        bool any = false;
        size_t q = p;
        for (; q < code.size(); ++q) {
            char c = code[q];
            if (c == '(') ++depth;
            else if (c == ')') { if (--depth == 0) break; }
            else if (c == ',' && depth == 1) ++commas;
            else if (!std::isspace(static_cast<unsigned char>(c)) && depth >= 1) any = true;
        }
        if (q >= code.size())
            continue;
        std::string params = code.substr(p + 1, q - p - 1);
        size_t b = q + 1;
        while (b < code.size() && std::isspace(static_cast<unsigned char>(code[b])))
            ++b;
        if (b >= code.size() || code[b] != '{')
            continue;   // a declaration or a call
        std::string spelled = code.substr(at, name.size());
        if (spelled != name) {
            r.misspelledAs = spelled;
            lineColumn(code, at, &r.line, &r.column);
            continue;
        }
        r.defined = true;
        lineColumn(code, at, &r.line, &r.column);
        std::string trimmed = params;
        trimmed.erase(std::remove_if(trimmed.begin(), trimmed.end(),
                                     [](unsigned char c) { return std::isspace(c); }),
                      trimmed.end());
        r.parameters = (!any || trimmed == "void") ? 0 : commas + 1;
        return r;
    }
    return r;
}

bool definesMain(const std::string &code)
{
    return scanDefinition(code, "main").defined;
}

/** A header found for an include name: where, and whether only a differently cased name matched. */
struct HeaderHit {
    fs::path path;
    bool caseMismatch = false;
};

std::optional<HeaderHit> findHeader(const std::vector<fs::path> &dirs, const std::string &name)
{
    std::error_code ec;
    for (const auto &dir : dirs) {
        if (dir.empty())
            continue;
        if (fs::is_regular_file(dir / name, ec))
            return HeaderHit{dir / name, false};
        if (name.find('/') != std::string::npos)
            continue;
        const std::string want = lower(name);
        for (const auto &e : fs::directory_iterator(dir, ec)) {
            if (lower(e.path().filename().string()) == want)
                return HeaderHit{e.path(), true};
        }
    }
    return std::nullopt;
}

std::string baseName(const std::string &includePath)
{
    size_t cut = includePath.find_last_of("/\\");
    return cut == std::string::npos ? includePath : includePath.substr(cut + 1);
}

bool looksForeign(const std::string &includePath)
{
    // "C:\...", "C:/...", "..\..\x.h", "\\server\share\x.h": written for the student's Windows machine.
    return includePath.find('\\') != std::string::npos ||
           (includePath.size() > 1 && includePath[1] == ':');
}

/**
 * Rewrites the includes of one student file in place (same line count) and records the names
 * it includes. Windows-style paths become the base name; absolute paths that do not exist
 * here become the base name too.
 */
std::string rewriteIncludes(const std::string &text, std::vector<std::string> *names)
{
    static const std::regex inc(R"(^([ \t]*#[ \t]*include[ \t]*)([<"])([^>"]+)([>"])(.*)$)");
    std::istringstream in(text);
    std::ostringstream out;
    std::string line;
    bool first = true;
    while (std::getline(in, line)) {
        if (!first)
            out << '\n';
        first = false;
        std::string body = line;
        bool cr = !body.empty() && body.back() == '\r';
        if (cr)
            body.pop_back();
        std::smatch m;
        if (std::regex_match(body, m, inc)) {
            std::string path = m[3].str();
            std::error_code ec;
            if (looksForeign(path) || (path.size() > 1 && path[0] == '/' && !fs::exists(path, ec)))
                path = baseName(path);
            names->push_back(path);
            body = m[1].str() + m[2].str() + path + m[4].str() + m[5].str();
        }
        out << body << (cr ? "\r" : "");
    }
    if (!text.empty() && text.back() == '\n')
        out << '\n';
    return out.str();
}

std::string quoteForLine(const std::string &path)
{
    std::string out;
    for (char c : path) {
        if (c == '\\' || c == '"')
            out += '\\';
        out += c;
    }
    return out;
}

std::string shellQuote(const std::string &s)
{
    std::string out = "'";
    for (char c : s) {
        if (c == '\'')
            out += "'\\''";
        else
            out += c;
    }
    return out + "'";
}

/** Runs argv (no shell), merging stdout and stderr into *output; returns the exit code or -1. */
int runCapture(const std::vector<std::string> &argv, std::string *output)
{
    std::string cmd;
    for (const auto &a : argv)
        cmd += shellQuote(a) + ' ';
    cmd += "2>&1";
    FILE *p = popen(cmd.c_str(), "r");
    if (!p)
        return -1;
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0)
        output->append(buf, n);
    int st = pclose(p);
    if (st == -1)
        return -1;
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/** Parses gcc/clang/ld diagnostics; maps copies and alias files back to the student's files. */
Diagnostics parseDiagnostics(const std::string &output,
                             const std::vector<std::pair<std::string, std::string>> &pathMap)
{
    Diagnostics out;
    static const std::regex withCol(R"(^(.+?):(\d+):(\d+): (fatal error|error|warning|note): (.*)$)");
    static const std::regex noCol(R"(^(.+?):(\d+): (fatal error|error|warning|note)?:? ?(.*)$)");
    static const std::regex ldUndef(R"(undefined reference to [`'](.+)')");
    std::istringstream in(output);
    std::string line;
    auto mapPath = [&](std::string p) {
        for (const auto &[from, to] : pathMap) {
            if (p == from)
                return to;
        }
        return p;
    };
    auto severityOf = [](const std::string &s) {
        if (s == "warning")
            return Severity::Warning;
        if (s == "note")
            return Severity::Note;
        return Severity::Error;
    };
    while (std::getline(in, line)) {
        std::smatch m;
        if (std::regex_match(line, m, withCol)) {
            Diagnostic d;
            d.severity = severityOf(m[4].str());
            d.file = mapPath(m[1].str());
            d.line = std::stoi(m[2].str());
            d.column = std::stoi(m[3].str());
            d.message = m[5].str();
            out.push_back(d);
        } else if (std::regex_search(line, m, ldUndef)) {
            Diagnostic d;
            std::smatch f;
            if (std::regex_match(line, f, noCol) && f[1].str().find("/ld") == std::string::npos) {
                d.file = mapPath(f[1].str());
                d.line = std::stoi(f[2].str());
            }
            d.message = "undefined reference to '" + m[1].str() + "'";
            d.hint = "this function is not defined in your files, the course headers or the myRIO "
                     "stubs; check its spelling";
            out.push_back(d);
        }
    }
    return out;
}

} // namespace

bool definesController(const std::string &source)
{
    return scanDefinition(codeOnly(source), "KobukiNavigationStatechart").defined;
}

std::string navRuntimeDir()
{
    std::error_code ec;
    auto ok = [&](const fs::path &p) {
        return fs::is_regular_file(p / "include" / "kobukiNavigationStatechart.h", ec);
    };
    if (const char *env = std::getenv("KS_NAV_DIR"); env && *env)
        return env;
    const fs::path res = resourcesDir();
    for (const fs::path &p : {res / "nav", res.parent_path() / "nav"}) {
        if (ok(p))
            return fs::absolute(p, ec).lexically_normal().string();
    }
#ifdef KS_SOURCE_NAV_DIR
    return KS_SOURCE_NAV_DIR;
#else
    return "nav";
#endif
}

void discardBuild(ControllerBuild &build)
{
    if (build.ownsBuildDir && !build.buildDir.empty()) {
        std::error_code ec;
        fs::remove_all(build.buildDir, ec);
        build.buildDir.clear();
        build.ownsBuildDir = false;
    }
}

ControllerBuild buildController(const std::string &source, const BuildOptions &options)
{
    const auto t0 = std::chrono::steady_clock::now();
    ControllerBuild b;
    b.sourcePath = source;
    std::error_code ec;
    auto fail = [&](Diagnostic d) {
        b.diagnostics.push_back(std::move(d));
        b.ok = false;
        b.compileTime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return b;
    };

    const fs::path src(source);
    if (!fs::is_regular_file(src, ec))
        return fail({Severity::Error, source, 0, 0, "", "controller file not found",
                     "give the path of your kobukiNavigationStatechart.c"});
    std::string mainText;
    if (!readText(src, &mainText))
        return fail({Severity::Error, source, 0, 0, "", "cannot read the controller file", ""});

    // The controller function: present, spelled right, 8 parameters.
    const FunctionScan fn = scanDefinition(codeOnly(mainText), "KobukiNavigationStatechart");
    if (!fn.defined) {
        if (!fn.misspelledAs.empty())
            return fail({Severity::Error, source, fn.line, fn.column, "",
                         "the controller function is spelled '" + fn.misspelledAs +
                             "'; the simulator calls 'KobukiNavigationStatechart'",
                         "rename it to KobukiNavigationStatechart (lower-case 'c' in 'chart')"});
        return fail({Severity::Error, source, 0, 0, "",
                     "no definition of KobukiNavigationStatechart found in this file",
                     std::string("define ") + kExpectedPrototype});
    }
    if (fn.parameters == 7)
        return fail({Severity::Error, source, fn.line, fn.column, "",
                     "KobukiNavigationStatechart has the older 7-parameter prototype (without "
                     "maxWheelSpeed); Kobuki Studio calls the 8-parameter one",
                     std::string("change it to ") + kExpectedPrototype});
    if (fn.parameters != 8)
        return fail({Severity::Error, source, fn.line, fn.column, "",
                     "KobukiNavigationStatechart has " + std::to_string(fn.parameters) +
                         " parameters; the course prototype has 8",
                     std::string("use ") + kExpectedPrototype});

    // Build folder.
    fs::path dir;
    if (!options.buildDir.empty()) {
        dir = options.buildDir;
        fs::create_directories(dir, ec);
    } else {
        std::string tmpl = (fs::temp_directory_path(ec) / "ks-build-XXXXXX").string();
        if (!mkdtemp(tmpl.data()))
            return fail({Severity::Error, source, 0, 0, "", "cannot create a temporary build folder", ""});
        dir = tmpl;
        b.ownsBuildDir = true;
    }
    b.buildDir = dir.string();
    const fs::path copies = dir / "src", aliases = dir / "alias";
    fs::remove_all(copies, ec);
    fs::remove_all(aliases, ec);
    fs::create_directories(copies, ec);
    fs::create_directories(aliases, ec);

    const fs::path navDir = options.navDir.empty() ? fs::path(navRuntimeDir()) : fs::path(options.navDir);
    const fs::path navInclude = navDir / "include";
    // HOOK(nav/compat): the nav module provides myRIO stub headers (MyRio.h, ...) in nav/compat and
    // their stub implementations as .c files in nav/compat (or nav/compat/src); both are used
    // when present, so NiFpga_* calls compile and link in the simulator.
    const fs::path compat = navDir / "compat";
    const fs::path studentDir = src.parent_path().empty() ? fs::path(".") : src.parent_path();

    // Copy the student's folder (.c and .h) with rewritten includes and #line back to the originals.
    std::vector<std::pair<std::string, std::string>> pathMap;
    std::vector<std::string> includeNames;
    std::vector<fs::path> compileUnits;
    auto displayPath = [&](const fs::path &p) {
        return p == src ? source : (studentDir / p.filename()).string();
    };
    std::vector<fs::path> studentFiles;
    bool usesMyRio = false;   // compile the stubs only for files that use the myRIO library
    for (const auto &e : fs::directory_iterator(studentDir, ec)) {
        std::string ext = lower(e.path().extension().string());
        if (e.is_regular_file(ec) && (ext == ".c" || ext == ".h") && !fs::equivalent(e.path(), src, ec))
            studentFiles.push_back(e.path());
    }
    std::sort(studentFiles.begin(), studentFiles.end());
    studentFiles.insert(studentFiles.begin(), src);
    for (const auto &f : studentFiles) {
        std::string text;
        if (f == src)
            text = mainText;
        else if (!readText(f, &text))
            continue;
        const bool isC = lower(f.extension().string()) == ".c";
        if (isC && f != src) {
            // Other controllers (or programs) in the folder are not part of this one.
            const std::string code = codeOnly(text);
            if (scanDefinition(code, "KobukiNavigationStatechart").defined || definesMain(code))
                continue;
        }
        if (!usesMyRio) {
            const std::string code = codeOnly(text);
            usesMyRio = code.find("NiFpga") != std::string::npos || code.find("MyRio") != std::string::npos;
        }
        const std::string shown = displayPath(f);
        std::string out = "#line 1 \"" + quoteForLine(shown) + "\"\n" + rewriteIncludes(text, &includeNames);
        fs::path copy = copies / (isC ? "u" + std::to_string(compileUnits.size()) + "_" : "") ;
        copy += f.filename();
        if (!writeText(copy, out))
            return fail({Severity::Error, shown, 0, 0, "", "cannot write the build copy " + copy.string(), ""});
        pathMap.emplace_back(copy.string(), shown);
        if (isC) {
            compileUnits.push_back(copy);
            b.sources.push_back(shown);
        }
    }

    // Case-insensitive headers: an alias with the spelling the student used.
    const std::vector<fs::path> lookup = {studentDir, navInclude, compat};
    std::sort(includeNames.begin(), includeNames.end());
    includeNames.erase(std::unique(includeNames.begin(), includeNames.end()), includeNames.end());
    for (const auto &name : includeNames) {
        auto hit = findHeader(lookup, name);
        if (!hit || !hit->caseMismatch)
            continue;
        fs::path alias = aliases / name;
        fs::path real = fs::absolute(hit->path, ec);
        if (hit->path.parent_path() == studentDir)
            real = copies / hit->path.filename();   // the rewritten copy
        writeText(alias, "#include \"" + quoteForLine(real.string()) + "\"\n");
        pathMap.emplace_back(alias.string(), hit->path.string());
    }

    // myRIO stubs (see HOOK above); skipped when unused, which halves the compile time.
    for (const fs::path &d : {compat, compat / "src"}) {
        if (!usesMyRio)
            break;
        for (const auto &e : fs::directory_iterator(d, ec)) {
            if (lower(e.path().extension().string()) == ".c")
                compileUnits.push_back(e.path());
        }
    }

    std::string compiler = options.compiler;
    if (compiler.empty()) {
        const char *env = std::getenv("KS_CC");
        compiler = env && *env ? env : "cc";
    }
    b.modulePath = (dir / "controller.so").string();
    fs::remove(b.modulePath, ec);
    std::vector<std::string> argv = {compiler};
    {
        std::istringstream rule(KS_STUDENT_C_FLAGS);
        for (std::string flag; rule >> flag;)
            argv.push_back(flag);
    }
    // printf without <stdio.h> (course files do it) and a loadable, debuggable module.
    argv.insert(argv.end(), {"-include", "stdio.h", "-O1", "-g", "-fPIC", "-shared",
                             "-fno-diagnostics-color", "-I", copies.string(), "-I", aliases.string(),
                             "-I", studentDir.string(), "-I", navInclude.string()});
    if (fs::is_directory(compat, ec)) {
        argv.push_back("-I");
        argv.push_back(compat.string());
    }
    argv.insert(argv.end(), options.extraFlags.begin(), options.extraFlags.end());
    for (const auto &u : compileUnits)
        argv.push_back(u.string());
    argv.insert(argv.end(), {"-o", b.modulePath, "-Wl,--no-undefined", "-lm"});
    for (const auto &a : argv)
        b.commandLine += (b.commandLine.empty() ? "" : " ") + a;

    const int rc = runCapture(argv, &b.compilerOutput);
    b.diagnostics = parseDiagnostics(b.compilerOutput, pathMap);
    b.ok = rc == 0 && fs::is_regular_file(b.modulePath, ec);
    if (!b.ok) {
        bool anyError = std::any_of(b.diagnostics.begin(), b.diagnostics.end(),
                                    [](const Diagnostic &d) { return d.severity == Severity::Error; });
        if (!anyError) {
            std::string msg = rc == 127 || rc == -1
                                  ? "the C compiler '" + compiler + "' could not be run"
                                  : "the C compiler failed: " + b.compilerOutput;
            b.diagnostics.push_back({Severity::Error, source, 0, 0, "", msg,
                                     "install gcc or set KS_CC to your C compiler"});
        }
    }
    b.compileTime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return b;
}

} // namespace ks::sim
