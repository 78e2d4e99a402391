// Secret stores: in memory only, or asked each time; plus a no-echo terminal prompt for the CLI.
#include "ks/deploy/secret_store.h"

#include <cstdio>
#include <iostream>

#ifndef _WIN32
#include <termios.h>
#include <unistd.h>
#endif

namespace ks::deploy {
namespace {

void wipe(std::string &s)
{
    // Overwrite before release so the secret does not linger in freed memory.
    volatile char *p = s.data();
    for (size_t i = 0; i < s.size(); ++i)
        p[i] = 0;
    s.clear();
}

} // namespace

MemorySecretStore::~MemorySecretStore()
{
    for (auto &[key, value] : m_secrets)
        wipe(value);
}

std::optional<std::string> MemorySecretStore::secret(const std::string &key, const std::string &)
{
    auto it = m_secrets.find(key);
    if (it == m_secrets.end())
        return std::nullopt;
    return it->second;
}

void MemorySecretStore::remember(const std::string &key, const std::string &value)
{
    auto &slot = m_secrets[key];
    wipe(slot);
    slot = value;
}

void MemorySecretStore::forget(const std::string &key)
{
    auto it = m_secrets.find(key);
    if (it == m_secrets.end())
        return;
    wipe(it->second);
    m_secrets.erase(it);
}

PromptSecretStore::PromptSecretStore(Ask ask, bool rememberForSession)
    : m_ask(std::move(ask)), m_rememberForSession(rememberForSession)
{
}

std::optional<std::string> PromptSecretStore::secret(const std::string &key,
                                                     const std::string &prompt)
{
    if (m_rememberForSession) {
        if (auto cached = m_cache.secret(key, prompt))
            return cached;
    }
    return m_ask ? m_ask(prompt) : std::nullopt;
}

void PromptSecretStore::remember(const std::string &key, const std::string &value)
{
    if (m_rememberForSession)
        m_cache.remember(key, value);
}

void PromptSecretStore::forget(const std::string &key) { m_cache.forget(key); }

std::optional<std::string> askOnTerminal(const std::string &prompt)
{
#ifdef _WIN32
    (void)prompt;
    return std::nullopt;
#else
    if (!isatty(STDIN_FILENO))
        return std::nullopt;
    std::fprintf(stderr, "%s", prompt.c_str());
    std::fflush(stderr);
    termios old{};
    tcgetattr(STDIN_FILENO, &old);
    termios quiet = old;
    quiet.c_lflag &= ~tcflag_t(ECHO);
    tcsetattr(STDIN_FILENO, TCSAFLUSH, &quiet);
    std::string line;
    bool got = bool(std::getline(std::cin, line));
    tcsetattr(STDIN_FILENO, TCSAFLUSH, &old);
    std::fprintf(stderr, "\n");
    if (!got)
        return std::nullopt;
    return line;
#endif
}

std::string passwordKey(const std::string &user, const std::string &host, int port)
{
    return "password:" + user + "@" + host + ":" + std::to_string(port);
}

} // namespace ks::deploy
