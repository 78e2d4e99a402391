// Formatting of user-facing diagnostics.
#include "ks/student_build/diagnostic.h"

#include <algorithm>

namespace ks::student_build {

const char *severityName(Severity severity)
{
    switch (severity) {
    case Severity::Error: return "error";
    case Severity::Warning: return "warning";
    case Severity::Note: return "note";
    }
    return "error";
}

std::string Diagnostic::format() const
{
    std::string out = file.empty() ? std::string("<input>") : file;
    if (line > 0) {
        out += ':' + std::to_string(line);
        if (column > 0)
            out += ':' + std::to_string(column);
    }
    out += std::string(": ") + severityName(severity) + ": " + message;
    if (!field.empty())
        out += " [" + field + "]";
    if (!hint.empty())
        out += " (" + hint + ")";
    return out;
}

bool hasErrors(const Diagnostics &diagnostics)
{
    return std::any_of(diagnostics.begin(), diagnostics.end(),
                       [](const Diagnostic &d) { return d.severity == Severity::Error; });
}

} // namespace ks::student_build
