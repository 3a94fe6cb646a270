// The unreacted explosive's pressure (material/Jwl.hpp unreactedPressure, sim/ParticleState.cpp):
// p = Y p_JWL + (1 - Y) K_u (rho/rho0 - 1)^+ when the explosive has an unreacted bulk modulus K_u,
// p = Y p_JWL (physics.md section 2, Eq. 4) when it has none. A 1D TNT column at 1.05 rho0 whose
// detonator fires only at t = 1 s (so Y = 0 throughout) is set up and its state evaluated once.
#include <gtest/gtest.h>

#include <string>
#include <variant>

#include "io/CaseSpec.hpp"
#include "../support/CaseFile.hpp"
#include "sim/Setup.hpp"
#include "sim/Simulation.hpp"

using namespace blastsph;

namespace {

CaseSpec unlitColumn(double Ku, double compression) {
    CaseSpec spec = readCase(std::string(BLASTSPH_SOURCE_DIR) + "/tests/verification/cases/tnt_1d_short.toml");
    std::get<Jwl>(spec.materials[0].eos).Ku = Ku;
    spec.regions[0].density = compression * spec.materials[0].rho0;
    spec.detonators[0].time = 1.0;  // not lit during the test
    return spec;
}

/// Pressure of the particle at the middle of the column after the initial state evaluation.
double midPressure(const CaseSpec& spec, double& burnFraction) {
    Simulation<1> sim(spec, setupParticles<1>(spec));
    sim.initialise();
    const auto& P = sim.particles();
    const std::size_t a = P.size() / 2;
    burnFraction = P.burnFraction[a];
    return P.p[a];
}

}  // namespace

TEST(UnreactedExplosive, ZeroPressureWithoutBulkModulus) {
    double Y = -1;
    EXPECT_EQ(midPressure(unlitColumn(0.0, 1.05), Y), 0.0);
    EXPECT_EQ(Y, 0.0);
}

TEST(UnreactedExplosive, LinearPressureWhenCompressed) {
    double Y = -1;
    const double Ku = 9.3e9;
    EXPECT_NEAR(midPressure(unlitColumn(Ku, 1.05), Y), Ku * 0.05, 1e-6 * Ku * 0.05);
    EXPECT_EQ(Y, 0.0);
}

TEST(UnreactedExplosive, NoTensionWhenExpanded) {
    double Y = -1;
    EXPECT_EQ(midPressure(unlitColumn(9.3e9, 0.95), Y), 0.0);
}

TEST(UnreactedExplosive, BulkModulusReadFromTheCase) {
    const std::string dir = ::testing::TempDir();
    const std::string file = dir + "/unreacted_case.toml";
    FILE* f = std::fopen(file.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fprintf(f, "[case]\nname = \"u\"\ndimension = 1\nend_time = 1e-6\n"
                    "[[material]]\nname = \"tnt\"\nfile = \"%s/data/explosives/tnt.toml\"\nunreacted_bulk_modulus = 9.3e9\n"
                    "[[region]]\nmaterial = \"tnt\"\nspacing = 1e-4\nh_factor = 2.0\n"
                    "shape = { type = \"segment\", min = 0.0, max = 0.01 }\n"
                    "[[detonator]]\nposition = 0.0\n",
                 BLASTSPH_SOURCE_DIR);
    std::fclose(f);
    const CaseSpec spec = blastsph::test::readCaseAndRemove(file);
    EXPECT_EQ(std::get<Jwl>(spec.materials[0].eos).Ku, 9.3e9);
}

// The run's warning for a charge squeezed before it fires (Simulation::squeezedUnburntExplosive, a
// review's delayed two-hole bench: the second charge reached 1.9 rho0 with no pressure of its own):
// an unlit column whose middle particle is compressed to 1.15 times its set-up density is named,
// with the key that cures it; one with a bulk modulus, or compressed by less than the ratio, is
// not, and neither is a column set up at 1.15 rho0 (its own initial density).
TEST(UnreactedExplosive, ACompressedUnlitChargeIsNamedInAWarning) {
    auto warning = [](double Ku, double compression) {
        const CaseSpec spec = unlitColumn(Ku, 1.0);
        Simulation<1> sim(spec, setupParticles<1>(spec));
        sim.initialise();
        auto& P = sim.particles();
        P.rho[P.size() / 2] *= compression;
        return sim.squeezedUnburntExplosive(1.1);
    };
    {
        const CaseSpec pressed = unlitColumn(0.0, 1.15);
        Simulation<1> sim(pressed, setupParticles<1>(pressed));
        sim.initialise();
        EXPECT_EQ(sim.squeezedUnburntExplosive(1.1), "");
    }
    const std::string w = warning(0.0, 1.15);
    EXPECT_NE(w.find("compressed to 1.15 times its initial density"), std::string::npos) << w;
    EXPECT_NE(w.find("material 'tnt'"), std::string::npos) << w;
    EXPECT_NE(w.find("give the material unreacted_bulk_modulus"), std::string::npos) << w;
    EXPECT_EQ(warning(5e9, 1.15), "");
    EXPECT_EQ(warning(0.0, 1.05), "");
}
