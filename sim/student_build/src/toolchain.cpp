// Cross compiler detection for the myRIO and the host compiler (no Qt: std::filesystem and PATH).
#include "ks/student_build/toolchain.h"

#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

#include <unistd.h>

namespace fs = std::filesystem;

namespace ks::student_build {
namespace {

const char *kNiTargetSysroot = "cortexa9-vfpv3-nilrt-linux-gnueabi";

std::string env(const char *name)
{
    const char *v = std::getenv(name);
    return v ? v : "";
}

bool isExecutable(const fs::path &p)
{
    std::error_code ec;
    return fs::is_regular_file(p, ec) && access(p.c_str(), X_OK) == 0;
}

/** NI's SDK keeps the compiler in sysroots/<host>/usr/bin/arm-nilrt-linux-gnueabi/ and the target
 *  sysroot beside <host>: find it from the compiler's path. */
std::string niSysrootFor(const std::string &compiler)
{
    std::error_code ec;
    const std::string path = fs::absolute(compiler, ec).string();
    const size_t at = path.rfind("/sysroots/");
    if (at == std::string::npos)
        return {};
    const std::string root = path.substr(0, at + std::string("/sysroots/").size()) + kNiTargetSysroot;
    return fs::is_directory(root, ec) ? root : std::string();
}

void addUnique(std::vector<Toolchain> &out, std::set<std::string> &seen, Toolchain t)
{
    std::error_code ec;
    std::string key = fs::canonical(t.compiler, ec).string();
    if (ec || key.empty())
        key = t.compiler;
    if (seen.insert(key).second)
        out.push_back(std::move(t));
}

std::vector<std::string> splitFlags(const std::string &flags)
{
    std::vector<std::string> out;
    std::istringstream in(flags);
    for (std::string f; in >> f;)
        out.push_back(f);
    return out;
}

} // namespace

std::string findExecutable(const std::string &name)
{
    if (name.empty())
        return {};
    if (name.find('/') != std::string::npos)
        return isExecutable(name) ? name : std::string();
    std::istringstream path(env("PATH"));
    for (std::string dir; std::getline(path, dir, ':');) {
        const fs::path p = fs::path(dir.empty() ? "." : dir) / name;
        if (isExecutable(p))
            return p.string();
    }
    return {};
}

std::vector<Toolchain> detectToolchains()
{
    std::vector<Toolchain> out;
    std::set<std::string> seen;
    if (const std::string cc = env("KS_ARM_CC"); !cc.empty()) {
        Toolchain t;
        t.kind = cc.find("nilrt") != std::string::npos ? ToolchainKind::NiLinuxRt : ToolchainKind::Custom;
        const std::string found = findExecutable(cc);
        t.compiler = found.empty() ? cc : found;
        t.sysroot = env("KS_ARM_SYSROOT");
        if (t.sysroot.empty() && t.kind == ToolchainKind::NiLinuxRt)
            t.sysroot = niSysrootFor(t.compiler);
        t.extraFlags = splitFlags(env("KS_ARM_FLAGS"));
        t.label = "KS_ARM_CC " + cc;
        addUnique(out, seen, t);
    }
    if (const std::string p = findExecutable("arm-linux-gnueabi-gcc"); !p.empty()) {
        Toolchain t;
        t.kind = ToolchainKind::Debian;
        t.compiler = p;
        t.label = "Debian arm-linux-gnueabi-gcc (" + p + ")";
        addUnique(out, seen, t);
    }
    std::vector<std::string> ni;
    if (const std::string p = findExecutable("arm-nilrt-linux-gnueabi-gcc"); !p.empty())
        ni.push_back(p);
    // NI Linux RT cross-compile toolchains as NI's installers unpack them.
    const std::string sub = "arm-nilrt-linux-gnueabi/arm-nilrt-linux-gnueabi-gcc";
    std::error_code ec;
    for (const char *base : {"/usr/local", "/opt"}) {
        for (const auto &e : fs::directory_iterator(base, ec)) {
            if (e.path().filename().string().rfind("oecore-", 0) == 0 && e.is_directory(ec))
                ni.push_back((e.path() / "sysroots/x86_64-nilrtsdk-linux/usr/bin" / sub).string());
        }
    }
    for (const auto &e : fs::directory_iterator("C:/build", ec)) {
        if (e.is_directory(ec))
            ni.push_back((e.path() / "arm/sysroots/i686-nilrtsdk-mingw32/usr/bin" / (sub + ".exe")).string());
    }
    for (const auto &c : ni) {
        if (!isExecutable(c))
            continue;
        Toolchain t;
        t.kind = ToolchainKind::NiLinuxRt;
        t.compiler = c;
        t.sysroot = niSysrootFor(c);
        t.label = "NI Linux RT arm-nilrt-linux-gnueabi-gcc (" + c + ")";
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
    for (const std::string &name : {env("CC"), std::string("cc"), std::string("gcc")}) {
        if (const std::string p = findExecutable(name); !p.empty()) {
            t.compiler = p;
            break;
        }
    }
    t.label = t.compiler.empty() ? std::string() : "host compiler (" + t.compiler + ")";
    return t;
}

} // namespace ks::student_build
