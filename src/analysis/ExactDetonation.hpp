// Exact 1D planar detonation of a JWL explosive: Chapman-Jouguet state and the Taylor (centred
// simple) rarefaction behind it, as specified in physics.md section 3; the theoretical solution of
// the paper's section 4.1 (Fig. 5, Fig. 6). Literature: W. Fickett & W. C. Davis, Detonation
// (1979), ch. 2 (CJ tangency, Taylor wave); JWL product isentrope of Lee, Hornig & Kury (1968).
// V = rho0/rho is the relative volume. Units: Pa, kg/m^3, m/s, s, m; E0 in J/m^3 (per initial
// volume). The detonation is lit at x = 0, t = 0 and runs in +x into explosive at rest.
#pragma once
#include "material/Jwl.hpp"

#include <vector>

namespace blastsph {

struct CjState {
    double V;    ///< relative volume rho0/rho
    double rho;  ///< kg/m^3
    double p;    ///< Pa
    double D;    ///< detonation velocity, m/s
    double u;    ///< particle velocity, m/s
    double c;    ///< sound speed on the isentrope through CJ, m/s (equals D - u at tangency)
};

/// Product Hugoniot from (p = 0, V = 1, e0), physics.md section 3 step 1.
double productHugoniotPressure(const Jwl& jwl, double V);
/// Rayleigh line through (p = 0, V = 1) with slope set by D: rho0 D^2 (1 - V).
double rayleighPressure(const Jwl& jwl, double D, double V);
/// CJ point: minimum of D^2 = p_H(V)/(rho0 (1 - V)) (golden section, then the zero of its
/// derivative polished by bisection). Throws std::runtime_error if no minimum exists.
CjState chapmanJouguet(const Jwl& jwl);

/// The two points where the Rayleigh line of a speed D above the set's own D_CJ meets the product
/// Hugoniot (Fickett & Davis ch. 2: the weak and strong points of an overdriven detonation).
/// A program burn at a prescribed D > D_CJ is such a detonation: its steady reaction zone
/// (Y rising from 0 to 1) follows the Rayleigh line from V = 1 down to the weak point; a reactive
/// shock (zero-width zone) would jump to the strong point. At D = D_CJ both are the CJ point.
struct OverdrivenStates {
    double Vweak, pWeak;      ///< larger V, lower pressure
    double Vstrong, pStrong;  ///< smaller V, higher pressure
};
/// Throws std::invalid_argument if D < D_CJ (the line misses the Hugoniot).
OverdrivenStates overdrivenStates(const Jwl& jwl, double D);

enum class DetonationEnd { FreeSurface, RigidWall };

struct DetonationPoint {
    double rho, p, u, V;
    double Y;  ///< burn fraction: 1 for x < D t (also in vacuum), 0 ahead of the front
};

/// Self-similar solution (x/t) of the planar detonation with the Taylor wave behind it.
/// FreeSurface: x < 0 is vacuum; the fan reaches x/t = escapeVelocity(), beyond which
/// sample() returns vacuum {rho 0, p 0, u escapeVelocity(), V +inf, Y 1}.
/// RigidWall: wall at x = 0; the fan ends where u = 0 and a uniform state fills
/// 0 <= x/t <= c_wall; for x < 0 (inside the wall) sample() returns {0, 0, 0, +inf, 0}.
/// Throws std::runtime_error if the isentrope constant C is not positive (no escape velocity).
class TaylorWave {
public:
    TaylorWave(const Jwl& jwl, DetonationEnd end);

    /// State at (x, t). Ahead of x = D t, and everywhere for t <= 0: unreacted
    /// {rho0, 0, 0, 1, 0} (for x >= 0; for x < 0 the vacuum/wall value with u = 0).
    DetonationPoint sample(double x, double t) const;

    const CjState& cj() const { return cj_; }
    /// u at V -> infinity: u_CJ - int_{V_CJ}^{inf} c/V dV.
    double escapeVelocity() const { return uTab_.back(); }
    /// Relative volume of the uniform state at a rigid wall (u = 0); 0 for FreeSurface.
    double wallVolume() const { return Vwall_; }

    /// Isentrope through CJ, p_s(V) = A e^{-R1 V} + B e^{-R2 V} + C V^{-(1+w)}.
    double isentropePressure(double V) const;
    /// c(V) on that isentrope (physics.md section 3 step 2).
    double isentropeSoundSpeed(double V) const;
    /// Particle velocity of the fan, u(V) = u_CJ - int_{V_CJ}^{V} c/V' dV' (any V > 0).
    double velocity(double V) const;

private:
    // The integral is done in s = (V/V_CJ)^(-w/2), which maps [V_CJ, inf) onto (0, 1] with a
    // bounded integrand: int c/V dV = (2/w) int c/s ds.
    double cOverS(double s) const;                 // c(V(s))/s
    double integralS(double s1, double s2) const;  // (2/w) int_{s1}^{s2} c/s ds, Gauss-Legendre
    double volumeAtS(double s) const;
    double velocityAtS(double s) const;
    double characteristicAtS(double s) const;      // x/t = u + c
    double solveS(double target, bool characteristic) const;  // bisection in s on (0, 1]
    DetonationPoint fanPoint(double s) const;

    Jwl jwl_;
    DetonationEnd end_;
    CjState cj_{};
    double C_ = 0;
    std::vector<double> uTab_;  // u at s_k = 1 - k/(size - 1), k = 0 .. size - 1
    double Vwall_ = 0, xiWall_ = 0;  // rigid wall: plateau volume and its extent x/t = c
};

}  // namespace blastsph
