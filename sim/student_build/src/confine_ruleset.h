// confine_ruleset.h - private to student_build: the Landlock ruleset a confined child restricts itself to.
#pragma once

#include <string>

#include "ks/student_build/confine.h"

namespace ks::student_build::detail {

/**
 * A Landlock ruleset for `c` (close-on-exec fd), or -1 with `why` set when the kernel has no
 * Landlock (or the test switch is on). The child calls restrictToRuleset() between fork and exec.
 */
int makeRuleset(const Confinement &c, std::string *why);

/** In the child, async-signal-safe: no new privileges, then the ruleset. False on failure. */
bool restrictToRuleset(int ruleset);

} // namespace ks::student_build::detail
