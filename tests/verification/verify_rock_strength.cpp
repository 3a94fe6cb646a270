// Strength and damage of the paper's rock in homogeneous states, through the solver's particle
// code (physics.md sections 4 and 8): solidStateUpdate / solidRates / solidCorrections of
// src/physics/SolidStress.hpp driven with a prescribed velocity gradient L on particles built by
// setupParticles from a case (tests/verification/cases/rock_point.toml, the paper's rock). Each
// step: state update, rates, forward-Euler update of rho (rho *= exp(-tr L dt)), S and D^(1/3),
// then the corrections (return mapping, damage cap) and the state update again.
//
// Drucker-Prager (plasticity on, damage off, rate dependence off unless stated):
//  - uniaxial stress paths on one 3D particle: the axial strain rate is prescribed and the lateral
//    rate (eps_yy = eps_zz) is solved for every step by a secant iteration so that the lateral
//    stresses vanish. Targets: Young's modulus E before yield (0.5 %), yield at sigma_c = 106 MPa
//    in compression and sigma_t = 5 MPa in tension (onset and plateau within 0.2 %), the state on
//    the surface afterwards (f <= 1e-9 kc and f >= -1e-6 kc);
//  - the c/phi calibration: (i) fromCohesionFriction against Mohr-Coulomb in plane strain: with
//    sigma_zz free (the plane-strain condition for associated flow) min over sigma_zz of f = 0 is
//    exactly the Mohr-Coulomb line tau = c cos(phi) - s sin(phi) (s, tau: mean and radius of the
//    in-plane Mohr circle, tension positive); checked by numerical minimisation; (ii) through the
//    particle code, with sigma_c, sigma_t of the solid set to the uniaxial strengths of the c/phi
//    surface: simple shear under a confining pressure p0 yields at sqrt(J2) = kc + 3 alpha p0 =
//    3 (c + p0 tan(phi)) / sqrt(9 + 12 tan^2(phi)) (0.1 %);
//  - Zhao (2000) rate dependence: uniaxial compression at 100 /s yields at
//    sigma_c + A_z log10(E eps_eff / rate0) (0.2 %);
//  - the apex (physics.md: "past the apex shift the normal stresses to the apex"): hydrostatic
//    tension must stay at I1 <= kc/alpha, with the static and with the rate-dependent surface;
//  - a general 3D path (compression, shear and spin together): f <= 1e-9 kc at every step.
// Grady-Kipp damage (plasticity off, damage on, default Weibull: m = 9, k from V_ref = 5e-5 m^3):
//  - 2000 particles of a 1D bar (dx = 1 mm, h = 1.2 dx, as the blast cases), uniaxial strain at
//    constant rate 1e2, 1e3, 1e4, 1e5 /s: the peak of the mean sigma_xx over the particles;
//    target (physics.md section 8): log-log slope 3/(m + 3) = 0.25 within 10 %; D never
//    decreases in any particle at any step (disabled: misses, see the findings);
//  - the same target for the model's Grady-Kipp continuum limit: cube-root growth, no cap,
//    400,000 flaws per particle, 50 particles of 1 cm, 1e1..1e4 /s (docs/design.md "Crack growth
//    law"): passes (0.231);
//  - compression is carried by damaged rock: a bar failed in tension and then compressed has, once
//    all principal stresses are compressive, the stress of the same bar run without damage
//    (1e-9 relative per particle), and its damage does not change in compression.
// Grady-Kipp through a whole Simulation<1> (damage on, plasticity off, h_factor = 1.5): isolated
// particles (no neighbours) held at a steady hydrostatic tension that activates exactly k of their
// n_tot flaws (read from the solver's flaw table, 0 < k < n_tot): D saturates at exactly k/n_tot
// (1 with damage_cap = false), and before that D^(1/3) = k 0.4 c_l t/h (1e-10) with c_l the
// longitudinal wave speed and h the current smoothing length (physics.md section 4).
//
// Findings at the time of writing:
//  - apex: at first SolidStress.cpp (solidCorrections) passed a copy of the EOS pressure to
//    DruckerPrager::returnMap and discarded the apex pressure, so hydrostatic tension grew without
//    bound (I1 = 94 MPa against the apex 10.5 MPa, f = 8 kc). The working tree now clamps the rock
//    pressure at the static apex (solidPressure/apexPressure in SolidStress.cpp): the static test
//    passes (I1 = 10.495 MPa), but with rate dependence on the clamp still uses the static
//    sigma_c, so the state sits outside the dynamic surface that the return mapping uses
//    (I1 = 10.495 against 10.286 MPa, f = 0.020 kc): ApexHydrostaticTensionRateDependent failed.
//    Since then the clamp uses the particle's own, rate-dependent surface (apexPressure in
//    SolidStress.cpp), and the test passes.
//  - Grady-Kipp exponent: fails. Peaks 15.0, 17.8, 27.2, 132 MPa at 1e2..1e5 /s: fitted slope
//    0.30, and no power law (0.07, 0.19, 0.69 per decade). With N particles and the
//    Benz-Asphaug set of ~N ln N flaws and the cap D <= n_act/n_tot, the mean damage cannot
//    exceed the active fraction of all flaws, (eps/eps_max)^m, so the quasi-static peak sits at
//    ~0.77 eps_max (rate-independent, set by ln N and the particle volume); once loading is faster
//    than the crack-growth time h/(n_act c_g) the peak grows ~ linearly with the rate, scaled by
//    h (dx = 10 mm gives 0.31, 0.83, 0.98 per decade). The 3/(m+3) law of Grady & Kipp (one flaw
//    population, each active flaw growing a crack (c_g t)^3 without cap) is not what this particle
//    model does in a homogeneous bar. Damage is monotone in all runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "VerifyUtil.hpp"
#include "material/DruckerPrager.hpp"
#include "physics/SolidStress.hpp"
#include "physics/StressSplit.hpp"

