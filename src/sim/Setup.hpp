// Initial particle set from the case's regions: one lattice per region (points at
// origin + (i + 1/2) spacing inside the shape; a later region paints over earlier ones), initial
// state from the region or material, program-burn lighting times (Eqs. 1-2; a detonator lights
// the charge, the connected explosive particles, that it sits in: sim/Charges.hpp), smoothing
// lengths. Also checks what can only be checked with particles: more particles than the machine's
// memory holds (before any is made), zero particles, detonators outside any explosive, charges
// without a detonator. Errors are InputError naming the case file, line and key.
#pragma once
#include "io/CaseSpec.hpp"
#include "sph/Particles.hpp"

namespace blastsph {

template <int D>
Particles<D> setupParticles(const CaseSpec& spec);

/// Centre of mass of each explosive charge (sim/Charges.hpp) of the initial particle set, in
/// charge order: the blast holes of the fragment analysis.
template <int D>
std::vector<Vec3> chargeCentres(const CaseSpec& spec, const Particles<D>& initial);

/// The particle nearest x (the one a material gauge follows; the first of equals).
template <int D>
std::size_t nearestParticle(const Particles<D>& P, const Vec3& x);

/// Where the case's gauges sit in the initial particle set, one line per gauge (for `check`), and
/// warnings for material gauges whose particle lies more than half a lattice cell diagonal from
/// the requested point (in a gap, an empty hole or beside the particles).
template <int D>
std::vector<std::string> gaugePlacement(const CaseSpec& spec, const Particles<D>& initial, std::vector<std::string>& warnings);

/// In a case with rock, a warning for each detonator whose charge has no rock particle within 1.5
/// spacings of its bounding box (a hole placed beside the block: it would blast nothing).
template <int D>
void chargeWarnings(const CaseSpec& spec, const Particles<D>& initial, std::vector<std::string>& warnings);

/// Burn interval Delta t_b of Eq. 2 (n_b form, generalised: n_b / (D_cj sqrt(sum 1/dx_i^2))) or w/D_cj.
double burnInterval(const BurnSpec& burn, double spacing, int dim, double Dcj);

}  // namespace blastsph
