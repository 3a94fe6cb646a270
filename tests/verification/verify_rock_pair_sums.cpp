// The rock-rock pair sums of the two-pass loop (src/sim/PairForces.cpp, whose blocks of rock
// neighbours run through the staged terms of src/sim/RockPairTerms.hpp) against the same sums
// evaluated directly over every pair from the paper's equations, written out here independently:
//   grad v_a  = sum_b (m_b/rho_b) (v_b - v_a) (x) grad_a W_ab,  drho_a/dt = -rho_a tr(grad v_a)
//               (the cases' continuity = "volume"),
//   XSPH_a    = sum_b (m_b/rho_ab) (v_b - v_a) W_ab,                               (section 3.3)
//   dv_a/dt   = sum_b m_b (sigma_a/rho_a^2 + sigma_b/rho_b^2 - Pi_ab I + (R_a + R_b) f_ab^n) grad_a W_ab,
//   de_a/dt   = -1/2 sum_b m_b v_ab . (that tensor grad_a W_ab)                   (Eqs. 20-23, 28-29)
// with h_ab = (h_a + h_b)/2, the cubic spline of Eq. 18, f_ab = W(r_ab)/W(dd), dd the mean initial
// spacing, and Monaghan's Pi_ab for approaching pairs. Checked for every rock particle whose
// neighbours are all rock, on the reduced rock blast (2D) and a small 3D block with a charge,
// each a few microseconds after detonation (stressed, plastic, with tension where the artificial
// stress acts). The state must exercise every term, or the test could not fail on one left out.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "VerifyUtil.hpp"
#include "sph/Kernel.hpp"

using namespace blastsph;

