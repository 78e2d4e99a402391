// cli_list.cpp - 'kobuki-studio list worlds|suites|controllers|monitors' from the one registry.
#include "cli.h"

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
        for (const auto &w : ks::sim::bundledWorlds())
            std::cout << w.name << "\t" << w.title << "\n";
        return kExitOk;
    }
    std::cerr << "kobuki-studio list: unknown kind '" << args[0] << "' (worlds)\n";
    return kExitUsage;
}

} // namespace ks::app
