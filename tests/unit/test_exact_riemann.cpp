// Unit tests of the exact ideal-gas Riemann solver against Toro (2009), Riemann Solvers and
// Numerical Methods for Fluid Dynamics, ch. 4: star values of his Table 4.2 (tests 1-5, gamma 1.4)
// and the sampled Sod solution (his Test 1). Dimensionless units as in Toro.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "analysis/ExactRiemann.hpp"

using blastsph::ExactRiemann;
using blastsph::GasState;

namespace {

constexpr double kGamma = 1.4;

struct ToroCase {
    GasState left, right;
    double pStar, uStar, rhoStarL, rhoStarR;  // Toro Table 4.2
    double lastDigit[4];                      // unit of the last published digit of each value
};

// Published values are rounded: allow 1e-4 relative or half a unit of the last digit, whichever is
// larger (only test 2, p* = 0.00189 and u* = 0.00000, needs the latter).
double tolerance(double ref, double lastDigit) { return std::max(1e-4 * std::abs(ref), 0.5 * lastDigit); }

const ToroCase kToro[5] = {
    {{1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, 0.30313, 0.92745, 0.42632, 0.26557, {1e-5, 1e-5, 1e-5, 1e-5}},
    {{1.0, -2.0, 0.4}, {1.0, 2.0, 0.4}, 0.00189, 0.00000, 0.02185, 0.02185, {1e-5, 1e-5, 1e-5, 1e-5}},
    {{1.0, 0.0, 1000.0}, {1.0, 0.0, 0.01}, 460.894, 19.5975, 0.57506, 5.99924, {1e-3, 1e-4, 1e-5, 1e-5}},
    {{1.0, 0.0, 0.01}, {1.0, 0.0, 100.0}, 46.0950, -6.19633, 5.99242, 0.57511, {1e-4, 1e-5, 1e-5, 1e-5}},
    {{5.99924, 19.5975, 460.894}, {5.99242, -6.19633, 46.0950}, 1691.64, 8.68975, 14.2823, 31.0426,
     {1e-2, 1e-5, 1e-4, 1e-4}},
};

}  // namespace

TEST(ExactRiemann, ToroTable42StarValues) {
    for (int i = 0; i < 5; ++i) {
        SCOPED_TRACE("Toro test " + std::to_string(i + 1));
        const ToroCase& c = kToro[i];
        const ExactRiemann r(c.left, c.right, kGamma);
        const double u = r.starVelocity();
        EXPECT_NEAR(r.starPressure(), c.pStar, tolerance(c.pStar, c.lastDigit[0]));
        EXPECT_NEAR(u, c.uStar, tolerance(c.uStar, c.lastDigit[1]));
        // Star densities either side of the contact, sampled just off xi = u*.
        const double eps = 1e-9 * (1.0 + std::abs(u));
        EXPECT_NEAR(r.sample(u - eps).rho, c.rhoStarL, tolerance(c.rhoStarL, c.lastDigit[2]));
        EXPECT_NEAR(r.sample(u + eps).rho, c.rhoStarR, tolerance(c.rhoStarR, c.lastDigit[3]));
    }
}

TEST(ExactRiemann, SodSampledProfile) {
    const GasState L{1.0, 0.0, 1.0}, R{0.125, 0.0, 0.1};
    const ExactRiemann r(L, R, kGamma);
    const double cL = std::sqrt(kGamma * L.p / L.rho);
    // Undisturbed left of the rarefaction head xi = -cL = -1.18322.
    EXPECT_DOUBLE_EQ(r.sample(-1.19).rho, 1.0);
    // Star region left of the contact (tail at -0.0703, contact at 0.92745).
    EXPECT_NEAR(r.sample(0.0).rho, 0.42632, 0.5e-5);
    EXPECT_NEAR(r.sample(0.9).rho, 0.42632, 0.5e-5);
    // Between contact and shock (shock speed 1.75216 for Sod).
    EXPECT_NEAR(r.sample(1.0).rho, 0.26557, 0.5e-5);
    EXPECT_NEAR(r.sample(1.752).rho, 0.26557, 0.5e-5);
    EXPECT_DOUBLE_EQ(r.sample(1.7525).rho, 0.125);
    // Inside the fan: the state is on the C- characteristic xi = u - c, keeps the left entropy
    // and the left Riemann invariant u + 2c/(gamma - 1) (Toro section 4.4.2).
    for (double xi : {-1.1, -0.8, -0.5, -0.2, -0.08}) {
        SCOPED_TRACE(xi);
        const GasState s = r.sample(xi);
        const double c = std::sqrt(kGamma * s.p / s.rho);
        EXPECT_NEAR(s.u - c, xi, 1e-12);
        EXPECT_NEAR(s.p / std::pow(s.rho, kGamma), L.p / std::pow(L.rho, kGamma), 1e-12);
        EXPECT_NEAR(s.u + 2.0 * c / (kGamma - 1.0), 2.0 * cL / (kGamma - 1.0), 1e-12);
        EXPECT_GT(s.rho, 0.42632);
        EXPECT_LT(s.rho, 1.0);
    }
    // Density decreases monotonically through the fan.
    EXPECT_GT(r.sample(-0.9).rho, r.sample(-0.6).rho);
    EXPECT_GT(r.sample(-0.6).rho, r.sample(-0.3).rho);
}

TEST(ExactRiemann, FarFieldReturnsInitialStates) {
    for (const ToroCase& c : kToro) {
        const ExactRiemann r(c.left, c.right, kGamma);
        const GasState l = r.sample(-1e4), rr = r.sample(1e4);
        EXPECT_DOUBLE_EQ(l.rho, c.left.rho);
        EXPECT_DOUBLE_EQ(l.u, c.left.u);
        EXPECT_DOUBLE_EQ(l.p, c.left.p);
        EXPECT_DOUBLE_EQ(rr.rho, c.right.rho);
        EXPECT_DOUBLE_EQ(rr.u, c.right.u);
        EXPECT_DOUBLE_EQ(rr.p, c.right.p);
    }
}

TEST(ExactRiemann, StarPressureSolvesPressureEquation) {
    // Rankine-Hugoniot across the right shock of Sod: mass flux is the same on both sides.
    const GasState L{1.0, 0.0, 1.0}, R{0.125, 0.0, 0.1};
    const ExactRiemann r(L, R, kGamma);
    const GasState s = r.sample(1.5);
    const double pr = s.p / R.p;
    const double cR = std::sqrt(kGamma * R.p / R.rho);
    const double S = R.u + cR * std::sqrt((kGamma + 1) / (2 * kGamma) * pr + (kGamma - 1) / (2 * kGamma));
    EXPECT_NEAR(R.rho * (R.u - S), s.rho * (s.u - S), 1e-12);
    EXPECT_NEAR(R.rho * (R.u - S) * (R.u - S) + R.p, s.rho * (s.u - S) * (s.u - S) + s.p, 1e-12);
}

TEST(ExactRiemann, VacuumGenerationThrows) {
    // Toro Eq. 4.40: 2(cL + cR)/(gamma - 1) <= uR - uL generates vacuum.
    EXPECT_THROW(ExactRiemann({1.0, -20.0, 0.4}, {1.0, 20.0, 0.4}, kGamma), std::runtime_error);
    EXPECT_NO_THROW(ExactRiemann({1.0, -2.0, 0.4}, {1.0, 2.0, 0.4}, kGamma));
    EXPECT_THROW(ExactRiemann({-1.0, 0.0, 1.0}, {1.0, 0.0, 1.0}, kGamma), std::invalid_argument);
}
