// Tests of the Drucker-Prager strength model (Bui et al. 2008; Deb & Pramanik 2013;
// physics.md section 4) and of the Zhao (2000) rate-dependent compressive strength.
// Tension positive, p = -tr(sigma)/3, stresses in Pa.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "material/DruckerPrager.hpp"

using namespace blastsph;

namespace {

// The paper's rock (section 4.3; physics.md section 4).
constexpr double kSigmaC = 106e6, kSigmaT = 5e6;
constexpr double kG = 7.01e9, kK = 12.98e9;

Mat3 deviator(const Mat3& s) { return s - (s.trace() / 3.0) * Mat3::Identity(); }
double pressureOf(const Mat3& s) { return -s.trace() / 3.0; }

// Walk the uniaxial path sigma = diag(sign*s, 0, 0), s = 0, ds, 2ds, ...; return the first s at
// which the return mapping reports plastic flow.
double firstYieldOnUniaxialPath(const DruckerPrager& dp, double sign, double ds, double sMax) {
    for (double s = 0.0; s <= sMax; s += ds) {
        Mat3 sigma = Mat3::Zero();
        sigma(0, 0) = sign * s;
        Mat3 S = deviator(sigma);
        double p = pressureOf(sigma);
        if (dp.returnMap(S, p, kG, kK) > 0.0) return s;
    }
    return -1.0;
}

// Bisection for the uniaxial stress magnitude at which f = 0.
double uniaxialYield(const DruckerPrager& dp, double sign) {
    double lo = 0.0, hi = 1e12;
    for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        Mat3 sigma = Mat3::Zero();
        sigma(0, 0) = sign * mid;
        (dp.yieldFunction(sigma) > 0.0 ? hi : lo) = mid;
    }
    return 0.5 * (lo + hi);
}

}  // namespace

TEST(DruckerPrager, FromStrengthsFormula) {
    const DruckerPrager dp = DruckerPrager::fromStrengths(kSigmaC, kSigmaT);
    // alphaPhi = 101/(sqrt(3) 111), kc = 2*106*5/(sqrt(3) 111) MPa
    EXPECT_NEAR(dp.alphaPhi, 101.0 / (std::sqrt(3.0) * 111.0), 1e-15);
    EXPECT_NEAR(dp.kc, 1060e6 / (std::sqrt(3.0) * 111.0), 1e-6);
    EXPECT_NEAR(dp.alphaPhi, 0.525337, 1e-6);
    EXPECT_NEAR(dp.kc, 5.513435e6, 1.0);
    EXPECT_NEAR(dp.uniaxialCompressiveStrength(), kSigmaC, 1e-6);
    EXPECT_NEAR(dp.uniaxialTensileStrength(), kSigmaT, 1e-6);
}

TEST(DruckerPrager, UniaxialCompressionYieldsAtSigmaC) {
    const DruckerPrager dp = DruckerPrager::fromStrengths(kSigmaC, kSigmaT);
    EXPECT_NEAR(uniaxialYield(dp, -1.0), kSigmaC, 1e-9 * kSigmaC);
    // stress path: increase -sigma_xx at zero lateral stress in 0.1 MPa steps
    const double ds = 0.1e6;
    const double sy = firstYieldOnUniaxialPath(dp, -1.0, ds, 2.0 * kSigmaC);
    EXPECT_GT(sy, kSigmaC - 1e-6);
    EXPECT_LE(sy, kSigmaC + ds + 1e-6);
}

TEST(DruckerPrager, UniaxialTensionYieldsAtSigmaT) {
    const DruckerPrager dp = DruckerPrager::fromStrengths(kSigmaC, kSigmaT);
    EXPECT_NEAR(uniaxialYield(dp, +1.0), kSigmaT, 1e-9 * kSigmaT);
    const double ds = 0.01e6;
    const double sy = firstYieldOnUniaxialPath(dp, +1.0, ds, 2.0 * kSigmaT);
    EXPECT_GT(sy, kSigmaT - 1e-6);
    EXPECT_LE(sy, kSigmaT + ds + 1e-6);
}

