// Material descriptions: parameters only, no particle state (architecture.md "Models as values").
// The equation of state is a std::variant dispatched once per material range by the solver.
//   IdealGas:   p = (gamma - 1) rho e                     (shock-tube validation)
//   Jwl:        Eq. 3 with program burn, Eq. 4            (explosives, see Jwl.hpp)
//   SolidEos:   p = K (rho/rho0 - 1), or Mie-Grueneisen   (rock, physics.md section 4; SolidEos.hpp)
#pragma once
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>

#include "material/GradyKipp.hpp"
#include "material/Jwl.hpp"
#include "material/SolidEos.hpp"

namespace blastsph {

struct IdealGas {
    double gamma = 1.4;
    double pressure(double rho, double e) const { return (gamma - 1.0) * rho * e; }
    double soundSpeed2(double /*rho*/, double e) const { return std::max(gamma * (gamma - 1.0) * e, 0.0); }
};

using Eos = std::variant<IdealGas, Jwl, SolidEos>;

/// Strength and damage of a solid (rock): physics.md section 4.
struct SolidModel {
    double E = 0, nu = 0, K = 0, G = 0;  ///< elastic constants, Pa
    // Drucker-Prager plasticity
    bool plasticity = true;
    double sigmaC = 0, sigmaT = 0;       ///< uniaxial compressive / tensile strength, Pa
    bool rateDependent = true;           ///< Zhao (2000) compressive strength
    double zhaoA = 12.9e6, zhaoRate0 = 0.05e6;
    // Grady-Kipp damage
    bool damage = true;
    double weibullM = 9, weibullK = 0;   ///< n(eps) = k eps^m per m^3
    CrackGrowth crackGrowth = CrackGrowth::Linear;  ///< d(D^(1/3))/dt ~ n_act or n_act^(1/3)
    bool damageCap = true;               ///< D <= n_act/n_tot (Benz & Asphaug), else D <= 1 only
    int minFlaws = 1;                    ///< flaws are assigned until each particle has this many
    std::uint64_t seed = 1;
    /// With damage on, rock whose density falls more than this fraction below rho0 has separated and
    /// fails fully (docs/design.md "Separation").
    static constexpr double kSeparationStrain = 0.01;
    /// Eq. 32's c = sqrt((K_b + 4G/3)/rho), K_b the bulk modulus of the EOS (K when linear).
    double pWaveSpeed(double rho, double bulkModulus) const { return std::sqrt((bulkModulus + 4.0 * G / 3.0) / rho); }
    double pWaveSpeed(double rho) const { return pWaveSpeed(rho, K); }  ///< of the linear EOS
};

enum class MaterialKind { Gas, Explosive, Solid };

struct Material {
    std::string name;
    std::string source;   ///< where the numbers come from (data file or "inline")
    double rho0 = 0;      ///< initial density, kg/m^3
    double e0 = 0;        ///< initial specific internal energy, J/kg
    Eos eos;
    std::optional<SolidModel> solid;

    MaterialKind kind() const {
        if (solid) return MaterialKind::Solid;
        if (std::holds_alternative<Jwl>(eos)) return MaterialKind::Explosive;
        return MaterialKind::Gas;
    }
    bool isSolid() const { return solid.has_value(); }
};

}  // namespace blastsph
