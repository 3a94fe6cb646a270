// Rock states of the step loop: steady plastic flow (below), and at the end of the file the rock's
// time step (Eq. 32's p-wave speed), separation (docs/design.md) and the smoothing length h0 (rho0/rho)^(1/d).
//
// Rock in steady plastic flow: the rates of the leapfrog (sim/Simulation.cpp kickDrift) are
// evaluated at a predicted stress that is returned to the Drucker-Prager surface (physics.md
// section 4, "return mapping after the elastic update"; docs/design.md "Leapfrog", "Plasticity").
//
// A 2D block of the paper's rock in simple shear, v = (gamma_dot y, 0), shears at constant
// volume (p = 0), so once it yields its deviatoric stress sits on the static surface,
// sqrt(J2) = |S_xy| = kc, and the energy rate of Eq. 21 is the plastic work rate
// de/dt = sigma : eps_dot / rho = kc gamma_dot / rho. The rates come from the predicted stress:
// unmapped, it is the elastic trial stress kc + G gamma_dot dt, which at gamma_dot = 1e4 /s is
// more than twice kc, and de/dt would be too.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "../support/CaseFile.hpp"
#include "PaperRock.hpp"
#include "io/CaseSpec.hpp"
#include "material/DruckerPrager.hpp"
#include "sim/Setup.hpp"
#include "sim/Simulation.hpp"

using namespace blastsph;

namespace {

/// A case of the paper's rock (no damage; static strength unless rateDependent) in `dimension`
/// dimensions with the given region and numerics lines (`region` may add further regions).
CaseSpec rockCase(const std::string& name, int dimension, const std::string& region, const std::string& numerics = "",
                  bool rateDependent = false) {
    const std::string file = ::testing::TempDir() + "/" + name + ".toml";
    std::ofstream(file) << "[case]\ndimension = " << dimension << R"(
end_time = 1e-5

)" << blastsph::test::kPaperRockTable << R"(rate_dependent = )" << (rateDependent ? "true" : "false") << R"(
damage = false

[[region]]
material = "rock"
spacing = 1e-3
)" << region << "\n" << numerics;
    return blastsph::test::readCaseAndRemove(file);
}

CaseSpec shearBlock() {
    return rockCase("plastic_shear_block", 2, "shape = { type = \"box\", min = [0.0, 0.0], max = [0.06, 0.06] }",
                    "[numerics]\nartificial_stress = false\nviscosity_switch = false\nalpha_initial = 0.0\n"
                    "alpha_min = 0.0\nxsph_epsilon = 0.0\n");
}

}  // namespace

TEST(PlasticFlow, RatesSeeTheStressOnTheYieldSurface) {
    const CaseSpec spec = shearBlock();
    const double gammaDot = 1e4;
    Particles<2> P = setupParticles<2>(spec);
    for (std::size_t a = 0; a < P.size(); ++a) P.v[a] = Dim<2>::Vec(gammaDot * (P.x[a][1] - 0.03), 0.0);
    Simulation<2> sim(spec, std::move(P));
    sim.initialise();
    const SolidModel& rock = *spec.materials[0].solid;
    const DruckerPrager dp = DruckerPrager::fromStrengths(rock.sigmaC, rock.sigmaT);
    const double G = rock.G, rho0 = spec.materials[0].rho0;
    for (int k = 0; k < 8; ++k) sim.step(1.0);  // yield is reached within the first step
    const double dt = sim.dt();
    ASSERT_GT(G * gammaDot * dt, dp.kc) << "the elastic trial overshoot must exceed kc for the check to bite";
    ASSERT_LT(sim.time() * 3143.0, 0.02) << "the free faces' release must not reach the centre";
    // the particles of the central 10 mm square
    const Particles<2>& Q = sim.particles();
    int checked = 0;
    for (std::size_t a = 0; a < Q.size(); ++a) {
        if (std::abs(Q.x[a][0] - 0.03) > 0.005 || std::abs(Q.x[a][1] - 0.03) > 0.005) continue;
        ++checked;
        const double sqrtJ2 = std::sqrt(0.5 * Q.S[a].squaredNorm());
        EXPECT_NEAR(sqrtJ2, dp.kc, 0.01 * dp.kc) << "particle " << Q.id[a];
        const double work = dp.kc * gammaDot / rho0;
        EXPECT_NEAR(Q.dedt[a], work, 0.03 * work) << "particle " << Q.id[a] << ": de/dt from a stress off the surface";
    }
    EXPECT_GT(checked, 50);
}

