// DeployJob: Deployer actions on a worker thread, reported through Qt signals.
#include "ks/deploy/deploy_job.h"

namespace ks::deploy {

DeployJob::DeployJob(DeployOptions options, SecretStore *secrets, QObject *parent)
    : QObject(parent), m_options(std::move(options)), m_secrets(secrets)
{
    makeDeployer(m_options);
}

void DeployJob::makeDeployer(const DeployOptions &options)
{
    m_deployer = std::make_unique<Deployer>(options, m_secrets);
    m_deployer->setProgress([this](DeployStep step, double fraction, const std::string &msg) {
        emit progress(int(step), fraction, QString::fromStdString(msg));
    });
    m_deployer->setLog([this](const std::string &text) { emit log(QString::fromStdString(text)); });
}

DeployJob::~DeployJob() = default;

void DeployJob::report(const QString &action, const Status &st)
{
    emit finished(action, st.ok(), int(st.kind), QString::fromStdString(st.message),
                  QString::fromStdString(st.hint), QString::fromStdString(st.fingerprint));
}

void DeployJob::deploy(const QString &localBinary, double follow_s)
{
    Status st = m_deployer->deploy(localBinary.toStdString());
    report("deploy", st);
    if (st.ok() && follow_s != 0)
        follow(follow_s);
}

void DeployJob::follow(double seconds)
{
    m_cancel.store(false);
    report("follow", m_deployer->followLog(seconds, [this] { return m_cancel.load(); }));
}

void DeployJob::stop() { report("stop", m_deployer->stop()); }

void DeployJob::emergencyStop() { report("estop", m_deployer->emergencyStop()); }

void DeployJob::acceptHostKeyAndRetry(const QString &localBinary)
{
    DeployOptions o = m_options;
    o.hostKeyPolicy = HostKeyPolicy::AcceptNew;
    makeDeployer(o);
    deploy(localBinary, -1);
}

} // namespace ks::deploy
