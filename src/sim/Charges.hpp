// Explosive charges: the connected sets of explosive particles. A detonator lights the charge it
// sits in (physics.md section 2: t_b = min_k (t_k + |x - x_k| / D_CJ) over that charge's
// detonators), so holes separated by rock fire at their own times, and a charge painted from
// several regions (a decked charge, a shape built in parts) burns through as one. Each charge is
// also a blast hole of the fragment analysis (blastHoles): its centre of mass and, in 3D, the axis
// of an elongated charge.
#pragma once
#include <cstddef>
#include <functional>
#include <vector>

#include "core/BlastHole.hpp"
#include "core/Dim.hpp"

namespace blastsph {

/// Charge number (0, 1, ...) of each point, -1 where `isExplosive` is false. Two explosive points
/// belong to the same charge when a chain of explosive points links them, each step no longer
/// than `linkFactor` times the larger of the two points' lattice spacings (1.8: lattice
/// neighbours along the axes, the face diagonals and, in 3D, the body diagonals, 1, sqrt 2 and
/// sqrt 3 spacings, not across a gap of one missing particle, 2; with 1.5 a thin inclined charge
/// whose points touch only across body diagonals fell apart into charges without a detonator).
/// Charges are numbered in the order of their first point.
std::vector<int> explosiveCharges(const std::vector<Vec3>& x, const std::vector<double>& spacing,
                                  const std::vector<bool>& isExplosive, double linkFactor = 1.8);

/// Calls f(a, b) once for each pair a < b of member points that explosiveCharges links (no farther
/// apart than linkFactor times the larger of their spacings).
void forEachLink(const std::vector<Vec3>& x, const std::vector<double>& spacing, const std::vector<bool>& isMember,
                 double linkFactor, const std::function<void(std::size_t, std::size_t)>& f);

/// A charge as a blast hole (core/BlastHole.hpp). In 3D a long charge is a cylindrical hole: its
/// axis is the unit principal axis of its mass distribution (the eigenvector of the largest
/// eigenvalue of the mass-weighted covariance), pointing up (z > 0; a horizontal axis, |z| <=
/// BlastHole::kHorizontal: its first component of largest magnitude, to 1e-9, positive), its centre the
/// middle of its particles' cells along that axis, and it is
/// long when that half-extent exceeds kElongated times its radius about the axis (the farthest
/// distance of its particles from the axis plus half a spacing) and spans at least kMinLayers
/// spacings. Otherwise, and in 1D and 2D (where a hole is already a cross-section), the hole is
/// compact: axis 0, centred on the centre of mass.
constexpr double kElongated = 1.5;
constexpr double kMinLayers = 4.0;

/// One blast hole per charge (numbering of explosiveCharges: `chargeOf`, -1 for other points),
/// from the points' positions, masses and lattice spacings, in a `dim`-dimensional case.
std::vector<BlastHole> blastHoles(const std::vector<Vec3>& x, const std::vector<double>& mass,
                                  const std::vector<double>& spacing, const std::vector<int>& chargeOf, int dim);

}  // namespace blastsph
