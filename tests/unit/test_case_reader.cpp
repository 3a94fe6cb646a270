// Tests of the case-file reader (io/CaseReader.cpp, io/TomlTable.cpp) and of the input checks of
// the particle set-up (sim/Setup.cpp): valid cases with their documented defaults, and one case per
// class of input error, each of which must throw InputError naming the file, the line and the key.
#include "core/Error.hpp"
#include "analysis/ExactCase.hpp"
#include "io/CaseSpec.hpp"
#include "io/CaseWarnings.hpp"
#include "io/Shapes.hpp"
#include "material/DruckerPrager.hpp"
#include "sim/Run.hpp"
#include "sim/Setup.hpp"
#include "sim/SetupReport.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <variant>

#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <tuple>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace blastsph;

namespace {

class CaseReaderTest : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() / fmt::format("blastsph_test_case_reader_{}_{}", ::getpid(), info->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    fs::path write(const std::string& name, const std::string& text) const {
        const fs::path p = dir_ / name;
        std::ofstream(p, std::ios::binary) << text;
        return p;
    }
    /// Writes `text` as `name` and reads it: the case must be refused with an InputError naming
    /// the file, the first line containing `at` and `key` (expectNames). Returns the error.
    InputError refused(const std::string& name, const std::string& text, const std::string& at, const std::string& key) const;
    fs::path dir_;
};

/// 1-based line of the first line of `text` containing `marker` (0 if none).
long lineOf(const std::string& text, const std::string& marker) {
    std::istringstream in(text);
    std::string l;
    for (long n = 1; std::getline(in, l); ++n)
        if (l.find(marker) != std::string::npos) return n;
    return 0;
}

/// Calls f, which must throw InputError; returns it (fails the test otherwise).
InputError expectInputError(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e;
    } catch (const std::exception& e) {
        ADD_FAILURE() << "expected InputError, got another exception: " << e.what();
        return InputError("", 0, "", "wrong exception");
    }
    ADD_FAILURE() << "expected InputError, nothing was thrown";
    return InputError("", 0, "", "nothing thrown");
}

/// The error names file, line and key in its fields and in its message.
void expectNames(const InputError& e, const fs::path& file, long line, const std::string& key) {
    EXPECT_EQ(e.file(), file.string()) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    EXPECT_NE(what.find(fmt::format("{}:{}", file.string(), line)), std::string::npos) << what;
    if (!key.empty()) {
        EXPECT_NE(what.find("'" + key + "'"), std::string::npos) << what;
    }
}

InputError CaseReaderTest::refused(const std::string& name, const std::string& text, const std::string& at,
                                   const std::string& key) const {
    const fs::path f = write(name, text);
    const InputError e = expectInputError([&] { readCase(f); });
    expectNames(e, f, lineOf(text, at), key);
    return e;
}

// A minimal valid 1D TNT case (material from the data directory), no [numerics], no [burn].
const std::string kTnt = R"([case]
name = "mini"
dimension = 1
end_time = 1e-6

[[material]]
name = "tnt"
file = "data/explosives/tnt.toml"

[[region]]
material = "tnt"
spacing = 1e-3
shape = { type = "segment", min = 0.0, max = 0.02 }

[[detonator]]
position = 0.0
)";

/// `text` with the first `from` replaced by `to`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
    text.replace(text.find(from), from.size(), to);
    return text;
}

/// A minimal valid gas case head for the error classes: one inline ideal-gas material, "air", in
/// `dimension` dimensions; tests append regions.
std::string gasHead(int dimension) {
    return fmt::format(R"([case]
name = "gas"
dimension = {}
end_time = 1e-3

[[material]]
name = "air"
type = "ideal_gas"
gamma = 1.4
rho0 = 1.2
)", dimension);
}
const std::string kGasHead = gasHead(1);
const std::string kGasRegion = "\n[[region]]\nmaterial = \"air\"\nspacing = 0.01\n"
                               "shape = { type = \"segment\", min = 0.0, max = 1.0 }\n";

}  // namespace

// ---------------------------------------------------------------------------------------------
// Valid cases

TEST_F(CaseReaderTest, DefaultsAreFilled) {
    const fs::path f = write("mini.toml", kTnt);
    const CaseSpec c = readCase(f);
    EXPECT_EQ(c.name, "mini");
    EXPECT_EQ(c.dim, 1);
    EXPECT_DOUBLE_EQ(c.endTime, 1e-6);
    EXPECT_DOUBLE_EQ(c.numerics.cfl, 0.3);
    EXPECT_DOUBLE_EQ(c.numerics.xsphEpsilon, 0.5);
    EXPECT_DOUBLE_EQ(c.numerics.alphaInitial, 1.0);
    EXPECT_DOUBLE_EQ(c.numerics.alphaMin, 0.1);
    EXPECT_DOUBLE_EQ(c.numerics.alphaMax, 2.0);
    EXPECT_DOUBLE_EQ(c.numerics.betaOverAlpha, 2.0);
    EXPECT_DOUBLE_EQ(c.numerics.switchEll, 0.2);
    EXPECT_DOUBLE_EQ(c.numerics.hMaxFactor, 4.0);
    EXPECT_DOUBLE_EQ(c.numerics.accelerationFactor, 0.25);
    EXPECT_TRUE(c.numerics.viscositySwitch);
    EXPECT_DOUBLE_EQ(c.burn.nb, 4.0);
    EXPECT_FALSE(c.burn.reactionZone.has_value());
    ASSERT_EQ(c.regions.size(), 1u);
    EXPECT_DOUBLE_EQ(c.regions[0].hFactor, 1.2);
    EXPECT_DOUBLE_EQ(c.regions[0].spacing, 1e-3);
    EXPECT_FALSE(c.regions[0].density.has_value());
    EXPECT_EQ(c.regions[0].line, lineOf(kTnt, "[[region]]"));
    ASSERT_EQ(c.detonators.size(), 1u);
    EXPECT_DOUBLE_EQ(c.detonators[0].time, 0.0);
    EXPECT_EQ(c.detonators[0].line, lineOf(kTnt, "[[detonator]]"));
    EXPECT_TRUE(c.output.vtu);
    EXPECT_TRUE(c.output.profiles);  // 1D default
    EXPECT_TRUE(c.exact.type.empty());
}

TEST_F(CaseReaderTest, UsedTableHoldsDefaults) {
    const CaseSpec c = readCase(write("mini.toml", kTnt));
    const toml::table& u = c.used;
    EXPECT_EQ(u["numerics"]["cfl"].value<double>(), 0.3);
    EXPECT_EQ(u["numerics"]["xsph_epsilon"].value<double>(), 0.5);
    EXPECT_EQ(u["numerics"]["alpha_initial"].value<double>(), 1.0);
    EXPECT_EQ(u["numerics"]["alpha_min"].value<double>(), 0.1);
    EXPECT_EQ(u["numerics"]["alpha_max"].value<double>(), 2.0);
    EXPECT_EQ(u["numerics"]["h_max_factor"].value<double>(), 4.0);
    EXPECT_EQ(u["burn"]["n_b"].value<double>(), 4.0);
    EXPECT_EQ(u["case"]["end_time"].value<double>(), 1e-6);
    EXPECT_EQ(u["case"]["dimension"].value<int64_t>(), 1);
    EXPECT_EQ(u["region"][0]["h_factor"].value<double>(), 1.2);
    EXPECT_EQ(u["region"][0]["spacing"].value<double>(), 1e-3);
    EXPECT_EQ(u["detonator"][0]["time"].value<double>(), 0.0);
    EXPECT_EQ(u["material"][0]["name"].value<std::string>(), "tnt");
}

TEST_F(CaseReaderTest, GivenValuesOverrideDefaults) {
    const std::string text = kTnt + R"(
[numerics]
cfl = 0.25
xsph_epsilon = 0.0
alpha_min = 0.05
h_max_factor = 3.0
gradient_correction = true

[burn]
n_b = 6
)";
    const CaseSpec c = readCase(write("over.toml", text));
    EXPECT_DOUBLE_EQ(c.numerics.cfl, 0.25);
    EXPECT_DOUBLE_EQ(c.numerics.xsphEpsilon, 0.0);
    EXPECT_DOUBLE_EQ(c.numerics.alphaMin, 0.05);
    EXPECT_DOUBLE_EQ(c.numerics.alphaMax, 2.0);
    EXPECT_DOUBLE_EQ(c.numerics.hMaxFactor, 3.0);
    EXPECT_TRUE(c.numerics.gradientCorrection);
    EXPECT_DOUBLE_EQ(c.numerics.gradientCorrectionLimit, 1.25);
    EXPECT_DOUBLE_EQ(c.burn.nb, 6.0);
    EXPECT_EQ(c.used["numerics"]["cfl"].value<double>(), 0.25);
    EXPECT_EQ(c.used["burn"]["n_b"].value<double>(), 6.0);
}

TEST_F(CaseReaderTest, ContinuityForms) {
    auto read = [&](const std::string& form) {
        return readCase(write("cont.toml", kTnt + "\n[numerics]\ncontinuity = \"" + form + "\"\n")).numerics;
    };
    EXPECT_FALSE(read("paper").volumeContinuity);
    EXPECT_TRUE(read("volume").volumeContinuity);
    EXPECT_FALSE(read("volume").volumeContinuityGasOnly);
    EXPECT_TRUE(read("volume_gas").volumeContinuity);
    EXPECT_TRUE(read("volume_gas").volumeContinuityGasOnly);
    EXPECT_FALSE(read("volume_gas").volumeContinuityBounded);
    EXPECT_TRUE(read("volume_bounded").volumeContinuity);
    EXPECT_FALSE(read("volume_bounded").volumeContinuityGasOnly);
    EXPECT_TRUE(read("volume_bounded").volumeContinuityBounded);
    EXPECT_FALSE(read("volume").volumeContinuityBounded);
    EXPECT_THROW(read("summation"), InputError);
}

TEST_F(CaseReaderTest, InterfaceStressRules) {
    auto read = [&](const std::string& rule) {
        return readCase(write("iface.toml", kTnt + "\n[numerics]\ninterface_stress = \"" + rule + "\"\n")).numerics;
    };
    EXPECT_FALSE(readCase(write("iface_default.toml", kTnt)).numerics.interfaceStressMirrored);
    EXPECT_FALSE(read("paper").interfaceStressMirrored);
    EXPECT_TRUE(read("mirrored").interfaceStressMirrored);
    refused("iface_bad.toml", kTnt + "\n[numerics]\ninterface_stress = \"mirror\"\n", "interface_stress",
            "numerics.interface_stress");
}

TEST_F(CaseReaderTest, MaxDensityRatioAboveOne) {
    auto read = [&](const std::string& value) {
        const std::string text = kTnt + "\n[numerics]\nmax_density_ratio = " + value + "\n";
        return readCase(write("rho_max.toml", text)).numerics.maxDensityRatio;
    };
    EXPECT_DOUBLE_EQ(readCase(write("rho_default.toml", kTnt)).numerics.maxDensityRatio, 100.0);
    EXPECT_DOUBLE_EQ(read("5.0"), 5.0);
    for (const char* bad : {"1.0", "0.5", "-2.0"}) {
        const std::string text = kTnt + "\n[numerics]\nmax_density_ratio = " + bad + "\n";
        refused("rho_bad.toml", text, "max_density_ratio", "numerics.max_density_ratio");
    }
}

// The burn interval is given by n_b or by a reaction-zone length, not both (the zone would win
// silently), and used_parameters.toml records only the one in use, so that it reads back as a case.
TEST_F(CaseReaderTest, BurnIntervalIsNbOrReactionZone) {
    const CaseSpec zone = readCase(write("zone.toml", kTnt + "\n[burn]\nreaction_zone = 6e-4\n"));
    ASSERT_TRUE(zone.burn.reactionZone.has_value());
    EXPECT_DOUBLE_EQ(*zone.burn.reactionZone, 6e-4);
    EXPECT_EQ(zone.used["burn"]["reaction_zone"].value<double>(), 6e-4);
    EXPECT_FALSE(zone.used["burn"]["n_b"]);
    const CaseSpec again = readCase(write("zone_used.toml", usedParametersToml(zone)));
    ASSERT_TRUE(again.burn.reactionZone.has_value());
    EXPECT_DOUBLE_EQ(*again.burn.reactionZone, 6e-4);

    const std::string both = kTnt + "\n[burn]\nreaction_zone = 6e-4\nn_b = 4\n";
    const InputError e = refused("both.toml", both, "n_b = 4", "burn.n_b");
    EXPECT_NE(std::string(e.what()).find("not both"), std::string::npos) << e.what();
}

