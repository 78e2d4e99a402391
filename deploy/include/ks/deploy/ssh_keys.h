// ks/deploy/ssh_keys.h - key pairs for password-less login to the target.
#pragma once

#include <string>

#include "ks/deploy/status.h"

namespace ks::deploy {

/** The default identity Kobuki Studio generates: ~/.ssh/kobuki_studio_ed25519. */
std::string defaultIdentityFile();

/**
 * Generates an ed25519 key pair: privatePath (mode 0600, OpenSSH format, no passphrase) and
 * privatePath + ".pub" ("ssh-ed25519 AAAA... comment"). Refuses to overwrite an existing key.
 */
Status generateKeyPair(const std::string &privatePath, const std::string &comment);

/** Reads the public key line of a private key (privatePath + ".pub", or derived from the key). */
Status readPublicKeyLine(const std::string &privatePath, std::string &line);

} // namespace ks::deploy
