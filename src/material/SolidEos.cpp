// Rock equation of state: linear or Mie-Grueneisen (see SolidEos.hpp for the formulas).
#include "material/SolidEos.hpp"

#include <algorithm>

namespace blastsph {

namespace {

/// The Hugoniot term f(mu) = rho0 c0^2 mu [1 + (1 - Gamma0/2) mu] / [1 - (s - 1) mu]^2 (mu >= 0;
/// rho0 c0^2 mu below) and its derivative df/dmu. Beyond kPoleFraction of the pole it continues
/// along its tangent there, so that it stays finite and still resists compression.
void hugoniotTerm(const SolidEos& m, double mu, double& f, double& dfdmu) {
    const double k = m.rho0 * m.c0 * m.c0;
    if (mu < 0) {
        f = k * mu;
        dfdmu = k;
        return;
    }
    const double clamp = m.s > 1 ? SolidEos::kPoleFraction / (m.s - 1) : mu;
    const double at = std::min(mu, clamp);
    const double a = 1.0 - 0.5 * m.gamma0;
    const double num = at * (1.0 + a * at), den = 1.0 - (m.s - 1.0) * at;
    f = k * num / (den * den);
    dfdmu = k * ((1.0 + 2.0 * a * at) * den + 2.0 * (m.s - 1.0) * num) / (den * den * den);
    if (mu > at) f += dfdmu * (mu - at);
}

}  // namespace

double SolidEos::pressure(double rho, double e) const {
    const double mu = rho / rho0 - 1.0;
    if (!mieGruneisen) return K * mu;
    double f = 0, dfdmu = 0;
    hugoniotTerm(*this, mu, f, dfdmu);
    return f + gamma0 * rho0 * e;
}

double SolidEos::bulkModulus(double rho, double e) const {
    if (!mieGruneisen) return K;
    double f = 0, dfdmu = 0;
    hugoniotTerm(*this, rho / rho0 - 1.0, f, dfdmu);
    const double p = f + gamma0 * rho0 * e;
    // rho [(dp/drho)_e + (p/rho^2)(dp/de)_rho], (dp/drho)_e = dfdmu / rho0, (dp/de)_rho = Gamma0 rho0
    return std::max(rho * dfdmu / rho0 + p * gamma0 * rho0 / rho, 0.0);
}

}  // namespace blastsph
