// Tests of the tensile/compressive stress split and damaged stress (paper Eqs. 9-13,
// physics.md section 4 "damaged stress"). Tension positive; stresses in Pa.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <random>

#include <Eigen/Geometry>

#include "material/GradyKipp.hpp"
#include "physics/StressSplit.hpp"

using namespace blastsph;

namespace {

Mat3 rotation(std::mt19937_64& g) {
    std::normal_distribution<double> n(0.0, 1.0);
    Vec3 axis(n(g), n(g), n(g));
    const double angle = 3.0 * n(g);
    return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

Mat3 rotatedDiagonal(const Mat3& Q, const Vec3& d) { return Q * d.asDiagonal() * Q.transpose(); }

// Principal values of a symmetric matrix that is expected to be negative semidefinite etc.
double maxEig(const Mat3& m) { return principalStresses(m)(0); }
double minEig(const Mat3& m) { return principalStresses(m)(2); }

}  // namespace

TEST(StressSplit, PrincipalStressesOfRotatedDiagonal) {
    std::mt19937_64 g(1);
    for (int it = 0; it < 200; ++it) {
        const Mat3 Q = rotation(g);
        const Vec3 d(3.0e6, -1.0e6, 2.0e6);
        const Vec3 p = principalStresses(rotatedDiagonal(Q, d));
        EXPECT_NEAR(p(0), 3.0e6, 1e-8);
        EXPECT_NEAR(p(1), 2.0e6, 1e-8);
        EXPECT_NEAR(p(2), -1.0e6, 1e-8);
        EXPECT_NEAR(maxPrincipalStress(rotatedDiagonal(Q, d)), 3.0e6, 1e-8);
    }
}

TEST(StressSplit, PrincipalFrameEigenvectors) {
    std::mt19937_64 g(2);
    for (int it = 0; it < 200; ++it) {
        const Mat3 Q = rotation(g);
        const Mat3 s = rotatedDiagonal(Q, Vec3(-5.0e8, 7.0e6, 1.0e6));
        Vec3 lam;
        Mat3 n;
        principalFrame(s, lam, n);
        EXPECT_GE(lam(0), lam(1));
        EXPECT_GE(lam(1), lam(2));
        EXPECT_LT((n.transpose() * n - Mat3::Identity()).norm(), 1e-13);
        for (int i = 0; i < 3; ++i) EXPECT_LT((s * n.col(i) - lam(i) * n.col(i)).norm(), 1e-13 * s.norm());
        // descending order: column 0 is the sigma1 = 7 MPa direction = Q e_y
        EXPECT_NEAR(std::abs(n.col(0).dot(Q.col(1))), 1.0, 1e-12);
    }
}

TEST(StressSplit, NearlyDegeneratePrincipalStressesAreAccurate) {
    // sigma_yy = sigma_zz as in uniaxial strain; and a 1e-9 relative splitting, where the
    // closed-form solver loses ~1e-8 relative accuracy.
    std::mt19937_64 g(3);
    for (int it = 0; it < 500; ++it) {
        const Mat3 Q = rotation(g);
        const double split = (it % 2) ? 0.0 : 1e-9;
        const Vec3 d(1.0e9, 1.0e9 * (1.0 + split), -2.0e9);
        const Mat3 s = rotatedDiagonal(Q, d);
        const Vec3 p = principalStresses(s);
        EXPECT_NEAR(p(0), 1.0e9 * (1.0 + split), 1e-13 * 2e9);
        EXPECT_NEAR(p(1), 1.0e9, 1e-13 * 2e9);
        EXPECT_NEAR(p(2), -2.0e9, 1e-13 * 2e9);
        const Mat3 plusExact = rotatedDiagonal(Q, Vec3(d(0), d(1), 0.0));
        EXPECT_LT((tensilePart(s) - plusExact).norm(), 1e-13 * s.norm());
    }
}

TEST(StressSplit, SplitReconstructsSigma) {
    std::mt19937_64 g(4);
    std::normal_distribution<double> n(0.0, 1.0e7);
    for (int it = 0; it < 1000; ++it) {
        Mat3 a;
        for (int k = 0; k < 9; ++k) a.data()[k] = n(g);
        const Mat3 s = 0.5 * (a + a.transpose()) - ((it % 3) * 1.0e7) * Mat3::Identity();
        const StressSplit sp = splitStress(s);
        EXPECT_LT((sp.tensile + sp.compressive - s).norm(), 1e-14 * s.norm());
        // sigma+ is positive semidefinite, sigma- negative semidefinite, and they are orthogonal
        // (they share eigenvectors with disjoint support).
        EXPECT_GE(minEig(sp.tensile), -1e-13 * s.norm());
        EXPECT_LE(maxEig(sp.compressive), 1e-13 * s.norm());
        EXPECT_NEAR((sp.tensile.cwiseProduct(sp.compressive)).sum(), 0.0, 1e-13 * s.squaredNorm());
        // tensile part = sum of positive principal stresses with eigenvectors: its trace is the
        // sum of the positive principal stresses
        const Vec3 p = principalStresses(s);
        EXPECT_NEAR(sp.tensile.trace(), p.cwiseMax(0.0).sum(), 1e-13 * s.norm());
        EXPECT_NEAR(sp.compressive.trace(), p.cwiseMin(0.0).sum(), 1e-13 * s.norm());
    }
}

TEST(StressSplit, PureCompressionAndPureTension) {
    std::mt19937_64 g(5);
    const Mat3 Q = rotation(g);
    const Mat3 c = rotatedDiagonal(Q, Vec3(-1.0e6, -2.0e6, -3.0e9));
    EXPECT_EQ(tensilePart(c), Mat3::Zero());
    EXPECT_LT((damagedStress(c, 1.0) - c).norm(), 1e-15 * c.norm());
    const Mat3 t = rotatedDiagonal(Q, Vec3(1.0e6, 2.0e6, 3.0e6));
    EXPECT_LT((tensilePart(t) - t).norm(), 1e-15 * t.norm());
    EXPECT_LT(damagedStress(t, 1.0).norm(), 1e-15 * t.norm());
    // hydrostatic pressure and zero stress
    EXPECT_EQ(tensilePart(-1.0e9 * Mat3::Identity()), Mat3::Zero());
    EXPECT_EQ(tensilePart(Mat3::Zero()), Mat3::Zero());
}

TEST(StressSplit, TinyTensionNextToLargeCompressionIsKept) {
    // Principal stresses (-1, -1e-10, +1e-10) GPa: near the sign test's margins the split
    // must still be exact to rounding (no false "all compressive" shortcut).
    std::mt19937_64 g(6);
    for (int it = 0; it < 200; ++it) {
        const Mat3 Q = rotation(g);
        const Vec3 d(-1.0e9, -1.0e-1, 1.0e-1);
        const Mat3 plus = tensilePart(rotatedDiagonal(Q, d));
        const Mat3 expected = rotatedDiagonal(Q, Vec3(0.0, 0.0, 1.0e-1));
        EXPECT_LT((plus - expected).norm(), 1e-6);  // absolute, Pa: ~1e-15 of |sigma|
    }
}

TEST(StressSplit, FullDamageRemovesTensionKeepsCompression) {
    std::mt19937_64 g(7);
    for (int it = 0; it < 300; ++it) {
        const Mat3 Q = rotation(g);
        const Vec3 d(4.0e6, -2.0e7, 1.0e6);
        const Mat3 s = rotatedDiagonal(Q, d);
        const Mat3 s1 = damagedStress(s, 1.0);
        // no tension left
        EXPECT_LE(maxEig(s1), 1e-13 * s.norm());
        // compression untouched: the compressive principal stress and its direction survive
        EXPECT_LT((s1 - rotatedDiagonal(Q, Vec3(0.0, -2.0e7, 0.0))).norm(), 1e-13 * s.norm());
        EXPECT_LT((s1 * Q.col(1) - (-2.0e7) * Q.col(1)).norm(), 1e-13 * s.norm());
        // D clamped above 1
        EXPECT_LT((damagedStress(s, 3.0) - s1).norm(), 1e-15 * s.norm());
    }
}

TEST(StressSplit, PartialDamageScalesTensileOnly) {
    std::mt19937_64 g(8);
    const Mat3 Q = rotation(g);
    const Mat3 s = rotatedDiagonal(Q, Vec3(4.0e6, -2.0e7, 1.0e6));
    const Mat3 sd = damagedStress(s, 0.25);
    const Vec3 p = principalStresses(sd);
    EXPECT_NEAR(p(0), 0.75 * 4.0e6, 1e-7);
    EXPECT_NEAR(p(1), 0.75 * 1.0e6, 1e-7);
    EXPECT_NEAR(p(2), -2.0e7, 1e-7);
    // D = 0 (and negative D, clamped) leaves sigma unchanged
    EXPECT_EQ(damagedStress(s, 0.0), s);
    EXPECT_EQ(damagedStress(s, -0.5), s);
}

// Plane strain (sigma_xz = sigma_yz = 0) takes the closed-form 2x2 path: principal values,
// orthonormal eigenvectors and the tensile part against the constructed ones (a diagonal tensor
// rotated about z), including a nearly degenerate in-plane pair and sigma_zz equal to an
// in-plane value.
TEST(StressSplit, PlaneStrainClosedFormMatchesConstruction) {
    std::mt19937_64 g(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int it = 0; it < 2000; ++it) {
        const double th = 3.2 * u(g);
        Mat3 Q = Mat3::Identity();
        Q(0, 0) = std::cos(th), Q(0, 1) = -std::sin(th), Q(1, 0) = std::sin(th), Q(1, 1) = std::cos(th);
        const double a = 1e9 * u(g);
        const double b = (it % 3 == 0) ? a * (1.0 + 1e-9) : 1e9 * u(g);
        const double c = (it % 5 == 0) ? a : 1e9 * u(g);
        Mat3 s = rotatedDiagonal(Q, Vec3(a, b, c));
        s(0, 2) = s(1, 2) = s(2, 0) = s(2, 1) = 0.0;  // exactly block form, as in a 2D run
        double sorted[3] = {a, b, c};
        std::sort(sorted, sorted + 3, [](double x, double y) { return x > y; });
        const Vec3 p = principalStresses(s);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(p(k), sorted[k], 1e-14 * 3e9);
        Vec3 lam;
        Mat3 n;
        principalFrame(s, lam, n);
        EXPECT_LT((n.transpose() * n - Mat3::Identity()).norm(), 1e-14);
        for (int i = 0; i < 3; ++i) EXPECT_LT((s * n.col(i) - lam(i) * n.col(i)).norm(), 1e-14 * 3e9);
        const Mat3 plusExact = rotatedDiagonal(Q, Vec3(std::max(a, 0.0), std::max(b, 0.0), std::max(c, 0.0)));
        EXPECT_LT((tensilePart(s) - plusExact).norm(), 1e-14 * 3e9);
    }
}

// The closed-form plane path's tensile part (no eigenvectors: the projector (A - l2 I)/(2r)) at
// its hardest: a tiny in-plane tension beside a large compression, at every angle, and a tension
// along an axis (b = 0, where one of the projector's diagonal terms is b^2/(r + |dl|) = 0).
TEST(StressSplit, PlaneStrainTinyTensionNextToLargeCompression) {
    for (int it = 0; it < 720; ++it) {
        const double th = it * (std::numbers::pi / 360.0);
        Mat3 Q = Mat3::Identity();
        Q(0, 0) = std::cos(th), Q(0, 1) = -std::sin(th), Q(1, 0) = std::sin(th), Q(1, 1) = std::cos(th);
        Mat3 s = rotatedDiagonal(Q, Vec3(1.0e-1, -1.0e9, -5.0e8));
        s(0, 2) = s(1, 2) = s(2, 0) = s(2, 1) = 0.0;
        const Mat3 expected = rotatedDiagonal(Q, Vec3(1.0e-1, 0.0, 0.0));
        EXPECT_LT((tensilePart(s) - expected).norm(), 1e-6);  // absolute, Pa: ~1e-15 of |sigma|
    }
    Mat3 s = Vec3(-2.0e8, 3.0e6, 1.0e6).asDiagonal();
    EXPECT_EQ(tensilePart(s), Mat3(Vec3(0.0, 3.0e6, 1.0e6).asDiagonal()));
    s = Vec3(3.0e6, -2.0e8, -1.0e6).asDiagonal();
    EXPECT_EQ(tensilePart(s), Mat3(Vec3(3.0e6, 0.0, 0.0).asDiagonal()));
}

// The sign test that spares the Grady-Kipp flaw count its principal stresses: where it says
// sigma1 < t, the computed sigma1 is below t (never a wrong "below"), and it says so wherever
// sigma - t I is clearly negative definite; 3D and plane, tension and compression, t of either sign.
TEST(StressSplit, MaxPrincipalStressBelowIsExactWhereItAnswers) {
    std::mt19937_64 g(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    int below = 0, clearlyBelow = 0;
    for (int it = 0; it < 20000; ++it) {
        const Mat3 Q = rotation(g);
        const double scale = std::pow(10.0, 3.0 + 6.0 * (0.5 + 0.5 * u(g)));  // 1 kPa to 1 GPa
        Mat3 s = rotatedDiagonal(Q, scale * Vec3(u(g), u(g), u(g)));
        if (it % 2) s(0, 2) = s(1, 2) = s(2, 0) = s(2, 1) = 0.0;  // plane strain
        const double s1 = maxPrincipalStress(s);
        const double t = s1 + scale * u(g) * (it % 3 ? 1.0 : 1e-6);  // some within 1e-6 of sigma1
        const bool answer = maxPrincipalStressBelow(s, t);
        if (answer) {
            ++below;
            EXPECT_LT(s1, t) << "a wrong 'below' at iteration " << it;
        }
        // Clearly below: every principal value of sigma - t I under -1e-3 of its largest entry,
        // so that its leading minors are far from zero (about 1e-9 of their scale at the least).
        const Mat3 shifted = s - t * Mat3::Identity();
        if (s1 - t < -1e-3 * shifted.cwiseAbs().maxCoeff()) {
            ++clearlyBelow;
            EXPECT_TRUE(answer) << "sigma1 = " << s1 << " is clearly below t = " << t << " (iteration " << it << ")";
        }
        if (s1 >= t) EXPECT_FALSE(answer);
    }
    EXPECT_GT(clearlyBelow, 5000);  // the loop tested both answers
    EXPECT_LT(below, 20000 - 5000);
    // Unstressed rock: sigma = 0 is below any positive threshold, and not below zero or less.
    EXPECT_TRUE(maxPrincipalStressBelow(Mat3::Zero(), 1e5));
    EXPECT_FALSE(maxPrincipalStressBelow(Mat3::Zero(), 0.0));
    EXPECT_FALSE(maxPrincipalStressBelow(Mat3::Zero(), -1e5));
    // A NaN stress gets no answer (the caller decomposes, and the blow-up check reports it).
    Mat3 bad = Mat3::Zero();
    bad(1, 1) = std::nan("");
    EXPECT_FALSE(maxPrincipalStressBelow(bad, 1e5));
}

// The Grady-Kipp flaw count's use (SolidStress.cpp activeFlawCount): with the threshold
// t = E fs eps_min formed as there, a "below" must mean that the count from sigma1, eps =
// sigma1/E/fs < eps_min, is zero too, to the bit. sigma1 = t - delta for isotropic stresses and
// rotated ones, delta from three families: a few ulps (where a margin relative to sigma - t I
// alone answered "below" wrongly), about the function's own margin (1e-12 of |t| + max|sigma_ij|),
// and clearly below (1e-9 to 1e-3 of t, where it must nearly always answer). sigma1 a few ulps
// above t must never be "below".
TEST(StressSplit, MaxPrincipalStressBelowAgreesWithTheFlawCountNearItsThreshold) {
    std::mt19937_64 g(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int answered[3] = {0, 0, 0}, mismatches = 0, above = 0;
    const int n = 60000;
    for (int it = 0; it < n; ++it) {
        const double E = 1e9 * (1.0 + 99.0 * u(g));
        const double fs = 0.05 + 0.95 * u(g);
        const double eps = 1e-5 * (1.0 + 99.0 * u(g));
        const double t = E * fs * eps;
        const int family = it % 3;
        double s1 = t;
        if (family == 0) {
            const int k = 1 + static_cast<int>(9.0 * u(g));
            for (int j = 0; j < k; ++j) s1 = std::nextafter(s1, 0.0);
        } else if (family == 1) {
            s1 = t - (0.5 + 3.5 * u(g)) * 1e-12 * 2.0 * t;  // |t| + max|sigma_ij| is about 2t here
            const int k = static_cast<int>(7.0 * u(g)) - 3;
            for (int j = 0; j < std::abs(k); ++j) s1 = std::nextafter(s1, k > 0 ? 2.0 * t : 0.0);
        } else {
            s1 = t * (1.0 - std::pow(10.0, -9.0 + 6.0 * u(g)));
        }
        const bool iso = (it / 3) % 2 == 0;
        const Mat3 Q = rotation(g);
        const double r2 = u(g), r3 = u(g);
        auto stress = [&](double top) {
            return iso ? Mat3(top * Mat3::Identity()) : rotatedDiagonal(Q, Vec3(top, top - 0.5 * t * r2, -t * r3));
        };
        const Mat3 s = stress(s1);
        if (maxPrincipalStressBelow(s, t)) {
            ++answered[family];
            if (!(localTensileStrain(s, E) / fs < eps)) ++mismatches;
        }
        double up = t;  // sigma1 1-9 ulps above t
        for (int j = 0, k = 1 + static_cast<int>(9.0 * u(g)); j < k; ++j) up = std::nextafter(up, 2.0 * t);
        if (maxPrincipalStressBelow(stress(up), t)) ++above;
    }
    EXPECT_EQ(mismatches, 0) << "of " << answered[0] + answered[1] + answered[2] << " 'below' answers";
    EXPECT_EQ(above, 0);
    // clearly below: nearly all answered (not all: with two principal values close together the
    // minors are too small for the test's margin, and the caller decomposes)
    EXPECT_GT(answered[2], 0.95 * (n / 3));
    EXPECT_GT(answered[1], 0) << "about the margin: some must be answered";
    std::printf("StressSplit near the flaw threshold: 'below' for %d / %d / %d of %d (ulps / margin / clearly)\n",
                answered[0], answered[1], answered[2], n / 3);
}

namespace {

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Plane stresses (z principal) that reach every branch of the closed forms and of the
// definiteness test: random ones over nine decades, definite ones, ones with a zero, equal or
// nearly equal in-plane values, sigma_zz equal to an in-plane value, signed zeros off the plane
// and in the block, and a non-symmetric input (the functions symmetrise it).
Mat3 planeStress(std::mt19937_64& g, int it) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double scale = std::pow(10.0, 3.0 + 9.0 * (0.5 + 0.5 * u(g)));
    const double th = 3.2 * u(g), c = std::cos(th), sn = std::sin(th);
    double l1 = scale * u(g), l2 = scale * u(g), lz = scale * u(g);
    switch (it % 8) {
        case 1: l1 = std::abs(l1), l2 = std::abs(l2), lz = std::abs(lz); break;      // tensile
        case 2: l1 = -std::abs(l1), l2 = -std::abs(l2), lz = -std::abs(lz); break;   // compressive
        case 3: l2 = 0.0; break;
        case 4: l2 = l1 * (1.0 + 1e-13 * u(g)); break;
        case 5: lz = l1; break;
        case 6: l1 = l2 = lz = 0.0; break;
        default: break;
    }
    Mat3 s = Mat3::Zero();
    s(0, 0) = c * c * l1 + sn * sn * l2;
    s(1, 1) = sn * sn * l1 + c * c * l2;
    s(0, 1) = s(1, 0) = c * sn * (l1 - l2);
    s(2, 2) = lz;
    if (it % 5 == 0) s(0, 2) = s(2, 1) = -0.0;
    if (it % 7 == 0) s(1, 0) += 1e-3 * scale * u(g);
    if (it % 11 == 0) s(0, 1) = s(1, 0) = 0.0;
    return s;
}

}  // namespace

// maxPrincipalStress of a plane stress skips planeFrame's sort: the same value to the bit.
TEST(StressSplit, MaxPrincipalStressPlaneIsExact) {
    std::mt19937_64 g(23);
    for (int it = 0; it < 200000; ++it) {
        const Mat3 s = planeStress(g, it);
        ASSERT_TRUE(sameBits(maxPrincipalStress(s), principalStresses(s)(0))) << "iteration " << it << "\n" << s;
    }
    Mat3 bad = Mat3::Zero();
    bad(1, 1) = std::nan("");
    EXPECT_TRUE(std::isnan(maxPrincipalStress(bad)));
    bad(1, 1) = 0.0, bad(2, 2) = std::nan("");
    EXPECT_TRUE(sameBits(maxPrincipalStress(bad), principalStresses(bad)(0)));
}

// tensilePartInPlane: tensilePart to the bit in the x-y block and z-z, for plane stresses (the
// closed form without the definiteness test) and for others (tensilePart itself).
TEST(StressSplit, TensilePartInPlaneIsExact) {
    std::mt19937_64 g(29);
    int definite = 0;
    for (int it = 0; it < 200000; ++it) {
        const Mat3 s = planeStress(g, it);
        const Mat3 ref = tensilePart(s), fast = tensilePartInPlane(s);
        if (ref.isZero(0.0) || ref == 0.5 * (s + s.transpose())) ++definite;
        for (int i = 0; i < 2; ++i)
            for (int j = 0; j < 2; ++j)
                ASSERT_TRUE(sameBits(fast(i, j), ref(i, j))) << "(" << i << ", " << j << ") at iteration " << it << "\n" << s;
        ASSERT_TRUE(sameBits(fast(2, 2), ref(2, 2))) << "iteration " << it << "\n" << s;
        EXPECT_EQ(fast(0, 2), 0.0);
        EXPECT_EQ(fast(1, 2), 0.0);
    }
    EXPECT_GT(definite, 40000);  // the definite answers were reached
    std::mt19937_64 h(31);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int it = 0; it < 2000; ++it) {  // 3D stresses: tensilePart's own path
        const Mat3 s = rotatedDiagonal(rotation(h), 1e8 * Vec3(u(h), u(h), u(h)));
        const Mat3 ref = tensilePart(s), fast = tensilePartInPlane(s);
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) ASSERT_TRUE(sameBits(fast(i, j), ref(i, j)));
    }
}
