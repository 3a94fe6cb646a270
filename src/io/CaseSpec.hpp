// A validated case: everything a run needs, with defaults filled (architecture.md "Data flow").
// Produced by readCase() from a TOML case file; the case-file keys are documented in README.md.
#pragma once
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "core/Dim.hpp"
#include "io/Shapes.hpp"
#include "material/Material.hpp"

namespace blastsph {

struct RegionSpec {
    int material = 0;          ///< index into CaseSpec::materials
    Shape shape;
    double spacing = 0;        ///< lattice spacing Delta x
    double hFactor = 1.2;      ///< h0 = hFactor * spacing
    std::optional<double> density;   ///< initial density (default: material rho0)
    std::optional<double> pressure;  ///< initial pressure (ideal gas: sets e)
    std::optional<double> energy;    ///< initial specific internal energy
    Vec3 velocity = Vec3::Zero();
    Vec3 latticeOrigin = Vec3::Zero();  ///< lattice points at origin + (i + 1/2) spacing
    long line = 0;
    long velocityLine = 0;  ///< of the velocity key (or the header), for messages
};

struct DetonatorSpec {
    Vec3 position = Vec3::Zero();
    double time = 0;          ///< initiation time t_k
    /// Zero: a point detonator. Otherwise the unit normal of a plane detonator, which lights the
    /// whole plane (2D: line) through `position` at t_k; the front runs away from it on both sides.
    Vec3 normal = Vec3::Zero();
    long line = 0;
};

struct GaugeSpec {
    std::string name;
    Vec3 position = Vec3::Zero();
    bool follow = true;       ///< follow the nearest material point (else: fixed point, SPH-interpolated)
    long line = 0;            ///< of its position key, for messages
};

/// A joint (discontinuity plane; a line in 2D): rock particles within width/2 of the plane get
/// flaws weakened by strengthFactor (activation strains scaled by it) and start with tensile
/// damage initialDamage (1: a joint that carries no tension). With an aperture the joint is an
/// open gap: no rock particle is placed within aperture/2 of the plane, so the gap's faces are
/// free surfaces until they close (docs/design.md, "Joints").
inline constexpr int kMaxOpenJoints = 30;  ///< joints with an aperture in one case
/// h0 / spacing: below it the cubic spline summed over a lattice is off from 1 by more than 5% (3D: 3.8% at
/// 0.8, 56% at 0.6; 2D 31% at 0.6), and at 0.5 the kernel (radius 2h) reaches no neighbour
inline constexpr double kMinHFactor = 0.8;
inline constexpr double kMaxHFactor = 10.0;
inline constexpr double kMaxLatticePoints = 1e8;  ///< in one region's bounding box (memory: ~1 KB a particle)
inline constexpr double kMinEndTime = 1e-12;      ///< s: output times within 1e-15 s are one
inline constexpr double kMaxSnapshots = 1e4;      ///< from [output] every, and in [output] times (each rewrites the PVD whole)

struct JointSpec {
    Vec3 point = Vec3::Zero();
    Vec3 normal = Vec3::UnitX();   ///< unit normal of the plane
    double width = 0;              ///< band width, m (default: one spacing of the particles)
    double strengthFactor = 0.1;   ///< in (0, 1]
    double initialDamage = 0;      ///< in [0, 1]
    double aperture = 0;           ///< open gap, m (0: a closed joint)
    long line = 0;                 ///< of its [[joint]] header, for messages
};

struct BurnSpec {
    double nb = 4;                      ///< Eq. 2 multiplier
    std::optional<double> reactionZone; ///< reaction-zone length w: Delta t_b = w / D_CJ
    long line = 0;                      ///< of the key given (n_b or reaction_zone; 0: neither)
    /// Burn interval Delta t_b (s) of an explosive lattice of this spacing: w / D_CJ, or Eq. 2's
    /// n_b spacing / (D_CJ sqrt(dim)).
    double interval(double spacing, int dim, double Dcj) const {
        if (reactionZone) return *reactionZone / Dcj;
        return nb * spacing / (Dcj * std::sqrt(static_cast<double>(dim)));
    }
};

struct NumericsSpec {
    double cfl = 0.3;                 ///< xi of Eq. 30
    /// "volume": drho_a/dt = rho_a sum (m_b/rho_b) v_ab.gradW, else Eq. 19; "volume_gas": the volume
    /// form for gas particles, Eq. 19 for solids; "volume_bounded": the volume form with a gas
    /// particle's neighbour volumes m_b/max(rho_a, rho_b) (docs/design.md, "Continuity equation")
    bool volumeContinuity = false;
    bool volumeContinuityGasOnly = false;  ///< with volumeContinuity: solids use Eq. 19
    bool volumeContinuityBounded = false;  ///< with volumeContinuity: gas neighbour volumes m_b/max(rho_a, rho_b)
    double accelerationFactor = 0.25; ///< dt <= f sqrt(h/|a|)
    double xsphEpsilon = 0.5;
    double alphaInitial = 1.0, alphaMin = 0.1, alphaMax = 2.0;
    double switchEll = 0.2;           ///< tau = h/(ell c)
    bool viscositySwitch = true;
    double betaOverAlpha = 2.0;
    double hMaxFactor = 4.0;          ///< h <= hMaxFactor * h0
    double maxVelocity = 1.0e5;       ///< runaway-velocity limit, m/s
    double maxDensityRatio = 100.0;   ///< runaway-compression limit, times the initial density
    double minDensityRatio = 1e-3;    ///< density cut-off: rho >= ratio * initial density (gas escaping to vacuum)
    double artificialStressEpsilon = 0.3;
    long artificialStressN = 4;       ///< exponent n of f_ab^n (Eq. 28-29), an integer
    bool artificialStress = true;
    bool interfaceProductForm = true; ///< gas-rock pairs: (sigma_a + sigma~_b)/(rho_a rho_b) (else Eq. 28 as printed)
    bool interfaceStressMirrored = false; ///< gas-rock pairs: sigma~ = 2 sigma_gas - sigma^ in every component (else Eqs. 26-27: sigma^ off the diagonal)
    bool solidRatesFromSolids = true; ///< a solid's drho/dt and grad v from its solid neighbours only (else from all)
    bool interfaceOwnPressureWork = true; ///< gas-rock pairs: the gas gets the work of its own pressure, the rock the viscous work, the rest the interface-work account (else the even split of Eq. 21)
    bool gradientCorrection = false;  ///< kernel-gradient correction L_a (GradientCorrection.cpp)
    long gradientCorrectionLine = 0;  ///< of the gradient_correction key, for warnings (0: not given)
    double gradientCorrectionLimit = 1.25; ///< M_a with an eigenvalue outside [1/limit, limit]: no correction
    long reorderEvery = 50;           ///< steps between storage reorderings (0 = never)
    long maxSteps = 50'000'000;
};

struct OutputSpec {
    std::vector<double> times;  ///< snapshot times (the end time is always written)
    double every = 0;           ///< additional snapshots at this interval (0 = off)
    bool vtu = true;
    bool profiles = true;       ///< 1D CSV profiles at snapshot times
    double gaugeEvery = 0;      ///< gauge sampling interval (0 = every step)
    long gaugeEveryLine = 0;    ///< of the gauge_every key, for messages
};

struct ExactSpec {
    std::string type;           ///< "", "riemann", "detonation"
    double x0 = 0.5;            ///< Riemann: initial discontinuity
    std::string end = "free_surface";  ///< detonation: "free_surface" or "rigid_wall"
};

struct CaseSpec {
    std::filesystem::path file;
    std::string name;
    int dim = 1;
    double endTime = 0;
    std::vector<Material> materials;
    std::vector<long> minFlawsLines;  ///< of each material's min_flaws key (or its header), for messages
    std::vector<long> materialLines;  ///< of each [[material]] header, for messages
    std::vector<RegionSpec> regions;
    std::vector<DetonatorSpec> detonators;
    std::vector<GaugeSpec> gauges;
    std::vector<JointSpec> joints;
    BurnSpec burn;
    NumericsSpec numerics;
    OutputSpec output;
    ExactSpec exact;
    toml::table used;  ///< parameters actually used, defaults included (used_parameters.toml)
};

/// The region a point belongs to: the last that contains it (later regions paint over earlier
/// ones, as the particles are set up); -1 if none does.
inline int regionAt(const CaseSpec& spec, const Vec3& x) {
    for (std::size_t r = spec.regions.size(); r-- > 0;)
        if (spec.regions[r].shape.contains(x)) return static_cast<int>(r);
    return -1;
}

/// The bounds [lo, hi] of the regions' shapes along x (the extent of a 1D case).
inline void regionsExtentX(const CaseSpec& spec, double& lo, double& hi) {
    lo = 1e300;
    hi = -1e300;
    for (const RegionSpec& r : spec.regions) {
        Vec3 l, h;
        r.shape.bounds(l, h);
        lo = std::min(lo, l[0]);
        hi = std::max(hi, h[0]);
    }
}

/// Whether a region of the case is of a rock that damages (the run then analyses its fragments
/// when it completes); a damaging rock that no region uses does not count.
inline bool hasDamagingRock(const CaseSpec& spec) {
    for (const RegionSpec& r : spec.regions) {
        const Material& m = spec.materials[static_cast<std::size_t>(r.material)];
        if (m.isSolid() && m.solid->damage) return true;
    }
    return false;
}

/// Read and validate a case file. Throws InputError (file, line, key) on any problem.
CaseSpec readCase(const std::filesystem::path& file);

/// Read one material table: inline parameters or `file = "data/..."` (resolved against the case
/// directory, then the source tree's data directory).
Material readMaterial(const TomlTable& t, const std::filesystem::path& caseDir);

}  // namespace blastsph
