// A blast hole as the fragment analysis measures it: where a charge is and, for a long 3D charge,
// along which axis. sim/Charges.hpp (blastHoles) finds one per charge; analysis/Fragments.hpp
// measures the crushed zone and the radial cracks round it.
#pragma once
#include "core/Dim.hpp"

namespace blastsph {

struct BlastHole {
    /// Compact hole: the charge's centre of mass. Cylindrical hole: the middle of the charge's
    /// axial extent, on the axis through its centre of mass.
    Vec3 centre = Vec3::Zero();
    Vec3 axis = Vec3::Zero();  ///< unit axis of a cylindrical (3D) hole; 0 for a compact one
    double halfLength = 0;     ///< cylindrical: half the axial extent of the charge's particle cells
    double spacing = 0;        ///< cylindrical: the charge's lattice spacing (its particles' largest)
    /// When the charge fires: the least lighting time t_b of its particles (+inf: no detonator
    /// lights it). A hole not yet fired at the time analysed is flagged (HoleReport::fired).
    double firesAt = 0;
    /// An axis with |z| at most this is horizontal (its sign and in-plane axes are chosen otherwise).
    static constexpr double kHorizontal = 1e-9;
};

}  // namespace blastsph
