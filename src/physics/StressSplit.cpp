// Tensile/compressive stress split and damaged stress, Eqs. 9-13 of the paper (see the header).
// Units: Pa.
#include "physics/StressSplit.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace blastsph {

namespace {

// Sign of the principal stresses from the leading principal minors (Sylvester's criterion),
// ~20 flops: +1 if sigma is positive definite, -1 if negative definite, 0 otherwise or when a
// minor is too close to zero for its computed sign to be trusted (then the caller decomposes).
// The margin (1e-10 relative, against rounding errors of ~1e-15) makes the answer exact.
int definiteness(const Mat3& s) {
    const double n = s.cwiseAbs().maxCoeff();
    const double tol = 1e-10;
    const double m1 = s(0, 0);
    const double m2 = s(0, 0) * s(1, 1) - s(0, 1) * s(1, 0);
    const double m3 = s.determinant();
    if (!(std::abs(m1) > tol * n && m2 > tol * n * n && std::abs(m3) > tol * n * n * n)) return 0;
    if (m1 > 0.0 && m3 > 0.0) return 1;
    if (m1 < 0.0 && m3 < 0.0) return -1;
    return 0;
}

Mat3 symmetrised(const Mat3& s) { return 0.5 * (s + s.transpose()); }

}  // namespace

void principalFrame(const Mat3& sigma, Vec3& values, Mat3& vectors) {
    Eigen::SelfAdjointEigenSolver<Mat3> es;
    es.compute(symmetrised(sigma), Eigen::ComputeEigenvectors);
    // Eigen sorts ascending; reverse to sigma1 >= sigma2 >= sigma3.
    values = es.eigenvalues().reverse();
    vectors = es.eigenvectors().rowwise().reverse();
}

Vec3 principalStresses(const Mat3& sigma) {
    Eigen::SelfAdjointEigenSolver<Mat3> es;
    es.compute(symmetrised(sigma), Eigen::EigenvaluesOnly);
    return es.eigenvalues().reverse();
}

double maxPrincipalStress(const Mat3& sigma) { return principalStresses(sigma)(0); }

Mat3 tensilePart(const Mat3& sigma) {
    const Mat3 s = symmetrised(sigma);
    const int def = definiteness(s);
    if (def < 0) return Mat3::Zero();
    if (def > 0) return s;
    Vec3 lam;
    Mat3 n;
    principalFrame(s, lam, n);
    // Sum over the positive principal stresses (Eq. 11 with the Heaviside function).
    Mat3 plus = Mat3::Zero();
    for (int i = 0; i < 3; ++i)
        if (lam(i) > 0.0) plus.noalias() += lam(i) * n.col(i) * n.col(i).transpose();
    return plus;
}

StressSplit splitStress(const Mat3& sigma) {
    const Mat3 plus = tensilePart(sigma);
    return {plus, symmetrised(sigma) - plus};
}

Mat3 damagedStress(const Mat3& sigma, double D) {
    D = std::clamp(D, 0.0, 1.0);
    if (D == 0.0) return sigma;
    // sigma- + (1 - D) sigma+ = sigma - D sigma+
    return symmetrised(sigma) - D * tensilePart(sigma);
}

}  // namespace blastsph
