// DeployJob on a worker thread: the signals a deploy panel sees, against the loopback sshd.
#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QEventLoop>
#include <QFile>
#include <QThread>
#include <QTimer>

#include "ks/deploy/deploy_job.h"
#include "loopback_target.h"

using namespace ks::deploy;

namespace {

QCoreApplication &app()
{
    static int argc = 1;
    static char name[] = "ks_deploy_tests";
    static char *argv[] = {name, nullptr};
    static QCoreApplication instance(argc, argv);
    return instance;
}

struct Finished {
    QString action;
    bool ok = false;
    int kind = 0;
    QString message, fingerprint;
};

/** Runs the event loop until `action` finished (or timeout_ms); returns its report. */
Finished waitFinished(DeployJob &job, const QString &action, int timeout_ms)
{
    Finished f;
    QEventLoop loop;
    auto c = QObject::connect(&job, &DeployJob::finished, &loop,
                              [&](const QString &a, bool ok, int kind, const QString &msg,
                                  const QString &, const QString &fp) {
                                  if (a != action)
                                      return;
                                  f = {a, ok, kind, msg, fp};
                                  loop.quit();
                              });
    QTimer::singleShot(timeout_ms, &loop, &QEventLoop::quit);
    loop.exec();
    QObject::disconnect(c);
    return f;
}

} // namespace

TEST(DeployJob, PanelFlowUnknownHostKeyThenDeployLogAndStopOnAWorkerThread)
{
    app();
    ks::test::LoopbackSshd sshd;
    ASSERT_EQ(sshd.error(), "");
    const QString program = QString::fromStdString(sshd.dir() + "/robot");
    {
        QFile f(program);
        f.open(QIODevice::WriteOnly);
        f.write(ks::test::fakeRobotScript());
    }
    // An empty known_hosts: the panel's first contact with this target.
    DeployOptions o = ks::test::loopbackDeployOptions(sshd, sshd.dir() + "/panel_known_hosts");

    QThread worker;
    auto *job = new DeployJob(o);
    job->moveToThread(&worker);
    QObject::connect(&worker, &QThread::finished, job, &QObject::deleteLater);
    worker.start();
    QString log;
    Qt::HANDLE logThread = nullptr;
    QObject::connect(job, &DeployJob::log, &app(), [&](const QString &t) {
        log += t;
        logThread = QThread::currentThreadId();
        if (log.contains("tick 2"))
            job->cancelFollow();
    });

    QMetaObject::invokeMethod(job, [job, program] { job->deploy(program, -1); });
    Finished first = waitFinished(*job, "deploy", 15000);
    EXPECT_FALSE(first.ok);
    EXPECT_EQ(first.kind, int(ErrorKind::HostKeyUnknown)) << first.message.toStdString();
    EXPECT_EQ(first.fingerprint.toStdString(), sshd.hostFingerprint())
        << "the panel gets the fingerprint to show in its question";

    QMetaObject::invokeMethod(job, [job, program] { job->acceptHostKeyAndRetry(program); });
    Finished second = waitFinished(*job, "deploy", 15000);
    ASSERT_TRUE(second.ok) << second.message.toStdString();
    Finished followed = waitFinished(*job, "follow", 15000);
    EXPECT_TRUE(followed.ok);
    EXPECT_TRUE(log.contains("robot started")) << "the log is streamed to the panel: " << log.toStdString();
    EXPECT_EQ(logThread, QThread::currentThreadId()) << "signals arrive on the panel's thread";

    QMetaObject::invokeMethod(job, [job] { job->stop(); });
    Finished stopped = waitFinished(*job, "stop", 15000);
    EXPECT_TRUE(stopped.ok) << stopped.message.toStdString();
    worker.quit();
    worker.wait();
}
