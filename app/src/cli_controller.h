// cli_controller.h - a controller argument (.c or statechart) turned into a C file the compiler takes.
#pragma once

#include <string>

extern "C" {
#include "ks/odometry.h"
}

namespace ks::app {

/**
 * A controller argument as the compiler takes it. For a statechart (.scxml) prepare() generates
 * kobukiNavigationStatechart.c into a fresh temporary folder (timers use the profile's control
 * period), removed again when the object goes away; a .c is used as it is.
 */
class ControllerSource {
public:
    ControllerSource() = default;
    ~ControllerSource();
    ControllerSource(const ControllerSource &) = delete;
    ControllerSource &operator=(const ControllerSource &) = delete;

    /** Returns false with *error ("chart.scxml:12: error: ...") when generation fails. */
    bool prepare(const std::string &path, KsProfile profile, std::string *error);
    /** The C file to compile (the generated one for a chart). */
    const std::string &cPath() const { return m_cPath; }
    /** True when cPath() was generated from a chart. */
    bool generated() const { return !m_tempDir.empty(); }

private:
    std::string m_cPath;
    std::string m_tempDir;
};

} // namespace ks::app
