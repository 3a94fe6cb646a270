// The rock-rock pairs of the solid pair loops (PairForces.cpp, pass 1 and pass 2), a block of
// neighbours at a time, in the three stages of the gas loop: gather the neighbours' fields through
// the list, compute every pair's terms in a loop without loads through the list or branches (so
// that GCC vectorises it, divisions included), then the caller adds them up in neighbour order.
// A block qualifies when the particle a and all its neighbours in the block are rock and the
// gradient correction is off: nearly every block of a rock blast. Every term is the same
// expression, in the same order of operations, as the per-pair code of PairForces.cpp (which
// every other block still takes), so the sums are the same to the bit.
//  pass 1 (Eq. 19 and section 3.3): drho_a/dt = -sum_b m_b v_ba . grad_a W_ab,
//          grad v_a = sum_b (m_b/rho_b) v_ba (x) grad_a W_ab, XSPH sum_b (m_b/rho_ab) v_ba W_ab;
//  pass 2 (Eqs. 20-23, 28-29): dv_a/dt = sum_b m_b (T_ab - Pi_ab I) grad_a W_ab,
//          de_a/dt = -1/2 sum_b m_b v_ab . ((T_ab - Pi_ab I) grad_a W_ab),
//          T_ab = sigma_a/rho_a^2 + sigma_b/rho_b^2 + (R_a + R_b) (W_ab/W(dd))^n.
// Internal to src/sim.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "sim/NeighbourBlock.hpp"
#include "sim/PairTerms.hpp"
#include "sph/Kernel.hpp"

namespace blastsph {

/// The block's neighbours are all rock: false at the first that is not (the block then takes
/// the per-pair code).
template <class Parts>
inline bool allRock(const Parts& P, const std::vector<std::uint8_t>& isSolid, const std::uint32_t* list,
                    std::size_t m) {
    for (std::size_t j = 0; j < m; ++j)
        if (!isSolid[P.material[list[j]]]) return false;
    return true;
}

/// Pass 1 of a block of rock neighbours of a rock particle a.
template <int D>
struct RockKinematicTerms {
    static constexpr std::size_t kSize = NeighbourBlock<D>::kSize;
    using Column = std::array<double, kSize>;
    using Vec = typename Dim<D>::Vec;
    std::array<Column, D> vba, gradW;  // v_b - v_a, grad_a W_ab
    Column mb, rhob;                   // the neighbours' fields
    Column xsphCoef, volume, drho;     // (m_b/rho_ab) W_ab, m_b/rho_b, m_b v_ba . grad_a W_ab

    template <class Parts>
    void gather(const Parts& P, const Vec& va, const std::uint32_t* list, std::size_t m) {
        for (std::size_t j = 0; j < m; ++j) {
            const std::size_t b = list[j];
            for (int d = 0; d < D; ++d) vba[d][j] = P.v[b][d] - va[d];
            mb[j] = P.mass[b];
            rhob[j] = P.rho[b];
        }
    }
    void compute(const NeighbourBlock<D>& k, std::size_t m, double rhoa) {
        for (std::size_t j = 0; j < m; ++j) {
            for (int d = 0; d < D; ++d) gradW[d][j] = k.xab[j][d] * k.dWr[j];
            double g = vba[0][j] * gradW[0][j];  // v_ba . grad W in component order (as Eigen's dot)
            for (int d = 1; d < D; ++d) g += vba[d][j] * gradW[d][j];
            const PairDensity rb(rhoa, rhob[j]);
            xsphCoef[j] = mb[j] * rb.invRhoBar * k.W[j];
            volume[j] = mb[j] * rb.invRhoB;
            drho[j] = mb[j] * g;
        }
    }
};

/// Pass 2 of a block of rock neighbours of a rock particle a.
template <int D>
struct RockForceTerms {
    static constexpr std::size_t kSize = NeighbourBlock<D>::kSize;
    static constexpr int kT = D * D;  // a D x D tensor, column-major as Eigen stores it
    using Column = std::array<double, kSize>;
    using Vec = typename Dim<D>::Vec;
    using Tensor = typename Dim<D>::Tensor;
    std::array<Column, D> vab;                 // v_a - v_b
    std::array<Column, kT> sb, Rb;             // the neighbours' sigma/rho^2 and R
    Column mb, rhob, alphab, cb, spacingb;     // the neighbours' fields
    Column factor;                             // (W_ab/W(dd))^n, the artificial stress's
    std::array<Column, D> acc;                 // m_b (T_ab - Pi_ab I) grad_a W_ab
    Column dedt;                               // 1/2 m_b v_ab . that

