// The fragment report as files (Fragments.hpp): fragments.csv, one row per fragment;
// fragments.json, the summary, holes, cracks and size distribution; the per-particle fragment id
// as a VTU field.
#include "analysis/Fragments.hpp"

#include <cmath>
#include <fmt/format.h>

#include "io/AtomicFile.hpp"

namespace blastsph {

std::string fragmentsCsv(const FragmentReport& report) {
    std::string csv = "id,first_particle_id,particles,mass,size,diameter,x,y,z,vx,vy,vz\n";
    for (const Fragment& f : report.fragments)
        csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", f.id, f.firstParticle, f.particles, f.mass,
                           f.size, f.diameter, f.centroid[0], f.centroid[1], f.centroid[2], f.velocity[0],
                           f.velocity[1], f.velocity[2]);
    return csv;
}

JsonObject fragmentsJson(const FragmentReport& report) {
    double largest = 0.0;
    long multi = 0;
    for (const Fragment& f : report.fragments) {
        largest = std::max(largest, f.mass);
        multi += f.particles > 1;
    }
    JsonObject j;
    j.add("dimension", static_cast<long>(report.dim))
        .add("damage_threshold", report.damageThreshold)
        .add("smoothing_length", report.hbar)
        .add("solid_particles", report.solidParticles)
        .add("intact_particles", report.intactParticles)
        .add("solid_mass", report.solidMass)
        .add("intact_mass", report.intactMass)
        .add("fragments", static_cast<long>(report.fragments.size()))
        .add("fragments_of_several_particles", multi)
        .add("largest_fragment_mass", largest)
        .add("largest_fragment_fraction", report.solidMass > 0.0 ? largest / report.solidMass : 0.0);
    JsonObject holes;
    for (std::size_t k = 0; k < report.holes.size(); ++k) {
        const HoleReport& h = report.holes[k];
        std::vector<double> lengths, angles, tips;
        std::vector<bool> toFace;
        for (const RadialCrack& c : h.cracks)
            if (c.fromCrushedZone) {
                lengths.push_back(c.length);
                angles.push_back(c.angle);
                tips.push_back(c.tipAngle);
                toFace.push_back(c.reachesFace);
            }
        JsonObject o;
        o.add("centre", std::vector<double>{h.centre[0], h.centre[1], h.centre[2]});
        if (!h.axis.isZero(0.0))
            o.add("axis", std::vector<double>{h.axis[0], h.axis[1], h.axis[2]})
                .add("half_length", h.halfLength)
                .add("spacing", h.spacing);
        o.add("fired", h.fired);
        if (std::isfinite(h.firesAt)) o.add("fires_at", h.firesAt);  // absent: never lit
        o.add("rock_particles_measured", h.measuredParticles)
            .add("hole_radius", h.holeRadius)
            .add("crushed_radius", h.crushedRadius)
            .add("crushed_to_edge", h.crushedToEdge)
            .add("cracks_traced", h.cracksTraced)
            .add("crack_count", static_cast<long>(h.crackCount))
            .add("crack_lengths", lengths)
            .add("crack_angles", angles)
            .add("crack_tip_angles", tips)
            .add("crack_reaches_free_face", toFace)
            .add("cracks_to_free_face", static_cast<long>(h.cracksToFace))
            .add("max_crack_length", h.maxCrackLength)
            .add("mean_crack_length", h.meanCrackLength)
            .add("other_cracks", static_cast<long>(h.cracks.size()) - h.crackCount)
            .add("reference_radius", h.referenceRadius)
            .add("arcs_at_reference_radius", static_cast<long>(h.arcsAtReference));
        if (!h.profile.empty()) {
            std::vector<double> along, rock, wall, crushed, cracks, toFace, longest;
            std::vector<bool> toEdge;
            for (const PlaneProfile& p : h.profile) {
                along.push_back(p.along);
                rock.push_back(static_cast<double>(p.rockParticles));
                wall.push_back(p.holeRadius);
                crushed.push_back(p.crushedRadius);
                toEdge.push_back(p.crushedToEdge);
                cracks.push_back(p.crackCount);
                toFace.push_back(p.cracksToFace);
                longest.push_back(p.maxCrackLength);
            }
            JsonObject profile;
            profile.add("along", along)
                .add("rock_particles", rock)
                .add("hole_radius", wall)
                .add("crushed_radius", crushed)
                .add("crushed_to_edge", toEdge)
                .add("crack_count", cracks)
                .add("cracks_to_free_face", toFace)
                .add("max_crack_length", longest);
            o.add("profile", profile);
        }
        if (!h.ppvDistance.empty()) {
            JsonObject ppv;
            ppv.add("distance", h.ppvDistance)
                .add("median", h.ppvMedian)
                .add("max", h.ppvMax)
                .add("fit_from", h.ppvFitFrom)
                .add("rings_fitted", static_cast<long>(h.ppvRings))
                .add("fitted", h.ppvFitted);
            if (h.ppvRings > 0) ppv.add("fit_to", h.ppvFitTo);  // no ring beyond fit_from: no end to name
            if (h.ppvFitted) ppv.add("coefficient", h.ppvCoefficient).add("exponent", h.ppvExponent);
            o.add("peak_particle_velocity", ppv);
        }
        holes.add(std::to_string(k), o);
    }
    j.add("holes", holes);
    return j;
}

VtuField fragmentVtuField(const FragmentReport& report) {
    VtuField f{"fragment", 1, {}};
    f.data.assign(report.fragmentOf.begin(), report.fragmentOf.end());
    return f;
}

void writeFragmentReport(const std::filesystem::path& dir, const FragmentReport& report) {
    writeFileAtomically(dir / "fragments.csv", fragmentsCsv(report));
    writeFileAtomically(dir / "fragments.json", fragmentsJson(report).str() + "\n");
}

}  // namespace blastsph
