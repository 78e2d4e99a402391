// cli_args.h - a small strict option parser for the subcommands (unknown options are errors).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace ks::app {

/** Declares options, then parses; errors say which option and why. */
class ArgParser {
public:
    explicit ArgParser(std::string command);
    /** An option taking a value ("--world NAME"); repeatable options collect every value. */
    void value(const std::string &name, const std::string &metavar, const std::string &help,
               bool repeatable = false);
    /** A flag without a value ("--json"). */
    void flag(const std::string &name, const std::string &help);
    /** Positional arguments, named for the help text. */
    void positional(const std::string &metavar, const std::string &help, int min, int max);
    void description(const std::string &text);

    /** Parses; returns false with error() set. --help sets helpRequested(). */
    bool parse(const std::vector<std::string> &args);
    bool helpRequested() const { return m_help; }
    const std::string &error() const { return m_error; }
    std::string help() const;

    bool has(const std::string &name) const;
    std::optional<std::string> get(const std::string &name) const;
    std::vector<std::string> all(const std::string &name) const;
    const std::vector<std::string> &positionals() const { return m_positionals; }

    /** Parses a number option; false with error() naming the option on a bad value. */
    bool getDouble(const std::string &name, double &out);
    bool getInt(const std::string &name, long long &out);

private:
    struct Option {
        std::string metavar, help;
        bool takesValue = false, repeatable = false;
    };
    std::string m_command, m_description, m_posMetavar, m_posHelp;
    int m_posMin = 0, m_posMax = 0;
    std::vector<std::string> m_order;
    std::map<std::string, Option> m_options;
    std::map<std::string, std::vector<std::string>> m_values;
    std::vector<std::string> m_positionals;
    bool m_help = false;
    std::string m_error;
};

} // namespace ks::app