    template <class Parts>
    void gather(const Parts& P, const Vec& va, const std::uint32_t* list, std::size_t m, bool useR) {
        for (std::size_t j = 0; j < m; ++j) {
            const std::size_t b = list[j];
            for (int d = 0; d < D; ++d) vab[d][j] = va[d] - P.v[b][d];
            for (int i = 0; i < kT; ++i) sb[i][j] = P.sigmaOverRho2[b](i);
            if (useR)
                for (int i = 0; i < kT; ++i) Rb[i][j] = P.artificialStress[b](i);
            mb[j] = P.mass[b];
            rhob[j] = P.rho[b];
            alphab[j] = P.alpha[b];
            cb[j] = P.c[b];
            spacingb[j] = P.spacing[b];
        }
    }
    /// Particle a's fields: rho, c, alpha, sigma/rho^2, R and spacing; UseR with the artificial
    /// stress, exponent nR (artificialStressFactor). (UseR a template argument: a branch in the
    /// loop would keep it from being vectorised.)
    template <bool UseR>
    void compute(const NeighbourBlock<D>& k, std::size_t m, double rhoa, double ca, double alphaa, const Tensor& sa,
                 const Tensor& Ra, double spacinga, int nR, double betaOverAlpha) {
        if constexpr (UseR) {  // artificialStressFactor(W_ab, W(dd, h_ab), nR), its loop over n outside the block's
            Column f, Wdd;
            for (std::size_t j = 0; j < m; ++j) {
                Wdd[j] = CubicSpline<D>::value(0.5 * (spacinga + spacingb[j]), k.hab[j]);
                f[j] = k.W[j] / Wdd[j];
                factor[j] = 1.0;
            }
            for (int i = 0; i < nR; ++i)
                for (std::size_t j = 0; j < m; ++j) factor[j] *= f[j];
            for (std::size_t j = 0; j < m; ++j) factor[j] = Wdd[j] > 0 ? factor[j] : 0.0;
        }
        for (std::size_t j = 0; j < m; ++j) {
            double gradW[D];
            for (int d = 0; d < D; ++d) gradW[d] = k.xab[j][d] * k.dWr[j];
            double vx = vab[0][j] * k.xab[j][0];
            for (int d = 1; d < D; ++d) vx += vab[d][j] * k.xab[j][d];
            const double Pi = monaghanPi(vx, k.r[j], k.hab[j], 0.5 * (alphaa + alphab[j]), 0.5 * (ca + cb[j]),
                                         2.0 / (rhoa + rhob[j]), betaOverAlpha);
            double T[kT];
            for (int i = 0; i < kT; ++i) T[i] = sa(i) + sb[i][j];
            if constexpr (UseR)
                for (int i = 0; i < kT; ++i) T[i] += (Ra(i) + Rb[i][j]) * factor[j];
            double work = 0;  // v_ab . ((T - Pi I) grad W), in component order
            for (int d = 0; d < D; ++d) {
                double TgradW = T[d] * gradW[0];  // row d of T times grad W, in column order
                for (int e = 1; e < D; ++e) TgradW += T[e * D + d] * gradW[e];
                TgradW -= Pi * gradW[d];
                acc[d][j] = mb[j] * TgradW;
                work = d == 0 ? vab[0][j] * TgradW : work + vab[d][j] * TgradW;
            }
            dedt[j] = 0.5 * mb[j] * work;
        }
    }
};

}  // namespace blastsph
