// ks/sim/diagnostic.h - a user-facing error or warning that says what, where and how to fix it.
#pragma once

#include <string>
#include <vector>

namespace ks::sim {

enum class Severity { Error, Warning, Note };

/** One diagnostic about user input (world file, suite, student C, settings). Lines/columns are 1-based, 0 = unknown. */
struct Diagnostic {
    Severity severity = Severity::Error;
    std::string file;
    int line = 0;
    int column = 0;
    std::string field;   ///< JSON path such as "obstacles[2].size", empty if not applicable
    std::string message;
    std::string hint;    ///< how to fix it, may be empty

    /** "file:line:column: error: message [field] (hint)" as compilers print it. */
    std::string format() const;
};

using Diagnostics = std::vector<Diagnostic>;

} // namespace ks::sim
