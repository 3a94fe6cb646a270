// The Morris-Monaghan viscosity switch (Eq. 24; physics.md section 1): alpha is clamped to
// [alpha*, alpha_max] wherever it is used, including the predicted full-step value at which the
// leapfrog evaluates the next rates (sim/Simulation.cpp kickDrift).
// A 1D ideal-gas column under uniform strong compression (v = -k (x - 1/2), k far above the
// switch's decay rate l c / h) drives dalpha/dt > 0 everywhere inside. With alpha starting at
// alpha_max = 1, the clamped switch keeps alpha = 1 exactly, so the rates after one step must be
// those of a constant alpha = 1 (switch off), bit for bit, away from the free ends.
// Also here: Monaghan's Pi_ab (Eqs. 22-23, beta = 2 alpha; sim/PairTerms.hpp) against the formula
// of physics.md, the gas pair loop's dv/dt with it, and the leapfrog's XSPH drift (physics.md
// section 1, sim/Simulation.cpp kickDrift), each computed independently here.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <string>

#include "GasColumn.hpp"
#include "PaperRock.hpp"
#include "io/CaseSpec.hpp"
#include "sim/PairTerms.hpp"
#include "sim/Setup.hpp"
#include "sim/Simulation.hpp"

using namespace blastsph;

namespace {

CaseSpec compressedColumn(bool viscositySwitch) {
    return test::gasColumn("viscosity_switch", std::string("viscosity_switch = ") + (viscositySwitch ? "true" : "false") +
                                                   "\nalpha_initial = 1.0\nalpha_max = 1.0\n");
}

Particles<1> compressing(const CaseSpec& spec) {
    Particles<1> P = setupParticles<1>(spec);
    for (std::size_t a = 0; a < P.size(); ++a) P.v[a][0] = -50.0 * (P.x[a][0] - 0.5);  // -div v = 50 /s
    return P;
}

}  // namespace

TEST(ViscositySwitch, PredictedAlphaIsClampedToAlphaMax) {
    const CaseSpec specOn = compressedColumn(true), specOff = compressedColumn(false);
    Simulation<1> on(specOn, compressing(specOn)), off(specOff, compressing(specOff));
    on.initialise();
    off.initialise();
    const auto& A = on.particles();
    const auto& B = off.particles();
    // the switch is driven up inside: dalpha/dt > 0 (decay rate l c / h ~ 16 /s < 50 /s)
    std::size_t driven = 0, compared = 0;
    for (std::size_t a = 0; a < A.size(); ++a)
        if (A.x[a][0] > 0.1 && A.x[a][0] < 0.9) driven += A.dalphadt[a] > 0;
    ASSERT_GT(driven, 70u) << "the test's compression does not drive the switch";
    on.step(1.0);
    off.step(1.0);
    ASSERT_EQ(on.time(), off.time());
    for (std::size_t a = 0; a < A.size(); ++a) {
        EXPECT_GE(A.alpha[a], 0.1);
        EXPECT_LE(A.alpha[a], 1.0);
        if (A.x[a][0] < 0.1 || A.x[a][0] > 0.9) continue;  // the free ends expand: alpha decays there
        ++compared;
        EXPECT_EQ(A.alpha[a], 1.0) << "particle " << a;
        EXPECT_EQ(A.dvdt[a][0], B.dvdt[a][0]) << "particle " << a << " at x = " << A.x[a][0]
                                              << ": rates evaluated with alpha above alpha_max";
        EXPECT_EQ(A.dedt[a], B.dedt[a]) << "particle " << a;
    }
    EXPECT_GT(compared, 70u);
}

