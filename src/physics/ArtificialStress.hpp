// Artificial stress against the SPH tensile instability, Gray, Monaghan & Swift (2001);
// physics.md section 5 and the R terms of the paper's Eq. 28.
// Per particle, in the principal frame of sigma (principal stresses sigma_ii, tension positive):
//   R_ii = -eps sigma_ii/rho^2  where sigma_ii > 0, else 0;  R = n diag(R_ii) n^T (rotated back),
// i.e. R = -eps sigma+/rho^2 with sigma+ the tensile part of Eq. 9 (StressSplit.hpp).
// Pair factor: f_ab^n with f_ab = W(r_ab)/W(dd), dd the initial particle spacing, n = 4; the
// momentum equation adds (R_a + R_b) f_ab^n for solid-solid and solid-gas pairs.
// Defaults eps = 0.3, n = 4. Units: sigma Pa, rho kg/m^3, R in Pa m^6/kg^2 (same as sigma/rho^2);
// W in 1/m^d (only the ratio enters).
#pragma once
#include "core/Dim.hpp"

namespace blastsph {

/// R_a of Gray, Monaghan & Swift (2001): -eps sigma+/rho^2 (zero for a compressive sigma).
Mat3 artificialStress(const Mat3& sigma, double rho, double eps = 0.3);

/// The D x D block of artificialStress(sigma, rho, eps), to the bit; in 1D and 2D from
/// tensilePartInPlane (StressSplit.hpp), which skips the definiteness test.
template <int D>
typename Dim<D>::Tensor artificialStressBlock(const Mat3& sigma, double rho, double eps);

/// (W_ab/W_dd)^n, W_dd = W(initial spacing), n >= 0. Zero where W_dd = 0: a kernel compressed
/// below half the initial spacing (h_factor near its minimum of 0.5 and strong compression) has no
/// reference value, and the ratio would be infinite.
inline double artificialStressFactor(double W_ab, double W_dd, int n = 4) {
    if (!(W_dd > 0)) return 0.0;
    const double f = W_ab / W_dd;
    double r = 1.0;
    for (int i = 0; i < n; ++i) r *= f;
    return r;
}

}  // namespace blastsph
