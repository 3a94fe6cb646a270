// The tensile instability and the artificial stress that removes it (Gray, Monaghan & Swift
// 2001; physics.md section 5), through the whole solver.
//
// Set-up: the plane-strain block of the paper's rock of tests/verification/cases/rock_block_2d.toml
// (0.24 m x 0.22 m, dx = 2 mm, 13,200 particles; elastic: plasticity and damage off) starts at rest
// in uniform isotropic tension sigma0 (density rho0 (1 - sigma0/K), S = 0), the particles moved off
// the lattice by a seeded random displacement of 1% of dx. In tension the SPH pair force is
// unstable: neighbours attract one another and pair up ("clumping"), at a rate that grows with the
// tension (sqrt(sigma0/rho)/dx). The free faces release the tension from the outside at c_p
// (3143 m/s): the measurement region, the central 0.1 m x 0.1 m, stays in the initial tension for
// about 19 us (the release from the faces y = +-0.11 m reaches its edge then); it is measured at
// 20 us. For the instability to grow from 1% of dx to clumping within that time the tension must
// be large: sigma0 = 2 GPa (an elastic test of the numerics; 1 GPa gave 0.875 dx without and
// 0.984 dx with artificial stress at 15 us, 2 GPa 0.645 / 0.968 at 15 us).
// Measure: each particle's nearest-neighbour distance in units of dx. Clumping shows as particles
// whose nearest neighbour is much closer than the lattice spacing.
// Target (the issue): with the default numerics (artificial stress on, eps = 0.3, n = 4) no
// clumping -- every nearest-neighbour distance above 0.8 dx; without the artificial stress the
// same block clumps -- some below 0.5 dx. Both are asserted, so the test fails if either the
// instability or its cure is lost. At the time of writing: 0.430 dx (2.5% of the region's
// particles below 0.5 dx) without, 0.898 dx with.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "VerifyUtil.hpp"
#include "sph/NeighborGrid.hpp"

using namespace blastsph;

namespace {

struct Spacing {
    double min = 0;            ///< smallest nearest-neighbour distance / dx in the region
    double fractionBelow = 0;  ///< fraction of the region's particles with it below 0.5 dx
    long particles = 0;
};

/// Nearest-neighbour distances of the particles in the central region after `time` seconds of
/// uniform tension sigma0 (Pa).
Spacing clumping(double sigma0, bool artificialStress, double time) {
    CaseSpec spec = readCase(std::string(BLASTSPH_SOURCE_DIR) + "/tests/verification/cases/rock_block_2d.toml");
    spec.numerics.artificialStress = artificialStress;
    const double dx = spec.regions[0].spacing, K = spec.materials[0].solid->K, rho0 = spec.materials[0].rho0;
    Particles<2> P = setupParticles<2>(spec);
    std::mt19937_64 g(7);  // test-only randomness
    std::uniform_real_distribution<double> u(-0.01 * dx, 0.01 * dx);
    for (std::size_t a = 0; a < P.size(); ++a) {
        P.x[a] += Dim<2>::Vec(u(g), u(g));
        P.rho[a] = rho0 * (1.0 - sigma0 / K);  // p = K (rho/rho0 - 1) = -sigma0
    }
    Spacing out;
    Simulation<2> sim(spec, std::move(P));
    sim.initialise();
    while (sim.time() < time * (1 - 1e-13)) sim.step(time - sim.time());
    {
        const auto& Q = sim.particles();
        NeighborGrid<2> grid;
        grid.build(Q.x, Q.h);
        double mn = 1e300;
        long below = 0, n = 0;
        for (std::size_t a = 0; a < Q.size(); ++a) {
            if (std::abs(Q.x[a][0] - 0.12) > 0.05 || std::abs(Q.x[a][1]) > 0.05) continue;
            double d = 1e300;
            for (auto it = grid.begin(a); it != grid.end(a); ++it) d = std::min(d, (Q.x[a] - Q.x[*it]).norm());
            mn = std::min(mn, d / dx);
            below += d < 0.5 * dx;
            ++n;
        }
        out = {mn, static_cast<double>(below) / n, n};
    }
    std::printf("tension %.0f MPa, artificial stress %s, %.0f us: smallest nearest-neighbour distance %.3f dx, "
                "%.1f%% of %ld particles below 0.5 dx\n",
                sigma0 / 1e6, artificialStress ? "on" : "off", time * 1e6, out.min, 100 * out.fractionBelow,
                out.particles);
    return out;
}

}  // namespace

TEST(ArtificialStress, UniformTensionClumpsWithoutItAndNotWithIt) {
    const double sigma0 = 2e9, t = 20e-6;
    const Spacing off = clumping(sigma0, false, t), on = clumping(sigma0, true, t);
    EXPECT_LT(off.min, 0.5) << "without artificial stress the tension should make particles clump";
    EXPECT_GT(on.min, 0.8) << "with artificial stress no particle should clump";
}
