// cli_codegen.cpp - 'kobuki-studio codegen' (placeholder until its issue lands).
#include "cli.h"

#include <iostream>

namespace ks::app {

int cmdCodegen(const Args &)
{
    std::cerr << "kobuki-studio codegen: not yet available in this build (issue 6)\n";
    return kExitUsage;
}

} // namespace ks::app
