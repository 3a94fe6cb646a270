// The density cut-off (docs/design.md, "Density cut-off"; sim/Simulation.cpp markEscaped): a
// particle whose density reaches min_density_ratio rho0 leaves the calculation. It has no
// neighbours from then on, so its rates are zero and it flies on ballistically with its mass,
// velocity, density and internal energy; total mass, momentum and energy stay conserved.
// A 1D gas column at rest (unit density and pressure) expands into vacuum from both free ends with
// a cut-off of 0.3 rho0, so that its end particles reach it within a few hundred steps.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <array>
#include <fstream>
#include <string>
#include <vector>

#include "GasColumn.hpp"
#include "io/CaseSpec.hpp"
#include "sim/Outputs.hpp"
#include "sim/Setup.hpp"
#include "sim/Simulation.hpp"
#include "sph/Kernel.hpp"

using namespace blastsph;

namespace {

CaseSpec expandingColumn() { return test::gasColumn("density_cutoff", "min_density_ratio = 0.3\n"); }

}  // namespace

TEST(DensityCutoff, EscapedParticlesFlyBallisticallyAndConserveEnergy) {
    const CaseSpec spec = expandingColumn();
    Simulation<1> sim(spec, setupParticles<1>(spec));
    sim.initialise();
    const Conserved start = sim.conserved();
    while (sim.escapedCount() < 4 && sim.steps() < 20000) sim.step(1.0);
    ASSERT_GE(sim.escapedCount(), 4u) << "no particle reached the cut-off by step " << sim.steps();
    const auto& P = sim.particles();
    // the escaped ones, by id, with their state now
    struct Escaped { std::int64_t id; double x, v, rho, e; };
    std::vector<Escaped> escaped;
    for (std::size_t a = 0; a < P.size(); ++a)
        if (P.rho[a] <= spec.numerics.minDensityRatio * P.rho0[a]) {
            escaped.push_back({P.id[a], P.x[a][0], P.v[a][0], P.rho[a], P.e[a]});
            EXPECT_EQ(P.dvdt[a][0], 0.0) << "escaped particle " << P.id[a];
            EXPECT_EQ(P.dedt[a], 0.0) << "escaped particle " << P.id[a];
            EXPECT_EQ(P.drhodt[a], 0.0) << "escaped particle " << P.id[a];
        }
    ASSERT_EQ(escaped.size(), sim.escapedCount());
    const double t0 = sim.time();
    for (int k = 0; k < 200; ++k) sim.step(1.0);
    const double elapsed = sim.time() - t0;
    for (const Escaped& s : escaped) {
        std::size_t a = 0;
        while (P.id[a] != s.id) ++a;
        EXPECT_EQ(P.v[a][0], s.v) << "particle " << s.id;
        EXPECT_EQ(P.e[a], s.e) << "particle " << s.id;
        EXPECT_EQ(P.rho[a], s.rho) << "particle " << s.id;
        EXPECT_NEAR(P.x[a][0], s.x + s.v * elapsed, 1e-12) << "particle " << s.id;
    }
    // The rest of the column keeps expanding; the whole conserves momentum to round-off, and
    // energy up to the leapfrog's error of switching each escaping particle's pairs off within a
    // step: measured 5e-4 of an escaping particle's energy per escape (this column without a
    // cut-off drifts 2.5e-5 over the same time). A cut-off that dropped the particles' energy
    // would miss by their whole energy.
    const Conserved end = sim.conserved();
    double escapedEnergy = 0;
    for (std::size_t a = 0; a < P.size(); ++a)
        if (P.rho[a] <= spec.numerics.minDensityRatio * P.rho0[a])
            escapedEnergy += P.mass[a] * (P.e[a] + 0.5 * P.v[a].squaredNorm());
    EXPECT_GT(escapedEnergy, 0.05 * start.total());
    EXPECT_LT(std::abs(end.total() - start.total()), 1e-4 * start.total() + 3e-3 * escapedEnergy)
        << "energy change " << end.total() - start.total() << ", escaped particles hold " << escapedEnergy;
    EXPECT_NEAR(end.momentum[0], 0.0, 1e-12 * end.momentumScale);
    EXPECT_GT(end.kinetic, 0.05 * start.total());  // it did expand
}

