// known_hosts editing: the guarded "forget the old key" of a re-imaged target.
#include "ks/deploy/known_hosts.h"

#include <QFile>
#include <QSaveFile>

namespace ks::deploy {

std::string knownHostsPattern(const std::string &host, int port)
{
    return port == 22 ? host : "[" + host + "]:" + std::to_string(port);
}

Status forgetHostKey(const std::string &knownHostsFile, const std::string &host, int port,
                     int *removed)
{
    if (removed)
        *removed = 0;
    QFile in(QString::fromStdString(knownHostsFile));
    if (!in.exists())
        return Status::success();
    if (!in.open(QIODevice::ReadOnly))
        return Status::error(ErrorKind::LocalFile, "cannot read '" + knownHostsFile + "'");
    const QByteArray all = in.readAll();
    in.close();
    const QByteArray pattern = QByteArray::fromStdString(knownHostsPattern(host, port));
    QByteArray kept;
    int count = 0;
    bool hashed = false;
    for (const QByteArray &line : all.split('\n')) {
        const QByteArray trimmed = line.trimmed();
        bool match = false;
        if (!trimmed.isEmpty() && !trimmed.startsWith('#')) {
            QByteArray hosts = trimmed.split(' ').value(0);
            if (hosts.startsWith('@'))   // @cert-authority / @revoked markers
                hosts = trimmed.split(' ').value(1);
            hashed = hashed || hosts.startsWith("|1|");
            for (const QByteArray &h : hosts.split(','))
                match = match || h == pattern;
        }
        if (match) {
            ++count;
            continue;
        }
        kept += line + '\n';
    }
    if (kept.endsWith("\n\n") || (!all.endsWith('\n') && kept.endsWith('\n')))
        kept.chop(1);
    if (removed)
        *removed = count;
    if (count == 0) {
        if (hashed)
            return Status::error(ErrorKind::Usage,
                                 "no plain entry for " + pattern.toStdString() + " in " +
                                     knownHostsFile + ", but it has hashed entries",
                                 "remove it with: ssh-keygen -R '" + pattern.toStdString() +
                                     "' -f " + knownHostsFile);
        return Status::success();
    }
    QFile::remove(QString::fromStdString(knownHostsFile + ".old"));
    QFile::copy(QString::fromStdString(knownHostsFile), QString::fromStdString(knownHostsFile + ".old"));
    QSaveFile out(QString::fromStdString(knownHostsFile));
    if (!out.open(QIODevice::WriteOnly) || out.write(kept) != kept.size() || !out.commit())
        return Status::error(ErrorKind::LocalFile, "cannot write '" + knownHostsFile + "'");
    return Status::success();
}

} // namespace ks::deploy
