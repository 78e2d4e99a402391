// Builds the robot binary: student controller + nav runtime, one direct cross-compiler call.
#include "ks/deploy/robot_build.h"

#include <QCoreApplication>
#include <QCryptographicHash>
#include <QDateTime>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QProcess>
#include <QProcessEnvironment>
#include <QRandomGenerator>
#include <QRegularExpression>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QThread>

#include <algorithm>
#include <map>
#include <memory>
#include <vector>

#include "ks/student_flags.h"

namespace ks::deploy {
namespace {

bool isNavDir(const QString &dir)
{
    return !dir.isEmpty() && QFileInfo(dir + "/include/ks/loop.h").isFile();
}

QString readText(const QString &path)
{
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly))
        return {};
    return QString::fromUtf8(f.readAll());
}

/** True when a C file defines the course's controller function (another controller, not a helper). */
bool definesController(const QString &text)
{
    static const QRegularExpression def("\\bKobukiNavigationStatechart\\s*\\([^;{]*\\)\\s*\\{");
    return def.match(text).hasMatch();
}

QStringList cFilesIn(const QString &dir)
{
    QStringList out;
    QDir d(dir);
    for (const QString &f : d.entryList({"*.c"}, QDir::Files, QDir::Name))
        out << d.absoluteFilePath(f);
    return out;
}

/**
 * Student files written on Windows include headers with the wrong case or with their own absolute
 * paths. For each quoted include that does not resolve, a shim (symlink named exactly as written)
 * points at the header found case-insensitively by its base name. Returns shim -> real path.
 */
std::map<QString, QString> makeIncludeShims(const QStringList &studentFiles,
                                            const QStringList &searchDirs, const QString &shimDir)
{
    static const QRegularExpression inc("^\\s*#\\s*include\\s*\"([^\"]+)\"",
                                        QRegularExpression::MultilineOption);
    std::map<QString, QString> shims;
    for (const QString &file : studentFiles) {
        const QString here = QFileInfo(file).absolutePath();
        auto it = inc.globalMatch(readText(file));
        while (it.hasNext()) {
            const QString name = it.next().captured(1);
            if (name.contains("..") || QFileInfo::exists(here + "/" + name))
                continue;
            bool found = false;
            for (const QString &d : searchDirs)
                found = found || QFileInfo::exists(d + "/" + name);
            if (found)
                continue;
            QString base = name.section(QRegularExpression("[/\\\\]"), -1);
            for (const QString &d : QStringList{here} + searchDirs) {
                QDir dir(d);
                const QStringList entries = dir.entryList(QDir::Files);
                auto match = std::find_if(entries.begin(), entries.end(), [&](const QString &e) {
                    return e.compare(base, Qt::CaseInsensitive) == 0;
                });
                if (match == entries.end())
                    continue;
                const QString shim = shimDir + "/" + name;
                QDir().mkpath(QFileInfo(shim).absolutePath());
                if (QFile::link(dir.absoluteFilePath(*match), shim))
                    shims[shim] = dir.absoluteFilePath(*match);
                break;
            }
        }
    }
    return shims;
}

/** Key of a cached object: compiler, flags, the source and every header it could include. */
QString objectKey(const QString &compiler, const QStringList &flags, const QString &source,
                  const QStringList &headerDirs)
{
    QCryptographicHash h(QCryptographicHash::Sha1);
    h.addData(compiler.toUtf8());
    h.addData(flags.join('\x1f').toUtf8());
    auto stamp = [&](const QFileInfo &fi) {
        h.addData(fi.absoluteFilePath().toUtf8());
        h.addData(QByteArray::number(fi.size()));
        h.addData(QByteArray::number(fi.lastModified().toMSecsSinceEpoch()));
    };
    stamp(QFileInfo(source));
    for (const QString &d : headerDirs)
        for (const QFileInfo &fi : QDir(d).entryInfoList({"*.h"}, QDir::Files, QDir::Name))
            stamp(fi);
    return QString::fromLatin1(h.result().toHex().left(16));
}

/**
 * Compiles sources missing from cacheDir with `compiler flags -c`, several at a time; returns
 * the objects in source order, or an empty list when one failed (the caller then builds in one
 * call, which reports the error as usual).
 */
