// cli_list.cpp - 'kobuki-studio list worlds|suites|controllers|monitors' from the one registry.
#include "cli.h"

#include <cstdio>
#include <iostream>

#include "ks/sim/monitors.h"
#include "ks/sim/suite.h"
#include "ks/sim/world.h"

namespace ks::app {

int cmdList(const Args &args)
{
    if (args.empty() || args[0] == "--help" || args[0] == "-h") {
        std::cout << "usage: kobuki-studio list worlds|suites|monitors [--verbose]\n\n"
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
        for (const auto &w : ks::sim::bundledWorlds())
            std::cout << w.name << "\t" << w.title << "\n";
        return kExitOk;
    }
    if (args[0] == "suites") {
        for (const auto &s : ks::sim::bundledSuites())
            std::cout << s.name << "\t" << s.title << "\n";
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
    std::cerr << "kobuki-studio list: unknown kind '" << args[0] << "' (worlds, suites, monitors)\n";
    return kExitUsage;
}

} // namespace ks::app
