// Exact solution of the Riemann problem for the 1D Euler equations of an ideal (gamma-law) gas,
// p = (gamma - 1) rho e. Used to validate SPH shock tubes (physics.md section 3, last line).
// Literature: E. F. Toro, Riemann Solvers and Numerical Methods for Fluid Dynamics, 3rd ed.
// (Springer 2009), chapter 4: pressure function f_K (Eqs. 4.6-4.8), Newton iteration for p*
// (section 4.3.1, initial guess of section 9.5.1), sampling of the wave pattern (section 4.5).
// Units: any consistent set (SI in blastsph: kg/m^3, m/s, Pa); xi = (x - x0)/t in velocity units.
#pragma once

namespace blastsph {

struct GasState {
    double rho;  ///< density
    double u;    ///< velocity
    double p;    ///< pressure
};

class ExactRiemann {
public:
    /// Solves for the star region. Throws std::invalid_argument unless rho > 0, p > 0, gamma > 1,
    /// and std::runtime_error when the data generate vacuum (Toro Eq. 4.40 violated).
    ExactRiemann(GasState left, GasState right, double gamma);

    /// State at xi = (x - x0)/t, x0 the initial discontinuity.
    GasState sample(double xi) const;

    double starPressure() const { return pStar_; }
    double starVelocity() const { return uStar_; }

private:
    /// f_K(p) and its derivative, Toro Eqs. 4.6-4.7 / 4.37.
    void pressureFunction(double p, const GasState& s, double c, double& f, double& df) const;
    double initialGuess() const;
    GasState sampleLeft(double xi) const;
    GasState sampleRight(double xi) const;

    GasState L_, R_;
    double gamma_, cL_, cR_;
    double pStar_ = 0, uStar_ = 0;
};

}  // namespace blastsph
