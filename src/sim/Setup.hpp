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


}  // namespace blastsph
