// The kernel-gradient correction (numerics.gradient_correction, src/sim/GradientCorrection.cpp):
//  - on a uniformly deformed lattice it makes div v of a linear velocity field exact at interior
//    particles, in 2D and 3D (plain SPH misses it by the lattice's gradient-sum error, which the
//    test also shows); on a jittered one it is not exact (the symmetric pair form) but closer than
//    plain SPH;
//  - the corrected pair loops still conserve momentum and energy exactly (semi-discrete: the
//    rates of a random state sum to zero to round-off);
//  - it removes the kernel-lattice dependence of the planar program-burn detonation
//    (docs/validation.md, "Why a plane front on a lattice runs away"): 1D TNT, dx = 0.125 mm,
//    w = 0.6 mm, peak at 90 mm for h = 1.2, 1.5 and 2 dx under the exact weak point and within 5%
//    of it, higher for the smaller h, and closer at dx = 0.0625 mm; plain SPH at h = 1.5 dx
//    (gradient sum 0.988) is more than 10% under.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include "VerifyUtil.hpp"
#include "analysis/ExactDetonation.hpp"
#include "core/Error.hpp"

using namespace blastsph;
namespace fs = std::filesystem;

namespace {

CaseSpec caseFromText(const std::string& name, const std::string& text) {
    const fs::path dir = fs::temp_directory_path() / ("blastsph_verify_gradient_correction_" + std::to_string(::getpid()));
    struct Removed {  // the case names its material files by absolute path: read, then gone
        fs::path d;
        ~Removed() { std::error_code ec; fs::remove_all(d, ec); }
    } removed{dir};
    fs::create_directories(dir);
    const fs::path file = dir / (name + ".toml");
    std::ofstream(file) << text;
    return readCase(file);
}

std::string tnt() { return std::string(BLASTSPH_SOURCE_DIR) + "/data/explosives/tnt.toml"; }

/// A 2D box of ideal gas (rho = 1, p = 1), 24 x 24 particles, with or without the correction.
CaseSpec box2d(bool corrected) {
    return caseFromText(corrected ? "box_gc" : "box_plain",
                        "[case]\nname = \"box\"\ndimension = 2\nend_time = 1e-3\n"
                        "[[material]]\nname = \"gas\"\ntype = \"ideal_gas\"\ngamma = 1.4\nrho0 = 1.0\n"
                        "[[region]]\nmaterial = \"gas\"\nspacing = 1e-3\nh_factor = 1.2\ndensity = 1.0\npressure = 1.0\n"
                        "shape = { type = \"box\", min = [0.0, 0.0], max = [0.024, 0.024] }\n"
                        "[numerics]\ngradient_correction = " + std::string(corrected ? "true" : "false") + "\n");
}

/// Particles of box2d mapped by the deformation F (density scaled by 1/det F) and, with jitter,
/// moved by up to 10% of the spacing with densities off by up to 5%; v = G x.
Particles<2> deformed(const CaseSpec& spec, const Eigen::Matrix2d& F, bool jitter, const Eigen::Matrix2d& G) {
    Particles<2> P = setupParticles<2>(spec);
    std::mt19937_64 rng(12345);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (std::size_t a = 0; a < P.size(); ++a) {
        P.x[a] = F * P.x[a];
        P.rho[a] /= F.determinant();
        if (jitter) {
            P.x[a] += 1e-4 * Eigen::Vector2d(u(rng), u(rng));
            P.rho[a] *= 1.0 + 0.05 * u(rng);
        }
        P.v[a] = G * P.x[a];
    }
    return P;
}

bool interior(const Eigen::Vector2d& x) {
    const double margin = 0.0045;  // beyond 2 h_max of the box faces
    return x.minCoeff() > margin && x.maxCoeff() < 0.024 - margin;
}

/// Largest |div v - tr G| / |tr G| at interior particles after one rate evaluation.
double divergenceError(bool corrected, const Eigen::Matrix2d& F, bool jitter) {
    const CaseSpec spec = box2d(corrected);
    Eigen::Matrix2d G;
    G << 300.0, -120.0, 80.0, 500.0;  // 1/s
    Simulation<2> sim(spec, deformed(spec, F, jitter, G));
    sim.initialise();
    const auto& P = sim.particles();
    double worst = 0;
    int inside = 0;
    for (std::size_t a = 0; a < P.size(); ++a)
        if (interior(F.inverse() * P.x[a])) {
            worst = std::max(worst, std::abs(P.divv[a] - G.trace()) / G.trace());
            ++inside;
        }
    EXPECT_GT(inside, 50) << "interior particles measured";
    return worst;
}

/// Peak pressure of the particle nearest x = 0.09 m in the 1D TNT detonation with w = 0.6 mm
/// (13.2 us: the front is past it).
double planarPeakAt90mm(double spacing, double hFactor, bool corrected) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.2f", hFactor);
    const std::string sp = fmt::format("{}", spacing);  // all digits (std::to_string keeps six decimals)
    const CaseSpec spec = caseFromText(std::string("tnt1d_") + buf + "_" + sp + (corrected ? "_gc" : ""),
                                       "[case]\nname = \"tnt1d\"\ndimension = 1\nend_time = 13.2e-6\n"
                                       "[[material]]\nname = \"tnt\"\nfile = \"" + tnt() + "\"\n"
                                       "[[region]]\nmaterial = \"tnt\"\nspacing = " + sp + "\nh_factor = " + buf + "\n"
                                       "shape = { type = \"segment\", min = 0.0, max = 0.1 }\n"
                                       "[[detonator]]\nposition = 0.0\n[burn]\nreaction_zone = 6e-4\n"
                                       "[numerics]\ngradient_correction = " + (corrected ? "true" : "false") + "\n");
    Simulation<1> sim(spec, setupParticles<1>(spec));
    sim.initialise();
    std::int64_t id = -1;
    double best = 1e300;
    for (std::size_t a = 0; a < sim.particles().size(); ++a)
        if (std::abs(sim.particles().x[a][0] - 0.09) < best) { best = std::abs(sim.particles().x[a][0] - 0.09); id = sim.particles().id[a]; }
    double peak = 0;
    while (sim.time() < spec.endTime * (1 - 1e-13)) {
        sim.step(spec.endTime - sim.time());
        peak = std::max(peak, sim.particles().p[sim.indexOf(id)]);
    }
    return peak;
}

}  // namespace

