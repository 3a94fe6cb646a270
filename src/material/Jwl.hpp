// Jones-Wilkins-Lee equation of state of detonation products, Eq. 3 of the paper:
//   p = A (1 - w theta/R1) exp(-R1/theta) + B (1 - w theta/R2) exp(-R2/theta) + w rho e,
// theta = rho/rho0, e specific internal energy (J/kg, chemical energy included: e(0) = E0/rho0).
// Sound speed c^2 = (dp/drho)_e + (p/rho^2)(dp/de)_rho (physics.md section 1).
// Units: Pa, kg/m^3, J/kg, J/m^3 (E0), m/s.
#pragma once
#include <string>

namespace blastsph {

struct Jwl {
    double rho0 = 0;   ///< initial (unreacted) density, kg/m^3
    double A = 0;      ///< Pa
    double B = 0;      ///< Pa
    double R1 = 0;
    double R2 = 0;
    double omega = 0;
    double E0 = 0;     ///< chemical energy per unit initial volume, J/m^3
    double Dcj = 0;    ///< detonation velocity, m/s (program burn lighting speed)
    double Pcj = 0;    ///< nominal CJ pressure, Pa (reference only; the exact value is computed)
    /// Bulk modulus of the unreacted explosive, Pa (0 = physics.md's zero-pressure unreacted
    /// explosive). With K_u > 0 a compressed, unburnt part carries p_u = K_u (rho/rho0 - 1) >= 0, and
    /// a partly burnt one p = Y p_JWL + (1 - Y) p_u (docs/design.md, "Unreacted explosive").
    double Ku = 0;

    /// Pressure of the unreacted explosive at rho (no tension).
    double unreactedPressure(double rho) const { return Ku > 0 && rho > rho0 ? Ku * (rho / rho0 - 1.0) : 0.0; }

    /// Initial specific internal energy e0 = E0/rho0.
    double e0() const { return E0 / rho0; }
    struct PressureAndSound {
        double p;   ///< pressure, Pa; may be negative when strongly expanded
        double c2;  ///< squared sound speed, floored at a small positive value
    };
    /// Pressure and squared sound speed of fully reacted products at (rho, e), from one pair of
    /// exponentials.
    PressureAndSound pressureAndSoundSpeed2(double rho, double e) const;
    /// Pressure of fully reacted products at (rho, e); may be negative when strongly expanded.
    double pressure(double rho, double e) const;
    /// Squared sound speed of fully reacted products at (rho, e), floored at a small positive value.
    double soundSpeed2(double rho, double e) const;
};

}  // namespace blastsph