QStringList cachedObjects(const QString &compiler, const QStringList &flags, const QStringList &sources,
                          const QStringList &headerDirs, const QString &cacheDir, int timeout_ms,
                          int *reused)
{
    QDir().mkpath(cacheDir);
    QStringList objects;
    QStringList missing;
    for (const QString &src : sources) {
        const QString obj = cacheDir + "/" + QFileInfo(src).completeBaseName() + "-" +
                            objectKey(compiler, flags, src, headerDirs) + ".o";
        objects << obj;
        if (QFileInfo(obj).isFile())
            ++*reused;
        else
            missing << src << obj;
    }
    const int parallel = std::max(1, QThread::idealThreadCount());
    std::vector<std::unique_ptr<QProcess>> running;
    bool ok = true;
    auto finishOne = [&](QProcess &p) {
        if (!p.waitForFinished(timeout_ms))
            p.kill();
        const QString obj = p.property("ks_obj").toString();
        const QString tmp = p.property("ks_tmp").toString();
        if (p.exitStatus() != QProcess::NormalExit || p.exitCode() != 0)
            ok = false;
        else if (!QFile::rename(tmp, obj) && !QFileInfo(obj).isFile())   // another build won the race
            ok = false;
        QFile::remove(tmp);   // a half-written object never enters the cache
    };
    for (int i = 0; i + 1 < missing.size() && ok; i += 2) {
        if (int(running.size()) >= parallel) {
            finishOne(*running.front());
            running.erase(running.begin());
        }
        auto p = std::make_unique<QProcess>();
        p->setProcessChannelMode(QProcess::MergedChannels);
        // A private temporary name: two builds (warm-up and deploy) may compile the same object.
        const QString tmp = missing[i + 1] + "." + QString::number(QCoreApplication::applicationPid()) +
                            "-" + QString::number(QRandomGenerator::global()->generate()) + ".tmp";
        p->setProperty("ks_obj", missing[i + 1]);
        p->setProperty("ks_tmp", tmp);
        p->start(compiler, flags + QStringList{"-c", missing[i], "-o", tmp});
        if (!p->waitForStarted(10000))
            ok = false;
        running.push_back(std::move(p));
    }
    for (auto &p : running)
        finishOne(*p);
    return ok ? objects : QStringList{};
}

} // namespace

std::string findNavRuntime()
{
    const QString env = QProcessEnvironment::systemEnvironment().value("KS_NAV_DIR");
    if (!env.isEmpty())
        return isNavDir(env) ? QDir(env).absolutePath().toStdString() : std::string();
    QStringList candidates;
    if (QCoreApplication::instance()) {
        const QString bin = QCoreApplication::applicationDirPath();
        candidates << bin + "/../share/kobuki-studio/nav";
    }
    QFileInfo self("/proc/self/exe");
    if (self.exists())
        candidates << self.canonicalFilePath().section('/', 0, -2) + "/../share/kobuki-studio/nav";
    candidates << QStringLiteral(KS_NAV_SOURCE_DIR);
    for (const QString &c : candidates) {
        if (isNavDir(c))
            return QDir(c).canonicalPath().toStdString();
    }
    return {};
}

std::vector<std::string> navRuntimeSources(const std::string &navDir, bool withNiLibrary)
{
    std::vector<std::string> out;
    const QString root = QString::fromStdString(navDir);
    for (const char *sub : {"src", "port/myrio", "compat"}) {
        if (withNiLibrary && QString(sub) == "compat")
            continue;   // NI's own MyRio.c/NiFpga.c replace the stand-ins
        for (const QString &f : cFilesIn(root + "/" + sub)) {
            if (f.endsWith(withNiLibrary ? "_stub.c" : "_ni.c"))
                continue;
            out.push_back(f.toStdString());
        }
    }
    return out;
}

std::string defaultObjectCacheDir()
{
    return (QStandardPaths::writableLocation(QStandardPaths::GenericCacheLocation) +
            QStringLiteral("/kobuki-studio/robot-objects"))
        .toStdString();
}