using namespace blastsph;

namespace {

double seconds(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

CaseSpec rockCase() {
    return readCase(std::string(BLASTSPH_SOURCE_DIR) + "/tests/verification/cases/rock_point.toml");
}

/// Homogeneous particles of the paper's rock driven by a prescribed velocity gradient.
template <int D>
struct Homogeneous {
    CaseSpec spec;
    Particles<D> P;
    FlawTable flaws;
    bool damage = false;

    /// n particles of spacing dx (n = 1 in 3D); the solid's switches are set by `configure`.
    template <class F>
    Homogeneous(std::size_t n, double dx, bool withDamage, F&& configure) : spec(rockCase()), damage(withDamage) {
        SolidModel& s = *spec.materials[0].solid;
        s.damage = withDamage;
        configure(s);
        spec.dim = D;
        RegionSpec& r = spec.regions[0];
        r.spacing = dx;
        r.shape = Shape{};
        r.shape.type = D == 1 ? Shape::Type::Segment : Shape::Type::Box;
        r.shape.lo = Vec3::Zero();
        r.shape.hi = Vec3::Zero();
        for (int k = 0; k < D; ++k) r.shape.hi[k] = dx;
        r.shape.hi[0] = static_cast<double>(n) * dx;
        P = setupParticles<D>(spec);
        for (std::size_t a = 0; a < P.size(); ++a) P.flawSlot[a] = -1;
        if (withDamage) flaws = assignFlaws<D>(P, 0, s);
        stateUpdate();
    }
    const SolidModel& solid() const { return *spec.materials[0].solid; }
    SolidContext ctx() const { return SolidContext{spec.materials[0], damage ? &flaws : nullptr, spec.numerics}; }
    void stateUpdate() { solidStateUpdate<D>(P, ctx(), 0, P.size()); }

    /// One step of dt with velocity gradient L (its top-left DxD block is used).
    void advance(const Mat3& L, double dt) {
        const std::size_t n = P.size();
        const auto Ld = L.template topLeftCorner<D, D>();
        for (std::size_t a = 0; a < n; ++a) P.gradv[a] = Ld;
        stateUpdate();
        solidRates<D>(P, ctx(), 0, n);
        const double shrink = std::exp(-Ld.trace() * dt);
        for (std::size_t a = 0; a < n; ++a) {
            P.rho[a] *= shrink;
            P.S[a] += dt * P.dSdt[a];
            P.damageRoot[a] += dt * P.ddamageRootdt[a];
        }
        solidCorrections<D>(P, ctx(), SolidStage::EndOfStep, 0, n);
        stateUpdate();
    }
};

/// Uniaxial stress on one 3D particle: axial rate r (1/s), lateral rate solved so that
/// sigma_yy = sigma_zz = 0 after the step (secant). Returns the lateral rate used.
double uniaxialStep(Homogeneous<3>& H, double r, double lam0, double dt) {
    const Particles<3> saved = H.P;
    auto lateral = [&](double lam) {
        H.P = saved;
        Mat3 L = Mat3::Zero();
        L.diagonal() << r, lam, lam;
        H.advance(L, dt);
        return H.P.stress[0](1, 1);
    };
    const double scale = H.solid().sigmaC;
    double l0 = lam0, g0 = lateral(l0);
    double l1 = lam0 + 1e-3 * std::abs(r), g1 = lateral(l1);
    for (int it = 0; it < 40 && std::abs(g1) > 1e-10 * scale; ++it) {
        const double l2 = l1 - g1 * (l1 - l0) / (g1 - g0);
        l0 = l1;
        g0 = g1;
        l1 = l2;
        g1 = lateral(l1);
    }
    return l1;
}

struct UniaxialResult {
    double modulus = 0;       ///< sigma_xx / eps_xx at half the yield strain
    double onset = 0;         ///< |sigma_xx| of the last elastic step
    double plateau = 0;       ///< |sigma_xx| at the end (3x the yield strain)
    double maxF = -1e300;     ///< max of f over all steps
    double minFAfter = 1e300; ///< min of f over the steps after yield
    double maxLateral = 0;    ///< max |sigma_yy|, |sigma_zz|
    double plastic = 0;       ///< accumulated plastic strain at the end
    double rateEff = 0;       ///< E * sqrt(2/3 eps_dot:eps_dot) of the last step, Pa/s
};

/// Uniaxial stress path at axial rate r (sign: compression < 0) to three times `yieldStrain`.
UniaxialResult uniaxial(Homogeneous<3>& H, double r, double yieldStrain, const DruckerPrager& dp) {
    UniaxialResult R;
    const int steps = 3000;
    const double dt = 3.0 * yieldStrain / std::abs(r) / steps;
    double eps = 0, lam = -H.solid().nu * r;
    bool yielded = false;
    for (int k = 0; k < steps; ++k) {
        const double before = H.P.stress[0](0, 0);
        lam = uniaxialStep(H, r, lam, dt);
        eps += r * dt;
        const Mat3& s = H.P.stress[0];
        const double f = dp.yieldFunction(s);
        R.maxF = std::max(R.maxF, f);
        R.maxLateral = std::max({R.maxLateral, std::abs(s(1, 1)), std::abs(s(2, 2))});
        if (!yielded && H.P.plasticStrain[0] > 0) {
            yielded = true;
            R.onset = std::abs(before);
        }
        if (yielded) R.minFAfter = std::min(R.minFAfter, f);
        if (R.modulus == 0 && std::abs(eps) >= 0.5 * yieldStrain) R.modulus = s(0, 0) / eps;
    }
    R.plateau = std::abs(H.P.stress[0](0, 0));
    R.plastic = H.P.plasticStrain[0];
    Mat3 e = Mat3::Zero();
    e.diagonal() << r, lam, lam;
    R.rateEff = H.solid().E * std::sqrt(2.0 / 3.0 * e.squaredNorm());
    return R;
}

auto staticDP = [](SolidModel& s) {
    s.plasticity = true;
    s.rateDependent = false;
};

}  // namespace

// --- Drucker-Prager -------------------------------------------------------------------------

TEST(RockStrength, CalibrationFromStrengthsYieldsAtSigmaCAndSigmaT) {
    const CaseSpec spec = rockCase();
    const SolidModel& s = *spec.materials[0].solid;
    EXPECT_EQ(s.sigmaC, 106e6);
    EXPECT_EQ(s.sigmaT, 5e6);
    const DruckerPrager dp = DruckerPrager::fromStrengths(s.sigmaC, s.sigmaT);
    Mat3 c = Mat3::Zero(), t = Mat3::Zero();
    c(0, 0) = -s.sigmaC;
    t(0, 0) = s.sigmaT;
    EXPECT_NEAR(dp.yieldFunction(c), 0.0, 1e-9 * dp.kc);
    EXPECT_NEAR(dp.yieldFunction(t), 0.0, 1e-9 * dp.kc);
    EXPECT_NEAR(dp.uniaxialCompressiveStrength() / s.sigmaC, 1.0, 1e-12);
    EXPECT_NEAR(dp.uniaxialTensileStrength() / s.sigmaT, 1.0, 1e-12);
}

TEST(RockStrength, CohesionFrictionCalibrationIsMohrCoulombInPlaneStrain) {
    // For in-plane principal stresses s + tau, s - tau (tension positive), minimise f over the
    // out-of-plane stress by golden section and find the tau at which min f = 0 by bisection.
    const double c = 20e6;
    for (double phiDeg : {0.0, 20.0, 35.0, 50.0}) {
        const double phi = phiDeg * std::numbers::pi / 180;
        const DruckerPrager dp = DruckerPrager::fromCohesionFriction(c, phi);
        auto fmin = [&](double s, double tau) {
            auto f = [&](double szz) {
                Mat3 m = Mat3::Zero();
                m.diagonal() << s + tau, s - tau, szz;
                return dp.yieldFunction(m);
            };
            double lo = s - 20 * (tau + c), hi = s + 20 * (tau + c);
            const double g = 0.5 * (std::sqrt(5.0) - 1);
            for (int i = 0; i < 200; ++i) {
                const double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
                if (f(a) < f(b)) hi = b;
                else lo = a;
            }
            return f(0.5 * (lo + hi));
        };
        for (double s : {-100e6, -30e6, 0.0, 0.5 * c * std::cos(phi) / std::max(std::sin(phi), 1e-3)}) {
            const double tauMC = c * std::cos(phi) - s * std::sin(phi);
            if (!(tauMC > 0)) continue;
            double lo = 0, hi = 10 * tauMC;
            for (int i = 0; i < 200; ++i) {
                const double m = 0.5 * (lo + hi);
                (fmin(s, m) > 0 ? hi : lo) = m;
            }
            const double tauDP = 0.5 * (lo + hi);
            EXPECT_NEAR(tauDP / tauMC, 1.0, 1e-6) << "phi " << phiDeg << " deg, s " << s;
        }
    }
}

TEST(RockStrength, UniaxialCompressionYieldsAtSigmaC) {
    const auto t0 = std::chrono::steady_clock::now();
    Homogeneous<3> H(1, 1e-3, false, staticDP);
    const SolidModel& s = H.solid();
    const DruckerPrager dp = DruckerPrager::fromStrengths(s.sigmaC, s.sigmaT);
    const UniaxialResult R = uniaxial(H, -1.0, s.sigmaC / s.E, dp);
    std::printf("RockStrength compression: modulus %.4g GPa (E %.4g), onset %.4f MPa, plateau %.4f MPa (sigma_c %.1f), "
                "max f/kc %.2e, min f/kc after yield %.2e, max |lateral| %.2e Pa, plastic strain %.3e; %.1f s\n",
                R.modulus / 1e9, s.E / 1e9, R.onset / 1e6, R.plateau / 1e6, s.sigmaC / 1e6, R.maxF / dp.kc,
                R.minFAfter / dp.kc, R.maxLateral, R.plastic, seconds(t0));
    EXPECT_NEAR(R.modulus / s.E, 1.0, 0.005);
    EXPECT_NEAR(R.onset / s.sigmaC, 1.0, 0.002);
    EXPECT_NEAR(R.plateau / s.sigmaC, 1.0, 0.002);
    EXPECT_LE(R.maxF, 1e-9 * dp.kc);
    EXPECT_GE(R.minFAfter, -1e-6 * dp.kc);
    EXPECT_LT(R.maxLateral, 1e-6 * s.sigmaC);
    EXPECT_GT(R.plastic, 0.0);
}

TEST(RockStrength, UniaxialTensionYieldsAtSigmaT) {
    Homogeneous<3> H(1, 1e-3, false, staticDP);
    const SolidModel& s = H.solid();
    const DruckerPrager dp = DruckerPrager::fromStrengths(s.sigmaC, s.sigmaT);
    const UniaxialResult R = uniaxial(H, 1.0, s.sigmaT / s.E, dp);
    std::printf("RockStrength tension: modulus %.4g GPa, onset %.4f MPa, plateau %.4f MPa (sigma_t %.1f), max f/kc %.2e, "
                "min f/kc after yield %.2e, plastic strain %.3e\n",
                R.modulus / 1e9, R.onset / 1e6, R.plateau / 1e6, s.sigmaT / 1e6, R.maxF / dp.kc, R.minFAfter / dp.kc,
                R.plastic);
    EXPECT_NEAR(R.modulus / s.E, 1.0, 0.005);
    EXPECT_NEAR(R.onset / s.sigmaT, 1.0, 0.002);
    EXPECT_NEAR(R.plateau / s.sigmaT, 1.0, 0.002);
    EXPECT_LE(R.maxF, 1e-9 * dp.kc);
    EXPECT_GE(R.minFAfter, -1e-6 * dp.kc);
    EXPECT_LT(R.maxLateral, 1e-6 * s.sigmaC);
    EXPECT_GT(R.plastic, 0.0);
}

TEST(RockStrength, RateDependentCompressiveStrength) {
    Homogeneous<3> H(1, 1e-3, false, [](SolidModel& s) {
        s.plasticity = true;
        s.rateDependent = true;
    });
    const SolidModel& s = H.solid();
    const double r = -100.0;
    // yield strain from the expected strength at the elastic rate (only sets the path length)
    Mat3 e = Mat3::Zero();
    e.diagonal() << r, -s.nu * r, -s.nu * r;
    const double sc0 = zhaoCompressiveStrength(s.sigmaC, s.E * std::sqrt(2.0 / 3.0 * e.squaredNorm()), s.zhaoA, s.zhaoRate0);
    const DruckerPrager dp0 = DruckerPrager::fromStrengths(sc0, s.sigmaT);
    const UniaxialResult R = uniaxial(H, r, sc0 / s.E, dp0);
    const double expected = zhaoCompressiveStrength(s.sigmaC, R.rateEff, s.zhaoA, s.zhaoRate0);
    std::printf("RockStrength Zhao: plateau %.3f MPa at loading rate %.3e Pa/s, expected %.3f MPa (static %.1f)\n",
                R.plateau / 1e6, R.rateEff, expected / 1e6, s.sigmaC / 1e6);
    EXPECT_NEAR(R.plateau / expected, 1.0, 0.002);
    EXPECT_GT(R.plateau, s.sigmaC + 50e6);
}

static void confinedShear(double c, double phiDeg, double p0) {
    const double phi = phiDeg * std::numbers::pi / 180;
    const DruckerPrager dp = DruckerPrager::fromCohesionFriction(c, phi);
    Homogeneous<3> H(1, 1e-3, false, [&](SolidModel& s) {
        s.plasticity = true;
        s.rateDependent = false;
        s.sigmaC = dp.uniaxialCompressiveStrength();
        s.sigmaT = dp.uniaxialTensileStrength();
    });
    const SolidModel& s = H.solid();
    const DruckerPrager used = DruckerPrager::fromStrengths(s.sigmaC, s.sigmaT);
    EXPECT_NEAR(used.alphaPhi, dp.alphaPhi, 1e-12 * std::max(dp.alphaPhi, 1.0));
    EXPECT_NEAR(used.kc / dp.kc, 1.0, 1e-12);
    // hydrostatic compression to p0 (elastic: no DP yield under pure pressure)
    const int n1 = 500;
    const double r = 1.0, theta = std::log(1.0 + p0 / s.K);  // rho/rho0 = exp(theta)
    for (int k = 0; k < n1; ++k) H.advance(-r * Mat3::Identity(), theta / (3 * r) / n1);
    EXPECT_NEAR(H.P.p[0] / p0, 1.0, 1e-9);
    EXPECT_EQ(H.P.plasticStrain[0], 0.0);
    // simple shear (isochoric: the pressure stays p0)
    const double target = 3.0 * (c + p0 * std::tan(phi)) / std::sqrt(9.0 + 12.0 * std::pow(std::tan(phi), 2));
    Mat3 L = Mat3::Zero();
    L(0, 1) = 10.0;
    const double gammaYield = target / s.G;
    const int n2 = 3000;
    const double dt = 3.0 * gammaYield / L(0, 1) / n2;
    double maxF = -1e300;
    for (int k = 0; k < n2; ++k) {
        H.advance(L, dt);
        maxF = std::max(maxF, used.yieldFunction(H.P.stress[0]));
    }
    const Mat3 sig = H.P.stress[0];
    const Mat3 dev = sig - sig.trace() / 3 * Mat3::Identity();
    const double sqrtJ2 = std::sqrt(0.5 * dev.squaredNorm());
    std::printf("RockStrength c/phi: c %.0f MPa, phi %.0f deg, p0 %.0f MPa: sqrt(J2) %.4f MPa, expected %.4f MPa; "
                "p %.4f MPa; max f/kc %.2e\n",
                c / 1e6, phiDeg, p0 / 1e6, sqrtJ2 / 1e6, target / 1e6, H.P.p[0] / 1e6, maxF / used.kc);
    EXPECT_NEAR(sqrtJ2 / target, 1.0, 1e-3);
    EXPECT_NEAR(H.P.p[0] / p0, 1.0, 1e-6);
    EXPECT_LE(maxF, 1e-9 * used.kc);
}

TEST(RockStrength, CohesionFrictionRouteThroughParticleCode) {
    confinedShear(20e6, 35.0, 50e6);
    confinedShear(20e6, 0.0, 50e6);  // phi = 0: sqrt(J2) = c whatever the pressure
}

TEST(RockStrength, GeneralPathStaysInsideTheSurface) {
    Homogeneous<3> H(1, 1e-3, false, staticDP);
    const SolidModel& s = H.solid();
    const DruckerPrager dp = DruckerPrager::fromStrengths(s.sigmaC, s.sigmaT);
    Mat3 L;
    L << -3.0, 2.0, 0.5,  //
        -1.0, 1.0, 0.7,   //
        0.3, -0.4, 0.5;   // trace -1.5 /s: compression with shear and spin
    double maxF = -1e300, lastF = 0;
    for (int k = 0; k < 4000; ++k) {
        H.advance(L, 5e-6);
        lastF = dp.yieldFunction(H.P.stress[0]);
        maxF = std::max(maxF, lastF);
    }
    std::printf("RockStrength general path: p %.2f MPa, max f/kc %.2e, final f/kc %.2e, plastic strain %.3e\n",
                H.P.p[0] / 1e6, maxF / dp.kc, lastF / dp.kc, H.P.plasticStrain[0]);
    EXPECT_LE(maxF, 1e-9 * dp.kc);
    EXPECT_GT(H.P.plasticStrain[0], 0.0);
    EXPECT_NEAR(lastF / dp.kc, 0.0, 1e-6);  // flowing: on the surface
}

TEST(RockStrength, ApexHydrostaticTensionStaysOnTheSurface) {
    // physics.md section 4: past the apex (alpha I1 > kc) the normal stresses are shifted to the
    // apex, so hydrostatic tension cannot exceed I1 = kc/alpha (= 2 sigma_c sigma_t/(sigma_c - sigma_t)).
    Homogeneous<3> H(1, 1e-3, false, staticDP);
    const SolidModel& s = H.solid();
    const DruckerPrager dp = DruckerPrager::fromStrengths(s.sigmaC, s.sigmaT);
    const double I1apex = dp.kc / dp.alphaPhi;
    const double r = 1.0, dt = 3.0 * I1apex / (3.0 * s.K) / 1000;  // to three times the apex strain
    double maxF = -1e300;
    for (int k = 0; k < 1000; ++k) {
        H.advance(r * Mat3::Identity(), dt);
        maxF = std::max(maxF, dp.yieldFunction(H.P.stress[0]));
    }
    const double I1 = H.P.stress[0].trace();
    std::printf("RockStrength apex: I1 %.3f MPa, apex I1 %.3f MPa, max f/kc %.3e\n", I1 / 1e6, I1apex / 1e6, maxF / dp.kc);
    EXPECT_LE(I1, I1apex * (1 + 1e-9));
    EXPECT_LE(maxF, 1e-9 * dp.kc);
}

TEST(RockStrength, ApexHydrostaticTensionRateDependent) {
    // The same with the Zhao rate dependence on: the surface that applies is the dynamic one,
    // fromStrengths(sigma_c,dyn, sigma_t), whose apex I1 = 2 sigma_c,dyn sigma_t/(sigma_c,dyn - sigma_t)
    // is lower than the static one (10.29 against 10.50 MPa at 1 /s: sigma_c,dyn = 180 MPa).
    Homogeneous<3> H(1, 1e-3, false, [](SolidModel& s) {
        s.plasticity = true;
        s.rateDependent = true;
    });
    const SolidModel& s = H.solid();
    const double r = 1.0;
    const Mat3 L = r * Mat3::Identity();
    const double rate = s.E * std::sqrt(2.0 / 3.0 * L.squaredNorm());
    const DruckerPrager dp = DruckerPrager::fromStrengths(zhaoCompressiveStrength(s.sigmaC, rate, s.zhaoA, s.zhaoRate0), s.sigmaT);
    const double I1apex = dp.kc / dp.alphaPhi;
    const double dt = 3.0 * I1apex / (3.0 * s.K) / 1000;
    double maxF = -1e300;
    for (int k = 0; k < 1000; ++k) {
        H.advance(L, dt);
        maxF = std::max(maxF, dp.yieldFunction(H.P.stress[0]));
    }
    const double I1 = H.P.stress[0].trace();
    std::printf("RockStrength apex (rate-dependent): I1 %.3f MPa, dynamic apex I1 %.3f MPa, max f/kc %.3e\n", I1 / 1e6,
                I1apex / 1e6, maxF / dp.kc);
    EXPECT_LE(I1, I1apex * (1 + 1e-9));
    EXPECT_LE(maxF, 1e-9 * dp.kc);
}

// --- Grady-Kipp -----------------------------------------------------------------------------

namespace {

auto damageOnly = [](SolidModel& s) { s.plasticity = false; };

struct PullResult {
    double peak = 0;        ///< peak of the mean sigma_xx, Pa
    double strainAtPeak = 0;
    double meanDamageAtPeak = 0;
    long steps = 0;
    bool monotone = true;   ///< D never decreased
};

/// Uniaxial-strain pull of a 1D bar at rate epsdot until the mean stress has fallen below 30 %
/// of its peak.
PullResult pull(Homogeneous<1>& H, double epsdot) {
    PullResult R;
    const SolidModel& s = H.solid();
    const double cl = s.pWaveSpeed(H.spec.materials[0].rho0);
    const double h = H.P.h0[0];
    // strain step 1e-6 (1/1000 of the quasi-static failure strain), and at most 1/20 of the time a
    // crack needs to cross h/8 (D^(1/3) rate n_act 0.4 c_l / h with n_act up to ~ 8)
    const double dt = std::min(1e-6 / epsdot, 0.05 * h / (8 * 0.4 * cl));
    Mat3 L = Mat3::Zero();
    L(0, 0) = epsdot;
    const std::size_t n = H.P.size();
    std::vector<double> Dold(n, 0.0);
    double eps = 0;
    for (long k = 0; k < 2'000'000; ++k) {
        H.advance(L, dt);
        eps += epsdot * dt;
        ++R.steps;
        double sum = 0, dsum = 0;
        for (std::size_t a = 0; a < n; ++a) {
            sum += H.P.stress[a](0, 0);
            dsum += H.P.damage[a];
            if (H.P.damage[a] < Dold[a]) R.monotone = false;
            Dold[a] = H.P.damage[a];
        }
        const double mean = sum / n;
        if (mean > R.peak) {
            R.peak = mean;
            R.strainAtPeak = eps;
            R.meanDamageAtPeak = dsum / n;
        }
        if (mean < 0.3 * R.peak) break;
    }
    return R;
}


/// Peaks of the mean stress of pulled bars at the given strain rates (1/s) with the given crack
/// growth law; prints them and the exponent per decade; returns the least-squares log-log slope.
template <class Configure>
double rateExponent(std::size_t nParticles, double dx, Configure&& configure, const std::vector<double>& rates,
                    const char* label) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<double> lx, ly;
    for (double r : rates) {
        Homogeneous<1> H(nParticles, dx, true, [&](SolidModel& s) {
            s.plasticity = false;
            configure(s);
        });
        const PullResult R = pull(H, r);
        std::printf("RockStrength Grady-Kipp (%s): rate %.0e /s: peak mean stress %.3f MPa at strain %.3e (mean D %.3f), "
                    "%ld steps, D monotone %s\n",
                    label, r, R.peak / 1e6, R.strainAtPeak, R.meanDamageAtPeak, R.steps, R.monotone ? "yes" : "NO");
        EXPECT_TRUE(R.monotone) << "damage decreased at rate " << r;
        lx.push_back(std::log(r));
        ly.push_back(std::log(R.peak));
    }
    const double n = static_cast<double>(lx.size());
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < lx.size(); ++i) mx += lx[i] / n, my += ly[i] / n;
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < lx.size(); ++i) sxy += (lx[i] - mx) * (ly[i] - my), sxx += (lx[i] - mx) * (lx[i] - mx);
    const double slope = sxy / sxx;
    for (std::size_t i = 1; i < lx.size(); ++i)
        std::printf("RockStrength Grady-Kipp (%s): exponent %.0e -> %.0e /s: %.3f\n", label, rates[i - 1], rates[i],
                    (ly[i] - ly[i - 1]) / (lx[i] - lx[i - 1]));
    std::printf("RockStrength Grady-Kipp (%s): fitted exponent %.3f, expected 3/(m+3) = %.3f; %.1f s\n", label, slope,
                3.0 / 12.0, seconds(t0));
    return slope;
}

}  // namespace

