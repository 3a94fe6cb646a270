// The SPH pair loops, gather style: each particle a loops over its own neighbours b and writes only
// its own results (no atomics; identical for any thread count). Kernel W(r, h_ab), h_ab = (h_a+h_b)/2.
// With solids the sums run in two passes (pass 2 needs the interface stresses of pass 1); without
// solids pass 2 needs nothing from pass 1 and both run in one neighbour loop (pairPassGas, in
// GasPairForces.cpp).
//  pass 1: drho_a/dt = sum_b m_b (v_a - v_b) . grad_a W_ab                          (Eq. 19)
//          or, numerics.continuity = "volume": rho_a sum_b (m_b/rho_b) (v_a - v_b) . grad_a W_ab
//          ("volume_gas": that for gas particles, Eq. 19 for rock; "volume_bounded": for a gas
//          particle a each volume m_b/rho_b is m_b/max(rho_a, rho_b), so that a dense particle
//          among much thinner ones gets Eq. 19's weights from them, docs/design.md)
//          grad v_a  = sum_b (m_b/rho_b) (v_b - v_a) (x) grad_a W_ab
//          XSPH      = sum_b (m_b/rho_ab) (v_b - v_a) W_ab                           (section 3.3)
//          For a rock particle the first two sums run over its rock neighbours only (default,
//          numerics.solid_rates = "solid_neighbours"): with the neighbour volumes m_b/rho_b of
//          expanded products the gas's own compression and sliding would otherwise count as the
//          rock's strain rate (docs/design.md). "all_neighbours" sums over every neighbour.
//          gas next to rock: Shepard-interpolated rock stress sigma^_b                (Eq. 25)
//  interface: sigma~ = 2 sigma_gas - sigma^ on the diagonal, sigma^ off it           (Eqs. 26-27, as
//          corrected in physics.md section 6; numerics.interface_stress = "mirrored": -sigma^ off
//          it, physics/InterfaceStress.hpp)
//  pass 2: dv_a/dt = sum_b m_b T_ab grad_a W_ab,  de_a/dt = 1/2 sum_b m_b (v_b - v_a).(T_ab grad_a W_ab)
//          T_ab = sigma_a/rho_a^2 + sigma_b/rho_b^2 - Pi_ab I + (R_a + R_b) f_ab^n  (Eqs. 20-23, 28-29)
//          For a gas-rock pair each side uses sigma~ for the gas particle, so that the pair force is
//          equal and opposite (physics.md section 6). By default (numerics.interface_form =
//          "density_product") a gas-rock pair uses (sigma_a + sigma~_b)/(rho_a rho_b) in place of
//          sigma_a/rho_a^2 + sigma~_b/rho_b^2: with expanded products (rho_gas << rho_rock) the printed
//          form scales the traction on the rock by rho_rock/rho_gas and drives it to runaway speeds
//          (docs/design.md). "paper" keeps Eq. 28 as printed.
//          Energy of a gas-rock pair (numerics.interface_energy = "own_pressure", the default): the
//          pair's work m_a m_b v_ab.(T_ab grad W) is shared so that the gas particle g gets the work
//          of its own pressure, m_g de_g/dt = m_g m_r (p_g/(rho_a rho_b)) v_ab.grad W (rho_g^2 in
//          place of rho_a rho_b with "paper"), the rock particle the pair's viscous work
//          m_r m_g Pi_ab v_ab.grad W, and the rest goes to the interface-work account
//          (Conserved::interfaceWork), not to the rock: the rock's own compression is counted by
//          its rock pairs (its density and strain rates come from rock neighbours only), and the
//          rest, the mirrored gas pressure acting on the relative motion of the gas, would drive
//          its internal energy far below zero. The sum is Eq. 21's, so energy is still conserved
//          exactly. "even" keeps Eq. 21's half-and-half split, which hands an expanded product
//          particle half the work of the rock's stress (docs/design.md).
// A block of rock neighbours of a rock particle (without the gradient correction) takes the staged
// terms of RockPairTerms.hpp, which vectorise; every other block goes pair by pair. Both give the
// same sums to the bit, and both loops are compiled for AVX2 and for the baseline x86-64
// (BLASTSPH_X86_CLONES, PairTerms.hpp), which give the same results too. A rock particle whose
// neighbours are all rock needs nothing from pass 1 for pass 2: pass 1 takes its pass-2 sums in
// the same sweep (kinematicSums), and pass 2 skips it.
// In a distributed run (core/Ranks.hpp) each rank loops over its own share of the particles a, and
// each pass ends by exchanging the shares' results.
// With numerics.gradient_correction every grad_a W_ab above is (L_a + L_b)/2 grad_a W_ab, L from
// GradientCorrection.cpp (antisymmetric in a, b: the sums still conserve momentum and energy).
#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "sim/Simulation.hpp"
#include "physics/ArtificialStress.hpp"
#include "physics/InterfaceStress.hpp"
#include "sim/NeighbourBlock.hpp"
#include "sim/PairTerms.hpp"
#include "sim/RockPairTerms.hpp"
#include "sph/Kernel.hpp"

