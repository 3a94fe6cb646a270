// Per-particle physics of a rate evaluation, dispatched once per material range:
//  - smoothing length h = h0 (rho0/rho)^(1/d), capped at h_max (physics.md section 1);
//  - program burn (Eqs. 1-2) and JWL pressure p = Y p_JWL (Eq. 4, floored at 0) plus (1 - Y) p_u of
//    the unreacted explosive when it has a bulk modulus (opt-in, docs/design.md), ideal gas;
//  - solids: p = K(rho/rho0 - 1), sigma = -p I + S, damaged stress (Eqs. 9-13), artificial stress;
//  - local rates: viscosity switch (Eq. 24), Jaumann rate of S, damage growth.
// In a distributed run (core/Ranks.hpp) the state update runs on each rank's share and the
// shares are exchanged; the local rates run on every rank for every particle.
#include <algorithm>
#include <cmath>

#include "sim/Simulation.hpp"
#include "physics/SolidStress.hpp"

namespace blastsph {

namespace {

/// sigma/rho^2 of Eq. 20 for gas: -(p/rho^2) I.
template <int D>
typename Dim<D>::Tensor gasStressOverRho2(double p, double rho) {
    return Dim<D>::Tensor::Identity() * (-p / (rho * rho));
}

template <int D>
struct GasStateUpdate {
    Particles<D>& P;
    double time, hMaxFactor;

