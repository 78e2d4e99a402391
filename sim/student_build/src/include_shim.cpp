// The shim: build copies with #line, include mapping, aliases and the parameter adapter.
//
// Sections: helpers · header lookup · include rewriting · the adapter · prepareSubmission
#include "ks/student_build/include_shim.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <set>
#include <sstream>

#include "ks/student_build/confine.h"
#include "ks/student_build/flags.h"

namespace fs = std::filesystem;

namespace ks::student_build {
namespace {

// ---- helpers ------------------------------------------------------------------------------------

std::string lower(std::string s)
{
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

bool writeFile(const fs::path &p, const std::string &text)
{
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out << text;
    return bool(out);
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

std::string baseName(const std::string &includePath)
{
    const size_t cut = includePath.find_last_of("/\\");
    return cut == std::string::npos ? includePath : includePath.substr(cut + 1);
}

bool looksForeign(const std::string &includePath)
{
    // "C:\...", "C:/...", "..\..\x.h", "\\server\share\x.h": written for the student's Windows machine.
    return includePath.find('\\') != std::string::npos ||
           (includePath.size() > 1 && includePath[1] == ':');
}

// ---- header lookup ------------------------------------------------------------------------------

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
            if (lower(e.path().filename().string()) == want && e.is_regular_file(ec))
                return HeaderHit{e.path(), true};
        }
    }
    return std::nullopt;
}

/** The C library's headers: `<Math.h>` written on Windows means <math.h>. */
bool isStandardHeader(const std::string &lowerName)
{
    static const std::set<std::string> names = {
        "assert.h", "complex.h", "ctype.h",  "errno.h",   "fenv.h",    "float.h",   "inttypes.h",
        "iso646.h", "limits.h",  "locale.h", "math.h",    "setjmp.h",  "signal.h",  "stdarg.h",
        "stdbool.h", "stddef.h", "stdint.h", "stdio.h",   "stdlib.h",  "string.h",  "tgmath.h",
        "time.h",   "wchar.h",   "wctype.h", "stdalign.h", "stdnoreturn.h", "unistd.h", "memory.h"};
    return names.count(lowerName) > 0;
}

// ---- include rewriting --------------------------------------------------------------------------

/**
 * Where a student's includes may lead: its own folder, the course runtime, NI's library and the
 * system's headers (all canonical). The compiler is confined to the same (confine.h); this check
 * gives the clear message, and is the only defence on a kernel without Landlock.
 */
struct IncludeFence {
    fs::path folder;                 ///< the submission folder, canonical
    std::vector<fs::path> allowed;   ///< folder, nav, NI, /usr (canonical)
    bool landlock = true;            ///< the compiler is confined: computed includes may stay
};

bool beneath(const fs::path &p, const fs::path &dir)
{
    auto d = dir.begin();
    for (auto i = p.begin(); d != dir.end(); ++i, ++d) {
        if (i == p.end() || *i != *d)
            return d != dir.end() && d->empty() && std::next(d) == dir.end();   // "dir/" trailing
    }
    return true;
}

bool allowedPath(const fs::path &p, const IncludeFence &fence)
{
    std::error_code ec;
    const fs::path real = fs::weakly_canonical(p, ec);
    if (ec)
        return false;
    for (const auto &a : fence.allowed) {
        if (beneath(real, a))
            return true;
    }
    return false;
}

/**
 * Why an include must not be compiled (empty when it may): an absolute path or a `../` path
 * that leaves the submission folder, or a name that leads outside through a link.
 */
std::string refusal(const std::string &path, const IncludeFence &fence)
{
    std::error_code ec;
    if (path[0] == '/')
        return allowedPath(path, fence) ? std::string() : "reads a file outside the submission folder";
    const fs::path lexical = (fence.folder / path).lexically_normal();
    if (!beneath(lexical, fence.folder))
        return "reads a file outside the submission folder (a ../ path)";
    if (fs::exists(fence.folder / path, ec) && !allowedPath(fence.folder / path, fence))
        return "reads a file outside the submission folder (through a link)";
    return {};
}

Diagnostic refused(const std::string &file, int line, int column, const std::string &what)
{
    Diagnostic d;
    d.file = file;
    d.line = line;
    d.column = column;
    d.message = what;
    d.hint = "a submission may include only the files of its own folder, the course headers and the C "
             "library: copy the header next to the controller and include it by its name";
    return d;
}

/**
 * Rewrites the includes of one student file in place (same line count) and records the names
 * it includes. Windows-style paths become the base name; absolute paths that do not exist
 * here become the base name too. Includes that lead outside the fence are blanked and reported
 * in `refusedIncludes` (file:line), as are assembler .incbin/.include strings.
 */
std::string rewriteIncludes(const std::string &text, std::vector<std::string> *names, const std::string &file,
                            const IncludeFence &fence, Diagnostics *refusedIncludes)
{
    static const std::regex inc(R"(^([ \t]*#[ \t]*(?:include|include_next|import)[ \t]*)([<"])([^>"]+)([>"])(.*)$)");
    static const std::regex directive(R"(^[ \t]*#[ \t]*(include|include_next|import)\b.*)");
    static const std::regex assembler(R"(\.[ \t]*(incbin|include)\b)", std::regex::icase);
    const std::string code = codeOnly(text);
    std::istringstream in(text);
    std::ostringstream out;
    std::string line;
    bool first = true;
    int lineNo = 0;
    size_t offset = 0;
    std::string spliced;   // a directive continued with a backslash, joined
    while (std::getline(in, line)) {
        ++lineNo;
        const size_t lineOffset = offset;
        offset += line.size() + 1;
        if (!first)
            out << '\n';
        first = false;
        std::string body = line;
        const bool cr = !body.empty() && body.back() == '\r';
        if (cr)
            body.pop_back();
        auto refuse = [&](int column, const std::string &what) {
            refusedIncludes->push_back(refused(file, lineNo, column, what));
            body.clear();
        };
        const bool continued = !body.empty() && body.back() == '\\';
        const std::string joined = spliced + (continued ? body.substr(0, body.size() - 1) : body);
        const bool wasSpliced = !spliced.empty();
        spliced = continued ? joined : std::string();
        std::smatch m;
        if ((continued || wasSpliced) && std::regex_match(joined, directive))
            refuse(1, "an #include split over lines with a backslash cannot be checked: write it on one line");
        else if (std::regex_match(body, m, inc)) {
            std::string path = m[3].str();
            std::error_code ec;
            if (looksForeign(path) || (path.size() > 1 && path[0] == '/' && !fs::exists(path, ec)))
                path = baseName(path);
            if (const std::string why = refusal(path, fence); !why.empty()) {
                refuse(int(m[1].length()) + 1, "#include " + m[2].str() + path + m[4].str() + " " + why);
            } else {
                names->push_back(path);
                body = m[1].str() + m[2].str() + path + m[4].str() + m[5].str();
            }
        } else if (!fence.landlock && std::regex_match(body, m, directive)) {
            refuse(1, "a computed #" + m[1].str() + " (a macro name) cannot be checked on this system "
                      "(the kernel has no Landlock): write the file name in quotes");
        }
        // Inline assembler that reads a file (`.incbin "x"`, `.include "x"`): in a string, never code.
        for (std::sregex_iterator a(line.begin(), line.end(), assembler), e; a != e && !body.empty(); ++a) {
            const size_t at = lineOffset + size_t(a->position());
            if (at < code.size() && code[at] != text[at])
                refuse(int(a->position()) + 1, "the assembler directive '." + (*a)[1].str() +
                                                    "' reads a file; it is not allowed in a submission");
        }
        out << body << (cr ? "\r" : "");
    }
    if (!text.empty() && text.back() == '\n')
        out << '\n';
    return out.str();
}

