// ks/deploy/status.h - the result of a deploy step: what failed, why, and how to fix it.
#pragma once

#include <string>

namespace ks::deploy {

/** What kind of failure a step met; callers branch on it (e.g. to ask about a host key). */
enum class ErrorKind {
    None,              ///< success
    Usage,             ///< bad setting or argument (names the field)
    LocalFile,         ///< a local file is missing or unreadable
    Toolchain,         ///< no cross compiler, or it failed to start
    CompileFailed,     ///< the compiler reported errors (see the build's diagnostics)
    Unreachable,       ///< connection refused, no route, name not resolved
    Timeout,           ///< no answer within the timeout
    HostKeyUnknown,    ///< the target's host key is not in known_hosts (Status::fingerprint)
    HostKeyChanged,    ///< the host key differs from the recorded one: refused
    AuthFailed,        ///< the target refused the login
    Protocol,          ///< SSH/SFTP failure after connecting
    RemoteCommand,     ///< a remote command failed (exit status in the message)
    DiskFull,          ///< not enough free space on the target
    MissingRemoteDir,  ///< the remote folder does not exist
    NotRunning,        ///< the program is not running (stop/log)
    ProgramExited,     ///< the program exited right after start (its log is in the message)
};

/** Success, or an error with a one-line message and a hint on how to fix it. */
struct Status {
    ErrorKind kind = ErrorKind::None;
    std::string message;     ///< what went wrong, naming the host/file/field
    std::string hint;        ///< how to fix it, may be empty
    std::string fingerprint; ///< SHA256 fingerprint for host-key errors ("SHA256:...")

    bool ok() const { return kind == ErrorKind::None; }
    explicit operator bool() const { return ok(); }

    /** A successful status. */
    static Status success() { return {}; }
    /** An error status. */
    static Status error(ErrorKind kind, std::string message, std::string hint = {});

    /** "message (hint)" for logs and the CLI. */
    std::string describe() const;
};

/** Stable name of an error kind, e.g. "host-key-changed" (for logs and tests). */
const char *errorKindName(ErrorKind kind);

} // namespace ks::deploy
