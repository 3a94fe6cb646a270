// Unit tests of the exact 1D detonation solution (physics.md sections 2-3; Fickett & Davis 1979):
// CJ state from the Rayleigh/Hugoniot tangency for the TNT and emulsion JWL sets, the Taylor wave
// check values of physics.md section 3, the free-surface escape velocity and the rigid-wall
// plateau. Reference numbers are those of physics.md; everything tested is computed.
// Units: SI (Pa, kg/m^3, m/s); V = rho0/rho.
#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <stdexcept>

#include "analysis/ExactDetonation.hpp"

using namespace blastsph;

namespace {

// physics.md section 2 table (Dobratz & Crawford; emulsion set used in blasting simulations).
Jwl tnt() { return {1630.0, 371.2e9, 3.231e9, 4.15, 0.95, 0.30, 7.0e9, 6930.0, 21.0e9}; }
Jwl emulsion() { return {1310.0, 214.4e9, 0.182e9, 4.2, 0.9, 0.15, 4.192e9, 5500.0, 9.9e9}; }

}  // namespace

// |value - ref| <= rel |ref|, reported at the caller's line.
#define EXPECT_REL(value, ref, rel) EXPECT_NEAR((value), (ref), (rel) * std::abs(ref))

TEST(ChapmanJouguet, TntReferenceState) {
    const CjState cj = chapmanJouguet(tnt());
    EXPECT_REL(cj.V, 0.7317, 1e-3);
    EXPECT_REL(cj.rho, 2228.0, 1e-3);
    EXPECT_REL(cj.p, 21.00e9, 1e-3);
    EXPECT_REL(cj.D, 6929.0, 1e-3);
    EXPECT_REL(cj.u, 1859.0, 1e-3);
    EXPECT_REL(cj.c, 5070.0, 1e-3);
    // The CJ point is sonic, c = D - u (the isentrope is tangent to the Hugoniot and the Rayleigh
    // line there).
    EXPECT_REL(cj.c, cj.D - cj.u, 1e-7);
}

TEST(ChapmanJouguet, RayleighLineTangentToHugoniot) {
    for (const Jwl& j : {tnt(), emulsion()}) {
        const CjState cj = chapmanJouguet(j);
        EXPECT_REL(productHugoniotPressure(j, cj.V), rayleighPressure(j, cj.D, cj.V), 1e-12);
        // Same slope: dp_H/dV = -rho0 D^2 (central difference).
        const double h = 1e-5;
        const double slope =
            (productHugoniotPressure(j, cj.V + h) - productHugoniotPressure(j, cj.V - h)) / (2 * h);
        EXPECT_REL(slope, -j.rho0 * cj.D * cj.D, 1e-6);
        // The Hugoniot lies above the CJ Rayleigh line on both sides (D_CJ is the minimum speed).
        for (double dV : {-0.1, -0.03, -0.01, -1e-3, 1e-3, 0.01, 0.03, 0.1}) {
            SCOPED_TRACE(dV);
            const double V = cj.V + dV;
            EXPECT_GT(productHugoniotPressure(j, V), rayleighPressure(j, cj.D, V));
        }
    }
}

TEST(ChapmanJouguet, EmulsionSelfConsistent) {
    const CjState cj = chapmanJouguet(emulsion());
    // the set's nominal D_CJ (4 digits) and P_CJ (2 digits: half the last digit is 0.5%)
    EXPECT_REL(cj.D, 5500.0, 1e-3);
    EXPECT_REL(cj.p, 9.9e9, 5e-3);
}

TEST(ChapmanJouguet, HugoniotStartsAtConstantVolumeBurn) {
    // At V = 1 the Hugoniot is the constant-volume burn state, 8.38 GPa for TNT (physics.md 2).
    EXPECT_REL(productHugoniotPressure(tnt(), 1.0), 8.38e9, 1e-3);
    EXPECT_REL(productHugoniotPressure(tnt(), 1.0), tnt().pressure(1630.0, tnt().e0()), 1e-12);
}

TEST(OverdrivenStates, TntProgramBurnSpeed) {
    // The data file's D = 6930 m/s is 0.65 m/s above the set's own CJ speed (6929.35 m/s): the
    // Rayleigh line cuts the Hugoniot twice. Reference values from an independent scan of
    // p_H(V) - rho0 D^2 (1 - V) on 4e5 points (tools/lagrange_burn.py): 20.627 and 21.384 GPa.
    const Jwl j = tnt();
    const OverdrivenStates s = overdrivenStates(j, 6930.0);
    EXPECT_REL(s.pWeak, 20.627e9, 1e-3);
    EXPECT_REL(s.pStrong, 21.384e9, 1e-3);
    for (double V : {s.Vweak, s.Vstrong})
        EXPECT_REL(productHugoniotPressure(j, V), rayleighPressure(j, 6930.0, V), 1e-9);
    const CjState cj = chapmanJouguet(j);
    EXPECT_LT(s.pWeak, cj.p);
    EXPECT_GT(s.pStrong, cj.p);
    EXPECT_GT(s.Vweak, cj.V);
    EXPECT_LT(s.Vstrong, cj.V);
}

