// Tensile/compressive split of the stress tensor and the damaged stress, Eqs. 9-13 of the paper
// (following Das & Cleary 2010; physics.md section 4, "damaged stress"):
//   sigma+ = sum_i H(sigma_i) sigma_i n_i n_i^T          (Eqs. 9, 11-13: P+ : sigma)
//   sigma- = sigma - sigma+                               (Eq. 10)
//   sigma_damaged = sigma- + (1 - D) sigma+
// sigma_i, n_i are the principal stresses and unit eigenvectors of the symmetric sigma.
// Tension is positive. Damage D in [0, 1] weakens tension only; compression is carried in full.
// Units: stresses in Pa (any consistent unit works; the functions are homogeneous of degree 1).
//
// Eigen-decomposition: when z is a principal direction (sigma_xz = sigma_yz = 0, every 1D and 2D
// plane-strain stress) the in-plane 2x2 block is solved in closed form (accurate to
// round-off, ~10 times cheaper); otherwise Eigen::SelfAdjointEigenSolver::compute (Householder
// tridiagonalisation + implicit QL). Eigen's computeDirect (closed-form 3x3) was measured to lose
// up to ~1e-8 relative accuracy for nearly degenerate principal stresses (sigma_yy = sigma_zz in
// 1D uniaxial strain), so it is not used.
// Cheap exact-sign fast paths skip the decomposition for all-compressive and all-tensile stress,
// and tell whether sigma1 lies below a threshold (sigma - t I negative definite) without it.
#pragma once
#include "core/Dim.hpp"

namespace blastsph {

/// The two parts of sigma = tensile + compressive (Eqs. 9-10).
struct StressSplit {
    Mat3 tensile;      ///< sigma+, positive principal stresses with their eigenvectors (Pa)
    Mat3 compressive;  ///< sigma- = sigma - sigma+ (Pa)
};

/// Principal stresses of a symmetric sigma, sorted descending: (sigma1 >= sigma2 >= sigma3).
Vec3 principalStresses(const Mat3& sigma);

/// Largest principal stress sigma1 (Pa) of a symmetric sigma.
double maxPrincipalStress(const Mat3& sigma);

/// True when the largest principal stress of a symmetric sigma is certainly below t (Pa), by more
/// than 1e-12 of |t| + max |sigma_ij|, told from the signs of the leading principal minors of
/// sigma - t I without the principal stresses (~40 flops); false when it is not, or when that
/// cannot be told so cheaply.
bool maxPrincipalStressBelow(const Mat3& sigma, double t);

/// Principal stresses (descending) and their unit eigenvectors (column i belongs to value i).
void principalFrame(const Mat3& sigma, Vec3& values, Mat3& vectors);

/// sigma+ of Eq. 9 (zero for a compressive sigma, sigma itself for an all-tensile one).
Mat3 tensilePart(const Mat3& sigma);

/// tensilePart(sigma) to the bit in its x-y block and its z-z entry, cheaper for a plane stress
/// (z principal: no definiteness test); its x-z and y-z entries, zero there, may differ from
/// tensilePart's in the sign of the zero. For callers that keep the 1D or 2D block only.
Mat3 tensilePartInPlane(const Mat3& sigma);

/// Eqs. 9-10: sigma+ and sigma- = sigma - sigma+ (the sum reconstructs sigma to rounding).
StressSplit splitStress(const Mat3& sigma);

/// Stress that acts in damaged rock: sigma- + (1 - D) sigma+. D is clamped to [0, 1];
/// D = 0 returns sigma unchanged without a decomposition.
Mat3 damagedStress(const Mat3& sigma, double D);

}  // namespace blastsph
