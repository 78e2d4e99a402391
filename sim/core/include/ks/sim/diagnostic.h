// ks/sim/diagnostic.h - a user-facing error or warning that says what, where and how to fix it.
#pragma once

#include "ks/student_build/diagnostic.h"

namespace ks::sim {

// One diagnostic type for the whole simulator: the student build's (file, line, column, field,
// message, hint; format() prints "file:line:column: error: message [field] (hint)").
using Severity = ks::student_build::Severity;
using Diagnostic = ks::student_build::Diagnostic;
using Diagnostics = ks::student_build::Diagnostics;

} // namespace ks::sim
