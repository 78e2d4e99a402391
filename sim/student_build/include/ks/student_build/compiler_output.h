// ks/student_build/compiler_output.h - gcc/clang/ld output -> diagnostics on the student's own files.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "ks/student_build/diagnostic.h"

namespace ks::student_build {

/** Build-folder path -> the student's path it stands for (copies, aliases, generated files). */
using PathMap = std::vector<std::pair<std::string, std::string>>;

/**
 * Parses compiler and linker output: "file:line:col: error|warning|note: text",
 * "file:line: ...", linker "file.c:(.text+0x1c): undefined reference to `f'" / "multiple
 * definition of" and "ld"/"collect2"/"gcc" errors without a location. Source excerpts, carets,
 * "In function" lines and the "ld returned 1" summary (after a located error) are skipped.
 * Paths are mapped through pathMap (exact path, then base name); the linker's base names are
 * also resolved against sources (full paths), and an undefined symbol gets the line of its first
 * use in that file.
 */
Diagnostics parseCompilerOutput(const std::string &output, const PathMap &pathMap = {},
                                const std::vector<std::string> &sources = {});

} // namespace ks::student_build
