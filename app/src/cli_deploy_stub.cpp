// cli_deploy_stub.cpp - 'deploy' in a build configured with KS_BUILD_DEPLOY=OFF (build-robot works there too:
// cli_build_robot.cpp calls ks::student_build directly).
#include "cli.h"

#include <iostream>

namespace ks::app {
namespace {

int notBuilt(const char *command)
{
    std::cerr << "kobuki-studio " << command
              << ": this build has no deploy support (it was configured with -DKS_BUILD_DEPLOY=OFF, "
                 "the headless grader build without libssh). Install the kobuki-studio package, or "
                 "configure with -DKS_BUILD_DEPLOY=ON (needs libssh-dev).\n";
    return kExitUsage;
}

} // namespace

int cmdDeploy(const Args &) { return notBuilt("deploy"); }

} // namespace ks::app
