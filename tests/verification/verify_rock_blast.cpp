// Blast design features: charges lit only by their own detonators (delays), joints weakening
// the flaws in their band, and the measurable effect of a joint on the damage.
#include <gtest/gtest.h>

#include <cmath>

#include "VerifyUtil.hpp"

using namespace blastsph;

TEST(BlastDesign, EachDetonatorLightsOnlyItsOwnCharge) {
    const CaseSpec spec = verify::loadCase("two_holes_delay.toml");
    const Particles<2> P = setupParticles<2>(spec);
    const double D = std::get<Jwl>(spec.materials[1].eos).Dcj;
    int holeA = 0, holeB = 0;
    for (std::size_t a = 0; a < P.size(); ++a) {
        if (P.material[a] != 1) { EXPECT_TRUE(std::isinf(P.burnTime[a])); continue; }
        const bool inB = P.x[a][0] > 0;
        const Vec3 det = inB ? Vec3(0.015, 0, 0) : Vec3(-0.015, 0, 0);
        const double expected = (inB ? 25e-6 : 0.0) + (embed<2>(P.x[a]) - det).norm() / D;
        EXPECT_NEAR(P.burnTime[a], expected, 1e-15);  // not lit across the rock by the other detonator
        (inB ? holeB : holeA)++;
    }
    EXPECT_GT(holeA, 100);
    EXPECT_EQ(holeA, holeB);
}

TEST(BlastDesign, JointWeakensTheFlawsOfItsBand) {
    const CaseSpec spec = verify::loadCase("rock_joint_2d.toml");
    const Particles<2> P = setupParticles<2>(spec);
    int weak = 0;
    for (std::size_t a = 0; a < P.size(); ++a) {
        const bool inBand = std::abs(P.x[a][0] - 0.02) <= 0.5e-3 * (1 + 1e-9) && P.material[a] == 0;
        EXPECT_EQ(P.flawStrength[a], inBand ? 0.1 : 1.0) << "particle at x = " << P.x[a][0];
        weak += inBand;
    }
    EXPECT_EQ(weak, 200) << "two lattice columns of 100 particles straddle the joint line";
}

TEST(BlastDesign, JointDamagesEarlierThanIntactRock) {
    auto bandDamage = [](const std::string& file) {
        CaseSpec spec = verify::loadCase(file);
        double mean = 0;
        verify::runTo<2>(spec, {17.7e-6}, [&](const Simulation<2>& sim) {
            const auto& P = sim.particles();
            int n = 0;
            for (std::size_t a = 0; a < P.size(); ++a)
                if (P.material[a] == 0 && std::abs(P.x[a][0] - 0.02) < 0.6e-3 && std::abs(P.x[a][1]) < 0.04) {
                    mean += P.damage[a];
                    ++n;
                }
            mean /= n;
        });
        return mean;
    };
    const double intact = bandDamage("rock_blast_2d_small.toml"), jointed = bandDamage("rock_joint_2d.toml");
    std::printf("joint band mean damage at 17.7 us: %.3f without the joint, %.3f with it\n", intact, jointed);
    EXPECT_GT(jointed, intact + 0.05);
}
