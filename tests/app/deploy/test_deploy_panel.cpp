// test_deploy_panel.cpp - the Deploy dock end to end: loopback sshd, ARM build under qemu, virtual Kobuki, host keys.
#include "gui_test_support.h"

#include "gui/deploy_panel.h"
#include "gui/diagnostics_panel.h"
#include "gui/main_window.h"
#include "gui/sim_view.h"
#include "gui/virtual_kobuki_run.h"
#include "gui/world_document.h"

#include <gtest/gtest.h>

#include <QApplication>
#include <QDir>
#include <QDockWidget>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QPushButton>
#include <QSpinBox>
#include <QWheelEvent>
#include <QTest>
#include <QThread>

#include <cmath>
#include <optional>
#include <cstdio>

#include "hil_helpers.h"
#include "ks/deploy/deploy_job.h"
#include "ks/deploy/toolchain.h"
#include "loopback_sshd.h"

using namespace ks::app;
using ks::app::test::readText;
using ks::app::test::waitFor;
using ks::deploy::ErrorKind;

namespace {

/** A process is alive when /proc/PID/stat exists and its state is not zombie/dead. */
bool alive(int pid)
{
    const QString stat = readText(QStringLiteral("/proc/%1/stat").arg(pid));
    if (stat.isEmpty())
        return false;
    const int close = int(stat.lastIndexOf(')'));
    const QChar state = close > 0 && close + 2 < stat.size() ? stat[close + 2] : QChar('X');
    return state != 'Z' && state != 'X';
}

struct PanelFixture {
    PanelFixture()
    {
        window = ks::app::test::makeTestWindow();
        EXPECT_TRUE(window->newFromTemplate(dir.filePath("ws")));
        panel = window->deployPanel();
        panel->setPasswordAsker([](const QString &prompt) -> std::optional<QString> {
            ADD_FAILURE() << "no password must be asked for in this test: " << prompt.toStdString();
            return std::nullopt;
        });
        EXPECT_EQ(sshd.error(), "") << "the loopback sshd must start";
        remote = QString::fromStdString(sshd.dir()) + "/remote";
        QDir().mkpath(remote);
        panel->setField("host", "127.0.0.1");
        panel->setField("port", sshd.port());
        panel->setField("user", "root");
        panel->setField("identity", QString::fromStdString(sshd.identity()));
        panel->setField("knownHosts", QString::fromStdString(sshd.writeKnownHosts()));
        panel->setField("remoteDir", remote);
    }
    /** Waits until the panel is idle; fails with the panel's error and log otherwise. */
    bool waitIdle(int ms)
    {
        return waitFor([&] { return !panel->busy(); }, ms);
    }
    std::string context() const
    {
        return "\n  error: " + panel->lastError().toStdString() + "\n  log:\n" + panel->logText().toStdString();
    }
    QTemporaryDir dir;
    std::unique_ptr<MainWindow> window;
    DeployPanel *panel = nullptr;
    ks::test::LoopbackSshd sshd;
    QString remote;
};

/** With KS_DEPLOY_SCREENSHOTS=DIR set, saves the window with the Deploy dock in front (docs). */
void maybeScreenshot(MainWindow &window, const QString &name)
{
    const QString dir = qEnvironmentVariable("KS_DEPLOY_SCREENSHOTS");
    if (dir.isEmpty())
        return;
    if (auto *dock = window.findChild<QDockWidget *>("deployDock")) {
        dock->show();
        dock->raise();
        window.resizeDocks({dock}, {380}, Qt::Vertical);
    }
    if (auto *plots = window.findChild<QDockWidget *>("plotsDock"))
        plots->hide();   // the whole width for the Deploy dock
    QTest::qWait(300);
    window.grab().save(dir + "/" + name);
    window.deployPanel()->grab().save(dir + "/" + QString(name).replace(".png", "_panel.png"));
}

ks::sim::VirtualKobukiConfig vkConfig(const std::string &link)
{
    ks::sim::VirtualKobukiConfig cfg;
    ks::sim::Diagnostics d;
    cfg.world = *ks::sim::resolveWorld("empty", d);
    cfg.sim.useWorldPresses = false;
    cfg.linkPath = link;
    cfg.maxWait_s = 90;
    return cfg;
}

} // namespace