TEST(DensityCutoff, FixedGaugesIgnoreEscapedParticles) {
    // A fixed-point gauge interpolates (Shepard-normalised) over the particles still in the
    // calculation: at an escaped particle's place it must give the active particles' value, not
    // one swamped by the escaped particles' swollen volumes m/rho.
    CaseSpec spec = expandingColumn();
    Simulation<1> sim(spec, setupParticles<1>(spec));
    sim.initialise();
    while (sim.escapedCount() < 4 && sim.steps() < 20000) sim.step(1.0);
    for (int k = 0; k < 50; ++k) sim.step(1.0);
    const auto& P = sim.particles();
    std::size_t at = 0;
    while (at < P.size() && !sim.escaped(at)) ++at;
    ASSERT_LT(at, P.size());
    const double x = P.x[at][0];
    auto shepardDensity = [&](bool withEscaped) {
        double w = 0, rho = 0;
        for (std::size_t a = 0; a < P.size(); ++a) {
            if (!withEscaped && sim.escaped(a)) continue;
            const double wa = P.mass[a] / P.rho[a] * CubicSpline<1>::value(std::abs(P.x[a][0] - x), P.h[a]);
            w += wa;
            rho += wa * P.rho[a];
        }
        return w > 0 ? rho / w : 0.0;
    };
    const double expected = shepardDensity(false);
    ASSERT_GT(std::abs(shepardDensity(true) - expected), 1e-3 * expected);  // the choice matters here
    GaugeSpec g;
    g.name = "fixed";
    g.position = Vec3(x, 0, 0);
    g.follow = false;
    spec.gauges.push_back(g);  // the simulation reads this spec by reference
    const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "density_cutoff_out";
    std::filesystem::remove_all(dir);
    const test::RemovedAtScopeEnd removed{dir};
    Outputs<1> out(dir, sim);
    out.sampleGauges(sim);
    out.flushGauges();
    std::ifstream in(dir / "gauges" / "fixed.csv");
    std::string header, row;
    ASSERT_TRUE(std::getline(in, header) && std::getline(in, row));
    std::size_t pos = 0;  // columns: t, x, y, z, rho, ...
    for (int c = 0; c < 4; ++c) pos = row.find(',', pos) + 1;
    EXPECT_NEAR(std::stod(row.substr(pos)), expected, 1e-12 * expected) << header << "\n" << row;
}

