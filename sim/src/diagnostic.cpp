// Formatting of user-facing diagnostics.
#include "ks/sim/diagnostic.h"

namespace ks::sim {

std::string Diagnostic::format() const
{
    std::string out = file.empty() ? std::string("<input>") : file;
    if (line > 0) {
        out += ':' + std::to_string(line);
        if (column > 0)
            out += ':' + std::to_string(column);
    }
    switch (severity) {
    case Severity::Error: out += ": error: "; break;
    case Severity::Warning: out += ": warning: "; break;
    case Severity::Note: out += ": note: "; break;
    }
    out += message;
    if (!field.empty())
        out += " [" + field + "]";
    if (!hint.empty())
        out += " (" + hint + ")";
    return out;
}

} // namespace ks::sim