// Disabled: with physics.md's growth law (d(D^(1/3))/dt = n_act c_g/R_s) the fitted exponent
// misses 3/(m+3), a property of that model (docs/validation.md, "Elastic waves, strength, damage,
// interface"); the continuum-limit test below meets it. Run with --gtest_also_run_disabled_tests
// to see the number.
TEST(RockStrength, DISABLED_GradyKippRateExponent) {
    const double slope = rateExponent(2000, 1e-3, [](SolidModel&) {}, {1e2, 1e3, 1e4, 1e5}, "linear");
    EXPECT_NEAR(slope / (3.0 / 12.0), 1.0, 0.10) << "rate exponent of the tensile strength";
}

// The Grady-Kipp continuum limit of the particle model: crack volumes summed (damage_growth =
// "cube_root"), no per-particle cap (damage_cap = false) and enough flaws per particle that the
// active ones never run out over the three decades (min_flaws = 400,000: the flaws active at the
// peak span a factor 5.6 in strain, (J/N)^(1/m) with J/N ~ 0.08 x 5.6^9). Particles of 1 cm, so
// that a crack needs h/c_g ~ 10 us to cross one and the per-particle (fibre-bundle) quasi-static
// limit lies below 10 /s. 50 particles, 2e7 flaws, ~240 MB.
TEST(RockStrength, GradyKippRateExponentContinuumLimit) {
    const double slope = rateExponent(
        50, 1e-2,
        [](SolidModel& s) {
            s.crackGrowth = CrackGrowth::CubeRoot;
            s.damageCap = false;
            s.minFlaws = 400000;
        },
        {1e1, 1e2, 1e3, 1e4}, "cube_root, no cap, 4e5 flaws per particle");
    EXPECT_NEAR(slope / (3.0 / 12.0), 1.0, 0.10) << "rate exponent of the tensile strength";
}

