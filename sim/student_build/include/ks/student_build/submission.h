// ks/student_build/submission.h - which files make a student's controller: the definition and its folder.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace ks::student_build {

/** The course's controller function, as the simulator and the robot runtime call it. */
inline constexpr const char *kControllerFunction = "KobukiNavigationStatechart";

/** The 8-parameter course prototype, for messages. */
inline constexpr const char *kCoursePrototype =
    "void KobukiNavigationStatechart(const int16_t maxWheelSpeed, const int32_t netDistance, "
    "const int32_t netAngle, const KobukiSensors_t sensors, const accelerometer_t accelAxes, "
    "int16_t * const pRightWheelSpeed, int16_t * const pLeftWheelSpeed, const bool isSimulator)";

/** C source with comments and string/char literals blanked (newlines and columns kept). */
std::string codeOnly(const std::string &source);

/** One parameter of a parsed function definition. */
struct Parameter {
    std::string text;   ///< as written, whitespace collapsed: "const int maxWheelSpeed"
    std::string type;   ///< the text without the name: "const int", "short * const"
    std::string name;   ///< "maxWheelSpeed" (empty when the parameter has none)
    bool pointer = false;
    int line = 0;       ///< 1-based position of the parameter in the file
    int column = 0;
};

/** A definition `KobukiNavigationStatechart(...) {` found in a source file. */
struct ControllerDefinition {
    bool defined = false;
    int line = 0, column = 0;       ///< of the function name
    size_t nameOffset = 0;          ///< byte offset of the name in the source
    std::vector<Parameter> parameters;
    std::string misspelledAs;       ///< a definition whose name differs only in case
};

/** Finds the controller's definition (comments, strings, declarations and calls ignored). */
ControllerDefinition findControllerDefinition(const std::string &source);

/** True when a C source defines the course's controller function (comments and strings ignored). */
bool definesController(const std::string &source);

/** True when a C source defines main() (a program, not part of a controller). */
bool definesMain(const std::string &source);

/** True when the code uses the myRIO C library (NiFpga_*, MyRio_*, myrio_session). */
bool usesMyRioLibrary(const std::string &source);

/** A student's controller and the files of its folder that belong to it. */
struct Submission {
    std::string controller;             ///< the .c as given (diagnostics name it this way)
    std::string folder;                 ///< its folder ("." for a bare name)
    std::vector<std::string> cFiles;    ///< the controller first, then helper .c files (sorted)
    std::vector<std::string> headers;   ///< every .h of the folder (sorted)
    std::vector<std::string> skipped;   ///< other controllers or programs beside it (not built)
};

/**
 * The controller plus, when includeSiblings, the other .c files of its folder that define neither
 * KobukiNavigationStatechart nor main (helpers such as filters), and the folder's headers. Paths
 * are the folder as given joined with each file name.
 */
Submission findSubmission(const std::string &controller, bool includeSiblings = true);

/** Reads a file as bytes; false when it cannot be read. */
bool readFile(const std::string &path, std::string *out);

} // namespace ks::student_build