TEST(DeployPanel, DeploysTheTemplateStreamsItsLogAndStopAndEstopLeaveZeroSpeed)
{
    PanelFixture f;
    const auto arm = ks::deploy::defaultToolchain();
    ASSERT_TRUE(arm.valid()) << "the ARM cross compiler (gcc-arm-linux-gnueabi) must be installed";
    const std::string link = f.sshd.dir() + "/kobuki";
    ks::test::VirtualKobukiThread vk(vkConfig(link));
    ASSERT_EQ(vk.start(), "") << "the virtual Kobuki must open its pty";
    f.panel->setField("compiler", QString::fromStdString(arm.compiler));
    f.panel->setField("runPrefix", "qemu-arm -cpu cortex-a9");
    f.panel->setField("serial", QString::fromStdString(link));

    auto *deploy = f.panel->findChild<QPushButton *>("deployButton");
    ASSERT_NE(deploy, nullptr);
    QTest::mouseClick(deploy, Qt::LeftButton);
    ASSERT_TRUE(waitFor([&] { return f.panel->remoteRunning(); }, 120000))
        << "one click on Deploy must build, upload and start the program on the loopback target" << f.context();
    std::printf("[ figures  ] panel click -> running %.2f s (build %s; connect %s; upload %s; start %s)\n",
                f.panel->clickToRunning_s(), f.panel->stepStatus("build").toStdString().c_str(),
                f.panel->stepStatus("connect").toStdString().c_str(),
                f.panel->stepStatus("upload").toStdString().c_str(),
                f.panel->stepStatus("start").toStdString().c_str());
    EXPECT_FALSE(f.panel->stepStatus("running").isEmpty()) << "the Running step must be shown";
    ASSERT_TRUE(waitFor([&] { return f.panel->logText().contains("kobuki-robot: serial"); }, 20000))
        << "the program's remote log must stream into the panel" << f.context();
    ASSERT_TRUE(waitFor([&] { return vk.vk.connected(); }, 20000))
        << "the deployed ARM program must talk to the virtual Kobuki" << f.context();

    const int pid = readText(f.remote + "/kobuki-robot.pid").trimmed().toInt();
    ASSERT_GT(pid, 0) << "the target must have a PID file for the running program";
    QTest::qWait(300);
    const ks::sim::Pose start = vk.vk.latestRow().pose;
    vk.vk.press(0);
    ASSERT_TRUE(waitFor([&] { return ks::test::distance(vk.vk.latestRow().pose, start) > 0.05; }, 10000))
        << "after Play the deployed controller must drive the virtual Kobuki" << f.context();

    // A second click while it runs: the runtime objects are cached, the old instance is stopped.
    QTest::mouseClick(deploy, Qt::LeftButton);
    ASSERT_TRUE(waitFor([&] { return f.panel->clickToRunning_s() > 0 && !f.panel->busy(); }, 60000))
        << "deploying again must replace the running program" << f.context();
    ASSERT_TRUE(f.panel->remoteRunning()) << f.context();
    std::printf("[ figures  ] panel click -> running again %.2f s (build %s; stop previous %s)\n",
                f.panel->clickToRunning_s(), f.panel->stepStatus("build").toStdString().c_str(),
                f.panel->stepStatus("stop-previous").toStdString().c_str());
    const int pid2 = readText(f.remote + "/kobuki-robot.pid").trimmed().toInt();
    EXPECT_NE(pid2, pid) << "the new deploy must start a new process";
    EXPECT_FALSE(alive(pid)) << "deploying again must stop the previous instance (PID " << pid << ")";
    QTest::qWait(1000);
    maybeScreenshot(*f.window, "deploy_running.png");

    auto driveAfterPlay = [&](const char *when) {
        QTest::qWait(300);
        const ks::sim::Pose from = vk.vk.latestRow().pose;
        vk.vk.press(0);
        EXPECT_TRUE(waitFor([&] { return ks::test::distance(vk.vk.latestRow().pose, from) > 0.03; }, 10000))
            << "after Play the program must drive the virtual Kobuki (" << when << ")" << f.context();
    };
    driveAfterPlay("after the second deploy");

    f.panel->stopProgram();
    ASSERT_TRUE(waitFor([&] { return !f.panel->busy() && !f.panel->remoteRunning(); }, 20000))
        << "Stop must finish" << f.context();
    EXPECT_EQ(f.panel->lastError(), "") << "Stop must succeed" << f.context();
    EXPECT_FALSE(alive(pid2)) << "after Stop the program (PID " << pid2 << ") must be gone";
    EXPECT_TRUE(f.panel->logText().contains("stopped")) << f.context();
    QTest::qWait(200);
    EXPECT_EQ(vk.vk.latestCommand().speed_mm_s, 0) << "after Stop the last command must be zero speed";

    // Once more, then the E-stop: SIGKILL, and the zero-speed command comes from --stop-only.
    QTest::mouseClick(deploy, Qt::LeftButton);
    ASSERT_TRUE(waitFor([&] { return f.panel->clickToRunning_s() > 0 && !f.panel->busy(); }, 60000)) << f.context();
    const int pid3 = readText(f.remote + "/kobuki-robot.pid").trimmed().toInt();
    driveAfterPlay("before the e-stop");
    ASSERT_NE(vk.vk.latestCommand().speed_mm_s, 0) << "the robot must be driving before the e-stop";
    auto *estop = f.panel->findChild<QPushButton *>("estopButton");
    ASSERT_NE(estop, nullptr);
    QTest::mouseClick(estop, Qt::LeftButton);
    ASSERT_TRUE(waitFor([&] { return !f.panel->busy() && !f.panel->remoteRunning(); }, 20000))
        << "the e-stop must finish" << f.context();
    EXPECT_EQ(f.panel->lastError(), "") << "the e-stop must succeed" << f.context();
    EXPECT_FALSE(alive(pid3)) << "after the e-stop the program (PID " << pid3 << ") must be gone";
    QTest::qWait(200);
    ASSERT_TRUE(vk.finish()) << vk.error();
    ASSERT_FALSE(vk.vk.commands().empty());
    EXPECT_EQ(vk.vk.commands().back().speed_mm_s, 0)
        << "the last command the virtual Kobuki saw after the e-stop must be zero speed";
}