// ---- the adapter --------------------------------------------------------------------------------

/** A course parameter: name, type as the header spells it, canonical type, pointer. */
struct CourseParam {
    const char *name;
    const char *type;
    const char *canonical;   ///< integer types: the C type; structs: the typedef name
    bool pointer;
    bool isStruct;
};

const std::array<CourseParam, 8> kCourse = {{
    {"maxWheelSpeed", "const int16_t", "short", false, false},
    {"netDistance", "const int32_t", "int", false, false},
    {"netAngle", "const int32_t", "int", false, false},
    {"sensors", "const KobukiSensors_t", "KobukiSensors_t", false, true},
    {"accelAxes", "const accelerometer_t", "accelerometer_t", false, true},
    {"pRightWheelSpeed", "int16_t * const", "short", true, false},
    {"pLeftWheelSpeed", "int16_t * const", "short", true, false},
    {"isSimulator", "const bool", "_Bool", false, false},
}};

/** Which course argument each parameter of the older 7-parameter prototype takes. */
const std::array<int, 7> kSevenParameterOrder = {1, 2, 3, 4, 7, 5, 6};

/**
 * The C type an integer type text stands for ("const int16_t" -> "short", "unsigned" ->
 * "unsigned int", "short int" -> "short"); empty for anything else (structs, user typedefs).
 */
