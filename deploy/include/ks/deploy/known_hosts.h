// ks/deploy/known_hosts.h - reading and editing an OpenSSH known_hosts file.
#pragma once

#include <string>

#include "ks/deploy/status.h"

namespace ks::deploy {

/** The host pattern OpenSSH writes: "host" for port 22, "[host]:port" otherwise. */
std::string knownHostsPattern(const std::string &host, int port);

/**
 * Removes the entries for host:port from the file (the guarded "forget the old key" after a
 * target was re-imaged). A backup is kept as FILE.old. removed receives how many lines were removed.
 * Hashed entries ("|1|...") cannot be matched here; the status hint says to use ssh-keygen -R.
 */
Status forgetHostKey(const std::string &knownHostsFile, const std::string &host, int port,
                     int *removed = nullptr);

} // namespace ks::deploy
