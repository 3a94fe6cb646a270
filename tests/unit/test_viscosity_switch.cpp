// The Morris-Monaghan viscosity switch (Eq. 24; physics.md section 1): alpha is clamped to
// [alpha*, alpha_max] wherever it is used, including the predicted full-step value at which the
// leapfrog evaluates the next rates (sim/Simulation.cpp kickDrift).
// A 1D ideal-gas column under uniform strong compression (v = -k (x - 1/2), k far above the
// switch's decay rate l c / h) drives dalpha/dt > 0 everywhere inside. With alpha starting at
// alpha_max = 1, the clamped switch keeps alpha = 1 exactly, so the rates after one step must be
// those of a constant alpha = 1 (switch off), bit for bit, away from the free ends.
#include <gtest/gtest.h>

#include <string>

#include "GasColumn.hpp"
#include "io/CaseSpec.hpp"
#include "sim/Setup.hpp"
#include "sim/Simulation.hpp"

using namespace blastsph;

namespace {

CaseSpec compressedColumn(bool viscositySwitch) {
    return test::gasColumn("viscosity_switch", std::string("viscosity_switch = ") + (viscositySwitch ? "true" : "false") +
                                                   "\nalpha_initial = 1.0\nalpha_max = 1.0\n");
}

Particles<1> compressing(const CaseSpec& spec) {
    Particles<1> P = setupParticles<1>(spec);
    for (std::size_t a = 0; a < P.size(); ++a) P.v[a][0] = -50.0 * (P.x[a][0] - 0.5);  // -div v = 50 /s
    return P;
}

}  // namespace

TEST(ViscositySwitch, PredictedAlphaIsClampedToAlphaMax) {
    const CaseSpec specOn = compressedColumn(true), specOff = compressedColumn(false);
    Simulation<1> on(specOn, compressing(specOn)), off(specOff, compressing(specOff));
    on.initialise();
    off.initialise();
    const auto& A = on.particles();
    const auto& B = off.particles();
    // the switch is driven up inside: dalpha/dt > 0 (decay rate l c / h ~ 16 /s < 50 /s)
    std::size_t driven = 0, compared = 0;
    for (std::size_t a = 0; a < A.size(); ++a)
        if (A.x[a][0] > 0.1 && A.x[a][0] < 0.9) driven += A.dalphadt[a] > 0;
    ASSERT_GT(driven, 70u) << "the test's compression does not drive the switch";
    on.step(1.0);
    off.step(1.0);
    ASSERT_EQ(on.time(), off.time());
    for (std::size_t a = 0; a < A.size(); ++a) {
        EXPECT_GE(A.alpha[a], 0.1);
        EXPECT_LE(A.alpha[a], 1.0);
        if (A.x[a][0] < 0.1 || A.x[a][0] > 0.9) continue;  // the free ends expand: alpha decays there
        ++compared;
        EXPECT_EQ(A.alpha[a], 1.0) << "particle " << a;
        EXPECT_EQ(A.dvdt[a][0], B.dvdt[a][0]) << "particle " << a << " at x = " << A.x[a][0]
                                              << ": rates evaluated with alpha above alpha_max";
        EXPECT_EQ(A.dedt[a], B.dedt[a]) << "particle " << a;
    }
    EXPECT_GT(compared, 70u);
}
