// Lighting times of a decked charge (sim/DeckedLighting.hpp): the detonation front's first arrival,
// checked against Fermat's principle for a straight interface. In 1D the time is exact: the
// front crosses the deck boundary halfway between two particles, and the link across it is half
// in each explosive. In 2D, a TNT deck below an emulsion deck lit at a point: at a point of the
// emulsion the first arrival is min over the interface point s of |s - x_k| / D_TNT +
// |x - s| / D_emulsion, a one-dimensional minimisation done here by golden-section search; the
// lattice's links place the refraction to within about a spacing. A charge of one explosive keeps
// physics.md's straight line, bitwise.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <variant>

#include <fmt/format.h>

#include "../support/CaseFile.hpp"
#include "io/CaseSpec.hpp"
#include "sim/Setup.hpp"
#include <Eigen/Core>

using namespace blastsph;

namespace {

constexpr double kTntD = 6930.0, kEmulsionD = 5500.0;  // data/explosives: D_CJ

/// A case of two decks of `spacing` in `dim` dimensions: `lower` below y (x in 1D) = 15 mm, `upper`
/// above it, lit at `detonator`.
CaseSpec decked(int dim, const std::string& lower, const std::string& upper, const std::string& detonator,
                const std::string& lowerShape, const std::string& upperShape, double spacing,
                const std::string& more = "") {
    const std::string text = fmt::format(R"([case]
name = "decked"
dimension = {}
end_time = 1e-6

[[material]]
name = "tnt"
file = "data/explosives/tnt.toml"

[[material]]
name = "emulsion"
file = "data/explosives/emulsion.toml"

[[material]]
name = "booster"
file = "data/explosives/tnt.toml"

[[region]]
material = "{}"
spacing = {}
shape = {}

[[region]]
material = "{}"
spacing = {}
shape = {}

[[detonator]]
position = {}
{})", dim, lower, spacing, lowerShape, upper, spacing, upperShape, detonator, more);
    const std::string file = ::testing::TempDir() + "decked_lighting.toml";
    std::ofstream(file) << text;
    return test::readCaseAndRemove(file);
}

double speedOf(const CaseSpec& spec, int material) { return std::get<Jwl>(spec.materials[material].eos).Dcj; }

}  // namespace

TEST(DeckedLighting, OneDimensionalDecksAreLitWhenTheFrontArrives) {
    for (const auto& [lower, upper] : {std::pair{"tnt", "emulsion"}, std::pair{"emulsion", "tnt"}}) {
        const CaseSpec spec = decked(1, lower, upper, "0.0", "{ type = \"segment\", min = 0.0, max = 0.015 }",
                                     "{ type = \"segment\", min = 0.015, max = 0.03 }", 1e-4);
        const Particles<1> P = setupParticles<1>(spec);
        ASSERT_EQ(P.size(), 300u);
        const double D1 = speedOf(spec, std::string(lower) == "tnt" ? 0 : 1);
        const double D2 = speedOf(spec, std::string(upper) == "tnt" ? 0 : 1);
        ASSERT_NE(D1, D2);
        for (std::size_t a = 0; a < P.size(); ++a) {
            const double x = P.x[a][0];
            const double expected = x < 0.015 ? x / D1 : 0.015 / D1 + (x - 0.015) / D2;
            EXPECT_NEAR(P.burnTime[a], expected, 1e-12 * expected + 1e-18) << lower << " below, x = " << x;
        }
        // the old straight line at each particle's own speed was 0.57 us off at the far end
        EXPECT_GT(std::abs(P.burnTime[P.size() - 1] - 0.02995 / D2), 0.5e-6);
    }
}

TEST(DeckedLighting, TwoDimensionalDecksRefractAsFermatsPrincipleSays) {
    const double dx = 2.5e-4;
    const CaseSpec spec = decked(2, "tnt", "emulsion", "[0.0, 0.0]", "{ type = \"box\", min = [-0.01, 0.0], max = [0.01, 0.005] }",
                                 "{ type = \"box\", min = [-0.01, 0.005], max = [0.01, 0.015] }", dx);
    ASSERT_EQ(speedOf(spec, 0), kTntD);
    ASSERT_EQ(speedOf(spec, 1), kEmulsionD);
    const Particles<2> P = setupParticles<2>(spec);
    double worst = 0, straightWorst = 0;
    for (std::size_t a = 0; a < P.size(); ++a) {
        const double x = P.x[a][0], y = P.x[a][1];
        double expected;
        if (y < 0.005) {
            expected = std::hypot(x, y) / kTntD;  // the detonator's own deck: physics.md's straight line
            EXPECT_NEAR(P.burnTime[a], expected, 1e-12 * expected) << x << ", " << y;
            continue;
        }
        // Fermat: the time through the interface point (s, 5 mm) is convex in s; golden-section search
        const auto through = [&](double s) { return std::hypot(s, 0.005) / kTntD + std::hypot(x - s, y - 0.005) / kEmulsionD; };
        double lo = std::min(0.0, x), hi = std::max(0.0, x);
        for (int i = 0; i < 200; ++i) {
            const double m1 = lo + 0.382 * (hi - lo), m2 = lo + 0.618 * (hi - lo);
            if (through(m1) < through(m2)) hi = m2;
            else lo = m1;
        }
        expected = through(0.5 * (lo + hi));
        worst = std::max(worst, std::abs(P.burnTime[a] - expected));
        straightWorst = std::max(straightWorst, std::abs(std::hypot(x, y) / kEmulsionD - expected));
    }
    // within half a spacing's travel at the slower speed (22.7 ns; measured 6.9 ns), where the
    // straight line at the emulsion's own speed is up to 0.41 us off
    EXPECT_LT(worst, 0.5 * dx / kEmulsionD) << "worst " << worst * 1e9 << " ns";
    std::printf("worst %.3f ns, straight line %.1f ns\n", worst * 1e9, straightWorst * 1e9);
    EXPECT_GT(straightWorst, 0.15e-6);
}