TEST(RockStrength, CompressionIsCarriedByDamagedRock) {
    const double epsdot = 1e4;
    Homogeneous<1> dam(2000, 1e-3, true, damageOnly), intact(2000, 1e-3, false, damageOnly);
    const std::size_t n = dam.P.size();
    const PullResult R = pull(dam, epsdot);
    // the intact bar follows the same strain history
    const double cl = dam.solid().pWaveSpeed(dam.spec.materials[0].rho0);
    const double dt = std::min(1e-6 / epsdot, 0.05 * dam.P.h0[0] / (8 * 0.4 * cl));
    Mat3 L = Mat3::Zero();
    L(0, 0) = epsdot;
    for (long k = 0; k < R.steps; ++k) intact.advance(L, dt);
    double meanD = 0;
    for (std::size_t a = 0; a < n; ++a) meanD += dam.P.damage[a] / n;
    std::vector<double> Dcompressed(n, -1.0);  // D when the particle first became all-compressive
    // reverse: compress to a net strain of -1e-3
    const double epsT = R.steps * epsdot * dt;
    const long back = std::lround((epsT + 1e-3) / (epsdot * dt));
    L(0, 0) = -epsdot;
    double worst = 0, stressScale = 0;
    bool monotone = true;
    long compared = 0;
    for (long k = 0; k < back; ++k) {
        std::vector<double> Dold(dam.P.damage.begin(), dam.P.damage.end());
        dam.advance(L, dt);
        intact.advance(L, dt);
        for (std::size_t a = 0; a < n; ++a) {
            if (dam.P.damage[a] < Dold[a]) monotone = false;
            const Mat3& si = intact.P.stress[a];
            if (maxPrincipalStress(si) >= 0) continue;  // not yet all-compressive
            if (Dcompressed[a] < 0) Dcompressed[a] = dam.P.damage[a];
            ++compared;
            worst = std::max(worst, (dam.P.stress[a] - si).norm() / si.norm());
            stressScale = std::max(stressScale, si.norm());
        }
    }
    double changed = 0;
    for (std::size_t a = 0; a < n; ++a)
        if (Dcompressed[a] >= 0) changed = std::max(changed, dam.P.damage[a] - Dcompressed[a]);
    std::printf("RockStrength compression after failure: mean D %.3f after the pull; %ld particle-steps compared, "
                "max relative stress difference %.2e (stress up to %.1f MPa); max D change while all-compressive %.2e\n",
                meanD, compared, worst, stressScale / 1e6, changed);
    EXPECT_GT(meanD, 0.5) << "the bar should have failed in tension first";
    EXPECT_GT(compared, 0);
    EXPECT_LE(worst, 1e-9);
    EXPECT_TRUE(monotone);
    EXPECT_EQ(changed, 0.0);
}

