// SSH layer against a real loopback sshd: host keys, logins, errors, upload, exec, key install.
#include <gtest/gtest.h>

#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>

#include "ks/deploy/known_hosts.h"
#include "ks/deploy/secret_store.h"
#include "ks/deploy/ssh_keys.h"
#include "ks/deploy/ssh_session.h"
#include "loopback_sshd.h"

using namespace ks::deploy;
using ks::test::LoopbackSshd;

namespace {

class SshTest : public ::testing::Test {
protected:
    void SetUp() override { ASSERT_EQ(sshd.error(), "") << "the loopback sshd must start"; }

    SshTarget target(const std::string &knownHosts) const
    {
        SshTarget t;
        t.host = "127.0.0.1";
        t.port = sshd.port();
        t.user = "root";
        t.identityFile = sshd.identity();
        t.knownHostsFile = knownHosts;
        t.connectTimeout_ms = 5000;
        return t;
    }

    LoopbackSshd sshd;
};

std::string readAll(const std::string &path)
{
    QFile f(QString::fromStdString(path));
    f.open(QIODevice::ReadOnly);
    return f.readAll().toStdString();
}

} // namespace

TEST_F(SshTest, UnknownHostKeyIsRefusedWithItsFingerprintUntilAccepted)
{
    const std::string kh = sshd.dir() + "/empty_known_hosts";
    SshSession s(target(kh));
    Status st = s.connect(HostKeyPolicy::Refuse);
    ASSERT_EQ(st.kind, ErrorKind::HostKeyUnknown) << "a new host must not be trusted silently: " << st.describe();
    EXPECT_EQ(st.fingerprint, sshd.hostFingerprint())
        << "the fingerprint shown must be the server's SHA256 fingerprint as ssh-keygen -l prints it";
    EXPECT_FALSE(QFileInfo::exists(QString::fromStdString(kh))) << "refusing must not record the key";

    st = s.connect(HostKeyPolicy::AcceptNew);
    ASSERT_TRUE(st.ok()) << st.describe();
    EXPECT_NE(readAll(kh).find("[127.0.0.1]:" + std::to_string(sshd.port())), std::string::npos)
        << "accepting must record the host in known_hosts";

    SshSession again(target(kh));
    EXPECT_TRUE(again.open(HostKeyPolicy::Refuse).ok()) << "a recorded key must be trusted next time";
}

TEST_F(SshTest, ChangedHostKeyIsRefusedAndCanBeForgotten)
{
    // Another server's key recorded under this host:port, as after a re-imaged myRIO.
    LoopbackSshd other;
    ASSERT_EQ(other.error(), "");
    QFile pub(QString::fromStdString(other.hostPublicKey()));
    pub.open(QIODevice::ReadOnly);
    QList<QByteArray> parts = pub.readAll().trimmed().split(' ');
    const std::string kh = sshd.dir() + "/changed_known_hosts";
    {
        QFile f(QString::fromStdString(kh));
        f.open(QIODevice::WriteOnly);
        f.write("[10.0.0.9]:22 ssh-ed25519 " + parts.value(1) + "\n");
        f.write(QString("[127.0.0.1]:%1 ").arg(sshd.port()).toUtf8() + parts.value(0) + ' ' +
                parts.value(1) + '\n');
    }
    SshSession s(target(kh));
    Status st = s.connect(HostKeyPolicy::AcceptNew);
    ASSERT_EQ(st.kind, ErrorKind::HostKeyChanged)
        << "a changed host key must be refused even when new keys are accepted: " << st.describe();
    EXPECT_NE(st.hint.find("re-imaged"), std::string::npos) << "the hint must explain the usual cause";
    EXPECT_EQ(st.fingerprint, sshd.hostFingerprint());

    int removed = 0;
    ASSERT_TRUE(forgetHostKey(kh, "127.0.0.1", sshd.port(), &removed).ok());
    EXPECT_EQ(removed, 1) << "forgetting must remove exactly the entry of this host:port";
    EXPECT_NE(readAll(kh).find("[10.0.0.9]:22"), std::string::npos) << "other hosts must be kept";
    EXPECT_EQ(s.connect(HostKeyPolicy::Refuse).kind, ErrorKind::HostKeyUnknown)
        << "after forgetting, the new key is unknown and must be confirmed";
}

