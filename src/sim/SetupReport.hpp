// The initial particle set seen from the case: the charge of each particle and each charge's
// centre and axis (the blast holes of the fragment analysis), the particle each material gauge follows, and
// the set-up's warnings (a gauge far from every particle, a charge that touches no rock), which
// `run` and `check` print. Warnings name the case file, line and key, as io/CaseWarnings' do.
#pragma once
#include <string>
#include <vector>

#include "io/CaseSpec.hpp"
#include "sim/Charges.hpp"
#include "sph/Particles.hpp"

namespace blastsph {

/// The charge of each particle (-1: not explosive; sim/Charges.hpp), with the positions and the
/// explosive flags it was found from.
template <int D>
std::vector<int> particleCharges(const CaseSpec& spec, const Particles<D>& P, std::vector<Vec3>& x,
                                 std::vector<bool>& explosive);

/// The blast hole of each explosive charge of the initial particle set, in charge order: its
/// centre of mass and, for an elongated 3D charge, its axis (sim/Charges.hpp blastHoles), and
/// when it fires (the least lighting time of its particles). The holes of the fragment analysis.
template <int D>
std::vector<BlastHole> chargeHoles(const CaseSpec& spec, const Particles<D>& initial);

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

}  // namespace blastsph
