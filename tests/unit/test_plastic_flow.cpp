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

[[material]]
name = "rock"
type = "rock"
rho0 = 2261.0
E = 17.83e9
nu = 0.271
sigma_c = 106e6
sigma_t = 5e6
rate_dependent = )" << (rateDependent ? "true" : "false") << R"(
damage = false

[[region]]
material = "rock"
spacing = 1e-3
)" << region << "\n" << numerics;
    return readCase(file);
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