// The burn interval every explosive particle gets from setupParticles (physics.md section 2,
// Eq. 1-2; docs/design.md "Detonators", README [burn]): Delta t_b = n_b dx / (D_CJ sqrt(d)) on a
// lattice of spacing dx in d = 1, 2, 3 dimensions (n_b = 4 by default), and w / D_CJ whatever d
// when the case gives reaction_zone = w. Exact to round-off.
TEST_F(CaseReaderTest, SetupGivesTheBurnIntervalOfEq2OrTheReactionZone) {
    const double dx = 5e-4;
    for (int d = 1; d <= 3; ++d) {
        const std::string hi = d == 1 ? "0.002" : d == 2 ? "[0.002, 0.0015]" : "[0.002, 0.0015, 0.001]";
        const std::string lo = d == 1 ? "0.0" : d == 2 ? "[0.0, 0.0]" : "[0.0, 0.0, 0.0]";
        const std::string head = fmt::format(R"([case]
name = "burn_interval"
dimension = {0}
end_time = 1e-6

[[material]]
name = "tnt"
file = "data/explosives/tnt.toml"

[[region]]
material = "tnt"
spacing = {1}
shape = {{ type = "{2}", min = {3}, max = {4} }}

[[detonator]]
position = {3}
)", d, dx, d == 1 ? "segment" : "box", lo, hi);
        for (const std::string burn : {"", "\n[burn]\nn_b = 6\n", "\n[burn]\nreaction_zone = 6e-4\n"}) {
            const CaseSpec c = readCase(write("burn_interval.toml", head + burn));
            const double Dcj = std::get<Jwl>(c.materials[0].eos).Dcj;
            EXPECT_EQ(Dcj, 6930.0);  // physics.md section 2, TNT
            const double nb = burn.find("n_b = 6") != std::string::npos ? 6.0 : 4.0;
            const double expected = burn.find("reaction_zone") != std::string::npos
                                        ? 6e-4 / Dcj
                                        : nb * dx / (Dcj * std::sqrt(static_cast<double>(d)));
            std::vector<double> intervals;
            if (d == 1) intervals = setupParticles<1>(c).burnInterval;
            if (d == 2) intervals = setupParticles<2>(c).burnInterval;
            if (d == 3) intervals = setupParticles<3>(c).burnInterval;
            const std::size_t count[] = {4, 4 * 3, 4 * 3 * 2};  // the lattice of the box
            ASSERT_EQ(intervals.size(), count[d - 1]);
            std::size_t differ = 0;  // particles other than within 4 ulp
            for (double dtb : intervals) differ += std::abs(dtb - expected) > 4 * std::numeric_limits<double>::epsilon() * expected;
            EXPECT_DOUBLE_EQ(intervals[0], expected) << "dimension " << d << ", [burn] '" << burn << "'";
            EXPECT_EQ(differ, 0u) << "dimension " << d << ", [burn] '" << burn << "'";
        }
    }
}

// A data file is looked up next to the case, then in the current directory, then in the source
// tree: a copy of the repository, run from its root, reads its own data/ (a review edited a
// copy's data file and got the source tree's). The case sits in a subfolder, as cases/*.toml do.
TEST_F(CaseReaderTest, DataFilesOfTheCurrentDirectoryComeBeforeTheSourceTree) {
    fs::create_directories(dir_ / "cases");
    fs::create_directories(dir_ / "data" / "explosives");
    std::ifstream in(std::string(BLASTSPH_SOURCE_DIR) + "/data/explosives/tnt.toml");
    std::stringstream tnt;
    tnt << in.rdbuf();
    std::string edited = tnt.str();
    const auto at = edited.find("rho0 = 1630");
    ASSERT_NE(at, std::string::npos);
    edited.replace(at, 11, "rho0 = 1600");
    write("data/explosives/tnt.toml", edited);
    const fs::path c = write("cases/mini.toml", kTnt);
    const fs::path before = fs::current_path();
    fs::current_path(dir_);
    const CaseSpec fromCopy = readCase(c);
    fs::current_path(before);  // elsewhere: the source tree's
    const CaseSpec fromSource = readCase(c);
    EXPECT_DOUBLE_EQ(fromCopy.materials[0].rho0, 1600.0);
    EXPECT_DOUBLE_EQ(fromSource.materials[0].rho0, 1630.0);
}

TEST_F(CaseReaderTest, MaterialFromDataDirectoryResolves) {
    const CaseSpec c = readCase(write("mini.toml", kTnt));
    ASSERT_EQ(c.materials.size(), 1u);
    const Material& m = c.materials[0];
    EXPECT_EQ(m.name, "tnt");  // the case's name, not the data file's
    EXPECT_EQ(m.kind(), MaterialKind::Explosive);
    EXPECT_DOUBLE_EQ(m.rho0, 1630.0);
    const Jwl* j = std::get_if<Jwl>(&m.eos);
    ASSERT_NE(j, nullptr);
    EXPECT_DOUBLE_EQ(j->rho0, 1630.0);
    EXPECT_DOUBLE_EQ(j->A, 371.2e9);
    EXPECT_DOUBLE_EQ(j->B, 3.231e9);
    EXPECT_DOUBLE_EQ(j->R1, 4.15);
    EXPECT_DOUBLE_EQ(j->R2, 0.95);
    EXPECT_DOUBLE_EQ(j->omega, 0.30);
    EXPECT_DOUBLE_EQ(j->E0, 7.0e9);
    EXPECT_DOUBLE_EQ(j->Dcj, 6930.0);
    EXPECT_DOUBLE_EQ(m.e0, 7.0e9 / 1630.0);
    EXPECT_NE(m.source.find("tnt.toml"), std::string::npos) << m.source;
    EXPECT_NE(m.source.find("Dobratz"), std::string::npos) << m.source;
}

TEST_F(CaseReaderTest, MaterialFileNextToCaseResolvesAndRockParses) {
    write("mygas.toml", "name = \"my gas\"\ntype = \"ideal_gas\"\ngamma = 1.667\nrho0 = 0.5\ne0 = 100.0\n");
    const std::string text = R"([case]
dimension = 2
end_time = 1e-3

[[material]]
name = "g"
file = "mygas.toml"

[[material]]
name = "rock"
file = "data/rocks/paper_rock.toml"
damage = false
damage_growth = "cube_root"
damage_cap = false
min_flaws = 12

[[region]]
material = "g"
spacing = 0.1
shape = { type = "box", min = [0.0, 0.0], max = [1.0, 1.0] }
)";
    const fs::path f = write("two.toml", text);
    const CaseSpec c = readCase(f);
    EXPECT_EQ(c.name, "two");  // default: the file's stem
    ASSERT_EQ(c.materials.size(), 2u);
    const IdealGas* g = std::get_if<IdealGas>(&c.materials[0].eos);
    ASSERT_NE(g, nullptr);
    EXPECT_DOUBLE_EQ(g->gamma, 1.667);
    EXPECT_DOUBLE_EQ(c.materials[0].rho0, 0.5);
    EXPECT_DOUBLE_EQ(c.materials[0].e0, 100.0);
    EXPECT_NE(c.materials[0].source.find((dir_ / "mygas.toml").string()), std::string::npos) << c.materials[0].source;
    const Material& r = c.materials[1];
    ASSERT_TRUE(r.solid.has_value());
    EXPECT_EQ(r.kind(), MaterialKind::Solid);
    EXPECT_DOUBLE_EQ(r.rho0, 2261.0);
    EXPECT_DOUBLE_EQ(r.solid->E, 17.83e9);
    EXPECT_NEAR(r.solid->K, 17.83e9 / (3 * (1 - 2 * 0.271)), 1.0);
    EXPECT_NEAR(r.solid->G, 17.83e9 / (2 * (1 + 0.271)), 1.0);
    EXPECT_FALSE(r.solid->damage);  // the case's switch wins over the data file
    EXPECT_TRUE(r.solid->plasticity);
    EXPECT_EQ(r.solid->crackGrowth, CrackGrowth::CubeRoot);
    EXPECT_FALSE(r.solid->damageCap);
    EXPECT_EQ(r.solid->minFlaws, 12);
    // the defaults: physics.md's growth law, cap and one flaw per particle at least
    const CaseSpec d = readCase(write("two_defaults.toml", text.substr(0, text.find("damage_growth")) +
                                                               text.substr(text.find("\n[[region]]"))));
    EXPECT_EQ(d.materials[1].solid->crackGrowth, CrackGrowth::Linear);
    EXPECT_TRUE(d.materials[1].solid->damageCap);
    EXPECT_EQ(d.materials[1].solid->minFlaws, 1);
    for (const std::string bad : {"damage_growth = \"square\"", "min_flaws = 0"}) {
        std::string t = text;
        const std::string key = bad.substr(0, bad.find(' '));
        const std::size_t at = t.find(key);
        t.replace(at, t.find('\n', at) - at, bad);
        const fs::path g = write("bad_growth.toml", t);
        expectNames(expectInputError([&] { readCase(g); }), g, lineOf(t, bad), "material[1]." + key);
    }
    EXPECT_EQ(c.dim, 2);
    EXPECT_FALSE(c.output.profiles);  // not 1D
}

TEST_F(CaseReaderTest, InlineMaterial) {
    const std::string text = kGasHead + R"(
[[region]]
material = "air"
spacing = 0.01
density = 2.0
energy = 3.0
velocity = 5.0
shape = { type = "segment", min = 0.0, max = 1.0 }
)";
    const CaseSpec c = readCase(write("gas.toml", text));
    ASSERT_EQ(c.materials.size(), 1u);
    EXPECT_EQ(c.materials[0].name, "air");
    EXPECT_EQ(c.materials[0].source, "inline");
    EXPECT_EQ(c.materials[0].kind(), MaterialKind::Gas);
    EXPECT_DOUBLE_EQ(std::get<IdealGas>(c.materials[0].eos).gamma, 1.4);
    EXPECT_DOUBLE_EQ(c.materials[0].rho0, 1.2);
    EXPECT_DOUBLE_EQ(c.materials[0].e0, 0.0);
    EXPECT_EQ(c.regions[0].density, 2.0);
    EXPECT_EQ(c.regions[0].energy, 3.0);
    EXPECT_DOUBLE_EQ(c.regions[0].velocity[0], 5.0);
    EXPECT_TRUE(c.detonators.empty());
    const Particles<1> P = setupParticles<1>(c);
    ASSERT_EQ(P.size(), 100u);
    EXPECT_DOUBLE_EQ(P.rho[0], 2.0);
    EXPECT_DOUBLE_EQ(P.e[0], 3.0);
    EXPECT_NEAR(P.mass[0], 2.0 * 0.01, 1e-15);
}

TEST_F(CaseReaderTest, RockStrengthFromCohesionAndFrictionAngle) {
    // The second Drucker-Prager calibration route (physics.md section 4): cohesion (Pa) and
    // friction angle (degrees) give the surface of fromCohesionFriction, stored as its uniaxial
    // strengths; the sigma_c/sigma_t route then rebuilds the same surface.
    const std::string head = R"([case]
dimension = 2
end_time = 1e-3

[[material]]
name = "rock"
type = "rock"
rho0 = 2261.0
E = 17.83e9
nu = 0.271
)";
    const std::string tail = R"(
[[region]]
material = "rock"
spacing = 0.1
shape = { type = "box", min = [0.0, 0.0], max = [1.0, 1.0] }
)";
    const CaseSpec c = readCase(write("cphi.toml", head + "cohesion = 20e6\nfriction_angle = 35.0\n" + tail));
    const SolidModel& s = *c.materials[0].solid;
    const DruckerPrager want = DruckerPrager::fromCohesionFriction(20e6, 35.0 * std::numbers::pi / 180.0);
    const DruckerPrager got = DruckerPrager::fromStrengths(s.sigmaC, s.sigmaT);
    EXPECT_NEAR(got.alphaPhi / want.alphaPhi, 1.0, 1e-12);
    EXPECT_NEAR(got.kc / want.kc, 1.0, 1e-12);
    EXPECT_GT(s.sigmaC, s.sigmaT);
    // phi = 0: von Mises, sigma_c = sigma_t = sqrt(3) c
    const CaseSpec vm = readCase(write("cphi0.toml", head + "cohesion = 20e6\nfriction_angle = 0.0\n" + tail));
    EXPECT_NEAR(vm.materials[0].solid->sigmaC / (std::sqrt(3.0) * 20e6), 1.0, 1e-12);
    EXPECT_NEAR(vm.materials[0].solid->sigmaT / (std::sqrt(3.0) * 20e6), 1.0, 1e-12);
    // errors name the key: both routes at once, an angle out of range, a missing half
    const std::string both = head + "sigma_c = 106e6\nsigma_t = 5e6\ncohesion = 20e6\nfriction_angle = 35.0\n" + tail;
    const fs::path f1 = write("cphi_both.toml", both);
    expectNames(expectInputError([&] { readCase(f1); }), f1, lineOf(both, "cohesion = 20e6"), "material[0].cohesion");
    const std::string steep = head + "cohesion = 20e6\nfriction_angle = 95.0\n" + tail;
    const fs::path f2 = write("cphi_steep.toml", steep);
    expectNames(expectInputError([&] { readCase(f2); }), f2, lineOf(steep, "friction_angle = 95.0"),
                "material[0].friction_angle");
    const std::string half = head + "cohesion = 20e6\n" + tail;
    const fs::path f3 = write("cphi_half.toml", half);
    EXPECT_NE(std::string(expectInputError([&] { readCase(f3); }).what()).find("friction_angle"), std::string::npos);
}