// Rock at rest, stretched past the Drucker-Prager apex (uniform density 0.1% below rho0: the
// linear EOS gives -13 MPa, the apex holds it at -3.5 MPa): the mean stress stays at the apex and
// no plastic strain accrues while nothing moves (an earlier mapping counted the whole volumetric
// excess again at every step, 2.9e-4 a step).
TEST(PlasticFlow, RockAtRestBeyondTheApexAccruesNoPlasticStrain) {
    const CaseSpec spec = rockCase("plastic_apex_bar", 1, "density = 2258.739\nshape = { type = \"segment\", min = 0.0, max = 0.1 }");
    Simulation<1> sim(spec, setupParticles<1>(spec));
    sim.initialise();
    const SolidModel& rock = *spec.materials[0].solid;
    const DruckerPrager dp = DruckerPrager::fromStrengths(rock.sigmaC, rock.sigmaT);
    const double pApex = -dp.kc / (3 * dp.alphaPhi);
    for (int k = 0; k < 10; ++k) sim.step(1.0);
    ASSERT_LT(sim.time() * 3143.0, 0.03) << "the free ends' release must not reach the centre";
    const Particles<1>& Q = sim.particles();
    int checked = 0;
    for (std::size_t a = 0; a < Q.size(); ++a) {
        if (std::abs(Q.x[a][0] - 0.05) > 0.01) continue;
        ++checked;
        EXPECT_NEAR(Q.p[a], pApex, 1e-9 * std::abs(pApex)) << "particle " << Q.id[a];
        EXPECT_LT(Q.plasticStrain[a], 1e-12) << "particle " << Q.id[a];
    }
    EXPECT_GT(checked, 10);
}

// `run` checks the initial state (Simulation::checkInitialState) before it touches its output
// folder, and then initialises as before. The check must leave the run unchanged to the bit. A
// review found that it did not: its velocity gradient stayed behind and moved the rate-dependent
// Drucker-Prager apex of the first state update. Here are two rock regions meeting at -10 m/s,
// slightly below rho0 (p under the apex), with rate dependence on.
TEST(PlasticFlow, CheckingTheInitialStateLeavesTheRunUnchanged) {
    const CaseSpec spec = rockCase("check_initial_state", 1,
                                   "density = 2258.0\nshape = { type = \"segment\", min = 0.0, max = 0.05 }\n\n"
                                   "[[region]]\nmaterial = \"rock\"\nspacing = 1e-3\ndensity = 2258.0\nvelocity = -10.0\n"
                                   "shape = { type = \"segment\", min = 0.05, max = 0.1 }\n",
                                   "", true);
    Simulation<1> plain(spec, setupParticles<1>(spec)), checked(spec, setupParticles<1>(spec));
    checked.checkInitialState();
    plain.initialise();
    checked.initialise();
    for (int k = 0; k < 5; ++k) {
        plain.step(1.0);
        checked.step(1.0);
    }
    const auto &A = plain.particles(), &B = checked.particles();
    ASSERT_EQ(A.size(), B.size());
    int moved = 0;
    for (std::size_t a = 0; a < A.size(); ++a) {
        EXPECT_EQ(A.id[a], B.id[a]);
        EXPECT_EQ(A.p[a], B.p[a]) << "particle " << A.id[a];
        EXPECT_EQ(A.v[a][0], B.v[a][0]) << "particle " << A.id[a];
        EXPECT_EQ(A.e[a], B.e[a]) << "particle " << A.id[a];
        moved += A.v[a][0] != 0.0 && A.v[a][0] != -10.0;
    }
    EXPECT_GT(moved, 0) << "the regions did not interact";
}

// Rock at rest at rho0 (no stress, no motion, so neither the density-change nor the acceleration
// bound applies): the time step is Eq. 30 with Eq. 32's limit, dt = xi min h / c with the p-wave
// speed c = sqrt((K + 4G/3)/rho0), K = E/(3(1 - 2 nu)), G = E/(2(1 + nu)) (physics.md), by hand.
TEST(PlasticFlow, RockTimeStepIsEq32WithThePWaveSpeed) {
    const CaseSpec spec = rockCase("rock_time_step_bar", 1, "shape = { type = \"segment\", min = 0.0, max = 0.05 }");
    Simulation<1> sim(spec, setupParticles<1>(spec));
    sim.initialise();
    const double E = 17.83e9, nu = 0.271, rho0 = 2261.0;
    const double K = E / (3.0 * (1.0 - 2.0 * nu)), G = E / (2.0 * (1.0 + nu));
    const double cp = std::sqrt((K + 4.0 * G / 3.0) / rho0);  // 3.14 km/s; sqrt(K/rho0) is 2.40 km/s
    const Particles<1>& Q = sim.particles();
    double hMin = 1e300;
    for (std::size_t a = 0; a < Q.size(); ++a) hMin = std::min(hMin, Q.h[a]);
    ASSERT_NEAR(hMin, 1.2e-3, 1e-12) << "h0 = 1.2 spacing";
    EXPECT_NEAR(sim.dt(), 0.3 * hMin / cp, 1e-9 * sim.dt()) << sim.timeStepLimiter();
}

