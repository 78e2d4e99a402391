// Strict option parsing for kobuki-studio subcommands.
#include "cli_args.h"

#include <cerrno>
#include <cstdlib>
#include <sstream>

namespace ks::app {

ArgParser::ArgParser(std::string command) : m_command(std::move(command)) {}

void ArgParser::value(const std::string &name, const std::string &metavar, const std::string &help,
                      bool repeatable)
{
    m_order.push_back(name);
    m_options[name] = Option{metavar, help, true, repeatable};
}

void ArgParser::flag(const std::string &name, const std::string &help)
{
    m_order.push_back(name);
    m_options[name] = Option{"", help, false, false};
}

void ArgParser::positional(const std::string &metavar, const std::string &help, int min, int max)
{
    m_posMetavar = metavar;
    m_posHelp = help;
    m_posMin = min;
    m_posMax = max;
}

void ArgParser::description(const std::string &text) { m_description = text; }

bool ArgParser::parse(const std::vector<std::string> &args)
{
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string &a = args[i];
        if (a == "--help" || a == "-h") {
            m_help = true;
            return true;
        }
        if (a.size() > 2 && a.compare(0, 2, "--") == 0) {
            std::string name = a;
            std::optional<std::string> inlineValue;
            if (auto eq = a.find('='); eq != std::string::npos) {
                name = a.substr(0, eq);
                inlineValue = a.substr(eq + 1);
            }
            auto it = m_options.find(name);
            if (it == m_options.end()) {
                m_error = "unknown option '" + name + "' (see 'kobuki-studio " + m_command + " --help')";
                return false;
            }
            if (!it->second.takesValue) {
                if (inlineValue) {
                    m_error = "option '" + name + "' takes no value";
                    return false;
                }
                m_values[name].push_back("");
                continue;
            }
            std::string v;
            if (inlineValue) {
                v = *inlineValue;
            } else if (i + 1 < args.size()) {
                v = args[++i];
            } else {
                m_error = "option '" + name + "' needs a value (" + it->second.metavar + ")";
                return false;
            }
            if (!it->second.repeatable && m_values.count(name)) {
                m_error = "option '" + name + "' given twice";
                return false;
            }
            m_values[name].push_back(v);
            continue;
        }
        m_positionals.push_back(a);
    }
    if (int(m_positionals.size()) < m_posMin) {
        m_error = "missing " + m_posMetavar + " (see 'kobuki-studio " + m_command + " --help')";
        return false;
    }
    if (m_posMax >= 0 && int(m_positionals.size()) > m_posMax) {
        m_error = "unexpected argument '" + m_positionals[size_t(m_posMax)] + "'";
        return false;
    }
    return true;
}

std::string ArgParser::help() const
{
    std::ostringstream out;
    out << "usage: kobuki-studio " << m_command;
    if (!m_posMetavar.empty())
        out << ' ' << m_posMetavar;
    out << " [options]\n";
    if (!m_description.empty())
        out << '\n' << m_description << '\n';
    if (!m_posMetavar.empty())
        out << "\n  " << m_posMetavar << "\n      " << m_posHelp << '\n';
    out << "\noptions:\n";
    for (const auto &name : m_order) {
        const Option &o = m_options.at(name);
        std::string left = "  " + name + (o.takesValue ? " " + o.metavar : "");
        out << left << "\n      " << o.help << (o.repeatable ? " (repeatable)" : "") << '\n';
    }
    out << "  --help\n      show this help\n";
    return out.str();
}

bool ArgParser::has(const std::string &name) const { return m_values.count(name) != 0; }

std::optional<std::string> ArgParser::get(const std::string &name) const
{
    auto it = m_values.find(name);
    if (it == m_values.end() || it->second.empty())
        return std::nullopt;
    return it->second.back();
}

std::vector<std::string> ArgParser::all(const std::string &name) const
{
    auto it = m_values.find(name);
    return it == m_values.end() ? std::vector<std::string>{} : it->second;
}

bool ArgParser::getDouble(const std::string &name, double &out)
{
    auto v = get(name);
    if (!v)
        return true;
    char *end = nullptr;
    errno = 0;
    double d = std::strtod(v->c_str(), &end);
    if (errno || end == v->c_str() || *end) {
        m_error = "option '" + name + "': '" + *v + "' is not a number";
        return false;
    }
    out = d;
    return true;
}

bool ArgParser::getInt(const std::string &name, long long &out)
{
    auto v = get(name);
    if (!v)
        return true;
    char *end = nullptr;
    errno = 0;
    long long d = std::strtoll(v->c_str(), &end, 10);
    if (errno || end == v->c_str() || *end) {
        m_error = "option '" + name + "': '" + *v + "' is not a whole number";
        return false;
    }
    out = d;
    return true;
}

} // namespace ks::app
