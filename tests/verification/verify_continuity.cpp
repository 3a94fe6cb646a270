// numerics.continuity = "volume_bounded" (docs/design.md, "Continuity equation"): for a gas
// particle a,
//   drho_a/dt = rho_a sum_b m_b / max(rho_a, rho_b) (v_a - v_b) . grad_a W_ab,   h_ab = (h_a + h_b)/2,
// that is, the volume form with each neighbour's volume m_b/rho_b bounded by m_b/rho_a: Eq. 19's
// weight where the neighbour is the thinner, the volume form's where it is the denser. A rock
// particle keeps the volume form over its rock neighbours. Checked against the sum evaluated
// directly over every pair (1D, no neighbour grid, the kernel from Eq. 18) on two states that have
// gas particles with thinner and with denser neighbours: Sod after 40 steps (the gas-only pair
// loop) and the gas-rock Riemann problem after 40 steps (the two-pass loop with rock).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "VerifyUtil.hpp"
#include "sph/Kernel.hpp"

using namespace blastsph;

namespace {

struct Expected {
    double drho = 0;   ///< the bounded form's density rate
    double paper = 0;  ///< Eq. 19's, sum_b m_b v_ab . grad_a W_ab
    double volume = 0; ///< the volume form's, rho_a sum_b (m_b/rho_b) v_ab . grad_a W_ab
};

/// The three forms' density rates of particle a, summed over every other particle (brute force).
/// With `sameMaterialOnly` only neighbours of a's material count (a rock particle's rates).
Expected directSums(const Particles<1>& P, std::size_t a, bool sameMaterialOnly) {
    Expected s;
    for (std::size_t b = 0; b < P.size(); ++b) {
        if (b == a || (sameMaterialOnly && P.material[b] != P.material[a])) continue;
        const double xab = P.x[a][0] - P.x[b][0], r = std::abs(xab);
        const double hab = 0.5 * (P.h[a] + P.h[b]);
        if (r == 0 || r >= 2 * hab) continue;
        const double gradW = xab / r * CubicSpline<1>::derivative(r, hab);
        const double g = (P.v[a][0] - P.v[b][0]) * gradW;
        s.paper += P.mass[b] * g;
        s.volume += P.rho[a] * P.mass[b] / P.rho[b] * g;
        s.drho += P.rho[a] * P.mass[b] / std::max(P.rho[a], P.rho[b]) * g;
    }
    return s;
}

/// Advance `spec` 40 steps with the volume form, then evaluate the rates of that state with
/// "volume_bounded" and compare them with the direct sums.
void expectBoundedRates(CaseSpec spec, int gasMaterial, const char* what) {
    spec.numerics.volumeContinuity = true;
    spec.numerics.volumeContinuityGasOnly = false;
    spec.numerics.volumeContinuityBounded = false;
    Simulation<1> sim(spec, setupParticles<1>(spec));
    sim.initialise();
    for (int k = 0; k < 40; ++k) sim.step(1.0);
    ASSERT_EQ(sim.escapedCount(), 0u) << "an escaped particle has no rates: choose another state";
    spec.numerics.volumeContinuityBounded = true;
    Simulation<1> q(spec, sim.particles());
    q.initialise();
    const Particles<1>& P = q.particles();

    double scale = 0;
    for (std::size_t a = 0; a < P.size(); ++a) scale = std::max(scale, std::abs(P.drhodt[a]));
    ASSERT_GT(scale, 0.0);
    int mixed = 0, fromPaper = 0, fromVolume = 0, gas = 0;
    for (std::size_t a = 0; a < P.size(); ++a) {
        const bool isGas = P.material[a] == gasMaterial;
        const Expected e = directSums(P, a, !isGas);
        const double expected = isGas ? e.drho : e.volume;
        ASSERT_NEAR(P.drhodt[a], expected, 1e-12 * scale) << what << ": particle " << P.id[a];
        if (!isGas) continue;
        ++gas;
        fromPaper += std::abs(e.drho - e.paper) > 1e-6 * scale;
        fromVolume += std::abs(e.drho - e.volume) > 1e-6 * scale;
        // a neighbour thinner than the particle and one denser, within its support
        bool t = false, d = false;
        for (std::size_t b = 0; b < P.size(); ++b) {
            if (b == a || std::abs(P.x[a][0] - P.x[b][0]) >= P.h[a] + P.h[b]) continue;
            t |= P.rho[b] < P.rho[a];
            d |= P.rho[b] > P.rho[a];
        }
        mixed += t && d;
    }
    std::printf("%s: %d gas particles, %d with both thinner and denser neighbours; the bounded rate differs "
                "from Eq. 19's for %d and from the volume form's for %d\n",
                what, gas, mixed, fromPaper, fromVolume);
    // the state must tell the bounded form from both others, or the test cannot fail on a mix-up
    EXPECT_GT(mixed, 10);
    EXPECT_GT(fromPaper, 10);
    EXPECT_GT(fromVolume, 10);
}

}  // namespace

TEST(Continuity, VolumeBoundedGasOnly) {
    CaseSpec spec = verify::loadCase("sod.toml");
    expectBoundedRates(spec, 0, "Sod");
}

TEST(Continuity, VolumeBoundedWithRock) {
    CaseSpec spec = readCase(std::string(BLASTSPH_SOURCE_DIR) + "/tests/verification/cases/gas_rock_1d.toml");
    spec.regions[0].shape.lo.x() = -0.02;  // 80 gas and 80 rock particles: the direct sums stay quick
    spec.regions[1].shape.hi.x() = 0.02;
    expectBoundedRates(spec, 1, "gas-rock");
}