std::string canonicalInteger(const std::string &typeText)
{
    std::vector<std::string> words;
    std::string w;
    for (char c : typeText + " ") {
        if (std::isalnum(static_cast<unsigned char>(c)) || c == '_') {
            w += c;
        } else if (!w.empty()) {
            if (w != "const" && w != "volatile" && w != "restrict" && w != "register")
                words.push_back(w);
            w.clear();
        }
    }
    if (words.size() == 1) {
        static const std::pair<const char *, const char *> fixed[] = {
            {"int8_t", "signed char"}, {"uint8_t", "unsigned char"}, {"int16_t", "short"},
            {"uint16_t", "unsigned short"}, {"int32_t", "int"}, {"uint32_t", "unsigned int"},
            {"int64_t", "int64_t"}, {"uint64_t", "uint64_t"}, {"bool", "_Bool"}, {"_Bool", "_Bool"}};
        for (const auto &[from, to] : fixed) {
            if (words[0] == from)
                return to;
        }
    }
    int longs = 0;
    bool isUnsigned = false, isSigned = false, isShort = false, isChar = false, any = false;
    for (const auto &x : words) {
        if (x == "long") ++longs;
        else if (x == "unsigned") isUnsigned = true;
        else if (x == "signed") isSigned = true;
        else if (x == "short") isShort = true;
        else if (x == "char") isChar = true;
        else if (x != "int") return {};
        any = true;
    }
    if (!any)
        return {};
    const std::string u = isUnsigned ? "unsigned " : "";
    if (isChar)
        return isUnsigned ? "unsigned char" : isSigned ? "signed char" : "char";
    if (isShort)
        return u + "short";
    if (longs == 1)
        return u + "long";
    if (longs >= 2)
        return u + "long long";
    return u + "int";
}

/** The pointee's text of a pointer parameter type: "short * const" -> "short". */
std::string pointeeText(const std::string &type)
{
    const size_t star = type.find('*');
    std::string t = type.substr(0, star);
    while (!t.empty() && t.back() == ' ')
        t.pop_back();
    return t;
}

struct AdapterPlan {
    std::vector<int> courseIndex;        ///< per student parameter: the course argument it takes
    std::vector<std::string> declared;   ///< per student parameter: its type in the adapter
    Diagnostics notes;
};

/**
 * Decides whether a definition needs the adapter: the 7-parameter prototype, or 8 parameters of
 * which some integer type differs from the course's. Empty when it is not needed or not possible
 * (then the compiler judges the definition as written).
 */
std::optional<AdapterPlan> planAdapter(const ControllerDefinition &def, const std::string &file)
{
    const size_t n = def.parameters.size();
    if (n != 8 && n != 7)
        return std::nullopt;
    AdapterPlan plan;
    bool mismatch = n == 7;
    for (size_t i = 0; i < n; ++i) {
        const Parameter &p = def.parameters[i];
        const int c = n == 8 ? int(i) : kSevenParameterOrder[i];
        const CourseParam &course = kCourse[size_t(c)];
        if (p.pointer != course.pointer)
            return std::nullopt;   // not a width/signedness difference: the compiler explains it
        const std::string canon = canonicalInteger(p.pointer ? pointeeText(p.type) : p.type);
        if (course.isStruct && !canon.empty())
            return std::nullopt;
        std::string declared;
        if (course.isStruct || canon.empty()) {
            declared = course.type;   // same type as the course's (a struct, or a typedef we trust)
        } else {
            declared = canon + (p.pointer ? " *" : "");
            if (canon != course.canonical) {
                mismatch = true;
                if (n == 8) {
                    Diagnostic d;
                    d.severity = Severity::Warning;
                    d.file = file;
                    d.line = p.line;
                    d.column = p.column;
                    d.message = "parameter " + std::to_string(i + 1) + " of " + kControllerFunction +
                                " is '" + p.type + "' here but '" + course.type +
                                "' in the course header (MSVC warns C4028: formal parameter " +
                                std::to_string(i + 1) + " different from declaration)";
                    d.hint = "Kobuki Studio calls your function through an adapter that converts "
                             "the values; write '" + std::string(course.type) + "' to match the header";
                    plan.notes.push_back(d);
                }
            }
        }
        plan.courseIndex.push_back(c);
        plan.declared.push_back(declared);
    }
    if (!mismatch)
        return std::nullopt;
    if (n == 7) {
        Diagnostic d;
        d.severity = Severity::Note;
        d.file = file;
        d.line = def.line;
        d.column = def.column;
        d.message = std::string(kControllerFunction) +
                    " has the older 7-parameter prototype (without maxWheelSpeed, isSimulator before "
                    "the outputs); Kobuki Studio calls it through an adapter";
        d.hint = std::string("the course's current prototype is ") + kCoursePrototype;
        plan.notes.push_back(d);
    }
    return plan;
}

