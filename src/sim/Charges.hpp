// Explosive charges: the connected sets of explosive particles. A detonator lights the charge it
// sits in (physics.md section 2: t_b = min_k (t_k + |x - x_k| / D_CJ) over that charge's
// detonators), so holes separated by rock fire at their own times, and a charge painted from
// several regions (a decked charge, a shape built in parts) burns through as one. Each charge is
// also a blast hole of the fragment analysis (blastHoles): its centre of mass and, in 3D, the axis
// of an elongated charge.
#pragma once
#include <cstddef>
#include <limits>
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

/// A charge as a blast hole. In 3D an elongated charge is a cylindrical hole: `axis` is the unit
/// principal axis of its mass distribution (the eigenvector of the largest eigenvalue of the
/// mass-weighted covariance; sign: its largest component positive) and `halfLength` the farthest
/// extent of its particles along it from the centre plus half a spacing. A charge is elongated
/// when that half-length exceeds kElongated times its radius about the axis (the farthest
/// distance of its particles from the axis plus half a spacing). Otherwise, and in 1D and 2D
/// (where a hole is already a cross-section), axis = 0 and halfLength = infinity: a compact hole.
struct BlastHole {
    Vec3 centre = Vec3::Zero();  ///< centre of mass
    Vec3 axis = Vec3::Zero();    ///< unit axis of a cylindrical hole, 0 for a compact one
    double halfLength = std::numeric_limits<double>::infinity();
    static constexpr double kElongated = 1.5;
};

/// One blast hole per charge (numbering of explosiveCharges: `chargeOf`, -1 for other points),
/// from the points' positions, masses and lattice spacings, in a `dim`-dimensional case.
std::vector<BlastHole> blastHoles(const std::vector<Vec3>& x, const std::vector<double>& mass,
                                  const std::vector<double>& spacing, const std::vector<int>& chargeOf, int dim);

}  // namespace blastsph
