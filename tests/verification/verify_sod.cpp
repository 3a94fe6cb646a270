// Sod's shock tube against the exact Riemann solution (Toro 2009, ch. 4): gamma = 1.4,
// (1, 0, 1) | (0.125, 0, 0.1), t = 0.2, equal-mass particles (cases/sod.toml). L1 density error on
// [0, 1] below 0.01 at (just under) 800 particles on the unit interval, falling as the resolution
// rises at an observed order of at least 0.6 (SPH at a shock is first order), and the densities
// of the two star plateaus within 1% of the exact ones at the finest resolution (the equal-spacing
// set-up this replaced stalled at order 0.13 with both plateaus 1.4% high, and the volume form of
// the continuity equation leaves the shocked one 2.8% high: docs/validation.md "Sod").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "VerifyUtil.hpp"
#include "analysis/ExactRiemann.hpp"

using namespace blastsph;

// refine > 1 divides every region's spacing by it (so the particles keep equal masses)
struct SodResult {
    double l1 = -1;
    std::size_t onUnitInterval = 0;
    double rhoLeftStar = 0, rhoRightStar = 0;  // mean over x in [0.55, 0.65] and [0.73, 0.82]
};

static double meanOver(const std::vector<double>& x, const std::vector<double>& f, double lo, double hi) {
    double s = 0;
    int n = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
        if (x[i] > lo && x[i] < hi) s += f[i], ++n;
    return n > 0 ? s / n : 0.0;
}

static SodResult sod(double refine) {
    CaseSpec spec = verify::loadCase("sod.toml");
    for (auto& r : spec.regions) r.spacing /= refine;
    const ExactRiemann exact({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, 1.4);
    SodResult res;
    verify::runTo<1>(spec, {0.2}, [&](const Simulation<1>& sim) {
        const auto& P = sim.particles();
        std::vector<std::size_t> o(P.size());
        std::iota(o.begin(), o.end(), 0);
        std::sort(o.begin(), o.end(), [&](auto a, auto b) { return P.x[a][0] < P.x[b][0]; });
        std::vector<double> x, f, g;
        for (auto a : o) {
            x.push_back(P.x[a][0]);
            f.push_back(P.rho[a]);
            g.push_back(exact.sample((P.x[a][0] - 0.5) / sim.time()).rho);
        }
        res.l1 = verify::l1(x, f, g, 0.0, 1.0);
        res.rhoLeftStar = meanOver(x, f, 0.55, 0.65);
        res.rhoRightStar = meanOver(x, f, 0.73, 0.82);
    });
    const Particles<1> start = setupParticles<1>(spec);
    for (std::size_t a = 0; a < start.size(); ++a) res.onUnitInterval += start.x[a][0] >= 0.0 && start.x[a][0] <= 1.0;
    return res;
}

TEST(Sod, L1DensityErrorAndConvergence) {
    const std::vector<double> refine = {0.25, 0.5, 1.0, 2.0};
    std::vector<double> e;
    std::vector<std::size_t> n;
    SodResult finest;
    for (double r : refine) {
        finest = sod(r);
        e.push_back(finest.l1);
        n.push_back(finest.onUnitInterval);
    }
    for (std::size_t i = 0; i < refine.size(); ++i)
        std::printf("Sod: %5zu particles on [0, 1]  L1(rho) = %.5f\n", n[i], e[i]);
    for (std::size_t i = 1; i < refine.size(); ++i) {
        const double order = std::log(e[i - 1] / e[i]) / std::log(2.0);
        std::printf("Sod: observed order %zu -> %zu: %.2f\n", n[i - 1], n[i], order);
        EXPECT_GT(order, 0.6) << "the error must fall at (about) first order as the resolution rises";
    }
    const ExactRiemann exact({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, 1.4);
    const double rhoL = exact.sample((0.60 - 0.5) / 0.2).rho, rhoR = exact.sample((0.775 - 0.5) / 0.2).rho;
    std::printf("Sod: star plateaus at %zu particles: rho %.5f (exact %.5f), %.5f (exact %.5f)\n", n.back(),
                finest.rhoLeftStar, rhoL, finest.rhoRightStar, rhoR);
    EXPECT_NEAR(finest.rhoLeftStar / rhoL, 1.0, 0.01) << "expanded plateau, left of the contact";
    EXPECT_NEAR(finest.rhoRightStar / rhoR, 1.0, 0.01) << "shocked plateau, right of the contact";
    EXPECT_LE(n[2], 800u);
    EXPECT_LT(e[2], 0.01) << "L1 density error at 800 particles on the unit interval";
}
