// Where bundled resources live, and the registry of bundled worlds.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "ks/sim/world.h"

namespace fs = std::filesystem;

namespace ks::sim {

std::string resourcesDir()
{
    if (const char *env = std::getenv("KS_RESOURCES_DIR"); env && *env)
        return env;
    std::error_code ec;
    // Next to the executable: <prefix>/bin/kobuki-studio -> <prefix>/resources or <prefix>/share/kobuki-studio
    fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        for (fs::path p : {exe.parent_path().parent_path() / "resources",
                           exe.parent_path().parent_path() / "share" / "kobuki-studio",
                           exe.parent_path() / "resources"}) {
            if (fs::is_directory(p / "worlds", ec))
                return p.string();
        }
    }
#ifdef KS_SOURCE_RESOURCES_DIR
    return KS_SOURCE_RESOURCES_DIR;
#else
    return "resources";
#endif
}

std::vector<WorldEntry> bundledWorlds()
{
    std::vector<WorldEntry> out;
    std::error_code ec;
    fs::path dir = fs::path(resourcesDir()) / "worlds";
    for (const auto &e : fs::directory_iterator(dir, ec)) {
        if (e.path().extension() != ".json")
            continue;
        WorldEntry w;
        w.name = e.path().stem().string();
        w.path = fs::absolute(e.path()).string();
        Diagnostics d;
        if (auto def = loadWorld(w.path, d))
            w.title = def->title;
        out.push_back(std::move(w));
    }
    std::sort(out.begin(), out.end(), [](const auto &a, const auto &b) { return a.name < b.name; });
    return out;
}

} // namespace ks::sim
