// A real sshd on loopback: keys, config and a free port per test, killed on teardown.
#include "loopback_sshd.h"

#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QThread>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

namespace ks::test {

std::string runProgram(const QString &program, const QStringList &args, int *exitCode, int timeout_ms)
{
    QProcess p;
    p.setProcessChannelMode(QProcess::MergedChannels);
    p.start(program, args);
    if (!p.waitForStarted(10000)) {
        if (exitCode)
            *exitCode = -1;
        return "could not start " + program.toStdString();
    }
    p.waitForFinished(timeout_ms);
    if (exitCode)
        *exitCode = p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
    return p.readAll().toStdString();
}

namespace {

int bindLoopback(int port)
{
    int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(uint16_t(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::bind(fd, reinterpret_cast<sockaddr *>(&a), sizeof a) != 0) {
        ::close(fd);
        return -1;
    }
    return fd;
}

bool canConnect(int port)
{
    int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(uint16_t(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    bool ok = ::connect(fd, reinterpret_cast<sockaddr *>(&a), sizeof a) == 0;
    ::close(fd);
    return ok;
}

} // namespace

const char *fakeRobotScript()
{
    return "#!/bin/sh\n"
           "if [ \"$1\" = \"--stop-only\" ]; then echo \"zero speed sent on $3\"; exit 0; fi\n"
           "trap 'echo \"SIGTERM: wheels zeroed\"; exit 0' TERM\n"
           "echo \"robot started: $*\"\n"
           "i=0\n"
           "while true; do echo \"tick $i\"; i=$((i+1)); sleep 0.05; done\n";
}

int closedLoopbackPort()
{
    int fd = bindLoopback(0);
    sockaddr_in a{};
    socklen_t len = sizeof a;
    ::getsockname(fd, reinterpret_cast<sockaddr *>(&a), &len);
    ::close(fd);
    return ntohs(a.sin_port);
}

LoopbackSshd::LoopbackSshd(bool skipBashrc, bool allowPassword)
{
    const QString d = m_dir.path();
    int rc = 0;
    for (const char *key : {"hostkey", "id_ed25519"}) {
        std::string out = runProgram("ssh-keygen", {"-q", "-t", "ed25519", "-N", "", "-f", d + "/" + key}, &rc);
        if (rc != 0) {
            m_error = "ssh-keygen failed: " + out;
            return;
        }
    }
    QFile::copy(d + "/id_ed25519.pub", d + "/authorized_keys");
    QDir().mkpath("/run/sshd");
    QFile::setPermissions("/run/sshd", QFileDevice::ReadOwner | QFileDevice::WriteOwner |
                                           QFileDevice::ExeOwner | QFileDevice::ReadGroup |
                                           QFileDevice::ExeGroup | QFileDevice::ReadOther |
                                           QFileDevice::ExeOther);
    // A few tries: another test may take the free port between our check and sshd's bind.
    for (int attempt = 0; attempt < 5 && m_port == 0; ++attempt) {
        const int port = closedLoopbackPort();
        QFile cfg(d + "/sshd_config");
        cfg.open(QIODevice::WriteOnly | QIODevice::Truncate);
        cfg.write(QString("ListenAddress 127.0.0.1\nPort %1\nHostKey %2/hostkey\nPidFile %2/sshd.pid\n"
                          "AuthorizedKeysFile %2/authorized_keys\nPermitRootLogin %4\n"
                          "PasswordAuthentication %5\nKbdInteractiveAuthentication no\nUsePAM no\n"
                          "StrictModes no\nMaxStartups 50\nSubsystem sftp internal-sftp\n%3")
                      .arg(port)
                      .arg(d)
                      .arg(skipBashrc ? "SetEnv SHLVL=1\n" : "")
                      .arg(allowPassword ? "yes" : "prohibit-password")
                      .arg(allowPassword ? "yes" : "no")
                      .toUtf8());
        cfg.close();
        m_sshd.setProcessChannelMode(QProcess::MergedChannels);
        m_sshd.setStandardOutputFile(d + "/sshd.log", QIODevice::Append);
        m_sshd.start("/usr/sbin/sshd", {"-D", "-e", "-f", d + "/sshd_config"});
        if (!m_sshd.waitForStarted(5000)) {
            m_error = "could not start /usr/sbin/sshd (is openssh-server installed?)";
            return;
        }
        QElapsedTimer t;
        t.start();
        while (t.elapsed() < 5000 && m_sshd.state() == QProcess::Running && !canConnect(port))
            QThread::msleep(20);
        if (m_sshd.state() == QProcess::Running && canConnect(port))
            m_port = port;
        else
            m_sshd.waitForFinished(1000);
    }
    if (m_port == 0)
        m_error = "sshd did not start listening: " + log();
}

LoopbackSshd::~LoopbackSshd()
{
    if (m_sshd.state() != QProcess::NotRunning) {
        m_sshd.terminate();
        if (!m_sshd.waitForFinished(3000)) {
            m_sshd.kill();
            m_sshd.waitForFinished(3000);
        }
    }
}

std::string LoopbackSshd::writeKnownHosts(const std::string &name) const
{
    QFile pub(QString::fromStdString(hostPublicKey()));
    pub.open(QIODevice::ReadOnly);
    QList<QByteArray> parts = pub.readAll().trimmed().split(' ');
    const std::string path = dir() + "/" + name;
    QFile out(QString::fromStdString(path));
    out.open(QIODevice::WriteOnly | QIODevice::Truncate);
    out.write(QString("[127.0.0.1]:%1 ").arg(m_port).toUtf8() + parts.value(0) + ' ' + parts.value(1) + '\n');
    return path;
}

std::string LoopbackSshd::hostFingerprint() const
{
    std::string out = runProgram("ssh-keygen", {"-l", "-E", "sha256", "-f", QString::fromStdString(hostPublicKey())});
    size_t at = out.find("SHA256:");
    return at == std::string::npos ? out : out.substr(at, out.find(' ', at) - at);
}

std::string LoopbackSshd::log() const
{
    QFile f(m_dir.path() + "/sshd.log");
    f.open(QIODevice::ReadOnly);
    return f.readAll().toStdString();
}

} // namespace ks::test