TEST(DruckerPrager, FromCohesionFrictionFormula) {
    // phi = 30 deg: tan^2 = 1/3, sqrt(9 + 4) = sqrt(13)
    const double c = 20e6;
    const DruckerPrager dp = DruckerPrager::fromCohesionFriction(c, std::numbers::pi / 6.0);
    EXPECT_NEAR(dp.alphaPhi, (1.0 / std::sqrt(3.0)) / std::sqrt(13.0), 1e-15);
    EXPECT_NEAR(dp.kc, 3.0 * c / std::sqrt(13.0), 1e-6);
    // phi = 0: von Mises-like, alpha = 0, kc = c
    const DruckerPrager vm = DruckerPrager::fromCohesionFriction(c, 0.0);
    EXPECT_EQ(vm.alphaPhi, 0.0);
    EXPECT_NEAR(vm.kc, c, 1e-6);
}

TEST(DruckerPrager, CohesionFrictionUniaxialStrengthsAreThoseItsFormulasImply) {
    const double c = 20e6, phi = 35.0 * std::numbers::pi / 180.0;
    const DruckerPrager dp = DruckerPrager::fromCohesionFriction(c, phi);
    const double t = std::tan(phi), d = std::sqrt(9.0 + 12.0 * t * t);
    // uniaxial: f = -/+ alpha s + s/sqrt(3) - kc = 0
    const double sc = (3.0 * c / d) / (1.0 / std::sqrt(3.0) - t / d);
    const double st = (3.0 * c / d) / (1.0 / std::sqrt(3.0) + t / d);
    EXPECT_NEAR(uniaxialYield(dp, -1.0), sc, 1e-9 * sc);
    EXPECT_NEAR(uniaxialYield(dp, +1.0), st, 1e-9 * st);
    EXPECT_NEAR(dp.uniaxialCompressiveStrength(), sc, 1e-6);
    EXPECT_NEAR(dp.uniaxialTensileStrength(), st, 1e-6);
    const double ds = 0.05e6;
    const double sy = firstYieldOnUniaxialPath(dp, -1.0, ds, 3.0 * sc);
    EXPECT_GT(sy, sc - 1e-6);
    EXPECT_LE(sy, sc + ds + 1e-6);
    // round trip: fromStrengths with those strengths gives the same surface
    const DruckerPrager dp2 = DruckerPrager::fromStrengths(sc, st);
    EXPECT_NEAR(dp2.alphaPhi, dp.alphaPhi, 1e-14);
    EXPECT_NEAR(dp2.kc, dp.kc, 1e-6);
}

TEST(DruckerPrager, CohesionFrictionMatchesMohrCoulombInPlaneStrain) {
    // Plane strain with associated flow: d eps_zz^p = 0 fixes S_zz = -2 alpha sqrt(J2). Then the
    // in-plane failure (sigma1 - sigma3)/2 = c cos(phi) - (sigma1 + sigma3)/2 sin(phi) must hold
    // (Mohr-Coulomb, tension positive). For sigma = diag(m + r, m - r, z): z - m = -3 alpha r /
    // sqrt(1 - 3 alpha^2) satisfies the flow condition.
    const double c = 15e6, phi = 40.0 * std::numbers::pi / 180.0;
    const DruckerPrager dp = DruckerPrager::fromCohesionFriction(c, phi);
    for (double m : {-200e6, -50e6, 0.0, 5e6}) {
        auto f = [&](double r) {
            const double z = m - 3.0 * dp.alphaPhi * r / std::sqrt(1.0 - 3.0 * dp.alphaPhi * dp.alphaPhi);
            Mat3 s = Mat3::Zero();
            s(0, 0) = m + r;
            s(1, 1) = m - r;
            s(2, 2) = z;
            return dp.yieldFunction(s);
        };
        double lo = 0.0, hi = 1e10;
        for (int i = 0; i < 200; ++i) {
            const double mid = 0.5 * (lo + hi);
            (f(mid) > 0.0 ? hi : lo) = mid;
        }
        const double rMC = c * std::cos(phi) - m * std::sin(phi);
        EXPECT_NEAR(0.5 * (lo + hi), rMC, 1e-9 * rMC) << "mean in-plane stress " << m;
    }
}

