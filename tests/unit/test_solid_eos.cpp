// The rock equation of state (material/SolidEos.hpp), against the Rankine-Hugoniot relations of a
// linear shock law and against finite differences:
//  - linear: p = K mu, bulk modulus K, no dependence on e;
//  - Mie-Grueneisen on its own Hugoniot: a shock of particle speed u_p into rock at rest runs at
//    U_s = c0 + s u_p, compresses it to rho = rho0 U_s/(U_s - u_p), leaves e = u_p^2/2 and
//    p = rho0 U_s u_p (mass, momentum and energy jumps); the EOS must give that p at (rho, e);
//  - its sound speed rho c_b^2 = rho (dp/drho)_e + (p/rho)(dp/de)_rho, by central differences;
//  - at small strain it is the linear EOS with K = rho0 c0^2.
#include <gtest/gtest.h>

#include <cmath>

#include "material/SolidEos.hpp"

using namespace blastsph;

namespace {

SolidEos granite() {
    SolidEos m;
    m.rho0 = 2261.0;
    m.K = 12.98e9;
    m.mieGruneisen = true;
    m.c0 = std::sqrt(m.K / m.rho0);
    m.s = 1.5;
    m.gamma0 = 1.1;
    return m;
}

}  // namespace

TEST(SolidEos, LinearIsKTimesTheCompression) {
    SolidEos m{12.98e9, 2261.0};
    EXPECT_NEAR(m.pressure(2261.0 * 1.01, 1e5), 12.98e9 * 0.01, 1e-3);
    EXPECT_NEAR(m.pressure(2261.0 * 0.99, 0.0), -12.98e9 * 0.01, 1e-3);
    EXPECT_EQ(m.pressure(2261.0 * 1.01, 0.0), m.pressure(2261.0 * 1.01, 1e6));
    EXPECT_EQ(m.bulkModulus(3000.0, 1e6), 12.98e9);
}

TEST(SolidEos, MieGruneisenLiesOnItsHugoniot) {
    const SolidEos m = granite();
    for (double up : {1.0, 10.0, 100.0, 500.0, 1000.0, 2000.0}) {
        const double us = m.c0 + m.s * up;
        const double rho = m.rho0 * us / (us - up);
        const double e = 0.5 * up * up;
        const double pH = m.rho0 * us * up;
        EXPECT_NEAR(m.pressure(rho, e) / pH, 1.0, 1e-12) << "u_p = " << up;
    }
}

TEST(SolidEos, MieGruneisenSoundSpeedIsItsDerivative) {
    const SolidEos m = granite();
    for (double ratio : {0.95, 1.0, 1.05, 1.2, 1.4}) {
        for (double e : {0.0, 1e5, 1e6}) {
            const double rho = m.rho0 * ratio, hr = 1e-6 * rho, he = 1.0;
            const double dpdrho = (m.pressure(rho + hr, e) - m.pressure(rho - hr, e)) / (2 * hr);
            const double dpde = (m.pressure(rho, e + he) - m.pressure(rho, e - he)) / (2 * he);
            const double p = m.pressure(rho, e);
            const double expected = rho * dpdrho + p / rho * dpde;
            EXPECT_NEAR(m.bulkModulus(rho, e) / expected, 1.0, 1e-6) << "rho/rho0 " << ratio << ", e " << e;
        }
    }
}

TEST(SolidEos, MieGruneisenIsLinearAtSmallStrain) {
    const SolidEos m = granite();
    const SolidEos linear{m.K, m.rho0};
    for (double mu : {-1e-5, 1e-5}) {
        const double rho = m.rho0 * (1 + mu);
        EXPECT_NEAR(m.pressure(rho, 0.0) / linear.pressure(rho, 0.0), 1.0, 1e-4) << mu;
    }
    EXPECT_NEAR(m.bulkModulus(m.rho0, 0.0) / m.K, 1.0, 1e-12);
}

// Near and beyond the shock law's pole, mu = 1/(s - 1), the pressure stays finite and keeps
// rising (along its tangent past 0.9 of the pole), with a positive bulk modulus.
TEST(SolidEos, MieGruneisenStaysFiniteNearItsPole) {
    const SolidEos m = granite();
    const double pole = m.rho0 * (1 + 1 / (m.s - 1));
    double last = 0;
    for (double f : {0.5, 0.8, 0.89, 0.9, 0.91, 1.0, 2.0, 5.0}) {
        const double rho = m.rho0 + f * (pole - m.rho0);
        const double p = m.pressure(rho, 0.0);
        EXPECT_TRUE(std::isfinite(p)) << f;
        EXPECT_GT(p, last) << f;
        EXPECT_GT(m.bulkModulus(rho, 0.0), 0.0) << f;
        last = p;
    }
    // continuous at the clamp
    const double at = m.rho0 + 0.9 * (pole - m.rho0);
    EXPECT_NEAR(m.pressure(at * (1 + 1e-9), 0.0) / m.pressure(at * (1 - 1e-9), 0.0), 1.0, 1e-6);
}
