// Radial cracks round one blast hole, traced in a plane (Fragments.hpp, "Radial cracks").
// Internal to src/analysis.
#pragma once
#include <vector>

#include <Eigen/Core>

#include "analysis/Fragments.hpp"

namespace blastsph {

/// The radial cracks round the hole centred at `centre`, in a plane's coordinates, out to the
/// distance dmax, into hole (its holeRadius and crushedRadius must be set): the circles sampled,
/// their damaged arcs, the cracks and where they reach a free face, and the arcs at the reference
/// radius. rockX and rockDamage are the hole's rock particles in the plane, others every other
/// solid particle near it (fluids, the products, do not close a void); a sample with none of these
/// within hbar is void, and exterior (a free face) when it connects to the edge of the square of
/// half-width voidHalfWidth round the centre.
void traceRadialCracks(HoleReport& hole, const Eigen::Vector2d& centre, const std::vector<Eigen::Vector2d>& rockX,
                       const std::vector<double>& rockDamage, const std::vector<Eigen::Vector2d>& others, double dmax,
                       double voidHalfWidth, double hbar, const FragmentOptions& opt);

}  // namespace blastsph
