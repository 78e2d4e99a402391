// Deployer against a real loopback sshd with a stand-in robot program (a shell script).
#include <gtest/gtest.h>

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QThread>

#include "ks/deploy/deployer.h"
#include "ks/deploy/ssh_keys.h"
#include "loopback_target.h"

using namespace ks::deploy;
using ks::test::LoopbackSshd;

namespace {

class DeployerTest : public ::testing::Test {
protected:
    void SetUp() override
    {
        ASSERT_EQ(sshd.error(), "") << "the loopback sshd must start";
        program = sshd.dir() + "/local-robot";
        QFile f(QString::fromStdString(program));
        f.open(QIODevice::WriteOnly);
        f.write(ks::test::fakeRobotScript());
    }

    DeployOptions options()
    {
        DeployOptions o = ks::test::loopbackDeployOptions(sshd);
        o.serialDevice = "/dev/ttyFAKE";
        return o;
    }

    std::string remoteFile(const std::string &name) const { return sshd.dir() + "/remote/" + name; }

    LoopbackSshd sshd;
    std::string program;
};

std::string readAll(const std::string &path)
{
    QFile f(QString::fromStdString(path));
    f.open(QIODevice::ReadOnly);
    return f.readAll().toStdString();
}

bool processRuns(int pid)
{
    QFile stat(QString("/proc/%1/stat").arg(pid));
    if (!stat.open(QIODevice::ReadOnly))
        return false;
    QByteArray s = stat.readAll();
    int close = s.lastIndexOf(')');
    return close > 0 && s.size() > close + 2 && s[close + 2] != 'Z';
}

} // namespace

TEST_F(DeployerTest, DeployStartsTheProgramStreamsItsLogAndStopStopsIt)
{
    Deployer d(options());
    std::string log;
    std::vector<DeployStep> steps;
    d.setLog([&](const std::string &t) { log += t; });
    d.setProgress([&](DeployStep s, double, const std::string &) {
        if (steps.empty() || steps.back() != s)
            steps.push_back(s);
    });
    Status st = d.deploy(program);
    ASSERT_TRUE(st.ok()) << st.describe();
    ASSERT_GT(d.remotePid(), 0);
    EXPECT_TRUE(processRuns(d.remotePid())) << "after deploy the program must be running";
    EXPECT_TRUE(QFileInfo(QString::fromStdString(remoteFile("kobuki-robot"))).isExecutable());
    EXPECT_EQ(readAll(remoteFile("kobuki-robot.pid")), std::to_string(d.remotePid()) + "\n")
        << "the PID file must hold the program's own PID";
    EXPECT_EQ(steps.front(), DeployStep::Connect);
    EXPECT_EQ(steps.back(), DeployStep::Running);

    ASSERT_TRUE(d.followLog(0.5).ok());
    EXPECT_NE(log.find("robot started: --serial /dev/ttyFAKE"), std::string::npos)
        << "the program's output must be streamed, with the serial device passed: " << log;
    EXPECT_NE(log.find("tick 3"), std::string::npos) << log;

    const int pid = d.remotePid();
    st = d.stop();
    ASSERT_TRUE(st.ok()) << st.describe();
    EXPECT_FALSE(processRuns(pid)) << "Stop must end the program";
    EXPECT_NE(log.find("SIGTERM: wheels zeroed"), std::string::npos)
        << "Stop must be a SIGTERM the program can handle, and its last words streamed: " << log;
    EXPECT_EQ(d.stop().kind, ErrorKind::NotRunning) << "a second Stop reports that nothing runs";
}

TEST_F(DeployerTest, RedeployStopsTheInstanceItStartedBefore)
{
    Deployer first(options());
    ASSERT_TRUE(first.deploy(program).ok());
    const int oldPid = first.remotePid();
    Deployer second(options());   // e.g. the IDE restarted: only the PID file knows
    Status st = second.deploy(program);
    ASSERT_TRUE(st.ok()) << st.describe();
    EXPECT_FALSE(processRuns(oldPid)) << "the previous instance must be stopped before the new start";
    EXPECT_TRUE(processRuns(second.remotePid()));
    bool running = false;
    ASSERT_TRUE(first.isRunning(running).ok());
    EXPECT_TRUE(running) << "any deployer of the target sees the running instance by its PID file";
    EXPECT_TRUE(second.stop().ok());
}

TEST_F(DeployerTest, EmergencyStopKillsAndSendsZeroSpeedThroughTheProgram)
{
    Deployer d(options());
    std::string log;
    d.setLog([&](const std::string &t) { log += t; });
    ASSERT_TRUE(d.deploy(program).ok());
    const int pid = d.remotePid();
    Status st = d.emergencyStop();
    ASSERT_TRUE(st.ok()) << st.describe();
    EXPECT_FALSE(processRuns(pid)) << "e-stop must kill the program";
    EXPECT_EQ(log.find("SIGTERM"), std::string::npos) << "e-stop is SIGKILL, not a polite stop";
    EXPECT_NE(readAll(remoteFile("kobuki-robot.estop.log")).find("zero speed sent on /dev/ttyFAKE"),
              std::string::npos)
        << "after the kill the program's --stop-only mode must send zero speed on the serial device";
}

