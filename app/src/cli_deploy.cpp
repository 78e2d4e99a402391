// cli_deploy.cpp - 'build-robot', 'deploy', 'virtual-kobuki' (placeholders until the deploy issue lands).
#include "cli.h"

#include <iostream>

namespace ks::app {

static int notYet(const char *name)
{
    std::cerr << "kobuki-studio " << name << ": not yet available in this build (issue 8)\n";
    return kExitUsage;
}

int cmdBuildRobot(const Args &) { return notYet("build-robot"); }
int cmdDeploy(const Args &) { return notYet("deploy"); }
int cmdVirtualKobuki(const Args &) { return notYet("virtual-kobuki"); }

} // namespace ks::app
