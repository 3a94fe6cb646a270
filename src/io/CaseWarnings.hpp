// Advice on valid cases that are known to behave badly (printed by `blastsph run` and `check`,
// never an error): measured limitations recorded in docs/validation.md.
#pragma once
#include <string>
#include <vector>

#include "io/CaseSpec.hpp"

namespace blastsph {

/// One line per warning, naming the case file, line and key. Currently: a plane detonator whose
/// front runs along a lattice axis while the explosive region it sits in has h_factor < 2 and
/// the gradient correction is off (that front is unstable at h = 1.2 dx from the kernel's lattice error; the
/// correction, or h = 2 dx, is measured stable).
std::vector<std::string> caseWarnings(const CaseSpec& spec);

}  // namespace blastsph