TEST(CaseReaderExamples, ShippedCasesParse) {
    const fs::path src(BLASTSPH_SOURCE_DIR);
    const CaseSpec tnt = readCase(src / "cases" / "tnt_1d.toml");
    EXPECT_EQ(tnt.name, "tnt_1d");
    EXPECT_EQ(tnt.dim, 1);
    EXPECT_DOUBLE_EQ(tnt.endTime, 14.4e-6);
    EXPECT_DOUBLE_EQ(tnt.regions.at(0).hFactor, 2.0);
    EXPECT_DOUBLE_EQ(tnt.burn.nb, 4.0);
    EXPECT_EQ(tnt.exact.type, "detonation");
    EXPECT_EQ(tnt.output.times.size(), 3u);
    ASSERT_EQ(tnt.gauges.size(), 1u);
    EXPECT_EQ(tnt.gauges[0].name, "x50mm");
    const Particles<1> P = setupParticles<1>(tnt);
    EXPECT_EQ(P.size(), 4000u);  // 0.1 m / 2.5e-5 m

    const CaseSpec sod = readCase(src / "cases" / "sod.toml");
    EXPECT_EQ(sod.regions.size(), 2u);
    EXPECT_EQ(sod.regions[1].pressure, 0.1);
    EXPECT_EQ(sod.exact.type, "riemann");
}

// used_parameters.toml holds every parameter a run used, those of the material data files
// included: written out and read back as a case, every shipped case gives the same parameters
// again (the same used_parameters.toml, to the digit) without its data files.
TEST(CaseReaderExamples, UsedParametersReReadToTheSameCase) {
    const fs::path src(BLASTSPH_SOURCE_DIR);
    const fs::path dir = fs::temp_directory_path() / fmt::format("blastsph_test_used_{}", ::getpid());
    fs::create_directories(dir);
    int n = 0;
    for (const auto& entry : fs::directory_iterator(src / "cases")) {
        if (entry.path().extension() != ".toml") continue;
        SCOPED_TRACE(entry.path().string());
        const CaseSpec c = readCase(entry.path());
        const std::string used = usedParametersToml(c);
        for (const auto& m : *c.used["material"].as_array()) {
            const toml::table& t = *m.as_table();
            EXPECT_FALSE(t.contains("file"));
            EXPECT_TRUE(t.contains("rho0") && t.contains("type"));
        }
        const fs::path copy = dir / entry.path().filename();
        std::ofstream(copy) << used;
        const CaseSpec again = readCase(copy);
        const std::string usedAgain = usedParametersToml(again);
        // the first line names the file read
        EXPECT_EQ(used.substr(used.find('\n')), usedAgain.substr(usedAgain.find('\n')));
        ASSERT_EQ(again.materials.size(), c.materials.size());
        for (std::size_t i = 0; i < c.materials.size(); ++i) {
            EXPECT_EQ(again.materials[i].rho0, c.materials[i].rho0);
            EXPECT_EQ(again.materials[i].e0, c.materials[i].e0);
            EXPECT_EQ(again.materials[i].source, c.materials[i].source);
            if (const Jwl* j = std::get_if<Jwl>(&c.materials[i].eos)) {
                const Jwl* k = std::get_if<Jwl>(&again.materials[i].eos);
                ASSERT_NE(k, nullptr);
                EXPECT_EQ(k->A, j->A);
                EXPECT_EQ(k->B, j->B);
                EXPECT_EQ(k->R1, j->R1);
                EXPECT_EQ(k->omega, j->omega);
                EXPECT_EQ(k->E0, j->E0);
                EXPECT_EQ(k->Dcj, j->Dcj);
                EXPECT_EQ(k->Pcj, j->Pcj);
            }
            ASSERT_EQ(again.materials[i].solid.has_value(), c.materials[i].solid.has_value());
            if (c.materials[i].solid) {
                const auto &s = *c.materials[i].solid, &r = *again.materials[i].solid;
                EXPECT_EQ(r.E, s.E);
                EXPECT_EQ(r.K, s.K);
                EXPECT_EQ(r.sigmaT, s.sigmaT);
                EXPECT_EQ(r.weibullK, s.weibullK);
                EXPECT_EQ(r.weibullM, s.weibullM);
                EXPECT_EQ(r.plasticity, s.plasticity);
            }
        }
        ++n;
    }
    fs::remove_all(dir);
    EXPECT_GE(n, 10);
}

// The example case of README.md ("Writing a case") is a valid case.
TEST(CaseReaderExamples, ReadmeExampleParses) {
    const fs::path src(BLASTSPH_SOURCE_DIR);
    std::ifstream in(src / "README.md");
    std::stringstream all;
    all << in.rdbuf();
    const std::string text = all.str();
    const auto section = text.find("## Writing a case");
    ASSERT_NE(section, std::string::npos);
    const auto begin = text.find("```toml\n", section);
    ASSERT_NE(begin, std::string::npos);
    const auto end = text.find("```", begin + 8);
    ASSERT_NE(end, std::string::npos);
    const fs::path dir = fs::temp_directory_path() / fmt::format("blastsph_test_readme_{}", ::getpid());
    fs::create_directories(dir);
    std::ofstream(dir / "readme_example.toml") << text.substr(begin + 8, end - begin - 8);
    CaseSpec c;
    EXPECT_NO_THROW(c = readCase(dir / "readme_example.toml"));
    EXPECT_EQ(c.dim, 1);
    EXPECT_EQ(c.joints.size(), 1u);
    EXPECT_EQ(c.gauges.size(), 1u);
    fs::remove_all(dir);
}

// ---------------------------------------------------------------------------------------------
// Error classes: each throws InputError with file, line and key.

TEST_F(CaseReaderTest, TomlSyntaxError) {
    const std::string text = kGasHead + "\n[[region]]\nmaterial = \"air\"\nspacing = = 0.01\n";
    const fs::path f = write("syntax.toml", text);
    const InputError e = expectInputError([&] { readCase(f); });
    expectNames(e, f, lineOf(text, "spacing = ="), "");
    EXPECT_NE(std::string(e.what()).find("syntax"), std::string::npos) << e.what();
}

// A key with a look-alike letter from another alphabet (a Cyrillic "е" in end_time) is named by
// the character and its code point: TOML's bare keys are ASCII. One in a string or a comment is
// not the error's cause and is not named.
TEST_F(CaseReaderTest, LetterOutsideAsciiInAKeyIsNamed) {
    const std::string text = replaced(kGasHead, "end_time", "# \xc3\xa9t\xc3\xa9 \"\xc3\xbc\"\n\xd0\xb5nd_time");
    const fs::path f = write("cyrillic.toml", text);
    const InputError e = expectInputError([&] { readCase(f); });
    expectNames(e, f, lineOf(text, "\xd0\xb5nd_time"), "");
    EXPECT_NE(std::string(e.what()).find("at '\xd0\xb5' (U+0435), a character outside ASCII"), std::string::npos) << e.what();
    const std::string quoted = replaced(kGasHead, "end_time", "x = \"\xc3\xbc\" = 3\nend_time");
    const fs::path g = write("quoted_unicode.toml", quoted);
    const std::string other = expectInputError([&] { readCase(g); }).what();
    EXPECT_EQ(other.find("outside ASCII"), std::string::npos) << other;
}

TEST_F(CaseReaderTest, UnterminatedArrayIsASyntaxError) {
    const std::string text = "[case]\ndimension = 1\nend_time = 1.0\ntimes = [0.1, 0.2\n[[material]]\n";
    const fs::path f = write("syntax2.toml", text);
    const InputError e = expectInputError([&] { readCase(f); });
    EXPECT_EQ(e.file(), f.string());
    // The error is at (or right after) the unterminated array.
    EXPECT_GE(e.line(), lineOf(text, "times ="));
    EXPECT_LE(e.line(), lineOf(text, "[[material]]"));
}

// A repeated table written with single brackets is a TOML error; the message says how to repeat one.
TEST_F(CaseReaderTest, RepeatedSingleBracketTableSaysDoubleBrackets) {
    const std::string text = kGasHead + kGasRegion + "\n[gauge]\nname = \"a\"\nposition = 0.2\n\n[gauge]\nname = \"b\"\nposition = 0.4\n";
    const fs::path f = write("single_bracket.toml", text);
    const InputError e = expectInputError([&] { readCase(f); });
    EXPECT_NE(std::string(e.what()).find("takes double brackets"), std::string::npos) << e.what();
    // a vector of the wrong length names the length it needs
    const std::string disc = gasHead(2) + "\n[[region]]\nmaterial = \"air\"\nspacing = 0.01\n"
                             "shape = { type = \"disc\", center = [0.5, 0.5, 0.5], radius = 0.2 }\n";
    const fs::path g = write("disc_centre.toml", disc);
    const InputError d = expectInputError([&] { readCase(g); });
    EXPECT_NE(std::string(d.what()).find("must be an array of 2 numbers"), std::string::npos) << d.what();
}

TEST_F(CaseReaderTest, UnknownKey) {
    const std::string text = kGasHead + R"(
[[region]]
material = "air"
spacing = 0.01
shape = { type = "segment", min = 0.0, max = 1.0 }

[numerics]
cfl = 0.3
cfll = 0.3
)";
    const InputError e = refused("unknown.toml", text, "cfll", "numerics.cfll");
    EXPECT_NE(std::string(e.what()).find("unknown key"), std::string::npos) << e.what();
}

TEST_F(CaseReaderTest, UnknownKeyInRegionAndTopLevel) {
    {
        const std::string text = kGasHead + "\n[[region]]\nmaterial = \"air\"\nspacing = 0.01\nspcing = 0.01\n"
                                            "shape = { type = \"segment\", min = 0.0, max = 1.0 }\n";
        const fs::path f = write("unknown_region.toml", text);
        expectNames(expectInputError([&] { readCase(f); }), f, lineOf(text, "spcing"), "region[0].spcing");
    }
    {
        const std::string text = kGasHead + "\n[[region]]\nmaterial = \"air\"\nspacing = 0.01\n"
                                            "shape = { type = \"segment\", min = 0.0, max = 1.0 }\n\n[outputs]\nvtu = false\n";
        refused("unknown_top.toml", text, "[outputs]", "outputs");
    }
}

TEST_F(CaseReaderTest, MissingKey) {
    const std::string text = kGasHead + R"(
[[region]]
material = "air"
shape = { type = "segment", min = 0.0, max = 1.0 }
)";
    const fs::path f = write("missing.toml", text);
    const InputError e = expectInputError([&] { readCase(f); });
    // The key is absent: the line is the region's.
    expectNames(e, f, lineOf(text, "[[region]]"), "region[0].spacing");
    EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos) << e.what();
}

TEST_F(CaseReaderTest, MisspeltRequiredKeyIsNamed) {
    // A misspelt required key is never read: the message names it and its line, not only the key
    // it should have been.
    struct Case { std::string from, to, key; };
    const std::vector<Case> cases = {
        {"spacing = 0.01", "spacng = 0.01", "region[0].spacing"},
        {"rho0 = 1.2", "rho = 1.2", "material[0].rho0"},
        {"end_time = 1e-3", "endtime = 1e-3", "case.end_time"},
        {"[[material]]", "[[materal]]", "material"},
    };
    for (const Case& c : cases) {
        std::string text = kGasHead + "\n[[region]]\nmaterial = \"air\"\nspacing = 0.01\n"
                                      "shape = { type = \"segment\", min = 0.0, max = 1.0 }\n";
        text.replace(text.find(c.from), c.from.size(), c.to);
        const fs::path f = write("misspelt.toml", text);
        const InputError e = expectInputError([&] { readCase(f); });
        expectNames(e, f, lineOf(text, c.to), c.key);
        const std::string given = c.to.substr(0, c.to.find(' ') == std::string::npos ? c.to.size() : c.to.find(' '));
        const std::string bare = given.front() == '[' ? given.substr(2, given.size() - 4) : given;
        EXPECT_NE(std::string(e.what()).find("'" + bare + "'"), std::string::npos) << e.what();
    }
    // Keys of one or two letters are each one edit from every other: only a difference of case is
    // taken for a misspelling (an explosive's data given as rock was asked if its 'A' meant 'E').
    const std::string rock = kGasHead + R"(
[[material]]
name = "stone"
type = "rock"
rho0 = 2261.0
A = 17.83e9
nu = 0.271
sigma_c = 106e6
sigma_t = 5e6
)";
    const fs::path f = write("one_letter.toml", rock);
    const std::string other = expectInputError([&] { readCase(f); }).what();
    EXPECT_NE(other.find("missing required key"), std::string::npos) << other;
    EXPECT_EQ(other.find("misspelling"), std::string::npos) << other;
    const fs::path g = write("one_letter_case.toml", replaced(rock, "A = ", "e = "));
    const InputError lower = expectInputError([&] { readCase(g); });
    expectNames(lower, g, lineOf(rock, "A = "), "material[1].E");
    EXPECT_NE(std::string(lower.what()).find("is 'e' on this line a misspelling of it?"), std::string::npos) << lower.what();
    // one character added or dropped at the end of a short key is a misspelling too: the error
    // names the line of the typo, not the material's header
    const std::string elastic = replaced(rock, "A = ", "E = ");
    for (const auto& [from, to, key] : std::vector<std::array<std::string, 3>>{
             {"E = ", "Ee = ", "material[1].E"}, {"E = ", "E0 = ", "material[1].E"}, {"nu = ", "nuu = ", "material[1].nu"},
             {"nu = ", "n = ", "material[1].nu"}}) {
        const fs::path h = write("short_typo.toml", replaced(elastic, from, to));
        const InputError typo = expectInputError([&] { readCase(h); });
        expectNames(typo, h, lineOf(elastic, from), key);
        const std::string given = to.substr(0, to.find(' '));
        EXPECT_NE(std::string(typo.what()).find("is '" + given + "' on this line a misspelling of it?"), std::string::npos)
            << typo.what();
    }
}

