// gui_stub.cpp - used when the IDE is not built (KS_BUILD_GUI=OFF).
#include "cli.h"

#include <iostream>

namespace ks::app {

bool guiAvailable() { return false; }

int runGui(int, char **)
{
    std::cerr << "kobuki-studio: this build has no IDE (configured with KS_BUILD_GUI=OFF)\n";
    return kExitUsage;
}

} // namespace ks::app