TEST(DruckerPrager, ReturnMapLandsOnYieldSurface) {
    const DruckerPrager dp = DruckerPrager::fromStrengths(kSigmaC, kSigmaT);
    std::mt19937_64 g(11);
    std::normal_distribution<double> n(0.0, 100e6);
    int plastic = 0, apex = 0;
    for (int it = 0; it < 5000; ++it) {
        Mat3 a;
        for (int k = 0; k < 9; ++k) a.data()[k] = n(g);
        const Mat3 sigma = 0.5 * (a + a.transpose()) + (0.3 * n(g)) * Mat3::Identity();
        Mat3 S = deviator(sigma);
        double p = pressureOf(sigma);
        const Mat3 S0 = S;
        const double p0 = p;
        const double f0 = dp.yieldFunction(S, p);
        const double dep = dp.returnMap(S, p, kG, kK);
        const double scale = dp.kc + std::abs(dp.alphaPhi * 3.0 * p0) + std::sqrt(0.5 * S0.squaredNorm());
        EXPECT_NEAR(S.trace(), 0.0, 1e-12 * scale);
        if (f0 <= 0.0) {
            EXPECT_EQ(dep, 0.0);
            EXPECT_EQ(S, S0);
            EXPECT_EQ(p, p0);
            continue;
        }
        ++plastic;
        EXPECT_GT(dep, 0.0);
        const double f = dp.yieldFunction(S, p);
        EXPECT_LE(f, 1e-10 * scale);
        EXPECT_GE(f, -1e-10 * scale);  // on, not inside, the surface
        if (dp.alphaPhi * (-3.0 * p0) > dp.kc) {
            ++apex;
            EXPECT_EQ(S, Mat3::Zero());
            EXPECT_NEAR(-3.0 * p, dp.kc / dp.alphaPhi, 1e-12 * scale);
        } else {
            EXPECT_EQ(p, p0);  // pressure unchanged off the apex
            // radial: S scaled by a factor in [0, 1)
            const double r = S.norm() / S0.norm();
            EXPECT_LT(r, 1.0);
            EXPECT_LT((S - r * S0).norm(), 1e-12 * S0.norm());
            EXPECT_NEAR(dep, std::sqrt(2.0 / 3.0) * (S0 - S).norm() / (2.0 * kG), 1e-12 * dep);
        }
        // the mapped state is a fixed point
        Mat3 S2 = S;
        double p2 = p;
        EXPECT_LT(dp.returnMap(S2, p2, kG, kK), 1e-12);
    }
    EXPECT_GT(plastic, 500);
    EXPECT_GT(apex, 50);
}

TEST(DruckerPrager, ApexReturn) {
    const DruckerPrager dp = DruckerPrager::fromStrengths(kSigmaC, kSigmaT);
    const double I1apex = dp.kc / dp.alphaPhi;
    // trial: hydrostatic tension twice the apex plus a small shear
    Mat3 S = Mat3::Zero();
    S(0, 1) = S(1, 0) = 1e6;
    double p = -2.0 * I1apex / 3.0;
    const double dep = dp.returnMap(S, p, kG, kK);
    EXPECT_EQ(S, Mat3::Zero());
    EXPECT_NEAR(p, -I1apex / 3.0, 1e-9);
    EXPECT_NEAR(dp.yieldFunction(S, p), 0.0, 1e-9 * dp.kc);
    // d eps^p = sqrt(2/3 (|dS|^2/(4G^2) + 3 (dI1/(9K))^2)), |dS|^2 = 2e12, dI1 = I1apex
    const double ev = I1apex / (9.0 * kK);
    EXPECT_NEAR(dep, std::sqrt(2.0 / 3.0 * (2e12 / (4.0 * kG * kG) + 3.0 * ev * ev)), 1e-12 * dep);
    // the apex is tensile: p < 0, and for the paper's rock I1apex = kc/alpha ~ 10.5 MPa
    EXPECT_NEAR(I1apex, 2.0 * kSigmaC * kSigmaT / (kSigmaC - kSigmaT), 1e-3);
}