std::string adapterSource(const AdapterPlan &plan, const std::string &studentFile)
{
    std::ostringstream s;
    s << "/* Generated by Kobuki Studio: calls " << studentFile << "'s controller, whose\n"
      << "   parameters differ from the course header's, with converted values. */\n"
      << "#include <KobukiSensorType.h>\n"
      << "#define KS_ADAPTER_STR2(x) #x\n#define KS_ADAPTER_STR(x) KS_ADAPTER_STR2(x)\n"
      << "void " << kRenamedController << "(";
    for (size_t i = 0; i < plan.declared.size(); ++i)
        s << (i ? ", " : "") << plan.declared[i];
    s << ");\n";
    std::ostringstream params;
    for (size_t c = 0; c < kCourse.size(); ++c)
        params << (c ? ", " : "") << kCourse[c].type << ' ' << kCourse[c].name;
    // An assembler name: a header of the student's may declare the function with its own types.
    s << "void ks_course_entry(" << params.str() << ")\n    __asm__(KS_ADAPTER_STR(__USER_LABEL_PREFIX__) \""
      << kControllerFunction << "\");\n";
    s << "void ks_course_entry(" << params.str() << ")\n{\n";
    for (size_t i = 0; i < plan.declared.size(); ++i) {
        const CourseParam &c = kCourse[size_t(plan.courseIndex[i])];
        if (c.pointer) {
            const std::string t = pointeeText(plan.declared[i]);
            s << "    " << t << " ks_out" << i << " = (" << t << ")*" << c.name << ";\n";
        }
    }
    s << "    " << kRenamedController << "(";
    for (size_t i = 0; i < plan.declared.size(); ++i) {
        const CourseParam &c = kCourse[size_t(plan.courseIndex[i])];
        s << (i ? ", " : "") << (c.pointer ? "&ks_out" + std::to_string(i) : std::string(c.name));
    }
    s << ");\n";
    for (size_t i = 0; i < plan.declared.size(); ++i) {
        const CourseParam &c = kCourse[size_t(plan.courseIndex[i])];
        if (c.pointer)
            s << "    *" << c.name << " = (int16_t)ks_out" << i << ";\n";
    }
    for (const auto &c : kCourse) {
        bool used = false;
        for (int k : plan.courseIndex)
            used = used || kCourse[size_t(k)].name == c.name;
        if (!used)
            s << "    (void)" << c.name << ";\n";
    }
    s << "}\n";
    return s.str();
}

Diagnostic error(const std::string &file, int line, int column, std::string message, std::string hint = {})
{
    Diagnostic d;
    d.file = file;
    d.line = line;
    d.column = column;
    d.message = std::move(message);
    d.hint = std::move(hint);
    return d;
}

} // namespace

// ---- prepareSubmission --------------------------------------------------------------------------

