// Sod's shock tube against the exact Riemann solution (Toro 2009, ch. 4): gamma = 1.4,
// (1, 0, 1) | (0.125, 0, 0.1), t = 0.2. L1 density error on [0, 1] below 0.01 at 800 particles on
// the unit interval, and falling as the resolution rises (observed order reported).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "VerifyUtil.hpp"
#include "analysis/ExactRiemann.hpp"

using namespace blastsph;

static double sodL1(double particlesPerUnit) {
    CaseSpec spec = verify::loadCase("sod.toml");
    for (auto& r : spec.regions) r.spacing = 1.0 / particlesPerUnit;
    const ExactRiemann exact({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, 1.4);
    double err = -1;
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
        err = verify::l1(x, f, g, 0.0, 1.0);
    });
    return err;
}

TEST(Sod, L1DensityErrorAndConvergence) {
    const std::vector<double> n = {200, 400, 800, 1600};
    std::vector<double> e;
    for (double k : n) e.push_back(sodL1(k));
    for (std::size_t i = 0; i < n.size(); ++i) std::printf("Sod: %5.0f particles/unit  L1(rho) = %.5f\n", n[i], e[i]);
    for (std::size_t i = 1; i < n.size(); ++i) {
        std::printf("Sod: observed order %.0f -> %.0f: %.2f\n", n[i - 1], n[i], std::log(e[i - 1] / e[i]) / std::log(2.0));
        EXPECT_LT(e[i], e[i - 1]) << "error must fall as resolution rises";
    }
    EXPECT_LT(e[2], 0.01) << "L1 density error at 800 particles on the unit interval";
}
