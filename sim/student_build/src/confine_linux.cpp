// The confined compiler on Linux: a Landlock ruleset built in the parent, applied in the child.
//
// Sections: Landlock constants · compilerConfinement · the ruleset
#include "confine_ruleset.h"

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <linux/landlock.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "ks/student_build/toolchain.h"

namespace fs = std::filesystem;

namespace ks::student_build {
namespace {

// ---- Landlock constants (newer than Debian 12's kernel headers) ---------------------------------

constexpr uint64_t kTruncate = 1ULL << 14;   // LANDLOCK_ACCESS_FS_TRUNCATE, ABI 3
constexpr uint64_t kIoctlDev = 1ULL << 15;   // LANDLOCK_ACCESS_FS_IOCTL_DEV, ABI 5
constexpr uint64_t kNetBind = 1ULL << 0, kNetConnect = 1ULL << 1;                  // ABI 4
constexpr uint64_t kScopeAbstractSocket = 1ULL << 0, kScopeSignal = 1ULL << 1;   // ABI 6

/** The ruleset attribute up to ABI 6. */
struct Attr {
    uint64_t fs = 0, net = 0, scoped = 0;
};

long landlockAbi()
{
    const char *off = std::getenv("KS_TEST_COMPILER_NO_LANDLOCK");
    if (off && std::strcmp(off, "1") == 0) {
        errno = ENOSYS;
        return -1;
    }
    return syscall(SYS_landlock_create_ruleset, nullptr, 0, LANDLOCK_CREATE_RULESET_VERSION);
}

void addUnique(std::vector<std::string> &to, const std::string &p)
{
    if (p.empty())
        return;
    for (const auto &x : to) {
        if (x == p)
            return;
    }
    to.push_back(p);
}

} // namespace

// ---- compilerConfinement ------------------------------------------------------------------------

Confinement compilerConfinement(const std::string &compiler, const std::vector<std::string> &trustedFlags,
                                std::vector<std::string> readable, std::vector<std::string> writable)
{
    Confinement c;
    // The toolchain: binaries, libraries, headers, specs, locales. /etc only for the loader's cache.
    for (const char *p : {"/usr", "/lib", "/lib32", "/lib64", "/libx32", "/bin", "/etc/ld.so.cache"})
        addUnique(c.readable, p);
    // A compiler outside /usr (NI's toolchain, KS_ARM_CC): its install prefix (the folder above bin/).
    std::error_code ec;
    const std::string exe = findExecutable(compiler);
    if (!exe.empty()) {
        const fs::path real = fs::canonical(exe, ec);
        if (!ec) {
            const fs::path bin = real.parent_path();
            addUnique(c.readable, (bin.filename() == "bin" ? bin.parent_path() : bin).string());
        }
    }
    // Folders the toolchain setting names (-I, -L, -isystem, --sysroot): the user's own choice.
    for (size_t i = 0; i < trustedFlags.size(); ++i) {
        const std::string &f = trustedFlags[i];
        for (const char *opt : {"--sysroot=", "-isystem", "-I", "-L"}) {
            const size_t n = std::strlen(opt);
            if (f.compare(0, n, opt) != 0)
                continue;
            std::string dir = f.substr(n);
            if (dir.empty() && i + 1 < trustedFlags.size() && opt[1] != '-')
                dir = trustedFlags[i + 1];
            addUnique(c.readable, dir);
            break;
        }
    }
    for (const auto &r : readable)
        addUnique(c.readable, r);
    for (const auto &w : writable)
        addUnique(c.writable, w);
    return c;
}

bool compilerConfinementAvailable()
{
    return landlockAbi() >= 1;
}

std::string compilerConfinementNote()
{
    if (landlockAbi() >= 1)
        return {};
    return std::string("the C compiler runs without Landlock (") + std::strerror(errno) +
           "): only the build's own include checks keep student code from reading other files";
}

// ---- the ruleset --------------------------------------------------------------------------------

namespace detail {

int makeRuleset(const Confinement &c, std::string *why)
{
    const long abi = landlockAbi();
    if (abi < 1) {
        *why = compilerConfinementNote();
        return -1;
    }
    Attr attr;
    attr.fs = (LANDLOCK_ACCESS_FS_MAKE_SYM << 1) - 1;   // every ABI 1 right
    if (abi >= 2)
        attr.fs |= LANDLOCK_ACCESS_FS_REFER;
    if (abi >= 3)
        attr.fs |= kTruncate;
    if (abi >= 5)
        attr.fs |= kIoctlDev;
    size_t size = sizeof(uint64_t);
    if (abi >= 4) {
        attr.net = kNetBind | kNetConnect;   // handled, no rule: no TCP at all
        size = 2 * sizeof(uint64_t);
    }
    if (abi >= 6) {
        attr.scoped = kScopeAbstractSocket | kScopeSignal;
        size = sizeof attr;
    }
    const int ruleset = int(syscall(SYS_landlock_create_ruleset, &attr, size, 0));
    if (ruleset < 0) {
        *why = std::string("cannot create a Landlock ruleset: ") + std::strerror(errno);
        return -1;
    }
    constexpr uint64_t fileOnly = LANDLOCK_ACCESS_FS_EXECUTE | LANDLOCK_ACCESS_FS_WRITE_FILE |
                                  LANDLOCK_ACCESS_FS_READ_FILE | kTruncate | kIoctlDev;
    auto add = [&](const std::string &path, uint64_t access) {
        const int fd = open(path.c_str(), O_PATH | O_CLOEXEC);
        if (fd < 0)
            return;   // a path that does not exist needs no rule
        struct stat st{};
        fstat(fd, &st);
        landlock_path_beneath_attr rule{};
        rule.allowed_access = (S_ISDIR(st.st_mode) ? access : access & fileOnly) & attr.fs;
        rule.parent_fd = fd;
        syscall(SYS_landlock_add_rule, ruleset, LANDLOCK_RULE_PATH_BENEATH, &rule, 0);
        close(fd);
    };
    const uint64_t read = LANDLOCK_ACCESS_FS_EXECUTE | LANDLOCK_ACCESS_FS_READ_FILE | LANDLOCK_ACCESS_FS_READ_DIR;
    for (const auto &r : c.readable)
        add(r, read);
    for (const auto &w : c.writable)
        add(w, attr.fs);
    add("/dev/null", LANDLOCK_ACCESS_FS_READ_FILE | LANDLOCK_ACCESS_FS_WRITE_FILE | kIoctlDev);
    return ruleset;
}

bool restrictToRuleset(int ruleset)
{
    if (prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0)
        return false;
    return syscall(SYS_landlock_restrict_self, ruleset, 0) == 0;
}

} // namespace detail
} // namespace ks::student_build