RobotBuildResult buildRobot(const RobotBuildRequest &request)
{
    RobotBuildResult result;
    QElapsedTimer timer;
    timer.start();

    const QFileInfo controller(QString::fromStdString(request.controller));
    if (!controller.isFile()) {
        result.status = Status::error(ErrorKind::LocalFile,
                                      "controller '" + request.controller + "' does not exist",
                                      "give the path of your KobukiNavigationStatechart .c file");
        return result;
    }
    const QString controllerText = readText(controller.absoluteFilePath());
    if (!definesController(controllerText)) {
        result.status = Status::error(
            ErrorKind::Usage,
            request.controller + ":1:1: no definition of KobukiNavigationStatechart() in this file",
            "the robot calls the course's KobukiNavigationStatechart(...) every 80 ms: build the .c "
            "file that defines it");
        return result;
    }
    Toolchain tc = request.toolchain.valid() ? request.toolchain : defaultToolchain();
    if (!tc.valid()) {
        result.status = Status::error(
            ErrorKind::Toolchain, "no ARM cross compiler found for the myRIO",
            "install Debian's gcc-arm-linux-gnueabi and libc6-dev-armel-cross, or NI's Linux RT "
            "toolchain, or set KS_ARM_CC (and KS_ARM_SYSROOT) to your compiler");
        return result;
    }
    const std::string navDir = request.navDir.empty() ? findNavRuntime() : request.navDir;
    if (!isNavDir(QString::fromStdString(navDir))) {
        result.status = Status::error(ErrorKind::LocalFile,
                                      "the nav robot runtime was not found" +
                                          (navDir.empty() ? std::string() : " in '" + navDir + "'"),
                                      "set KS_NAV_DIR to the folder with include/ks/loop.h");
        return result;
    }
    const QString nav = QString::fromStdString(navDir);
    const QString studentDir = controller.absolutePath();

    QStringList studentFiles{controller.absoluteFilePath()};
    if (request.includeSiblings) {
        for (const QString &f : cFilesIn(studentDir)) {
            if (f != controller.absoluteFilePath() && !definesController(readText(f)))
                studentFiles << f;
        }
    }
    QStringList sources = studentFiles;
    const QString myRio = QString::fromStdString(request.myRioLibraryDir);
    if (!myRio.isEmpty()) {
        for (const char *needed : {"MyRio.h", "MyRio.c", "NiFpga.c"}) {
            if (!QFileInfo(myRio + "/" + needed).isFile()) {
                result.status = Status::error(ErrorKind::LocalFile,
                                              "'" + request.myRioLibraryDir + "' has no " + needed,
                                              "choose the folder of NI's \"C Support for myRIO\" "
                                              "(MyRio.h, MyRio.c, NiFpga.c, ...)");
                return result;
            }
        }
    }
    for (const std::string &s : navRuntimeSources(navDir, !myRio.isEmpty()))
        sources << QString::fromStdString(s);
    if (!myRio.isEmpty())
        sources << myRio + "/MyRio.c" << myRio + "/NiFpga.c";

    QStringList includeDirs{studentDir};
    if (!myRio.isEmpty())
        includeDirs << myRio;
    includeDirs << nav + "/include";
    for (const char *sub : {"compat", "port/myrio"}) {
        if (QFileInfo(nav + "/" + sub).isDir() && (myRio.isEmpty() || QString(sub) != "compat"))
            includeDirs << nav + "/" + sub;
    }
    QTemporaryDir shimDir;
    std::map<QString, QString> shims;
    if (shimDir.isValid()) {
        QStringList studentHeaders = studentFiles;
        for (const QString &h : QDir(studentDir).entryList({"*.h"}, QDir::Files))
            studentHeaders << studentDir + "/" + h;
        shims = makeIncludeShims(studentHeaders, includeDirs, shimDir.path());
        if (!shims.empty())
            includeDirs << shimDir.path();
    }

    // nav's student rule, except its -include pair, which goes after the include path below.
    QStringList args;
    for (const QString &f : QString(KS_STUDENT_C_FLAGS).split(' ', Qt::SkipEmptyParts)) {
        if (f.startsWith("-std="))
            args << f;
    }
    args << "-O2";
    if (tc.kind != ToolchainKind::Host) {   // a host build runs here, against the virtual Kobuki
        for (const std::string &f : myRioTargetFlags())
            args << QString::fromStdString(f);
        args << QString(KS_ARM_LINK_FLAGS).split(' ', Qt::SkipEmptyParts);
    }
    args << "-fdiagnostics-color=never" << "-Wall";
    if (!tc.sysroot.empty())
        args << "--sysroot=" + QString::fromStdString(tc.sysroot);
    if (!myRio.isEmpty())
        args << "-DMyRio_1900" << "-DKS_WITH_NI_MYRIO=1";
    // The nav runtime's objects see the same flags, minus the student's include shims.
    QStringList navFlags = args;
    QStringList headerDirs;
    for (const QString &d : includeDirs) {
        args << "-I" + d;
        if (shims.empty() || d != shimDir.path()) {
            navFlags << "-I" + d;
            headerDirs << d;
        }
    }
    QStringList tail;
    const QStringList rule = QString(KS_STUDENT_C_FLAGS).split(' ', Qt::SkipEmptyParts);
    for (int i = 0; i < rule.size(); ++i) {
        if (rule[i] == "-include" && i + 1 < rule.size()) {
            tail << rule[i] << rule[i + 1];
            ++i;
        }
    }
    for (const std::string &f : tc.extraFlags)
        tail << QString::fromStdString(f);
    args << tail;
    navFlags << tail;
    QStringList compiled = sources;
    if (!request.objectCacheDir.empty()) {
        QStringList navSources = sources;
        for (const QString &f : studentFiles)
            navSources.removeAll(f);
        const QStringList objects =
            cachedObjects(QString::fromStdString(tc.compiler), navFlags, navSources, headerDirs,
                          QString::fromStdString(request.objectCacheDir), request.timeout_ms,
                          &result.cachedObjects);
        if (!objects.isEmpty())
            compiled = studentFiles + objects;
    }
    args << compiled;
    const QFileInfo out(QString::fromStdString(request.output));
    QDir().mkpath(out.absolutePath());
    args << "-o" << out.absoluteFilePath() << "-lm";
    if (!myRio.isEmpty())
        args << "-ldl";   // NI's NiFpga.c loads the FPGA interface library at run time

    result.command.push_back(tc.compiler);
    for (const QString &a : args)
        result.command.push_back(a.toStdString());
    for (const QString &s : sources)
        result.sources.push_back(s.toStdString());

    QProcess cc;
    cc.setProcessChannelMode(QProcess::MergedChannels);
    cc.start(QString::fromStdString(tc.compiler), args);
    if (!cc.waitForStarted(10000)) {
        result.status = Status::error(ErrorKind::Toolchain,
                                      "could not start the cross compiler '" + tc.compiler + "'",
                                      "check the toolchain setting (compiler path) or set KS_ARM_CC");
        return result;
    }
    if (!cc.waitForFinished(request.timeout_ms)) {
        cc.kill();
        cc.waitForFinished(2000);
        result.status = Status::error(ErrorKind::Timeout,
                                      "the cross compiler did not finish within " +
                                          std::to_string(request.timeout_ms / 1000) + " s");
        return result;
    }
    result.compilerOutput = QString::fromLocal8Bit(cc.readAll()).toStdString();
    for (const auto &[shim, real] : shims) {
        // Messages point at the student's real header, not our shim link.
        size_t at;
        while ((at = result.compilerOutput.find(shim.toStdString())) != std::string::npos)
            result.compilerOutput.replace(at, size_t(shim.size()), real.toStdString());
    }
    result.messages = parseCompilerOutput(result.compilerOutput, result.sources);
    result.elapsed_s = double(timer.nsecsElapsed()) * 1e-9;
    if (cc.exitStatus() != QProcess::NormalExit || cc.exitCode() != 0) {
        int errors = int(std::count_if(result.messages.begin(), result.messages.end(),
                                       [](const CompilerMessage &m) {
                                           return m.severity == MessageSeverity::Error;
                                       }));
        std::string first;
        for (const auto &m : result.messages) {
            if (m.severity == MessageSeverity::Error) {
                first = m.format();
                break;
            }
        }
        result.status = Status::error(
            ErrorKind::CompileFailed,
            "the robot build failed with " + std::to_string(errors) + " error(s)" +
                (first.empty() ? std::string() : ": " + first),
            first.empty() ? "see the compiler output" : "fix the first error and build again");
        return result;
    }
    result.status = Status::success();
    return result;
}

} // namespace ks::deploy
