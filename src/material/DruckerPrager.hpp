// Drucker-Prager strength of rock for the elasto-plastic response (paper section 2.5; physics.md
// section 4), as in Bui et al. (2008) and Deb & Pramanik (2013), and the rate-dependent uniaxial
// compressive strength of Zhao (2000).
//
// Yield function (tension positive, I1 = tr(sigma) = -3p, J2 = S:S/2):
//   f = alphaPhi I1 + sqrt(J2) - kc
// Calibrations:
//   from cohesion c and friction angle phi (plane-strain match with Mohr-Coulomb):
//     alphaPhi = tan(phi)/sqrt(9 + 12 tan^2 phi),  kc = 3c/sqrt(9 + 12 tan^2 phi)
//   from the uniaxial compressive and tensile strengths sigma_c, sigma_t (both > 0):
//     alphaPhi = (sigma_c - sigma_t)/(sqrt(3)(sigma_c + sigma_t)),
//     kc = 2 sigma_c sigma_t/(sqrt(3)(sigma_c + sigma_t))
//   so that uniaxial compression yields at sigma_c and uniaxial tension at sigma_t.
// Return mapping after the elastic trial update (Bui et al. 2008): past the apex
// (alphaPhi I1 > kc) the normal stresses are shifted to the apex (S = 0, I1 = kc/alphaPhi);
// otherwise, if f > 0, S is scaled by (kc - alphaPhi I1)/sqrt(J2) at fixed pressure.
// Zhao (2000): sigma_c,dyn = sigma_c + Az log10(rate/rate0) for rate > rate0 (rate in Pa/s).
// Units: stresses, c, kc, G, K in Pa; alphaPhi dimensionless; phi in radians; rates in Pa/s.
#pragma once
#include <cmath>

#include "core/Dim.hpp"

namespace blastsph {

struct DruckerPrager {
    double alphaPhi = 0;  ///< pressure sensitivity (dimensionless, >= 0)
    double kc = 0;        ///< cohesion-like constant, Pa

    /// Calibrate from uniaxial compressive and tensile strengths (Pa, both > 0, sigmaC >= sigmaT).
    static DruckerPrager fromStrengths(double sigmaC, double sigmaT);
    /// Calibrate from cohesion c (Pa) and friction angle phi (radians), plane-strain match.
    static DruckerPrager fromCohesionFriction(double c, double phiRadians);

    /// f = alphaPhi I1 + sqrt(J2) - kc of the full stress sigma (Pa); f > 0 is outside.
    double yieldFunction(const Mat3& sigma) const {
        const double I1 = sigma.trace();
        const Mat3 S = sigma - (I1 / 3.0) * Mat3::Identity();
        return alphaPhi * I1 + std::sqrt(0.5 * S.squaredNorm()) - kc;
    }
    /// Same, from the deviatoric stress S and pressure p (sigma = -p I + S).
    double yieldFunction(const Mat3& S, double p) const {
        return alphaPhi * (-3.0 * p) + std::sqrt(0.5 * S.squaredNorm()) - kc;
    }

    /// Return mapping of the trial state sigma = -p I + S (S deviatoric, Pa) onto the yield
    /// surface, in place. Apex region (alphaPhi I1 > kc): S = 0 and p = -kc/(3 alphaPhi);
    /// else if f > 0: S *= (kc - alphaPhi I1)/sqrt(J2); else nothing changes.
    /// Returns the increment of accumulated (equivalent) plastic strain, dimensionless:
    ///   d_eps_p = sqrt(2/3 de:de),  de = dS/(2G) + (dI1/(9K)) I,
    /// with dS = S_trial - S_new and dI1 = I1_trial - I1_new (dI1 != 0 only at the apex);
    /// i.e. the von Mises equivalent of the plastic strain increment tensor
    /// (|dS| sqrt(2/3)/(2G) when only S is scaled). G, K: shear and bulk moduli (Pa).
    double returnMap(Mat3& S, double& p, double G, double K) const;

    /// Surface with the given (e.g. rate-dependent) compressive strength and tensile strength:
    /// fromStrengths(sigmaCdyn, sigmaT). Does not depend on *this; a member for call-site
    /// readability (dp.withCompressiveStrength(zhaoCompressiveStrength(...), sigmaT)).
    DruckerPrager withCompressiveStrength(double sigmaCdyn, double sigmaT) const {
        return fromStrengths(sigmaCdyn, sigmaT);
    }

    /// Uniaxial compressive strength implied by (alphaPhi, kc): kc/(1/sqrt(3) - alphaPhi) (Pa);
    /// +infinity when alphaPhi >= 1/sqrt(3) (no uniaxial compressive failure).
    double uniaxialCompressiveStrength() const;
    /// Uniaxial tensile strength implied by (alphaPhi, kc): kc/(1/sqrt(3) + alphaPhi) (Pa).
    double uniaxialTensileStrength() const;
};

/// Zhao (2000) rate-dependent uniaxial compressive strength (Pa):
/// sigmaC + Az log10(loadingRate/rate0) for loadingRate > rate0, else sigmaC.
/// loadingRate, rate0 in Pa/s (loading rate = E times the effective strain rate); Az in Pa.
/// Defaults: granite, Az = 12.9 MPa, rate0 = 0.05 MPa/s.
inline double zhaoCompressiveStrength(double sigmaC, double loadingRate, double Az = 12.9e6,
                                      double rate0 = 0.05e6) {
    if (!(loadingRate > rate0)) return sigmaC;
    return sigmaC + Az * std::log10(loadingRate / rate0);
}

}  // namespace blastsph
