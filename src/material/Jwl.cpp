#include "material/Jwl.hpp"

#include <algorithm>
#include <cmath>

namespace blastsph {

Jwl::PressureAndSound Jwl::pressureAndSoundSpeed2(double rho, double e) const {
    const double theta = rho / rho0;
    const double e1 = std::exp(-R1 / theta), e2 = std::exp(-R2 / theta);
    const double p = A * (1.0 - omega * theta / R1) * e1 + B * (1.0 - omega * theta / R2) * e2 + omega * rho * e;
    // d/dtheta of A (1 - w theta/R1) exp(-R1/theta) = A exp(-R1/theta) [ -w/R1 + (1 - w theta/R1) R1/theta^2 ]
    const double dA = A * e1 * (-omega / R1 + (1.0 - omega * theta / R1) * R1 / (theta * theta));
    const double dB = B * e2 * (-omega / R2 + (1.0 - omega * theta / R2) * R2 / (theta * theta));
    const double dpdrho_e = (dA + dB) / rho0 + omega * e;
    const double dpde_rho = omega * rho;
    const double c2 = dpdrho_e + p / (rho * rho) * dpde_rho;
    return {p, std::max(c2, 1e-6 * (A + B) / rho0)};
}

double Jwl::pressure(double rho, double e) const { return pressureAndSoundSpeed2(rho, e).p; }

double Jwl::soundSpeed2(double rho, double e) const { return pressureAndSoundSpeed2(rho, e).c2; }

}  // namespace blastsph
