// fuzz_world.cpp - libFuzzer target for the world loader: any bytes give a world or diagnostics, and
// an accepted world survives worldToJson -> parseWorld and a few simulated ticks.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>

#include "ks/sim/simulation.h"
#include "ks/sim/world.h"

namespace {

void stillController(const int16_t, const int32_t, const int32_t, const KobukiSensors_t,
                     const accelerometer_t, int16_t *const right, int16_t *const left, const bool)
{
    *right = 150;
    *left = 120;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const std::string text(reinterpret_cast<const char *>(data), size);
    ks::sim::Diagnostics diagnostics;
    std::optional<ks::sim::WorldDef> world = ks::sim::parseWorld(text, "fuzz.json", diagnostics);
    if (!world) {
        if (diagnostics.empty())
            std::abort();   // a rejected world must say why
        for (const ks::sim::Diagnostic &d : diagnostics)
            (void)d.format();
        return 0;
    }
    const std::string written = ks::sim::worldToJson(*world);
    ks::sim::Diagnostics again;
    std::optional<ks::sim::WorldDef> reread = ks::sim::parseWorld(written, "written.json", again);
    if (!reread || ks::sim::worldToJson(*reread) != written)
        std::abort();   // what we write we must read back identically
    // The loader bounds coordinates and sizes, so every accepted world must simulate.
    ks::sim::SimConfig config;
    ks::sim::Simulation sim(*world, config, stillController);
    for (int i = 0; i < 5; ++i)
        sim.tick();
    return 0;
}