TEST(GradientCorrection, LinearVelocityFieldOnDeformedLattices) {
    // A lattice compressed 1.37 times along y (the CJ compression of TNT behind a plane front)
    // and sheared: every interior particle has the same L, so the corrected divergence is exact.
    Eigen::Matrix2d F;
    F << 1.0, 0.1, 0.0, 1.0 / 1.37;
    const double plain = divergenceError(false, F, false), corrected = divergenceError(true, F, false);
    std::printf("div v of a linear field, compressed and sheared lattice: plain SPH %.3e, corrected %.3e\n", plain,
                corrected);
    EXPECT_GT(plain, 5e-4);       // plain SPH: the lattice's gradient-sum error
    EXPECT_LT(corrected, 1e-10);  // exact to round-off
    // Jittered: L varies from particle to particle, and the pair form (L_a + L_b)/2 that keeps
    // momentum conserved is no longer exact, but it must not be worse than plain SPH.
    const double plainJ = divergenceError(false, F, true), correctedJ = divergenceError(true, F, true);
    std::printf("the same, jittered: plain SPH %.3e, corrected %.3e\n", plainJ, correctedJ);
    EXPECT_LT(correctedJ, plainJ);
}

TEST(GradientCorrection, LinearVelocityFieldOnCompressedLattice3d) {
    // The same in 3D (a 3x3 eigen-decomposition per particle): 12^3 particles of gas, compressed
    // 1.37 times along z and sheared.
    auto run = [](bool corrected) {
        const CaseSpec spec = caseFromText(corrected ? "box3_gc" : "box3_plain",
                                           "[case]\nname = \"box3\"\ndimension = 3\nend_time = 1e-3\n"
                                           "[[material]]\nname = \"gas\"\ntype = \"ideal_gas\"\ngamma = 1.4\nrho0 = 1.0\n"
                                           "[[region]]\nmaterial = \"gas\"\nspacing = 1e-3\nh_factor = 1.2\ndensity = 1.0\n"
                                           "pressure = 1.0\nshape = { type = \"box\", min = [0.0, 0.0, 0.0], max = [0.012, 0.012, 0.012] }\n"
                                           "[numerics]\ngradient_correction = " + std::string(corrected ? "true" : "false") + "\n");
        Eigen::Matrix3d F, G;
        F << 1.0, 0.0, 0.1, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0 / 1.37;
        G << 300.0, -120.0, 50.0, 80.0, 500.0, -30.0, 20.0, 40.0, 200.0;
        Particles<3> P0 = setupParticles<3>(spec);
        for (std::size_t a = 0; a < P0.size(); ++a) {
            P0.x[a] = F * P0.x[a];
            P0.rho[a] /= F.determinant();
            P0.v[a] = G * P0.x[a];
        }
        Simulation<3> sim(spec, std::move(P0));
        sim.initialise();
        double worst = 0;
        for (std::size_t a = 0; a < sim.particles().size(); ++a) {
            const Eigen::Vector3d x0 = F.inverse() * sim.particles().x[a];
            if (x0.minCoeff() > 0.0045 && x0.maxCoeff() < 0.012 - 0.0045)
                worst = std::max(worst, std::abs(sim.particles().divv[a] - G.trace()) / G.trace());
        }
        return worst;
    };
    const double plain = run(false), corrected = run(true);
    std::printf("3D: div v of a linear field, compressed and sheared lattice: plain SPH %.3e, corrected %.3e\n", plain,
                corrected);
    EXPECT_GT(plain, 2e-4);  // plain SPH: the 3D lattice's gradient-sum error
    EXPECT_LT(corrected, 1e-10);
}

