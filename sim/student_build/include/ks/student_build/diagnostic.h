// ks/student_build/diagnostic.h - a user-facing error or warning that says what, where and how to fix it.
#pragma once

#include <string>
#include <vector>

namespace ks::student_build {

/** How bad a diagnostic is (compiler words: error, warning, note). */
enum class Severity { Error, Warning, Note };

/**
 * One diagnostic about user input (student C, world file, suite, settings). Lines and columns
 * are 1-based, 0 = unknown. ks::sim::Diagnostic is this type.
 */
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

/** True when any diagnostic is an error. */
bool hasErrors(const Diagnostics &diagnostics);

/** "error", "warning" or "note". */
const char *severityName(Severity severity);

} // namespace ks::student_build
