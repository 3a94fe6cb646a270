// Tests of the JWL product equation of state (material/Jwl.hpp, Eq. 3; physics.md sections 1-2).
#include "material/Jwl.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace blastsph;

namespace {

/// TNT, physics.md section 2 (Dobratz & Crawford).
Jwl tnt() {
    Jwl j;
    j.rho0 = 1630.0;
    j.A = 371.2e9;
    j.B = 3.231e9;
    j.R1 = 4.15;
    j.R2 = 0.95;
    j.omega = 0.30;
    j.E0 = 7.0e9;
    j.Dcj = 6930.0;
    j.Pcj = 21.0e9;
    return j;
}

/// Emulsion, physics.md section 2.
Jwl emulsion() {
    Jwl j;
    j.rho0 = 1310.0;
    j.A = 214.4e9;
    j.B = 0.182e9;
    j.R1 = 4.2;
    j.R2 = 0.9;
    j.omega = 0.15;
    j.E0 = 4.192e9;
    j.Dcj = 5500.0;
    j.Pcj = 9.9e9;
    return j;
}

/// c^2 = (dp/drho)_e + p/rho^2 (dp/de)_rho by central finite differences of pressure().
double fdSoundSpeed2(const Jwl& j, double rho, double e) {
    const double dr = 1e-6 * rho, de = 1e-6 * std::max(std::abs(e), 1e3);
    const double dpdrho = (j.pressure(rho + dr, e) - j.pressure(rho - dr, e)) / (2 * dr);
    const double dpde = (j.pressure(rho, e + de) - j.pressure(rho, e - de)) / (2 * de);
    return dpdrho + j.pressure(rho, e) / (rho * rho) * dpde;
}

}  // namespace

TEST(Jwl, InitialSpecificEnergy) {
    const Jwl j = tnt();
    EXPECT_NEAR(j.e0(), 7.0e9 / 1630.0, 1e-9 * j.e0());
    EXPECT_NEAR(j.e0(), 4.2945e6, 1e2);
}

// physics.md section 2: constant-volume burn of TNT (rho = rho0, e = e0) gives 8.38 GPa.
TEST(Jwl, TntConstantVolumeBurnPressure) {
    const Jwl j = tnt();
    const double p = j.pressure(j.rho0, j.e0());
    EXPECT_NEAR(p / 1e9, 8.38, 0.005);
    // Term by term at theta = 1: A(1 - w/R1)e^-R1 + B(1 - w/R2)e^-R2 + w E0.
    const double ref = 371.2e9 * (1 - 0.30 / 4.15) * std::exp(-4.15) + 3.231e9 * (1 - 0.30 / 0.95) * std::exp(-0.95) +
                       0.30 * 7.0e9;
    EXPECT_NEAR(p, ref, 1e-9 * ref);
}

TEST(Jwl, PressureAtOtherStates) {
    const Jwl j = tnt();
    // theta = 2, e = 0: A(1 - 0.6/4.15)e^-2.075 + B(1 - 0.6/0.95)e^-0.475.
    const double p = j.pressure(2 * j.rho0, 0.0);
    const double ref = 371.2e9 * (1 - 0.6 / 4.15) * std::exp(-2.075) + 3.231e9 * (1 - 0.6 / 0.95) * std::exp(-0.475);
    EXPECT_NEAR(p, ref, 1e-9 * std::abs(ref));
    // Strong expansion: the exponentials vanish and the products behave as an ideal gas w rho e.
    const double rho = 1e-3 * j.rho0, e = 2e6;
    EXPECT_NEAR(j.pressure(rho, e), 0.30 * rho * e, 1e-9 * 0.30 * rho * e);
    // Linear in e with slope w rho.
    EXPECT_NEAR(j.pressure(j.rho0, 2e6) - j.pressure(j.rho0, 1e6), 0.30 * j.rho0 * 1e6, 1e-6 * 0.30 * j.rho0 * 1e6);
}

// physics.md: the CJ state of TNT (rho_CJ = 2228 kg/m^3, P_CJ = 21.00 GPa) lies on the products'
// Hugoniot; the CJ sound speed there is c_CJ = 5070 m/s = D - u_CJ (6929 - 1859).
TEST(Jwl, TntCjSoundSpeed) {
    const Jwl j = tnt();
    const double V = 0.7317, rho = j.rho0 / V;
    // Energy on the Hugoniot: e = e0 + p (1/rho0 - 1/rho) / 2 with p = 21.00 GPa.
    const double e = j.e0() + 0.5 * 21.00e9 * (1.0 / j.rho0 - 1.0 / rho);
    EXPECT_NEAR(j.pressure(rho, e) / 1e9, 21.00, 0.05);
    EXPECT_NEAR(std::sqrt(j.soundSpeed2(rho, e)), 5070.0, 10.0);
}

TEST(Jwl, SoundSpeedMatchesFiniteDifferences) {
    for (const Jwl& j : {tnt(), emulsion()}) {
        for (double theta : {0.05, 0.3, 0.7, 1.0, 1.2, 1.37, 1.6, 2.0}) {
            for (double efrac : {0.1, 0.5, 1.0, 1.5, 3.0}) {
                const double rho = theta * j.rho0, e = efrac * j.e0();
                const double fd = fdSoundSpeed2(j, rho, e);
                if (fd < 1e-3 * (j.A + j.B) / j.rho0) continue;  // below the floor region
                EXPECT_NEAR(j.soundSpeed2(rho, e), fd, 1e-6 * fd)
                    << "rho0 = " << j.rho0 << " theta = " << theta << " e/e0 = " << efrac;
            }
        }
    }
}

TEST(Jwl, SoundSpeedAtInitialState) {
    const Jwl j = tnt();
    const double c2 = j.soundSpeed2(j.rho0, j.e0());
    EXPECT_NEAR(c2, fdSoundSpeed2(j, j.rho0, j.e0()), 1e-6 * c2);
    // A few km/s: between the ideal-gas limit and the CJ value.
    EXPECT_GT(std::sqrt(c2), 2000.0);
    EXPECT_LT(std::sqrt(c2), 6930.0);
}

TEST(Jwl, SoundSpeedIsPositiveEverywhere) {
    const Jwl j = tnt();
    for (double theta = 1e-4; theta < 4.0; theta *= 1.3)
        for (double e : {0.0, 1e3, 1e5, 1e6, 4e6, 1e7}) {
            const double c2 = j.soundSpeed2(theta * j.rho0, e);
            EXPECT_TRUE(std::isfinite(c2));
            EXPECT_GT(c2, 0.0) << "theta = " << theta << " e = " << e;
        }
}
