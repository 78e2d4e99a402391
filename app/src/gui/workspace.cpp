// workspace.cpp - workspace files: QSaveFile writes, sidecar autosave, QFileSystemWatcher with content check.
#include "gui/workspace.h"

#include "ks/sim/world.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QFileSystemWatcher>
#include <QJsonDocument>
#include <QSaveFile>

namespace ks::app {
namespace {
const char *const kSettingsFile = "kobuki-studio.json";

bool readFile(const QString &path, QByteArray *bytes, QString *error)
{
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly)) {
        if (error)
            *error = QObject::tr("%1: cannot read: %2").arg(path, f.errorString());
        return false;
    }
    *bytes = f.readAll();
    return true;
}
} // namespace

bool writeFileAtomically(const QString &path, const QByteArray &bytes, QString *error)
{
    QSaveFile f(path);
    if (!f.open(QIODevice::WriteOnly) || f.write(bytes) != bytes.size() || !f.commit()) {
        if (error)
            *error = QObject::tr("%1: cannot write: %2").arg(path, f.errorString());
        return false;
    }
    return true;
}

Workspace::Workspace(QObject *parent) : QObject(parent), m_watcher(new QFileSystemWatcher(this))
{
    connect(m_watcher, &QFileSystemWatcher::fileChanged, this, &Workspace::onFileChanged);
}

Workspace::~Workspace() = default;

QString Workspace::autosavePath(const QString &file)
{
    const QFileInfo fi(file);
    return fi.absoluteDir().filePath(QStringLiteral(".%1.autosave").arg(fi.fileName()));
}

QString Workspace::folder() const { return m_path.isEmpty() ? QString() : QFileInfo(m_path).absolutePath(); }

QString Workspace::worldsFolder() const { return QDir(folder()).filePath(QStringLiteral("worlds")); }

bool Workspace::createFromTemplate(const QString &folder, QString *error)
{
    QDir dir(folder);
    if (!dir.mkpath(QStringLiteral("worlds"))) {
        *error = tr("%1: cannot create the workspace folder").arg(folder);
        return false;
    }
    const QString target = dir.filePath(controllerFileName());
    if (QFileInfo::exists(target)) {
        *error = tr("%1 already exists: open it instead, or choose an empty folder").arg(target);
        return false;
    }
    const QString templ =
        QDir(QString::fromStdString(ks::sim::resourcesDir())).filePath("controllers/template.c");
    QByteArray bytes;
    if (!readFile(templ, &bytes, error))
        return false;
    if (!writeFileAtomically(target, bytes, error))
        return false;
    QJsonObject settings{{"world", "obstacle-front"}, {"profile", "robot"}, {"seed", 1}};
    return writeFileAtomically(dir.filePath(kSettingsFile),
                               QJsonDocument(settings).toJson(QJsonDocument::Indented), error);
}

bool Workspace::open(const QString &controllerPath, QString *text, QString *error)
{
    QByteArray bytes;
    if (!readFile(controllerPath, &bytes, error))
        return false;
    close();
    m_path = QFileInfo(controllerPath).absoluteFilePath();
    m_savedBytes = bytes;
    *text = QString::fromUtf8(bytes);
    loadSettings();
    watch();
    return true;
}

void Workspace::close()
{
    if (!m_watcher->files().isEmpty())
        m_watcher->removePaths(m_watcher->files());
    m_path.clear();
    m_savedBytes.clear();
    m_settings = {};
}

bool Workspace::save(const QString &text, QString *error, const QString &newPath)
{
    const QString target = newPath.isEmpty() ? m_path : QFileInfo(newPath).absoluteFilePath();
    const QByteArray bytes = text.toUtf8();
    if (!writeFileAtomically(target, bytes, error))
        return false;
    if (target != m_path) {
        if (!m_path.isEmpty())
            QFile::remove(autosavePath(m_path));
        if (!m_watcher->files().isEmpty())
            m_watcher->removePaths(m_watcher->files());
        m_path = target;
        loadSettings();
    }
    m_savedBytes = bytes;
    QFile::remove(autosavePath(m_path));
    watch();   // QSaveFile replaces the file: the watcher must follow the new inode
    return true;
}

bool Workspace::autosave(const QString &text)
{
    if (m_path.isEmpty())
        return false;
    const QByteArray bytes = text.toUtf8();
    const QString sidecar = autosavePath(m_path);
    if (bytes == m_savedBytes) {
        QFile::remove(sidecar);
        return true;
    }
    return writeFileAtomically(sidecar, bytes, nullptr);
}

bool Workspace::hasRecovery(QString *text) const
{
    if (m_path.isEmpty())
        return false;
    QByteArray bytes;
    if (!readFile(autosavePath(m_path), &bytes, nullptr) || bytes == m_savedBytes)
        return false;
    if (text)
        *text = QString::fromUtf8(bytes);
    return true;
}

void Workspace::discardRecovery()
{
    if (!m_path.isEmpty())
        QFile::remove(autosavePath(m_path));
}

bool Workspace::reload(QString *text, QString *error)
{
    QByteArray bytes;
    if (!readFile(m_path, &bytes, error))
        return false;
    m_savedBytes = bytes;
    *text = QString::fromUtf8(bytes);
    watch();
    return true;
}

bool Workspace::diskDiffers() const
{
    QByteArray bytes;
    if (!readFile(m_path, &bytes, nullptr))
        return true;
    return bytes != m_savedBytes;
}

void Workspace::watch()
{
    if (!m_path.isEmpty() && !m_watcher->files().contains(m_path) && QFileInfo::exists(m_path))
        m_watcher->addPath(m_path);
}

void Workspace::onFileChanged(const QString &path)
{
    if (path != m_path)
        return;
    // Our own atomic saves also trigger the watcher; only a content change is news.
    if (diskDiffers())
        emit changedOnDisk(path);
    watch();
}

bool Workspace::loadSettings()
{
    m_settings = {};
    QByteArray bytes;
    if (!readFile(QDir(folder()).filePath(kSettingsFile), &bytes, nullptr))
        return false;
    m_settings = QJsonDocument::fromJson(bytes).object();
    return true;
}

bool Workspace::setSetting(const QString &key, const QJsonValue &value)
{
    if (m_path.isEmpty() || m_settings.value(key) == value)
        return false;
    m_settings.insert(key, value);
    return writeFileAtomically(QDir(folder()).filePath(kSettingsFile),
                               QJsonDocument(m_settings).toJson(QJsonDocument::Indented), nullptr);
}

bool sameFile(const QString &a, const QString &b)
{
    const QFileInfo fa(a), fb(b);
    if (fa.exists() && fb.exists())
        return fa.canonicalFilePath() == fb.canonicalFilePath();
    return fa.absoluteFilePath() == fb.absoluteFilePath();
}

} // namespace ks::app
