// The SPH pair loops, gather style: each particle a loops over its own neighbours b and writes only
// its own results (no atomics; identical for any thread count). Kernel W(r, h_ab), h_ab = (h_a+h_b)/2.
//  pass 1: drho_a/dt = sum_b m_b (v_a - v_b) . grad_a W_ab                          (Eq. 19)
//          or, numerics.continuity = "volume": rho_a sum_b (m_b/rho_b) (v_a - v_b) . grad_a W_ab
//          grad v_a  = sum_b (m_b/rho_b) (v_b - v_a) (x) grad_a W_ab
//          XSPH      = sum_b (m_b/rho_ab) (v_b - v_a) W_ab                           (section 3.3)
//          gas next to rock: Shepard-interpolated rock stress sigma^_b                (Eq. 25)
//  interface: sigma~ = 2 sigma_gas - sigma^ on the diagonal, sigma^ off it           (Eqs. 26-27, as
//          corrected in physics.md section 6)
//  pass 2: dv_a/dt = sum_b m_b T_ab grad_a W_ab,  de_a/dt = 1/2 sum_b m_b (v_b - v_a).(T_ab grad_a W_ab)
//          T_ab = sigma_a/rho_a^2 + sigma_b/rho_b^2 - Pi_ab I + (R_a + R_b) f_ab^n  (Eqs. 20-23, 28-29)
//          For a gas-rock pair each side uses sigma~ for the gas particle, so that the pair force is
//          equal and opposite (physics.md section 6). By default (numerics.interface_form =
//          "density_product") a gas-rock pair uses (sigma_a + sigma~_b)/(rho_a rho_b) in place of
//          sigma_a/rho_a^2 + sigma~_b/rho_b^2: with expanded products (rho_gas << rho_rock) the printed
//          form scales the traction on the rock by rho_rock/rho_gas and drives it to runaway speeds
//          (docs/design.md). "paper" keeps Eq. 28 as printed.
#include <cmath>

#include "sim/Simulation.hpp"
#include "physics/ArtificialStress.hpp"
#include "sph/Kernel.hpp"