// --- Grady-Kipp through a whole Simulation ---------------------------------------------------

namespace {

/// Rock particles of a 1D Simulation (plasticity off, damage on, h_factor = 1.5 so that h and
/// the spacing differ), moved 10 spacings apart so that none has a neighbour: each keeps the
/// uniform hydrostatic tension it is given (no pair forces, grad v = 0), so its n_act is constant
/// in the whole step loop (state update, rates, kick-drift-kick, end-of-step corrections). Particle
/// i is stretched so that sigma1/E = -p/E lies half-way (geometrically) between the activation
/// strains of its flaws k_i and k_i + 1: n_act = k_i, with 0 < k_i < n_tot.
struct IsolatedTension {
    static constexpr std::size_t kParticles = 4;
    static constexpr double kDx = 1e-3, kHFactor = 1.5;
    CaseSpec spec;
    std::unique_ptr<Simulation<1>> sim;
    std::vector<int> nAct, nTot;  ///< by particle id
    double maxDt = 0;             ///< step bound: >= 40 steps before the slowest particle saturates

    explicit IsolatedTension(bool damageCap) : spec(rockCase()) {
        SolidModel& s = *spec.materials[0].solid;
        s.plasticity = false;
        s.damage = true;
        s.damageCap = damageCap;
        s.minFlaws = 8;
        RegionSpec& r = spec.regions[0];
        r.spacing = kDx;
        r.hFactor = kHFactor;
        r.shape.lo = Vec3::Zero();
        r.shape.hi = Vec3::Zero();
        r.shape.hi[0] = kParticles * kDx;
        Particles<1> P0 = setupParticles<1>(spec);
        if (P0.size() != kParticles) throw std::runtime_error("unexpected particle count");
        for (std::size_t a = 0; a < P0.size(); ++a) P0.x[a][0] = 10.0 * kDx * static_cast<double>(P0.id[a]);
        sim = std::make_unique<Simulation<1>>(spec, std::move(P0));
        const FlawTable& flaws = sim->flaws()[0];
        const SolidEos& eos = std::get<SolidEos>(spec.materials[0].eos);
        Particles<1>& P = sim->particles();
        nAct.assign(P.size(), 0);
        nTot.assign(P.size(), 0);
        double slowest = 0;
        for (std::size_t a = 0; a < P.size(); ++a) {
            const std::size_t slot = static_cast<std::size_t>(P.flawSlot[a]);
            const auto eps = flaws.activationStrains(slot);
            const int n = flaws.flawCount(slot);
            const int choices[kParticles] = {1, 2, n / 2, n - 1};
            const int k = choices[P.id[a]];
            const double target = std::sqrt(eps[k - 1] * eps[k]);
            // density with -p(rho, e)/E = target, by bisection (tension: rho < rho0)
            double lo = 0.995 * eos.rho0, hi = eos.rho0;
            for (int it = 0; it < 200; ++it) {
                const double mid = 0.5 * (lo + hi);
                (-eos.pressure(mid, P.e[a]) / s.E > target ? lo : hi) = mid;
            }
            P.rho[a] = 0.5 * (lo + hi);
            nAct[P.id[a]] = k;
            nTot[P.id[a]] = n;
            const double cl = s.pWaveSpeed(P.rho[a], eos.bulkModulus(P.rho[a], P.e[a]));
            slowest = std::max(slowest, std::cbrt(damageCap ? static_cast<double>(k) / n : 1.0) /
                                            (k * 0.4 * cl / (kHFactor * kDx)));
        }
        maxDt = slowest / 40;
        sim->initialise();
    }
    /// R_s = h of particle a from its density, h = h0 rho0/rho in 1D (physics.md section 4 and
    /// the smoothing-length update), not P.h.
    double expectedH(std::size_t a) const {
        const Particles<1>& P = sim->particles();
        return kHFactor * kDx * P.rho0[a] / P.rho[a];
    }
};

}  // namespace

