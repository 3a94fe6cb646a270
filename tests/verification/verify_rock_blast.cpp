// Blast design features: charges lit only by their own detonators (delays), joints weakening
// the flaws in their band, and the measurable effect of a joint on the damage.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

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

TEST(BlastDesign, OpenJointStartsFullyDamaged) {
    CaseSpec spec = verify::loadCase("rock_joint_2d.toml");
    spec.joints[0].initialDamage = 1.0;
    const Particles<2> P = setupParticles<2>(spec);
    for (std::size_t a = 0; a < P.size(); ++a) {
        const bool inBand = std::abs(P.x[a][0] - 0.02) <= 0.5e-3 * (1 + 1e-9) && P.material[a] == 0;
        EXPECT_EQ(P.damage[a], inBand ? 1.0 : 0.0) << "particle at x = " << P.x[a][0];
    }
}

TEST(BlastDesign, JointBandDamagesNoLessThanIntactRock) {
    // Mean damage of the rock in the band |x - 20 mm| < 0.6 mm, |y| < 40 mm while the outgoing wave
    // crosses it (it reaches the band at about 6 us) and after: the weakened band never lags the
    // same band without the joint (0.005 allows for the runs' different time steps) and is ahead
    // of it at 17.7 us. (Beyond the band the joint has no measurable effect: docs/validation.md.)
    const std::vector<double> times = {7e-6, 8e-6, 10e-6, 12e-6, 17.7e-6};
    auto bandDamage = [&](const std::string& file) {
        CaseSpec spec = verify::loadCase(file);
        std::vector<double> mean;
        verify::runTo<2>(spec, times, [&](const Simulation<2>& sim) {
            const auto& P = sim.particles();
            double sum = 0;
            int n = 0;
            for (std::size_t a = 0; a < P.size(); ++a)
                if (P.material[a] == 0 && std::abs(P.x[a][0] - 0.02) < 0.6e-3 && std::abs(P.x[a][1]) < 0.04) {
                    sum += P.damage[a];
                    ++n;
                }
            mean.push_back(sum / n);
        });
        return mean;
    };
    const auto intact = bandDamage("rock_blast_2d_small.toml"), jointed = bandDamage("rock_joint_2d.toml");
    ASSERT_EQ(intact.size(), times.size());
    ASSERT_EQ(jointed.size(), times.size());
    for (std::size_t k = 0; k < times.size(); ++k) {
        std::printf("joint band mean damage at %.1f us: %.3f without the joint, %.3f with it\n", times[k] * 1e6,
                    intact[k], jointed[k]);
        EXPECT_GE(jointed[k], intact[k] - 0.005) << "at " << times[k];
    }
    EXPECT_GT(jointed.back(), intact.back()) << "at 17.7 us";
}
