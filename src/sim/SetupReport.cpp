// What the initial particle set looks like from the case's point of view (see SetupReport.hpp).
#include "sim/SetupReport.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <fmt/format.h>

#include "sim/Charges.hpp"

namespace blastsph {

template <int D>
std::vector<int> particleCharges(const CaseSpec& spec, const Particles<D>& P, std::vector<Vec3>& x,
                                  std::vector<bool>& explosive) {
    x.resize(P.size());
    explosive.resize(P.size());
    for (std::size_t a = 0; a < P.size(); ++a) {
        x[a] = embed<D>(P.x[a]);
        explosive[a] = spec.materials[P.material[a]].kind() == MaterialKind::Explosive;
    }
    return explosiveCharges(x, P.spacing, explosive);
}

template <int D>
std::size_t nearestParticle(const Particles<D>& P, const Vec3& x) {
    std::size_t nearest = 0;
    double best = 1e300;
    for (std::size_t a = 0; a < P.size(); ++a) {
        const double d = (embed<D>(P.x[a]) - x).squaredNorm();
        if (d < best) { best = d; nearest = a; }
    }
    return nearest;
}

template <int D>
std::vector<std::string> gaugePlacement(const CaseSpec& spec, const Particles<D>& initial, std::vector<std::string>& warnings) {
    std::vector<std::string> lines;
    for (std::size_t k = 0; k < spec.gauges.size(); ++k) {
        const GaugeSpec& g = spec.gauges[k];
        if (!g.follow) {
            lines.push_back(fmt::format("gauge '{}': fixed point ({:.6g}, {:.6g}, {:.6g}) m, SPH-interpolated", g.name,
                                        g.position[0], g.position[1], g.position[2]));
            continue;
        }
        const std::size_t a = nearestParticle<D>(initial, g.position);
        const Vec3 x = embed<D>(initial.x[a]);
        const double d = (x - g.position).norm();
        const std::string& material = spec.materials[initial.material[a]].name;
        lines.push_back(fmt::format("gauge '{}': follows particle {} (material '{}') at ({:.6g}, {:.6g}, {:.6g}) m, "
                                    "{:.3g} mm from its position", g.name, initial.id[a], material, x[0], x[1], x[2], d * 1e3));
        // half the diagonal of a lattice cell: the farthest a point among the particles can be from one
        if (d > 0.5 * std::sqrt(static_cast<double>(D)) * initial.spacing[a] * (1.0 + 1e-6))
            warnings.push_back(fmt::format("{}:{}: key 'gauge[{}].position': the gauge's nearest particle, which it "
                                           "follows, is {:.3g} mm away (material '{}' at ({:.6g}, {:.6g}, {:.6g}) m), "
                                           "more than half a lattice cell: the position is in a gap, an empty hole or "
                                           "beside the particles", spec.file.string(), g.line, k, d * 1e3, material,
                                           x[0], x[1], x[2]));
    }
    return lines;
}

template <int D>
void chargeWarnings(const CaseSpec& spec, const Particles<D>& initial, std::vector<std::string>& warnings) {
    std::vector<Vec3> x;
    std::vector<bool> explosive;
    const std::vector<int> chargeOf = particleCharges<D>(spec, initial, x, explosive);
    const int charges = chargeOf.empty() ? 0 : *std::max_element(chargeOf.begin(), chargeOf.end()) + 1;
    std::vector<Vec3> lo(charges, Vec3::Constant(1e300)), hi(charges, Vec3::Constant(-1e300));
    bool rock = false;
    for (std::size_t a = 0; a < initial.size(); ++a) {
        rock |= spec.materials[initial.material[a]].isSolid();
        if (chargeOf[a] < 0) continue;
        const auto c = static_cast<std::size_t>(chargeOf[a]);
        const Vec3 margin = Vec3::Constant(1.5 * initial.spacing[a]);
        lo[c] = lo[c].cwiseMin(x[a] - margin);
        hi[c] = hi[c].cwiseMax(x[a] + margin);
    }
    if (!rock) return;
    // the nearest rock particle to each charge's box (widened by 1.5 spacings): 0 where one lies in it
    std::vector<double> nearestRock(charges, 1e300);
    for (std::size_t a = 0; a < initial.size(); ++a)
        if (spec.materials[initial.material[a]].isSolid())
            for (int c = 0; c < charges; ++c) {
                const Vec3 outside = (lo[c] - x[a]).cwiseMax(x[a] - hi[c]).cwiseMax(0.0);
                nearestRock[c] = std::min(nearestRock[c], outside.norm());
            }
    for (std::size_t k = 0; k < spec.detonators.size(); ++k) {
        const std::size_t a = nearestParticle<D>(initial, spec.detonators[k].position);
        if (chargeOf[a] < 0) continue;
        const double gap = nearestRock[static_cast<std::size_t>(chargeOf[a])];
        if (gap > 0)
            warnings.push_back(fmt::format("{}:{}: key 'detonator[{}].position': the charge it lights touches no rock "
                                           "(none within 1.5 spacings of it; the nearest lies {:.3g} mm beyond): a hole "
                                           "beside the block, or a decoupled charge (a void or a gas between charge and "
                                           "wall, which the products cross before they reach the rock)?",
                                           spec.file.string(), spec.detonators[k].line, k, gap * 1e3));
    }
}

template <int D>
std::vector<BlastHole> chargeHoles(const CaseSpec& spec, const Particles<D>& initial) {
    std::vector<Vec3> x;
    std::vector<bool> explosive;
    const std::vector<int> chargeOf = particleCharges<D>(spec, initial, x, explosive);
    std::vector<BlastHole> holes = blastHoles(x, initial.mass, initial.spacing, chargeOf, D);
    for (BlastHole& h : holes) h.firesAt = std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < initial.size(); ++a)
        if (chargeOf[a] >= 0) {
            double& t = holes[static_cast<std::size_t>(chargeOf[a])].firesAt;
            t = std::min(t, initial.burnTime[a]);
        }
    return holes;
}

