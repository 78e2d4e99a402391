// Cross compiler detection for the myRIO and parsing of gcc/ld diagnostics into clickable messages.
#include "ks/deploy/toolchain.h"

#include <QDir>
#include <QFileInfo>
#include <QProcessEnvironment>
#include <QRegularExpression>
#include <QStandardPaths>

#include <fstream>

#include "ks/student_flags.h"
#include <set>
#include <sstream>

namespace ks::deploy {
namespace {

const char *kNiTargetSysroot = "cortexa9-vfpv3-nilrt-linux-gnueabi";

/** NI's SDK keeps the compiler in sysroots/<host>/usr/bin/arm-nilrt-linux-gnueabi/ and the target
 *  sysroot beside <host>: find it from the compiler's path. */
std::string niSysrootFor(const QString &compiler)
{
    QString path = QFileInfo(compiler).absoluteFilePath();
    int at = path.lastIndexOf("/sysroots/");
    if (at < 0)
        return {};
    QString root = path.left(at + int(sizeof("/sysroots/")) - 1) + kNiTargetSysroot;
    return QFileInfo(root).isDir() ? root.toStdString() : std::string();
}

void addUnique(std::vector<Toolchain> &out, std::set<std::string> &seen, Toolchain t)
{
    std::string key = QFileInfo(QString::fromStdString(t.compiler)).canonicalFilePath().toStdString();
    if (key.empty())
        key = t.compiler;
    if (seen.insert(key).second)
        out.push_back(std::move(t));
}

std::vector<std::string> splitFlags(const QString &flags)
{
    std::vector<std::string> out;
    for (const QString &f : flags.split(' ', Qt::SkipEmptyParts))
        out.push_back(f.toStdString());
    return out;
}

} // namespace

std::vector<std::string> myRioTargetFlags()
{
    std::vector<std::string> out;
    for (const QString &f : QString(KS_ARM_C_FLAGS).split(' ', Qt::SkipEmptyParts))
        out.push_back(f.toStdString());
    return out;
}

std::vector<Toolchain> detectToolchains()
{
    std::vector<Toolchain> out;
    std::set<std::string> seen;
    const QProcessEnvironment env = QProcessEnvironment::systemEnvironment();

    if (QString cc = env.value("KS_ARM_CC"); !cc.isEmpty()) {
        Toolchain t;
        t.kind = cc.contains("nilrt") ? ToolchainKind::NiLinuxRt : ToolchainKind::Custom;
        QString found = QStandardPaths::findExecutable(cc);
        t.compiler = (found.isEmpty() ? cc : found).toStdString();
        t.sysroot = env.value("KS_ARM_SYSROOT").toStdString();
        if (t.sysroot.empty() && t.kind == ToolchainKind::NiLinuxRt)
            t.sysroot = niSysrootFor(QString::fromStdString(t.compiler));
        t.extraFlags = splitFlags(env.value("KS_ARM_FLAGS"));
        t.label = "KS_ARM_CC " + cc.toStdString();
        addUnique(out, seen, t);
    }
    if (QString p = QStandardPaths::findExecutable("arm-linux-gnueabi-gcc"); !p.isEmpty()) {
        Toolchain t;
        t.kind = ToolchainKind::Debian;
        t.compiler = p.toStdString();
        t.label = "Debian arm-linux-gnueabi-gcc (" + t.compiler + ")";
        addUnique(out, seen, t);
    }
    QStringList niCandidates;
    if (QString p = QStandardPaths::findExecutable("arm-nilrt-linux-gnueabi-gcc"); !p.isEmpty())
        niCandidates << p;
    // NI Linux RT cross-compile toolchains as NI's installers unpack them.
    const QString sub = "arm-nilrt-linux-gnueabi/arm-nilrt-linux-gnueabi-gcc";
    for (const QString &base : {QString("/usr/local"), QString("/opt")}) {
        QDir d(base);
        for (const QString &oe : d.entryList({"oecore-*"}, QDir::Dirs))
            niCandidates << base + "/" + oe + "/sysroots/x86_64-nilrtsdk-linux/usr/bin/" + sub;
    }
    QDir winBuild("C:/build");
    for (const QString &year : winBuild.entryList(QDir::Dirs | QDir::NoDotAndDotDot))
        niCandidates << "C:/build/" + year + "/arm/sysroots/i686-nilrtsdk-mingw32/usr/bin/" + sub + ".exe";
    for (const QString &c : niCandidates) {
        if (!QFileInfo(c).isExecutable())
            continue;
        Toolchain t;
        t.kind = ToolchainKind::NiLinuxRt;
        t.compiler = c.toStdString();
        t.sysroot = niSysrootFor(c);
        t.label = "NI Linux RT arm-nilrt-linux-gnueabi-gcc (" + t.compiler + ")";
        addUnique(out, seen, t);
    }
    return out;
}

Toolchain defaultToolchain()
{
    auto all = detectToolchains();
    return all.empty() ? Toolchain{} : all.front();
}

Toolchain hostToolchain()
{
    Toolchain t;
    t.kind = ToolchainKind::Host;
    QString cc = QProcessEnvironment::systemEnvironment().value("CC");
    for (const QString &name : {cc, QString("cc"), QString("gcc")}) {
        if (name.isEmpty())
            continue;
        if (QString p = QStandardPaths::findExecutable(name); !p.isEmpty()) {
            t.compiler = p.toStdString();
            break;
        }
    }
    t.label = t.compiler.empty() ? std::string() : "host compiler (" + t.compiler + ")";
    return t;
}

std::string CompilerMessage::format() const
{
    std::ostringstream out;
    if (!file.empty()) {
        out << file;
        if (line > 0) {
            out << ':' << line;
            if (column > 0)
                out << ':' << column;
        }
        out << ": ";
    }
    out << (severity == MessageSeverity::Error     ? "error"
            : severity == MessageSeverity::Warning ? "warning"
                                                   : "note")
        << ": " << message;
    return out.str();
}

namespace {

MessageSeverity severityOf(const QString &word)
{
    if (word.contains("error"))
        return MessageSeverity::Error;
    if (word == "warning")
        return MessageSeverity::Warning;
    return MessageSeverity::Note;
}

/** Line of the first use of `symbol(` in a source file, 0 when not found (for linker errors). */
int findSymbolLine(const std::string &file, const std::string &symbol)
{
    std::ifstream in(file);
    std::string text;
    QRegularExpression use("\\b" + QRegularExpression::escape(QString::fromStdString(symbol)) +
                           "\\s*\\(");
    for (int n = 1; std::getline(in, text); ++n) {
        if (use.match(QString::fromStdString(text)).hasMatch())
            return n;
    }
    return 0;
}

} // namespace

std::vector<CompilerMessage> parseCompilerOutput(const std::string &output,
                                                 const std::vector<std::string> &sources)
{
    static const QRegularExpression withColumn(
        "^(.+?):(\\d+):(\\d+): (fatal error|error|warning|note): (.*)$");
    static const QRegularExpression withLine("^(.+?):(\\d+): (fatal error|error|warning|note): (.*)$");
    static const QRegularExpression linkerRef(
        "^(?:(.+?):)?(?:(\\d+)|\\([^)]*\\)): (undefined reference to `([^']+)'|multiple definition of "
        "`([^']+)'.*)$");
    static const QRegularExpression toolError("^(?:\\S*/)?(?:ld|collect2|[\\w.-]*gcc)(?:\\.exe)?: "
                                              "(?:(fatal error|error|warning): )?(.*)$");
    std::vector<CompilerMessage> out;
    bool sawLocated = false;
    const QStringList lines = QString::fromStdString(output).split('\n');
    for (QString line : lines) {
        if (line.endsWith('\r'))
            line.chop(1);
        if (auto m = withColumn.match(line); m.hasMatch()) {
            out.push_back({severityOf(m.captured(4)), m.captured(1).toStdString(),
                           m.captured(2).toInt(), m.captured(3).toInt(), m.captured(5).toStdString()});
            sawLocated = true;
        } else if (auto m2 = withLine.match(line); m2.hasMatch()) {
            out.push_back({severityOf(m2.captured(3)), m2.captured(1).toStdString(),
                           m2.captured(2).toInt(), 0, m2.captured(4).toStdString()});
            sawLocated = true;
        } else if (auto m3 = linkerRef.match(line); m3.hasMatch()) {
            CompilerMessage msg{MessageSeverity::Error, m3.captured(1).toStdString(),
                                m3.captured(2).toInt(), 0, m3.captured(3).toStdString()};
            QString symbol = m3.captured(4).isEmpty() ? m3.captured(5) : m3.captured(4);
            if (msg.file.find("/usr/bin/ld") == 0 || msg.file.rfind(".o") + 2 == msg.file.size())
                msg.file.clear();   // an object file, not a source: no location to click
            if (!msg.file.empty() && msg.file.find('/') == std::string::npos) {
                for (const std::string &src : sources) {
                    const size_t slash = src.rfind('/');
                    if (src.substr(slash == std::string::npos ? 0 : slash + 1) == msg.file) {
                        msg.file = src;
                        break;
                    }
                }
            }
            if (msg.line == 0 && !msg.file.empty())
                msg.line = findSymbolLine(msg.file, symbol.toStdString());
            if (symbol == "main")
                msg.message += " (the robot runtime's nav/port/myrio sources are missing: set "
                               "KS_NAV_DIR to a complete nav folder)";
            else if (m3.captured(4).size())
                msg.message += " (no definition of '" + symbol.toStdString() +
                               "' in the controller's sources or the robot runtime)";
            out.push_back(msg);
            sawLocated = true;
        } else if (auto m4 = toolError.match(line); m4.hasMatch()) {
            QString text = m4.captured(2);
            if (text.contains(": in function") || text.startsWith("warning: ") )
                continue;
            if (text.contains("ld returned") && sawLocated)
                continue;   // the summary line of errors already listed
            MessageSeverity sev = m4.captured(1).isEmpty() ? MessageSeverity::Error
                                                           : severityOf(m4.captured(1));
            out.push_back({sev, std::string(), 0, 0, text.toStdString()});
        }
    }
    return out;
}

} // namespace ks::deploy
