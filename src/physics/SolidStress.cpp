#include "physics/SolidStress.hpp"

#include <algorithm>
#include <cmath>

namespace blastsph {

template <int D>
void solidStateUpdate(Particles<D>& P, const Material& m, const NumericsSpec& nu, std::size_t begin, std::size_t end) {
    const SolidModel& s = *m.solid;
    const LinearSolid& eos = std::get<LinearSolid>(m.eos);
    (void)nu;
#pragma omp parallel for schedule(static)
    for (std::size_t a = begin; a < end; ++a) {
        P.h[a] = P.h0[a] * std::pow(P.rho0[a] / P.rho[a], 1.0 / D);
        const double p = eos.pressure(P.rho[a]);
        P.p[a] = p;
        P.c[a] = s.pWaveSpeed(P.rho[a]);
        const Mat3 sigma = -p * Mat3::Identity() + P.S[a];
        P.stress[a] = sigma;
        P.sigmaOverRho2[a] = sigma.template topLeftCorner<D, D>() / (P.rho[a] * P.rho[a]);
        P.artificialStress[a].setZero();
    }
}

template <int D>
void solidRates(Particles<D>& P, const Material& m, std::size_t begin, std::size_t end) {
    const double G = m.solid->G;
#pragma omp parallel for schedule(static)
    for (std::size_t a = begin; a < end; ++a) {
        const Mat3 L = embedTensor<D>(P.gradv[a]);  // L_ij = dv_i/dx_j
        const Mat3 epsDot = 0.5 * (L + L.transpose());
        const Mat3 omega = 0.5 * (L - L.transpose());
        const Mat3& S = P.S[a];
        P.dSdt[a] = 2.0 * G * (epsDot - epsDot.trace() / 3.0 * Mat3::Identity()) + S * omega.transpose() + omega * S;
        P.ddamageRootdt[a] = 0;
    }
}

template <int D>
void solidCorrections(Particles<D>& P, const Material& m, double dt, std::size_t begin, std::size_t end) {
    (void)P; (void)m; (void)dt; (void)begin; (void)end;
}

#define BLASTSPH_INSTANTIATE(D)                                                                              \
    template void solidStateUpdate<D>(Particles<D>&, const Material&, const NumericsSpec&, std::size_t, std::size_t); \
    template void solidRates<D>(Particles<D>&, const Material&, std::size_t, std::size_t);                  \
    template void solidCorrections<D>(Particles<D>&, const Material&, double, std::size_t, std::size_t);
BLASTSPH_INSTANTIATE(1)
BLASTSPH_INSTANTIATE(2)
BLASTSPH_INSTANTIATE(3)

}  // namespace blastsph