// Separation (docs/design.md "Separation"; physics.md leaves it to the code): with damage on, a rock
// particle whose density is more than 1% below rho0 is fully damaged (D = 1) at the end of its
// step. A bar at rest thinned 1.5% below rho0 in its middle third and 0.5% elsewhere: after one
// step the middle third has D = 1 and the rest, which has not separated, D < 1 (its Grady-Kipp
// growth in one step is far below 1).
TEST(PlasticFlow, RockMoreThanOnePercentBelowRho0SeparatesWithFullDamage) {
    const std::string file = ::testing::TempDir() + "/separation_bar.toml";
    std::ofstream(file) << R"([case]
dimension = 1
end_time = 1e-5

)" << blastsph::test::kPaperRockTable << R"(damage = true

[[region]]
material = "rock"
spacing = 1e-3
shape = { type = "segment", min = 0.0, max = 0.09 }
)";
    const CaseSpec spec = blastsph::test::readCaseAndRemove(file);
    Particles<1> P = setupParticles<1>(spec);
    const double rho0 = 2261.0;
    for (std::size_t a = 0; a < P.size(); ++a) {
        const bool middle = P.x[a][0] > 0.03 && P.x[a][0] < 0.06;
        P.rho[a] = (middle ? 0.985 : 0.995) * rho0;
    }
    Simulation<1> sim(spec, std::move(P));
    sim.initialise();
    sim.step(1.0);
    const Particles<1>& Q = sim.particles();
    int separated = 0, intact = 0;
    for (std::size_t a = 0; a < Q.size(); ++a) {
        const bool middle = Q.x[a][0] > 0.031 && Q.x[a][0] < 0.059;
        const bool outer = Q.x[a][0] < 0.029 || Q.x[a][0] > 0.061;
        if (middle) {
            ASSERT_LT(Q.rho[a], 0.99 * rho0) << "particle " << Q.id[a];
            EXPECT_EQ(Q.damage[a], 1.0) << "particle " << Q.id[a] << " at rho/rho0 = " << Q.rho[a] / rho0;
            ++separated;
        } else if (outer) {
            ASSERT_GT(Q.rho[a], 0.99 * rho0) << "particle " << Q.id[a];
            EXPECT_LT(Q.damage[a], 0.5) << "particle " << Q.id[a] << " at rho/rho0 = " << Q.rho[a] / rho0;
            ++intact;
        }
    }
    EXPECT_GT(separated, 20);
    EXPECT_GT(intact, 50);
}

// physics.md section 1: h_a = h0_a (rho0_a/rho_a)^(1/d). A gas block and a rock block, compressed
// (gas to 1.3 rho0, rock to 1.02 rho0, so that the cap h_max_factor h0 does not apply), in 2D and
// 3D: after initialise every particle's h is h0 (rho0/rho)^(1/d), h0 = 1.2 spacing, by hand.
TEST(PlasticFlow, SmoothingLengthIsH0TimesTheDensityRatioToTheOneOverD) {
    for (const int dim : {2, 3}) {
        const std::string file = ::testing::TempDir() + "/smoothing_length_" + std::to_string(dim) + "d.toml";
        const std::string z0 = dim == 3 ? ", 0.0" : "", z1 = dim == 3 ? ", 0.006" : "";
        std::ofstream(file) << "[case]\ndimension = " << dim << R"(
end_time = 1e-5

[[material]]
name = "gas"
type = "ideal_gas"
gamma = 1.4
rho0 = 1.0

)" << blastsph::test::kPaperRockTable << R"(damage = false

[[region]]
material = "gas"
spacing = 1e-3
pressure = 1e5
shape = { type = "box", min = [0.0, 0.0)" << z0 << "], max = [0.006, 0.006" << z1 << R"(] }

[[region]]
material = "rock"
spacing = 1e-3
shape = { type = "box", min = [0.0065, 0.0)" << z0 << "], max = [0.0125, 0.006" << z1 << "] }\n";
        const CaseSpec spec = blastsph::test::readCaseAndRemove(file);
        auto check = [&]<int D>(Particles<D> P) {
            std::vector<double> expected(P.size());
            for (std::size_t a = 0; a < P.size(); ++a) {
                const bool rock = spec.materials[P.material[a]].isSolid();
                const double rho0 = rock ? 2261.0 : 1.0, compression = rock ? 1.02 : 1.3;
                ASSERT_NEAR(P.rho[a], rho0, 1e-9 * rho0);
                P.rho[a] = compression * rho0;
                expected[a] = 1.2e-3 * std::pow(1.0 / compression, 1.0 / D);
            }
            Simulation<D> sim(spec, std::move(P));
            sim.initialise();
            const auto& Q = sim.particles();
            int rock = 0;
            for (std::size_t a = 0; a < Q.size(); ++a) {
                rock += spec.materials[Q.material[a]].isSolid();
                EXPECT_NEAR(Q.h[a], expected[a], 1e-12 * expected[a])
                    << D << "D, particle " << Q.id[a] << " (" << spec.materials[Q.material[a]].name << ")";
            }
            EXPECT_GT(rock, 30);
            EXPECT_GT(static_cast<int>(Q.size()) - rock, 30);
        };
        if (dim == 2) check(setupParticles<2>(spec));
        else check(setupParticles<3>(spec));
    }
}
