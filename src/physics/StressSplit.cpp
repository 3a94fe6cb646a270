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

// True when z is a principal direction (sigma_xz = sigma_yz = 0 exactly): every stress of a 1D or
// 2D (plane-strain) run, whose velocity gradient has no z row or column.
bool zIsPrincipal(const Mat3& s) { return s(0, 2) == 0.0 && s(1, 2) == 0.0 && s(2, 0) == 0.0 && s(2, 1) == 0.0; }

// Closed form for that case: the in-plane 2x2 block [[a, b], [b, d]] has the principal values
// m +- r, m = (a + d)/2, r = sqrt(((a - d)/2)^2 + b^2), at the angle theta = atan2(2b, a - d)/2 (stable,
// no cancellation in the directions); sigma_zz is the third. Sorted descending.
struct PlaneBlock {
    double a, d, b, dl, m, r;  // r = sqrt(dl^2 + b^2) underflows only below 1e-154 Pa
    explicit PlaneBlock(const Mat3& s)
        : a(s(0, 0)), d(s(1, 1)), b(0.5 * (s(0, 1) + s(1, 0))), dl(0.5 * (a - d)), m(0.5 * (a + d)),
          r(std::sqrt(dl * dl + b * b)) {}
};

void planeFrame(const Mat3& s, Vec3& values, Mat3* vectors) {
    const PlaneBlock q(s);
    const double a = q.a, d = q.d, b = q.b, m = q.m, r = q.r;
    double lam[3] = {m + r, m - r, s(2, 2)};
    Vec3 dir[3] = {Vec3::Zero(), Vec3::Zero(), Vec3::UnitZ()};
    if (vectors) {
        const double theta = 0.5 * std::atan2(2.0 * b, a - d), c = std::cos(theta), sn = std::sin(theta);
        dir[0] = Vec3(c, sn, 0.0);
        dir[1] = Vec3(-sn, c, 0.0);
    }
    int order[3] = {0, 1, 2};
    std::sort(order, order + 3, [&](int i, int j) { return lam[i] > lam[j]; });
    for (int k = 0; k < 3; ++k) {
        values(k) = lam[order[k]];
        if (vectors) vectors->col(k) = dir[order[k]];
    }
}

// The tensile part of such a stress without its eigenvectors (no trigonometry: a third of the
// cost of planeFrame). The in-plane block A = [[a, b], [b, d]] has the values l1 = m + r >= l2 =
// m - r, and the projector on l1's direction is P1 = (A - l2 I)/(2r) = [[r + dl, b], [b, r - dl]]/(2r)
// with dl = (a - d)/2; the smaller of r + dl and r - dl is b^2/(r + |dl|), free of cancellation.
// So sigma+ = A in plane when l2 > 0, l1 P1 when l1 > 0 >= l2 (then r > 0), and 0 otherwise, plus
// sigma_zz where it is positive.
Mat3 planeTensilePart(const Mat3& s) {
    const PlaneBlock q(s);
    const double a = q.a, d = q.d, b = q.b, dl = q.dl, r = q.r;
    const double l1 = q.m + r, l2 = q.m - r;
    Mat3 plus = Mat3::Zero();
    if (l2 > 0.0) {
        plus(0, 0) = a, plus(1, 1) = d, plus(0, 1) = plus(1, 0) = b;
    } else if (l1 > 0.0) {
        const double big = r + std::abs(dl), small = b * b / big, f = l1 / (2.0 * r);
        plus(0, 0) = f * (dl >= 0.0 ? big : small);
        plus(1, 1) = f * (dl >= 0.0 ? small : big);
        plus(0, 1) = plus(1, 0) = f * b;
    }
    if (s(2, 2) > 0.0) plus(2, 2) = s(2, 2);
    return plus;
}

}  // namespace

void principalFrame(const Mat3& sigma, Vec3& values, Mat3& vectors) {
    const Mat3 s = symmetrised(sigma);
    if (zIsPrincipal(s)) return planeFrame(s, values, &vectors);
    Eigen::SelfAdjointEigenSolver<Mat3> es;
    es.compute(s, Eigen::ComputeEigenvectors);
    // Eigen sorts ascending; reverse to sigma1 >= sigma2 >= sigma3.
    values = es.eigenvalues().reverse();
    vectors = es.eigenvectors().rowwise().reverse();
}

Vec3 principalStresses(const Mat3& sigma) {
    const Mat3 s = symmetrised(sigma);
    Vec3 values;
    if (zIsPrincipal(s)) {
        planeFrame(s, values, nullptr);
        return values;
    }
    Eigen::SelfAdjointEigenSolver<Mat3> es;
    es.compute(s, Eigen::EigenvaluesOnly);
    return es.eigenvalues().reverse();
}

double maxPrincipalStress(const Mat3& sigma) {
    const Mat3 s = symmetrised(sigma);
    if (zIsPrincipal(s)) {
        // planeFrame's first value without its sort: of {m + r, m - r, sigma_zz} the sort puts
        // sigma_zz first exactly when sigma_zz > m + r (m - r never exceeds m + r, NaN included), so
        // this is principalStresses(sigma)(0) to the bit (StressSplit.MaxPrincipalStressPlaneIsExact).
        const PlaneBlock q(s);
        const double l1 = q.m + q.r;
        return s(2, 2) > l1 ? s(2, 2) : l1;
    }
    return principalStresses(sigma)(0);
}

bool maxPrincipalStressBelow(const Mat3& sigma, double t) {
    // sigma1 < t exactly when sigma - t I is negative definite. definiteness()'s margin is relative
    // to sigma - t I, which is small where sigma is close to t I; a computed sigma1, and the
    // caller's t (a product), are rounded relative to their own size. So t is first lowered by
    // 1e-12 of |t| + max |sigma_ij|: a "below" then leaves sigma1 under t by far more than either
    // rounding, and the caller's comparison of a computed sigma1 with t agrees with it.
    const Mat3 s = symmetrised(sigma);
    const double scale = std::abs(t) + s.cwiseAbs().maxCoeff();
    if (!(scale > 1e-100)) return false;  // NaN, or stresses so small that the minors underflow
    return definiteness(s - (t - 1e-12 * scale) * Mat3::Identity()) < 0;
}

Mat3 tensilePart(const Mat3& sigma) {
    const Mat3 s = symmetrised(sigma);
    const int def = definiteness(s);
    if (def < 0) return Mat3::Zero();
    if (def > 0) return s;
    if (zIsPrincipal(s)) return planeTensilePart(s);
    Vec3 lam;
    Mat3 n;
    principalFrame(s, lam, n);
    // Sum over the positive principal stresses (Eq. 11 with the Heaviside function).
    Mat3 plus = Mat3::Zero();
    for (int i = 0; i < 3; ++i)
        if (lam(i) > 0.0) plus.noalias() += lam(i) * n.col(i) * n.col(i).transpose();
    return plus;
}

Mat3 tensilePartInPlane(const Mat3& sigma) {
    const Mat3 s = symmetrised(sigma);
    // With z principal, definiteness() only chooses between answers planeTensilePart gives too:
    // where it finds sigma negative definite (with its margin) l1 < 0 and sigma_zz < 0, so the closed
    // form is zero; where positive definite l2 > 0 and sigma_zz > 0, so it is s but for the sign of a
    // zero x-z or y-z entry (StressSplit.TensilePartInPlaneIsExact).
    if (zIsPrincipal(s)) return planeTensilePart(s);
    return tensilePart(sigma);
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