PreparedSubmission prepareSubmission(const Submission &submission, const ShimOptions &options)
{
    PreparedSubmission r;
    const std::string &controller = submission.controller;
    std::error_code ec;
    const fs::path navDir = options.navDir.empty() ? fs::path(navRuntimeDir()) : fs::path(options.navDir);
    IncludeFence fence;
    fence.folder = fs::weakly_canonical(fs::absolute(submission.folder, ec), ec);
    fence.allowed = {fence.folder, fs::weakly_canonical(navDir, ec), fs::path("/usr")};
    if (!options.niLibraryDir.empty())
        fence.allowed.push_back(fs::weakly_canonical(options.niLibraryDir, ec));
    fence.landlock = compilerConfinementAvailable();
    // Every file is read here, outside the compiler's confinement: a link that leads out of the
    // folder (to /etc/shadow, /proc/self/environ) or a name that would break the #line is refused.
    {
        std::vector<std::string> all = submission.cFiles;
        all.insert(all.end(), submission.headers.begin(), submission.headers.end());
        if (all.empty() || all.front() != controller)
            all.insert(all.begin(), controller);
        for (const auto &f : all) {
            const std::string name = fs::path(f).filename().string();
            const bool control = std::any_of(name.begin(), name.end(), [](char c) { return (unsigned char)c < 0x20; });
            if (control) {
                r.diagnostics.push_back(error(f, 0, 0, "the file name contains a control character (a line break?)",
                                              "rename the file"));
                return r;
            }
            if (!beneath(fs::weakly_canonical(fs::absolute(f, ec), ec), fence.folder)) {
                r.diagnostics.push_back(error(f, 0, 0, "the file is a link to a file outside the submission folder; "
                                              "a submission is built from its own files only",
                                              "replace the link by a copy of the file"));
                return r;
            }
        }
    }
    std::string mainText;
    if (!readFile(controller, &mainText)) {
        r.diagnostics.push_back(error(controller, 0, 0, "cannot read the controller file"));
        return r;
    }
    const ControllerDefinition def = findControllerDefinition(mainText);
    Diagnostics problem;   // what stops the build; the shim is written anyway
    std::optional<AdapterPlan> plan;
    const size_t nParams = def.parameters.size();
    if (!def.defined) {
        r.controllerMissing = def.misspelledAs.empty();
        if (!def.misspelledAs.empty())
            problem.push_back(error(controller, def.line, def.column,
                                    "the controller function is spelled '" + def.misspelledAs +
                                        "'; the simulator and the robot call '" + kControllerFunction + "'",
                                    "rename it to KobukiNavigationStatechart (lower-case 'c' in 'chart')"));
        else
            problem.push_back(error(controller, 0, 0,
                                    "no definition of KobukiNavigationStatechart found in this file",
                                    std::string("define ") + kCoursePrototype));
    } else if (nParams != 8 && nParams != 7) {
        problem.push_back(error(controller, def.line, def.column,
                                "KobukiNavigationStatechart has " + std::to_string(nParams) +
                                    " parameters; the course prototype has 8",
                                std::string("use ") + kCoursePrototype));
    } else {
        plan = planAdapter(def, controller);
        if (nParams == 7 && !plan)
            problem.push_back(error(controller, def.line, def.column,
                                    "KobukiNavigationStatechart has 7 parameters but not in the order "
                                    "of the older prototype (outputs last)",
                                    std::string("use ") + kCoursePrototype));
    }
    if (!problem.empty())
        plan.reset();
    Diagnostics refusedIncludes;   // includes that lead out of the folder: nothing is compiled

    const fs::path dir(options.buildDir);
    const fs::path copies = dir / "src", aliases = dir / "alias";
    fs::remove_all(copies, ec);
    fs::remove_all(aliases, ec);
    fs::create_directories(copies, ec);
    fs::create_directories(aliases, ec);
    const fs::path navInclude = navDir / "include";
    const fs::path compat = navDir / "compat";
    const fs::path ni = options.niLibraryDir;
    const fs::path studentDir(submission.folder);

    // Copies of every file, includes rewritten, #line back to the originals.
    std::vector<std::string> includeNames = {"kobukiNavigationStatechart.h", "KobukiSensorType.h"};
    std::vector<std::string> files = submission.cFiles;
    files.insert(files.end(), submission.headers.begin(), submission.headers.end());
    std::optional<fs::path> sensorTypesHeader;   // a student header that typedefs KobukiSensors_t
    static const std::regex definesSensors(R"(\}\s*KobukiSensors_t\s*;)");
    for (size_t i = 0; i < files.size(); ++i) {
        const std::string &f = files[i];
        std::string text;
        if (i == 0)
            text = mainText;
        else if (!readFile(f, &text))
            continue;
        const bool isC = i < submission.cFiles.size();
        if (!r.usesMyRio)
            r.usesMyRio = usesMyRioLibrary(text);
        if (!isC && !sensorTypesHeader && std::regex_search(codeOnly(text), definesSensors))
            sensorTypesHeader = fs::path(f);
        if (i == 0 && plan)
            text.replace(def.nameOffset, std::string(kControllerFunction).size(), kRenamedController);
        const std::string out = "#line 1 \"" + quoteForLine(f) + "\"\n" + rewriteIncludes(text, &includeNames, f, fence, &refusedIncludes);
        fs::path copy = copies / (isC ? "u" + std::to_string(r.units.size()) + "_" : "");
        copy += fs::path(f).filename();
        if (!writeFile(copy, out)) {
            r.diagnostics.push_back(error(f, 0, 0, "cannot write the build copy " + copy.string()));
            return r;
        }
        r.pathMap.emplace_back(copy.string(), f);
        if (isC) {
            r.units.push_back(copy.string());
            r.sources.push_back(f);
        }
    }

    // Aliases: the spelling a file used -> the real header (the student's copy when it is theirs).
    const std::vector<fs::path> lookup = {studentDir, navInclude, ni, compat};
    std::sort(includeNames.begin(), includeNames.end());
    includeNames.erase(std::unique(includeNames.begin(), includeNames.end()), includeNames.end());
    auto writeAlias = [&](const std::string &name, const std::string &includeLine, const std::string &shown) {
        const fs::path alias = aliases / name;
        fs::create_directories(alias.parent_path(), ec);
        writeFile(alias, includeLine + "\n");
        r.pathMap.emplace_back(alias.string(), shown);
    };
    for (const auto &name : includeNames) {
        auto hit = findHeader(lookup, name);
        if (hit && hit->caseMismatch) {
            fs::path real = fs::absolute(hit->path, ec);
            if (hit->path.parent_path() == studentDir)
                real = copies / hit->path.filename();   // the rewritten copy
            writeAlias(name, "#include \"" + quoteForLine(real.string()) + "\"", hit->path.string());
        } else if (!hit && isStandardHeader(lower(name)) && lower(name) != name) {
            writeAlias(name, "#include <" + lower(name) + ">", name);
        }
    }
    // The student's own copy of the sensor types (another name, another include guard) replaces
    // the course's KobukiSensorType.h everywhere, so the types are defined once.
    if (sensorTypesHeader && !findHeader({studentDir}, "KobukiSensorType.h")) {
        writeAlias("KobukiSensorType.h",
                   "#include \"" + quoteForLine((copies / sensorTypesHeader->filename()).string()) + "\"",
                   sensorTypesHeader->string());
    }

    if (plan) {
        const fs::path adapter = copies / "ks_adapter.c";
        if (!writeFile(adapter, adapterSource(*plan, controller))) {
            r.diagnostics.push_back(error(controller, 0, 0, "cannot write the adapter " + adapter.string()));
            return r;
        }
        r.units.push_back(adapter.string());
        r.pathMap.emplace_back(adapter.string(), controller + " (generated adapter)");
        r.diagnostics.insert(r.diagnostics.end(), plan->notes.begin(), plan->notes.end());
        r.adapted = true;
    }

    r.includeDirs = {copies.string(), aliases.string(), studentDir.string(), navInclude.string()};
    if (!ni.empty())
        r.includeDirs.push_back(ni.string());   // NI's MyRio.h and NiFpga.h shadow the stand-ins
    if (fs::is_directory(compat, ec))
        r.includeDirs.push_back(compat.string());
    if (r.usesMyRio)
        r.forcedIncludes.push_back("MyRio.h");
    r.diagnostics.insert(r.diagnostics.begin(), problem.begin(), problem.end());
    r.diagnostics.insert(r.diagnostics.begin(), refusedIncludes.begin(), refusedIncludes.end());
    r.ok = problem.empty() && refusedIncludes.empty();
    if (!refusedIncludes.empty())
        r.controllerMissing = false;   // not even a syntax check of a file that reads outside
    return r;
}

} // namespace ks::student_build
