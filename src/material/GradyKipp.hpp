// Tensile damage of rock: Grady & Kipp (1980) fracture model with Weibull flaws, in the
// particle form of Melosh, Ryan & Asphaug (1992) and Benz & Asphaug (1995); physics.md
// section 4 ("tensile damage", "Weibull defaults").
//
// Weibull flaw density: n(eps) = k eps^m flaws per unit volume with activation strain <= eps.
// Default calibration: a reference volume Vref fails at the tensile strength sigma_t:
//   k Vref (sigma_t/E)^m = 1  ->  k = 1/(Vref (sigma_t/E)^m)      (m = 9, Vref = 5e-5 m^3).
// Flaw assignment (Benz & Asphaug 1995): flaw j = 1, 2, ... gets the activation strain
//   eps_j = (j/(k V_total))^(1/m)
// and goes to a uniformly random particle, until every particle holds at least one flaw
// (about N ln N flaws in all; optionally until each holds at least minFlaws, Spheral's
// minFlawsPerNode). Seeded std::mt19937_64 (its output sequence is fixed by the C++
// standard) mapped to [0, N) by Lemire's unbiased multiply-and-reject, so the assignment is
// reproducible on every platform. A particle's flaws come in increasing j and so are sorted.
// Activation: local strain eps = sigma1/E, sigma1 the largest principal stress of the
// undamaged stress; n_act = number of the particle's flaws with eps_j <= eps.
// Growth (Benz & Asphaug 1995): d(D^(1/3))/dt = n_act c_g/R_s, c_g = 0.4 c_l (c_l the
// longitudinal wave speed), R_s the particle radius (h) -- physics.md's law, the default. Option
// CrackGrowth::CubeRoot: d(D^(1/3))/dt = n_act^(1/3) c_g/R_s, so that D = n_act (c_g t/R_s)^3 for
// flaws of one age, the sum of crack volumes of Grady & Kipp (1980); with it D grows as
// rate^m t^(m+3) and the dynamic strength as rate^(3/(m+3)) (docs/design.md "Crack growth law").
// D in [0, 1], never decreasing, and D <= n_act/n_tot (n_tot the particle's flaw count), so
// that a particle fails fully only when all its flaws are active (SolidModel::damageCap, on by
// default; off, D <= 1 only: the Grady-Kipp continuum limit).
// Units: k in m^-3, m dimensionless, volumes m^3, E and stresses Pa, speeds m/s, R_s m, t s.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "core/Dim.hpp"

namespace blastsph {

/// Weibull flaw distribution n(eps) = k eps^m per unit volume.
struct Weibull {
    double k = 0;  ///< m^-3
    double m = 0;  ///< Weibull modulus (dimensionless)

    /// k from k Vref (sigmaT/E)^m = 1 (sigmaT, E in Pa; Vref in m^3).
    static Weibull fromStrength(double m, double sigmaT, double E, double Vref);

    /// Activation strain of flaw j (j = 1, 2, ...) in a body of volume Vtotal (m^3):
    /// eps_j = (j/(k Vtotal))^(1/m).
    double activationStrain(std::uint64_t j, double Vtotal) const {
        return std::pow(static_cast<double>(j) / (k * Vtotal), 1.0 / m);
    }
};

/// Flaws of every particle in CSR layout: the activation strains of particle i are
/// strains()[offsets()[i] .. offsets()[i+1]), sorted ascending.
/// Flaws one table may hold (8 bytes each, plus 4 while assigning): min_flaws is checked
/// against it when the case is set up.
inline constexpr double kMaxFlaws = 5e8;

class FlawTable {
public:
    FlawTable() = default;
    /// Build from CSR arrays (e.g. read back from a file). offsets.size() = N + 1, offsets[0] = 0,
    /// non-decreasing, offsets[N] = strains.size(); each particle's strains sorted ascending.
    /// Throws std::invalid_argument otherwise.
    FlawTable(std::vector<std::size_t> offsets, std::vector<double> strains);

    /// Benz & Asphaug (1995) assignment to nParticles particles of a body of volume Vtotal (m^3),
    /// continued until every particle holds at least minFlaws flaws.
    static FlawTable assign(std::size_t nParticles, double Vtotal, const Weibull& w,
                            std::uint64_t seed, int minFlaws = 1);