TEST(OverdrivenStates, MergeAtTheCjSpeedAndRejectSlowerOnes) {
    const Jwl j = tnt();
    const CjState cj = chapmanJouguet(j);
    const OverdrivenStates s = overdrivenStates(j, cj.D * (1 + 1e-9));
    EXPECT_REL(s.pWeak, cj.p, 1e-3);
    EXPECT_REL(s.pStrong, cj.p, 1e-3);
    EXPECT_THROW(overdrivenStates(j, 0.99 * cj.D), std::invalid_argument);
}

TEST(TaylorWave, TntCheckValues) {
    const TaylorWave w(tnt(), DetonationEnd::FreeSurface);
    const double D = w.cj().D;
    struct Row { double V, pGPa, u, xiOverD; };
    // physics.md section 3 (3-4 significant digits).
    for (const Row& r : {Row{0.732, 21.00, 1859.0, 1.000}, Row{0.9, 11.43, 870.0, 0.768},
                         Row{1.0, 8.15, 422.0, 0.646}, Row{1.6, 1.76, -1042.0, 0.170},
                         Row{3.0, 0.44, -2045.0, -0.112}}) {
        SCOPED_TRACE(r.V);
        EXPECT_REL(w.isentropePressure(r.V) / 1e9, r.pGPa, 0.01);
        EXPECT_REL(w.velocity(r.V), r.u, 0.01);
        EXPECT_REL((w.velocity(r.V) + w.isentropeSoundSpeed(r.V)) / D, r.xiOverD, 0.01);
    }
}

TEST(TaylorWave, IsentropeThroughCj) {
    const TaylorWave w(tnt(), DetonationEnd::FreeSurface);
    const CjState& cj = w.cj();
    EXPECT_REL(w.isentropePressure(cj.V), cj.p, 1e-12);
    EXPECT_REL(w.isentropeSoundSpeed(cj.V), cj.c, 1e-12);
    // c^2 = -V^2/rho0 dp_s/dV (central difference).
    for (double V : {0.8, 1.5, 4.0}) {
        const double h = 1e-5 * V;
        const double dp = (w.isentropePressure(V + h) - w.isentropePressure(V - h)) / (2 * h);
        EXPECT_REL(w.isentropeSoundSpeed(V), std::sqrt(-V * V / 1630.0 * dp), 1e-6);
    }
}

TEST(TaylorWave, VelocityMatchesIndependentQuadrature) {
    // Composite Simpson in ln V of u = u_CJ - int c dV/V, independent of the s-substitution.
    const TaylorWave w(tnt(), DetonationEnd::FreeSurface);
    const double Va = w.cj().V;
    for (double Vb : {1.2, 10.0, 1000.0}) {
        const int n = 20000;
        const double ya = std::log(Va), h = (std::log(Vb) - ya) / n;
        double sum = w.isentropeSoundSpeed(Va) + w.isentropeSoundSpeed(Vb);
        for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * w.isentropeSoundSpeed(std::exp(ya + i * h));
        EXPECT_REL(w.velocity(Vb), w.cj().u - sum * h / 3.0, 1e-8);
    }
}

TEST(TaylorWave, EscapeVelocityIsLimitOfFan) {
    // For large V, c ~ V^(-w/2), so int_V^inf c/V' dV' -> 2 c(V)/w.
    const TaylorWave w(tnt(), DetonationEnd::FreeSurface);
    for (double V : {1e3, 1e6}) {
        SCOPED_TRACE(V);
        EXPECT_REL(w.escapeVelocity(), w.velocity(V) - 2.0 * w.isentropeSoundSpeed(V) / 0.30, 1e-8);
    }
    EXPECT_LT(w.escapeVelocity(), w.velocity(1e6));
}

