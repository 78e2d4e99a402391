// ks/sim/portability.h - does a controller grade the same in the robot and the cybersim profile?
//
// The two callers give the controller different odometry (docs/student-guide.md, "Two odometries"):
// the robot's myRIO loop passes netDistance as the distance travelled (never negative) and netAngle
// wrapped to [-180, 180); CyberSim passed a signed netDistance and a cumulative netAngle. A
// controller tuned to one often fails in the other ("worked in CyberSim, not on the robot").
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ks/sim/grading/grade.h"

namespace ks::sim {

/** A source line that relies on one profile's odometry. */
struct OdometryHint {
    std::string file;        ///< set by compareProfiles (the source or a header it includes)
    int line = 0;            ///< 1-based
    std::string code;        ///< the line, trimmed
    std::string why;         ///< "netDistance is never negative on the robot ..."
};

/**
 * Lines (comments ignored) that compare netDistance with a negative value (on the robot it is the
 * distance travelled and never goes below 0) or netAngle with a value beyond +-180 (on the robot it
 * is wrapped to [-180, 180)).
 */
std::vector<OdometryHint> odometryHints(const std::string &sourceText);

/** One requirement of one scenario x seed that fails in one profile and passes (or is not exercised) in the other. */
struct ProfileDifference {
    std::string requirement;
    std::string scenario;
    uint64_t seed = 1;
    Verdict first = Verdict::NotExercised, second = Verdict::NotExercised;  ///< in profile a, b
    std::optional<Evidence> failure;  ///< the failing profile's first failure
    /// First time the two runs' true poses differ by more than 5 cm or 5 deg; -1 when they never do.
    double divergedAt_s = -1.0;
    bool divergenceChecked = false;   ///< false beyond the first 8 differing runs (not rerun)
};

struct PortabilityReport {
    KsProfile first = KS_PROFILE_ROBOT, second = KS_PROFILE_CYBERSIM;
    GradeReport firstReport, secondReport;
    std::vector<ProfileDifference> differences;  ///< requirement order, then scenario, then seed
    std::vector<OdometryHint> hints;
};

/** "robot" / "cybersim". */
const char *profileName(KsProfile profile);

/** The suite with every scenario graded in `profile`. */
SuiteDef withProfile(const SuiteDef &suite, KsProfile profile);

/**
 * Grades `build` in profiles a and b and lists every pass/fail difference; for the first 8
 * differing scenario x seed runs it reruns both (scenarioRun) to find where they first diverge.
 * Hints come from the build's source file and the local headers it includes ("...").
 */
PortabilityReport compareProfiles(const ControllerBuild &build, const SuiteDef &suite, KsProfile a, KsProfile b,
                                  const GradeOptions &options);

/** The human report: both scores, each difference with its moment and divergence, then the hints. */
std::string formatPortability(const PortabilityReport &report);

} // namespace ks::sim
