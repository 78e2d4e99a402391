// libssh session: connect with host-key checking, key/password login, exec and SFTP upload/read.
#include "ks/deploy/ssh_session.h"

#include <libssh/libssh.h>
#include <libssh/sftp.h>

#include <cstdio>

#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>

#include <fcntl.h>
#include <sys/stat.h>

#include "ks/deploy/ssh_keys.h"

namespace ks::deploy {

struct SshSession::Handles {
    ssh_session session = nullptr;
    sftp_session sftp = nullptr;
    bool connected = false;
    bool authenticated = false;

    ~Handles() { reset(); }
    void reset()
    {
        if (sftp)
            sftp_free(sftp);
        sftp = nullptr;
        if (session) {
            if (connected)
                ssh_disconnect(session);
            ssh_free(session);
        }
        session = nullptr;
        connected = authenticated = false;
    }
};

std::string shellQuote(const std::string &s)
{
    std::string out = "'";
    for (char c : s) {
        if (c == '\'')
            out += "'\\''";
        else
            out += c;
    }
    return out + "'";
}

std::string defaultKnownHostsFile() { return (QDir::homePath() + "/.ssh/known_hosts").toStdString(); }

std::string validateTarget(const SshTarget &t)
{
    if (t.host.empty())
        return "target host: empty (the myRIO's USB address is 172.22.11.2)";
    for (char c : t.host) {
        if (c == ' ' || c == '@' || c == '/' || c == '\'' || c == '"')
            return "target host '" + t.host + "': contains '" + std::string(1, c) + "'";
    }
    if (t.port < 1 || t.port > 65535)
        return "target port " + std::to_string(t.port) + ": must be 1..65535 (SSH is 22)";
    if (t.user.empty())
        return "target user: empty (the myRIO's is admin)";
    if (t.connectTimeout_ms < 100)
        return "target timeout " + std::to_string(t.connectTimeout_ms) + " ms: at least 100 ms";
    return {};
}

SshSession::SshSession(SshTarget target, SecretStore *secrets)
    : m_target(std::move(target)), m_secrets(secrets), m_h(std::make_unique<Handles>())
{
    if (m_target.knownHostsFile.empty())
        m_target.knownHostsFile = defaultKnownHostsFile();
}

SshSession::~SshSession() = default;

bool SshSession::isOpen() const { return m_h->connected && m_h->authenticated; }

void SshSession::close() { m_h->reset(); }

Status SshSession::sessionError(const std::string &what, ErrorKind kind)
{
    std::string detail = m_h->session ? ssh_get_error(m_h->session) : "no session";
    return Status::error(kind, what + " on " + m_target.display() + ": " + detail);
}

Status SshSession::connect(HostKeyPolicy policy)
{
    close();
    if (std::string bad = validateTarget(m_target); !bad.empty())
        return Status::error(ErrorKind::Usage, bad);
    m_h->session = ssh_new();
    ssh_session s = m_h->session;
    int verbosity = SSH_LOG_NOLOG;
    int port = m_target.port;
    long timeout_s = m_target.connectTimeout_ms / 1000;
    long timeout_us = (m_target.connectTimeout_ms % 1000) * 1000L;
    int noConfig = 0;
    int noDelay = 1;   // each SFTP write waits for its reply: Nagle + delayed ACK cost 40 ms each
    ssh_options_set(s, SSH_OPTIONS_LOG_VERBOSITY, &verbosity);
    ssh_options_set(s, SSH_OPTIONS_HOST, m_target.host.c_str());
    ssh_options_set(s, SSH_OPTIONS_PORT, &port);
    ssh_options_set(s, SSH_OPTIONS_USER, m_target.user.c_str());
    ssh_options_set(s, SSH_OPTIONS_PROCESS_CONFIG, &noConfig);
    ssh_options_set(s, SSH_OPTIONS_NODELAY, &noDelay);
    ssh_options_set(s, SSH_OPTIONS_KNOWNHOSTS, m_target.knownHostsFile.c_str());
    // Only the file the user chose decides trust: no system-wide file mixes in.
    ssh_options_set(s, SSH_OPTIONS_GLOBAL_KNOWNHOSTS, "/dev/null");
    ssh_options_set(s, SSH_OPTIONS_TIMEOUT, &timeout_s);
    ssh_options_set(s, SSH_OPTIONS_TIMEOUT_USEC, &timeout_us);
    if (m_target.allowSshRsa) {
        ssh_options_set(s, SSH_OPTIONS_HOSTKEYS,
                        "ssh-ed25519,ecdsa-sha2-nistp256,ecdsa-sha2-nistp384,ecdsa-sha2-nistp521,"
                        "rsa-sha2-512,rsa-sha2-256,ssh-rsa");
    }

    QElapsedTimer timer;
    timer.start();
    if (ssh_connect(s) != SSH_OK) {
        const std::string detail = ssh_get_error(s);
        const double secs = double(timer.elapsed()) / 1000.0;
        Status st;
        if (detail.find("refused") != std::string::npos) {
            st = Status::error(ErrorKind::Unreachable,
                               "nothing accepts SSH connections on " + m_target.host + ":" +
                                   std::to_string(m_target.port) + " (connection refused)",
                               "is the target switched on and booted, and are host and port "
                               "right? The myRIO's USB address is 172.22.11.2, port 22");
        } else if (detail.find("imeout") != std::string::npos ||
                   detail.find("timed out") != std::string::npos) {
            char buf[32];
            std::snprintf(buf, sizeof buf, "%.1f", secs);
            st = Status::error(ErrorKind::Timeout,
                               "no answer from " + m_target.host + ":" + std::to_string(m_target.port) +
                                   " within " + buf + " s",
                               "check the cable (USB or Ethernet) and the address; a myRIO takes "
                               "about 30 s to boot");
        } else if (detail.find("resolve") != std::string::npos ||
                   detail.find("getaddrinfo") != std::string::npos) {
            st = Status::error(ErrorKind::Unreachable,
                               "the host name '" + m_target.host + "' could not be resolved",
                               "use the target's IP address (USB: 172.22.11.2)");
        } else {
            st = Status::error(ErrorKind::Unreachable,
                               "could not connect to " + m_target.host + ":" +
                                   std::to_string(m_target.port) + ": " + detail,
                               "check the address, the cable and that the target runs an SSH "
                               "server");
        }
        m_h->reset();
        return st;
    }
    m_h->connected = true;

    ssh_key serverKey = nullptr;
    if (ssh_get_server_publickey(s, &serverKey) != SSH_OK)
        return sessionError("could not read the host key", ErrorKind::Protocol);
    unsigned char *hash = nullptr;
    size_t hashLen = 0;
    if (ssh_get_publickey_hash(serverKey, SSH_PUBLICKEY_HASH_SHA256, &hash, &hashLen) == 0) {
        char *fp = ssh_get_fingerprint_hash(SSH_PUBLICKEY_HASH_SHA256, hash, hashLen);
        m_fingerprint = fp ? fp : "";
        ssh_string_free_char(fp);
        ssh_clean_pubkey_hash(&hash);
    }
    const std::string keyType = ssh_key_type_to_char(ssh_key_type(serverKey));
    ssh_key_free(serverKey);

    Status st;
    switch (ssh_session_is_known_server(s)) {
    case SSH_KNOWN_HOSTS_OK:
        return Status::success();
    case SSH_KNOWN_HOSTS_CHANGED:
    case SSH_KNOWN_HOSTS_OTHER:
        st = Status::error(
            ErrorKind::HostKeyChanged,
            "the host key of " + m_target.host + ":" + std::to_string(m_target.port) +
                " CHANGED since it was recorded in " + m_target.knownHostsFile +
                ": connection refused",
            "this happens after a myRIO was re-imaged or replaced, but can also mean someone is "
            "intercepting the connection. If you know the target was reinstalled, forget the old "
            "key (kobuki-studio deploy --forget-host-key) and confirm the new fingerprint");
        st.fingerprint = m_fingerprint;
        m_h->reset();
        return st;
    case SSH_KNOWN_HOSTS_UNKNOWN:
    case SSH_KNOWN_HOSTS_NOT_FOUND:
        if (policy == HostKeyPolicy::AcceptNew &&
            (m_target.acceptedFingerprint.empty() || m_target.acceptedFingerprint == m_fingerprint))
            return acceptHostKey();
        if (policy == HostKeyPolicy::AcceptNew) {
            st = Status::error(ErrorKind::HostKeyUnknown,
                               "the host key of " + m_target.host + ":" + std::to_string(m_target.port) +
                                   " is not the one you confirmed (" + m_target.acceptedFingerprint +
                                   "): not recorded",
                               "compare the new fingerprint with the target's before accepting it");
            st.fingerprint = m_fingerprint;
            m_h->reset();
            return st;
        }
        st = Status::error(ErrorKind::HostKeyUnknown,
                           "the host key of " + m_target.host + ":" + std::to_string(m_target.port) +
                               " (" + keyType + ") is not known yet",
                           "compare the fingerprint with the target's (ssh-keygen -lf "
                           "/etc/ssh/ssh_host_" + keyType.substr(keyType.find('-') + 1) +
                               "_key.pub on it) and accept it (--accept-new-host-key)");
        st.fingerprint = m_fingerprint;
        m_h->reset();
        return st;
    case SSH_KNOWN_HOSTS_ERROR:
        break;
    }
    st = sessionError("could not check the host key against " + m_target.knownHostsFile,
                      ErrorKind::Protocol);
    m_h->reset();
    return st;
}

Status SshSession::acceptHostKey()
{
    if (!m_h->connected)
        return Status::error(ErrorKind::Protocol, "not connected: cannot record the host key");
    QDir().mkpath(QFileInfo(QString::fromStdString(m_target.knownHostsFile)).absolutePath());
    if (ssh_session_update_known_hosts(m_h->session) != SSH_OK)
        return sessionError("could not write " + m_target.knownHostsFile, ErrorKind::LocalFile);
    return Status::success();
}

Status SshSession::authenticate()
{
    if (!m_h->connected)
        return Status::error(ErrorKind::Protocol, "not connected: cannot log in");
    ssh_session s = m_h->session;
    if (ssh_userauth_none(s, nullptr) == SSH_AUTH_SUCCESS) {
        m_h->authenticated = true;
        return Status::success();
    }
    std::string tried;
    auto tryKeyFile = [&](const std::string &path, bool mustExist) -> Status {
        if (!QFileInfo::exists(QString::fromStdString(path))) {
            if (mustExist)
                return Status::error(ErrorKind::LocalFile,
                                     "identity file '" + path + "' does not exist",
                                     "generate one (kobuki-studio deploy --generate-key) or fix "
                                     "the path");
            return Status::error(ErrorKind::AuthFailed, "");
        }
        ssh_key key = nullptr;
        int rc = ssh_pki_import_privkey_file(path.c_str(), nullptr, nullptr, nullptr, &key);
        if (rc != SSH_OK && m_secrets) {
            const std::string k = "passphrase:" + path;
            if (auto pass = m_secrets->secret(k, "Passphrase for " + path + ": ")) {
                rc = ssh_pki_import_privkey_file(path.c_str(), pass->c_str(), nullptr, nullptr, &key);
                if (rc == SSH_OK)
                    m_secrets->remember(k, *pass);
                else
                    m_secrets->forget(k);
            }
        }
        if (rc != SSH_OK)
            return Status::error(ErrorKind::LocalFile,
                                 "could not read the private key '" + path + "'",
                                 "is it a private key (not the .pub) and is the passphrase right?");
        rc = ssh_userauth_publickey(s, nullptr, key);
        ssh_key_free(key);
        tried += (tried.empty() ? "" : ", ") + std::string("key ") + path;
        if (rc == SSH_AUTH_SUCCESS)
            return Status::success();
        return Status::error(ErrorKind::AuthFailed, "");
    };

    if (!m_target.identityFile.empty()) {
        Status st = tryKeyFile(m_target.identityFile, true);
        if (st.ok() || st.kind == ErrorKind::LocalFile) {
            m_h->authenticated = st.ok();
            return st;
        }
    } else {
        if (ssh_userauth_publickey_auto(s, nullptr, nullptr) == SSH_AUTH_SUCCESS) {
            m_h->authenticated = true;
            return Status::success();
        }
        tried = "your default keys (~/.ssh/id_*)";
        if (Status st = tryKeyFile(defaultIdentityFile(), false); st.ok()) {
            m_h->authenticated = true;
            return st;
        }
    }
    if (m_target.usePassword && m_secrets) {
        const std::string k = passwordKey(m_target.user, m_target.host, m_target.port);
        if (auto pw = m_secrets->secret(k, "Password for " + m_target.display() + ": ")) {
            tried += (tried.empty() ? "" : ", ") + std::string("a password");
            if (ssh_userauth_password(s, nullptr, pw->c_str()) == SSH_AUTH_SUCCESS) {
                m_secrets->remember(k, *pw);
                m_h->authenticated = true;
                return Status::success();
            }
            m_secrets->forget(k);
        }
    }
    Status st = Status::error(
        ErrorKind::AuthFailed,
        m_target.display() + " refused the login (tried " + (tried.empty() ? "nothing" : tried) + ")",
        "check the user name (the myRIO's is admin), or install your public key on the target "
        "(kobuki-studio deploy --install-key, which asks for the password once)");
    m_h->reset();
    return st;
}

Status SshSession::open(HostKeyPolicy policy)
{
    if (Status st = connect(policy); !st)
        return st;
    return authenticate();
}

Status SshSession::exec(const std::string &command, ExecResult &result, int timeout_ms)
{
    result = ExecResult{};
    if (!isOpen())
        return Status::error(ErrorKind::Protocol, "not logged in to " + m_target.display());
    ssh_channel ch = ssh_channel_new(m_h->session);
    if (!ch || ssh_channel_open_session(ch) != SSH_OK ||
        ssh_channel_request_exec(ch, command.c_str()) != SSH_OK) {
        if (ch)
            ssh_channel_free(ch);
        return sessionError("could not start a remote command", ErrorKind::Protocol);
    }
    QElapsedTimer timer;
    timer.start();
    char buf[16384];
    bool failed = false;
    while (true) {
        int n = ssh_channel_read_timeout(ch, buf, sizeof buf, 0, 20);
        if (n > 0)
            result.out.append(buf, size_t(n));
        int e = ssh_channel_read_nonblocking(ch, buf, sizeof buf, 1);
        if (e > 0)
            result.err.append(buf, size_t(e));
        if (n == SSH_ERROR || e == SSH_ERROR) {
            failed = true;
            break;
        }
        if (ssh_channel_is_eof(ch) && n <= 0 && e <= 0)
            break;
        if (timeout_ms >= 0 && timer.elapsed() > timeout_ms) {
            ssh_channel_close(ch);
            ssh_channel_free(ch);
            return Status::error(ErrorKind::Timeout,
                                 "the remote command did not finish within " +
                                     std::to_string(timeout_ms / 1000.0).substr(0, 4) + " s: " +
                                     command.substr(0, 80));
        }
    }
    if (failed) {
        Status st = sessionError("the connection broke during a remote command", ErrorKind::Protocol);
        ssh_channel_free(ch);
        return st;
    }
    ssh_channel_send_eof(ch);
    result.exitStatus = ssh_channel_get_exit_status(ch);
    ssh_channel_close(ch);
    ssh_channel_free(ch);
    return Status::success();
}

Status SshSession::sftpReady()
{
    if (!isOpen())
        return Status::error(ErrorKind::Protocol, "not logged in to " + m_target.display());
    if (m_h->sftp)
        return Status::success();
    m_h->sftp = sftp_new(m_h->session);
    if (!m_h->sftp)
        return sessionError("could not open SFTP", ErrorKind::Protocol);
    if (sftp_init(m_h->sftp) != SSH_OK) {
        sftp_free(m_h->sftp);
        m_h->sftp = nullptr;
        return Status::error(ErrorKind::Protocol,
                             "the target " + m_target.host + " offers no SFTP service",
                             "enable the sftp subsystem of its SSH server");
    }
    return Status::success();
}

namespace {

Status sftpStatus(sftp_session sftp, const std::string &what, const std::string &path)
{
    const int code = sftp_get_error(sftp);
    std::string dir = path.substr(0, path.rfind('/') == std::string::npos ? 0 : path.rfind('/'));
    switch (code) {
    case SSH_FX_NO_SUCH_FILE:
    case SSH_FX_NO_SUCH_PATH:
        return Status::error(ErrorKind::MissingRemoteDir,
                             what + " '" + path + "': no such file or folder on the target",
                             "create the folder '" + (dir.empty() ? path : dir) +
                                 "' on the target or choose another remote folder");
    case SSH_FX_PERMISSION_DENIED:
        return Status::error(ErrorKind::RemoteCommand,
                             what + " '" + path + "': permission denied on the target",
                             "choose a remote folder the user may write to (its home folder)");
    case SSH_FX_FAILURE:
        return Status::error(ErrorKind::DiskFull,
                             what + " '" + path + "' failed on the target (most often: disk full)",
                             "free some space on the target (df -h shows it)");
    default:
        return Status::error(ErrorKind::Protocol,
                             what + " '" + path + "' failed (SFTP error " + std::to_string(code) + ")");
    }
}

} // namespace

Status SshSession::upload(const std::string &localPath, const std::string &remotePath, int mode,
                          const ProgressFn &progress)
{
    QFile local(QString::fromStdString(localPath));
    if (!local.open(QIODevice::ReadOnly))
        return Status::error(ErrorKind::LocalFile, "cannot read '" + localPath + "'");
    if (Status st = sftpReady(); !st)
        return st;
    const uint64_t total = uint64_t(local.size());
    const std::string part = remotePath + ".part";
    sftp_file f = sftp_open(m_h->sftp, part.c_str(), O_WRONLY | O_CREAT | O_TRUNC, S_IRUSR | S_IWUSR);
    if (!f)
        return sftpStatus(m_h->sftp, "cannot create", part);
    uint64_t done = 0;
    if (progress)
        progress(0, total);
    while (!local.atEnd()) {
        QByteArray chunk = local.read(32 * 1024);
        if (sftp_write(f, chunk.constData(), size_t(chunk.size())) != ssize_t(chunk.size())) {
            Status st = sftpStatus(m_h->sftp, "writing", part);
            st.message += " after " + std::to_string(done / 1024) + " of " +
                          std::to_string(total / 1024) + " KiB";
            sftp_close(f);
            sftp_unlink(m_h->sftp, part.c_str());
            return st;
        }
        done += uint64_t(chunk.size());
        if (progress)
            progress(done, total);
    }
    if (sftp_close(f) != SSH_OK) {
        Status st = sftpStatus(m_h->sftp, "closing", part);
        sftp_unlink(m_h->sftp, part.c_str());
        return st;
    }
    // SFTP v3 rename refuses an existing target: drop the old file first (the new one is complete).
    sftp_unlink(m_h->sftp, remotePath.c_str());
    if (sftp_rename(m_h->sftp, part.c_str(), remotePath.c_str()) != SSH_OK)
        return sftpStatus(m_h->sftp, "renaming the upload to", remotePath);
    if (sftp_chmod(m_h->sftp, remotePath.c_str(), mode_t(mode)) != SSH_OK)
        return sftpStatus(m_h->sftp, "chmod", remotePath);
    return Status::success();
}

Status SshSession::readFile(const std::string &remotePath, uint64_t offset, std::string &data,
                            size_t maxBytes)
{
    data.clear();
    if (Status st = sftpReady(); !st)
        return st;
    sftp_file f = sftp_open(m_h->sftp, remotePath.c_str(), O_RDONLY, 0);
    if (!f)
        return sftpStatus(m_h->sftp, "cannot open", remotePath);
    if (offset && sftp_seek64(f, offset) != 0) {
        sftp_close(f);
        return sftpStatus(m_h->sftp, "seeking in", remotePath);
    }
    char buf[32 * 1024];
    while (data.size() < maxBytes) {
        ssize_t n = sftp_read(f, buf, std::min(sizeof buf, maxBytes - data.size()));
        if (n < 0) {
            Status st = sftpStatus(m_h->sftp, "reading", remotePath);
            sftp_close(f);
            return st;
        }
        if (n == 0)
            break;
        data.append(buf, size_t(n));
    }
    sftp_close(f);
    return Status::success();
}

bool SshSession::exists(const std::string &remotePath, bool *isDir)
{
    if (!sftpReady())
        return false;
    sftp_attributes a = sftp_stat(m_h->sftp, remotePath.c_str());
    if (!a)
        return false;
    if (isDir)
        *isDir = a->type == SSH_FILEXFER_TYPE_DIRECTORY;
    sftp_attributes_free(a);
    return true;
}

Status SshSession::makeDirs(const std::string &remotePath)
{
    if (Status st = sftpReady(); !st)
        return st;
    std::string path;
    size_t from = 0;
    while (from <= remotePath.size()) {
        size_t slash = remotePath.find('/', from);
        if (slash == std::string::npos)
            slash = remotePath.size();
        path = remotePath.substr(0, slash);
        from = slash + 1;
        if (path.empty() || path == "." || exists(path))
            continue;
        if (sftp_mkdir(m_h->sftp, path.c_str(), 0755) != SSH_OK)
            return sftpStatus(m_h->sftp, "cannot create the folder", path);
    }
    return Status::success();
}

Status SshSession::freeSpace(const std::string &remotePath, uint64_t &free_KiB, bool &known)
{
    known = false;
    free_KiB = 0;
    if (Status st = sftpReady(); !st)
        return st;
    if (!sftp_extension_supported(m_h->sftp, "statvfs@openssh.com", "2"))
        return Status::success();
    sftp_statvfs_t v = sftp_statvfs(m_h->sftp, remotePath.c_str());
    if (!v)
        return sftpStatus(m_h->sftp, "cannot read the free space of", remotePath);
    free_KiB = v->f_bavail * v->f_frsize / 1024;
    known = true;
    sftp_statvfs_free(v);
    return Status::success();
}

} // namespace ks::deploy
