// cli_list.cpp - 'kobuki-studio list worlds|suites|scenarios|controllers|monitors' from the one registry.
#include "cli.h"

#include <algorithm>
#include <cstdio>
#include <iostream>

#include "ks/sim/grading/monitors.h"
#include "ks/sim/scenario_test.h"
#include "ks/sim/grading/suite.h"
#include "ks/sim/world.h"

namespace ks::app {

int cmdList(const Args &args)
{
    if (args.empty() || args[0] == "--help" || args[0] == "-h") {
        std::cout << "usage: kobuki-studio list worlds|suites|scenarios|monitors [--verbose]\n\n"
                     "Lists bundled resources by name. 'monitors' lists every grading monitor with\n"
                     "its thresholds (defaults); with --verbose, what each one checks.\n";
        return args.empty() ? kExitUsage : kExitOk;
    }
    const bool verbose = args.size() > 1 && args[1] == "--verbose";
    if (args.size() > (verbose ? 2u : 1u)) {
        std::cerr << "kobuki-studio list: unexpected argument '" << args.back() << "'\n";
        return kExitUsage;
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
    if (args[0] == "suites") {
        for (const auto &s : ks::sim::bundledSuites())
            std::cout << s.name << "\t" << s.title << "\n";
        return kExitOk;
    }
    if (args[0] == "scenarios") {
        for (const auto &s : ks::sim::bundledTestScenarios())
            std::cout << s.name << "\t" << s.title << "\t" << s.path << "\n";
        return kExitOk;
    }
    if (args[0] == "monitors") {
        for (const auto &m : ks::sim::monitorRegistry()) {
            std::printf("%-12s %-30s %s%s%s\n", m.id.c_str(), m.title.c_str(), m.group.c_str(),
                        m.twinOf.empty() ? "" : ", mirrors ", m.twinOf.c_str());
            if (verbose)
                std::printf("             %s\n", m.requirement.c_str());
            for (const auto &t : m.thresholds) {
                std::printf("             %s = %g", t.name.c_str(), t.value);
                if (verbose)
                    std::printf("  (%s)", t.doc.c_str());
                std::printf("\n");
            }
        }
        return kExitOk;
    }
    std::cerr << "kobuki-studio list: unknown kind '" << args[0] << "' (worlds, suites, scenarios, monitors)\n";
    return kExitUsage;
}

} // namespace ks::app
