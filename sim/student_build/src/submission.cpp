// Finding the controller's definition and the files of its folder that belong to it.
#include "ks/student_build/submission.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace ks::student_build {
namespace {

std::string lower(std::string s)
{
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

bool isIdent(char c)
{
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
}

bool isSpace(char c)
{
    return std::isspace(static_cast<unsigned char>(c)) != 0;
}

void lineColumn(const std::string &text, size_t pos, int *line, int *column)
{
    *line = 1 + int(std::count(text.begin(), text.begin() + long(pos), '\n'));
    const size_t nl = pos == 0 ? std::string::npos : text.rfind('\n', pos - 1);
    *column = int(pos - (nl == std::string::npos ? 0 : nl + 1)) + 1;
}

/** Words that are part of a type, never a parameter's name. */
bool isTypeWord(const std::string &w)
{
    static const char *const words[] = {"const", "volatile", "restrict", "register", "signed",
                                        "unsigned", "char", "short", "int", "long", "float",
                                        "double", "void", "_Bool", "bool", "struct", "enum",
                                        "union"};
    return std::any_of(std::begin(words), std::end(words), [&](const char *x) { return w == x; });
}

/** Splits "const int  maxWheelSpeed" into type and name; collapses whitespace. */
Parameter parseParameter(const std::string &raw)
{
    Parameter p;
    std::string text;
    for (char c : raw) {
        if (isSpace(c)) {
            if (!text.empty() && text.back() != ' ')
                text += ' ';
        } else {
            text += c;
        }
    }
    while (!text.empty() && text.back() == ' ')
        text.pop_back();
    p.text = text;
    p.pointer = text.find('*') != std::string::npos;
    size_t end = text.size();
    size_t begin = end;
    while (begin > 0 && isIdent(text[begin - 1]))
        --begin;
    const std::string last = text.substr(begin, end - begin);
    const bool hasTypeBefore = text.find_first_not_of(' ', 0) < begin &&
                               text.substr(0, begin).find_first_not_of(" ") != std::string::npos;
    if (!last.empty() && hasTypeBefore && !isTypeWord(last) && !std::isdigit(static_cast<unsigned char>(last[0]))) {
        p.name = last;
        p.type = text.substr(0, begin);
        while (!p.type.empty() && p.type.back() == ' ')
            p.type.pop_back();
    } else {
        p.type = text;
    }
    return p;
}

} // namespace

std::string codeOnly(const std::string &src)
{
    std::string out = src;
    enum { Code, Line, Block, Str, Chr } st = Code;
    for (size_t i = 0; i < out.size(); ++i) {
        const char c = src[i], n = i + 1 < src.size() ? src[i + 1] : '\0';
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

namespace {

ControllerDefinition scanDefinition(const std::string &code, const std::string &name)
{
    ControllerDefinition r;
    const std::string lname = lower(name);
    const std::string lcode = lower(code);
    size_t from = 0;
    while ((from = lcode.find(lname, from)) != std::string::npos) {
        const size_t at = from;
        from += lname.size();
        if ((at > 0 && isIdent(code[at - 1])) || (from < code.size() && isIdent(code[from])))
            continue;
        size_t p = from;
        while (p < code.size() && isSpace(code[p]))
            ++p;
        if (p >= code.size() || code[p] != '(')
            continue;
        int depth = 0;
        size_t q = p;
        std::vector<size_t> cuts{p};
        for (; q < code.size(); ++q) {
            const char c = code[q];
            if (c == '(') ++depth;
            else if (c == ')') { if (--depth == 0) break; }
            else if (c == ',' && depth == 1) cuts.push_back(q);
            else if (c == '{' || c == ';') break;   // not a parameter list
        }
        if (q >= code.size() || code[q] != ')')
            continue;
        size_t b = q + 1;
        while (b < code.size() && isSpace(code[b]))
            ++b;
        if (b >= code.size() || code[b] != '{')
            continue;   // a declaration or a call
        const std::string spelled = code.substr(at, name.size());
        if (spelled != name) {
            r.misspelledAs = spelled;
            lineColumn(code, at, &r.line, &r.column);
            continue;
        }
        r.defined = true;
        r.nameOffset = at;
        lineColumn(code, at, &r.line, &r.column);
        cuts.push_back(q);
        for (size_t k = 0; k + 1 < cuts.size(); ++k) {
            const size_t s = cuts[k] + 1, e = cuts[k + 1];
            Parameter prm = parseParameter(code.substr(s, e - s));
            if (prm.text.empty() || prm.text == "void")
                continue;
            size_t first = s;
            while (first < e && isSpace(code[first]))
                ++first;
            lineColumn(code, first, &prm.line, &prm.column);
            r.parameters.push_back(std::move(prm));
        }
        return r;
    }
    return r;
}

} // namespace

ControllerDefinition findControllerDefinition(const std::string &source)
{
    return scanDefinition(codeOnly(source), kControllerFunction);
}

bool definesController(const std::string &source)
{
    return findControllerDefinition(source).defined;
}

bool definesMain(const std::string &source)
{
    return scanDefinition(codeOnly(source), "main").defined;
}

bool usesMyRioLibrary(const std::string &source)
{
    const std::string code = codeOnly(source);
    for (const char *word : {"NiFpga", "MyRio", "myrio_session", "Accel_"}) {
        if (code.find(word) != std::string::npos)
            return true;
    }
    return false;
}

bool readFile(const std::string &path, std::string *out)
{
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return false;
    std::ostringstream s;
    s << in.rdbuf();
    *out = s.str();
    return true;
}

Submission findSubmission(const std::string &controller, bool includeSiblings)
{
    Submission s;
    s.controller = controller;
    const fs::path src(controller);
    const fs::path folder = src.parent_path().empty() ? fs::path(".") : src.parent_path();
    s.folder = folder.string();
    s.cFiles.push_back(controller);
    std::error_code ec;
    std::vector<fs::path> cs, hs;
    for (const auto &e : fs::directory_iterator(folder, ec)) {
        if (!e.is_regular_file(ec))
            continue;
        const std::string ext = lower(e.path().extension().string());
        if (ext == ".h")
            hs.push_back(folder / e.path().filename());
        else if (ext == ".c" && !fs::equivalent(e.path(), src, ec))
            cs.push_back(folder / e.path().filename());
    }
    std::sort(cs.begin(), cs.end());
    std::sort(hs.begin(), hs.end());
    for (const auto &h : hs)
        s.headers.push_back(h.string());
    for (const auto &c : cs) {
        std::string text;
        if (!readFile(c.string(), &text))
            continue;
        if (!includeSiblings || definesController(text) || definesMain(text))
            s.skipped.push_back(c.string());
        else
            s.cFiles.push_back(c.string());
    }
    return s;
}

} // namespace ks::student_build
