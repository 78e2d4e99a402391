// cli_list.cpp - 'kobuki-studio list worlds|suites|controllers|monitors' from the one registry.
#include "cli.h"

#include <algorithm>
#include <iostream>

#include "ks/sim/world.h"

namespace ks::app {

int cmdList(const Args &args)
{
    if (args.empty() || args[0] == "--help") {
        std::cout << "usage: kobuki-studio list worlds\n\nLists bundled resources by name.\n";
        return args.empty() ? kExitUsage : kExitOk;
    }
    if (args[0] == "worlds") {
        // One world per line: the name (for --world NAME) in an aligned column, then its title.
        const std::vector<ks::sim::WorldEntry> worlds = ks::sim::bundledWorlds();
        if (worlds.empty()) {
            std::cerr << "kobuki-studio list: no bundled worlds found in " << ks::sim::resourcesDir()
                      << "/worlds (set KS_RESOURCES_DIR)\n";
            return kExitUsage;
        }
        size_t width = 0;
        for (const auto &w : worlds)
            width = std::max(width, w.name.size());
        for (const auto &w : worlds)
            std::cout << w.name << std::string(width + 2 - w.name.size(), ' ')
                      << (w.title.empty() ? "(does not load: see 'kobuki-studio run --world " + w.name + "')"
                                          : w.title)
                      << "\n";
        return kExitOk;
    }
    std::cerr << "kobuki-studio list: unknown kind '" << args[0] << "' (worlds)\n";
    return kExitUsage;
}

} // namespace ks::app
