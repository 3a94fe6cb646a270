// Fragment analysis of a run's particles (at the end of a run) or of a snapshot file
// (`blastsph fragments CASE SNAPSHOT.vtu`): fragments (Fragments.hpp), crushed zone and radial
// cracks round each charge (centred on its initial centre of mass), size distribution with Rosin-Rammler and
// Swebrec fits (SizeDistribution.hpp). Writes fragments.csv, fragments.json, passing.csv and
// size_distribution.json into the given directory.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "core/BlastHole.hpp"
#include "io/CaseSpec.hpp"
#include "sph/Particles.hpp"

namespace blastsph {

/// Analyse and write; returns a short human-readable summary. `holes`: one hole per explosive
/// charge, centred on the charge's initial centre of mass or, for a long 3D charge, on the middle
/// of its length along its axis (chargeHoles of the particles as set up, sim/SetupReport.hpp),
/// not on its detonators: a charge primed at one end, or by two detonators, is one hole.
template <int D>
std::string writeFragmentAnalysis(const Particles<D>& P, const CaseSpec& spec, const std::vector<BlastHole>& holes,
                                  const std::filesystem::path& dir, double damageThreshold);

/// Read a snapshot written by a run of `spec` and analyse it. An error in the snapshot (a field
/// missing or without the components a particle needs, other particles) names the snapshot; an
/// output folder `dir` that is not a directory, or cannot be written, is named itself.
std::string fragmentsFromSnapshot(const CaseSpec& spec, const std::filesystem::path& vtu,
                                  const std::filesystem::path& dir, double damageThreshold);

}  // namespace blastsph
