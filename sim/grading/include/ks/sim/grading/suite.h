// ks/sim/suite.h - grading suites as data: scenarios (world, start, presses, goal, seeds) and points.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

extern "C" {
#include "ks/odometry.h"
}
#include "ks/sim/diagnostic.h"
#include "ks/sim/grading/monitors.h"
#include "ks/sim/world.h"

namespace ks::sim {

/** One scenario of a suite: everything that, with the controller and a seed, fixes a run. */
struct ScenarioDef {
    std::string name;                   ///< id, e.g. "obstacle-front"
    std::string title;
    std::string world;                  ///< bundled world name or a path (relative to the suite file)
    std::optional<Pose> start;          ///< overrides the world's start pose
    double jitterXY_m = 0.0;            ///< start position jitter, uniform +-, per seed
    double jitterYaw_deg = 0.0;         ///< start heading jitter, uniform +-, per seed
    std::vector<PressDef> presses;      ///< scripted presses; empty = the world's (or the profile's auto press)
    double duration_s = 60.0;
    std::optional<GoalDef> goal;        ///< overrides the world's goal region
    KsProfile profile = KS_PROFILE_ROBOT;
    int seeds = 3;                      ///< runs with seeds 1..seeds
    std::vector<std::string> monitors;  ///< monitors that count in this scenario, report order
    std::map<std::string, Thresholds> thresholds;  ///< per monitor id; overrides the suite's
    int line = 0;                       ///< where it starts in the suite file
};

/** A suite file (resources/suites/NAME.json), format version 1. */
struct SuiteDef {
    int formatVersion = 1;
    std::string name;
    std::string title;
    std::string description;
    std::string sourcePath;
    std::map<std::string, double> points;           ///< per monitor id; unlisted = 0 (reported, not scored)
    std::map<std::string, Thresholds> thresholds;   ///< suite-wide overrides per monitor id
    std::vector<ScenarioDef> scenarios;

    /** Thresholds of a monitor in a scenario: suite overrides, then the scenario's. */
    Thresholds thresholdsFor(const ScenarioDef &scenario, const std::string &monitorId) const;
    /** Every monitor id counted by some scenario, in registry order. */
    std::vector<std::string> monitorIds() const;
};

/**
 * Parses a suite; on error returns nullopt and appends diagnostics naming file, line and field
 * (unknown keys, monitors and thresholds get a "did you mean" hint). `checkWorlds` also resolves
 * every scenario's world.
 */
std::optional<SuiteDef> parseSuite(const std::string &jsonText, const std::string &fileName,
                                   Diagnostics &diagnostics, bool checkWorlds = true);

/** Loads a suite file. */
std::optional<SuiteDef> loadSuite(const std::string &path, Diagnostics &diagnostics,
                                  bool checkWorlds = true);

/** Bundled suites (resources/suites/ *.json): one registry for menus, `list suites` and tests. */
struct SuiteEntry {
    std::string name;
    std::string title;
    std::string path;
};
std::vector<SuiteEntry> bundledSuites();

/** A bundled suite name or a path. */
std::optional<SuiteDef> resolveSuite(const std::string &nameOrPath, Diagnostics &diagnostics);

/** The world of a scenario resolved against the suite (bundled name, or a path relative to it). */
std::optional<WorldDef> scenarioWorld(const SuiteDef &suite, const ScenarioDef &scenario,
                                      Diagnostics &diagnostics);

/** The start pose of one seed: the scenario's (or world's) start plus deterministic jitter. */
Pose jitteredStart(const ScenarioDef &scenario, const Pose &base, uint64_t seed);

} // namespace ks::sim
