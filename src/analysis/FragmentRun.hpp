// Fragment analysis of a run's particles (at the end of a run) or of a snapshot file
// (`blastsph fragments CASE SNAPSHOT.vtu`): fragments (Fragments.hpp), crushed zone and radial
// cracks round each charge (centred on its initial centre of mass), size distribution with Rosin-Rammler and
// Swebrec fits (SizeDistribution.hpp). Writes fragments.csv, fragments.json, passing.csv and
// size_distribution.json into the given directory; `blastsph fragments CASE RUN` does so for every
// snapshot of a run and writes the holes' history (fragmentHistory).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/Fragments.hpp"
#include "core/BlastHole.hpp"
#include "io/CaseSpec.hpp"
#include "sph/Particles.hpp"

namespace blastsph {

/// Analyse and write; returns a short human-readable summary. `holes`: one hole per explosive
/// charge, centred on the charge's initial centre of mass or, for a long 3D charge, on the middle
/// of its length along its axis (chargeHoles of the particles as set up, sim/SetupReport.hpp),
/// not on its detonators: a charge primed at one end, or by two detonators, is one hole.
/// `time`: the particles' time, the label of fragments.vtu. `out`, when given, receives the report.
template <int D>
std::string writeFragmentAnalysis(const Particles<D>& P, const CaseSpec& spec, const std::vector<BlastHole>& holes,
                                  const std::filesystem::path& dir, double damageThreshold, double time,
                                  FragmentReport* out = nullptr);

/// Read a snapshot written by a run of `spec` and analyse it. An error in the snapshot (a field
/// missing or without the components a particle needs, other particles) names the snapshot; an
/// output folder `dir` that is not a directory, or cannot be written, is named itself.
std::string fragmentsFromSnapshot(const CaseSpec& spec, const std::filesystem::path& vtu,
                                  const std::filesystem::path& dir, double damageThreshold);

/// The snapshots of a run (`run`/snapshots/snap_*.vtu, or the snap_*.vtu of `run` itself), in name
/// order. Errors: not a folder; no snapshot in it.
std::vector<std::filesystem::path> runSnapshots(const std::filesystem::path& run);

/// Every snapshot of a run analysed as fragmentsFromSnapshot does, each into
/// dir/fragments_history/<snapshot name>/, and the history of each hole written to
/// dir/fragments_history.csv (time,snapshot,hole,hole_radius,crushed_radius,crushed_to_edge,
/// crack_count,cracks_to_free_face,max_crack_length,fragments,intact_mass_fraction,ppv_coefficient,
/// ppv_exponent (the fitted PPV = K d^-beta, empty where not fitted); SI units, one
/// row per snapshot and hole, or one per snapshot with the hole columns empty in a case without a
/// charge). Returns the same as a table in mm and us.
std::string fragmentHistory(const CaseSpec& spec, const std::filesystem::path& run, const std::filesystem::path& dir,
                            double damageThreshold);

}  // namespace blastsph
