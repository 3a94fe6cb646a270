// Equation of state of rock (physics.md section 4, "Pressure from an equation of state: linear
// p = K(rho/rho0 - 1) by default (Mie-Grueneisen as an option)"). With mu = rho/rho0 - 1:
//   linear:         p = K mu                                   (no dependence on e)
//   Mie-Grueneisen: p = rho0 c0^2 mu [1 + (1 - Gamma0/2) mu] / [1 - (s - 1) mu]^2 + Gamma0 rho0 e
//                   for mu >= 0, and p = rho0 c0^2 mu + Gamma0 rho0 e for mu < 0:
//                   the Hugoniot of a linear shock law U_s = c0 + s u_p as the reference curve,
//                   with Gamma rho = Gamma0 rho0 (the form of LS-DYNA's and AUTODYN's shock EOS).
// The bulk modulus K_b = rho c_b^2, c_b^2 = (dp/drho)_e + (p/rho^2)(dp/de)_rho, sets the rock's
// sound speed c = sqrt((K_b + 4G/3)/rho) (Eq. 32); for the linear EOS it is K, as physics.md's
// c = sqrt((K + 4G/3)/rho). Units: Pa, kg/m^3, J/kg, m/s.
#pragma once

namespace blastsph {

struct SolidEos {
    double K = 0;     ///< bulk modulus of the linear EOS, Pa
    double rho0 = 0;  ///< reference density, kg/m^3
    bool mieGruneisen = false;
    double c0 = 0;      ///< Mie-Grueneisen: bulk sound speed, m/s (the U_s intercept)
    double s = 0;       ///< Mie-Grueneisen: slope of U_s(u_p)
    double gamma0 = 0;  ///< Mie-Grueneisen: Grueneisen coefficient at rho0

    /// Beyond this fraction of the Hugoniot's pole mu = 1/(s - 1) the pressure continues along its
    /// tangent (the shock law is a fit, not valid up to its pole; keeps p finite and rising).
    static constexpr double kPoleFraction = 0.9;

    double pressure(double rho, double e) const;
    double bulkModulus(double rho, double e) const;  ///< K_b = rho c_b^2
};

}  // namespace blastsph
