// Advice on valid cases that are known to behave badly (see CaseWarnings.hpp).
#include "io/CaseWarnings.hpp"

#include <algorithm>
#include <fmt/format.h>

namespace blastsph {

namespace {

/// The h_factor of the explosive the detonator lights: that of the region owning its position
/// (the last region whose shape contains it, as later regions paint over earlier ones) when that
/// region is explosive; otherwise (a detonator just outside its charge, within the one spacing
/// setupParticles allows) the smallest h_factor of the explosive regions, the cautious choice.
double litHFactor(const CaseSpec& spec, const Vec3& position) {
    for (auto r = spec.regions.rbegin(); r != spec.regions.rend(); ++r)
        if (r->shape.contains(position)) {
            if (spec.materials[r->material].kind() == MaterialKind::Explosive) return r->hFactor;
            break;
        }
    double smallest = 1e300;
    for (const auto& r : spec.regions)
        if (spec.materials[r.material].kind() == MaterialKind::Explosive) smallest = std::min(smallest, r.hFactor);
    return smallest;
}

/// Whether some region of the case is made of material k.
bool materialUsed(const CaseSpec& spec, std::size_t k) {
    return std::any_of(spec.regions.begin(), spec.regions.end(),
                       [&](const RegionSpec& r) { return static_cast<std::size_t>(r.material) == k; });
}

}  // namespace

std::vector<std::string> caseWarnings(const CaseSpec& spec) {
    std::vector<std::string> out;
    for (std::size_t k = 0; k < spec.detonators.size(); ++k) {
        const Vec3& n = spec.detonators[k].normal;
        // In 1D every front is a plane one along the lattice; in 2D and 3D a plane detonator's is
        // when its unit normal lies on a lattice axis.
        const bool plane = n.cwiseAbs().maxCoeff() > 1.0 - 1e-9;
        if (!(plane || spec.dim == 1) || spec.numerics.gradientCorrection) continue;
        const double hFactor = litHFactor(spec, spec.detonators[k].position);
        if (hFactor < 2.0)
            out.push_back(fmt::format(
                "{}:{}: key 'detonator[{}].{}': {} is unstable with "
                "h_factor {:g} (the explosive region the detonator sits in; its peak pressure overshoots and "
                "grows with distance, from the kernel's lattice error, and the time step may collapse); set "
                "gradient_correction = true in [numerics], or h_factor = 2.0 for the charge it lights "
                "(docs/validation.md, 2D TNT slab)",
                spec.file.string(), spec.detonators[k].line, k, plane ? "normal" : "position",
                spec.dim == 1 ? "a 1D detonation front (a plane front on the particle lattice)"
                              : "a plane front along a lattice axis",
                hFactor));
    }
    for (std::size_t k = 0; k < spec.materials.size(); ++k) {
        if (!materialUsed(spec, k))
            out.push_back(fmt::format("{}:{}: key 'material[{}]': no [[region]] uses material '{}': it is not in the run",
                                      spec.file.string(), k < spec.materialLines.size() ? spec.materialLines[k] : 0, k,
                                      spec.materials[k].name));
    }
    bool rock = false;
    for (const auto& r : spec.regions) rock |= spec.materials[r.material].isSolid();
    if (!rock)
        for (std::size_t k = 0; k < spec.joints.size(); ++k)
            out.push_back(fmt::format("{}:{}: key 'joint[{}]': a joint acts on rock only, and no region of the case "
                                      "is rock: it has no effect", spec.file.string(), spec.joints[k].line, k));
    for (std::size_t k = 0; k < spec.detonators.size(); ++k)
        if (spec.detonators[k].time >= spec.endTime)
            out.push_back(fmt::format("{}:{}: key 'detonator[{}].time': {:g} s is not before end_time ({:g} s): "
                                      "it fires after the run ends", spec.file.string(), spec.detonators[k].line, k,
                                      spec.detonators[k].time, spec.endTime));
    // A burn interval as long as the run: no particle of that charge burns completely.
    for (std::size_t k = 0; k < spec.regions.size(); ++k) {
        const RegionSpec& r = spec.regions[k];
        const Jwl* j = std::get_if<Jwl>(&spec.materials[r.material].eos);
        if (!j) continue;
        const double dtb = spec.burn.interval(r.spacing, spec.dim, j->Dcj);
        if (dtb >= spec.endTime) {
            const char* key = spec.burn.reactionZone ? "burn.reaction_zone" : "burn.n_b";
            const std::string at = spec.burn.line > 0 ? fmt::format("{}:{}", spec.file.string(), spec.burn.line)
                                                      : spec.file.string();  // the default n_b
            out.push_back(fmt::format("{}: key '{}': the burn interval of region {} ({:.3g} s) is not shorter than "
                                      "end_time ({:g} s): none of its explosive burns completely",
                                      at, key, k, dtb, spec.endTime));
            break;
        }
    }
    // The volume form with the gradient correction: a dense product particle among much thinner
    // ones gets its density rate from their large volumes (docs/design.md, "Continuity equation").
    const auto explosive = [&](const RegionSpec& r) { return spec.materials[r.material].kind() == MaterialKind::Explosive; };
    const NumericsSpec& nu = spec.numerics;
    if (nu.gradientCorrection && nu.volumeContinuity && !nu.volumeContinuityBounded &&
        std::any_of(spec.regions.begin(), spec.regions.end(), explosive))
        out.push_back(fmt::format("{}:{}: key 'numerics.gradient_correction': with continuity = \"{}\" a dense "
                                  "product particle among much thinner ones can be compressed without bound (the "
                                  "paper's rock blast with the correction stopped at 131.6 us); use continuity = "
                                  "\"volume_bounded\" (docs/design.md, \"Continuity equation\")",
                                  spec.file.string(), nu.gradientCorrectionLine,
                                  nu.volumeContinuityGasOnly ? "volume_gas" : "volume"));
    // Elastic rock (no plasticity, no damage) next to an explosive with the paper's interface
    // stress: the push on an oblique hole wall grows with the rock's stress difference (docs/design.md,
    // "The interface stress depends on the axes"). In 1D every wall is normal to the axis.
    if (spec.dim > 1 && !nu.interfaceStressMirrored && std::any_of(spec.regions.begin(), spec.regions.end(), explosive))
        for (std::size_t k = 0; k < spec.materials.size(); ++k) {
            const auto& solid = spec.materials[k].solid;
            if (!solid || solid->plasticity || solid->damage || !materialUsed(spec, k)) continue;
            out.push_back(fmt::format(
                "{}:{}: key 'material[{}]': rock '{}' is elastic (plasticity and damage off) beside an explosive, and "
                "with the paper's interface stress (Eqs. 26-27) the products push harder on a hole wall oblique to the "
                "axes: in the paper's blast with elastic rock they pushed four fingers out along the axes and the run "
                "blew up at 19.5 us; set interface_stress = \"mirrored\" in [numerics] (docs/design.md, \"The "
                "interface stress depends on the axes\")",
                spec.file.string(), k < spec.materialLines.size() ? spec.materialLines[k] : 0, k, spec.materials[k].name));
        }
    if (!spec.gauges.empty() && spec.output.gaugeEvery >= spec.endTime)
        out.push_back(fmt::format("{}:{}: key 'output.gauge_every': {:g} s is not below end_time ({:g} s): the gauges "
                                  "record t = 0 and end_time only", spec.file.string(), spec.output.gaugeEveryLine,
                                  spec.output.gaugeEvery, spec.endTime));
    return out;
}

void printCaseWarnings(const CaseSpec& spec) {
    for (const std::string& w : caseWarnings(spec)) fmt::print(stderr, "blastsph: warning: {}\n", w);
}

}  // namespace blastsph
