#include "physics/SolidStress.hpp"

#include <algorithm>
#include <cmath>

#include "material/DruckerPrager.hpp"
#include "physics/ArtificialStress.hpp"
#include "physics/StressSplit.hpp"

namespace blastsph {

namespace {

template <int D>
double smoothingLength(const Particles<D>& P, std::size_t a, double hMaxFactor) {
    double ratio = P.rho0[a] / P.rho[a];
    if constexpr (D == 2) ratio = std::sqrt(ratio);
    if constexpr (D == 3) ratio = std::cbrt(ratio);
    return std::min(P.h0[a] * ratio, hMaxFactor * P.h0[a]);
}

/// Pressure of the rock: the equation of state's, but with plasticity on never below the
/// Drucker-Prager apex p_apex = -kc/(3 alpha_phi): the rock carries no mean tension beyond the apex
/// (the apex return of the mean stress, kept in the pressure since density is the state variable).
double solidPressure(const SolidModel& s, const SolidEos& eos, double rho, double e, double pApex) {
    const double p = eos.pressure(rho, e);
    return s.plasticity ? std::max(p, pApex) : p;
}

/// The Drucker-Prager surface of a particle: static, or with Zhao's (2000) rate-dependent
/// compressive strength at the loading rate E * effective strain rate of its velocity gradient.
template <int D>
DruckerPrager yieldSurface(const SolidModel& s, const typename Dim<D>::Tensor& gradv) {
    if (!s.rateDependent) return DruckerPrager::fromStrengths(s.sigmaC, s.sigmaT);
    const Mat3 L = embedTensor<D>(gradv);
    const Mat3 epsDot = 0.5 * (L + L.transpose());
    const double rate = s.E * std::sqrt(2.0 / 3.0 * epsDot.squaredNorm());
    return DruckerPrager::fromStrengths(zhaoCompressiveStrength(s.sigmaC, rate, s.zhaoA, s.zhaoRate0), s.sigmaT);
}

double apexPressure(const DruckerPrager& dp) { return dp.alphaPhi > 0 ? -dp.kc / (3.0 * dp.alphaPhi) : -1e300; }

/// Particle a's surface: the context's precomputed one, or computed from its grad v.
template <int D>
DruckerPrager yieldSurface(const Particles<D>& P, const SolidContext& ctx, std::size_t a) {
    return ctx.yield ? ctx.yield[a] : yieldSurface<D>(*ctx.material.solid, P.gradv[a]);
}

/// Apex pressure of particle a (of its own, possibly rate-dependent, surface).
template <int D>
double apexPressure(const Particles<D>& P, const SolidContext& ctx, std::size_t a) {
    return ctx.material.solid->plasticity ? apexPressure(yieldSurface(P, ctx, a)) : -1e300;
}

/// Largest damage the active flaws allow: n_act/n_tot (Benz & Asphaug 1995), or 1 with the cap off.
double damageCap(const SolidModel& s, int nAct, int nTot) {
    if (nAct <= 0) return 0.0;
    return s.damageCap ? activeFlawCap(nAct, nTot) : 1.0;
}

/// Undamaged stress -p I + S from the current density and deviator.
template <int D>
Mat3 undamagedStress(const Particles<D>& P, const SolidModel& s, const SolidEos& eos, std::size_t a, double pApex) {
    return -solidPressure(s, eos, P.rho[a], P.e[a], pApex) * Mat3::Identity() + P.S[a];
}

/// n_act of particle a (Grady-Kipp): its flaws whose activation strain the local tensile strain
/// sigma1/E of the undamaged stress has reached (scaled by the particle's flaw strength, a joint's
/// weaker rock). Below the stress of its weakest flaw none is active, and sigma1 is not needed:
/// in 3D a sign test tells that case, which is most rock most of the time (compressed or
/// unloaded), without the eigen-decomposition (docs/benchmarks.md, 2026-12-21 evening). In 1D and
/// 2D sigma1 has a closed form about as cheap as the test.
template <int D>
int activeFlawCount(const Particles<D>& P, const SolidModel& s, const SolidEos& eos, const FlawTable& flaws,
                    std::size_t slot, std::size_t a, double pApex) {
    const Mat3 sigma = undamagedStress(P, s, eos, a, pApex);
    if constexpr (D == 3)
        if (maxPrincipalStressBelow(sigma, s.E * P.flawStrength[a] * flaws.minActivationStrain(slot))) return 0;
    return flaws.activeFlaws(slot, localTensileStrain(sigma, s.E) / P.flawStrength[a]);
}

}  // namespace

template <int D>
void solidStateUpdate(Particles<D>& P, const SolidContext& ctx, std::size_t begin, std::size_t end) {
    const SolidModel& s = *ctx.material.solid;
    const SolidEos& eos = std::get<SolidEos>(ctx.material.eos);
    const auto& nu = ctx.numerics;
    const bool damage = s.damage && ctx.flaws;
#pragma omp parallel for schedule(static)
    for (std::size_t a = begin; a < end; ++a) {
        P.h[a] = smoothingLength(P, a, nu.hMaxFactor);
        const double p = solidPressure(s, eos, P.rho[a], P.e[a], apexPressure(P, ctx, a));
        P.p[a] = p;
        P.c[a] = s.pWaveSpeed(P.rho[a], eos.bulkModulus(P.rho[a], P.e[a]));
        const Mat3 sigma0 = -p * Mat3::Identity() + P.S[a];
        const Mat3 sigma = damage ? damagedStress(sigma0, P.damage[a]) : sigma0;  // Eqs. 9-13
        P.stress[a] = sigma;
        P.sigmaOverRho2[a] = solidStressOverRho2<D>(sigma, P.rho[a]);
        if (nu.artificialStress)
            P.artificialStress[a] = artificialStressBlock<D>(sigma, P.rho[a], nu.artificialStressEpsilon);
        else
            P.artificialStress[a].setZero();
    }
}

template <int D>
void solidRates(Particles<D>& P, const SolidContext& ctx, std::size_t begin, std::size_t end) {
    const SolidModel& s = *ctx.material.solid;
    const SolidEos& eos = std::get<SolidEos>(ctx.material.eos);
    const double G = s.G;
    const bool damage = s.damage && ctx.flaws;
#pragma omp parallel for schedule(static)
    for (std::size_t a = begin; a < end; ++a) {
        const double pApex = apexPressure(P, ctx, a);
        const Mat3 L = embedTensor<D>(P.gradv[a]);  // L_ij = dv_i/dx_j
        const Mat3 epsDot = 0.5 * (L + L.transpose());
        const Mat3 omega = 0.5 * (L - L.transpose());
        const Mat3& S = P.S[a];
        // Jaumann rate (physics.md section 4)
        P.dSdt[a] = 2.0 * G * (epsDot - epsDot.trace() / 3.0 * Mat3::Identity()) + S * omega.transpose() + omega * S;
        P.ddamageRootdt[a] = 0;
        if (damage && P.flawSlot[a] >= 0) {
            const int nAct = activeFlawCount(P, s, eos, *ctx.flaws, static_cast<std::size_t>(P.flawSlot[a]), a, pApex);
            const int nTot = ctx.flaws->flawCount(static_cast<std::size_t>(P.flawSlot[a]));
            if (nAct > 0 && P.damage[a] < damageCap(s, nAct, nTot))
                P.ddamageRootdt[a] = damageRate(nAct, P.c[a], P.h[a], s.crackGrowth);  // Grady-Kipp growth
        }
    }
}

template <int D>
void solidCorrections(Particles<D>& P, const SolidContext& ctx, SolidStage stage, std::size_t begin, std::size_t end) {
    const SolidModel& s = *ctx.material.solid;
    const SolidEos& eos = std::get<SolidEos>(ctx.material.eos);
    const bool endOfStep = stage == SolidStage::EndOfStep;
    if (!s.plasticity && !endOfStep) return;
    const bool damage = s.damage && ctx.flaws && endOfStep;
#pragma omp parallel for schedule(static)
    for (std::size_t a = begin; a < end; ++a) {
        const DruckerPrager yield = yieldSurface(P, ctx, a);
        const double pApex = s.plasticity ? apexPressure(yield) : -1e300;
        if (s.plasticity) {
            // Return mapping on the undamaged state, from the floored pressure: the apex return of
            // the mean stress is the floor pApex, so beyond the apex S is scaled to zero. Its
            // volumetric part is not counted as plastic strain: the density keeps the excess, and
            // counting it at every mapping would add it again each step (docs/design.md).
            double p = solidPressure(s, eos, P.rho[a], P.e[a], pApex);
            const double plastic = yield.returnMap(P.S[a], p, s.G, s.K);
            if (endOfStep) P.plasticStrain[a] += plastic;
        }
        if (damage && P.flawSlot[a] >= 0) {
            // D = (D^(1/3))^3, never decreasing, capped at n_act/n_tot (Benz & Asphaug 1995) or 1
            const std::size_t slot = static_cast<std::size_t>(P.flawSlot[a]);
            const int nAct = activeFlawCount(P, s, eos, *ctx.flaws, slot, a, pApex);
            const double cap = damageCap(s, nAct, ctx.flaws->flawCount(slot));
            const double root = std::max(P.damageRoot[a], 0.0);
            double Dnew = std::max(P.damage[a], std::min(root * root * root, cap));
            // Volumetric failure: rock stretched by more than 1% in volume has separated (far past
            // any tensile strength); it fails fully so that expanded fragments carry no tension.
            if (P.rho[a] < (1.0 - SolidModel::kSeparationStrain) * eos.rho0) Dnew = 1.0;
            P.damage[a] = std::min(Dnew, 1.0);
            P.damageRoot[a] = std::cbrt(P.damage[a]);
        }
    }
}

template <int D>
void solidYieldSurfaces(const Particles<D>& P, const SolidModel& s, DruckerPrager* out, std::size_t begin, std::size_t end) {
#pragma omp parallel for schedule(static)
    for (std::size_t a = begin; a < end; ++a) out[a] = yieldSurface<D>(s, P.gradv[a]);
}

template <int D>
FlawTable assignFlaws(Particles<D>& P, int mat, const SolidModel& s) {
    std::vector<std::size_t> members;
    for (std::size_t a = 0; a < P.size(); ++a)
        if (P.material[a] == mat) members.push_back(a);
    std::sort(members.begin(), members.end(), [&](std::size_t a, std::size_t b) { return P.id[a] < P.id[b]; });
    double volume = 0;
    for (std::size_t k = 0; k < members.size(); ++k) {
        P.flawSlot[members[k]] = static_cast<int>(k);
        volume += std::pow(P.spacing[members[k]], 3);
    }
    if (members.empty()) return {};  // a material no region uses (caseWarnings says so)
    return FlawTable::assign(members.size(), volume, Weibull{s.weibullK, s.weibullM}, s.seed, s.minFlaws);
}

#define BLASTSPH_INSTANTIATE(D)                                                                             \
    template void solidStateUpdate<D>(Particles<D>&, const SolidContext&, std::size_t, std::size_t);       \
    template void solidRates<D>(Particles<D>&, const SolidContext&, std::size_t, std::size_t);             \
    template void solidCorrections<D>(Particles<D>&, const SolidContext&, SolidStage, std::size_t, std::size_t); \
    template void solidYieldSurfaces<D>(const Particles<D>&, const SolidModel&, DruckerPrager*, std::size_t, std::size_t); \
    template FlawTable assignFlaws<D>(Particles<D>&, int, const SolidModel&);
BLASTSPH_INSTANTIATE(1)
BLASTSPH_INSTANTIATE(2)
BLASTSPH_INSTANTIATE(3)

}  // namespace blastsph