TEST(DruckerPrager, PlasticStrainOfShearReturn) {
    // Pure shear trial at p = 0: sqrt(J2) = tau; on return S scales to kc, d eps^p =
    // sqrt(2/3) |dS|/(2G) with |dS| = sqrt(2) (tau - kc).
    const DruckerPrager dp = DruckerPrager::fromCohesionFriction(10e6, 0.5);
    const double tau = 3.0 * dp.kc;
    Mat3 S = Mat3::Zero();
    S(0, 1) = S(1, 0) = tau;
    double p = 0.0;
    const double dep = dp.returnMap(S, p, kG, kK);
    EXPECT_NEAR(S(0, 1), dp.kc, 1e-9);
    EXPECT_EQ(p, 0.0);
    EXPECT_NEAR(dep, std::sqrt(2.0 / 3.0) * std::sqrt(2.0) * (tau - dp.kc) / (2.0 * kG), 1e-15);
}

TEST(DruckerPrager, Zhao2000RateDependence) {
    // below or at the reference rate: static strength
    EXPECT_EQ(zhaoCompressiveStrength(kSigmaC, 0.0), kSigmaC);
    EXPECT_EQ(zhaoCompressiveStrength(kSigmaC, 0.05e6), kSigmaC);
    EXPECT_EQ(zhaoCompressiveStrength(kSigmaC, -1e12), kSigmaC);
    // three decades above: + 3 Az
    EXPECT_NEAR(zhaoCompressiveStrength(kSigmaC, 0.05e9), kSigmaC + 3.0 * 12.9e6, 1e-6);
    EXPECT_NEAR(zhaoCompressiveStrength(kSigmaC, 5e12), kSigmaC + 8.0 * 12.9e6, 1e-6);
    // custom parameters
    EXPECT_NEAR(zhaoCompressiveStrength(100e6, 1e3, 10e6, 1.0), 130e6, 1e-6);
    // the rate-dependent surface: uniaxial compression yields at sigma_c,dyn
    const DruckerPrager dp = DruckerPrager::fromStrengths(kSigmaC, kSigmaT);
    const double scDyn = zhaoCompressiveStrength(kSigmaC, 1e12);
    const DruckerPrager dyn = dp.withCompressiveStrength(scDyn, kSigmaT);
    EXPECT_NEAR(dyn.uniaxialCompressiveStrength(), scDyn, 1e-6);
    EXPECT_NEAR(dyn.uniaxialTensileStrength(), kSigmaT, 1e-6);
    EXPECT_NEAR(uniaxialYield(dyn, -1.0), scDyn, 1e-9 * scDyn);
}

TEST(DruckerPrager, InvalidParametersThrow) {
    EXPECT_THROW(DruckerPrager::fromStrengths(0.0, 5e6), std::invalid_argument);
    EXPECT_THROW(DruckerPrager::fromStrengths(100e6, -1.0), std::invalid_argument);
    EXPECT_THROW(DruckerPrager::fromCohesionFriction(-1.0, 0.5), std::invalid_argument);
    EXPECT_THROW(DruckerPrager::fromCohesionFriction(1e6, 2.0), std::invalid_argument);
}
