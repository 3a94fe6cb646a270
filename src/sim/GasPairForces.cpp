// The pair loop without solids (pairPassGas; the equations in PairForces.cpp's header comment):
// pass 2 needs nothing from pass 1, so both run in one neighbour loop. Gas stress is isotropic,
// sigma/rho^2 = -(p/rho^2) I, so T_ab = -(p_a/rho_a^2 + p_b/rho_b^2 + Pi_ab) I is a scalar s_ab:
//   dv_a/dt = sum_b m_b s_ab grad_a W_ab,  de_a/dt = 1/2 sum_b m_b s_ab g_ab           (Eqs. 20-23)
//   drho_a/dt = -sum_b m_b g_ab (Eq. 19) or the volume forms, div v_a = sum_b (m_b/rho_b) g_ab,
//   XSPH_a = sum_b (m_b/rho_ab) v_ba W_ab                                              (section 3.3)
// with g_ab = v_ba . grad_a W_ab. Gas needs no velocity-gradient tensor (only solids use it).
#include <algorithm>
#include <array>
#include <cmath>

#include "sim/NeighbourBlock.hpp"
#include "sim/PairTerms.hpp"
#include "sim/Simulation.hpp"

namespace blastsph {

namespace {

/// The per-pair terms of the gas pair loop for one block of neighbours (pairPassGas), in three
/// stages: gather the neighbours' fields through the list, compute every term with no loads
/// through the list and no branch (vectorised, divisions included: two pairs at a time with SSE2,
/// four with AVX2),
/// then the caller adds them up in neighbour order. The terms are the same expressions, in the
/// same order of operations, as a per-pair loop would use, so the sums are the same to the bit.
template <int D, bool Corrected>
struct GasPairTerms {
    static constexpr std::size_t kSize = NeighbourBlock<D>::kSize;
    using Column = std::array<double, kSize>;
    using Tensor = typename Dim<D>::Tensor;
    std::array<Column, D> vba, gradW;                    // v_b - v_a, grad_a W_ab (corrected)
    std::array<Column, Corrected ? D * D : 0> Lb;        // the neighbours' L_b (gradient correction)
    Column mb, rhob, alphab, cb, pb;                     // the neighbours' fields
    Column xsphCoef, drho, divv, accCoef, dedt;          // the terms