namespace blastsph {

template <int D>
void Simulation<D>::pairPass1() {
    if (hasSolid_) pairPass1Impl<true>();
    else pairPass1Impl<false>();
}

template <int D>
template <bool Solids>
void Simulation<D>::pairPass1Impl() {
    using K = CubicSpline<D>;
    const std::size_t n = P_.size();
    const std::vector<std::uint8_t>& isSolid = isSolidMaterial_;
    constexpr bool solids = Solids;
    const bool volumeForm = spec_.numerics.volumeContinuity;
#pragma omp parallel for schedule(static)
    for (std::size_t a = 0; a < n; ++a) {
        const Vec xa = P_.x[a], va = P_.v[a];
        const double ha = P_.h[a], rhoa = P_.rho[a];
        const bool gasA = !Solids || !isSolid[P_.material[a]];
        double drho = 0;
        Tensor gradv = Tensor::Zero();
        Vec xsph = Vec::Zero();
        Mat3 rockSum = Mat3::Zero();
        double rockWeight = 0;
        for (auto it = grid_.begin(a); it != grid_.end(a); ++it) {
            const std::size_t b = *it;
            const Vec xab = xa - P_.x[b];
            const double r = xab.norm();
            const double hab = 0.5 * (ha + P_.h[b]);
            if (r < 1e-9 * hab) continue;  // coincident particles: no direction, no pair force
            double W, dW;
            K::valueAndDerivative(r, hab, W, dW);
            const Vec gradW = xab * (dW / r);
            const Vec vba = P_.v[b] - va;
            const double mb = P_.mass[b], rhob = P_.rho[b];
            drho -= mb * vba.dot(gradW);
            gradv += (mb / rhob) * vba * gradW.transpose();
            xsph += (mb / (0.5 * (rhoa + rhob))) * W * vba;
            if (solids && gasA && isSolid[P_.material[b]]) {  // compiled out without solids
                const double w = (mb / rhob) * W;
                rockSum += w * P_.stress[b];
                rockWeight += w;
            }
        }
        P_.drhodt[a] = volumeForm ? -rhoa * gradv.trace() : drho;
        P_.gradv[a] = gradv;
        P_.divv[a] = gradv.trace();
        P_.xsph[a] = xsph;
        if (solids && gasA) {
            P_.touchesRock[a] = rockWeight > 0;
            if (rockWeight > 0) {
                // Eqs. 25-27: interface stress of the dummy gas particle
                const Mat3 sigmaHat = rockSum / rockWeight;
                Mat3 sigmaTilde = sigmaHat;
                for (int k = 0; k < 3; ++k) sigmaTilde(k, k) = 2.0 * (-P_.p[a]) - sigmaHat(k, k);
                P_.interfaceSigmaOverRho2[a] = sigmaTilde.template topLeftCorner<D, D>() / (rhoa * rhoa);
            }
        }
    }
}

template <int D>
void Simulation<D>::pairPass2() {
    if (hasSolid_) pairPass2Impl<true>();
    else pairPass2Impl<false>();
}

template <int D>
template <bool Solids>
void Simulation<D>::pairPass2Impl() {
    using K = CubicSpline<D>;
    const auto& nu = spec_.numerics;
    const std::size_t n = P_.size();
    const std::vector<std::uint8_t>& isSolid = isSolidMaterial_;
    const bool useR = Solids && nu.artificialStress;
    const bool productForm = nu.interfaceProductForm;
    const int nR = static_cast<int>(nu.artificialStressN);
    const double betaOverAlpha = nu.betaOverAlpha;
#pragma omp parallel for schedule(static)
    for (std::size_t a = 0; a < n; ++a) {
        const Vec xa = P_.x[a], va = P_.v[a];
        const double ha = P_.h[a], rhoa = P_.rho[a], ca = P_.c[a], alphaa = P_.alpha[a];
        const bool solidA = Solids && isSolid[P_.material[a]];
        const bool ifaceA = Solids && !solidA && P_.touchesRock[a];
        Vec acc = Vec::Zero();
        double dedt = 0;
        for (auto it = grid_.begin(a); it != grid_.end(a); ++it) {
            const std::size_t b = *it;
            const bool solidB = Solids && isSolid[P_.material[b]];
            const Vec xab = xa - P_.x[b];
            const double r = xab.norm();
            const double hab = 0.5 * (ha + P_.h[b]);
            if (r < 1e-9 * hab) continue;  // coincident particles: no direction, no pair force
            double W, dW;
            K::valueAndDerivative(r, hab, W, dW);
            const Vec gradW = xab * (dW / r);
            const Vec vab = va - P_.v[b];
            // Monaghan artificial viscosity, Eqs. 22-23 with beta = 2 alpha
            double Pi = 0;
            const double vx = vab.dot(xab);
            if (vx < 0) {
                const double mu = hab * vx / (r * r + 0.01 * hab * hab);
                const double alpha = 0.5 * (alphaa + P_.alpha[b]);
                const double cbar = 0.5 * (ca + P_.c[b]), rhobar = 0.5 * (rhoa + P_.rho[b]);
                Pi = (-alpha * cbar * mu + betaOverAlpha * alpha * mu * mu) / rhobar;
            }
            // Stresses: gas-rock pairs use the interface stress for the gas side (Eq. 28).
            const Tensor& sa = (Solids && ifaceA && solidB) ? P_.interfaceSigmaOverRho2[a] : P_.sigmaOverRho2[a];
            const Tensor& sb = (Solids && !solidB && solidA && P_.touchesRock[b]) ? P_.interfaceSigmaOverRho2[b]
                                                                         : P_.sigmaOverRho2[b];
            Tensor T;
            if (Solids && productForm && solidA != solidB) {
                // gas-rock pair: (sigma_a + sigma~_b)/(rho_a rho_b), see the header comment
                const double q = rhoa / P_.rho[b];
                T = sa * q + sb / q;
            } else {
                T = sa + sb;
            }
            T.diagonal().array() -= Pi;
            if (useR && (solidA || solidB)) {
                // Artificial stress (Gray, Monaghan & Swift 2001), Eq. 29: f = W(r)/W(dd)
                const double dd = 0.5 * (P_.spacing[a] + P_.spacing[b]);
                T += (P_.artificialStress[a] + P_.artificialStress[b]) * artificialStressFactor(W, K::value(dd, hab), nR);
            }
            const Vec TgradW = T * gradW;
            const double mb = P_.mass[b];
            acc += mb * TgradW;
            dedt -= 0.5 * mb * vab.dot(TgradW);
        }
        P_.dvdt[a] = acc;
        P_.dedt[a] = dedt;
    }
}

#define BLASTSPH_INSTANTIATE(D)                     \
    template void Simulation<D>::pairPass1();       \
    template void Simulation<D>::pairPass2();
BLASTSPH_INSTANTIATE(1)
BLASTSPH_INSTANTIATE(2)
BLASTSPH_INSTANTIATE(3)

}  // namespace blastsph