template std::vector<int> particleCharges<1>(const CaseSpec&, const Particles<1>&, std::vector<Vec3>&, std::vector<bool>&);
template std::vector<int> particleCharges<2>(const CaseSpec&, const Particles<2>&, std::vector<Vec3>&, std::vector<bool>&);
template std::vector<int> particleCharges<3>(const CaseSpec&, const Particles<3>&, std::vector<Vec3>&, std::vector<bool>&);
template std::size_t nearestParticle<1>(const Particles<1>&, const Vec3&);
template std::size_t nearestParticle<2>(const Particles<2>&, const Vec3&);
template std::size_t nearestParticle<3>(const Particles<3>&, const Vec3&);
template void chargeWarnings<1>(const CaseSpec&, const Particles<1>&, std::vector<std::string>&);
template void chargeWarnings<2>(const CaseSpec&, const Particles<2>&, std::vector<std::string>&);
template void chargeWarnings<3>(const CaseSpec&, const Particles<3>&, std::vector<std::string>&);
template std::vector<std::string> gaugePlacement<1>(const CaseSpec&, const Particles<1>&, std::vector<std::string>&);
template std::vector<std::string> gaugePlacement<2>(const CaseSpec&, const Particles<2>&, std::vector<std::string>&);
template std::vector<std::string> gaugePlacement<3>(const CaseSpec&, const Particles<3>&, std::vector<std::string>&);
template std::vector<BlastHole> chargeHoles<1>(const CaseSpec&, const Particles<1>&);
template std::vector<BlastHole> chargeHoles<2>(const CaseSpec&, const Particles<2>&);
template std::vector<BlastHole> chargeHoles<3>(const CaseSpec&, const Particles<3>&);

}  // namespace blastsph