TEST(DeployPanel, CompileErrorsOfTheRobotBuildGoToTheDiagnosticsPanel)
{
    PanelFixture f;
    const QString controller = f.dir.filePath("ws/kobukiNavigationStatechart.c");
    QString text = readText(controller);
    const int badLine = int(text.count('\n')) + 1;
    ks::app::test::writeText(controller, text + "int brokenOnPurpose = ;\n");   // a syntax error
    ASSERT_TRUE(f.window->openController(controller));
    f.panel->setField("compiler", QString::fromStdString(ks::deploy::hostToolchain().compiler));
    f.window->deployToRobot();
    ASSERT_TRUE(waitFor([&] { return f.panel->lastErrorKind() != 0; }, 60000))
        << "a broken controller must fail the build" << f.context();
    EXPECT_EQ(f.panel->lastErrorKind(), int(ErrorKind::CompileFailed)) << f.context();
    EXPECT_FALSE(f.panel->remoteRunning()) << "nothing may be deployed after a failed build";
    const auto &diags = f.window->diagnosticsPanel()->diagnostics();
    ASSERT_FALSE(diags.empty()) << "the compiler's messages must be listed in the diagnostics panel";
    EXPECT_EQ(diags.front().line, badLine) << "the first diagnostic must point at the broken line";
    EXPECT_EQ(QFileInfo(QString::fromStdString(diags.front().file)).fileName().toStdString(),
              "kobukiNavigationStatechart.c");
    EXPECT_TRUE(f.panel->stepStatus("connect").isEmpty()) << "the deploy must not connect after a failed build";
}