namespace {

/// physics.md's Pi_ab: (-alpha_ab cbar_ab mu_ab + 2 alpha_ab mu_ab^2)/rhobar_ab when v_ab . x_ab < 0, else 0,
/// mu_ab = h_ab v_ab . x_ab / (r_ab^2 + 0.01 h_ab^2), alpha_ab, cbar_ab, rhobar_ab, h_ab the pair means.
double piByHand(double vx, double r, double ha, double hb, double alphaa, double alphab, double ca, double cb,
                double rhoa, double rhob) {
    if (vx >= 0) return 0.0;
    const double h = (ha + hb) / 2, alpha = (alphaa + alphab) / 2, c = (ca + cb) / 2, rho = (rhoa + rhob) / 2;
    const double eta2 = 0.01 * h * h;
    const double mu = h * vx / (r * r + eta2);
    return (-alpha * c * mu + 2.0 * alpha * mu * mu) / rho;
}

/// Eq. 18 in 1D, written out: W = (1/h)(2/3 - s^2 + s^3/2) for s < 1, (1/h)(2 - s)^3/6 for s < 2.
double kernel1D(double r, double h) {
    const double s = r / h;
    if (s < 1) return (2.0 / 3.0 - s * s + 0.5 * s * s * s) / h;
    if (s < 2) return (2 - s) * (2 - s) * (2 - s) / (6 * h);
    return 0.0;
}
/// its dW/dr: (1/h^2)(-2 s + 3 s^2/2), (1/h^2)(-(2 - s)^2/2)
double kernelDerivative1D(double r, double h) {
    const double s = r / h;
    if (s < 1) return (-2 * s + 1.5 * s * s) / (h * h);
    if (s < 2) return -0.5 * (2 - s) * (2 - s) / (h * h);
    return 0.0;
}

/// The gas column with a non-uniform velocity v = 0.3 sin(20 pi x) m/s and density 1 + 0.2 sin(2 pi x / 0.3)
/// (the masses, smoothing lengths h0 and specific energies of the uniform column): every pair has its
/// own h_ab, rhobar_ab and v_ab, approaching and receding pairs both, with mu_ab ~ c / 4 at the steepest
/// compression, so that both terms of Pi matter.
Particles<1> wavy(const CaseSpec& spec) {
    Particles<1> P = setupParticles<1>(spec);
    for (std::size_t a = 0; a < P.size(); ++a) {
        const double x = P.x[a][0];
        P.v[a][0] = 0.3 * std::sin(20 * std::numbers::pi * x);
        P.rho[a] = 1.0 + 0.2 * std::sin(2 * std::numbers::pi * x / 0.3);
    }
    return P;
}

}  // namespace

TEST(Viscosity, MonaghanPiIsEq22WithBetaTwiceAlpha) {
    const double betaOverAlpha = NumericsSpec{}.betaOverAlpha;
    EXPECT_EQ(betaOverAlpha, 2.0) << "physics.md: beta = 2 alpha by default";
    struct Pair {
        double xa, xb, va, vb;  // along the line of centres (1D; Pi depends on v_ab . x_ab and r only)
        double ha, hb, alphaa, alphab, ca, cb, rhoa, rhob;
    };
    // approaching pairs: mu of the order of c (both terms of Pi count), a close pair (r = 0.02 h:
    // the 0.01 h^2 term dominates the denominator), unequal h, alpha, c, rho; then receding pairs
    const Pair pairs[] = {
        {0.0, 1e-3, 100.0, -50.0, 1.2e-3, 1.2e-3, 1.0, 1.0, 1000.0, 1000.0, 2600.0, 2600.0},
        {0.0, -8e-4, -300.0, 400.0, 1.0e-3, 1.4e-3, 0.3, 1.7, 4000.0, 2500.0, 1310.0, 2700.0},
        {0.0, 2.4e-5, 20.0, -10.0, 1.2e-3, 1.2e-3, 2.0, 1.5, 500.0, 800.0, 100.0, 300.0},
        {5e-3, 4e-3, -2000.0, 1500.0, 2e-3, 3e-3, 0.1, 0.1, 5000.0, 7000.0, 2228.0, 1630.0},
        {0.0, 1e-3, -100.0, 50.0, 1.2e-3, 1.2e-3, 1.0, 1.0, 1000.0, 1000.0, 2600.0, 2600.0},
        {0.0, -8e-4, 300.0, -400.0, 1.0e-3, 1.4e-3, 0.3, 1.7, 4000.0, 2500.0, 1310.0, 2700.0},
    };
    int approaching = 0;
    for (const Pair& q : pairs) {
        const double xab = q.xa - q.xb, vab = q.va - q.vb, r = std::abs(xab), vx = vab * xab;
        const double expected = piByHand(vx, r, q.ha, q.hb, q.alphaa, q.alphab, q.ca, q.cb, q.rhoa, q.rhob);
        const double got = monaghanPi(vx, r, 0.5 * (q.ha + q.hb), 0.5 * (q.alphaa + q.alphab), 0.5 * (q.ca + q.cb),
                                      2.0 / (q.rhoa + q.rhob), betaOverAlpha);
        if (vx < 0) {
            ++approaching;
            ASSERT_GT(expected, 0.0);
            EXPECT_NEAR(got, expected, 1e-14 * expected) << "approaching pair at r = " << r << ", v_ab = " << vab;
        } else {
            EXPECT_EQ(got, 0.0) << "receding pair at r = " << r << ", v_ab = " << vab;
        }
    }
    EXPECT_EQ(approaching, 4);
    EXPECT_EQ(monaghanPi(0.0, 1e-3, 1.2e-3, 1.0, 1000.0, 1.0 / 2600, betaOverAlpha), 0.0) << "v_ab . x_ab = 0";
}