namespace {

template <int D>
struct Direct {
    using Vec = typename Dim<D>::Vec;
    using Tensor = typename Dim<D>::Tensor;
    Tensor gradv = Tensor::Zero();
    Vec xsph = Vec::Zero(), acc = Vec::Zero(), accWithoutR = Vec::Zero(), accWithoutPi = Vec::Zero();
    double dedt = 0;
    bool rockOnly = true;  // every neighbour is rock (and none has escaped)
};

template <int D>
Direct<D> directSums(const Simulation<D>& sim, std::size_t a, const std::vector<bool>& solid, const NumericsSpec& nu) {
    using K = CubicSpline<D>;
    using Vec = typename Dim<D>::Vec;
    using Tensor = typename Dim<D>::Tensor;
    const Particles<D>& P = sim.particles();
    Direct<D> s;
    for (std::size_t b = 0; b < P.size(); ++b) {
        if (b == a) continue;
        const Vec xab = P.x[a] - P.x[b];
        const double r = xab.norm(), hab = 0.5 * (P.h[a] + P.h[b]);
        if (r >= 2.0 * hab) continue;
        if (!solid[P.material[b]] || sim.escaped(b)) {
            s.rockOnly = false;
            return s;
        }
        const Vec gradW = xab / r * K::derivative(r, hab);
        const Vec vba = P.v[b] - P.v[a];
        const double mb = P.mass[b], W = K::value(r, hab);
        s.gradv += (mb / P.rho[b]) * vba * gradW.transpose();
        s.xsph += mb / (0.5 * (P.rho[a] + P.rho[b])) * W * vba;
        double Pi = 0;
        const double vx = -vba.dot(xab);
        if (vx < 0) {
            const double alpha = 0.5 * (P.alpha[a] + P.alpha[b]), cbar = 0.5 * (P.c[a] + P.c[b]);
            const double mu = hab * vx / (r * r + 0.01 * hab * hab);
            Pi = (-alpha * cbar * mu + nu.betaOverAlpha * alpha * mu * mu) / (0.5 * (P.rho[a] + P.rho[b]));
        }
        const Tensor sigma = P.sigmaOverRho2[a] + P.sigmaOverRho2[b];
        Tensor R = Tensor::Zero();
        if (nu.artificialStress) {
            const double f = W / K::value(0.5 * (P.spacing[a] + P.spacing[b]), hab);
            R = (P.artificialStress[a] + P.artificialStress[b]) * std::pow(f, static_cast<double>(nu.artificialStressN));
        }
        const Vec force = mb * ((sigma + R - Pi * Tensor::Identity()) * gradW);
        s.acc += force;
        s.accWithoutR += mb * ((sigma - Pi * Tensor::Identity()) * gradW);
        s.accWithoutPi += mb * ((sigma + R) * gradW);
        s.dedt += 0.5 * vba.dot(force);  // -1/2 m_b v_ab . (...): v_ab = -v_ba
    }
    return s;
}

template <int D>
void expectPairSums(CaseSpec spec, double time, const char* what) {
    std::vector<bool> solid;
    for (const Material& m : spec.materials) solid.push_back(m.isSolid());
    Simulation<D> run(spec, setupParticles<D>(spec));
    run.initialise();
    while (run.time() < time) run.step(time - run.time());
    // The rates of that state, as the pair loops give them (a fresh simulation from its particles)
    Simulation<D> sim(spec, run.particles());
    sim.initialise();
    const Particles<D>& P = sim.particles();
    auto maxAbs = [&](auto field) {
        double m = 0;
        for (std::size_t a = 0; a < P.size(); ++a) m = std::max(m, field(a));
        return m;
    };
    const double sGradv = maxAbs([&](std::size_t a) { return P.gradv[a].cwiseAbs().maxCoeff(); });
    const double sXsph = maxAbs([&](std::size_t a) { return P.xsph[a].cwiseAbs().maxCoeff(); });
    const double sAcc = maxAbs([&](std::size_t a) { return P.dvdt[a].cwiseAbs().maxCoeff(); });
    const double sDedt = maxAbs([&](std::size_t a) { return std::abs(P.dedt[a]); });
    const double sDrho = maxAbs([&](std::size_t a) { return std::abs(P.drhodt[a]); });
    ASSERT_GT(sAcc, 0.0);
    ASSERT_GT(sDedt, 0.0);
    int checked = 0, byR = 0, byPi = 0, plastic = 0;
    for (std::size_t a = 0; a < P.size(); ++a) {
        if (!solid[P.material[a]] || sim.escaped(a)) continue;
        const Direct<D> e = directSums<D>(sim, a, solid, spec.numerics);
        if (!e.rockOnly) continue;
        ++checked;
        const std::string at = std::string(what) + ": particle " + std::to_string(P.id[a]);
        for (int i = 0; i < D; ++i) {
            EXPECT_NEAR(P.xsph[a][i], e.xsph[i], 1e-12 * sXsph) << at;
            EXPECT_NEAR(P.dvdt[a][i], e.acc[i], 1e-12 * sAcc) << at;
            for (int k = 0; k < D; ++k) EXPECT_NEAR(P.gradv[a](i, k), e.gradv(i, k), 1e-12 * sGradv) << at;
        }
        EXPECT_NEAR(P.dedt[a], e.dedt, 1e-12 * sDedt) << at;
        EXPECT_NEAR(P.drhodt[a], -P.rho[a] * e.gradv.trace(), 1e-12 * sDrho) << at;
        if (::testing::Test::HasFailure()) return;  // the first particle tells; the rest repeat it
        byR += (e.acc - e.accWithoutR).cwiseAbs().maxCoeff() > 1e-6 * sAcc;
        byPi += (e.acc - e.accWithoutPi).cwiseAbs().maxCoeff() > 1e-6 * sAcc;
        plastic += P.plasticStrain[a] > 0;
    }
    std::printf("%s at %.3g us: %d rock particles with only rock neighbours checked; the artificial stress moves "
                "the acceleration of %d, the viscosity that of %d; %d are plastic\n",
                what, time * 1e6, checked, byR, byPi, plastic);
    EXPECT_GT(checked, static_cast<int>(P.size() / 2));
    EXPECT_GT(byR, 10);
    EXPECT_GT(byPi, 10);
    EXPECT_GT(plastic, 10);
}

}  // namespace

TEST(RockPairSums, ReducedRockBlast2D) {
    CaseSpec spec = readCase(std::string(BLASTSPH_SOURCE_DIR) + "/tests/verification/cases/rock_small_short.toml");
    expectPairSums<2>(spec, 6e-6, "2D rock blast");
}

TEST(RockPairSums, SmallBlock3D) {
    CaseSpec spec = verify::loadCase("rock_blast_3d.toml");
    spec.regions[0].shape.lo = Vec3(-0.0125, -0.0125, -0.0125);  // 20^3 particles: the direct sums stay quick
    spec.regions[0].shape.hi = Vec3(0.0125, 0.0125, 0.0125);
    spec.regions[1].shape.lo.z() = -0.006;  // the charge: the centres of its end discs
    spec.regions[1].shape.hi.z() = 0.006;
    expectPairSums<3>(spec, 3e-6, "3D rock blast");
}

