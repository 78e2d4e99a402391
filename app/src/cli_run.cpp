// cli_run.cpp - 'kobuki-studio run' (placeholder until its issue lands).
#include "cli.h"

#include <iostream>

namespace ks::app {

int cmdRun(const Args &)
{
    std::cerr << "kobuki-studio run: not yet available in this build (issue 3)\n";
    return kExitUsage;
}

} // namespace ks::app
