// cli_controller.h - a controller argument (.c or statechart) turned into a C file the compiler takes.
#pragma once

#include <string>

extern "C" {
#include "ks/odometry.h"
}

namespace ks::app {

/**
 * If `path` is a statechart (.scxml), generates kobukiNavigationStatechart.c from it into a fresh
 * temporary folder (timers use the profile's control period) and sets *cPath to it; otherwise sets
 * *cPath = path. Returns false with *error ("chart.scxml:12: error: ...") when generation fails.
 */
bool controllerSourceFor(const std::string &path, KsProfile profile, std::string *cPath,
                         std::string *error);

} // namespace ks::app