TEST(DeployPanel, UnknownHostKeyAsksWithTheFingerprintAndOnlyAnAcceptedKeyConnects)
{
    PanelFixture f;
    const QString knownHosts = QString::fromStdString(f.sshd.dir()) + "/panel_known_hosts";
    f.panel->setField("knownHosts", knownHosts);
    QStringList asked;
    bool answer = false;
    f.panel->setHostKeyAsker([&](const QString &target, const QString &fingerprint) {
        asked << target + " " + fingerprint;
        return answer;
    });
    f.panel->listSerialDevices();
    ASSERT_TRUE(f.waitIdle(20000)) << "the first contact must end" << f.context();
    ASSERT_EQ(asked.size(), 1) << "an unknown host key must be asked about once" << f.context();
    EXPECT_TRUE(asked[0].endsWith(QString::fromStdString(f.sshd.hostFingerprint())))
        << "the question must show the server's SHA256 fingerprint: " << asked[0].toStdString();
    EXPECT_EQ(f.panel->lastErrorKind(), int(ErrorKind::HostKeyUnknown)) << "a rejected key must not connect";
    EXPECT_FALSE(QFile::exists(knownHosts) && readText(knownHosts).contains("ssh-ed25519"))
        << "a rejected key must not be recorded";

    answer = true;
    f.panel->listSerialDevices();
    ASSERT_TRUE(f.waitIdle(20000)) << f.context();
    EXPECT_EQ(asked.size(), 2);
    EXPECT_EQ(f.panel->lastError(), "") << "an accepted key must connect" << f.context();
    EXPECT_TRUE(f.panel->logText().contains("serial devices") || f.panel->logText().contains("no serial devices"))
        << f.context();
    EXPECT_TRUE(readText(knownHosts).contains("ssh-ed25519")) << "the accepted key must be recorded";

    f.panel->listSerialDevices();
    ASSERT_TRUE(f.waitIdle(20000)) << f.context();
    EXPECT_EQ(asked.size(), 2) << "a recorded key must not be asked about again";
}

TEST(DeployPanel, ChangedHostKeyIsRefusedExplainedAndForgettingIsGuarded)
{
    PanelFixture f;
    // known_hosts holds another key for this host:port, as after re-imaging the myRIO.
    const QString other = QString::fromStdString(f.sshd.dir()) + "/other_hostkey";
    int rc = 0;
    ks::test::runProgram("ssh-keygen", {"-q", "-t", "ed25519", "-N", "", "-f", other}, &rc);
    ASSERT_EQ(rc, 0);
    const QStringList pub = readText(other + ".pub").trimmed().split(' ');
    const QString knownHosts = QString::fromStdString(f.sshd.dir()) + "/changed_known_hosts";
    ks::app::test::writeText(knownHosts, QStringLiteral("[127.0.0.1]:%1 %2 %3\n").arg(f.sshd.port()).arg(pub[0], pub[1]));
    f.panel->setField("knownHosts", knownHosts);
    QStringList warnings;
    f.panel->setNotifier([&](const QString &title, const QString &message) { warnings << title + ": " + message; });
    int hostKeyQuestions = 0;
    f.panel->setHostKeyAsker([&](const QString &, const QString &) { return ++hostKeyQuestions > 0; });

    f.panel->listSerialDevices();
    ASSERT_TRUE(f.waitIdle(20000)) << f.context();
    EXPECT_EQ(f.panel->lastErrorKind(), int(ErrorKind::HostKeyChanged)) << "a changed key must be refused" << f.context();
    ASSERT_EQ(warnings.size(), 1) << "the refusal must be explained in a dialog";
    EXPECT_TRUE(warnings[0].contains("re-imaged")) << warnings[0].toStdString();
    EXPECT_TRUE(warnings[0].contains(QString::fromStdString(f.sshd.hostFingerprint()))) << warnings[0].toStdString();
    EXPECT_EQ(hostKeyQuestions, 0) << "a changed key must never be offered for acceptance";

    QStringList confirms;
    bool confirm = false;
    f.panel->setConfirmer([&](const QString &title, const QString &) {
        confirms << title;
        return confirm;
    });
    const QString before = readText(knownHosts);
    f.panel->forgetOldHostKey();
    ASSERT_EQ(confirms.size(), 1) << "forgetting the old key must ask first";
    EXPECT_EQ(readText(knownHosts), before) << "answering no must leave known_hosts alone";
    confirm = true;
    f.panel->forgetOldHostKey();
    EXPECT_FALSE(readText(knownHosts).contains(pub[1])) << "answering yes must remove the old key";

    f.panel->listSerialDevices();
    ASSERT_TRUE(f.waitIdle(20000)) << f.context();
    EXPECT_EQ(hostKeyQuestions, 1) << "after forgetting, the new key is asked about like an unknown one";
    EXPECT_EQ(f.panel->lastError(), "") << f.context();
}

