// cli_grade.cpp - 'kobuki-studio grade' (placeholder until its issue lands).
#include "cli.h"

#include <iostream>

namespace ks::app {

int cmdGrade(const Args &)
{
    std::cerr << "kobuki-studio grade: not yet available in this build (issue 4)\n";
    return kExitUsage;
}

} // namespace ks::app
