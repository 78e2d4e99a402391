// ks/sim/reports.h - grade reports for people and for autograders: summary, JUnit, Gradescope, JSON, CSV.
#pragma once

#include <string>
#include <vector>

#include "ks/sim/grading/grade.h"

namespace ks::sim {

/**
 * The human summary: a requirement x scenario table (pass / FAIL n/m / - not exercised / blank
 * not counted), then each failed requirement with its first failing moment (scenario, seed, time,
 * pose, state), measurement and hint, then the score.
 */
std::string formatSummary(const GradeReport &report);

/** JUnit XML: one <testsuite> per submission x scenario, one <testcase> per scenario x requirement. */
std::string toJUnitXml(const std::vector<GradeReport> &reports);

/**
 * Gradescope results.json: top-level score, execution_time, output, visibility and one test per
 * requirement (name, number, score, max_score, status, output = hint and moment, visibility).
 */
std::string toGradescopeJson(const GradeReport &report);

/**
 * One run's per-monitor results as the JSON array `grade --json` writes under runs[].results
 * (`run --suite --scenario --json` prints the same).
 */
std::string runResultsJson(const RunRecord &run);

/** Every run and verdict, machine-readable (format 1). */
std::string toJson(const GradeReport &report);

/**
 * The class CSV: one row per student; columns student, status, score, max_score, then the points
 * of each requirement counted by the suite, then a note (compile error, missing file).
 */
std::string toClassCsv(const std::vector<GradeReport> &reports, const SuiteDef &suite);

/** Escapes text for XML attributes and content (& < > " ' and control characters). */
std::string xmlEscape(const std::string &text);

/** Writes text to path atomically enough for reports; false and *error on failure. */
bool writeTextFile(const std::string &path, const std::string &text, std::string *error);

} // namespace ks::sim
