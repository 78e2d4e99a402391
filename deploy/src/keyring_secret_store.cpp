// KeyringSecretStore: secrets in the Linux kernel's user keyring via the add_key/keyctl system calls.
#include "ks/deploy/keyring_secret_store.h"

#include <algorithm>
#include <vector>

#ifdef __linux__
#include <linux/keyctl.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace ks::deploy {
namespace {

#ifdef __linux__
long findKey(const std::string &description)
{
    return syscall(SYS_keyctl, KEYCTL_SEARCH, KEY_SPEC_USER_KEYRING, "user", description.c_str(), 0);
}

std::optional<std::string> readKey(long id)
{
    std::vector<char> buf(256);
    for (int attempt = 0; attempt < 2; ++attempt) {
        const long n = syscall(SYS_keyctl, KEYCTL_READ, id, buf.data(), buf.size());
        if (n < 0)
            return std::nullopt;
        if (size_t(n) <= buf.size()) {
            std::string value(buf.data(), size_t(n));
            std::fill(buf.begin(), buf.end(), '\0');
            return value;
        }
        buf.assign(size_t(n), '\0');   // the key is longer than the buffer: read it again
    }
    return std::nullopt;
}

long addKey(const std::string &description, const std::string &value, int lifetime_s)
{
    const long id = syscall(SYS_add_key, "user", description.c_str(), value.data(), value.size(),
                            KEY_SPEC_USER_KEYRING);
    if (id >= 0 && lifetime_s > 0)
        syscall(SYS_keyctl, KEYCTL_SET_TIMEOUT, id, lifetime_s);
    return id;
}

void removeKey(long id)
{
    if (syscall(SYS_keyctl, KEYCTL_INVALIDATE, id) != 0)
        syscall(SYS_keyctl, KEYCTL_UNLINK, id, KEY_SPEC_USER_KEYRING);
}
#endif

} // namespace

KeyringSecretStore::KeyringSecretStore(Ask ask, int lifetime_s, std::string prefix)
    : m_ask(std::move(ask)), m_lifetime_s(lifetime_s), m_prefix(std::move(prefix))
{
}

std::optional<std::string> KeyringSecretStore::secret(const std::string &key, const std::string &prompt)
{
#ifdef __linux__
    if (const long id = findKey(m_prefix + key); id >= 0) {
        if (auto value = readKey(id))
            return value;
    }
#endif
    return m_ask ? m_ask(prompt) : std::nullopt;
}

void KeyringSecretStore::remember(const std::string &key, const std::string &value)
{
#ifdef __linux__
    addKey(m_prefix + key, value, m_lifetime_s);
#else
    (void)key;
    (void)value;
#endif
}

void KeyringSecretStore::forget(const std::string &key)
{
#ifdef __linux__
    if (const long id = findKey(m_prefix + key); id >= 0)
        removeKey(id);
#else
    (void)key;
#endif
}

bool KeyringSecretStore::available(std::string *why)
{
#ifdef __linux__
    const std::string probe = "kobuki-studio:probe:" + std::to_string(getpid());
    const long id = addKey(probe, "probe", 10);
    if (id < 0) {
        if (why)
            *why = "the kernel keyring refused a key (keyctl is not allowed here)";
        return false;
    }
    const bool readable = findKey(probe) == id && readKey(id) == std::optional<std::string>("probe");
    removeKey(id);
    if (!readable && why)
        *why = "the kernel keyring does not return stored keys here";
    return readable;
#else
    if (why)
        *why = "no keychain backend for this system yet";
    return false;
#endif
}

std::unique_ptr<SecretStore> makeSecretStore(PromptSecretStore::Ask ask, std::string *note)
{
    std::string why;
    if (KeyringSecretStore::available(&why)) {
        if (note)
            *note = "passwords that worked are kept in the Linux kernel keyring for 12 hours "
                    "(memory only, never on disk)";
        return std::make_unique<KeyringSecretStore>(std::move(ask));
    }
    if (note)
        *note = "no keychain here (" + why + "): the password is asked each time and kept in "
                "memory until Kobuki Studio closes";
    return std::make_unique<PromptSecretStore>(std::move(ask), true);
}

} // namespace ks::deploy