// A fixed-point gauge's value is the Shepard-normalised SPH interpolation (docs/design.md, "Gauges"):
//   f(x_g) = sum_a (m_a/rho_a) W(|x_a - x_g|, h_a) f_a / sum_a (m_a/rho_a) W(|x_a - x_g|, h_a).
// Two gas lattices of the same spacing 0.01 m, 1000 kg/m^3 on [0, 0.5] and 4000 kg/m^3 on [0.5, 1]
// (particle volumes alike, masses 4 to 1), carry linear fields p = 3e5 + 7e5 x, v = 2 - 5 x (set after
// initialise); gauges within 2 h of the density jump and one inside each lattice must read that sum,
// evaluated here with Eq. 18 written out, to 1e-12 (weights m W, or a density-blind mean, do not). A
// constant field (8 Pa) comes back exactly.
TEST(FixedGauges, ReadTheShepardInterpolationAcrossADensityJump) {
    const std::string file = ::testing::TempDir() + "/fixed_gauge_jump.toml";
    std::ofstream(file) << R"([case]
dimension = 1
end_time = 1.0

[[material]]
name = "light"
type = "ideal_gas"
gamma = 1.4
rho0 = 1000.0

[[material]]
name = "dense"
type = "ideal_gas"
gamma = 1.4
rho0 = 4000.0

[[region]]
material = "light"
spacing = 0.01
h_factor = 1.5
pressure = 1e5
shape = { type = "segment", min = 0.0, max = 0.5 }

[[region]]
material = "dense"
spacing = 0.01
h_factor = 1.5
pressure = 1e5
shape = { type = "segment", min = 0.5, max = 1.0 }
)";
    CaseSpec spec = blastsph::test::readCaseAndRemove(file);
    const std::vector<double> at = {0.2, 0.487, 0.5, 0.503, 0.5125, 0.8};
    for (std::size_t k = 0; k < at.size(); ++k) {
        GaugeSpec g;
        g.name = "g" + std::to_string(k);
        g.position = Vec3(at[k], 0, 0);
        g.follow = false;
        spec.gauges.push_back(g);
    }
    Simulation<1> sim(spec, setupParticles<1>(spec));
    sim.initialise();
    auto& P = sim.particles();
    auto W = [](double r, double h) {  // Eq. 18, 1D
        const double s = r / h;
        return s < 1 ? (2.0 / 3.0 - s * s + 0.5 * s * s * s) / h : s < 2 ? (2 - s) * (2 - s) * (2 - s) / (6 * h) : 0.0;
    };
    // columns t, x, y, z, rho, p, vx
    auto read = [&](const std::string& tag) {
        const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / ("fixed_gauge_jump_" + tag);
        std::filesystem::remove_all(dir);
        const test::RemovedAtScopeEnd removed{dir};
        Outputs<1> out(dir, sim);
        out.sampleGauges(sim);
        out.flushGauges();
        std::vector<std::array<double, 3>> rows;  // rho, p, vx
        for (std::size_t k = 0; k < at.size(); ++k) {
            std::ifstream in(dir / "gauges" / ("g" + std::to_string(k) + ".csv"));
            std::string header, row;
            EXPECT_TRUE(std::getline(in, header) && std::getline(in, row)) << "gauge " << k;
            std::vector<double> cols;
            std::size_t pos = 0;
            while (pos <= row.size() && cols.size() < 7) {
                cols.push_back(std::stod(row.substr(pos)));
                const std::size_t comma = row.find(',', pos);
                if (comma == std::string::npos) break;
                pos = comma + 1;
            }
            EXPECT_EQ(cols.size(), 7u) << row;
            cols.resize(7, std::nan(""));
            rows.push_back({cols[4], cols[5], cols[6]});
        }
        return rows;
    };
    // the linear fields
    for (std::size_t a = 0; a < P.size(); ++a) {
        P.p[a] = 3e5 + 7e5 * P.x[a][0];
        P.v[a][0] = 2 - 5 * P.x[a][0];
    }
    const auto linear = read("linear");
    int mixed = 0;
    for (std::size_t k = 0; k < at.size(); ++k) {
        double w = 0, rho = 0, p = 0, v = 0, wm = 0, pm = 0;
        int light = 0, dense = 0;
        for (std::size_t a = 0; a < P.size(); ++a) {
            const double Wa = W(std::abs(P.x[a][0] - at[k]), P.h[a]);
            if (Wa == 0) continue;
            (P.material[a] == 0 ? light : dense) += 1;
            const double wa = P.mass[a] / P.rho[a] * Wa;
            w += wa, rho += wa * P.rho[a], p += wa * P.p[a], v += wa * P.v[a][0];
            wm += P.mass[a] * Wa, pm += P.mass[a] * Wa * P.p[a];
        }
        ASSERT_GT(w, 0.0) << "gauge at " << at[k];
        rho /= w, p /= w, v /= w;
        if (light > 0 && dense > 0) {
            ++mixed;
            ASSERT_GT(std::abs(pm / wm - p), 1e-6 * p) << "weights m W must give another value here, at " << at[k];
        }
        EXPECT_NEAR(linear[k][0], rho, 1e-12 * rho) << "density at " << at[k];
        EXPECT_NEAR(linear[k][1], p, 1e-12 * p) << "pressure at " << at[k] << " (weights m W would give " << pm / wm << ")";
        EXPECT_NEAR(linear[k][2], v, 1e-12 * 2) << "velocity at " << at[k];
    }
    EXPECT_EQ(mixed, 4) << "gauges whose kernel reaches both lattices";
    // a constant field (a power of 2: every weighted sum and the division are exact)
    for (std::size_t a = 0; a < P.size(); ++a) P.p[a] = 8.0;
    const auto constant = read("constant");
    for (std::size_t k = 0; k < at.size(); ++k) EXPECT_EQ(constant[k][1], 8.0) << "constant pressure at " << at[k];
}
