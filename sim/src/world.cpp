// World loading (placeholder until the simulator issue lands: reports that worlds are not supported yet).
#include "ks/sim/world.h"

namespace ks::sim {

std::optional<WorldDef> loadWorld(const std::string &path, Diagnostics &diagnostics)
{
    diagnostics.push_back({Severity::Error, path, 0, 0, "", "world files are not supported yet", ""});
    return std::nullopt;
}

} // namespace ks::sim
