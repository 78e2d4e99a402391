// ks/deploy/keyring_secret_store.h - SSH passwords in the OS keychain (Linux: the kernel's user keyring).
#pragma once

#include <memory>
#include <string>

#include "ks/deploy/secret_store.h"

namespace ks::deploy {

/**
 * Keeps secrets in the Linux kernel's per-user keyring (add_key/keyctl): in kernel memory only,
 * never on disk, readable by this user's processes, gone after the lifetime, a logout of every
 * session or a reboot. Needs no desktop session or D-Bus (unlike Secret Service keychains), so it
 * works on a lab machine over SSH too. A secret it does not hold is asked through the callback.
 * On other systems (or where a sandbox forbids keyctl) available() is false.
 */
class KeyringSecretStore : public SecretStore {
public:
    using Ask = PromptSecretStore::Ask;
    /** lifetime_s: how long a remembered secret stays (renewed when remembered again). */
    explicit KeyringSecretStore(Ask ask, int lifetime_s = 12 * 3600,
                                std::string prefix = "kobuki-studio:");
    std::optional<std::string> secret(const std::string &key, const std::string &prompt) override;
    void remember(const std::string &key, const std::string &value) override;
    void forget(const std::string &key) override;
    std::string backendName() const override { return "Linux kernel keyring"; }

    /** Whether the keyring accepts and returns a test key here; why receives the reason if not. */
    static bool available(std::string *why = nullptr);

private:
    Ask m_ask;
    int m_lifetime_s;
    std::string m_prefix;
};

/**
 * The best store on this machine: the kernel keyring when available, else a PromptSecretStore
 * that asks each time (kept in memory for the session). note receives a sentence for the UI.
 */
std::unique_ptr<SecretStore> makeSecretStore(PromptSecretStore::Ask ask, std::string *note = nullptr);

} // namespace ks::deploy
