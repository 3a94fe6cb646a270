// A planar shock in rock with the Mie-Grueneisen equation of state (material/SolidEos.hpp),
// against the exact jump conditions.
//
// Two 50 mm slabs of rock meet at x = 0 at +-u_p (1D, uniaxial strain, plasticity and damage off),
// so each is shocked to rest. Behind the shocks, by the Rankine-Hugoniot relations of mass,
// momentum and energy for rock initially at rest and stress free (in the frame of each slab):
//   rho1 = rho0 U_s / (U_s - u_p),  -sigma_xx = rho0 U_s u_p,  e1 = u_p^2 / 2,
// with -sigma_xx = p(rho1, e1) + (4/3) G ln(rho1/rho0): the EOS's pressure and the hypoelastic
// deviator of uniaxial strain (dS_xx/dt = (4/3) G eps_dot_xx, eps_dot_xx = -d ln(rho)/dt). U_s
// solves these; for the EOS alone it would be c0 + s u_p. The rock is nearly incompressible in
// shear (nu = 0.49, G = K/50) so that the EOS carries the shock. The shock runs out at U_s - u_p in
// the lab. Checked at u_p = 500 m/s: the shock speed, the density and the stress of the plateau;
// and that the linear EOS of the same K, whose exact U_s is 20% lower, is told apart.
#include <gtest/gtest.h>

#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <string>

#include "io/CaseSpec.hpp"
#include "../support/CaseFile.hpp"
#include "sim/Setup.hpp"
#include "sim/Simulation.hpp"

using namespace blastsph;

namespace {

constexpr double kUp = 500.0;

CaseSpec impact(const std::string& eos) {
    const std::string file = ::testing::TempDir() + "/rock_shock_" + (eos.empty() ? "linear" : "mg") + ".toml";
    std::ofstream(file) << fmt::format(R"([case]
dimension = 1
end_time = 1e-5

[[material]]
name = "rock"
type = "rock"
rho0 = 2261.0
E = 0.7788e9
nu = 0.49
sigma_c = 106e6
sigma_t = 5e6
plasticity = false
damage = false
{}

[[region]]
material = "rock"
spacing = 2.5e-4
h_factor = 2.0
velocity = {}
shape = {{ type = "segment", min = -0.05, max = 0.0 }}

[[region]]
material = "rock"
spacing = 2.5e-4
h_factor = 2.0
velocity = {}
shape = {{ type = "segment", min = 0.0, max = 0.05 }}
)", eos, kUp, -kUp);
    return blastsph::test::readCaseAndRemove(file);
}

struct Jump {
    double us, rho, sigma;  ///< shock speed relative to the unshocked rock, density, -sigma_xx
};

/// The exact jump of the case's material (bisection on U_s).
Jump exactJump(const Material& m) {
    const SolidEos& eos = std::get<SolidEos>(m.eos);
    const double G = m.solid->G, rho0 = m.rho0;
    auto residual = [&](double us) {
        const double rho = rho0 * us / (us - kUp);
        return rho0 * us * kUp - (eos.pressure(rho, 0.5 * kUp * kUp) + 4.0 / 3.0 * G * std::log(rho / rho0));
    };
    double lo = kUp * 1.05, hi = 20000.0;  // residual < 0 at lo (compression beyond the pole), > 0 at hi
    for (int k = 0; k < 200; ++k) {
        const double mid = 0.5 * (lo + hi);
        (residual(mid) < 0 ? lo : hi) = mid;
    }
    const double us = 0.5 * (lo + hi);
    return {us, rho0 * us / (us - kUp), rho0 * us * kUp};
}

struct Measured {
    double front = 0;  ///< x > 0 where v first passes -u_p/2
    double rho = 0, sigma = 0;  ///< plateau means, |x| < front/2
};

Measured measure(const Simulation<1>& sim) {
    const Particles<1>& P = sim.particles();
    Measured m;
    m.front = 1e300;
    for (std::size_t a = 0; a < P.size(); ++a)
        if (P.x[a][0] > 0 && P.v[a][0] < -0.5 * kUp) m.front = std::min(m.front, P.x[a][0]);
    int n = 0;
    for (std::size_t a = 0; a < P.size(); ++a)
        if (std::abs(P.x[a][0]) < 0.5 * m.front) {
            m.rho += P.rho[a];
            m.sigma += -P.stress[a](0, 0);
            ++n;
        }
    m.rho /= n;
    m.sigma /= n;
    return m;
}

/// Runs the impact; returns the lab shock speed between 4 and 8 us and the plateau at 8 us.
Measured run(const CaseSpec& spec, double& labSpeed) {
    Simulation<1> sim(spec, setupParticles<1>(spec));
    sim.initialise();
    while (sim.time() < 4e-6 * (1 - 1e-12)) sim.step(4e-6 - sim.time());
    const Measured early = measure(sim);
    while (sim.time() < 8e-6 * (1 - 1e-12)) sim.step(8e-6 - sim.time());
    const Measured late = measure(sim);
    labSpeed = (late.front - early.front) / 4e-6;
    return late;
}

}  // namespace