TEST_F(CaseReaderTest, UnknownKeySuggestsTheKnownOne) {
    const std::string text = kGasHead + kGasRegion + "\n[numerics]\ncfl = 0.3\nxsph_epsilom = 0.5\n";
    const InputError e = refused("suggest.toml", text, "xsph_epsilom", "numerics.xsph_epsilom");
    EXPECT_NE(std::string(e.what()).find("did you mean 'xsph_epsilon'"), std::string::npos) << e.what();
}

// An end time within the step loop's rounding of 0 would take no step and report end_time 0.
TEST_F(CaseReaderTest, EndTimeTooShort) {
    for (const char* bad : {"1e-15", "9e-13"})
        refused("short.toml", replaced(kTnt, "end_time = 1e-6", fmt::format("end_time = {}", bad)), "end_time", "case.end_time");
    EXPECT_NO_THROW(readCase(write("short_ok.toml", replaced(kTnt, "end_time = 1e-6", "end_time = 1e-12"))));
}

TEST_F(CaseReaderTest, MissingEndTime) {
    const std::string text = "[case]\ndimension = 1\n\n[[material]]\nname = \"air\"\ntype = \"ideal_gas\"\ngamma = 1.4\nrho0 = 1.0\n";
    refused("missing_end.toml", text, "[case]", "case.end_time");
}

TEST_F(CaseReaderTest, NegativeDensity) {
    const std::string text = kGasHead + R"(
[[region]]
material = "air"
spacing = 0.01
density = -1
shape = { type = "segment", min = 0.0, max = 1.0 }
)";
    const InputError e = refused("negative.toml", text, "density = -1", "region[0].density");
    EXPECT_NE(std::string(e.what()).find("positive"), std::string::npos) << e.what();
}

TEST_F(CaseReaderTest, NegativeMaterialDensity) {
    std::string text = kGasHead;
    text.replace(text.find("rho0 = 1.2"), 10, "rho0 = -1.2");
    text += kGasRegion;
    refused("negative_rho0.toml", text, "rho0 = -1.2", "material[0].rho0");
}

TEST_F(CaseReaderTest, NegativeJointAperture) {
    const std::string text = kGasHead + R"(
[[region]]
material = "air"
spacing = 0.01
shape = { type = "segment", min = 0.0, max = 1.0 }

[[joint]]
point = 0.5
normal = 1.0
aperture = -1e-3
)";
    refused("negative_aperture.toml", text, "aperture = -1e-3", "joint[0].aperture");
}

TEST_F(CaseReaderTest, DetonatorOutsideExplosive) {
    std::string text = kTnt;
    text.replace(text.find("position = 0.0"), 14, "position = 0.5");
    const fs::path f = write("detonator.toml", text);
    const CaseSpec c = readCase(f);  // only the set-up can see it
    const InputError e = expectInputError([&] { setupParticles<1>(c); });
    expectNames(e, f, lineOf(text, "[[detonator]]"), "detonator[0].position");
    EXPECT_NE(std::string(e.what()).find("detonator"), std::string::npos) << e.what();
    // The same case with the detonator inside is accepted.
    std::string ok = kTnt;
    ok.replace(ok.find("position = 0.0"), 14, "position = 0.0105");
    EXPECT_NO_THROW(setupParticles<1>(readCase(write("detonator_ok.toml", ok))));
}

namespace {
// A 2D TNT strip [0, 0.01] x [0, 0.004] lit by a plane detonator on the line y = 0.002.
const std::string kPlaneDetonator = R"([case]
dimension = 2
end_time = 1e-6

[[material]]
name = "tnt"
file = "data/explosives/tnt.toml"

[[region]]
material = "tnt"
spacing = 1e-3
shape = { type = "box", min = [0.0, 0.0], max = [0.01, 0.004] }

[[detonator]]
position = [0.005, 0.002]
normal = [0.0, 2.0]
time = 1e-7
)";
}  // namespace

TEST_F(CaseReaderTest, PlaneDetonatorLightsALine) {
    // t_b = t_k + |(x - x_k) . n| / D on both sides of the line, whatever x is (the normal is
    // normalised); a point detonator at the same place gives the distance to the point instead.
    const CaseSpec c = readCase(write("plane_detonator.toml", kPlaneDetonator));
    EXPECT_DOUBLE_EQ(c.detonators[0].normal.norm(), 1.0);
    const Particles<2> P = setupParticles<2>(c);
    const double D = std::get<Jwl>(c.materials[0].eos).Dcj;
    ASSERT_EQ(P.size(), 40u);
    for (std::size_t a = 0; a < P.size(); ++a)
        EXPECT_NEAR(P.burnTime[a], 1e-7 + std::abs(P.x[a][1] - 0.002) / D, 1e-18) << "particle " << a;
    std::string point = kPlaneDetonator;
    point.replace(point.find("normal = [0.0, 2.0]\n"), 20, "");
    const Particles<2> Q = setupParticles<2>(readCase(write("point_detonator.toml", point)));
    for (std::size_t a = 0; a < Q.size(); ++a) {
        const double r = std::hypot(Q.x[a][0] - 0.005, Q.x[a][1] - 0.002);
        EXPECT_NEAR(Q.burnTime[a], 1e-7 + r / D, 1e-18) << "particle " << a;
    }
}

// A charge painted from two regions (a decked charge: here the same TNT in two segments) is one
// charge: one detonator lights both, t_b = |x - x_k| / D through the join.
TEST_F(CaseReaderTest, ChargeOfTwoRegionsBurnsThrough) {
    std::string text = kTnt;
    text += "\n[[region]]\nmaterial = \"tnt\"\nspacing = 1e-3\nshape = { type = \"segment\", min = 0.02, max = 0.05 }\n";
    const CaseSpec c = readCase(write("deck.toml", text));
    const Particles<1> P = setupParticles<1>(c);
    const double D = std::get<Jwl>(c.materials[0].eos).Dcj;
    ASSERT_EQ(P.size(), 50u);
    for (std::size_t a = 0; a < P.size(); ++a) EXPECT_NEAR(P.burnTime[a], std::abs(P.x[a][0]) / D, 1e-18) << a;
}

