// ed25519 key pairs for password-less login to the target.
#include "ks/deploy/ssh_keys.h"

#include <libssh/libssh.h>

#include <QDir>
#include <QFile>
#include <QFileInfo>

namespace ks::deploy {

std::string defaultIdentityFile()
{
    return (QDir::homePath() + "/.ssh/kobuki_studio_ed25519").toStdString();
}

Status generateKeyPair(const std::string &privatePath, const std::string &comment)
{
    const QString priv = QString::fromStdString(privatePath);
    if (QFileInfo::exists(priv) || QFileInfo::exists(priv + ".pub"))
        return Status::error(ErrorKind::LocalFile, "'" + privatePath + "' already exists",
                             "use it as the identity, or choose another file name");
    const QString dir = QFileInfo(priv).absolutePath();
    if (!QDir().mkpath(dir))
        return Status::error(ErrorKind::LocalFile, "cannot create the folder '" + dir.toStdString() + "'");
    QFile::setPermissions(dir, QFileDevice::ReadOwner | QFileDevice::WriteOwner | QFileDevice::ExeOwner);
    ssh_key key = nullptr;
    if (ssh_pki_generate(SSH_KEYTYPE_ED25519, 0, &key) != SSH_OK)
        return Status::error(ErrorKind::Protocol, "libssh could not generate an ed25519 key");
    Status st;
    if (ssh_pki_export_privkey_file(key, nullptr, nullptr, nullptr, privatePath.c_str()) != SSH_OK) {
        st = Status::error(ErrorKind::LocalFile, "cannot write the private key '" + privatePath + "'");
    } else {
        QFile::setPermissions(priv, QFileDevice::ReadOwner | QFileDevice::WriteOwner);
        char *b64 = nullptr;
        if (ssh_pki_export_pubkey_base64(key, &b64) != SSH_OK) {
            st = Status::error(ErrorKind::Protocol, "libssh could not export the public key");
        } else {
            QFile pub(priv + ".pub");
            QByteArray line = QByteArray("ssh-ed25519 ") + b64 + ' ' + QByteArray::fromStdString(comment) + '\n';
            ssh_string_free_char(b64);
            if (!pub.open(QIODevice::WriteOnly) || pub.write(line) != line.size())
                st = Status::error(ErrorKind::LocalFile, "cannot write '" + privatePath + ".pub'");
        }
    }
    ssh_key_free(key);
    return st;
}

Status readPublicKeyLine(const std::string &privatePath, std::string &line)
{
    QFile pub(QString::fromStdString(privatePath + ".pub"));
    if (pub.open(QIODevice::ReadOnly)) {
        line = pub.readLine().trimmed().toStdString();
        if (!line.empty())
            return Status::success();
    }
    ssh_key key = nullptr;
    if (ssh_pki_import_privkey_file(privatePath.c_str(), nullptr, nullptr, nullptr, &key) != SSH_OK)
        return Status::error(ErrorKind::LocalFile, "cannot read the key '" + privatePath + "'",
                             "generate one with kobuki-studio deploy --generate-key");
    ssh_key pubKey = nullptr;
    char *b64 = nullptr;
    Status st;
    if (ssh_pki_export_privkey_to_pubkey(key, &pubKey) != SSH_OK ||
        ssh_pki_export_pubkey_base64(pubKey, &b64) != SSH_OK) {
        st = Status::error(ErrorKind::Protocol, "cannot derive the public key of '" + privatePath + "'");
    } else {
        line = std::string(ssh_key_type_to_char(ssh_key_type(pubKey))) + " " + b64 + " kobuki-studio";
    }
    ssh_string_free_char(b64);
    ssh_key_free(pubKey);
    ssh_key_free(key);
    return st;
}

} // namespace ks::deploy
