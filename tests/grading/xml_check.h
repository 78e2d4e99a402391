// xml_check.h - a strict little XML reader for tests, and the structural rules of the common
// Jenkins/Surefire junit.xsd (testsuites > testsuite > testcase > failure|error|skipped).
#pragma once

#include <cctype>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace ks::test {

struct XmlNode {
    std::string name;
    std::map<std::string, std::string> attrs;
    std::vector<std::unique_ptr<XmlNode>> children;
    std::string text;
};

/** Parses well-formed XML (prolog, elements, attributes, the five entities, numeric references). */
class XmlReader {
public:
    explicit XmlReader(const std::string &s) : m_s(s) {}
    std::unique_ptr<XmlNode> parse(std::string *error)
    {
        skipSpace();
        if (m_s.compare(m_i, 5, "<?xml") == 0) {
            size_t e = m_s.find("?>", m_i);
            if (e == std::string::npos)
                return fail(error, "unterminated XML declaration");
            m_i = e + 2;
        }
        skipSpace();
        auto root = element(error);
        if (!root)
            return nullptr;
        skipSpace();
        if (m_i != m_s.size())
            return fail(error, "content after the root element");
        return root;
    }

private:
    std::unique_ptr<XmlNode> fail(std::string *error, const std::string &msg)
    {
        if (error && error->empty())
            *error = msg + " at offset " + std::to_string(m_i);
        return nullptr;
    }
    void skipSpace()
    {
        while (m_i < m_s.size() && std::isspace(static_cast<unsigned char>(m_s[m_i])))
            ++m_i;
    }
    std::string name()
    {
        size_t b = m_i;
        while (m_i < m_s.size() && (std::isalnum(static_cast<unsigned char>(m_s[m_i])) || m_s[m_i] == '_' ||
                                    m_s[m_i] == '-' || m_s[m_i] == ':' || m_s[m_i] == '.'))
            ++m_i;
        return m_s.substr(b, m_i - b);
    }
    bool decode(const std::string &raw, std::string &out, std::string *error)
    {
        for (size_t i = 0; i < raw.size(); ++i) {
            const unsigned char c = static_cast<unsigned char>(raw[i]);
            if (c == '<') {
                fail(error, "raw '<' in text or attribute");
                return false;
            }
            if (c < 0x20 && c != '\n' && c != '\t' && c != '\r') {
                fail(error, "control character in text");
                return false;
            }
            if (c != '&') {
                out += char(c);
                continue;
            }
            size_t semi = raw.find(';', i);
            if (semi == std::string::npos) {
                fail(error, "unterminated entity");
                return false;
            }
            std::string ent = raw.substr(i + 1, semi - i - 1);
            static const std::map<std::string, char> known = {
                {"amp", '&'}, {"lt", '<'}, {"gt", '>'}, {"quot", '"'}, {"apos", '\''}};
            if (auto it = known.find(ent); it != known.end())
                out += it->second;
            else if (!ent.empty() && ent[0] == '#')
                out += '?';
            else {
                fail(error, "unknown entity &" + ent + ";");
                return false;
            }
            i = semi;
        }
        return true;
    }
    std::unique_ptr<XmlNode> element(std::string *error)
    {
        if (m_i >= m_s.size() || m_s[m_i] != '<')
            return fail(error, "expected '<'");
        ++m_i;
        auto node = std::make_unique<XmlNode>();
        node->name = name();
        if (node->name.empty())
            return fail(error, "element without a name");
        for (;;) {
            skipSpace();
            if (m_s.compare(m_i, 2, "/>") == 0) {
                m_i += 2;
                return node;
            }
            if (m_i < m_s.size() && m_s[m_i] == '>') {
                ++m_i;
                break;
            }
            std::string an = name();
            if (an.empty())
                return fail(error, "bad attribute in <" + node->name + ">");
            skipSpace();
            if (m_i >= m_s.size() || m_s[m_i] != '=')
                return fail(error, "attribute " + an + " without '='");
            ++m_i;
            skipSpace();
            if (m_i >= m_s.size() || (m_s[m_i] != '"' && m_s[m_i] != '\''))
                return fail(error, "unquoted attribute " + an);
            const char q = m_s[m_i++];
            size_t e = m_s.find(q, m_i);
            if (e == std::string::npos)
                return fail(error, "unterminated attribute " + an);
            std::string v;
            if (!decode(m_s.substr(m_i, e - m_i), v, error))
                return nullptr;
            if (node->attrs.count(an))
                return fail(error, "duplicate attribute " + an);
            node->attrs[an] = v;
            m_i = e + 1;
        }
        for (;;) {
            size_t lt = m_s.find('<', m_i);
            if (lt == std::string::npos)
                return fail(error, "unterminated <" + node->name + ">");
            if (!decode(m_s.substr(m_i, lt - m_i), node->text, error))
                return nullptr;
            m_i = lt;
            if (m_s.compare(m_i, 2, "</") == 0) {
                m_i += 2;
                std::string end = name();
                if (end != node->name)
                    return fail(error, "</" + end + "> closes <" + node->name + ">");
                skipSpace();
                if (m_i >= m_s.size() || m_s[m_i] != '>')
                    return fail(error, "bad end tag");
                ++m_i;
                return node;
            }
            auto child = element(error);
            if (!child)
                return nullptr;
            node->children.push_back(std::move(child));
        }
    }
    const std::string &m_s;
    size_t m_i = 0;
};

