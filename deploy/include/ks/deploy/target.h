// ks/deploy/target.h - an SSH target (the myRIO) and how to reach it.
#pragma once

#include <string>

namespace ks::deploy {

/** The myRIO's address on its USB network: a default setting only, never contacted by tests. */
inline constexpr const char *kDefaultMyRioHost = "172.22.11.2";

/** Where and how to log in. Every field is a user setting. */
struct SshTarget {
    std::string host = kDefaultMyRioHost;
    int port = 22;
    std::string user = "admin";
    std::string identityFile;     ///< private key; empty = default keys, then the password
    std::string knownHostsFile;   ///< empty = ~/.ssh/known_hosts
    int connectTimeout_ms = 5000; ///< connect and each blocking SSH step
    bool allowSshRsa = false;     ///< accept SHA-1 ssh-rsa host keys of very old targets (weaker)
    bool usePassword = true;      ///< fall back to a password from the SecretStore
    /** With HostKeyPolicy::AcceptNew: record an unknown key only if its fingerprint is this one
     *  ("SHA256:...", the one the user confirmed); empty = any unknown key (trust on first use). */
    std::string acceptedFingerprint;

    /** "user@host:port" for messages. */
    std::string display() const { return user + "@" + host + ":" + std::to_string(port); }
};

/** The default known_hosts file (~/.ssh/known_hosts). */
std::string defaultKnownHostsFile();

/** Checks the fields; returns an empty string or an error naming the field. */
std::string validateTarget(const SshTarget &target);

} // namespace ks::deploy