// One explosive in two [[material]] tables (to tell a booster from its column in the output) is
// one speed: the straight line, bitwise.
TEST(DeckedLighting, AChargeOfOneExplosiveKeepsTheStraightLine) {
    for (const char* upper : {"tnt", "booster"}) {
        const CaseSpec spec = decked(2, "tnt", upper, "[0.0, 0.0]", "{ type = \"box\", min = [-0.01, 0.0], max = [0.01, 0.005] }",
                                     "{ type = \"box\", min = [-0.01, 0.005], max = [0.01, 0.015] }", 2.5e-4);
        const Particles<2> P = setupParticles<2>(spec);
        for (std::size_t a = 0; a < P.size(); ++a)
            EXPECT_EQ(P.burnTime[a], P.x[a].norm() / kTntD) << upper << ": " << P.x[a].transpose();  // bitwise
    }
}

// A plane detonator lights every deck it meets at once (a review found only the deck beside its
// position lit so, the other 1.8 us late): TNT and emulsion side by side, the plane y = 0 along
// their bottoms. In the emulsion the first arrival is the sooner of its own straight line, y /
// D_emulsion, and the head wave from the faster TNT beside it: min over y' of y' / D_TNT +
// |(s, y - y')| / D_emulsion at a distance s from the boundary (Fermat again). A separate charge
// of one explosive, lit by its own detonator, keeps the straight line bitwise.
TEST(DeckedLighting, APlaneDetonatorLightsEveryDeckItMeets) {
    const double dx = 2.5e-4;
    const CaseSpec spec = decked(2, "tnt", "emulsion", "[0.0, 0.0]\nnormal = [0.0, 1.0]",
                                 "{ type = \"box\", min = [-0.01, 0.0], max = [0.0, 0.015] }",
                                 "{ type = \"box\", min = [0.0, 0.0], max = [0.01, 0.015] }", dx,
                                 "\n[[region]]\nmaterial = \"tnt\"\nspacing = 2.5e-4\n"
                                 "shape = { type = \"box\", min = [0.02, 0.0], max = [0.025, 0.005] }\n"
                                 "\n[[detonator]]\nposition = [0.02, 0.0]\ntime = 1e-6\n");
    const Particles<2> P = setupParticles<2>(spec);
    double worst = 0;
    int separate = 0;
    for (std::size_t a = 0; a < P.size(); ++a) {
        const double x = P.x[a][0], y = P.x[a][1];
        if (x > 0.015) {  // the separate charge
            EXPECT_EQ(P.burnTime[a], 1e-6 + (P.x[a] - Eigen::Vector2d(0.02, 0.0)).norm() / kTntD) << x << ", " << y;
            ++separate;
            continue;
        }
        if (x < 0) {  // the TNT: the plane's straight line
            EXPECT_NEAR(P.burnTime[a], y / kTntD, 1e-12 * y / kTntD) << x << ", " << y;
            continue;
        }
        const auto through = [&](double yp) { return yp / kTntD + std::hypot(x, y - yp) / kEmulsionD; };
        double lo = 0, hi = y;
        for (int i = 0; i < 200; ++i) {
            const double m1 = lo + 0.382 * (hi - lo), m2 = lo + 0.618 * (hi - lo);
            if (through(m1) < through(m2)) hi = m2;
            else lo = m1;
        }
        const double expected = std::min(y / kEmulsionD, through(0.5 * (lo + hi)));
        worst = std::max(worst, std::abs(P.burnTime[a] - expected));
    }
    EXPECT_EQ(separate, 20 * 20);
    std::printf("plane: worst %.3f ns\n", worst * 1e9);
    EXPECT_LT(worst, 0.5 * dx / kEmulsionD) << "worst " << worst * 1e9 << " ns";
}