TEST(RockShock, MieGruneisenMeetsTheJumpConditions) {
    const CaseSpec spec = impact("eos = \"mie_gruneisen\"\nhugoniot_slope = 1.5\ngruneisen_gamma = 1.1");
    const Jump exact = exactJump(spec.materials[0]);
    double lab = 0;
    const Measured m = run(spec, lab);
    std::printf("Mie-Grueneisen: U_s exact %.1f m/s (c0 + s u_p = %.1f), SPH %.1f m/s; rho1 exact %.1f, SPH %.1f; "
                "-sigma_xx exact %.4g, SPH %.4g Pa\n",
                exact.us, std::get<SolidEos>(spec.materials[0].eos).c0 + 1.5 * kUp, lab + kUp, exact.rho, m.rho,
                exact.sigma, m.sigma);
    EXPECT_NEAR((lab + kUp) / exact.us, 1.0, 0.02);
    EXPECT_NEAR(m.rho / exact.rho, 1.0, 0.01);
    EXPECT_NEAR(m.sigma / exact.sigma, 1.0, 0.02);
}

TEST(RockShock, LinearEosIsToldApart) {
    const CaseSpec mg = impact("eos = \"mie_gruneisen\"\nhugoniot_slope = 1.5\ngruneisen_gamma = 1.1");
    const CaseSpec linear = impact("");
    const Jump exactMg = exactJump(mg.materials[0]), exactLinear = exactJump(linear.materials[0]);
    double lab = 0;
    run(linear, lab);
    std::printf("linear: U_s exact %.1f m/s, SPH %.1f m/s (Mie-Grueneisen exact %.1f)\n", exactLinear.us, lab + kUp,
                exactMg.us);
    EXPECT_LT(exactLinear.us, 0.9 * exactMg.us);
    EXPECT_NEAR((lab + kUp) / exactLinear.us, 1.0, 0.02);
}

// The volume form of the continuity equation integrates an inexact divergence through the shock
// front: the shock runs 2.5% fast (docs/design.md, "Continuity equation"). continuity =
// "volume_gas" gives rock particles Eq. 19, so on this all-rock case it must equal the default.
TEST(RockShock, VolumeFormIsFastAndVolumeGasGivesRockEq19) {
    CaseSpec spec = impact("eos = \"mie_gruneisen\"\nhugoniot_slope = 1.5\ngruneisen_gamma = 1.1");
    const Jump exact = exactJump(spec.materials[0]);
    double labPaper = 0, labVolume = 0, labVolumeGas = 0;
    const Measured paper = run(spec, labPaper);
    spec.numerics.volumeContinuity = true;
    const Measured volume = run(spec, labVolume);
    spec.numerics.volumeContinuityGasOnly = true;
    const Measured volumeGas = run(spec, labVolumeGas);
    std::printf("U_s: exact %.1f, Eq. 19 %.1f, volume %.1f, volume_gas %.1f m/s; volume form: rho1 %.1f (exact %.1f; "
                "%.1f conserves mass at its U_s), -sigma_xx %.4g Pa (exact %.4g)\n",
                exact.us, labPaper + kUp, labVolume + kUp, labVolumeGas + kUp, volume.rho, exact.rho,
                spec.materials[0].rho0 * (labVolume + kUp) / labVolume, volume.sigma, exact.sigma);
    EXPECT_GT((labVolume + kUp) / exact.us, 1.02) << "the volume form's shock error (if it is gone, update the docs)";
    EXPECT_EQ(labVolumeGas, labPaper);
    EXPECT_EQ(volumeGas.rho, paper.rho);
}