// Two charges of one region, apart (a gap of more than one particle): a detonator lights only its
// own; a charge left without one is an error naming the region (it would never burn).
TEST_F(CaseReaderTest, SeparateChargesOfOneRegionNeedADetonatorEach) {
    std::string text = kTnt;
    const std::string segment = R"(shape = { type = "segment", min = 0.0, max = 0.02 })";
    text.replace(text.find(segment), segment.size(),
                 R"(shape = { type = "union", of = [{ type = "segment", min = 0.0, max = 0.01 }, )"
                 R"({ type = "segment", min = 0.013, max = 0.02 }] })");
    const fs::path f = write("two.toml", text);
    const CaseSpec c = readCase(f);
    const InputError e = expectInputError([&] { setupParticles<1>(c); });
    expectNames(e, f, lineOf(text, "[[region]]"), "region[0]");
    EXPECT_NE(std::string(e.what()).find("no detonator"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("7 particles"), std::string::npos) << e.what();
    const std::string both = text + "\n[[detonator]]\nposition = 0.02\ntime = 1e-6\n";
    const CaseSpec c2 = readCase(write("two_lit.toml", both));
    const Particles<1> P = setupParticles<1>(c2);
    const double D = std::get<Jwl>(c2.materials[0].eos).Dcj;
    ASSERT_EQ(P.size(), 17u);
    for (std::size_t a = 0; a < P.size(); ++a) {
        const double x = P.x[a][0];
        // the first charge from x = 0 at t = 0; the second from x = 0.02 at 1 us, even though the
        // first detonator's straight line would reach it earlier
        const double expected = x < 0.011 ? x / D : 1e-6 + (0.02 - x) / D;
        EXPECT_NEAR(P.burnTime[a], expected, 1e-18) << "x = " << x;
    }
}

TEST_F(CaseReaderTest, PlaneDetonatorAlongALatticeAxisWarnsBelowHFactor2) {
    // docs/validation.md: such a front is unstable at h = 1.2 dx, measured stable at 2 dx.
    const fs::path f = write("plane_warn.toml", kPlaneDetonator);
    const std::vector<std::string> w = caseWarnings(readCase(f));
    ASSERT_EQ(w.size(), 1u);
    EXPECT_NE(w[0].find(f.string() + ":" + std::to_string(lineOf(kPlaneDetonator, "[[detonator]]"))), std::string::npos) << w[0];
    EXPECT_NE(w[0].find("detonator[0].normal"), std::string::npos) << w[0];
    std::string wide = kPlaneDetonator;
    wide.replace(wide.find("spacing = 1e-3"), 14, "spacing = 1e-3\nh_factor = 2.0");
    EXPECT_TRUE(caseWarnings(readCase(write("plane_h2.toml", wide))).empty());
    const std::string corrected = kPlaneDetonator + "\n[numerics]\ngradient_correction = true\n";
    EXPECT_TRUE(caseWarnings(readCase(write("plane_corrected.toml", corrected))).empty());
    std::string tilted = kPlaneDetonator;
    tilted.replace(tilted.find("normal = [0.0, 2.0]"), 19, "normal = [1.0, 2.0]");
    EXPECT_TRUE(caseWarnings(readCase(write("plane_tilted.toml", tilted))).empty());
    std::string point = kPlaneDetonator;
    point.replace(point.find("normal = [0.0, 2.0]\n"), 20, "");
    EXPECT_TRUE(caseWarnings(readCase(write("point.toml", point))).empty());
}

TEST_F(CaseReaderTest, GradientCorrectionWithTheVolumeFormWarns) {
    // docs/design.md, "Continuity equation": the volume form let the corrected rock blast blow up;
    // "volume_bounded" does not. kTnt's 1D detonator warns too unless h_factor is 2: widen it.
    const std::string base = replaced(kTnt, "spacing = 1e-3", "spacing = 1e-3\nh_factor = 2.0");
    auto warnings = [&](const std::string& numerics) {
        const std::string text = base + "\n[numerics]\n" + numerics;
        const fs::path f = write("gc_volume.toml", text);
        return std::make_pair(caseWarnings(readCase(f)), fmt::format("{}:{}", f.string(), lineOf(text, "gradient_correction")));
    };
    const auto [w, at] = warnings("continuity = \"volume\"\ngradient_correction = true\n");
    ASSERT_EQ(w.size(), 1u);
    EXPECT_NE(w[0].find(at + ": key 'numerics.gradient_correction'"), std::string::npos) << w[0];
    EXPECT_NE(w[0].find("volume_bounded"), std::string::npos) << w[0];
    EXPECT_EQ(warnings("continuity = \"volume_gas\"\ngradient_correction = true\n").first.size(), 1u);
    EXPECT_TRUE(warnings("continuity = \"volume_bounded\"\ngradient_correction = true\n").first.empty());
    EXPECT_TRUE(warnings("gradient_correction = true\n").first.empty());  // Eq. 19
    EXPECT_TRUE(warnings("continuity = \"volume\"\n").first.empty());
}

TEST_F(CaseReaderTest, ElasticRockBesideAnExplosiveWarnsWithThePapersInterfaceStress) {
    // docs/design.md, "The interface stress depends on the axes": elastic rock and Eqs. 26-27 blew
    // the paper's blast up; with plasticity or damage, or the mirrored rule, no warning.
    const std::string text = std::string(R"([case]
dimension = 2
end_time = 1e-6

[[material]]
name = "rock"
file = "data/rocks/paper_rock.toml"
)") + "ROCK_KEYS" + R"(
[[material]]
name = "emulsion"
file = "data/explosives/emulsion.toml"

[[region]]
material = "rock"
spacing = 1e-3
shape = { type = "box", min = [-0.01, -0.01], max = [0.01, 0.01] }

[[region]]
material = "emulsion"
spacing = 1e-3
shape = { type = "disc", center = [0.0, 0.0], radius = 0.003 }

[[detonator]]
position = [0.0, 0.0]
)";
    auto warnings = [&](const std::string& rockKeys, const std::string& numerics) {
        const std::string t = replaced(text, "ROCK_KEYS", rockKeys) + numerics;
        return caseWarnings(readCase(write("elastic_rock.toml", t)));
    };
    const std::vector<std::string> w = warnings("plasticity = false\ndamage = false\n", "");
    ASSERT_EQ(w.size(), 1u);
    const fs::path f = dir_ / "elastic_rock.toml";
    EXPECT_NE(w[0].find(f.string() + ":5: key 'material[0]': rock 'rock' is elastic"), std::string::npos) << w[0];
    EXPECT_NE(w[0].find("interface_stress = \"mirrored\""), std::string::npos) << w[0];
    EXPECT_TRUE(warnings("plasticity = false\ndamage = false\n", "\n[numerics]\ninterface_stress = \"mirrored\"\n").empty());
    EXPECT_TRUE(warnings("damage = false\n", "").empty());
    EXPECT_TRUE(warnings("plasticity = false\n", "").empty());
}

TEST_F(CaseReaderTest, AnyDetonatorIn1DWarnsBelowHFactor2) {
    // In 1D every front is a plane one on the lattice: the paper's 1D case at h = 1.2 dx collapses
    // its time step (docs/validation.md), and a point detonator there used to pass silently.
    const fs::path f = write("point_1d.toml", kTnt);
    const std::vector<std::string> w = caseWarnings(readCase(f));
    ASSERT_EQ(w.size(), 1u);
    EXPECT_NE(w[0].find(fmt::format("{}:{}: key 'detonator[0].position'", f.string(), lineOf(kTnt, "[[detonator]]"))),
              std::string::npos) << w[0];
    EXPECT_TRUE(caseWarnings(readCase(write("point_1d_h2.toml", replaced(kTnt, "spacing = 1e-3", "spacing = 1e-3\nh_factor = 2.0")))).empty());
    EXPECT_TRUE(caseWarnings(readCase(write("point_1d_corrected.toml", kTnt + "\n[numerics]\ngradient_correction = true\n"))).empty());
}

TEST_F(CaseReaderTest, PlaneFrontWarningReadsTheRegionTheDetonatorSitsIn) {
    // A second, separate charge at h = 1.2 dx lit by a point detonator must not make the plane
    // detonator of a charge at h = 2 dx warn, and the warning names the lit region's h_factor.
    std::string wide = kPlaneDetonator;
    wide.replace(wide.find("spacing = 1e-3"), 14, "spacing = 1e-3\nh_factor = 2.0");
    const std::string second = "\n[[region]]\nmaterial = \"tnt\"\nspacing = 1e-3\nh_factor = 1.2\n"
                               "shape = { type = \"box\", min = [0.0, 0.01], max = [0.01, 0.014] }\n"
                               "\n[[detonator]]\nposition = [0.005, 0.012]\n";
    EXPECT_TRUE(caseWarnings(readCase(write("two_charges.toml", wide + second))).empty());
    // the other way round: the plane detonator in the narrow-kernel charge warns with its 1.2
    std::string narrowPlane = wide + second;
    narrowPlane.replace(narrowPlane.find("position = [0.005, 0.002]"), 25, "position = [0.005, 0.012]");
    narrowPlane.replace(narrowPlane.rfind("position = [0.005, 0.012]"), 25, "position = [0.005, 0.002]");
    const std::vector<std::string> w = caseWarnings(readCase(write("two_charges_narrow.toml", narrowPlane)));
    ASSERT_EQ(w.size(), 1u);
    EXPECT_NE(w[0].find("h_factor 1.2"), std::string::npos) << w[0];
}

TEST_F(CaseReaderTest, ABurnIntervalAsLongAsTheRunWarns) {
    // A reaction zone or n_b so large that no particle burns completely within end_time used to
    // pass silently (the charge then never detonates); the warning names the key and its line.
    const std::string point = replaced(replaced(kPlaneDetonator, "normal = [0.0, 2.0]\n", ""), "time = 1e-7\n", "");
    ASSERT_TRUE(caseWarnings(readCase(write("burn_ok.toml", point + "\n[burn]\nreaction_zone = 6e-4\n"))).empty());
    for (const std::string key : {"reaction_zone = 7e-3", "n_b = 1e300"}) {
        const std::string text = point + "\n[burn]\n" + key + "\n";
        const fs::path f = write("burn_long.toml", text);
        const std::vector<std::string> w = caseWarnings(readCase(f));
        ASSERT_EQ(w.size(), 1u) << key;
        const std::string name = key.substr(0, key.find(' '));
        EXPECT_NE(w[0].find(fmt::format("{}:{}: key 'burn.{}'", f.string(), lineOf(text, key), name)), std::string::npos) << w[0];
        EXPECT_NE(w[0].find("none of its explosive burns completely"), std::string::npos) << w[0];
    }
}

// An [exact] table in a 2D case used to pass `check` and `run`, and only `exact` refused it,
// naming no line.
TEST_F(CaseReaderTest, AnExactTableOutside1DIsRefused) {
    refused("exact_2d.toml", kPlaneDetonator + "\n[exact]\ntype = \"detonation\"\n", "type = \"detonation\"", "exact.type");
}

// A bad element of an array that spans lines: the key's line, and which element on which line.
TEST_F(CaseReaderTest, ABadArrayElementIsNamedWithItsLine) {
    const std::string text = kPlaneDetonator + "\n[output]\ntimes = [\n  0.1e-6,\n  0.2e-6,\n  nan,\n]\n";
    const InputError e = refused("times_nan.toml", text, "times = [", "output.times");
    EXPECT_NE(std::string(e.what()).find(fmt::format("element 3 (line {})", lineOf(text, "nan,"))), std::string::npos) << e.what();
    const std::string word = kPlaneDetonator + "\n[output]\ntimes = [0.1e-6, \"soon\"]\n";
    const InputError w = refused("times_word.toml", word, "times = [", "output.times");
    EXPECT_NE(std::string(w.what()).find("element 2"), std::string::npos) << w.what();
}

TEST_F(CaseReaderTest, XsphEpsilonAboveOneIsRefused) {
    const std::string text = kPlaneDetonator + "\n[numerics]\nxsph_epsilon = 1.5\n";
    refused("xsph_big.toml", text, "xsph_epsilon", "numerics.xsph_epsilon");
    EXPECT_NO_THROW(readCase(write("xsph_one.toml", kPlaneDetonator + "\n[numerics]\nxsph_epsilon = 1.0\n")));
}

TEST_F(CaseReaderTest, HugeNormalIsNormalisedNotZeroed) {
    // |n| overflows for such components; the reader scales before normalising.
    std::string text = kPlaneDetonator;
    text.replace(text.find("normal = [0.0, 2.0]"), 19, "normal = [1e308, 1e308]");
    const CaseSpec c = readCase(write("huge_normal.toml", text));
    EXPECT_NEAR(c.detonators[0].normal[0], std::sqrt(0.5), 1e-15);
    EXPECT_NEAR(c.detonators[0].normal[1], std::sqrt(0.5), 1e-15);
}

TEST_F(CaseReaderTest, ZeroDetonatorNormal) {
    std::string text = kPlaneDetonator;
    text.replace(text.find("normal = [0.0, 2.0]"), 19, "normal = [0.0, 0.0]");
    const InputError e = refused("zero_normal.toml", text, "normal = [0.0, 0.0]", "detonator[0].normal");
    EXPECT_NE(std::string(e.what()).find("zero vector"), std::string::npos) << e.what();
}

TEST_F(CaseReaderTest, DetonatorInGasNotExplosive) {
    // Two regions: TNT on [0, 0.02], gas on [0.02, 0.04]; a detonator in the gas is outside.
    std::string text = kTnt;
    text.replace(text.find("position = 0.0"), 14, "position = 0.03");
    text += R"(
[[material]]
name = "air"
type = "ideal_gas"
gamma = 1.4
rho0 = 1.2

[[region]]
material = "air"
spacing = 1e-3
shape = { type = "segment", min = 0.02, max = 0.04 }
)";
    const fs::path f = write("detonator_gas.toml", text);
    const CaseSpec c = readCase(f);
    const InputError e = expectInputError([&] { setupParticles<1>(c); });
    expectNames(e, f, lineOf(text, "[[detonator]]"), "detonator[0].position");
    // the rule and the distances, not "outside every explosive region" (a detonator half a
    // spacing beyond a region's edge is inside the rule, and one a spacing and more is not)
    EXPECT_NE(std::string(e.what()).find("is 0.0105 m from the nearest explosive particle, at (0.0195)"),
              std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("within one particle spacing (0.001 m)"), std::string::npos) << e.what();
}

TEST_F(CaseReaderTest, ZeroParticles) {
    const std::string text = kGasHead + R"(
[[region]]
material = "air"
spacing = 0.01
shape = { type = "segment", min = 0.0, max = 0.004 }
)";
    const fs::path f = write("zero.toml", text);
    const CaseSpec c = readCase(f);
    const InputError e = expectInputError([&] { setupParticles<1>(c); });
    expectNames(e, f, lineOf(text, "[[region]]"), "region[0].shape");
    EXPECT_NE(std::string(e.what()).find("no particles"), std::string::npos) << e.what();
}

TEST_F(CaseReaderTest, ZeroParticles2D) {
    const std::string text = gasHead(2) + R"(
[[region]]
material = "air"
spacing = 0.01
shape = { type = "box", min = [0.0, 0.0], max = [1.0, 1.0] }

[[region]]
material = "air"
spacing = 0.1
shape = { type = "disc", center = [0.5, 0.5], radius = 0.02 }
)";
    const fs::path f = write("zero2.toml", text);
    const CaseSpec c = readCase(f);
    // The second region's lattice (spacing 0.1, points at 0.05 + 0.1 i) has no point within 0.02
    // of (0.5, 0.5) (the nearest, (0.45, 0.45), is 0.0707 away): the key names the second region.
    const long second = lineOf(text, "spacing = 0.1") - 2;
    expectNames(expectInputError([&] { setupParticles<2>(c); }), f, second, "region[1].shape");
}

TEST_F(CaseReaderTest, WrongVectorLength) {
    const std::string text = gasHead(2) + R"(
[[region]]
material = "air"
spacing = 0.01
velocity = [1.0, 2.0, 3.0]
shape = { type = "box", min = [0.0, 0.0], max = [1.0, 1.0] }
)";
    const InputError e = refused("veclen.toml", text, "velocity", "region[0].velocity");
    EXPECT_NE(std::string(e.what()).find("array of 2 numbers"), std::string::npos) << e.what();
}

TEST_F(CaseReaderTest, WrongVectorLengthInShape) {
    const std::string text = gasHead(3) + R"(
[[region]]
material = "air"
spacing = 0.01
shape = { type = "box", min = [0.0, 0.0], max = [1.0, 1.0, 1.0] }
)";
    refused("veclen_shape.toml", text, "shape =", "region[0].shape.min");
}

TEST_F(CaseReaderTest, UnknownMaterialName) {
    const std::string text = kGasHead + R"(
[[region]]
material = "steel"
spacing = 0.01
shape = { type = "segment", min = 0.0, max = 1.0 }
)";
    const InputError e = refused("material.toml", text, "steel", "region[0].material");
    EXPECT_NE(std::string(e.what()).find("steel"), std::string::npos) << e.what();
}

TEST_F(CaseReaderTest, UnknownShapeType) {
    const std::string text = kGasHead + R"(
[[region]]
material = "air"
spacing = 0.01
shape = { type = "hexagon", min = 0.0, max = 1.0 }
)";
    const InputError e = refused("shape.toml", text, "hexagon", "region[0].shape.type");
    EXPECT_NE(std::string(e.what()).find("hexagon"), std::string::npos) << e.what();
}

TEST_F(CaseReaderTest, UnknownMaterialType) {
    std::string text = kGasHead;
    text.replace(text.find("\"ideal_gas\""), 11, "\"plasma\"");
    text += kGasRegion;
    refused("mattype.toml", text, "plasma", "material[0].type");
}

TEST_F(CaseReaderTest, MissingDataFile) {
    const std::string text = R"([case]
dimension = 1
end_time = 1e-3

[[material]]
name = "x"
file = "data/explosives/no_such_explosive.toml"
)";
    const InputError e = refused("nodata.toml", text, "no_such", "material[0].file");
    // the places looked in are named: next to the case file, and the source tree's
    const std::string what = e.what();
    EXPECT_NE(what.find((dir_ / "data/explosives/no_such_explosive.toml").lexically_normal().string()), std::string::npos) << what;
    EXPECT_NE(what.find((fs::path(BLASTSPH_SOURCE_DIR) / "data/data/explosives/no_such_explosive.toml").lexically_normal().string()),
              std::string::npos) << what;
}

TEST_F(CaseReaderTest, ErrorInDataFileNamesTheDataFile) {
    const std::string data = "name = \"bad\"\ntype = \"ideal_gas\"\ngamma = 1.4\nrho0 = 1.0\ngama = 1.3\n";
    const fs::path d = write("bad_gas.toml", data);
    const std::string text = "[case]\ndimension = 1\nend_time = 1e-3\n\n[[material]]\nname = \"g\"\nfile = \"bad_gas.toml\"\n";
    const fs::path f = write("usesbad.toml", text);
    expectNames(expectInputError([&] { readCase(f); }), d, lineOf(data, "gama"), "gama");
}

TEST_F(CaseReaderTest, CaseFileNotFound) {
    const fs::path f = dir_ / "does_not_exist.toml";
    const InputError e = expectInputError([&] { readCase(f); });
    EXPECT_EQ(e.file(), f.string());
    EXPECT_NE(std::string(e.what()).find("not found"), std::string::npos) << e.what();
}

TEST_F(CaseReaderTest, ExplosiveWithoutDetonator) {
    std::string text = kTnt;
    text.erase(text.find("[[detonator]]"));
    const fs::path f = write("nodet.toml", text);
    const InputError e = expectInputError([&] { readCase(f); });
    EXPECT_EQ(e.file(), f.string());
    EXPECT_EQ(e.key(), "detonator");
}

// Input that used to pass the reader and fail later, or not at all: each is now an error naming
// the key, before any particle is made.
namespace {
}  // namespace

