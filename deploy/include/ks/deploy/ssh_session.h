// ks/deploy/ssh_session.h - one libssh session to the target: host key check, login, exec, SFTP.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "ks/deploy/secret_store.h"
#include "ks/deploy/status.h"
#include "ks/deploy/target.h"

namespace ks::deploy {

/** What to do with a host key that is not in known_hosts yet. A changed key is always refused. */
enum class HostKeyPolicy {
    Refuse,     ///< return HostKeyUnknown with the fingerprint, for the caller to ask the user
    AcceptNew,  ///< trust on first use: record it in known_hosts and go on
};

/** Output of a remote command. */
struct ExecResult {
    int exitStatus = -1;     ///< -1 when the command did not report one
    std::string out;         ///< stdout
    std::string err;         ///< stderr
};

/** Bytes done / total, for upload progress. */
using ProgressFn = std::function<void(uint64_t done, uint64_t total)>;

/**
 * A connected, logged-in session. Reuse one for a whole deploy (each new login costs a round of
 * key exchange). Not thread-safe; every call blocks at most about the target's timeout.
 */
class SshSession {
public:
    explicit SshSession(SshTarget target, SecretStore *secrets = nullptr);
    ~SshSession();
    SshSession(const SshSession &) = delete;
    SshSession &operator=(const SshSession &) = delete;

    /** Connects and checks the host key (Unreachable, Timeout, HostKeyUnknown, HostKeyChanged). */
    Status connect(HostKeyPolicy policy);
    /** The server's host key fingerprint, "SHA256:..." (after connect). */
    const std::string &fingerprint() const { return m_fingerprint; }
    /** Records the current server key in known_hosts (after the user confirmed the fingerprint). */
    Status acceptHostKey();

    /** Logs in: the identity file, else default keys, else a password from the SecretStore. */
    Status authenticate();
    /** connect + authenticate. */
    Status open(HostKeyPolicy policy);
    bool isOpen() const;
    void close();

    /** Runs a shell command; waits for it to end (or timeout_ms, -1 = no limit). */
    Status exec(const std::string &command, ExecResult &result, int timeout_ms = 30000);

    /**
     * Uploads a local file to remotePath via SFTP: writes remotePath + ".part", then renames it
     * over remotePath and sets mode. A failed write leaves the old file untouched.
     */
    Status upload(const std::string &localPath, const std::string &remotePath, int mode,
                  const ProgressFn &progress = {});
    /** Reads up to maxBytes of a remote file from offset (for following a log). */
    Status readFile(const std::string &remotePath, uint64_t offset, std::string &data,
                    size_t maxBytes = 1 << 20);
    /** Whether a remote path exists (SFTP stat), and whether it is a directory. */
    bool exists(const std::string &remotePath, bool *isDir = nullptr);
    /** mkdir -p over SFTP (mode 0755). */
    Status makeDirs(const std::string &remotePath);
    /**
     * Free space for the user on the file system of remotePath, KiB (SFTP statvfs extension).
     * known is false when the server lacks the extension (the caller may ask `df` instead).
     */
    Status freeSpace(const std::string &remotePath, uint64_t &free_KiB, bool &known);

    const SshTarget &target() const { return m_target; }

private:
    Status sftpReady();
    Status sessionError(const std::string &what, ErrorKind kind);

    struct Handles;
    SshTarget m_target;
    SecretStore *m_secrets;
    std::string m_fingerprint;
    std::unique_ptr<Handles> m_h;
};

/** Single-quotes a string for a POSIX shell. */
std::string shellQuote(const std::string &s);

} // namespace ks::deploy
