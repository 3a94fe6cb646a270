// Case-file reader: TOML -> CaseSpec (see CaseSpec.hpp and README.md "Writing a case").
#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <fmt/format.h>

#include "io/CaseSpec.hpp"
#include "material/DruckerPrager.hpp"

namespace blastsph {

namespace fs = std::filesystem;

/// A material's data file: `rel` as given when absolute, else next to the case file, in the source
/// tree or in its data directory; it must be a regular file (errors name the case's file key).
static fs::path resolveDataFile(const TomlTable& t, const std::string& rel, const fs::path& caseDir) {
    if (rel.empty()) t.fail("file", "must name a data file (it is empty)");
    const fs::path p(rel);
    std::error_code ec;
    auto found = [&](const fs::path& f) {
        if (!fs::exists(f, ec)) return false;
        if (!fs::is_regular_file(f, ec))
            t.fail("file", "data file '" + rel + "' (" + f.string() + ") is not a regular file (a directory?)");
        return true;
    };
    if (p.is_absolute()) {
        if (found(p)) return p;
        t.fail("file", "data file '" + rel + "' not found");
    }
    std::string tried;
    // the current directory before the source tree: a copy of the repository run from its root
    // reads its own data/ (a review edited a copy's data file and got the build tree's)
    const fs::path cwd = fs::current_path(ec);
    for (const fs::path& base : {caseDir, cwd, fs::path(BLASTSPH_SOURCE_DIR), fs::path(BLASTSPH_SOURCE_DIR) / "data"}) {
        if (base.empty()) continue;
        if (found(base / p)) return base / p;
        tried += (tried.empty() ? "" : ", ") + (base / p).lexically_normal().string();
    }
    t.fail("file", "data file '" + rel + "' not found (looked next to the case file, in the current directory and in "
                   "the source tree: " + tried + ")");
}

// The damage model's switches, with the given values as defaults (so that a case can set them on
// a rock from a data file): damage, damage_growth, damage_cap, min_flaws, seed (docs/design.md
// "Crack growth law").
static void readDamageSwitches(const TomlTable& t, SolidModel& s) {
    s.damage = t.boolean("damage", s.damage);
    const std::string growth = t.string("damage_growth", s.crackGrowth == CrackGrowth::Linear ? "linear" : "cube_root");
    if (growth != "linear" && growth != "cube_root")
        t.fail("damage_growth",
               "must be \"linear\" (d(D^(1/3))/dt = n_act c_g/R_s) or \"cube_root\" (n_act^(1/3) c_g/R_s)");
    s.crackGrowth = growth == "linear" ? CrackGrowth::Linear : CrackGrowth::CubeRoot;
    s.damageCap = t.boolean("damage_cap", s.damageCap);
    const long minFlaws = t.integer("min_flaws", s.minFlaws);
    if (minFlaws < 1 || minFlaws > 1000000) t.fail("min_flaws", "must be an integer from 1 to 1000000");
    s.minFlaws = static_cast<int>(minFlaws);
    const long seed = t.integer("seed", static_cast<long>(s.seed));
    if (seed < 0) t.fail("seed", "must not be negative");
    s.seed = static_cast<std::uint64_t>(seed);
}

// Drucker-Prager calibration (physics.md section 4): from the uniaxial strengths sigma_c, sigma_t
// (Pa), or from the cohesion (Pa) and friction angle (degrees) of the plane-strain Mohr-Coulomb
// match, stored as the uniaxial strengths of that surface (so that the Zhao rate dependence and
// the Weibull calibration, which use sigma_c and sigma_t, apply to either route).
static void readStrengths(const TomlTable& t, SolidModel& s) {
    const bool strengths = t.has("sigma_c") || t.has("sigma_t");
    const bool cohesion = t.has("cohesion") || t.has("friction_angle");
    if (strengths && cohesion)
        t.fail(t.has("cohesion") ? "cohesion" : "friction_angle",
               "give the strength either as sigma_c and sigma_t or as cohesion and friction_angle, not both");
    if (!cohesion) {
        s.sigmaC = t.positive("sigma_c");
        s.sigmaT = t.positive("sigma_t");
        if (s.sigmaT >= s.sigmaC) t.fail("sigma_t", "tensile strength must be below the compressive strength");
        return;
    }
    const double c = t.positive("cohesion");
    const double phiDeg = t.number("friction_angle");
    if (!(phiDeg >= 0.0 && phiDeg < 90.0)) t.fail("friction_angle", "must lie in [0, 90) degrees");
    const DruckerPrager dp = DruckerPrager::fromCohesionFriction(c, phiDeg * std::numbers::pi / 180.0);
    s.sigmaC = dp.uniaxialCompressiveStrength();
    s.sigmaT = dp.uniaxialTensileStrength();
}

static SolidModel readSolid(const TomlTable& t) {
    SolidModel s;
    s.E = t.positive("E");
    s.nu = t.number("nu");
    if (!(s.nu > -1.0 && s.nu < 0.5)) t.fail("nu", "Poisson's ratio must lie in (-1, 0.5)");
    s.K = s.E / (3.0 * (1.0 - 2.0 * s.nu));
    s.G = s.E / (2.0 * (1.0 + s.nu));
    s.plasticity = t.boolean("plasticity", true);
    readStrengths(t, s);
    s.rateDependent = t.boolean("rate_dependent", true);
    s.zhaoA = t.nonNegative("zhao_A", 12.9e6);
    s.zhaoRate0 = t.positive("zhao_rate0", 0.05e6);
    s.weibullM = t.positive("weibull_m", 9.0);
    if (t.has("weibull_k") && t.has("weibull_vref"))
        t.fail("weibull_vref", "give weibull_k or weibull_vref, not both: they are alternatives (weibull_k = 1 / "
                               "(weibull_vref (sigma_t/E)^weibull_m))");
    if (t.has("weibull_k")) {
        s.weibullK = t.positive("weibull_k");
    } else {
        // k V_ref (sigma_t / E)^m = 1 (physics.md section 4, Weibull defaults)
        const double vref = t.positive("weibull_vref", 5e-5);
        s.weibullK = 1.0 / (vref * std::pow(s.sigmaT / s.E, s.weibullM));
    }
    readDamageSwitches(t, s);
    return s;
}

/// The rock's equation of state (material/SolidEos.hpp): eos = "linear" (default, p = K mu) or
/// "mie_gruneisen" with hugoniot_slope s and gruneisen_gamma Gamma0 (required) and
/// bulk_sound_speed c0 (default sqrt(K/rho0), the linear EOS's small-strain stiffness).
static SolidEos readSolidEos(const TomlTable& t, const SolidModel& s, double rho0) {
    SolidEos eos{s.K, rho0};
    const std::string kind = t.string("eos", "linear");
    if (kind != "linear" && kind != "mie_gruneisen") t.fail("eos", "must be \"linear\" or \"mie_gruneisen\"");
    if (kind == "linear") {
        for (const char* key : {"bulk_sound_speed", "hugoniot_slope", "gruneisen_gamma"})
            if (t.has(key)) t.fail(key, "applies to eos = \"mie_gruneisen\" only");
        return eos;
    }
    eos.mieGruneisen = true;
    eos.c0 = t.positive("bulk_sound_speed", std::sqrt(s.K / rho0));
    eos.s = t.positive("hugoniot_slope");
    eos.gamma0 = t.number("gruneisen_gamma");
    if (!(eos.gamma0 >= 0 && eos.gamma0 < 10)) t.fail("gruneisen_gamma", "must lie in [0, 10)");
    return eos;
}

static Material readMaterialBody(const TomlTable& t, Material m) {
    const std::string type = t.string("type");
    if (type != "jwl" && type != "ideal_gas" && type != "rock")
        t.fail("type", "unknown material type '" + type + "' (jwl, ideal_gas, rock)");
    m.source = t.string("source", "inline");
    m.rho0 = t.positive("rho0");
    if (type == "jwl") {
        Jwl j;
        j.rho0 = m.rho0;
        j.A = t.number("A");
        j.B = t.number("B");
        if (j.A < 0) t.fail("A", "a JWL coefficient must not be negative (Pa)");
        if (j.B < 0) t.fail("B", "a JWL coefficient must not be negative (Pa)");
        j.R1 = t.positive("R1");
        j.R2 = t.positive("R2");
        j.omega = t.positive("omega");
        if (j.omega > 3) t.fail("omega", fmt::format("the Gruneisen coefficient must lie in (0, 3] (got {})", j.omega));
        j.E0 = t.positive("E0");
        j.Dcj = t.positive("D_cj");
        j.Pcj = t.positive("P_cj", 0.25 * m.rho0 * j.Dcj * j.Dcj);
        j.Ku = t.nonNegative("unreacted_bulk_modulus", 0.0);
        m.eos = j;
        m.e0 = j.e0();
    } else if (type == "ideal_gas") {
        IdealGas g;
        g.gamma = t.positive("gamma");
        if (g.gamma <= 1.0) t.fail("gamma", "must be greater than 1");
        m.eos = g;
        m.e0 = t.nonNegative("e0", 0.0);
    } else if (type == "rock") {
        m.solid = readSolid(t);
        m.eos = readSolidEos(t, *m.solid, m.rho0);
    }
    return m;
}

/// Whether reading the material of data file `data` asks for `key` once the file has it (with any
/// value: a wrong type is an error after the key has been asked for, and so is a clash with
/// another key the file gives).
static bool isParameterOf(const toml::table& data, const fs::path& path, const std::string& key) {
    toml::table probe = data;
    probe.insert_or_assign(key, 0.0);
    toml::table echo;
    const TomlTable p(probe, path.string(), "", &echo);
    try {
        readMaterialBody(p, Material{});
    } catch (const std::exception&) {
    }
    return p.asked(key);
}

Material readMaterial(const TomlTable& t, const fs::path& caseDir) {
    Material m;
    m.name = t.string("name");
    if (t.has("file")) {
        const fs::path path = resolveDataFile(t, t.string("file"), caseDir);
        const toml::table data = parseTomlFile(path.string());
        toml::table dataUsed;  // what the data file gave, defaults included
        TomlTable d(data, path.string(), "", &dataUsed);
        if (d.has("file")) d.fail("file", "a data file holds a material's parameters; it cannot name another file");
        d.string("name", m.name);  // the data file's own name is informational
        m = readMaterialBody(d, m);
        d.finish();
        // Switches a case may set on a material taken from a data file.
        if (m.solid) {
            m.solid->plasticity = t.boolean("plasticity", m.solid->plasticity);
            readDamageSwitches(t, *m.solid);
        }
        if (auto* j = std::get_if<Jwl>(&m.eos)) j->Ku = t.nonNegative("unreacted_bulk_modulus", j->Ku);
        // The material's own parameters (every key its data file gave or defaulted) belong in the
        // data file: one set in the case, and not read above as a switch, says so.
        // So is a key the data file did not give but could have (weibull_k beside a file's
        // sigma_t): the data file read again with the key added asks for it.
        for (const std::string& key : t.unreadKeys())
            if (dataUsed.contains(key) || isParameterOf(data, path, key))
                t.fail(key, "a parameter of a material taken from a data file: set it in the data file, or give the "
                            "material inline (a case may set only plasticity, the damage switches damage, damage_growth, "
                            "damage_cap, min_flaws and seed, and unreacted_bulk_modulus on it)");
        m.source = path.string() + " (" + m.source + ")";
        // used_parameters.toml records the material inline: every parameter it ran with, and a
        // case that re-reads to the same material without the data file.
        t.unecho("file");
        dataUsed.insert_or_assign("source", m.source);  // with the data file's path
        t.echoAbsent(dataUsed);
    } else {
        m = readMaterialBody(t, m);
    }
    t.finish();
    return m;
}

/// Two numbers with enough significant digits (4 at least) that they read differently, for "x is
/// more than the limit" messages ({:.3g} printed 1.00002e8 and 1e8 both as "1e+08").
static std::pair<std::string, std::string> distinctDigits(double x, double limit) {
    int digits = 4;
    while (digits < 17 && fmt::format("{:.{}g}", x, digits) == fmt::format("{:.{}g}", limit, digits)) ++digits;
    return {fmt::format("{:.{}g}", x, digits), fmt::format("{:.{}g}", limit, digits)};
}

/// A plane's unit normal from `key` (any nonzero length; scaled first so that huge components
/// cannot overflow the norm).
static Vec3 unitNormal(const TomlTable& t, std::string_view key, int dim) {
    Vec3 n = t.vector(key, dim);
    const double largest = n.cwiseAbs().maxCoeff();
    if (!(largest > 0)) t.fail(key, "must not be the zero vector");
    n /= largest;
    return n.normalized();
}

static RegionSpec readRegion(const TomlTable& t, const CaseSpec& c) {
    RegionSpec r;
    r.line = t.line();
    const std::string mat = t.string("material");
    r.material = -1;
    for (std::size_t i = 0; i < c.materials.size(); ++i)
        if (c.materials[i].name == mat) r.material = static_cast<int>(i);
    if (r.material < 0) t.fail("material", "no material named '" + mat + "' is defined");
    r.spacing = t.positive("spacing");
    r.hFactor = t.positive("h_factor", 1.2);
    if (r.hFactor < kMinHFactor || r.hFactor > kMaxHFactor)
        t.fail("h_factor", fmt::format("must lie in [{}, {}] (h0 = h_factor * spacing; below {} the kernel sum over a 3D "
                                       "lattice is more than 5% off 1, and at 0.5 a particle reaches no neighbour; above {} "
                                       "it has thousands)", kMinHFactor, kMaxHFactor, kMinHFactor, kMaxHFactor));
    r.shape = readShape(t.table("shape"), c.dim);
    if (t.has("density")) r.density = t.positive("density");
    const Material& regionMaterial = c.materials[r.material];
    if (r.density && regionMaterial.isSolid() && regionMaterial.solid->damage &&
        *r.density < (1.0 - SolidModel::kSeparationStrain) * regionMaterial.rho0)
        t.fail("density", fmt::format("{:g} kg/m^3 is more than {:g}% below the rho0 of rock '{}' ({:g} kg/m^3): a solid's density "
                                      "is a pre-strain of its material (its EOS keeps the material's rho0), and rock stretched that far "
                                      "has separated and fails fully at the first step (docs/design.md \"Separation\"); "
                                      "for a lighter rock give the material its own rho0",
                                      *r.density, 100 * SolidModel::kSeparationStrain, regionMaterial.name, regionMaterial.rho0));
    if (t.has("pressure")) r.pressure = t.nonNegative("pressure", 0.0);
    if (t.has("energy")) r.energy = t.nonNegative("energy", 0.0);
    if (r.pressure && r.energy) t.fail("energy", "give either 'pressure' or 'energy', not both");
    if (r.pressure && !std::holds_alternative<IdealGas>(c.materials[r.material].eos))
        t.fail("pressure", "an initial pressure can only be given for an ideal gas");
    r.velocity = t.vector("velocity", c.dim, Vec3::Zero());
    r.velocityLine = t.line("velocity");
    r.latticeOrigin = t.vector("lattice_origin", c.dim, Vec3::Zero());
    // The lattice points of the shape's bounding box, counted before any is made: a spacing far too
    // small for the shape is an error here, not an exhausted memory later.
    Vec3 lo, hi;
    r.shape.bounds(lo, hi);
    double points = 1;
    for (int k = 0; k < c.dim; ++k) {
        const double across = (hi[k] - lo[k]) / r.spacing + 1;
        const double offset = std::max(std::abs(lo[k] - r.latticeOrigin[k]), std::abs(hi[k] - r.latticeOrigin[k])) / r.spacing;
        if (!std::isfinite(across) || !(offset < 1e9))
            t.fail("spacing", "the shape reaches more than 1e9 spacings from the lattice origin");
        points *= across;
    }
    if (points > kMaxLatticePoints) {
        const auto [given, limit] = distinctDigits(points, kMaxLatticePoints);
        t.fail("spacing", fmt::format("the shape's bounding box holds {} lattice points at this spacing, more than "
                                      "blastsph handles ({}); use a larger spacing", given, limit));
    }
    t.finish();
    return r;
}

/// The characters of a name that becomes a file or folder name (the case's output folder, a
/// gauge's CSV): letters, digits, '_', '-', '.' and '+'.
static bool isFileNameChar(char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.' || ch == '+';
}

/// Such a name must be made of them and not start with '.', so that it cannot leave the run folder.
static void requireFileName(const TomlTable& t, std::string_view key, const std::string& name) {
    constexpr std::size_t kLongest = 200;
    if (name.size() > kLongest)
        t.fail(key, fmt::format("'{}...' is {} characters long, more than the {} a name may have: it names an output file",
                                name.substr(0, 40), name.size(), kLongest));
    const bool ok = !name.empty() && name[0] != '.' && std::all_of(name.begin(), name.end(), isFileNameChar);
    if (!ok)
        t.fail(key, "'" + name + "' is not a plain file name (letters, digits, _ - . +; not starting with '.'): "
                    "it names an output file");
}

static void readNumerics(const TomlTable& t, NumericsSpec& n) {
    n.cfl = t.positive("cfl", n.cfl);
    const std::string cont = t.string("continuity", "paper");
    if (cont != "paper" && cont != "volume" && cont != "volume_gas" && cont != "volume_bounded")
        t.fail("continuity", "must be \"paper\" (Eq. 19), \"volume\", \"volume_gas\" (volume for gas, Eq. 19 for rock) "
                             "or \"volume_bounded\" (volume, a gas particle's neighbour volumes at most m_b/rho_a)");
    n.volumeContinuity = cont == "volume" || cont == "volume_gas" || cont == "volume_bounded";
    n.volumeContinuityGasOnly = cont == "volume_gas";
    n.volumeContinuityBounded = cont == "volume_bounded";
    if (n.cfl > 1.0) t.fail("cfl", "Courant number must not exceed 1");
    n.accelerationFactor = t.positive("acceleration_factor", n.accelerationFactor);
    n.xsphEpsilon = t.nonNegative("xsph_epsilon", n.xsphEpsilon);
    // Beyond 1 a particle would move past its neighbours' mean velocity (Monaghan's XSPH: 0 <= eps <= 1)
    if (n.xsphEpsilon > 1.0) t.fail("xsph_epsilon", "must not exceed 1 (XSPH moves a particle with at most its neighbours' mean velocity)");
    n.alphaInitial = t.nonNegative("alpha_initial", n.alphaInitial);
    n.alphaMin = t.nonNegative("alpha_min", n.alphaMin);
    n.alphaMax = t.nonNegative("alpha_max", n.alphaMax);
    if (n.alphaMax < n.alphaMin) t.fail("alpha_max", "must not be below alpha_min");
    if (n.alphaInitial < n.alphaMin || n.alphaInitial > n.alphaMax)
        t.fail("alpha_initial", fmt::format("must lie in [alpha_min, alpha_max] = [{}, {}]: alpha is clamped there "
                                            "(alpha_min = 0 allows no viscosity)",
                                            n.alphaMin, n.alphaMax));
    n.switchEll = t.positive("switch_ell", n.switchEll);
    n.viscositySwitch = t.boolean("viscosity_switch", n.viscositySwitch);
    n.betaOverAlpha = t.nonNegative("beta_over_alpha", n.betaOverAlpha);
    n.hMaxFactor = t.positive("h_max_factor", n.hMaxFactor);
    if (n.hMaxFactor < 1.0) t.fail("h_max_factor", "must be at least 1");
    n.maxVelocity = t.positive("max_velocity", n.maxVelocity);
    n.maxDensityRatio = t.positive("max_density_ratio", n.maxDensityRatio);
    if (n.maxDensityRatio <= 1) t.fail("max_density_ratio", "must be above 1");
    n.minDensityRatio = t.nonNegative("min_density_ratio", n.minDensityRatio);
    if (n.minDensityRatio >= 1) t.fail("min_density_ratio", "must be below 1");
    n.artificialStress = t.boolean("artificial_stress", n.artificialStress);
    const std::string iface = t.string("interface_form", "density_product");
    if (iface != "density_product" && iface != "paper")
        t.fail("interface_form", "must be \"density_product\" or \"paper\" (Eq. 28 as printed)");
    n.interfaceProductForm = iface == "density_product";
    const std::string stress = t.string("interface_stress", "paper");
    if (stress != "paper" && stress != "mirrored")
        t.fail("interface_stress", "must be \"paper\" (Eqs. 26-27) or \"mirrored\" (2 sigma_gas - sigma^ off the diagonal too)");
    n.interfaceStressMirrored = stress == "mirrored";
    const std::string work = t.string("interface_energy", "own_pressure");
    if (work != "own_pressure" && work != "even")
        t.fail("interface_energy", "must be \"own_pressure\" (the gas gets the work of its own pressure) or \"even\" (Eq. 21)");
    n.interfaceOwnPressureWork = work == "own_pressure";
    const std::string rates = t.string("solid_rates", "solid_neighbours");
    if (rates != "solid_neighbours" && rates != "all_neighbours")
        t.fail("solid_rates", "must be \"solid_neighbours\" or \"all_neighbours\"");
    n.solidRatesFromSolids = rates == "solid_neighbours";
    n.artificialStressEpsilon = t.nonNegative("artificial_stress_epsilon", n.artificialStressEpsilon);
    n.artificialStressN = t.integer("artificial_stress_n", n.artificialStressN);
    if (n.artificialStressN < 1 || n.artificialStressN > 16) t.fail("artificial_stress_n", "must be an integer from 1 to 16");
    n.gradientCorrection = t.boolean("gradient_correction", n.gradientCorrection);
    n.gradientCorrectionLine = t.line("gradient_correction");
    n.gradientCorrectionLimit = t.positive("gradient_correction_limit", n.gradientCorrectionLimit);
    if (n.gradientCorrectionLimit < 1) t.fail("gradient_correction_limit", "must be at least 1");
    n.reorderEvery = t.integer("reorder_every", n.reorderEvery);
    if (n.reorderEvery < 0) t.fail("reorder_every", "must not be negative");
    n.maxSteps = t.integer("max_steps", n.maxSteps);
    if (n.maxSteps <= 0) t.fail("max_steps", "must be positive");
    t.finish();
}

/// A Riemann solution takes its two states from the regions either side of exact.x0 (the later
/// region where they overlap, as the particles do): both sides must lie in a region, and in two
/// different ones, or the "solution" is one region's state everywhere.
static void checkRiemannDiscontinuity(const TomlTable& t, const CaseSpec& c) {
    double lo, hi;
    regionsExtentX(c, lo, hi);
    const double x0 = c.exact.x0, eps = 1e-9 * (hi - lo);
    const int left = regionAt(c, Vec3(x0 - eps, 0, 0)), right = regionAt(c, Vec3(x0 + eps, 0, 0));
    if (left < 0 || right < 0)
        t.fail("x0", fmt::format("no region lies {} of x0 = {:g}{}: the discontinuity must lie where two regions meet",
                                 left < 0 && right < 0 ? "on either side" : left < 0 ? "to the left" : "to the right", x0,
                                 t.has("x0") ? "" : " (the default)"));
    if (left == right)
        t.fail("x0", fmt::format("x0 = {:g}{} lies inside region[{}], which would give both sides its state: the "
                                 "discontinuity must lie where two regions meet", x0,
                                 t.has("x0") ? "" : " (the default)", left));
}

CaseSpec readCase(const fs::path& file) {
    CaseSpec c;
    c.file = file;
    const std::string fname = file.string();
    std::error_code ec;
    const fs::file_status status = fs::status(file, ec);
    // a symlink loop or an unreadable folder on the way: name the file and the reason, not
    // the library's message
    if (ec && ec != std::errc::no_such_file_or_directory)
        throw InputError(fname, 0, "", "cannot read the case file: " + ec.message());
    if (!fs::exists(status)) throw InputError(fname, 0, "", "case file not found");
    const toml::table root = parseTomlFile(fname);
    TomlTable top(root, fname, "", &c.used);

    {
        TomlTable t = top.table("case");
        // An explicit name must be a plain file name; the default, the case file's own name, is
        // made one (other characters become '_').
        if (t.has("name")) {
            c.name = t.string("name");
            requireFileName(t, "name", c.name);
        } else {
            std::string stem = file.stem().string();
            std::replace_if(stem.begin(), stem.end(), [](char ch) { return !isFileNameChar(ch); }, '_');
            if (stem.empty() || stem[0] == '.') stem.insert(0, "case");
            c.name = t.string("name", stem.substr(0, 200));
        }
        if (!t.has("dimension")) t.failMissing("dimension", "missing required key (1, 2 or 3)");
        c.dim = static_cast<int>(t.integer("dimension", 0));
        if (c.dim < 1 || c.dim > 3) t.fail("dimension", "must be 1, 2 or 3");
        c.endTime = t.positive("end_time");
        // output times closer than 1e-15 s are one (the step loop's rounding): a shorter run would be
        // merged into its start and take no step (a review's 1e-15 s reported end_time 0)
        if (c.endTime < kMinEndTime)
            t.fail("end_time", fmt::format("{:g} s is below {:g} s, shorter than any time step", c.endTime, kMinEndTime));
        t.finish();
    }
    for (const auto& t : top.tables("material")) {
        Material m = readMaterial(t, file.parent_path());
        for (const auto& other : c.materials)
            if (other.name == m.name) t.fail("name", "material '" + m.name + "' is defined twice");
        c.materials.push_back(std::move(m));
        c.minFlawsLines.push_back(t.line("min_flaws"));
        c.materialLines.push_back(t.line());
    }
    if (c.materials.empty()) top.failMissing("material", "at least one [[material]] is required");
    for (const auto& t : top.tables("region")) c.regions.push_back(readRegion(t, c));
    if (c.regions.empty()) top.failMissing("region", "at least one [[region]] is required");
    for (const auto& t : top.tables("detonator")) {
        DetonatorSpec d;
        d.line = t.line();
        d.position = t.vector("position", c.dim);
        d.time = t.nonNegative("time", 0.0);
        if (t.has("normal")) d.normal = unitNormal(t, "normal", c.dim);
        t.finish();
        c.detonators.push_back(d);
    }
    bool hasExplosive = false;
    for (const auto& r : c.regions) hasExplosive |= c.materials[r.material].kind() == MaterialKind::Explosive;
    if (hasExplosive && c.detonators.empty())
        top.fail("detonator", "the case has an explosive but no [[detonator]]");
    for (const auto& t : top.tables("gauge")) {
        GaugeSpec g;
        g.line = t.line("position");
        g.name = t.string("name");
        requireFileName(t, "name", g.name);
        g.position = t.vector("position", c.dim);
        const std::string mode = t.string("mode", "material");
        if (mode != "material" && mode != "fixed") t.fail("mode", "must be \"material\" or \"fixed\"");
        g.follow = mode == "material";
        t.finish();
        for (const auto& o : c.gauges)
            if (o.name == g.name) t.fail("name", "gauge '" + g.name + "' is defined twice");
        c.gauges.push_back(g);
    }
    for (const auto& t : top.tables("joint")) {
        JointSpec j;
        j.line = t.line();
        j.point = t.vector("point", c.dim);
        j.normal = unitNormal(t, "normal", c.dim);
        j.width = t.nonNegative("width", 0.0);
        j.strengthFactor = t.positive("strength_factor", 0.1);
        if (j.strengthFactor > 1) t.fail("strength_factor", "must lie in (0, 1]");
        j.initialDamage = t.nonNegative("initial_damage", 0.0);
        if (j.initialDamage > 1) t.fail("initial_damage", "must lie in [0, 1]");
        j.aperture = t.nonNegative("aperture", 0.0);
        t.finish();
        c.joints.push_back(j);
        const auto open = std::count_if(c.joints.begin(), c.joints.end(), [](const JointSpec& k) { return k.aperture > 0; });
        if (open > kMaxOpenJoints)
            t.fail("aperture", "at most " + std::to_string(kMaxOpenJoints) + " joints may have an aperture");
    }
    {
        auto t = *top.optionalTable("burn");
        // Two ways to give the burn interval (Eq. 2's n_b, or a reaction-zone length): one at most,
        // and only the one in use goes to used_parameters.toml.
        if (t.has("reaction_zone")) {
            if (t.has("n_b")) t.fail("n_b", "give n_b or reaction_zone, not both");
            c.burn.reactionZone = t.nonNegative("reaction_zone", 0.0);
            c.burn.line = t.line("reaction_zone");
        } else {
            c.burn.nb = t.positive("n_b", c.burn.nb);
            c.burn.line = t.line("n_b");
        }
        t.finish();
    }
    readNumerics(*top.optionalTable("numerics"), c.numerics);
    for (std::size_t i = 0; i < c.regions.size(); ++i)
        if (!(c.regions[i].velocity.norm() < c.numerics.maxVelocity))
            throw InputError(fname, c.regions[i].velocityLine, fmt::format("region[{}].velocity", i),
                             fmt::format("{:g} m/s is not below numerics.max_velocity ({:g} m/s), the runaway limit",
                                         c.regions[i].velocity.norm(), c.numerics.maxVelocity));
    {
        auto t = *top.optionalTable("output");
        c.output.times = t.numbers("times", {});
        if (static_cast<double>(c.output.times.size()) > kMaxSnapshots)
            t.fail("times", fmt::format("lists {} output times, more than {:g}", c.output.times.size(), kMaxSnapshots));
        for (double x : c.output.times)
            if (x < 0 || x > c.endTime) t.fail("times", fmt::format("output time {} lies outside [0, end_time]", x));
        c.output.every = t.nonNegative("every", 0.0);
        if (c.output.every > 0 && c.endTime / c.output.every > kMaxSnapshots) {
            const auto [given, limit] = distinctDigits(c.endTime / c.output.every, kMaxSnapshots);
            t.fail("every", fmt::format("gives {} snapshots up to end_time, more than {}", given, limit));
        }
        c.output.vtu = t.boolean("vtu", true);
        // 1D only: in 2D and 3D accepted (cases share [output] tables) and recorded as false.
        c.output.profiles = t.boolean("profiles", c.dim == 1) && c.dim == 1;
        if (auto* echoed = c.used["output"].as_table()) echoed->insert_or_assign("profiles", c.output.profiles);
        c.output.gaugeEvery = t.nonNegative("gauge_every", 0.0);
        c.output.gaugeEveryLine = t.line("gauge_every");
        t.finish();
    }
    if (top.has("exact")) {
        auto t = top.table("exact");
        // The exact solutions are 1D (physics.md section 3; the Riemann problem of Toro ch. 4)
        if (c.dim != 1) t.fail("type", "exact solutions are 1D only: an [exact] table needs dimension = 1");
        c.exact.type = t.string("type");
        if (c.exact.type != "riemann" && c.exact.type != "detonation")
            t.fail("type", "must be \"riemann\" or \"detonation\"");
        // each key belongs to one type: x0 (the discontinuity) to riemann, end to detonation
        if (c.exact.type == "riemann") {
            if (t.has("end")) t.fail("end", "applies to type = \"detonation\" only");
            c.exact.x0 = t.number("x0", 0.5);
            checkRiemannDiscontinuity(t, c);
        } else {
            if (t.has("x0")) t.fail("x0", "applies to type = \"riemann\" only");
            c.exact.end = t.string("end", "free_surface");
            if (c.exact.end != "free_surface" && c.exact.end != "rigid_wall")
                t.fail("end", "must be \"free_surface\" or \"rigid_wall\"");
        }
        t.finish();
    }
    top.finish();
    return c;
}

}  // namespace blastsph