    void common(std::size_t a) const {
        double ratio = P.rho0[a] / P.rho[a];
        if constexpr (D == 2) ratio = std::sqrt(ratio);
        if constexpr (D == 3) ratio = std::cbrt(ratio);
        P.h[a] = std::min(P.h0[a] * ratio, hMaxFactor * P.h0[a]);
    }
    void finish(std::size_t a, double p) const {
        P.p[a] = p;
        P.sigmaOverRho2[a] = gasStressOverRho2<D>(p, P.rho[a]);
        // (artificialStress stays zero for gas: the arrays start zeroed and only solids write them)
    }
    void operator()(const Jwl& j, std::size_t b, std::size_t e) const {
        for (std::size_t a = b; a < e; ++a) {
            common(a);
            const double dtb = P.burnInterval[a];
            double Y = time >= P.burnTime[a] ? 1.0 : 0.0;  // Eq. 1 (zero-width reaction zone)
            if (dtb > 0) Y = std::clamp((time - P.burnTime[a]) / dtb, 0.0, 1.0);
            P.burnFraction[a] = std::max(P.burnFraction[a], Y);  // never decreasing
            const double Yb = P.burnFraction[a];
            const Jwl::PressureAndSound products = j.pressureAndSoundSpeed2(P.rho[a], P.e[a]);
            double p = std::max(Yb * products.p, 0.0);  // Eq. 4, p0 = 0
            double c2 = products.c2;
            if (j.Ku > 0 && Yb < 1) {  // unreacted explosive with a stiffness (opt-in)
                p += (1 - Yb) * j.unreactedPressure(P.rho[a]);
                c2 = std::max(c2, j.Ku / j.rho0);
            }
            P.c[a] = std::sqrt(c2);
            finish(a, p);
        }
    }
    void operator()(const IdealGas& g, std::size_t b, std::size_t e) const {
        for (std::size_t a = b; a < e; ++a) {
            common(a);
            P.burnFraction[a] = 0;
            P.c[a] = std::sqrt(g.soundSpeed2(P.rho[a], P.e[a]));
            finish(a, std::max(g.pressure(P.rho[a], P.e[a]), 0.0));
        }
    }
    void operator()(const SolidEos&, std::size_t, std::size_t) const {}
};

}  // namespace

template <int D>
SolidContext Simulation<D>::solidContext(int material) const {
    const FlawTable* f = flaws_[material].numParticles() > 0 ? &flaws_[material] : nullptr;
    return SolidContext{spec_.materials[material], f, spec_.numerics, yieldValid_ ? yield_.data() : nullptr};
}

template <int D>
void Simulation<D>::refreshYieldSurfaces() {
    if (yieldValid_ || !hasSolid_) return;
    yield_.resize(P_.size());
    for (const auto& r : ranges_) {
        const Material& m = spec_.materials[r.material];
        if (m.isSolid()) solidYieldSurfaces<D>(P_, *m.solid, yield_.data(), r.begin, r.end);
    }
    yieldValid_ = true;
}

template <int D>
void Simulation<D>::updateState() {
    const double hMax = spec_.numerics.hMaxFactor;
    // In a distributed run each rank updates its own share of the particles, then the shares'
    // states are exchanged (the equation of state costs more than sending its results).
    shares_ = ranks_.shares(P_.size(), rankFractions_);
    // plain variables, not a structured binding: clang 14 cannot capture a binding in the
    // OpenMP region below (the fuzz build uses clang)
    const auto own = ownShare();
    const std::size_t own0 = own.first, own1 = own.second;
    refreshYieldSurfaces();
    for (const auto& range : ranges_) {
        MaterialRange r = range;
        r.begin = std::clamp(r.begin, own0, own1);
        r.end = std::clamp(r.end, own0, own1);
        if (r.begin == r.end) continue;
        const Material& m = spec_.materials[r.material];
        if (m.isSolid()) {
            solidStateUpdate<D>(P_, solidContext(r.material), r.begin, r.end);
            continue;
        }
        // Split the range into chunks so that the per-range dispatch still runs in parallel.
        const std::size_t len = r.end - r.begin;
        const long chunks = static_cast<long>(std::min<std::size_t>(len, 256));
        GasStateUpdate<D> up{P_, time_, hMax};
#pragma omp parallel for schedule(static)
        for (long k = 0; k < chunks; ++k) {
            const std::size_t b = r.begin + len * k / chunks, e = r.begin + len * (k + 1) / chunks;
            std::visit([&](const auto& eos) { up(eos, b, e); }, m.eos);
        }
    }
    if (!ranks_.distributed()) return;
    exchangeShares(P_.h, P_.p, P_.c, P_.burnFraction);
    if (hasSolid_) exchangeShares(P_.stress, P_.artificialStress);
    // sigma/rho^2 follows from what was exchanged, by the owner's expression: recomputed, not sent
    const std::size_t n = P_.size();
#pragma omp parallel for schedule(static)
    for (std::size_t a = 0; a < n; ++a) {
        if (a >= own0 && a < own1) continue;
        P_.sigmaOverRho2[a] = isSolidMaterial_[P_.material[a]] ? solidStressOverRho2<D>(P_.stress[a], P_.rho[a])
                                                               : gasStressOverRho2<D>(P_.p[a], P_.rho[a]);
    }
}

template <int D>
void Simulation<D>::localRates() {
    const auto& nu = spec_.numerics;
    const std::size_t n = P_.size();
#pragma omp parallel for schedule(static)
    for (std::size_t a = 0; a < n; ++a) {
        if (nu.viscositySwitch) {
            // Eq. 24 (Morris & Monaghan 1997): decay to alpha* with tau = h/(ell c), source max(-div v, 0)
            const double tau = P_.h[a] / (nu.switchEll * P_.c[a]);
            P_.dalphadt[a] = -(P_.alpha[a] - nu.alphaMin) / tau + std::max(-P_.divv[a], 0.0);
        } else {
            P_.dalphadt[a] = 0;
        }
    }
    if (!hasSolid_) return;
    refreshYieldSurfaces();
    for (const auto& r : ranges_) {
        const Material& m = spec_.materials[r.material];
        if (m.isSolid()) solidRates<D>(P_, solidContext(r.material), r.begin, r.end);
    }
}

template <int D>
void Simulation<D>::applySolidCorrections(SolidStage stage) {
    refreshYieldSurfaces();
    for (const auto& r : ranges_) {
        const Material& m = spec_.materials[r.material];
        if (m.isSolid()) solidCorrections<D>(P_, solidContext(r.material), stage, r.begin, r.end);
    }
}

#define BLASTSPH_INSTANTIATE(D)                              \
    template void Simulation<D>::updateState();              \
    template SolidContext Simulation<D>::solidContext(int) const; \
    template void Simulation<D>::localRates();               \
    template void Simulation<D>::applySolidCorrections(SolidStage); \
    template void Simulation<D>::refreshYieldSurfaces();
BLASTSPH_INSTANTIATE(1)
BLASTSPH_INSTANTIATE(2)
BLASTSPH_INSTANTIATE(3)

}  // namespace blastsph
