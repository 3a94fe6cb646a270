// Kernel-gradient correction (opt-in, numerics.gradient_correction; docs/design.md, "Gradient
// correction"). The correction matrix of Randles & Libersky (1996) and Bonet & Lok (1999):
//   M_a = sum_b (m_b/rho_b) grad_a W_ab (x) (x_b - x_a) = -sum_b (m_b/rho_b) ((dW/dr)/r) x_ab x_ab^T,
// symmetric, the identity for an exact kernel gradient; L_a = M_a^-1 makes
// sum_b (m_b/rho_b)(f_b - f_a) L_a grad_a W_ab exact for linear f. On a particle lattice M_a is
// S I with S != 1 (1D, h = 1.2 dx: S = 1.022), and a program burn lit at D_CJ is so sensitive to
// S that 1% decides between a detonation running away and one 12% under CJ (docs/validation.md).
// The correction is off (L_a = I, plain SPH) where the support is cut or sparse: an eigenvalue
// of M_a outside [1/limit, limit] (numerics.gradient_correction_limit; a free surface has about
// 1/2 normal to it), or rho_a < rho0_a/2 (expanded products); and next to another material (the
// gas-rock interface treatment, Eqs. 25-28, is plain SPH's). Correcting there made escaping
// product particles heat up and run away (docs/design.md). The pair loops use
// grad~_ab = (L_a + L_b)/2 grad_a W_ab, which is antisymmetric in a and b, so momentum and energy
// stay conserved to round-off.
#include <Eigen/Eigenvalues>

#include "sim/NeighbourBlock.hpp"
#include "sim/Simulation.hpp"

namespace blastsph {

template <int D>
void Simulation<D>::gradientCorrection() {
    const std::size_t n = P_.size();
    const double limit = spec_.numerics.gradientCorrectionLimit;
    correction_.resize(n);
    correctionBalance_.prepare();
#pragma omp parallel  // one contiguous range per thread, sized to the threads' speeds (LoadBalance)
    {
        const auto [first, last] = correctionBalance_.range(grid_);
        const double start = omp_get_wtime();
        for (std::size_t a = first; a < last; ++a) {
            if (P_.rho[a] < 0.5 * P_.rho0[a]) {  // expanded products: plain SPH (see the header)
                correction_[a] = Tensor::Identity();
                continue;
            }
            Tensor M = Tensor::Zero();
            bool interface = false;
            forNeighbourBlocks<D>(P_, grid_, a, [&](const NeighbourBlock<D>& k, std::size_t j, std::size_t b) {
                interface = interface || P_.material[b] != P_.material[a];
                if (!k.apart(j)) return;
                M -= (P_.mass[b] / P_.rho[b] * k.dWr[j]) * (k.xab[j] * k.xab[j].transpose());
            });
            if (interface) {  // next to another material (gas-rock: Eqs. 25-28 are plain SPH's)
                correction_[a] = Tensor::Identity();
                continue;
            }
            Eigen::SelfAdjointEigenSolver<Tensor> eig;
            eig.computeDirect(M);
            const auto lam = eig.eigenvalues();  // ascending
            if (lam[0] < 1.0 / limit || lam[D - 1] > limit) {
                correction_[a] = Tensor::Identity();  // a cut or sparse support: plain SPH
                continue;
            }
            correction_[a] = eig.eigenvectors() * lam.cwiseInverse().asDiagonal() * eig.eigenvectors().transpose();
        }
        correctionBalance_.record(omp_get_wtime() - start);
    }
    correctionBalance_.update();
    exchangeShares(correction_);  // every rank's L_a, for the pairs of the next passes
}

template void Simulation<1>::gradientCorrection();
template void Simulation<2>::gradientCorrection();
template void Simulation<3>::gradientCorrection();

}  // namespace blastsph