// Names become file names: the case's output folder, a gauge's CSV. A name with a path in it
// would write outside the run folder; an empty one would write into out/ itself or make ".csv".
TEST_F(CaseReaderTest, NamesThatAreNotPlainFileNames) {
    for (const char* bad : {"../../escaped", "a/b", "", ".hidden", "sp ace"}) {
        const std::string caseName = replaced(kGasHead, "name = \"gas\"", fmt::format("name = \"{}\"", bad)) + kGasRegion;
        const fs::path f = write("casename.toml", caseName);
        expectNames(expectInputError([&] { readCase(f); }), f, 2, "case.name");
        const std::string gauge = kGasHead + kGasRegion + fmt::format("\n[[gauge]]\nname = \"{}\"\nposition = 0.5\n", bad);
        const fs::path g = write("gaugename.toml", gauge);
        expectNames(expectInputError([&] { readCase(g); }), g, lineOf(gauge, "name = \"" + std::string(bad) + "\""),
                    "gauge[0].name");
    }
    EXPECT_NO_THROW(readCase(write("fine.toml", replaced(kGasHead, "name = \"gas\"", "name = \"tnt_slab-2d.v2+\"") + kGasRegion)));
    // a name of plain characters that is too long is called too long (it was called not plain)
    const std::string longest(200, 'a');
    EXPECT_NO_THROW(readCase(write("long.toml", replaced(kGasHead, "name = \"gas\"", "name = \"" + longest + "\"") + kGasRegion)));
    const fs::path tooLong = write("toolong.toml", replaced(kGasHead, "name = \"gas\"", "name = \"a" + longest + "\"") + kGasRegion);
    const InputError e = expectInputError([&] { readCase(tooLong); });
    expectNames(e, tooLong, 2, "case.name");
    EXPECT_NE(std::string(e.what()).find("is 201 characters long, more than the 200 a name may have"), std::string::npos)
        << e.what();
}

TEST_F(CaseReaderTest, MissingDimensionIsAMissingKey) {
    const std::string text = replaced(kGasHead, "dimension = 1\n", "") + kGasRegion;
    const fs::path f = write("nodim.toml", text);
    const InputError e = expectInputError([&] { readCase(f); });
    expectNames(e, f, 1, "case.dimension");
    EXPECT_NE(std::string(e.what()).find("missing required key"), std::string::npos) << e.what();
}

// An unknown material type is reported as such, not as the first key its reading would miss.
TEST_F(CaseReaderTest, UnknownMaterialTypeBeforeItsKeys) {
    const std::string text = replaced(replaced(kGasHead, "\"ideal_gas\"", "\"plasma\""), "rho0 = 1.2\n", "") + kGasRegion;
    refused("plasma.toml", text, "plasma", "material[0].type");
}

// Below 0.8 the kernel summed over the lattice is more than 5% off 1 (at 0.5 no particle reaches
// another: a review's blast at 0.5 completed with nothing moving, one at 0.55 blew up).
TEST_F(CaseReaderTest, SmoothingLengthFactorOutOfRange) {
    for (const char* bad : {"0.01", "0.49", "0.5", "0.79", "10.5", "1e6"}) {
        const std::string text = replaced(kGasHead + kGasRegion, "spacing = 0.01\n", fmt::format("spacing = 0.01\nh_factor = {}\n", bad));
        refused("hfactor.toml", text, "h_factor", "region[0].h_factor");
    }
    for (const char* good : {"0.8", "1.0", "10.0"})
        EXPECT_NO_THROW(readCase(write("hfactor.toml", replaced(kGasHead + kGasRegion, "spacing = 0.01\n",
                                                               fmt::format("spacing = 0.01\nh_factor = {}\n", good)))))
            << good;
}

// A spacing far too small for its shape: an error when the case is read (it used to exhaust the
// memory making the particles), also when the indices would not fit an int.
TEST_F(CaseReaderTest, SpacingTooSmallForItsShape) {
    for (const char* bad : {"1e-9", "1e-300"}) {
        const std::string text = replaced(kGasHead + kGasRegion, "spacing = 0.01", fmt::format("spacing = {}", bad));
        const fs::path f = write("tiny.toml", text);
        const InputError e = expectInputError([&] { readCase(f); });
        expectNames(e, f, lineOf(text, "spacing"), "region[0].spacing");
    }
    const std::string far = replaced(kGasHead + kGasRegion, "spacing = 0.01\n", "spacing = 0.01\nlattice_origin = 1e300\n");
    refused("far.toml", far, "spacing", "region[0].spacing");
    // 2D: 1e4 x 5e3 lattice points is within the limit (1e8), 1e5 x 1e4 is not
    const std::string ok = gasHead(2) + "\n[[region]]\nmaterial = \"air\"\nspacing = 1e-4\n"
                                        "shape = { type = \"box\", min = [0.0, 0.0], max = [1.0, 0.5] }\n";
    EXPECT_NO_THROW(readCase(write("big_ok.toml", ok)));
    const std::string big = replaced(ok, "max = [1.0, 0.5]", "max = [10.0, 1.0]");
    const fs::path b = write("big.toml", big);
    expectNames(expectInputError([&] { readCase(b); }), b, lineOf(big, "spacing"), "region[0].spacing");
}

TEST_F(CaseReaderTest, SnapshotIntervalTooSmall) {
    for (const char* bad : {"1e-300", "1e-9"}) {  // end_time 1e-3: 1e300 and 1e6 snapshots
        const std::string text = kGasHead + kGasRegion + fmt::format("\n[output]\nevery = {}\n", bad);
        refused("every.toml", text, "every", "output.every");
    }
    EXPECT_NO_THROW(readCase(write("every_ok.toml", kGasHead + kGasRegion + "\n[output]\nevery = 1e-5\n")));
    EXPECT_NO_THROW(readCase(write("every_ok.toml", kGasHead + kGasRegion + "\n[output]\nevery = 1e-7\n")));  // 1e4
    refused("every.toml", kGasHead + kGasRegion + "\n[output]\nevery = 0.9e-7\n", "every", "output.every");
    // a list as long is refused too (a review's 300,000 times took 300,001 steps)
    std::string many = "\n[output]\ntimes = [";
    for (int i = 1; i <= 10001; ++i) many += fmt::format("{}{:g}", i > 1 ? ", " : "", i * 1e-8);
    refused("times.toml", kGasHead + kGasRegion + many + "]\n", "times", "output.times");
    many.replace(many.rfind(", "), std::string::npos, "]\n");  // 10,000
    EXPECT_NO_THROW(readCase(write("times_ok.toml", kGasHead + kGasRegion + many)));
}

// Valid but without effect: a warning naming the key (as `run` and `check` print them).
TEST_F(CaseReaderTest, JointWithoutRockLateDetonatorAndSparseGaugesWarn) {
    const std::string text = kGasHead + kGasRegion + "\n[[joint]]\npoint = 0.5\nnormal = 1.0\n";
    const fs::path f = write("joint_gas.toml", text);
    const std::vector<std::string> w = caseWarnings(readCase(f));
    ASSERT_EQ(w.size(), 1u);
    EXPECT_NE(w[0].find(fmt::format("{}:{}: key 'joint[0]'", f.string(), lineOf(text, "[[joint]]"))), std::string::npos) << w[0];
    const std::string wide = replaced(kTnt, "spacing = 1e-3", "spacing = 1e-3\nh_factor = 2.0");  // no 1D front warning
    const std::string late = replaced(wide, "position = 0.0", "position = 0.0\ntime = 2e-6");  // end_time 1e-6
    const fs::path l = write("late.toml", late);
    const std::vector<std::string> v = caseWarnings(readCase(l));
    ASSERT_EQ(v.size(), 1u);
    EXPECT_NE(v[0].find(fmt::format("{}:{}: key 'detonator[0].time'", l.string(), lineOf(late, "[[detonator]]"))), std::string::npos) << v[0];
    EXPECT_TRUE(caseWarnings(readCase(write("ontime.toml", wide))).empty());
    // gauges sampled once only
    const std::string sparse = wide + "\n[[gauge]]\nname = \"g\"\nposition = 0.01\n\n[output]\ngauge_every = 1e-6\n";
    const fs::path g = write("sparse_gauges.toml", sparse);
    const std::vector<std::string> u = caseWarnings(readCase(g));
    ASSERT_EQ(u.size(), 1u);
    EXPECT_NE(u[0].find(fmt::format("{}:{}: key 'output.gauge_every'", g.string(), lineOf(sparse, "gauge_every"))), std::string::npos) << u[0];
    EXPECT_TRUE(caseWarnings(readCase(write("dense_gauges.toml", replaced(sparse, "gauge_every = 1e-6", "gauge_every = 1e-7")))).empty());
}

// A material file that is a directory is not read as an empty file.
TEST_F(CaseReaderTest, DataFileThatIsADirectory) {
    fs::create_directories(dir_ / "adir");
    const std::string text = replaced(kGasHead, "type = \"ideal_gas\"\ngamma = 1.4\nrho0 = 1.2\n", "file = \"adir\"\n") + kGasRegion;
    const fs::path f = write("dirdata.toml", text);
    const InputError e = expectInputError([&] { readCase(f); });
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("adir"), std::string::npos) << e.what();
    const InputError c = expectInputError([&] { readCase(dir_ / "adir"); });
    EXPECT_NE(std::string(c.what()).find("not a regular file"), std::string::npos) << c.what();
}

// A case file that is a symlink loop: an input error naming the file and the reason.
TEST_F(CaseReaderTest, CaseFileThatIsASymlinkLoop) {
    const fs::path loop = dir_ / "loop.toml";
    fs::create_symlink(loop.filename(), loop);
    const InputError e = expectInputError([&] { readCase(loop); });
    EXPECT_NE(std::string(e.what()).find(loop.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cannot read the case file"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("filesystem error"), std::string::npos) << e.what();
    const InputError m = expectInputError([&] { readCase(dir_ / "missing.toml"); });
    EXPECT_NE(std::string(m.what()).find("case file not found"), std::string::npos) << m.what();
}

TEST_F(CaseReaderTest, InitialVelocityAtTheRunawayLimit) {
    const std::string text = replaced(kGasHead + kGasRegion, "spacing = 0.01\n", "spacing = 0.01\nvelocity = 2e5\n");
    const InputError e = refused("fast.toml", text, "velocity = 2e5", "region[0].velocity");
    EXPECT_NE(std::string(e.what()).find("max_velocity"), std::string::npos) << e.what();
}

// Each [exact] key belongs to one type of solution.
TEST_F(CaseReaderTest, ExactKeysOfTheOtherType) {
    const std::string riemannEnd = kGasHead + kGasRegion + "\n[exact]\ntype = \"riemann\"\nend = \"rigid_wall\"\n";
    refused("riemann_end.toml", riemannEnd, "end = ", "exact.end");
    const std::string detonationX0 = kTnt + "\n[exact]\ntype = \"detonation\"\nx0 = 0.3\n";
    const fs::path g = write("detonation_x0.toml", detonationX0);
    expectNames(expectInputError([&] { readCase(g); }), g, lineOf(detonationX0, "x0 = "), "exact.x0");
}

// A Riemann discontinuity inside one region used to give that region's state everywhere, and one
// outside every region an error without a line from `exact` alone; both are input errors now.
TEST_F(CaseReaderTest, ExactRiemannDiscontinuityWhereTwoRegionsMeet) {
    const std::string tube = kGasHead +
                             "\n[[region]]\nmaterial = \"air\"\nspacing = 0.01\npressure = 1e5\n"
                             "shape = { type = \"segment\", min = 0.0, max = 0.5 }\n"
                             "\n[[region]]\nmaterial = \"air\"\nspacing = 0.01\npressure = 1e4\n"
                             "shape = { type = \"segment\", min = 0.5, max = 1.0 }\n"
                             "\n[exact]\ntype = \"riemann\"\n";
    EXPECT_NO_THROW(readCase(write("tube.toml", tube + "x0 = 0.5\n")));
    EXPECT_NO_THROW(readCase(write("tube_default.toml", tube)));  // the default x0, 0.5
    const InputError inside = refused("inside.toml", tube + "x0 = 0.8\n", "x0 = 0.8", "exact.x0");
    EXPECT_NE(std::string(inside.what()).find("inside region[1]"), std::string::npos) << inside.what();
    const InputError beyond = refused("beyond.toml", tube + "x0 = 5.0\n", "x0 = 5.0", "exact.x0");
    EXPECT_NE(std::string(beyond.what()).find("no region lies on either side"), std::string::npos) << beyond.what();
    const InputError edge = refused("edge.toml", tube + "x0 = 1.0\n", "x0 = 1.0", "exact.x0");
    EXPECT_NE(std::string(edge.what()).find("to the right"), std::string::npos) << edge.what();
    // one region [0, 1]: the default x0 = 0.5 is inside it, and the message says whose 0.5 it is
    const InputError byDefault = refused("default_inside.toml", kGasHead + kGasRegion + "\n[exact]\ntype = \"riemann\"\n",
                                         "[exact]", "exact.x0");
    EXPECT_NE(std::string(byDefault.what()).find("x0 = 0.5 (the default) lies inside region[0]"), std::string::npos)
        << byDefault.what();
}

// `exact` on a case without an [exact] table names the missing table (a 2D case used to be told
// only that exact solutions are 1D).
TEST_F(CaseReaderTest, ExactWithoutAnExactTable) {
    const fs::path f = write("no_exact.toml", kGasHead + kGasRegion);
    const InputError e = expectInputError([&] { exactSolutionCsv(readCase(f), 1e-4, 11); });
    EXPECT_NE(std::string(e.what()).find("key 'exact': the case has no [exact] section"), std::string::npos) << e.what();
}

// A Riemann problem with a side at zero pressure: an error naming that region, not the solver's.
TEST_F(CaseReaderTest, ExactRiemannNeedsPressureEitherSide) {
    const std::string text = kGasHead +
                             "\n[[region]]\nmaterial = \"air\"\nspacing = 0.01\npressure = 1e5\n"
                             "shape = { type = \"segment\", min = 0.0, max = 0.5 }\n"
                             "\n[[region]]\nmaterial = \"air\"\nspacing = 0.01\n"
                             "shape = { type = \"segment\", min = 0.5, max = 1.0 }\n"
                             "\n[exact]\ntype = \"riemann\"\nx0 = 0.5\n";
    const fs::path f = write("vacuum.toml", text);
    const CaseSpec c = readCase(f);
    const long second = lineOf(text, "min = 0.5") - 3;
    expectNames(expectInputError([&] { exactSolutionCsv(c, 1e-4, 11); }), f, second, "region[1]");
}

// More flaws than a table holds: an error naming the material's min_flaws when the particles are
// set up (it used to come from the flaw assignment, naming nothing).
namespace {
/// A 1D case head with the paper's rock as "granite" (its [[material]] table left open for more keys).
const std::string kGranite1d = R"([case]
dimension = 1
end_time = 1e-6

[[material]]
name = "granite"
type = "rock"
rho0 = 2261.0
E = 17.83e9
nu = 0.271
sigma_c = 106e6
sigma_t = 5e6
)";
}  // namespace

TEST_F(CaseReaderTest, TooManyFlaws) {
    const std::string text = kGranite1d + R"(min_flaws = 1000000

[[region]]
material = "granite"
spacing = 1e-3
shape = { type = "segment", min = 0.0, max = 1.0 }
)";
    const fs::path f = write("flaws.toml", text);
    const CaseSpec c = readCase(f);
    const InputError e = expectInputError([&] { setupParticles<1>(c); });
    expectNames(e, f, lineOf(text, "min_flaws = 1000000"), "material[0].min_flaws");
    EXPECT_NO_THROW(setupParticles<1>(readCase(write("flaws_ok.toml", replaced(text, "min_flaws = 1000000", "min_flaws = 1000")))));
}