TEST(TaylorWave, EscapeVelocitySpecValue) {
    // physics.md section 3 says "about -5.5 km/s for TNT". The integral to V = inf of its own
    // formula converges slowly (c ~ V^(-omega/2)) and gives about -7.47 km/s. The -5.5 km/s is
    // the velocity where the products have thinned to ~1e-3 of rho0 (V ~ 1e3), which is where a
    // particle method sees the gas front; docs/validation.md records the decision.
    const TaylorWave w(tnt(), DetonationEnd::FreeSurface);
    EXPECT_REL(w.velocity(1.0e3), -5500.0, 0.05);
    EXPECT_LT(w.escapeVelocity(), w.velocity(1.0e4));
    // The escape velocity from the JWL isentrope through the CJ point written out here, without
    // TaylorWave: p_s(V) = A e^(-R1 V) + B e^(-R2 V) + C V^-(1+omega), c^2 = -V^2/rho0 dp_s/dV,
    // u_esc = u_CJ - int_{V_CJ}^inf c dV/V (composite Simpson in ln V to 1e8, then the tail
    // 2 c / omega of c ~ V^(-omega/2)).
    const Jwl j = tnt();
    const CjState cj = chapmanJouguet(j);
    const double C = (cj.p - j.A * std::exp(-j.R1 * cj.V) - j.B * std::exp(-j.R2 * cj.V)) * std::pow(cj.V, 1 + j.omega);
    auto c = [&](double V) {
        const double dp = -j.A * j.R1 * std::exp(-j.R1 * V) - j.B * j.R2 * std::exp(-j.R2 * V) -
                          (1 + j.omega) * C * std::pow(V, -(2 + j.omega));
        return std::sqrt(-V * V / j.rho0 * dp);
    };
    const int n = 200000;
    const double ya = std::log(cj.V), yb = std::log(1e8), h = (yb - ya) / n;
    double sum = c(cj.V) + c(1e8);
    for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * c(std::exp(ya + i * h));
    const double escape = cj.u - sum * h / 3.0 - 2.0 * c(1e8) / j.omega;
    EXPECT_REL(w.escapeVelocity(), escape, 1e-4);
    EXPECT_REL(escape, -7467.0, 0.01);  // the figure quoted in docs/validation.md
}

TEST(TaylorWave, SampleFreeSurface) {
    const TaylorWave w(tnt(), DetonationEnd::FreeSurface);
    const CjState& cj = w.cj();
    const double t = 10e-6;
    // Ahead of the front: unreacted explosive at rest.
    const DetonationPoint a = w.sample(1.001 * cj.D * t, t);
    EXPECT_DOUBLE_EQ(a.rho, 1630.0);
    EXPECT_EQ(a.p, 0.0);
    EXPECT_EQ(a.u, 0.0);
    EXPECT_EQ(a.V, 1.0);
    EXPECT_EQ(a.Y, 0.0);
    // Just behind it: the CJ state.
    const DetonationPoint b = w.sample(0.99999 * cj.D * t, t);
    EXPECT_REL(b.p, cj.p, 1e-3);
    EXPECT_REL(b.u, cj.u, 1e-3);
    EXPECT_EQ(b.Y, 1.0);
    // Inside the fan, x/t = u + c and the state is on the isentrope; self-similar in x/t.
    for (double V : {0.9, 1.6, 3.0, 20.0}) {
        SCOPED_TRACE(V);
        const double xi = w.velocity(V) + w.isentropeSoundSpeed(V);
        const DetonationPoint p = w.sample(xi * t, t);
        EXPECT_REL(p.V, V, 1e-9);
        EXPECT_REL(p.rho, 1630.0 / V, 1e-9);
        EXPECT_REL(p.p, w.isentropePressure(V), 1e-8);
        EXPECT_REL(p.u, w.velocity(V), 1e-9);
        const DetonationPoint q = w.sample(3.0 * xi * t, 3.0 * t);
        EXPECT_DOUBLE_EQ(p.p, q.p);
    }
    // Beyond the escape front: vacuum.
    const DetonationPoint v = w.sample(1.01 * w.escapeVelocity() * t, t);
    EXPECT_EQ(v.rho, 0.0);
    EXPECT_EQ(v.p, 0.0);
    EXPECT_EQ(v.u, w.escapeVelocity());
    // Pressure decreases monotonically from the front back to the free surface.
    double prev = cj.p * 1.000001;
    for (double f = 0.999; f > w.escapeVelocity() / cj.D; f -= 0.05) {
        const double p = w.sample(f * cj.D * t, t).p;
        EXPECT_LT(p, prev);
        prev = p;
    }
}

TEST(TaylorWave, RigidWallPlateau) {
    const TaylorWave w(tnt(), DetonationEnd::RigidWall);
    const double D = w.cj().D, t = 5e-6;
    const double Vw = w.wallVolume();
    EXPECT_REL(Vw, 1.116, 3e-3);
    EXPECT_REL(w.isentropePressure(Vw), 5.64e9, 3e-3);
    EXPECT_REL(w.isentropeSoundSpeed(Vw), 3617.0, 3e-3);
    EXPECT_NEAR(w.velocity(Vw), 0.0, 1e-6);
    EXPECT_REL(w.isentropeSoundSpeed(Vw) / D, 0.522, 3e-3);
    // Uniform state at rest for 0 <= x/t < 0.522 D, fan beyond.
    for (double f : {0.0, 0.2, 0.5, 0.52}) {
        const DetonationPoint p = w.sample(f * D * t, t);
        EXPECT_EQ(p.u, 0.0);
        EXPECT_DOUBLE_EQ(p.V, Vw);
        EXPECT_REL(p.p, 5.64e9, 3e-3);
    }
    const DetonationPoint fan = w.sample(0.6 * D * t, t);
    EXPECT_GT(fan.u, 0.0);
    EXPECT_LT(fan.V, Vw);
}