// The gas pair loop's acceleration on the wavy column: dv_a/dt = sum_b m_b (-p_a/rho_a^2 - p_b/rho_b^2
// - Pi_ab) grad_a W_ab (Eq. 20 with Pi of Eqs. 22-23), evaluated here from the state after initialise.
TEST(Viscosity, GasAccelerationIncludesMonaghanPi) {
    const CaseSpec spec = test::gasColumn("viscosity_pairs", "");
    Simulation<1> sim(spec, wavy(spec));
    sim.initialise();
    const auto& P = sim.particles();
    int withPi = 0;
    for (std::size_t a = 0; a < P.size(); ++a) {
        double acc = 0, scale = 0, viscous = 0;
        for (std::size_t b = 0; b < P.size(); ++b) {
            const double xab = P.x[a][0] - P.x[b][0], r = std::abs(xab), hab = 0.5 * (P.h[a] + P.h[b]);
            if (b == a || r >= 2 * hab) continue;
            const double vx = (P.v[a][0] - P.v[b][0]) * xab;
            const double Pi = piByHand(vx, r, P.h[a], P.h[b], P.alpha[a], P.alpha[b], P.c[a], P.c[b], P.rho[a], P.rho[b]);
            const double gradW = xab / r * kernelDerivative1D(r, hab);
            const double pressure = -P.p[a] / (P.rho[a] * P.rho[a]) - P.p[b] / (P.rho[b] * P.rho[b]);
            acc += P.mass[b] * (pressure - Pi) * gradW;
            viscous += P.mass[b] * Pi * gradW;
            scale += P.mass[b] * (std::abs(pressure) + Pi) * std::abs(gradW);
        }
        withPi += std::abs(viscous) > 0.05 * std::abs(acc);
        EXPECT_NEAR(P.dvdt[a][0], acc, 1e-12 * scale) << "particle " << P.id[a] << " at x = " << P.x[a][0];
    }
    EXPECT_GT(withPi, 20) << "the viscosity must matter in this test";
}

namespace {

/// The wavy gas column with, when `withRock`, a rock block beyond its right end (x in [1.005, 1.1] m):
/// a case with solids, whose pair sums take the two-pass loops of PairForces.cpp instead of the
/// gas-only loop of GasPairForces.cpp.
CaseSpec gasColumnBesideRock(const std::string& name, bool withRock) {
    if (!withRock) return test::gasColumn(name, "");
    return test::gasColumn(name, R"(
)" + std::string(blastsph::test::kPaperRockTable) + R"(damage = false

[[region]]
material = "rock"
spacing = 0.01
shape = { type = "segment", min = 1.005, max = 1.1 }
)");
}

}  // namespace