// An open joint whose gap takes every particle of a rock region: an error naming the joint's
// aperture (it used to name the region's shape, "painted over by later regions").
TEST_F(CaseReaderTest, AJointGapThatTakesAWholeRegionNamesTheJoint) {
    const std::string text = kGranite1d + R"(
[[region]]
material = "granite"
spacing = 1e-2
shape = { type = "segment", min = 0.0, max = 0.1 }

[[joint]]
point = 0.05
normal = 1.0
aperture = 10.0
)";
    const fs::path f = write("joint_gap.toml", text);
    const InputError e = expectInputError([&] { setupParticles<1>(readCase(f)); });
    expectNames(e, f, lineOf(text, "[[joint]]"), "joint[0].aperture");
    EXPECT_NO_THROW(setupParticles<1>(readCase(write("joint_gap_ok.toml", replaced(text, "aperture = 10.0", "aperture = 0.02")))));
}

// A parameter of a material from a data file, set in the case: named as such, not as unknown.
TEST_F(CaseReaderTest, DataFileMaterialParameterInTheCase) {
    const std::string text = "[case]\ndimension = 1\nend_time = 1e-3\n\n[[material]]\nname = \"rock\"\n"
                             "file = \"data/rocks/paper_rock.toml\"\nweibull_m = 6\n" + kGasRegion;
    const fs::path f = write("override.toml", replaced(text, "material = \"air\"", "material = \"rock\""));
    const InputError e = expectInputError([&] { readCase(f); });
    expectNames(e, f, lineOf(text, "weibull_m"), "material[0].weibull_m");
    EXPECT_NE(std::string(e.what()).find("data file"), std::string::npos) << e.what();
    // an explosive's too
    for (const char* key : {"E0 = 7e9", "P_cj = 2.1e10"}) {
        const std::string tnt = replaced(kTnt, "file = \"data/explosives/tnt.toml\"\n",
                                         "file = \"data/explosives/tnt.toml\"\n" + std::string(key) + "\n");
        const fs::path g = write("override_tnt.toml", tnt);
        const std::string name = std::string(key).substr(0, std::string(key).find(' '));
        expectNames(expectInputError([&] { readCase(g); }), g, lineOf(tnt, key), "material[0]." + name);
    }
    // and one the data file does not give but could have (its rock gives sigma_c, sigma_t and
    // weibull_vref, not these alternatives): it was called an unknown key
    for (const char* key : {"weibull_k = 1e30", "cohesion = 1e6", "eos = \"mie_gruneisen\""}) {
        const std::string other = replaced(replaced(text, "weibull_m = 6", key), "material = \"air\"", "material = \"rock\"");
        const fs::path g = write("override_other.toml", other);
        const std::string name = std::string(key).substr(0, std::string(key).find(' '));
        const InputError alt = expectInputError([&] { readCase(g); });
        expectNames(alt, g, lineOf(other, key), "material[0]." + name);
        EXPECT_NE(std::string(alt.what()).find("set it in the data file"), std::string::npos) << alt.what();
    }
    // a misspelt switch is still a misspelling
    const std::string typo = replaced(replaced(text, "weibull_m = 6", "plasticty = false"), "material = \"air\"",
                                      "material = \"rock\"");
    const fs::path g = write("override_typo.toml", typo);
    EXPECT_NE(std::string(expectInputError([&] { readCase(g); }).what()).find("did you mean 'plasticity'?"), std::string::npos);
    // the switches a case may set stay allowed
    const std::string switches = replaced(replaced(text, "weibull_m = 6", "plasticity = false\nseed = 7"),
                                          "material = \"air\"", "material = \"rock\"");
    EXPECT_NO_THROW(readCase(write("switch.toml", switches)));
}

// A gauge must sit among the particles; one far outside is an error when they are set up.
TEST_F(CaseReaderTest, GaugeOutsideTheParticles) {
    const std::string text = kGasHead + kGasRegion + "\n[[gauge]]\nname = \"far\"\nposition = 5.0\n";
    const fs::path f = write("gauge_far.toml", text);
    const CaseSpec c = readCase(f);
    expectNames(expectInputError([&] { setupParticles<1>(c); }), f, lineOf(text, "position = 5.0"), "gauge[0].position");
    EXPECT_NO_THROW(setupParticles<1>(readCase(write("gauge_edge.toml", replaced(text, "position = 5.0", "position = 1.0")))));
}

// A material gauge between the particles follows the nearest one quietly; one more than half a
// lattice cell from every particle (beside the column, within 2 h0 so not an error) is a warning
// naming its key and the particle it follows. `check` lists where every gauge sits.
TEST_F(CaseReaderTest, GaugeFarFromItsParticleWarns) {
    const std::string text = kGasHead + kGasRegion + "\n[[gauge]]\nname = \"mid\"\nposition = 0.5\n\n"
                             "[[gauge]]\nname = \"beside\"\nposition = 1.015\n";
    const fs::path f = write("gauge_beside.toml", text);
    const CaseSpec c = readCase(f);
    std::vector<std::string> warnings;
    const std::vector<std::string> lines = gaugePlacement<1>(c, setupParticles<1>(c), warnings);
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_NE(lines[0].find("gauge 'mid': follows particle"), std::string::npos) << lines[0];
    EXPECT_NE(lines[0].find(", 5 mm from its position"), std::string::npos) << lines[0];  // half a spacing
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find(fmt::format("{}:{}: key 'gauge[1].position'", f.string(), lineOf(text, "position = 1.015"))),
              std::string::npos) << warnings[0];
    EXPECT_NE(warnings[0].find("20 mm away"), std::string::npos) << warnings[0];
    EXPECT_NE(checkCase(c).find("warning: " + warnings[0]), std::string::npos);
}

// `check` counts the snapshots and warns when they outnumber the estimated steps (each output time
// ends a step: a review's case with 1e5 of them took 1e5 steps where check said 150), and its
// memory estimate holds the gauges' rows (a review's 50 gauges sampled every step: 59.6 MB run
// against 8.3 MB estimated).
TEST_F(CaseReaderTest, CheckCountsSnapshotsAndGaugeRows) {
    const std::string quiet = checkCase(readCase(write("few.toml", kTnt + "\n[output]\nevery = 5e-7\n")));
    EXPECT_NE(quiet.find("snapshots: 3 (0, end_time, [output] times and every)"), std::string::npos) << quiet;
    EXPECT_EQ(quiet.find("more than the estimated steps"), std::string::npos) << quiet;
    EXPECT_EQ(quiet.find("of gauge rows"), std::string::npos) << quiet;
    const std::string dense = checkCase(readCase(write("dense.toml", kTnt + "\n[output]\nevery = 1e-10\n")));
    EXPECT_NE(dense.find("snapshots: 10001"), std::string::npos) << dense;
    EXPECT_NE(dense.find("warning: that is more than the estimated steps: each output time ends a step, so the run takes "
                         "at least 10001 steps"), std::string::npos) << dense;
    std::string gauges = kTnt;
    for (int k = 0; k < 200; ++k) gauges += fmt::format("\n[[gauge]]\nname = \"g{}\"\nposition = 0.01\n", k);
    const std::string held = checkCase(readCase(write("gauges.toml", gauges)));
    const std::size_t at = held.find(" MB of gauge rows");
    ASSERT_NE(at, std::string::npos) << held;
    EXPECT_GT(std::stod(held.substr(held.rfind(' ', at - 1) + 1)), 0.1) << held;
}

// The exact detonation is that of one detonator at the charge's left end: another is an error.
TEST_F(CaseReaderTest, ExactDetonationNeedsTheDetonatorAtTheLeftEnd) {
    const std::string ok = kTnt + "\n[exact]\ntype = \"detonation\"\n";
    EXPECT_NO_THROW(exactSolutionCsv(readCase(write("left.toml", ok)), 1e-6, 11));
    const std::string middle = replaced(ok, "position = 0.0", "position = 0.01");
    const fs::path f = write("middle.toml", middle);
    expectNames(expectInputError([&] { exactSolutionCsv(readCase(f), 1e-6, 11); }), f, lineOf(middle, "[[detonator]]"),
                "detonator[0].position");
}

// After the front has reached the charge's end (0.02 m / 6930 m/s = 2.886 us) the solution is no
// longer the case's: said, with that time; before it, nothing.
TEST_F(CaseReaderTest, ExactDetonationPastTheChargesEndIsAWarning) {
    const CaseSpec c = readCase(write("through.toml", kTnt + "\n[exact]\ntype = \"detonation\"\n"));
    EXPECT_EQ(exactSolutionWarning(c, 1e-6), "");
    EXPECT_EQ(exactSolutionWarning(c, 2.88e-6), "");
    const std::string w = exactSolutionWarning(c, 2.9e-6);
    EXPECT_NE(w.find("the front has left the charge"), std::string::npos) << w;
    EXPECT_NE(w.find("2.886"), std::string::npos) << w;
}

// Without a name, the case is named after its file, made a plain file name.
TEST_F(CaseReaderTest, DefaultNameFromAnOddFileName) {
    const std::string text = replaced(kGasHead, "name = \"gas\"\n", "") + kGasRegion;
    EXPECT_EQ(readCase(write("my case(2).toml", text)).name, "my_case_2_");
    EXPECT_EQ(readCase(write(".hidden.toml", text)).name, "case.hidden");
}

TEST_F(CaseReaderTest, DataFileNamingAnotherFile) {
    const std::string data = "name = \"chain\"\nfile = \"other.toml\"\n";
    const fs::path d = write("chain.toml", data);
    const std::string text = "[case]\ndimension = 1\nend_time = 1e-3\n\n[[material]]\nname = \"g\"\nfile = \"chain.toml\"\n";
    const fs::path f = write("useschain.toml", text);
    expectNames(expectInputError([&] { readCase(f); }), d, lineOf(data, "file ="), "file");
}

// ---------------------------------------------------------------------------------------------
// Review fixes: each error names the key it is about.

namespace {
/// kGasHead with an inline granite ("rock") after the air; `extra` lines go into the rock.
std::string withRock(const std::string& extra) {
    return kGasHead + "\n[[material]]\nname = \"rock\"\ntype = \"rock\"\nrho0 = 2261.0\nE = 17.83e9\nnu = 0.271\n"
                      "sigma_c = 106e6\nsigma_t = 5e6\n" + extra + kGasRegion;
}
/// kGasHead's air replaced by an inline JWL explosive (TNT's numbers) with `from` replaced by `to`.
std::string inlineJwl(const std::string& from, const std::string& to) {
    const std::string jwl = "[case]\nname = \"jwl\"\ndimension = 1\nend_time = 1e-6\n\n[[material]]\nname = \"tnt\"\n"
                            "type = \"jwl\"\nrho0 = 1630.0\nA = 371.2e9\nB = 3.231e9\nR1 = 4.15\nR2 = 0.95\nomega = 0.30\n"
                            "E0 = 7.0e9\nD_cj = 6930.0\n\n[[region]]\nmaterial = \"tnt\"\nspacing = 1e-3\n"
                            "shape = { type = \"segment\", min = 0.0, max = 0.02 }\n\n[[detonator]]\nposition = 0.0\n";
    return replaced(jwl, from, to);
}
}  // namespace