    template <class Parts>
    void gather(const Parts& P, const typename Dim<D>::Vec& va, const std::uint32_t* list, std::size_t m,
                const Tensor* L) {
        for (std::size_t j = 0; j < m; ++j) {
            const std::size_t b = list[j];
            for (int d = 0; d < D; ++d) vba[d][j] = P.v[b][d] - va[d];
            mb[j] = P.mass[b];
            rhob[j] = P.rho[b];
            alphab[j] = P.alpha[b];
            cb[j] = P.c[b];
            pb[j] = P.p[b];
            if constexpr (Corrected)
                for (int d = 0; d < D * D; ++d) Lb[d][j] = L[b](d);
        }
    }
    void compute(const NeighbourBlock<D>& k, std::size_t m, double rhoa, double ca, double alphaa, double sa,
                 double betaOverAlpha, bool boundedVolumes, const Tensor& La) {
        for (std::size_t j = 0; j < m; ++j) {
            // v_ba . grad W and v_ba . x_ab, summed in component order (as Eigen's dot does)
            if constexpr (Corrected) {  // (L_a + L_b)/2 grad_a W_ab, L stored column-major
                for (int d = 0; d < D; ++d) {
                    double s = 0;
                    for (int e = 0; e < D; ++e) s += (La(d, e) + Lb[e * D + d][j]) * k.xab[j][e];
                    gradW[d][j] = 0.5 * s * k.dWr[j];
                }
            } else {
                for (int d = 0; d < D; ++d) gradW[d][j] = k.xab[j][d] * k.dWr[j];
            }
            double g = vba[0][j] * gradW[0][j], vx = vba[0][j] * k.xab[j][0];
            for (int d = 1; d < D; ++d) {
                g += vba[d][j] * gradW[d][j];
                vx += vba[d][j] * k.xab[j][d];
            }
            const PairDensity rb(rhoa, rhob[j]);
            xsphCoef[j] = mb[j] * rb.invRhoBar * k.W[j];
            drho[j] = mb[j] * g;
            divv[j] = boundedVolumes ? mb[j] * g / std::max(rhoa, rhob[j]) : mb[j] * rb.invRhoB * g;
            const double Pi = monaghanPi(-vx, k.r[j], k.hab[j], 0.5 * (alphaa + alphab[j]), 0.5 * (ca + cb[j]),
                                         rb.invRhoBar, betaOverAlpha);
            const double sb = -pb[j] / (rhob[j] * rhob[j]);  // gas: sigma_b/rho_b^2 = -p_b/rho_b^2
            const double sab = sa + sb - Pi;
            accCoef[j] = mb[j] * sab;
            dedt[j] = 0.5 * mb[j] * sab * g;
        }
    }
};

}  // namespace

/// The gas pair loop of pairPassGas. With GCC on x86-64 it is compiled twice, for AVX2 and for
/// the baseline x86-64 (SSE2), and the CPU picks one at load time: the AVX2 version runs the
/// block loops four pairs at a time. Neither uses fused multiply-adds (AVX2 does not imply FMA),
/// so both give the same results to the bit (docs/benchmarks.md).
template <int D, bool Corrected, class Parts, class Grid>
static BLASTSPH_X86_CLONES void gasPairLoop(Parts& P, const Grid& grid, LoadBalance& balance, bool volumeForm,
                                            bool boundedVolumes, double betaOverAlpha,
                                            const typename Dim<D>::Tensor* L) {
    using Vec = typename Dim<D>::Vec;
    using Tensor = typename Dim<D>::Tensor;
    balance.prepare();
#pragma omp parallel  // one contiguous range per thread, sized to the threads' speeds (LoadBalance)
    {
        const auto [first, last] = balance.range(grid);
        const double start = omp_get_wtime();
        for (std::size_t a = first; a < last; ++a) {
            const Vec va = P.v[a];
            const double rhoa = P.rho[a], ca = P.c[a], alphaa = P.alpha[a];
            const double sa = -P.p[a] / (rhoa * rhoa);  // = sigmaOverRho2(0, 0), read as p: one array less
            double dedt = 0, drho = 0, divv = 0;
            Vec acc = Vec::Zero(), xsph = Vec::Zero();
            const Tensor La = Corrected ? L[a] : Tensor::Identity();
            GasPairTerms<D, Corrected> t;
            forEachNeighbourBlock<D>(P, grid, a, [&](const NeighbourBlock<D>& k, const std::uint32_t* list, std::size_t m) {
                t.gather(P, va, list, m, L);
                t.compute(k, m, rhoa, ca, alphaa, sa, betaOverAlpha, boundedVolumes, La);
                // the sums, in neighbour order; coincident pairs add exact zeros (W = grad W = 0)
                for (std::size_t j = 0; j < m; ++j) {
                    for (int d = 0; d < D; ++d) xsph[d] += t.xsphCoef[j] * t.vba[d][j];
                    drho -= t.drho[j];
                    divv += t.divv[j];
                    for (int d = 0; d < D; ++d) acc[d] += t.accCoef[j] * t.gradW[d][j];
                    dedt += t.dedt[j];
                }
            });
            P.drhodt[a] = volumeForm ? -rhoa * divv : drho;
            P.divv[a] = divv;
            P.xsph[a] = xsph;
            P.dvdt[a] = acc;
            P.dedt[a] = dedt;
        }
        balance.record(omp_get_wtime() - start);
    }
    balance.update();
}

template <int D>
void Simulation<D>::pairPassGas() {
    const bool volumeForm = spec_.numerics.volumeContinuity;
    const bool bounded = volumeForm && spec_.numerics.volumeContinuityBounded;
    const double betaOverAlpha = spec_.numerics.betaOverAlpha;
    if (correction_.empty()) gasPairLoop<D, false>(P_, grid_, gasBalance_, volumeForm, bounded, betaOverAlpha, nullptr);
    else gasPairLoop<D, true>(P_, grid_, gasBalance_, volumeForm, bounded, betaOverAlpha, correction_.data());
    exchangeShares(P_.drhodt, P_.divv, P_.xsph, P_.dvdt, P_.dedt);
}

template void Simulation<1>::pairPassGas();
template void Simulation<2>::pairPassGas();
template void Simulation<3>::pairPassGas();

}  // namespace blastsph
