// Advice on valid cases that are known to behave badly (printed by `blastsph run` and `check`,
// never an error): measured limitations recorded in docs/validation.md.
#pragma once
#include <string>
#include <vector>

#include "io/CaseSpec.hpp"

namespace blastsph {

/// One line per warning, naming the case file, line and key. Currently: a detonator whose front is
/// a plane one along a lattice axis (any detonator in 1D, a plane detonator with its normal on an
/// axis in 2D and 3D) while the explosive region it sits in has h_factor < 2 and
/// the gradient correction is off (that front is unstable at h = 1.2 dx from the kernel's lattice error; the
/// correction, or h = 2 dx, is measured stable); joints in a case without rock; a detonator that
/// fires after end_time; gauges sampled less often than once before end_time.
std::vector<std::string> caseWarnings(const CaseSpec& spec);

/// Print caseWarnings to stderr as "blastsph: warning: ..." lines (`run` and `check` call it
/// once the case has been set up, so that a case the set-up refuses gets its error alone).
void printCaseWarnings(const CaseSpec& spec);

}  // namespace blastsph