// weibull_k and weibull_vref are two ways to give one number: both is an error that says so, not
// "unknown key".
TEST_F(CaseReaderTest, WeibullKAndVrefAreAlternatives) {
    const std::string text = withRock("weibull_k = 1e30\nweibull_vref = 5e-5\n");
    const InputError e = refused("weibull.toml", text, "weibull_vref", "material[1].weibull_vref");
    EXPECT_NE(std::string(e.what()).find("alternatives"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("unknown key"), std::string::npos) << e.what();
    EXPECT_NO_THROW(readCase(write("k.toml", withRock("weibull_k = 1e30\n"))));
    EXPECT_NO_THROW(readCase(write("vref.toml", withRock("weibull_vref = 5e-5\n"))));
}

// An empty data-file name or a directory: an error naming the case file, the line and the key.
TEST_F(CaseReaderTest, DataFileThatIsEmptyOrADirectoryNamesTheKey) {
    fs::create_directories(dir_ / "adir");
    for (const char* name : {"", "adir"}) {
        const std::string text = replaced(kGasHead, "type = \"ideal_gas\"\ngamma = 1.4\nrho0 = 1.2\n",
                                          fmt::format("file = \"{}\"\n", name)) + kGasRegion;
        refused("dirdata.toml", text, "file =", "material[0].file");
    }
}

// A cylinder with z_min >= z_max holds no particle: named as such, at its z_max key.
TEST_F(CaseReaderTest, CylinderWithZMaxNotAboveZMin) {
    for (const char* range : {"z_min = 1.0, z_max = 0.0", "z_min = 0.5, z_max = 0.5"}) {
        const std::string text = gasHead(3) + "\n[[region]]\nmaterial = \"air\"\nspacing = 0.1\n"
                                              "shape = { type = \"cylinder\", center = [0.0, 0.0], radius = 1.0, " +
                                 std::string(range) + " }\n";
        refused("cylinder.toml", text, "cylinder", "region[0].shape.z_max");
    }
}

// A point on a round shape's rim is inside, also where rounding puts it a hair outside: a disc
// centred on a lattice point with a radius of 5 spacings holds its 12 rim points (on the axes and at
// (3, 4)-type offsets), 81 particles, symmetric (a review found 79: two of the four axis points lost).
TEST_F(CaseReaderTest, RoundShapesHoldTheirRimPoints) {
    const auto count = [&](const std::string& shape, int dim) {
        const std::string text = gasHead(dim) + "\n[[region]]\nmaterial = \"air\"\nspacing = 1e-3\nshape = " + shape + "\n";
        const CaseSpec c = readCase(write("rim.toml", text));
        return dim == 2 ? setupParticles<2>(c).size() : setupParticles<3>(c).size();
    };
    EXPECT_EQ(count("{ type = \"disc\", center = [0.5e-3, 0.5e-3], radius = 5e-3 }", 2), 81u);
    EXPECT_EQ(count("{ type = \"disc\", center = [1.5e-3, -2.5e-3], radius = 5e-3 }", 2), 81u);
    EXPECT_EQ(count("{ type = \"cylinder\", center = [0.5e-3, 0.5e-3], radius = 5e-3, z_min = 0.0, z_max = 2e-3 }", 3), 162u);
    // a sphere of radius 3 spacings about a lattice point: 123 points with i^2 + j^2 + k^2 <= 9
    EXPECT_EQ(count("{ type = \"sphere\", center = [0.5e-3, 0.5e-3, 0.5e-3], radius = 3e-3 }", 3), 123u);
}

// A cylinder along any axis, from the centre of one end disc to the other's: what it holds and its
// bounds, against the geometry (a point is inside when its projection on the axis falls between
// the ends and it lies within the radius of the axis).
TEST_F(CaseReaderTest, InclinedCylinderGeometry) {
    const std::string text = gasHead(3) + "\n[[region]]\nmaterial = \"air\"\nspacing = 0.1\n"
                                          "shape = { type = \"cylinder\", start = [0.0, 0.0, 0.0], end = [3.0, 0.0, 4.0], "
                                          "radius = 0.5 }\n";
    const CaseSpec c = readCase(write("inclined.toml", text));
    const Shape& s = c.regions[0].shape;
    const Vec3 e = Vec3(3.0, 0.0, 4.0) / 5.0, n = Vec3(4.0, 0.0, -3.0) / 5.0;  // axis, a normal to it
    EXPECT_TRUE(s.contains(2.5 * e));
    EXPECT_TRUE(s.contains(2.5 * e + 0.49 * n));
    EXPECT_TRUE(s.contains(2.5 * e + 0.49 * Vec3::UnitY()));
    EXPECT_FALSE(s.contains(2.5 * e + 0.51 * n));
    EXPECT_FALSE(s.contains(2.5 * e + 0.51 * Vec3::UnitY()));
    EXPECT_TRUE(s.contains(0.01 * e + 0.4 * n));
    EXPECT_FALSE(s.contains(-0.01 * e));
    EXPECT_FALSE(s.contains(5.01 * e));
    EXPECT_FALSE(s.contains(Vec3(0.0, 0.0, -0.25)));  // behind the start disc, within the bounds
    Vec3 lo, hi;
    s.bounds(lo, hi);
    // the end discs reach 0.5 sqrt(1 - e_k^2) along axis k: 0.4 in x, 0.5 in y, 0.3 in z
    EXPECT_NEAR((lo - Vec3(-0.4, -0.5, -0.3)).norm(), 0.0, 1e-12);
    EXPECT_NEAR((hi - Vec3(3.4, 0.5, 4.3)).norm(), 0.0, 1e-12);
    // and the z form is the same shape as start/end along z, written upwards or downwards
    auto cylinder = [&](const std::string& name, const std::string& keys) {
        return readCase(write(name, gasHead(3) + "\n[[region]]\nmaterial = \"air\"\nspacing = 0.1\n"
                                                 "shape = { type = \"cylinder\", radius = 0.5, " + keys + " }\n"))
            .regions[0]
            .shape;
    };
    const Shape sz = cylinder("zcyl.toml", "center = [1.0, 2.0], z_min = -1.0, z_max = 2.0");
    sz.bounds(lo, hi);
    EXPECT_EQ(lo, Vec3(0.5, 1.5, -1.0));
    EXPECT_EQ(hi, Vec3(1.5, 2.5, 2.0));
    EXPECT_TRUE(sz.contains(Vec3(1.0, 2.49, 2.0)));
    EXPECT_FALSE(sz.contains(Vec3(1.0, 2.0, 2.01)));
    for (const char* keys : {"start = [1.0, 2.0, -1.0], end = [1.0, 2.0, 2.0]", "start = [1.0, 2.0, 2.0], end = [1.0, 2.0, -1.0]"}) {
        SCOPED_TRACE(keys);
        const Shape se = cylinder("secyl.toml", keys);
        Vec3 l2, h2;
        se.bounds(l2, h2);
        EXPECT_EQ(l2, lo);
        EXPECT_EQ(h2, hi);
        int inside = 0;
        for (double x = 0.4; x <= 1.6; x += 0.05)
            for (double y = 1.4; y <= 2.6; y += 0.05)
                for (double z = -1.2; z <= 2.2; z += 0.1) {
                    const Vec3 p(x, y, z);
                    ASSERT_EQ(se.contains(p), sz.contains(p)) << p.transpose();
                    inside += sz.contains(p);
                }
        EXPECT_GT(inside, 1000);
    }
}

// The two forms of a cylinder do not mix, and its ends must differ: each error names its key.
TEST_F(CaseReaderTest, InclinedCylinderErrorsNameTheKey) {
    struct Bad { const char* shape; const char* key; };
    for (const Bad& b : {Bad{"start = [0.0, 0.0, 0.0], end = [1.0, 0.0, 1.0], center = [0.0, 0.0], radius = 0.5", "center"},
                         Bad{"start = [0.0, 0.0, 0.0], end = [1.0, 0.0, 1.0], radius = 0.5, z_max = 1.0", "z_max"},
                         Bad{"start = [1.0, 0.0, 1.0], end = [1.0, 0.0, 1.0], radius = 0.5", "end"},
                         Bad{"start = [0.0, 0.0, 0.0], radius = 0.5", "end"},
                         Bad{"start = [0.0, 0.0], end = [1.0, 0.0, 1.0], radius = 0.5", "start"}}) {
        const std::string text = gasHead(3) + "\n[[region]]\nmaterial = \"air\"\nspacing = 0.1\n"
                                              "shape = { type = \"cylinder\", " + std::string(b.shape) + " }\n";
        const fs::path f = write("badcyl.toml", text);
        expectNames(expectInputError([&] { readCase(f); }), f, lineOf(text, "cylinder"),
                    std::string("region[0].shape.") + b.key);
    }
}

// A negative seed used to wrap to 2^64 - 5.
TEST_F(CaseReaderTest, NegativeSeed) {
    const std::string text = withRock("seed = -5\n");
    refused("seed.toml", text, "seed", "material[1].seed");
    EXPECT_EQ(readCase(write("seed0.toml", withRock("seed = 0\n"))).materials[1].solid->seed, 0u);
    EXPECT_EQ(readCase(write("seed_default.toml", withRock(""))).materials[1].solid->seed, 1u);  // README's default
}

// Profiles are 1D only: `profiles = true` in 2D or 3D is accepted (cases share [output] tables)
// and recorded as false in used_parameters.toml, as the run writes none.
TEST_F(CaseReaderTest, ProfilesAreRecordedFalseOutside1D) {
    const std::string text = gasHead(2) + "\n[[region]]\nmaterial = \"air\"\nspacing = 0.1\n"
                                          "shape = { type = \"box\", min = [0.0, 0.0], max = [1.0, 1.0] }\n"
                                          "\n[output]\nprofiles = true\n";
    const CaseSpec c = readCase(write("profiles2d.toml", text));
    EXPECT_FALSE(c.output.profiles);
    EXPECT_EQ(c.used["output"]["profiles"].value<bool>(), false);
    const CaseSpec one = readCase(write("profiles1d.toml", kGasHead + kGasRegion + "\n[output]\nprofiles = true\n"));
    EXPECT_TRUE(one.output.profiles);
    EXPECT_EQ(one.used["output"]["profiles"].value<bool>(), true);
}

// JWL parameters outside their physical ranges: A, B >= 0, 0 < omega <= 3; in a data file the
// error names the data file.
TEST_F(CaseReaderTest, JwlParametersOutsideTheirRanges) {
    EXPECT_NO_THROW(readCase(write("jwl_ok.toml", inlineJwl("", ""))));
    for (const auto& [from, to, key] : {std::tuple{"A = 371.2e9", "A = -1e9", "A"}, {"B = 3.231e9", "B = -1.0", "B"},
                                        {"omega = 0.30", "omega = 50.0", "omega"}, {"omega = 0.30", "omega = 0.0", "omega"}}) {
        const std::string text = inlineJwl(from, to);
        const fs::path f = write("jwl.toml", text);
        expectNames(expectInputError([&] { readCase(f); }), f, lineOf(text, to), std::string("material[0].") + key);
    }
    const std::string data = "name = \"x\"\ntype = \"jwl\"\nrho0 = 1630.0\nA = 371.2e9\nB = 3.231e9\nR1 = 4.15\n"
                             "R2 = 0.95\nomega = 50.0\nE0 = 7.0e9\nD_cj = 6930.0\n";
    const fs::path d = write("bad_jwl.toml", data);
    const fs::path f = write("usesjwl.toml", replaced(inlineJwl("", ""), "type = \"jwl\"\nrho0 = 1630.0\nA = 371.2e9\n"
                                                      "B = 3.231e9\nR1 = 4.15\nR2 = 0.95\nomega = 0.30\nE0 = 7.0e9\n"
                                                      "D_cj = 6930.0\n", "file = \"bad_jwl.toml\"\n"));
    expectNames(expectInputError([&] { readCase(f); }), d, lineOf(data, "omega"), "omega");
}

// Just over the lattice limit: the message's two numbers read differently (both were "1e+08").
TEST_F(CaseReaderTest, LatticeLimitMessageShowsTheDifference) {
    const std::string text = replaced(kGasHead + kGasRegion, "spacing = 0.01", "spacing = 1e-8");  // 1e8 + 1 points
    const InputError e = refused("limit.toml", text, "spacing", "region[0].spacing");
    EXPECT_NE(std::string(e.what()).find("holds 100000001 lattice points"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(100000000)"), std::string::npos) << e.what();
}

// The memory check counts the particles, not the bounding boxes' lattice points: a thin slab left
// of a 460^3-point box (more than most machines hold as particles) is set up.
TEST_F(CaseReaderTest, MemoryCheckCountsParticlesNotBoundingBoxes) {
    const std::string text = gasHead(3) + "\n[[region]]\nmaterial = \"air\"\nspacing = 1e-3\nshape = { type = \"difference\", of = ["
                                          "{ type = \"box\", min = [0.0, 0.0, 0.0], max = [0.46, 0.46, 0.46] }, "
                                          "{ type = \"box\", min = [-1.0, -1.0, -1.0], max = [1.0, 1.0, 0.459] }] }\n";
    const Particles<3> P = setupParticles<3>(readCase(write("slab.toml", text)));
    EXPECT_EQ(P.size(), 460u * 460u);
}
