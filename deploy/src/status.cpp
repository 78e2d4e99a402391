// Status helpers: construction and one-line descriptions of deploy errors.
#include "ks/deploy/status.h"

namespace ks::deploy {

Status Status::error(ErrorKind kind, std::string message, std::string hint)
{
    Status s;
    s.kind = kind;
    s.message = std::move(message);
    s.hint = std::move(hint);
    return s;
}

std::string Status::describe() const
{
    if (ok())
        return "ok";
    std::string out = message;
    if (!fingerprint.empty())
        out += "\n  host key fingerprint: " + fingerprint;
    if (!hint.empty())
        out += "\n  hint: " + hint;
    return out;
}

const char *errorKindName(ErrorKind kind)
{
    switch (kind) {
    case ErrorKind::None: return "ok";
    case ErrorKind::Usage: return "usage";
    case ErrorKind::LocalFile: return "local-file";
    case ErrorKind::Toolchain: return "toolchain";
    case ErrorKind::CompileFailed: return "compile-failed";
    case ErrorKind::Unreachable: return "unreachable";
    case ErrorKind::Timeout: return "timeout";
    case ErrorKind::HostKeyUnknown: return "host-key-unknown";
    case ErrorKind::HostKeyChanged: return "host-key-changed";
    case ErrorKind::AuthFailed: return "auth-failed";
    case ErrorKind::Protocol: return "protocol";
    case ErrorKind::RemoteCommand: return "remote-command";
    case ErrorKind::DiskFull: return "disk-full";
    case ErrorKind::MissingRemoteDir: return "missing-remote-dir";
    case ErrorKind::NotRunning: return "not-running";
    case ErrorKind::ProgramExited: return "program-exited";
    }
    return "unknown";
}

} // namespace ks::deploy