namespace blastsph {

namespace {

/// The pass-1 sums of a particle a: density rate (Eq. 19), velocity gradient and XSPH velocity.
template <int D>
struct KinematicSums {
    using Vec = typename Dim<D>::Vec;
    using Tensor = typename Dim<D>::Tensor;
    double drho = 0;
    Tensor gradv = Tensor::Zero();
    Vec xsph = Vec::Zero();

    /// mbOverRhoBar = m_b / rho_ab, rho_ab = (rho_a + rho_b)/2
    void addXsph(double mbOverRhoBar, double W, const Vec& vba) { xsph += (mbOverRhoBar * W) * vba; }
    /// volume = m_b / rho_b
    void addRates(double mb, double volume, const Vec& gradW, const Vec& vba) {
        drho -= mb * vba.dot(gradW);
        gradv += volume * vba * gradW.transpose();
    }
    /// The terms of a block of rock neighbours (RockPairTerms.hpp), in neighbour order: the same
    /// sums as addXsph and addRates pair by pair.
    void addBlock(const RockKinematicTerms<D>& t, const NeighbourBlock<D>& k, std::size_t m) {
        Vec x = xsph;  // in registers
        Tensor g = gradv;
        double dr = drho;
        for (std::size_t j = 0; j < m; ++j) {
            if (!k.apart(j)) continue;  // coincident: no direction, no contribution
            for (int d = 0; d < D; ++d) x[d] += t.xsphCoef[j] * t.vba[d][j];
            dr -= t.drho[j];
            for (int e = 0; e < D; ++e)
                for (int d = 0; d < D; ++d) g(d, e) += (t.volume[j] * t.vba[d][j]) * t.gradW[e][j];
        }
        xsph = x;
        gradv = g;
        drho = dr;
    }
    template <class Parts>
    void store(Parts& P, std::size_t a, double rhoa, bool volumeForm) const {
        P.drhodt[a] = volumeForm ? -rhoa * gradv.trace() : drho;
        P.gradv[a] = gradv;
        P.divv[a] = gradv.trace();
        P.xsph[a] = xsph;
    }
};

/// grad_a W_ab of neighbour j of a block; (L_a + L_b)/2 grad_a W_ab when the gradient correction
/// is on (L = its matrices, GradientCorrection.cpp), else L = nullptr.
template <int D>
inline typename Dim<D>::Vec pairGradient(const NeighbourBlock<D>& k, std::size_t j, const typename Dim<D>::Tensor* L,
                                         std::size_t a, std::size_t b) {
    if (!L) return k.gradW(j);
    return 0.5 * productInOrder(typename Dim<D>::Tensor(L[a] + L[b]), k.gradW(j));
}

}  // namespace

template <int D>
void Simulation<D>::pairForces() {
    if (spec_.numerics.gradientCorrection) gradientCorrection();
    if (hasSolid_) {
        pairPass1();  // includes the interface stresses of gas next to rock (Eqs. 25-27)
        pairPass2();
    } else {
        pairPassGas();
    }
}

namespace {

/// The settings of pass 2 (numerics).
struct ForceSettings {
    bool useR, productForm, ownPressureWork;  // artificial stress; interface_form, interface_energy
    int nR;                                   // the artificial stress's exponent n
    double betaOverAlpha;
};

ForceSettings forceSettings(const NumericsSpec& nu) {
    return {nu.artificialStress, nu.interfaceProductForm, nu.interfaceOwnPressureWork,
            static_cast<int>(nu.artificialStressN), nu.betaOverAlpha};
}

/// Pass 2's sums over a block of rock neighbours of a rock particle a (RockPairTerms.hpp), added
/// to acc and dedt in neighbour order (kept in registers: the captured sums may alias the terms).
template <int D, class Parts>
inline void addRockForces(const Parts& P, std::size_t a, const ForceSettings& s, RockForceTerms<D>& rock,
                          const NeighbourBlock<D>& k, const std::uint32_t* list, std::size_t m,
                          typename Dim<D>::Vec& acc, double& dedt) {
    rock.gather(P, P.v[a], list, m, s.useR);
    if (s.useR)
        rock.template compute<true>(k, m, P.rho[a], P.c[a], P.alpha[a], P.sigmaOverRho2[a], P.artificialStress[a],
                                    P.spacing[a], s.nR, s.betaOverAlpha);
    else
        rock.template compute<false>(k, m, P.rho[a], P.c[a], P.alpha[a], P.sigmaOverRho2[a], P.artificialStress[a],
                                     P.spacing[a], s.nR, s.betaOverAlpha);
    typename Dim<D>::Vec sumAcc = acc;
    double sumDedt = dedt;
    for (std::size_t j = 0; j < m; ++j) {
        if (!k.apart(j)) continue;  // coincident: no direction, no pair force
        for (int d = 0; d < D; ++d) sumAcc[d] += rock.acc[d][j];
        sumDedt -= rock.dedt[j];
    }
    acc = sumAcc;
    dedt = sumDedt;
}

/// The settings of pass 1 (numerics.continuity, numerics.solid_rates, numerics.interface_stress).
struct KinematicSettings {
    bool volumeForm, solidEq19, bounded, solidOwnRates;  // "volume"; "volume_gas"; "volume_bounded"
    bool interfaceStressMirrored;                        // numerics.interface_stress = "mirrored"
};

/// Whether pass 1 does pass 2's work for rock among rock (kinematicSums). Measured in 2D (the
/// paper's rock blast: -7% on one thread, -8% on two) and in 3D (rock_blast_3d: +6-7%, so off
/// there; docs/benchmarks.md); 1D has one block of neighbours per particle, as 2D.
template <int D>
constexpr bool kFusedPasses = D < 3;

/// Where pass 1 does pass 2's work too (kinematicSums).
template <int D>
struct FusedForces {
    const ForceSettings& settings;
    RockForceTerms<D>& terms;
    std::uint8_t* done;       ///< per particle: 1 where pass 2's results are written here
    double* interfaceWork;    ///< per particle: the rate of work to the interface account (0 here)
};

/// Pass 1 of particle a (the header comment): its density rate, velocity gradient, div v and XSPH
/// sum, and for a gas particle next to rock its interface stress (Eqs. 25-27), written to a's own
/// entries of P. Compiled as forceSums; blocks of rock neighbours of a rock particle go the staged
/// way (RockPairTerms.hpp), every other block pair by pair.
/// A rock particle whose neighbours are all rock needs nothing from pass 1 for its pass 2 (which
/// reads no interface stress then): with `fused`, its pass-2 sums are taken in the same sweep over
/// its neighbours, one kernel evaluation per pair instead of two, and written (dv/dt, de/dt, no
/// interface work) with done[a] = 1; pass 2 then skips it. The sums are pass 2's own, term for
/// term and in the same order.
template <int D, class Parts, class Grid>
BLASTSPH_X86_CLONES void kinematicSums(Parts& P, const Grid& grid, const std::vector<std::uint8_t>& isSolid,
                                              const typename Dim<D>::Tensor* L, const KinematicSettings& s,
                                              RockKinematicTerms<D>& rock, const FusedForces<D>* fused,
                                              std::size_t a) {
    using Vec = typename Dim<D>::Vec;
    const Vec va = P.v[a];
    const double rhoa = P.rho[a];
    const bool gasA = !isSolid[P.material[a]];
    KinematicSums<D> sums;
    Mat3 rockSum = Mat3::Zero();
    double rockWeight = 0;
    auto pair = [&](const NeighbourBlock<D>& k, std::size_t j, std::size_t b) {
        if (!k.apart(j)) return;  // coincident: no direction, no contribution
        const Vec vba = P.v[b] - va;
        const double mb = P.mass[b];
        const PairDensity rb(rhoa, P.rho[b]);
        sums.addXsph(mb * rb.invRhoBar, k.W[j], vba);
        // a solid's density rate and velocity gradient come from its solid neighbours only
        // (numerics.solid_rates, see the header comment)
        if (s.solidOwnRates && !gasA && !isSolid[P.material[b]]) return;
        const double volumeB = s.bounded && gasA ? mb / std::max(rhoa, P.rho[b]) : mb * rb.invRhoB;
        sums.addRates(mb, volumeB, pairGradient<D>(k, j, L, a, b), vba);
        if (gasA && isSolid[P.material[b]]) {
            const double w = (mb * rb.invRhoB) * k.W[j];
            rockSum += w * P.stress[b];
            rockWeight += w;
        }
    };
    const bool rockA = !gasA && !L;  // its blocks of rock neighbours go the staged way
    bool withForces = rockA && fused;  // pass 2 here too, while every block is one of rock
    Vec acc = Vec::Zero();
    double dedt = 0;
    forEachNeighbourBlock<D>(P, grid, a, [&](const NeighbourBlock<D>& k, const std::uint32_t* list, std::size_t m) {
        if (rockA && allRock(P, isSolid, list, m)) {
            rock.gather(P, va, list, m);
            rock.compute(k, m, rhoa);
            sums.addBlock(rock, k, m);
            if (withForces) addRockForces<D>(P, a, fused->settings, fused->terms, k, list, m, acc, dedt);
            return;
        }
        withForces = false;  // pass 2 does it
        for (std::size_t j = 0; j < m; ++j) pair(k, j, list[j]);
    });
    sums.store(P, a, rhoa, s.volumeForm && !(s.solidEq19 && !gasA));
    if (fused) {
        fused->done[a] = withForces;
        if (withForces) {
            P.dvdt[a] = acc;
            P.dedt[a] = dedt;
            fused->interfaceWork[a] = 0.0;
        }
    }
    if (gasA) {
        P.touchesRock[a] = rockWeight > 0;
        if (rockWeight > 0) {
            // Eqs. 25-27: interface stress of the dummy gas particle
            const Mat3 sigmaTilde = interfaceStress(rockSum / rockWeight, P.p[a], s.interfaceStressMirrored);
            P.interfaceSigmaOverRho2[a] = sigmaTilde.template topLeftCorner<D, D>() / (rhoa * rhoa);
        }
    }
}

}  // namespace

template <int D>
void Simulation<D>::pairPass1() {
    const auto& nu = spec_.numerics;
    const KinematicSettings settings{nu.volumeContinuity, nu.volumeContinuityGasOnly,
                                     nu.volumeContinuity && nu.volumeContinuityBounded, nu.solidRatesFromSolids,
                                     nu.interfaceStressMirrored};
    const Tensor* L = correction_.empty() ? nullptr : correction_.data();
    const ForceSettings forces = forceSettings(nu);
    passTwoDone_.resize(P_.size());
    interfaceWorkRate_.resize(P_.size());
    pass1Balance_.prepare();
#pragma omp parallel  // one contiguous range per thread, sized to the threads' speeds (LoadBalance)
    {
        const auto [first, last] = pass1Balance_.range(grid_);
        const double start = omp_get_wtime();
        RockKinematicTerms<D> rock;
        RockForceTerms<D> forceTerms;
        const FusedForces<D> fused{forces, forceTerms, passTwoDone_.data(), interfaceWorkRate_.data()};
        for (std::size_t a = first; a < last; ++a)
            kinematicSums<D>(P_, grid_, isSolidMaterial_, L, settings, rock, kFusedPasses<D> ? &fused : nullptr, a);
        pass1Balance_.record(omp_get_wtime() - start);
    }
    pass1Balance_.update();
    exchangeShares(P_.drhodt, P_.gradv, P_.divv, P_.xsph, P_.touchesRock, P_.interfaceSigmaOverRho2);
    yieldValid_ = false;  // grad v is new
}

/// Pass 2 of particle a (Eqs. 20-23, 28-29; the header comment): its acceleration, internal energy
/// rate and the rate of work it hands to the interface account. Compiled for AVX2 and for the
/// baseline x86-64, as gasPairLoop (BLASTSPH_X86_CLONES); blocks of rock neighbours of a rock
/// particle go the staged way (RockPairTerms.hpp), every other block pair by pair.
template <int D, class Parts, class Grid>
static BLASTSPH_X86_CLONES void forceSums(const Parts& P, const Grid& grid, const std::vector<std::uint8_t>& isSolid,
                                          const typename Dim<D>::Tensor* L, const ForceSettings& s,
                                          RockForceTerms<D>& rock, std::size_t a, typename Dim<D>::Vec& accOut,
                                          double& dedtOut, double& toInterfaceOut) {
    using K = CubicSpline<D>;
    using Vec = typename Dim<D>::Vec;
    using Tensor = typename Dim<D>::Tensor;
    const Vec va = P.v[a];
    const double rhoa = P.rho[a], ca = P.c[a], alphaa = P.alpha[a];
    const bool solidA = isSolid[P.material[a]];
    const bool ifaceA = !solidA && P.touchesRock[a];
    Vec acc = Vec::Zero();
    double dedt = 0, toInterface = 0;
    auto pair = [&](const NeighbourBlock<D>& k, std::size_t j, std::size_t b) {
        if (!k.apart(j)) return;  // coincident: no direction, no pair force
        const bool solidB = isSolid[P.material[b]];
        const Vec gradW = pairGradient<D>(k, j, L, a, b);
        const Vec vab = va - P.v[b];
        const double rhob = P.rho[b];
        const double Pi = monaghanPi(vab.dot(k.xab[j]), k.r[j], k.hab[j], 0.5 * (alphaa + P.alpha[b]),
                                     0.5 * (ca + P.c[b]), 2.0 / (rhoa + rhob), s.betaOverAlpha);
        // Stresses: gas-rock pairs use the interface stress for the gas side (Eq. 28).
        const Tensor& sa = (ifaceA && solidB) ? P.interfaceSigmaOverRho2[a] : P.sigmaOverRho2[a];
        const Tensor& sb = (!solidB && solidA && P.touchesRock[b]) ? P.interfaceSigmaOverRho2[b] : P.sigmaOverRho2[b];
        Tensor T;
        const bool gasRock = solidA != solidB;
        if (gasRock && s.productForm) {
            // gas-rock pair: (sigma_a + sigma~_b)/(rho_a rho_b), see the header comment
            const double q = rhoa / rhob;
            T = sa * q + sb / q;
        } else {
            T = sa + sb;
        }
        if (s.useR && (solidA || solidB)) {
            // Artificial stress (Gray, Monaghan & Swift 2001), Eq. 29: f = W(r)/W(dd)
            const double dd = 0.5 * (P.spacing[a] + P.spacing[b]);
            T += (P.artificialStress[a] + P.artificialStress[b]) *
                 artificialStressFactor(k.W[j], K::value(dd, k.hab[j]), s.nR);
        }
        const Vec TgradW = productInOrder(T, gradW) - Pi * gradW;  // the viscous term -Pi I applied directly
        const double mb = P.mass[b];
        acc += mb * TgradW;
        if (gasRock && s.ownPressureWork) {
            // the gas side's share: the work of its own pressure only
            const double pGas = solidA ? P.p[b] : P.p[a];
            const double rhoGas = solidA ? rhob : rhoa;
            const double pOverRho2 = pGas / (s.productForm ? rhoa * rhob : rhoGas * rhoGas);
            const double gasShare = -vab.dot(gradW) * pOverRho2;
            if (solidA) {
                // the rock's: the pair's viscous work; the rest of the stress work to the account
                dedt += mb * Pi * vab.dot(gradW);
                toInterface -= mb * (vab.dot(productInOrder(T, gradW)) - gasShare);
            } else {
                dedt -= mb * gasShare;
            }
        } else {
            dedt -= 0.5 * mb * vab.dot(TgradW);
        }
    };
    const bool rockA = solidA && !L;  // its blocks of rock neighbours go the staged way
    forEachNeighbourBlock<D>(P, grid, a, [&](const NeighbourBlock<D>& k, const std::uint32_t* list, std::size_t m) {
        if (rockA && allRock(P, isSolid, list, m)) {
            addRockForces<D>(P, a, s, rock, k, list, m, acc, dedt);
            return;
        }
        for (std::size_t j = 0; j < m; ++j) pair(k, j, list[j]);
    });
    accOut = acc;
    dedtOut = dedt;
    toInterfaceOut = toInterface;
}

template <int D>
void Simulation<D>::pairPass2() {
    const auto& nu = spec_.numerics;
    const std::size_t n = P_.size();
    const ForceSettings settings = forceSettings(nu);
    const Tensor* L = correction_.empty() ? nullptr : correction_.data();
    pass2Balance_.prepare();
#pragma omp parallel  // one contiguous range per thread, sized to the threads' speeds (LoadBalance)
    {
        const auto [first, last] = pass2Balance_.range(grid_);
        const double start = omp_get_wtime();
        RockForceTerms<D> rock;
        for (std::size_t a = first; a < last; ++a)
            if (!(kFusedPasses<D> && passTwoDone_[a]))  // else pass 1 has written a's results (kinematicSums)
                forceSums<D>(P_, grid_, isSolidMaterial_, L, settings, rock, a, P_.dvdt[a], P_.dedt[a],
                             interfaceWorkRate_[a]);
        pass2Balance_.record(omp_get_wtime() - start);
    }
    pass2Balance_.update();
    exchangeShares(P_.dvdt, P_.dedt, interfaceWorkRate_);
    // Serial, fixed order: the same sum for any thread count.
    double total = 0;
    for (std::size_t a = 0; a < n; ++a) total += P_.mass[a] * interfaceWorkRate_[a];
    interfaceWorkTotalRate_ = total;
}

template void Simulation<1>::pairForces();
template void Simulation<2>::pairForces();
template void Simulation<3>::pairForces();

}  // namespace blastsph