TEST(DeployPanel, ErrorsNameTheProblemUnreachableHostAndMissingRemoteFolder)
{
    PanelFixture f;
    f.panel->setField("port", ks::test::closedLoopbackPort());
    f.panel->listSerialDevices();
    ASSERT_TRUE(f.waitIdle(20000)) << "an unreachable host must fail within the timeout" << f.context();
    EXPECT_EQ(f.panel->lastErrorKind(), int(ErrorKind::Unreachable)) << f.context();
    EXPECT_TRUE(f.panel->lastError().contains("refused")) << f.context();

    f.panel->setField("port", f.sshd.port());
    f.panel->setField("remoteDir", f.remote + "/no/such/folder");
    f.panel->setField("compiler", QString::fromStdString(ks::deploy::hostToolchain().compiler));
    f.window->deployToRobot();
    ASSERT_TRUE(waitFor([&] { return !f.panel->busy() && f.panel->lastErrorKind() != 0; }, 60000)) << f.context();
    EXPECT_EQ(f.panel->lastErrorKind(), int(ErrorKind::MissingRemoteDir)) << f.context();
    EXPECT_TRUE(f.panel->lastError().contains("no/such/folder")) << "the message must name the folder" << f.context();
}

TEST(DeployPanel, AKeyTheTargetDoesNotKnowIsARefusedLogin)
{
    PanelFixture f;
    const QString key = f.dir.filePath("unknown_key");
    int rc = 0;
    ks::test::runProgram("ssh-keygen", {"-q", "-t", "ed25519", "-N", "", "-f", key}, &rc);
    ASSERT_EQ(rc, 0);
    f.panel->setField("identity", key);
    f.panel->setField("usePassword", false);
    f.panel->listSerialDevices();
    ASSERT_TRUE(f.waitIdle(20000)) << f.context();
    EXPECT_EQ(f.panel->lastErrorKind(), int(ErrorKind::AuthFailed)) << f.context();
    EXPECT_TRUE(f.panel->lastError().contains("refused the login")) << f.context();
    EXPECT_TRUE(f.panel->lastError().contains("install your public key")) << "the hint says how to fix it";
}

