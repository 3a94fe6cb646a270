// Explosive charges: the connected sets of explosive particles. A detonator lights the charge it
// sits in (physics.md section 2: t_b = min_k (t_k + |x - x_k| / D_CJ) over that charge's
// detonators), so holes separated by rock fire at their own times, and a charge painted from
// several regions (a decked charge, a shape built in parts) burns through as one.
#pragma once
#include <cstddef>
#include <vector>

#include "core/Dim.hpp"

namespace blastsph {

/// Charge number (0, 1, ...) of each point, -1 where `isExplosive` is false. Two explosive points
/// belong to the same charge when a chain of explosive points links them, each step no longer
/// than `linkFactor` times the larger of the two points' lattice spacings (1.5: lattice
/// neighbours along the axes and the diagonals of a square lattice, not across a gap of one
/// missing particle). Charges are numbered in the order of their first point.
std::vector<int> explosiveCharges(const std::vector<Vec3>& x, const std::vector<double>& spacing,
                                  const std::vector<bool>& isExplosive, double linkFactor = 1.5);

}  // namespace blastsph