TEST_F(SshTest, WrongKeyIsRefusedWithAClearMessage)
{
    const std::string wrong = sshd.dir() + "/wrong_key";
    ASSERT_TRUE(generateKeyPair(wrong, "test").ok());
    SshTarget t = target(sshd.writeKnownHosts());
    t.identityFile = wrong;
    int asked = 0;
    PromptSecretStore prompt([&](const std::string &) -> std::optional<std::string> {
        ++asked;
        return std::string("not-the-password");
    });
    SshSession s(t, &prompt);
    Status st = s.open(HostKeyPolicy::Refuse);
    ASSERT_EQ(st.kind, ErrorKind::AuthFailed) << st.describe();
    EXPECT_NE(st.message.find("root@127.0.0.1:" + std::to_string(sshd.port())), std::string::npos)
        << "the message must name the login that was refused: " << st.message;
    EXPECT_NE(st.message.find(wrong), std::string::npos) << "and the key that was tried";
    EXPECT_EQ(asked, 1) << "after a refused key the password is asked once";
}

TEST_F(SshTest, MissingIdentityFileIsNamed)
{
    SshTarget t = target(sshd.writeKnownHosts());
    t.identityFile = sshd.dir() + "/no_such_key";
    SshSession s(t);
    Status st = s.open(HostKeyPolicy::Refuse);
    EXPECT_EQ(st.kind, ErrorKind::LocalFile);
    EXPECT_NE(st.message.find("no_such_key"), std::string::npos) << st.message;
}

TEST(SshUnreachable, ClosedPortFailsFastWithinTheTimeout)
{
    SshTarget t;
    t.host = "127.0.0.1";
    t.port = ks::test::closedLoopbackPort();
    t.connectTimeout_ms = 2000;
    t.knownHostsFile = "/dev/null";
    SshSession s(t);
    QElapsedTimer timer;
    timer.start();
    Status st = s.connect(HostKeyPolicy::Refuse);
    EXPECT_EQ(st.kind, ErrorKind::Unreachable) << st.describe();
    EXPECT_LT(timer.elapsed(), 3000) << "an unreachable host must be reported within its timeout";
    EXPECT_NE(st.message.find("connection refused"), std::string::npos) << st.message;
}

TEST(SshTarget, BadSettingsNameTheField)
{
    SshTarget t;
    t.port = 0;
    EXPECT_NE(validateTarget(t).find("port"), std::string::npos);
    t.port = 22;
    t.host = "";
    EXPECT_NE(validateTarget(t).find("host"), std::string::npos);
    t.host = "admin@myrio";
    EXPECT_NE(validateTarget(t).find("'@'"), std::string::npos);
    EXPECT_EQ(validateTarget(SshTarget{}), "") << "the defaults (the myRIO on USB) are valid";
    EXPECT_EQ(SshTarget{}.host, "172.22.11.2");
    EXPECT_EQ(SshTarget{}.user, "admin");
}

TEST_F(SshTest, ExecReturnsOutputAndExitStatus)
{
    SshSession s(target(sshd.writeKnownHosts()));
    ASSERT_TRUE(s.open(HostKeyPolicy::Refuse).ok());
    ExecResult r;
    ASSERT_TRUE(s.exec("echo out; echo err >&2; exit 7", r).ok());
    EXPECT_EQ(r.out, "out\n");
    EXPECT_EQ(r.err, "err\n");
    EXPECT_EQ(r.exitStatus, 7);
    Status st = s.exec("sleep 5", r, 300);
    EXPECT_EQ(st.kind, ErrorKind::Timeout) << "a hanging command must time out";
}