TEST(DeployPanel, APasswordIsAskedOnTheGuiThreadAndARefusedOneIsNotKept)
{
    PanelFixture f;
    ks::test::LoopbackSshd passwordSshd(true, true);
    ASSERT_EQ(passwordSshd.error(), "");
    const QString key = f.dir.filePath("not_installed");
    int rc = 0;
    ks::test::runProgram("ssh-keygen", {"-q", "-t", "ed25519", "-N", "", "-f", key}, &rc);
    ASSERT_EQ(rc, 0);
    f.panel->setField("port", passwordSshd.port());
    f.panel->setField("knownHosts", QString::fromStdString(passwordSshd.writeKnownHosts()));
    f.panel->setField("identity", key);   // not on the target: the login falls back to a password
    f.panel->setField("usePassword", true);
    QStringList prompts;
    bool onGuiThread = false;
    f.panel->setPasswordAsker([&](const QString &prompt) -> std::optional<QString> {
        prompts << prompt;
        onGuiThread = QThread::currentThread() == f.panel->thread();
        return QString("not-the-password");
    });
    f.panel->listSerialDevices();
    ASSERT_TRUE(f.waitIdle(30000)) << f.context();
    ASSERT_EQ(prompts.size(), 1) << "the password must be asked once" << f.context();
    EXPECT_TRUE(prompts[0].contains(QString("root@127.0.0.1:%1").arg(passwordSshd.port()))) << prompts[0].toStdString();
    EXPECT_TRUE(onGuiThread) << "the password dialog must run on the GUI thread, not the worker";
    EXPECT_EQ(f.panel->lastErrorKind(), int(ErrorKind::AuthFailed)) << f.context();
    EXPECT_TRUE(f.panel->lastError().contains("a password")) << "the error says a password was tried" << f.context();

    f.panel->listSerialDevices();
    ASSERT_TRUE(f.waitIdle(30000)) << f.context();
    EXPECT_EQ(prompts.size(), 2) << "a refused password must not be kept (it is asked again)";
    const QString settings = readText(f.dir.filePath("ws/kobuki-studio.json"));
    EXPECT_FALSE(settings.contains("not-the-password")) << "a password never reaches the settings";
}

TEST(DeployPanel, TargetSettingsAreSavedInTheWorkspaceWithoutAPasswordAndComeBack)
{
    PanelFixture f;
    f.panel->setField("host", "10.0.0.9");
    f.panel->setField("serial", "/dev/ttyS2");
    const QString json = readText(f.dir.filePath("ws/kobuki-studio.json"));
    EXPECT_TRUE(json.contains("10.0.0.9")) << "the target is saved in the workspace: " << json.toStdString();
    const QJsonObject saved = QJsonDocument::fromJson(json.toUtf8()).object().value("deploy").toObject();
    EXPECT_EQ(saved.value("host").toString(), "10.0.0.9");
    for (const QString &k : saved.keys())
        EXPECT_NE(k.toLower(), "password") << "no password is ever saved: " << json.toStdString();

    auto other = ks::app::test::makeTestWindow();
    EXPECT_EQ(other->deployPanel()->settings().value("host").toString(), "172.22.11.2")
        << "a new window starts with the myRIO's USB address";
    ASSERT_TRUE(other->openController(f.dir.filePath("ws/kobukiNavigationStatechart.c")));
    EXPECT_EQ(other->deployPanel()->settings().value("host").toString(), "10.0.0.9")
        << "opening the workspace brings its deploy target back";
    EXPECT_EQ(other->deployPanel()->settings().value("serial").toString(), "/dev/ttyS2");
}

TEST(DeployPanel, GenerateKeyPairMakesAnEd25519KeyAndSelectsIt)
{
    PanelFixture f;
    const QString key = f.dir.filePath("keys/id_test");
    QDir().mkpath(f.dir.filePath("keys"));
    f.panel->setField("identity", key);
    f.panel->generateKeyPair();
    ASSERT_TRUE(QFileInfo::exists(key)) << f.context();
    EXPECT_TRUE(readText(key + ".pub").startsWith("ssh-ed25519 ")) << "the public key must be ed25519";
    EXPECT_EQ(QFileInfo(key).permissions() & (QFile::ReadGroup | QFile::ReadOther), 0)
        << "the private key must be readable by its owner only";
    EXPECT_EQ(f.panel->settings().value("identity").toString(), key);
    EXPECT_FALSE(f.panel->settings().contains("password")) << "no password is ever in the settings";
}

