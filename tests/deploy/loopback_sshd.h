// loopback_sshd.h - a real OpenSSH server on 127.0.0.1 with its own keys, for the deploy tests.
#pragma once

#include <QProcess>
#include <QTemporaryDir>

#include <string>

namespace ks::test {

/** Starts /usr/sbin/sshd on a free loopback port; stops it in the destructor. */
class LoopbackSshd {
public:
    /**
     * skipBashrc: start remote commands without sourcing the account's ~/.bashrc (bash skips it
     * for ssh commands when SHLVL is already 1). This machine's root .bashrc takes ~3 s (pyenv);
     * a myRIO's admin account has no such file, so tests and the benchmark measure our own cost.
     * allowPassword: offer password logins too (root has no usable password here, so every
     * password is refused: tests of the password prompt and of a refused password).
     */
    explicit LoopbackSshd(bool skipBashrc = true, bool allowPassword = false);
    ~LoopbackSshd();

    /** Empty when running, else why it could not start. */
    const std::string &error() const { return m_error; }
    int port() const { return m_port; }
    std::string dir() const { return m_dir.path().toStdString(); }
    /** The client key the server accepts (private key path). */
    std::string identity() const { return dir() + "/id_ed25519"; }
    std::string authorizedKeys() const { return dir() + "/authorized_keys"; }
    std::string hostPublicKey() const { return dir() + "/hostkey.pub"; }
    /** Writes a known_hosts file trusting this server's host key; returns its path. */
    std::string writeKnownHosts(const std::string &name = "known_hosts") const;
    /** The host key's SHA256 fingerprint as ssh-keygen -l prints it. */
    std::string hostFingerprint() const;
    /** The server's log (for failure messages). */
    std::string log() const;

private:
    QTemporaryDir m_dir;
    QProcess m_sshd;
    int m_port = 0;
    std::string m_error;
};

/** A stand-in for kobuki-robot (shell script): prints ticks, stops on SIGTERM, has --stop-only. */
const char *fakeRobotScript();

/** A loopback port on which nothing listens (bound, then closed). */
int closedLoopbackPort();

/** Runs a program, returns its stdout (stderr merged); exitCode receives its exit code. */
std::string runProgram(const QString &program, const QStringList &args, int *exitCode = nullptr,
                       int timeout_ms = 60000);

} // namespace ks::test
