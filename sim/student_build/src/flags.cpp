// The student compile rule (from nav's generated ks/student_flags.h) and where the nav runtime is.
#include "ks/student_build/flags.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "ks/student_flags.h"

namespace fs = std::filesystem;

namespace ks::student_build {
namespace {

std::vector<std::string> split(const char *flags)
{
    std::vector<std::string> out;
    std::istringstream in(flags);
    for (std::string f; in >> f;)
        out.push_back(f);
    return out;
}

std::string env(const char *name)
{
    const char *v = std::getenv(name);
    return v ? v : "";
}

} // namespace

std::vector<std::string> studentRuleFlags() { return split(KS_STUDENT_C_FLAGS); }
std::vector<std::string> myRioTargetFlags() { return split(KS_ARM_C_FLAGS); }
std::vector<std::string> myRioLinkFlags() { return split(KS_ARM_LINK_FLAGS); }

bool hasCourseHeaders(const std::string &dir)
{
    std::error_code ec;
    return !dir.empty() && fs::is_regular_file(fs::path(dir) / "include" / "kobukiNavigationStatechart.h", ec);
}

bool hasRobotRuntime(const std::string &dir)
{
    std::error_code ec;
    return !dir.empty() && fs::is_regular_file(fs::path(dir) / "include" / "ks" / "loop.h", ec);
}

std::string navRuntimeDir()
{
    if (const std::string e = env("KS_NAV_DIR"); !e.empty())
        return e;
    std::error_code ec;
    std::vector<fs::path> candidates;
    if (const std::string res = env("KS_RESOURCES_DIR"); !res.empty())
        candidates.insert(candidates.end(), {fs::path(res) / "nav", fs::path(res).parent_path() / "nav"});
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        const fs::path prefix = exe.parent_path().parent_path();
        candidates.insert(candidates.end(), {prefix / "share" / "kobuki-studio" / "nav",
                                             prefix / "resources" / "nav", exe.parent_path() / "resources" / "nav"});
    }
    for (const auto &c : candidates) {
        if (hasCourseHeaders(c.string()))
            return fs::absolute(c, ec).lexically_normal().string();
    }
#ifdef KS_SOURCE_NAV_DIR
    return KS_SOURCE_NAV_DIR;
#else
    return "nav";
#endif
}

std::vector<std::string> navRuntimeSources(const std::string &navDir, bool withNiLibrary)
{
    std::vector<std::string> out;
    std::error_code ec;
    for (const char *sub : {"src", "port/myrio", "compat"}) {
        if (withNiLibrary && std::string(sub) == "compat")
            continue;   // NI's own MyRio.c/NiFpga.c replace the stand-ins
        std::vector<std::string> files;
        for (const auto &e : fs::directory_iterator(fs::path(navDir) / sub, ec)) {
            const std::string name = e.path().filename().string();
            if (!e.is_regular_file(ec) || e.path().extension() != ".c")
                continue;
            const std::string skip = withNiLibrary ? "_stub.c" : "_ni.c";
            if (name.size() > skip.size() && name.compare(name.size() - skip.size(), skip.size(), skip) == 0)
                continue;
            files.push_back(fs::absolute(e.path(), ec).lexically_normal().string());
        }
        std::sort(files.begin(), files.end());
        out.insert(out.end(), files.begin(), files.end());
    }
    return out;
}

std::string defaultObjectCacheDir()
{
    fs::path base;
    if (const std::string x = env("XDG_CACHE_HOME"); !x.empty())
        base = x;
    else if (const std::string h = env("HOME"); !h.empty())
        base = fs::path(h) / ".cache";
    else
        base = fs::temp_directory_path() / "kobuki-studio-cache";
    return (base / "kobuki-studio" / "robot-objects").string();
}

} // namespace ks::student_build