TEST(DeployPanel, VirtualKobukiButtonDrivesTheSimulatedRobotAfterPlayAndStopLeavesZeroSpeed)
{
    PanelFixture f;
    ASSERT_TRUE(f.window->selectWorld("empty"));
    f.window->runOnVirtualKobuki();
    VirtualKobukiRun *run = f.panel->virtualRun();
    ASSERT_TRUE(waitFor([&] { return run->connected(); }, 60000))
        << "the host build of the template must start talking to the virtual Kobuki" << f.context();
    QTest::qWait(300);
    const ks::sim::Pose start = run->latestRow().pose;
    EXPECT_EQ(run->latestCommand().speed_mm_s, 0) << "before Play the robot must stand still";
    ks::app::test::clickPlay(f.panel->virtualView());
    ASSERT_TRUE(waitFor([&] { return ks::test::distance(run->latestRow().pose, start) > 0.05; }, 10000))
        << "after Play (B0 on the panel's view) the simulated robot must move" << f.context();
    EXPECT_GT(ks::test::distance(f.panel->virtualView()->row().pose, start), 0.02)
        << "the panel's view must show the robot where the virtual Kobuki is";
    EXPECT_TRUE(f.panel->logText().contains("kobuki-robot")) << "the program's output must stream" << f.context();
    if (!qEnvironmentVariableIsEmpty("KS_DEPLOY_SCREENSHOTS"))
        QTest::qWait(4000);   // a side and a turn of the square for the picture
    maybeScreenshot(*f.window, "deploy_virtual_kobuki.png");

    f.panel->stopVirtualKobuki();
    ASSERT_TRUE(waitFor([&] { return !run->isActive(); }, 10000)) << "Stop must end the run" << f.context();
    EXPECT_EQ(run->latestCommand().speed_mm_s, 0) << "Stop must leave a zero-speed last command" << f.context();
    EXPECT_TRUE(f.panel->logText().contains("speed 0 mm/s")) << f.context();
}

// Scrolling over the Deploy form must not change a spin box the pointer happens to be on.
TEST(DeployPanel, TheMouseWheelOverTheFormLeavesItsSpinBoxesAlone)
{
    ks::app::test::ensureApp();
    auto wheelUp = [](QWidget *w) {
        const QPointF at(w->width() / 2.0, w->height() / 2.0);
        QWheelEvent ev(at, w->mapToGlobal(at), QPoint(), QPoint(0, 120), Qt::NoButton, Qt::NoModifier,
                       Qt::NoScrollPhase, false);
        QApplication::sendEvent(w, &ev);
    };
    QSpinBox plain;   // the control: an ordinary spin box does take the wheel without focus
    plain.setRange(1, 120);
    plain.setValue(30);
    plain.show();
    wheelUp(&plain);
    ASSERT_NE(plain.value(), 30) << "this platform delivers no wheel events to spin boxes: the test proves nothing";

    auto window = ks::app::test::makeTestWindow();
    auto *timeout = window->deployPanel()->findChild<QSpinBox *>(QStringLiteral("deployTimeout"));
    ASSERT_NE(timeout, nullptr);
    if (auto *dock = window->findChild<QDockWidget *>("deployDock")) {
        dock->show();
        dock->raise();
    }
    QApplication::processEvents();
    const int before = timeout->value();
    window->setFocus();
    wheelUp(timeout);
    EXPECT_EQ(timeout->value(), before) << "the wheel changed the Timeout of a form the student was only scrolling";
}