TEST(GradientCorrection, RatesConserveMomentumAndEnergy) {
    const CaseSpec spec = box2d(true);
    Eigen::Matrix2d G;
    G << -2000.0, 500.0, 300.0, -1500.0;  // compressing, so the viscosity acts too
    Particles<2> P0 = deformed(spec, Eigen::Matrix2d::Identity(), true, G);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.5, 1.5);
    for (std::size_t a = 0; a < P0.size(); ++a) P0.e[a] *= u(rng);
    Simulation<2> sim(spec, std::move(P0));
    sim.initialise();
    const auto& P = sim.particles();
    Eigen::Vector2d force = Eigen::Vector2d::Zero(), scale = Eigen::Vector2d::Zero();
    double power = 0, powerScale = 0;
    for (std::size_t a = 0; a < P.size(); ++a) {
        force += P.mass[a] * P.dvdt[a];
        scale += (P.mass[a] * P.dvdt[a]).cwiseAbs();
        power += P.mass[a] * (P.dedt[a] + P.v[a].dot(P.dvdt[a]));
        powerScale += P.mass[a] * std::abs(P.dedt[a]);
    }
    std::printf("corrected rates: |sum m dv/dt| / sum |m dv/dt| = %.2e, |sum m (de/dt + v.dv/dt)| / sum |m de/dt| = %.2e\n",
                force.norm() / scale.norm(), std::abs(power) / powerScale);
    ASSERT_GT(powerScale, 0);
    // the correction is active on this state: plain SPH's forces differ
    const CaseSpec plainSpec = box2d(false);
    Particles<2> Q0 = deformed(plainSpec, Eigen::Matrix2d::Identity(), true, G);
    std::mt19937_64 rng2(7);
    for (std::size_t a = 0; a < Q0.size(); ++a) Q0.e[a] *= u(rng2);
    Simulation<2> plain(plainSpec, std::move(Q0));
    plain.initialise();
    double changed = 0;
    for (std::size_t a = 0; a < P.size(); ++a)
        changed = std::max(changed, (P.dvdt[a] - plain.particles().dvdt[a]).norm() / plain.particles().dvdt[a].norm());
    std::printf("largest relative change of dv/dt by the correction: %.3f\n", changed);
    EXPECT_GT(changed, 0.01);
    EXPECT_LT(force.norm() / scale.norm(), 1e-12);
    EXPECT_LT(std::abs(power) / powerScale, 1e-12);
}

TEST(GradientCorrection, PlanarDetonationIndependentOfKernelRatio) {
    const Jwl jwl = std::get<Jwl>(caseFromText("jwl", "[case]\nname = \"j\"\ndimension = 1\nend_time = 1e-6\n"
                                                      "[[material]]\nname = \"tnt\"\nfile = \"" + tnt() + "\"\n"
                                                      "[[region]]\nmaterial = \"tnt\"\nspacing = 1e-3\n"
                                                      "shape = { type = \"segment\", min = 0.0, max = 0.01 }\n"
                                                      "[[detonator]]\nposition = 0.0\n")
                                              .materials.front().eos);
    const double weak = overdrivenStates(jwl, jwl.Dcj).pWeak;
    const double dx = 1.25e-4;
    std::vector<double> peaks;
    for (double hf : {1.2, 1.5, 2.0}) {
        peaks.push_back(planarPeakAt90mm(dx, hf, true));
        std::printf("1D TNT, dx = 0.125 mm, corrected, h = %.1f dx: peak at 90 mm %.3f GPa (weak point %.3f, %+.2f%%)\n", hf,
                    peaks.back() / 1e9, weak / 1e9, 100 * (peaks.back() / weak - 1));
        EXPECT_LT(peaks.back(), weak);        // approached from below: no overshoot, no runaway
        EXPECT_GT(peaks.back(), 0.95 * weak);
    }
    EXPECT_GT(peaks[0], peaks[1]);  // less smoothing of the 0.6 mm zone, higher peak
    EXPECT_GT(peaks[1], peaks[2]);
    const double fine = planarPeakAt90mm(dx / 2, 1.2, true);
    std::printf("1D TNT, dx = 0.0625 mm, corrected, h = 1.2 dx: peak at 90 mm %.3f GPa (%+.2f%%)\n", fine / 1e9,
                100 * (fine / weak - 1));
    EXPECT_LT(fine, weak);
    EXPECT_GT(fine, peaks[0]);  // converging
    const double plain = planarPeakAt90mm(dx, 1.5, false);
    std::printf("1D TNT, plain SPH, dx = 0.125 mm, h = 1.5 dx: peak at 90 mm %.3f GPa (%+.2f%%)\n", plain / 1e9,
                100 * (plain / weak - 1));
    EXPECT_LT(plain, 0.9 * weak);  // the lattice error the correction removes
}