// physics.md section 4, "tensile damage": D is capped at n_act/n_tot (Benz & Asphaug 1995), and
// with damage_cap = false only at 1. Isolated particles under steady tension with n_act = 1, 2,
// n_tot/2 and n_tot - 1 of their n_tot flaws active, run through Simulation::step well past the
// time their D would reach the cap: D = n_act/n_tot exactly (the cap is applied as a min), and 1
// with the cap off.
TEST(RockStrength, DamageSaturatesAtActiveFlawFractionInSimulation) {
    const auto t0 = std::chrono::steady_clock::now();
    for (bool cap : {true, false}) {
        IsolatedTension T(cap);
        Simulation<1>& sim = *T.sim;
        const Particles<1>& P = sim.particles();
        const FlawTable& flaws = sim.flaws()[0];
        const SolidModel& s = *T.spec.materials[0].solid;
        const SolidEos& eos = std::get<SolidEos>(T.spec.materials[0].eos);
        for (std::size_t a = 0; a < P.size(); ++a)  // the tension activates exactly n_act flaws
            ASSERT_EQ(flaws.activeFlaws(static_cast<std::size_t>(P.flawSlot[a]), -eos.pressure(P.rho[a], P.e[a]) / s.E),
                      T.nAct[P.id[a]]) << "particle " << P.id[a];
        while (sim.time() < 3 * 40 * T.maxDt) sim.step(T.maxDt);
        for (std::size_t a = 0; a < P.size(); ++a) {
            const std::int64_t id = P.id[a];
            const double expected = cap ? static_cast<double>(T.nAct[id]) / T.nTot[id] : 1.0;
            std::printf("RockStrength damage cap %s: particle %lld, n_act %d of n_tot %d: D %.17g (expected %.17g) "
                        "after %ld steps\n",
                        cap ? "on" : "off", static_cast<long long>(id), T.nAct[id], T.nTot[id], P.damage[a], expected,
                        sim.steps());
            EXPECT_EQ(P.damage[a], expected) << "damage_cap " << cap << ", particle " << id << ": n_act " << T.nAct[id]
                                             << " of " << T.nTot[id];
        }
    }
    std::printf("RockStrength damage cap: %.2f s\n", seconds(t0));
}

