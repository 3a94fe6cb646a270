// Drucker-Prager yield function, calibrations and return mapping (Bui et al. 2008; Deb &
// Pramanik 2013; physics.md section 4). See DruckerPrager.hpp for the formulas. Units: Pa.
#include "material/DruckerPrager.hpp"

#include <limits>
#include <numbers>
#include <stdexcept>

namespace blastsph {

namespace {
const double kInvSqrt3 = 1.0 / std::sqrt(3.0);
}

DruckerPrager DruckerPrager::fromStrengths(double sigmaC, double sigmaT) {
    if (!(sigmaC > 0.0) || !(sigmaT > 0.0))
        throw std::invalid_argument("Drucker-Prager: compressive and tensile strengths must be > 0");
    const double s3 = std::sqrt(3.0) * (sigmaC + sigmaT);
    return {(sigmaC - sigmaT) / s3, 2.0 * sigmaC * sigmaT / s3};
}

DruckerPrager DruckerPrager::fromCohesionFriction(double c, double phiRadians) {
    if (!(c >= 0.0) || !(phiRadians >= 0.0) || !(phiRadians < 0.5 * std::numbers::pi))
        throw std::invalid_argument("Drucker-Prager: need c >= 0 and 0 <= phi < pi/2");
    const double t = std::tan(phiRadians);
    const double d = std::sqrt(9.0 + 12.0 * t * t);
    return {t / d, 3.0 * c / d};
}

double DruckerPrager::uniaxialCompressiveStrength() const {
    const double den = kInvSqrt3 - alphaPhi;
    return den > 0.0 ? kc / den : std::numeric_limits<double>::infinity();
}

double DruckerPrager::uniaxialTensileStrength() const { return kc / (kInvSqrt3 + alphaPhi); }

double DruckerPrager::returnMap(Mat3& S, double& p, double G, double K) const {
    const double I1 = -3.0 * p;
    const double sqrtJ2 = std::sqrt(0.5 * S.squaredNorm());
    double dI1 = 0.0;
    double dSnorm2 = 0.0;  // |dS|^2
    if (alphaPhi > 0.0 && alphaPhi * I1 > kc) {
        // Apex (tension cracking) region: shift the normal stresses to the apex, S = 0.
        const double I1apex = kc / alphaPhi;
        dI1 = I1 - I1apex;
        dSnorm2 = S.squaredNorm();
        S.setZero();
        p = -I1apex / 3.0;
    } else {
        const double f = alphaPhi * I1 + sqrtJ2 - kc;
        if (!(f > 0.0) || !(sqrtJ2 > 0.0)) return 0.0;
        const double r = (kc - alphaPhi * I1) / sqrtJ2;  // in [0, 1)
        dSnorm2 = (1.0 - r) * (1.0 - r) * S.squaredNorm();
        S *= r;
    }
    // Plastic strain increment de = dS/(2G) + (dI1/(9K)) I (dev. and vol. parts orthogonal):
    // de:de = |dS|^2/(4G^2) + 3 (dI1/(9K))^2.
    const double ev = dI1 != 0.0 ? dI1 / (9.0 * K) : 0.0;
    const double dede = dSnorm2 / (4.0 * G * G) + 3.0 * ev * ev;
    return std::sqrt(2.0 / 3.0 * dede);
}

}  // namespace blastsph
