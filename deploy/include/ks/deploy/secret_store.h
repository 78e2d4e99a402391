// ks/deploy/secret_store.h - where SSH passwords live: never on disk in plain text.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>

namespace ks::deploy {

/**
 * Holds secrets (SSH passwords, key passphrases) by key, e.g. "password:admin@172.22.11.2:22".
 * Implementations must never write a secret to disk in plain text. An OS keychain backend can
 * implement this interface where one exists; headless machines use the fallbacks below.
 */
class SecretStore {
public:
    virtual ~SecretStore() = default;
    /** The secret for key, asking the user (with prompt) if the store can; nullopt = none/cancelled. */
    virtual std::optional<std::string> secret(const std::string &key, const std::string &prompt) = 0;
    /** Remembers a secret that worked (the store decides for how long). */
    virtual void remember(const std::string &key, const std::string &value) = 0;
    /** Drops a secret that was refused, so the next secret() asks again. */
    virtual void forget(const std::string &key) = 0;
    /** A short name for settings and logs ("memory", "ask each time", "keychain"). */
    virtual std::string backendName() const = 0;
};

/** Secrets kept only in this process's memory (wiped on destruction); never asks. */
class MemorySecretStore : public SecretStore {
public:
    ~MemorySecretStore() override;
    std::optional<std::string> secret(const std::string &key, const std::string &prompt) override;
    void remember(const std::string &key, const std::string &value) override;
    void forget(const std::string &key) override;
    std::string backendName() const override { return "memory"; }

private:
    std::map<std::string, std::string> m_secrets;
};

/**
 * Asks each time through a callback (a terminal prompt, a dialog); with rememberForSession, a
 * secret that worked is kept in memory until the store is destroyed. Never writes to disk.
 */
class PromptSecretStore : public SecretStore {
public:
    using Ask = std::function<std::optional<std::string>(const std::string &prompt)>;
    explicit PromptSecretStore(Ask ask, bool rememberForSession = false);
    std::optional<std::string> secret(const std::string &key, const std::string &prompt) override;
    void remember(const std::string &key, const std::string &value) override;
    void forget(const std::string &key) override;
    std::string backendName() const override { return "ask each time"; }

private:
    Ask m_ask;
    bool m_rememberForSession;
    MemorySecretStore m_cache;
};

/** Reads a line from the terminal with echo off (for the CLI); nullopt without a terminal. */
std::optional<std::string> askOnTerminal(const std::string &prompt);

/** The secret-store key of a target's password. */
std::string passwordKey(const std::string &user, const std::string &host, int port);

} // namespace ks::deploy