TEST(DeployPanel, WithTheStatechartTabInFrontDeployRunsTheChartsGeneratedC)
{
    // The workspace's controller is the template (drives forward after Play); the chart beside it
    // drives backwards in DRIVE. What the virtual Kobuki is told proves which one was deployed.
    PanelFixture f;
    const auto arm = ks::deploy::defaultToolchain();
    ASSERT_TRUE(arm.valid()) << "the ARM cross compiler (gcc-arm-linux-gnueabi) must be installed";
    QString xml = readText(QStringLiteral(KS_TEST_SOURCE_DIR "/resources/charts/template.scxml"));
    const QString forward = QStringLiteral("<ks:during>leftWheelSpeed = 100;\nrightWheelSpeed = 100;</ks:during>");
    ASSERT_TRUE(xml.contains(forward)) << "the template chart's DRIVE moved";
    xml.replace(forward, QStringLiteral("<ks:during>leftWheelSpeed = -100;\nrightWheelSpeed = -100;</ks:during>"));
    const QString chart = f.dir.filePath("ws/backwards.scxml");
    ks::app::test::writeText(chart, xml);
    const QString handWritten = readText(f.dir.filePath("ws/kobukiNavigationStatechart.c"));
    ASSERT_FALSE(handWritten.isEmpty());
    ASSERT_TRUE(f.window->openDocument(chart));
    ASSERT_EQ(f.window->chartPath(), chart);

    const std::string link = f.sshd.dir() + "/kobuki";
    ks::test::VirtualKobukiThread vk(vkConfig(link));
    ASSERT_EQ(vk.start(), "") << "the virtual Kobuki must open its pty";
    f.panel->setField("compiler", QString::fromStdString(arm.compiler));
    f.panel->setField("runPrefix", "qemu-arm -cpu cortex-a9");
    f.panel->setField("serial", QString::fromStdString(link));
    auto *deploy = f.panel->findChild<QPushButton *>("deployButton");
    ASSERT_NE(deploy, nullptr);
    QTest::mouseClick(deploy, Qt::LeftButton);
    ASSERT_TRUE(waitFor([&] { return f.panel->remoteRunning(); }, 180000))
        << "Deploy of the chart must build, upload and start it on the loopback target" << f.context();
    const QString generated = f.dir.filePath("ws/generated/kobukiNavigationStatechart.c");
    ASSERT_TRUE(QFileInfo::exists(generated)) << "the chart's C was not generated beside it";
    EXPECT_TRUE(readText(generated).contains("leftWheelSpeed = -100;"));
    EXPECT_EQ(readText(f.dir.filePath("ws/kobukiNavigationStatechart.c")), handWritten)
        << "the workspace's hand-written controller must be untouched";
    ASSERT_TRUE(waitFor([&] { return vk.vk.connected(); }, 30000))
        << "the deployed ARM program must talk to the virtual Kobuki" << f.context();
    QTest::qWait(300);
    vk.vk.press(0);
    // The first motion after Play: straight backwards (radius 0) is the chart; the template drives
    // forward for 2.5 s first. (latestCommand is safe while the virtual Kobuki's thread runs.)
    ks::sim::ReceivedCommand first;
    ASSERT_TRUE(waitFor([&] {
        first = vk.vk.latestCommand();
        return first.speed_mm_s != 0;
    }, 20000)) << "after Play the deployed chart must drive" << f.context();
    EXPECT_LT(first.speed_mm_s, 0) << "the deployed program drove forward: the template, not the chart";
    EXPECT_EQ(first.radius_mm, 0) << "straight backwards expected";
    if (qEnvironmentVariableIsSet("KS_DEPLOY_SCREENSHOTS")) {   // docs/statecharts.md, at the laptop size
        f.window->resize(1280, 720);
        maybeScreenshot(*f.window, "chart_deploy.png");
    }
    f.panel->stopProgram();
    ASSERT_TRUE(waitFor([&] { return !f.panel->busy() && !f.panel->remoteRunning(); }, 20000)) << f.context();
    ASSERT_TRUE(vk.finish()) << vk.error();
}