// The gas energy equation (Eq. 21 with the Pi_ab of Eqs. 22-23): de_a/dt = 1/2 sum_b m_b
// (p_a/rho_a^2 + p_b/rho_b^2 + Pi_ab) v_ab . grad_a W_ab, viscous heating included, summed here by
// hand on the wavy column, for the gas-only pair loop and for gas particles of a case with rock
// (those with gas neighbours only, x < 0.9 m).
TEST(Viscosity, GasEnergyRateIncludesViscousHeating) {
    for (const bool withRock : {false, true}) {
        const CaseSpec spec = gasColumnBesideRock(withRock ? "viscous_heating_rock" : "viscous_heating", withRock);
        Particles<1> P0 = wavy(spec);
        for (std::size_t a = 0; a < P0.size(); ++a)
            if (P0.x[a][0] > 1.0) P0.rho[a] = 2261.0, P0.v[a][0] = 0.0;  // the rock, at rest and unstressed
        Simulation<1> sim(spec, std::move(P0));
        sim.initialise();
        const auto& P = sim.particles();
        int heated = 0, checked = 0;
        for (std::size_t a = 0; a < P.size(); ++a) {
            if (P.x[a][0] > 0.9) continue;
            ++checked;
            double dedt = 0, viscous = 0, scale = 0;
            for (std::size_t b = 0; b < P.size(); ++b) {
                const double xab = P.x[a][0] - P.x[b][0], r = std::abs(xab), hab = 0.5 * (P.h[a] + P.h[b]);
                if (b == a || r >= 2 * hab) continue;
                const double vab = P.v[a][0] - P.v[b][0];
                const double Pi = piByHand(vab * xab, r, P.h[a], P.h[b], P.alpha[a], P.alpha[b], P.c[a], P.c[b],
                                           P.rho[a], P.rho[b]);
                const double vGradW = vab * xab / r * kernelDerivative1D(r, hab);
                const double pressure = P.p[a] / (P.rho[a] * P.rho[a]) + P.p[b] / (P.rho[b] * P.rho[b]);
                dedt += 0.5 * P.mass[b] * (pressure + Pi) * vGradW;
                viscous += 0.5 * P.mass[b] * Pi * vGradW;
                scale += 0.5 * P.mass[b] * (std::abs(pressure) + Pi) * std::abs(vGradW);
            }
            heated += std::abs(viscous) > 0.05 * std::abs(dedt);
            EXPECT_NEAR(P.dedt[a], dedt, 1e-12 * scale)
                << (withRock ? "with rock: " : "gas only: ") << "particle " << P.id[a] << " at x = " << P.x[a][0];
        }
        EXPECT_GT(checked, 80);
        EXPECT_GT(heated, 20) << "the viscous heating must matter in this test";
    }
}

// The drift of kickDrift: x^(n+1) = x^n + dt (v^(n+1/2) + eps_x XSPH_a), v^(n+1/2) = v^n + dt/2 dv/dt^n,
// XSPH_a = sum_b (m_b/rhobar_ab)(v_b - v_a) W_ab (physics.md: positions move with the XSPH velocity,
// eps_x = 0.5 by default), the sum of the state at t^n computed here; every particle of the wavy column
// after one step, to round-off.
TEST(Xsph, DriftIsTheHalfStepVelocityPlusEpsilonTimesTheXsphSum) {
    const CaseSpec spec = test::gasColumn("xsph_drift", "");
    constexpr double eps = 0.5;  // physics.md's default, the column's
    Simulation<1> sim(spec, wavy(spec));
    sim.initialise();
    const auto& P = sim.particles();
    const double dt = sim.dt();
    std::map<std::int64_t, double> expected, xsphPart;
    double largestXsph = 0;
    for (std::size_t a = 0; a < P.size(); ++a) {
        double xsph = 0;
        for (std::size_t b = 0; b < P.size(); ++b) {
            const double r = std::abs(P.x[a][0] - P.x[b][0]), hab = 0.5 * (P.h[a] + P.h[b]);
            if (b == a || r >= 2 * hab) continue;
            xsph += P.mass[b] / (0.5 * (P.rho[a] + P.rho[b])) * (P.v[b][0] - P.v[a][0]) * kernel1D(r, hab);
        }
        const double vHalf = P.v[a][0] + 0.5 * dt * P.dvdt[a][0];
        expected[P.id[a]] = P.x[a][0] + dt * (vHalf + eps * xsph);
        xsphPart[P.id[a]] = dt * eps * xsph;
        largestXsph = std::max(largestXsph, std::abs(xsph));
    }
    ASSERT_GT(largestXsph, 0.05) << "the test's velocity field has no XSPH correction";  // of max |v| = 0.3
    sim.step(1.0);
    ASSERT_EQ(sim.time(), dt);
    for (std::size_t a = 0; a < P.size(); ++a)
        EXPECT_NEAR(P.x[a][0], expected.at(P.id[a]), 1e-15 + 1e-10 * std::abs(xsphPart.at(P.id[a])))
            << "particle " << P.id[a] << ": XSPH part of its drift " << xsphPart.at(P.id[a]);
}
