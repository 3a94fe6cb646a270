// Gather-style pair loops make results independent of the thread count: the small 2D slab and
// the small rock blast run with 1 and 2 OpenMP threads must give bitwise identical particle states,
// also with the gradient correction on.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>

#include "VerifyUtil.hpp"

using namespace blastsph;

namespace {

template <class T>
bool sameBits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

Particles<2> runWithThreads(const CaseSpec& spec, double t, int threads) {
    omp_set_num_threads(threads);
    Simulation<2> sim(spec, setupParticles<2>(spec));
    sim.initialise();
    while (sim.time() < t) sim.step(t - sim.time());
    return sim.particles();
}

void expectIdentical(const std::string& caseName, double t, bool gradientCorrection = false) {
    CaseSpec spec = verify::loadCase(caseName);
    spec.numerics.gradientCorrection = gradientCorrection;
    const Particles<2> one = runWithThreads(spec, t, 1);
    const Particles<2> two = runWithThreads(spec, t, 2);
    EXPECT_TRUE(sameBits(one.id, two.id)) << caseName << ": storage order";
    EXPECT_TRUE(sameBits(one.x, two.x)) << caseName << ": positions";
    EXPECT_TRUE(sameBits(one.v, two.v)) << caseName << ": velocities";
    EXPECT_TRUE(sameBits(one.rho, two.rho)) << caseName << ": densities";
    EXPECT_TRUE(sameBits(one.e, two.e)) << caseName << ": energies";
    EXPECT_TRUE(sameBits(one.burnFraction, two.burnFraction)) << caseName << ": burn fractions";
    EXPECT_TRUE(sameBits(one.S, two.S)) << caseName << ": deviatoric stress";
    EXPECT_TRUE(sameBits(one.damage, two.damage)) << caseName << ": damage";
    EXPECT_TRUE(sameBits(one.plasticStrain, two.plasticStrain)) << caseName << ": plastic strain";
}

}  // namespace

TEST(Threads, SlabIsBitwiseIdenticalFor1And2Threads) { expectIdentical("tnt_slab_2d_small.toml", 4e-6); }

TEST(Threads, RockBlastIsBitwiseIdenticalFor1And2Threads) { expectIdentical("rock_blast_2d_small.toml", 20e-6); }

TEST(Threads, WithGradientCorrectionBitwiseIdenticalFor1And2Threads) {
    expectIdentical("tnt_slab_2d_small.toml", 4e-6, true);
    expectIdentical("rock_blast_2d_small.toml", 20e-6, true);
}