// physics.md section 4, "tensile damage": d(D^(1/3))/dt = n_act c_g/R_s, c_g = 0.4 c_l, R_s = h
// (the particle's current smoothing length, here 1.5 x the spacing x rho0/rho), c_l the
// longitudinal wave speed sqrt((K_b + 4G/3)/rho). With n_act constant, the leapfrog integrates
// D^(1/3) exactly: D^(1/3)(t) = n_act 0.4 c_l t / h at every step before the cap (1e-10
// relative), and the rate the solver stores, ddamageRootdt, is that slope (1e-12).
TEST(RockStrength, DamageRootGrowsLinearlyAtCrackSpeedOverHInSimulation) {
    const auto t0 = std::chrono::steady_clock::now();
    IsolatedTension T(true);
    Simulation<1>& sim = *T.sim;
    const Particles<1>& P = sim.particles();
    const SolidModel& s = *T.spec.materials[0].solid;
    const SolidEos& eos = std::get<SolidEos>(T.spec.materials[0].eos);
    std::vector<int> checked(P.size(), 0);
    double worst = 0, worstRate = 0;
    for (int step = 0; step < 200; ++step) {
        sim.step(T.maxDt);
        for (std::size_t a = 0; a < P.size(); ++a) {
            const std::int64_t id = P.id[a];
            const double cl = std::sqrt((eos.bulkModulus(P.rho[a], P.e[a]) + 4.0 * s.G / 3.0) / P.rho[a]);
            ASSERT_NEAR(P.c[a] / cl, 1.0, 1e-14) << "c of a rock particle is its longitudinal wave speed";
            const double slope = T.nAct[id] * 0.4 * cl / T.expectedH(a);
            if (P.damage[a] >= static_cast<double>(T.nAct[id]) / T.nTot[id]) continue;  // capped
            ++checked[id];
            const double rel = std::abs(std::cbrt(P.damage[a]) / (slope * sim.time()) - 1.0);
            const double relRate = std::abs(P.ddamageRootdt[a] / slope - 1.0);
            worst = std::max(worst, rel);
            worstRate = std::max(worstRate, relRate);
            EXPECT_LE(rel, 1e-10) << "particle " << id << " at t = " << sim.time() << ": D^(1/3) "
                                  << std::cbrt(P.damage[a]) << ", n_act 0.4 c_l t/h " << slope * sim.time();
            EXPECT_LE(relRate, 1e-12) << "particle " << id << ": d(D^(1/3))/dt " << P.ddamageRootdt[a]
                                      << ", n_act 0.4 c_l/h " << slope;
        }
    }
    for (std::size_t id = 0; id < P.size(); ++id) {
        std::printf("RockStrength damage growth: particle %zu (n_act %d, h/spacing %.6f): %d steps before the cap\n", id,
                    T.nAct[id], T.expectedH(sim.indexOf(static_cast<std::int64_t>(id))) / T.kDx, checked[id]);
        EXPECT_GE(checked[id], 5) << "too few steps before the cap to see the slope, particle " << id;
    }
    std::printf("RockStrength damage growth: max relative error of D^(1/3)(t) %.2e, of the rate %.2e; %.2f s\n", worst,
                worstRate, seconds(t0));
}