TEST_F(SshTest, UploadReplacesTheFileAtomicallyAndSetsItsMode)
{
    SshSession s(target(sshd.writeKnownHosts()));
    ASSERT_TRUE(s.open(HostKeyPolicy::Refuse).ok());
    const std::string local = sshd.dir() + "/payload";
    QByteArray data(300 * 1024, 'x');   // several 32 KiB chunks
    data[1000] = 'y';
    {
        QFile f(QString::fromStdString(local));
        f.open(QIODevice::WriteOnly);
        f.write(data);
    }
    const std::string remote = sshd.dir() + "/remote_payload";
    {
        QFile old(QString::fromStdString(remote));
        old.open(QIODevice::WriteOnly);
        old.write("old");
    }
    uint64_t last = 0, calls = 0;
    Status st = s.upload(local, remote, 0755, [&](uint64_t done, uint64_t) { last = done; ++calls; });
    ASSERT_TRUE(st.ok()) << st.describe();
    EXPECT_EQ(readAll(remote), data.toStdString()) << "the uploaded file must equal the local one";
    EXPECT_EQ(last, uint64_t(data.size()));
    EXPECT_GT(calls, 5u) << "progress must be reported per chunk";
    EXPECT_TRUE(QFileInfo(QString::fromStdString(remote)).isExecutable());
    EXPECT_FALSE(QFileInfo::exists(QString::fromStdString(remote + ".part")));

    st = s.upload(local, sshd.dir() + "/no/such/dir/file", 0755);
    EXPECT_EQ(st.kind, ErrorKind::MissingRemoteDir) << st.describe();
    EXPECT_NE(st.hint.find("no/such/dir"), std::string::npos) << "the hint names the missing folder";

    std::string tail;
    ASSERT_TRUE(s.readFile(remote, 1000, tail, 10).ok());
    EXPECT_EQ(tail, "yxxxxxxxxx") << "reading from an offset gives the bytes from there";
}

TEST_F(SshTest, GeneratedKeyIsPrivateAndRefusedUntilInstalled)
{
    const std::string key = sshd.dir() + "/new_key";
    ASSERT_TRUE(generateKeyPair(key, "kobuki-studio test").ok());
    EXPECT_EQ(generateKeyPair(key, "again").kind, ErrorKind::LocalFile) << "never overwrite a key";
    EXPECT_EQ(QFileInfo(QString::fromStdString(key)).permissions() & 0x0077, 0)
        << "the private key must be readable by its owner only";
    std::string line;
    ASSERT_TRUE(readPublicKeyLine(key, line).ok());
    EXPECT_EQ(line.rfind("ssh-ed25519 ", 0), 0u) << line;

    SshTarget t = target(sshd.writeKnownHosts());
    t.identityFile = key;
    EXPECT_EQ(SshSession(t).open(HostKeyPolicy::Refuse).kind, ErrorKind::AuthFailed)
        << "before installation the new key is refused";
}

TEST(SecretStores, MemoryStoreKeepsAndForgets)
{
    MemorySecretStore m;
    EXPECT_FALSE(m.secret("k", "?").has_value());
    m.remember("k", "s3cret");
    EXPECT_EQ(m.secret("k", "?").value_or(""), "s3cret");
    m.forget("k");
    EXPECT_FALSE(m.secret("k", "?").has_value()) << "a refused password must be forgotten";
}

TEST(SecretStores, PromptStoreAsksEachTimeUnlessTheSessionMayRemember)
{
    int asked = 0;
    auto ask = [&](const std::string &prompt) -> std::optional<std::string> {
        ++asked;
        EXPECT_NE(prompt.find("admin@"), std::string::npos);
        return std::string("pw");
    };
    PromptSecretStore each(ask, false);
    each.remember("k", "pw");
    each.secret("k", "Password for admin@x: ");
    each.secret("k", "Password for admin@x: ");
    EXPECT_EQ(asked, 2) << "without remembering, the password is asked each time";
    asked = 0;
    PromptSecretStore session(ask, true);
    session.secret("k", "Password for admin@x: ");
    session.remember("k", "pw");
    session.secret("k", "Password for admin@x: ");
    EXPECT_EQ(asked, 1) << "a password that worked is kept for the session";
    session.forget("k");
    session.secret("k", "Password for admin@x: ");
    EXPECT_EQ(asked, 2);
}