    std::size_t numParticles() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
    std::size_t totalFlaws() const { return strains_.size(); }
    /// n_tot of particle i.
    int flawCount(std::size_t i) const { return static_cast<int>(offsets_[i + 1] - offsets_[i]); }
    /// Smallest activation strain of particle i (+inf if it has no flaws).
    double minActivationStrain(std::size_t i) const {
        return flawCount(i) > 0 ? strains_[offsets_[i]] : std::numeric_limits<double>::infinity();
    }
    /// Sorted activation strains of particle i.
    std::span<const double> activationStrains(std::size_t i) const {
        return {strains_.data() + offsets_[i], strains_.data() + offsets_[i + 1]};
    }
    /// n_act: number of flaws of particle i with eps_j <= eps (binary search).
    int activeFlaws(std::size_t i, double eps) const {
        const double* b = strains_.data() + offsets_[i];
        const double* e = strains_.data() + offsets_[i + 1];
        if (b == e || eps < *b) return 0;  // common case: below the weakest flaw
        return static_cast<int>(std::upper_bound(b, e, eps) - b);
    }

    const std::vector<std::size_t>& offsets() const { return offsets_; }
    const std::vector<double>& strains() const { return strains_; }

private:
    std::vector<std::size_t> offsets_;  ///< N + 1 entries
    std::vector<double> strains_;       ///< all activation strains, grouped by particle
};

/// Crack growth speed fraction: c_g = 0.4 c_l.
inline constexpr double kCrackSpeedFraction = 0.4;

/// Local tensile strain eps = sigma1/E of the undamaged stress sigma (Pa; E in Pa).
double localTensileStrain(const Mat3& sigmaUndamaged, double E);

/// How the growth rate of D^(1/3) depends on the number of active flaws.
enum class CrackGrowth {
    Linear,    ///< n_act c_g/R_s (Benz & Asphaug 1995; physics.md, the default)
    CubeRoot,  ///< n_act^(1/3) c_g/R_s (D = n_act crack volumes: Grady & Kipp's sum)
};

/// d(D^(1/3))/dt = n_act c_g/R_s (or n_act^(1/3) c_g/R_s) with c_g = crackSpeedFraction c_l
/// (1/s). cl in m/s, Rs in m.
inline double damageRate(int nAct, double cl, double Rs, CrackGrowth law = CrackGrowth::Linear,
                         double crackSpeedFraction = kCrackSpeedFraction) {
    if (nAct <= 0) return 0.0;
    const double n = law == CrackGrowth::Linear ? nAct : std::cbrt(static_cast<double>(nAct));
    return n * crackSpeedFraction * cl / Rs;
}

/// The largest damage that n_act active flaws of a particle's n_tot allow (Benz & Asphaug 1995):
/// min(1, n_act/n_tot), so a particle fails fully only when all its flaws are active (1 without flaws).
inline double activeFlawCap(int nAct, int nTot) { return nTot > 0 ? std::min(1.0, static_cast<double>(nAct) / nTot) : 1.0; }

/// Advance the damage D over dt (s): D^(1/3) grows by damageRate dt, the result is capped at
/// min(1, n_act/n_tot) and never below the old D (monotone). Returns the new D. (The particle
/// code, src/physics/SolidStress.cpp, integrates D^(1/3) in the leapfrog and applies activeFlawCap,
/// or 1 with SolidModel::damageCap off.)
inline double advanceDamage(double D, int nAct, int nTot, double cl, double Rs, double dt,
                            CrackGrowth law = CrackGrowth::Linear,
                            double crackSpeedFraction = kCrackSpeedFraction) {
    if (nAct <= 0 || nTot <= 0 || !(dt > 0.0)) return D;
    const double cap = activeFlawCap(nAct, nTot);
    if (D >= cap) return D;
    const double cbrtD = std::cbrt(std::max(D, 0.0)) + damageRate(nAct, cl, Rs, law, crackSpeedFraction) * dt;
    const double Dnew = std::min(cbrtD * cbrtD * cbrtD, cap);
    return std::max(D, Dnew);
}

}  // namespace blastsph
