#include "material/Jwl.hpp"

#include <algorithm>
#include <cmath>

namespace blastsph {

double Jwl::pressure(double rho, double e) const {
    const double theta = rho / rho0;
    return A * (1.0 - omega * theta / R1) * std::exp(-R1 / theta) +
           B * (1.0 - omega * theta / R2) * std::exp(-R2 / theta) + omega * rho * e;
}

double Jwl::soundSpeed2(double rho, double e) const {
    const double theta = rho / rho0;
    const double e1 = std::exp(-R1 / theta), e2 = std::exp(-R2 / theta);
    // d/dtheta of A (1 - w theta/R1) exp(-R1/theta) = A exp(-R1/theta) [ -w/R1 + (1 - w theta/R1) R1/theta^2 ]
    const double dA = A * e1 * (-omega / R1 + (1.0 - omega * theta / R1) * R1 / (theta * theta));
    const double dB = B * e2 * (-omega / R2 + (1.0 - omega * theta / R2) * R2 / (theta * theta));
    const double dpdrho_e = (dA + dB) / rho0 + omega * e;
    const double dpde_rho = omega * rho;
    const double p = pressure(rho, e);
    const double c2 = dpdrho_e + p / (rho * rho) * dpde_rho;
    return std::max(c2, 1e-6 * (A + B) / rho0);
}

}  // namespace blastsph