TEST_F(DeployerTest, ProgramThatExitsAtOnceIsReportedWithItsOutput)
{
    QFile f(QString::fromStdString(program));
    f.open(QIODevice::WriteOnly | QIODevice::Truncate);
    f.write("#!/bin/sh\necho 'cannot open /dev/ttyFAKE: No such file or directory'\nexit 1\n");
    f.close();
    Deployer d(options());
    Status st = d.deploy(program);
    ASSERT_EQ(st.kind, ErrorKind::ProgramExited) << st.describe();
    EXPECT_NE(st.message.find("cannot open /dev/ttyFAKE"), std::string::npos)
        << "the user must see why it exited: " << st.message;
}

TEST_F(DeployerTest, PreflightReportsAFullDiskAndAMissingFolder)
{
    DeployOptions o = options();
    o.reserve_KiB = uint64_t(1) << 40;   // more than any disk here
    Deployer full(o);
    Status st = full.deploy(program);
    ASSERT_EQ(st.kind, ErrorKind::DiskFull) << st.describe();
    EXPECT_NE(st.message.find("KiB free"), std::string::npos) << st.message;
    EXPECT_FALSE(QFileInfo::exists(QString::fromStdString(remoteFile("kobuki-robot"))))
        << "nothing is uploaded when it does not fit";

    o = options();
    o.remoteDir = sshd.dir() + "/typo-folder";
    o.createRemoteDir = false;
    Deployer missing(o);
    st = missing.deploy(program);
    ASSERT_EQ(st.kind, ErrorKind::MissingRemoteDir) << st.describe();
    EXPECT_NE(st.message.find("typo-folder"), std::string::npos) << st.message;
}

TEST_F(DeployerTest, ListsTheTargetsSerialDevices)
{
    Deployer d(options());
    std::vector<std::string> devices;
    ASSERT_TRUE(d.listSerialDevices(devices).ok());
    QStringList expected;
    for (const char *pattern : {"ttyS*", "ttyUSB*", "ttyACM*"})
        for (const QString &e : QDir("/dev").entryList({pattern}, QDir::System | QDir::Files | QDir::Readable | QDir::Writable | QDir::NoDotAndDotDot, QDir::Name))
            expected << "/dev/" + e;
    std::vector<std::string> sortedGot = devices;
    std::sort(sortedGot.begin(), sortedGot.end());
    std::vector<std::string> sortedWant;
    for (const QString &e : expected)
        sortedWant.push_back(e.toStdString());
    std::sort(sortedWant.begin(), sortedWant.end());
    EXPECT_EQ(sortedGot, sortedWant) << "every /dev/ttyS*, ttyUSB*, ttyACM* of the target is listed";
}

TEST_F(DeployerTest, InstalledPublicKeyLetsTheNewKeyLogIn)
{
    const std::string key = sshd.dir() + "/student_key";
    ASSERT_TRUE(generateKeyPair(key, "student@laptop").ok());
    std::string line;
    ASSERT_TRUE(readPublicKeyLine(key, line).ok());
    Deployer admin(options());
    ASSERT_TRUE(admin.installPublicKey(line, sshd.authorizedKeys()).ok());
    ASSERT_TRUE(admin.installPublicKey(line, sshd.authorizedKeys()).ok());
    const std::string keys = readAll(sshd.authorizedKeys());
    EXPECT_EQ(keys.find(line), keys.rfind(line)) << "installing twice must add the key once";

    DeployOptions o = options();
    o.target.identityFile = key;
    Deployer student(o);
    Status st = student.open();
    EXPECT_TRUE(st.ok()) << "the installed key must log in: " << st.describe();
}

TEST_F(DeployerTest, ExtraFilesSuchAsTheFpgaBitfileAreUploadedBesideTheProgram)
{
    const std::string bitfile = sshd.dir() + "/NiFpga_Test.lvbitx";
    {
        QFile f(QString::fromStdString(bitfile));
        f.open(QIODevice::WriteOnly);
        f.write("<Bitfile>test</Bitfile>\n");
    }
    DeployOptions o = options();
    o.extraFiles = {bitfile};
    Deployer d(o);
    ASSERT_TRUE(d.deploy(program).ok());
    EXPECT_EQ(readAll(remoteFile("NiFpga_Test.lvbitx")), "<Bitfile>test</Bitfile>\n")
        << "the bitfile must arrive in the program's folder, where NI's library opens it";
    EXPECT_TRUE(d.stop().ok());

    o.extraFiles = {sshd.dir() + "/missing.lvbitx"};
    Deployer missing(o);
    Status st = missing.deploy(program);
    EXPECT_EQ(st.kind, ErrorKind::LocalFile) << st.describe();
    EXPECT_NE(st.message.find("missing.lvbitx"), std::string::npos) << "the message names the file: " << st.message;
}
