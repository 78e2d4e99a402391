// loopback_target.h - DeployOptions for a LoopbackSshd (root over its own key, folder "remote").
#pragma once

#include "ks/deploy/deployer.h"
#include "loopback_sshd.h"

namespace ks::test {

/** Options that deploy to sshd's dir()/remote as root with the server's accepted key. */
inline ks::deploy::DeployOptions loopbackDeployOptions(const LoopbackSshd &sshd,
                                                       const std::string &knownHosts = {})
{
    ks::deploy::DeployOptions o;
    o.target.host = "127.0.0.1";
    o.target.port = sshd.port();
    o.target.user = "root";
    o.target.identityFile = sshd.identity();
    o.target.knownHostsFile = knownHosts.empty() ? sshd.writeKnownHosts() : knownHosts;
    o.remoteDir = sshd.dir() + "/remote";
    return o;
}

} // namespace ks::test