inline bool isNonNegInt(const std::string &s)
{
    if (s.empty())
        return false;
    for (char c : s)
        if (!std::isdigit(static_cast<unsigned char>(c)))
            return false;
    return true;
}

inline bool isDecimal(const std::string &s)
{
    char *end = nullptr;
    double v = std::strtod(s.c_str(), &end);
    return !s.empty() && end && *end == '\0' && v >= 0.0;
}

/**
 * The structural rules of the Jenkins/Surefire junit.xsd: returns the first violation, or "".
 * testsuites(name?, tests?, failures?, errors?, time?) > testsuite(name, tests, failures, errors,
 * skipped?, time) > testcase(name, classname, time) > at most one of failure/error/skipped
 * (failure/error: message?, type?; text content allowed). Counts must match the children.
 */
inline std::string checkJUnit(const XmlNode &root)
{
    if (root.name != "testsuites")
        return "the root element is <" + root.name + ">, not <testsuites>";
    for (const char *a : {"tests", "failures", "errors", "skipped"})
        if (root.attrs.count(a) && !isNonNegInt(root.attrs.at(a)))
            return std::string("testsuites@") + a + " is not a whole number";
    if (root.attrs.count("time") && !isDecimal(root.attrs.at("time")))
        return "testsuites@time is not a decimal";
    int total = 0, totalF = 0, totalE = 0;
    for (const auto &suite : root.children) {
        if (suite->name != "testsuite")
            return "<testsuites> contains <" + suite->name + ">";
        for (const char *a : {"name", "tests", "failures", "errors", "time"})
            if (!suite->attrs.count(a))
                return std::string("a testsuite lacks the required attribute ") + a;
        for (const char *a : {"tests", "failures", "errors", "skipped"})
            if (suite->attrs.count(a) && !isNonNegInt(suite->attrs.at(a)))
                return std::string("testsuite@") + a + " is not a whole number";
        if (!isDecimal(suite->attrs.at("time")))
            return "testsuite@time is not a decimal";
        int tests = 0, failures = 0, errors = 0, skipped = 0;
        for (const auto &tc : suite->children) {
            if (tc->name == "properties" || tc->name == "system-out" || tc->name == "system-err")
                continue;
            if (tc->name != "testcase")
                return "<testsuite> contains <" + tc->name + ">";
            ++tests;
            for (const char *a : {"name", "classname", "time"})
                if (!tc->attrs.count(a))
                    return std::string("a testcase lacks the attribute ") + a;
            if (!isDecimal(tc->attrs.at("time")))
                return "testcase@time is not a decimal";
            int outcomes = 0;
            for (const auto &o : tc->children) {
                if (o->name == "failure") {
                    ++failures;
                } else if (o->name == "error") {
                    ++errors;
                } else if (o->name == "skipped") {
                    ++skipped;
                } else if (o->name != "system-out" && o->name != "system-err") {
                    return "<testcase> contains <" + o->name + ">";
                } else {
                    continue;
                }
                ++outcomes;
                for (const auto &[k, v] : o->attrs)
                    if (k != "message" && k != "type")
                        return "<" + o->name + "> has the unknown attribute " + k;
            }
            if (outcomes > 1)
                return "testcase " + tc->attrs.at("name") + " has more than one outcome";
        }
        if (std::to_string(tests) != suite->attrs.at("tests"))
            return "testsuite " + suite->attrs.at("name") + " says tests=" + suite->attrs.at("tests") +
                   " but has " + std::to_string(tests);
        if (std::to_string(failures) != suite->attrs.at("failures"))
            return "testsuite " + suite->attrs.at("name") + " miscounts failures";
        if (std::to_string(errors) != suite->attrs.at("errors"))
            return "testsuite " + suite->attrs.at("name") + " miscounts errors";
        if (suite->attrs.count("skipped") && std::to_string(skipped) != suite->attrs.at("skipped"))
            return "testsuite " + suite->attrs.at("name") + " miscounts skipped";
        total += tests;
        totalF += failures;
        totalE += errors;
    }
    if (root.attrs.count("tests") && root.attrs.at("tests") != std::to_string(total))
        return "testsuites@tests does not match the testcases";
    if (root.attrs.count("failures") && root.attrs.at("failures") != std::to_string(totalF))
        return "testsuites@failures does not match";
    if (root.attrs.count("errors") && root.attrs.at("errors") != std::to_string(totalE))
        return "testsuites@errors does not match";
    return "";
}

} // namespace ks::test
