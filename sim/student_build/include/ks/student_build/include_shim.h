// ks/student_build/include_shim.h - the build folder a student's files compile from (host and robot alike).
#pragma once

#include <string>
#include <vector>

#include "ks/student_build/compiler_output.h"
#include "ks/student_build/diagnostic.h"
#include "ks/student_build/submission.h"

namespace ks::student_build {

/** Where the shim is written and what it builds against. */
struct ShimOptions {
    std::string buildDir;       ///< folder for copies, aliases and the adapter (created)
    std::string navDir;         ///< nav runtime folder (include/, compat/); empty = navRuntimeDir()
    std::string niLibraryDir;   ///< NI's "C Support for myRIO" folder: replaces nav/compat's headers
};

/**
 * A submission made ready for any C compiler:
 * - every file of the folder is copied with `#line 1 "<student path>"` (messages name the
 *   student's files) and its includes rewritten: Windows paths (`C:\...\x.h`, `..\x.h`) and
 *   absolute paths that do not exist here become the base name;
 * - headers are found case-insensitively (also `<Math.h>`, `<StdIO.h>`): an alias with the
 *   spelling used includes the real file; the submission's own headers win over the built-in
 *   ones (a student `KobukiSensorType.h` in any case, or a student header that typedefs
 *   KobukiSensors_t, stands in for the course's KobukiSensorType.h everywhere);
 * - code using the myRIO library (NiFpga_*, myrio_session) gets MyRio.h force-included, as the
 *   course's myRIO header pulled it in;
 * - a controller whose parameters differ from the course prototype only in integer width or
 *   signedness, or that has the older 7-parameter prototype, is renamed in its copy and called
 *   by a generated adapter with converted values (a warning like MSVC's C4028, or a note).
 */
struct PreparedSubmission {
    bool ok = false;
    Diagnostics diagnostics;                  ///< the error that stopped it, or warnings/notes
    std::vector<std::string> units;           ///< .c files to compile (copies, then the adapter)
    std::vector<std::string> includeDirs;     ///< -I directories, in order
    std::vector<std::string> forcedIncludes;  ///< extra -include files (after the rule's)
    PathMap pathMap;                          ///< build-folder paths -> the student's paths
    std::vector<std::string> sources;         ///< the student's .c files, as the student names them
    bool usesMyRio = false;                   ///< some file calls the myRIO library
    bool adapted = false;                     ///< the controller is called through an adapter
    /** No controller definition was found: the shim is still written, so a compiler can say
     *  what is wrong with an unfinished file before the "no definition" diagnostic is used. */
    bool controllerMissing = false;
};

/**
 * Checks the controller's definition (present, spelled right, 8 or 7 parameters) and writes the
 * shim (also when the definition is missing, see controllerMissing). Never throws; problems come
 * back as diagnostics on the student's file.
 */
PreparedSubmission prepareSubmission(const Submission &submission, const ShimOptions &options);

/** The name a renamed student controller gets in its copy (same length: columns stay right). */
inline constexpr const char *kRenamedController = "ks_student_controller_0001";

} // namespace ks::student_build
