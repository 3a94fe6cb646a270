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
// The particles at the gas-rock interface, gas next to rock and rock next to gas, are checked the
// same way by the Interface tests (below: physics.md sections 5-6 and docs/design.md's choices).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "VerifyUtil.hpp"
#include "sph/Kernel.hpp"

#include <Eigen/Eigenvalues>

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

/// The particles of `spec` run to `time`.
template <int D>
Particles<D> advanced(const CaseSpec& spec, double time) {
    Simulation<D> run(spec, setupParticles<D>(spec));
    run.initialise();
    while (run.time() < time) run.step(time - run.time());
    return run.particles();
}

template <int D>
void expectPairSums(CaseSpec spec, double time, const char* what) {
    std::vector<bool> solid;
    for (const Material& m : spec.materials) solid.push_back(m.isSolid());
    // The rates of that state, as the pair loops give them (a fresh simulation from its particles)
    Simulation<D> sim(spec, advanced<D>(spec, time));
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

// ---------------------------------------------------------------------------------------------
// The gas-rock interface: every particle with a neighbour of the other material (gas next to
// rock, rock next to gas), its sums written out from physics.md sections 5-6 and docs/design.md
// ("Gas-rock interface", "Energy of a gas-rock pair", "Strain rate of rock next to gas"):
//   sigma_a  = the rock's (damaged) stress, -p_a I for gas (p >= 0);
//   sigma^_g = sum_r (m_r/rho_r) sigma_r W_gr / sum_r (m_r/rho_r) W_gr over the rock neighbours r of
//              a gas particle g (Shepard, Eq. 25; the full 3 x 3 stress);
//   sigma~_g = 2 sigma_g - sigma^_g on the diagonal, sigma^_g off it (Eqs. 26-27 as corrected;
//              -sigma^_g off it with numerics.interface_stress = "mirrored");
//   T_ab     = (sigma*_a + sigma*_b)/(rho_a rho_b) for a gas-rock pair, sigma* = sigma~ for the gas
//              side (interface_form = "density_product"); sigma_a/rho_a^2 + sigma_b/rho_b^2 for the
//              others; + (R_a + R_b) f_ab^n for every pair with rock in it, rock-rock and rock-gas
//              (physics.md section 5), R_a from a's principal stresses (zero for gas); - Pi_ab I;
//   dv_a/dt  = sum_b m_b T_ab grad_a W_ab;
//   de_a/dt  = -1/2 sum_b m_b v_ab . T_ab grad_a W_ab over pairs of one material; for a gas-rock
//              pair (interface_energy = "own_pressure") the gas particle g gets the work of its own
//              pressure, m_r p_g/(rho_g rho_r) v_gr . grad_g W, the rock particle the pair's viscous
//              work, m_g Pi v_rg . grad_r W (the rest goes to the interface-work account, not
//              checked here: it is private to the simulation);
//   grad v_a = sum_b (m_b/rho_b) v_ba (x) grad_a W_ab over all neighbours of gas, over the rock
//              neighbours only of rock (solid_rates = "solid_neighbours"); drho_a/dt = -rho_a tr grad v_a
//              (continuity = "volume"); XSPH over all neighbours.
// Checked with the interface stress sigma~/rho^2 the code stores, and touchesRock for every gas
// particle, on the same states as above.

/// R of Gray, Monaghan & Swift: -eps sigma_i/rho^2 for each positive principal stress sigma_i of
/// the D x D block, rotated back (an eigen-decomposition, not the code's closed form).
template <int D>
typename Dim<D>::Tensor principalArtificialStress(const Mat3& sigma, double rho, double eps) {
    using Tensor = typename Dim<D>::Tensor;
    const Tensor s = sigma.template topLeftCorner<D, D>();
    Eigen::SelfAdjointEigenSolver<Tensor> es(s);
    Tensor R = Tensor::Zero();
    for (int i = 0; i < D; ++i) {
        const double si = es.eigenvalues()[i];
        if (si > 0) R += (-eps * si / (rho * rho)) * (es.eigenvectors().col(i) * es.eigenvectors().col(i).transpose());
    }
    return R;
}

template <int D>
struct InterfaceState {
    std::vector<std::vector<std::size_t>> nbrs;  // of every particle taking part (none for escaped)
    std::vector<Mat3> sigma;                     // sigma_a
    std::vector<typename Dim<D>::Tensor> R;
    std::vector<int> rockNbrs;                   // of a gas particle
    std::vector<Mat3> hat, tilde;                // of a gas particle with rock neighbours
};

template <int D>
InterfaceState<D> interfaceState(const Simulation<D>& sim, const std::vector<bool>& solid) {
    using K = CubicSpline<D>;
    const Particles<D>& P = sim.particles();
    const std::size_t n = P.size();
    InterfaceState<D> st;
    st.nbrs.resize(n);
    st.sigma.resize(n);
    st.R.resize(n);
    st.rockNbrs.assign(n, 0);
    st.hat.assign(n, Mat3::Zero());
    st.tilde.assign(n, Mat3::Zero());
    const bool mirrored = sim.spec().numerics.interfaceStressMirrored;  // the shear mirrored too
    for (std::size_t a = 0; a < n; ++a) {
        const bool rock = solid[P.material[a]];
        st.sigma[a] = rock ? P.stress[a] : Mat3(-P.p[a] * Mat3::Identity());
        st.R[a] = principalArtificialStress<D>(st.sigma[a], P.rho[a], sim.spec().numerics.artificialStressEpsilon);
        if (sim.escaped(a)) continue;
        for (std::size_t b = 0; b < n; ++b) {
            if (b == a || sim.escaped(b)) continue;
            const double r = (P.x[a] - P.x[b]).norm();
            if (r > 0 && r < (P.h[a] + P.h[b])) st.nbrs[a].push_back(b);  // r < 2 h_ab
        }
    }
    for (std::size_t g = 0; g < n; ++g) {
        if (solid[P.material[g]] || sim.escaped(g)) continue;
        Mat3 sum = Mat3::Zero();
        double weight = 0;
        for (std::size_t r : st.nbrs[g]) {
            if (!solid[P.material[r]]) continue;
            ++st.rockNbrs[g];
            const double w = P.mass[r] / P.rho[r] * K::value((P.x[g] - P.x[r]).norm(), 0.5 * (P.h[g] + P.h[r]));
            sum += w * st.sigma[r];
            weight += w;
        }
        if (!st.rockNbrs[g]) continue;
        st.hat[g] = sum / weight;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) st.tilde[g](i, j) = i == j ? 2.0 * st.sigma[g](i, i) - st.hat[g](i, i)
                                            : (mirrored ? -st.hat[g](i, j) : st.hat[g](i, j));
    }
    return st;
}

template <int D>
struct InterfaceSums {
    using Vec = typename Dim<D>::Vec;
    using Tensor = typename Dim<D>::Tensor;
    Tensor gradv = Tensor::Zero();
    Vec xsph = Vec::Zero(), acc = Vec::Zero(), accMixedR = Vec::Zero();  // the last: R of gas-rock pairs
    double dedt = 0;
};

template <int D>
InterfaceSums<D> interfaceSums(const Simulation<D>& sim, std::size_t a, const std::vector<bool>& solid,
                               const InterfaceState<D>& st) {
    using K = CubicSpline<D>;
    using Vec = typename Dim<D>::Vec;
    using Tensor = typename Dim<D>::Tensor;
    const Particles<D>& P = sim.particles();
    const NumericsSpec& nu = sim.spec().numerics;
    const bool rockA = solid[P.material[a]];
    const double rhoa = P.rho[a];
    InterfaceSums<D> s;
    for (std::size_t b : st.nbrs[a]) {
        const bool rockB = solid[P.material[b]];
        const bool mixed = rockA != rockB;
        const Vec xab = P.x[a] - P.x[b], vab = P.v[a] - P.v[b];
        const double r = xab.norm(), hab = 0.5 * (P.h[a] + P.h[b]), rhob = P.rho[b], mb = P.mass[b];
        const double W = K::value(r, hab);
        const Vec gradW = xab / r * K::derivative(r, hab);
        // pass 1
        s.xsph += mb / (0.5 * (rhoa + rhob)) * W * (-vab);
        if (!(rockA && !rockB)) s.gradv += (mb / rhob) * (-vab) * gradW.transpose();
        // viscosity, Eqs. 22-23
        double Pi = 0;
        const double vx = vab.dot(xab);
        if (vx < 0) {
            const double alpha = 0.5 * (P.alpha[a] + P.alpha[b]), cbar = 0.5 * (P.c[a] + P.c[b]);
            const double mu = hab * vx / (r * r + 0.01 * hab * hab);
            Pi = (-alpha * cbar * mu + nu.betaOverAlpha * alpha * mu * mu) / (0.5 * (rhoa + rhob));
        }
        // stresses: sigma~ for the gas side of a gas-rock pair
        Tensor S;
        if (mixed) {
            const Mat3 sa = rockA ? st.sigma[a] : st.tilde[a];
            const Mat3 sb = rockB ? st.sigma[b] : st.tilde[b];
            S = (sa + sb).template topLeftCorner<D, D>() / (rhoa * rhob);
        } else {
            S = st.sigma[a].template topLeftCorner<D, D>() / (rhoa * rhoa) +
                st.sigma[b].template topLeftCorner<D, D>() / (rhob * rhob);
        }
        Tensor Rab = Tensor::Zero();
        if (nu.artificialStress && (rockA || rockB)) {
            const double f = W / K::value(0.5 * (P.spacing[a] + P.spacing[b]), hab);
            Rab = (st.R[a] + st.R[b]) * std::pow(f, static_cast<double>(nu.artificialStressN));
        }
        const Vec force = mb * ((S + Rab - Pi * Tensor::Identity()) * gradW);
        s.acc += force;
        if (mixed) s.accMixedR += mb * (Rab * gradW);
        if (!mixed)
            s.dedt -= 0.5 * vab.dot(force);
        else if (rockA)
            s.dedt += mb * Pi * vab.dot(gradW);
        else
            s.dedt += mb * P.p[a] / (rhoa * rhob) * vab.dot(gradW);
    }
    return s;
}

/// The largest |code - direct| / scale over a set of particles, and where.
struct Worst {
    const char* name;
    double scale = 0, rel = 0, code = 0, direct = 0;
    long id = -1;
    void add(double c, double d, long at) {
        const double e = std::abs(c - d) / scale;
        if (e > rel || id < 0) { rel = e; code = c; direct = d; id = at; }
    }
};

template <int D>
void expectInterfaceSums(CaseSpec spec, double time, const char* what) {
    using Vec = typename Dim<D>::Vec;
    const NumericsSpec& nu = spec.numerics;
    // the options the sums above are written for (the defaults, and the cases' continuity)
    ASSERT_TRUE(nu.interfaceProductForm && nu.interfaceOwnPressureWork && nu.solidRatesFromSolids);
    ASSERT_TRUE(nu.volumeContinuity && !nu.volumeContinuityGasOnly && !nu.volumeContinuityBounded);
    ASSERT_FALSE(nu.gradientCorrection);
    ASSERT_TRUE(nu.artificialStress);
    std::vector<bool> solid;
    for (const Material& m : spec.materials) solid.push_back(m.isSolid());
    Simulation<D> sim(spec, advanced<D>(spec, time));
    sim.initialise();
    const Particles<D>& P = sim.particles();
    const InterfaceState<D> st = interfaceState<D>(sim, solid);

    // the interface particles of each side, their direct sums, and the scales of each side
    std::vector<std::size_t> which[2];  // [0] gas next to rock, [1] rock next to gas
    std::vector<InterfaceSums<D>> sums(P.size());
    int gasTouching = 0;
    for (std::size_t a = 0; a < P.size(); ++a) {
        const bool rock = solid[P.material[a]];
        if (!rock) {
            // touchesRock: a gas particle with a rock neighbour (escaped ones have none)
            EXPECT_EQ(static_cast<bool>(P.touchesRock[a]), st.rockNbrs[a] > 0) << what << ": particle " << P.id[a];
            gasTouching += st.rockNbrs[a] > 0;
        }
        bool other = false;
        for (std::size_t b : st.nbrs[a]) other = other || solid[P.material[b]] != rock;
        if (!other) continue;
        which[rock].push_back(a);
        sums[a] = interfaceSums<D>(sim, a, solid, st);
    }
    ASSERT_GT(which[0].size(), 20u);
    ASSERT_GT(which[1].size(), 20u);
    const char* side[2] = {"gas next to rock", "rock next to gas"};
    int byR[2] = {0, 0}, byMirror = 0, byShear = 0;
    double worstAll = 0;
    for (int k = 0; k < 2; ++k) {
        Worst acc{"dv/dt"}, dedt{"de/dt"}, gradv{"grad v"}, drho{"drho/dt"}, xsph{"XSPH"}, sigma{"sigma~/rho^2"};
        for (std::size_t a : which[k]) {
            const InterfaceSums<D>& e = sums[a];
            acc.scale = std::max(acc.scale, e.acc.cwiseAbs().maxCoeff());
            dedt.scale = std::max(dedt.scale, std::abs(e.dedt));
            gradv.scale = std::max(gradv.scale, e.gradv.cwiseAbs().maxCoeff());
            drho.scale = std::max(drho.scale, std::abs(P.rho[a] * e.gradv.trace()));
            xsph.scale = std::max(xsph.scale, e.xsph.cwiseAbs().maxCoeff());
            if (k == 0)
                sigma.scale = std::max(sigma.scale, (st.tilde[a] / (P.rho[a] * P.rho[a])).cwiseAbs().maxCoeff());
        }
        ASSERT_GT(acc.scale, 0.0);
        ASSERT_GT(dedt.scale, 0.0);
        for (std::size_t a : which[k]) {
            const InterfaceSums<D>& e = sums[a];
            const long id = P.id[a];
            for (int i = 0; i < D; ++i) {
                acc.add(P.dvdt[a][i], e.acc[i], id);
                xsph.add(P.xsph[a][i], e.xsph[i], id);
                for (int j = 0; j < D; ++j) gradv.add(P.gradv[a](i, j), e.gradv(i, j), id);
                if (k == 0)
                    for (int j = 0; j < D; ++j)
                        sigma.add(P.interfaceSigmaOverRho2[a](i, j), st.tilde[a](i, j) / (P.rho[a] * P.rho[a]), id);
            }
            dedt.add(P.dedt[a], e.dedt, id);
            drho.add(P.drhodt[a], -P.rho[a] * e.gradv.trace(), id);
            byR[k] += e.accMixedR.cwiseAbs().maxCoeff() > 1e-6 * acc.scale;
            if (k == 0) {
                // the mirror matters: sigma~'s diagonal differs from -p_gas (by -p_gas - sigma^_ii)
                double d = 0;
                for (int i = 0; i < D; ++i) d = std::max(d, std::abs(st.tilde[a](i, i) - st.sigma[a](i, i)));
                byMirror += d / (P.rho[a] * P.rho[a]) > 1e-6 * sigma.scale;
                // and so does its shear, sigma^'s off-diagonal part (kept or mirrored: the rules differ)
                double shear = 0;
                for (int i = 0; i < D; ++i)
                    for (int j = 0; j < D; ++j)
                        if (i != j) shear = std::max(shear, std::abs(st.hat[a](i, j)));
                byShear += shear / (P.rho[a] * P.rho[a]) > 1e-6 * sigma.scale;
            }
        }
        for (const Worst* w : {&acc, &dedt, &gradv, &drho, &xsph, &sigma}) {
            if (w->id < 0) continue;
            std::printf("%s, %s: %-13s max |code - direct| = %.2e of the scale %.3e (particle %ld)\n", what, side[k],
                        w->name, w->rel, w->scale, w->id);
            EXPECT_LE(w->rel, 1e-12) << what << ", " << side[k] << ": " << w->name << " of particle " << w->id
                                     << ": code " << w->code << ", direct sum " << w->direct << " (scale " << w->scale
                                     << ")";
            worstAll = std::max(worstAll, w->rel);
        }
    }
    std::printf("%s at %.3g us: %zu gas particles next to rock (touchesRock: %d), %zu rock particles next to gas; "
                "the gas-rock pairs' artificial stress moves the acceleration of %d gas and %d rock particles; "
                "sigma~'s mirror moves the diagonal of %d, and sigma^ has shear at %d; largest relative difference %.2e\n",
                what, time * 1e6, which[0].size(), gasTouching, which[1].size(), byR[0], byR[1], byMirror, byShear,
                worstAll);
    // the state must exercise the terms, or a mistake in them could not fail the test
    EXPECT_GE(byR[0], 5);
    EXPECT_GE(byR[1], 5);
    EXPECT_GT(byMirror, 10);
    if (D > 1) EXPECT_GT(byShear, 10);
}

/// The small 3D block with a charge.
CaseSpec smallBlock3D() {
    CaseSpec spec = verify::loadCase("rock_blast_3d.toml");
    spec.regions[0].shape.lo = Vec3(-0.0125, -0.0125, -0.0125);  // 20^3 particles: the direct sums stay quick
    spec.regions[0].shape.hi = Vec3(0.0125, 0.0125, 0.0125);
    spec.regions[1].shape.lo.z() = -0.006;  // the charge: the centres of its end discs
    spec.regions[1].shape.hi.z() = 0.006;
    return spec;
}

}  // namespace

TEST(RockPairSums, ReducedRockBlast2D) {
    CaseSpec spec = readCase(std::string(BLASTSPH_SOURCE_DIR) + "/tests/verification/cases/rock_small_short.toml");
    expectPairSums<2>(spec, 6e-6, "2D rock blast");
}

TEST(RockPairSums, SmallBlock3D) { expectPairSums<3>(smallBlock3D(), 3e-6, "3D rock blast"); }

TEST(RockPairSums, InterfaceReducedRockBlast2D) {
    CaseSpec spec = readCase(std::string(BLASTSPH_SOURCE_DIR) + "/tests/verification/cases/rock_small_short.toml");
    // Without damage: damage takes the hoop tension out of the rock at the hole wall, and the
    // artificial stress of the gas-rock pairs would act nowhere (the 3D case keeps it on).
    spec.materials[0].solid->damage = false;
    expectInterfaceSums<2>(spec, 4e-6, "2D rock blast without damage");
}

TEST(RockPairSums, InterfaceSmallBlock3D) { expectInterfaceSums<3>(smallBlock3D(), 3e-6, "3D rock blast"); }

// numerics.interface_stress = "mirrored": sigma~ = 2 sigma_gas - sigma^ off the diagonal too, in 2D
// and 3D.
TEST(RockPairSums, InterfaceMirroredSmallBlock3D) {
    CaseSpec spec = smallBlock3D();
    spec.numerics.interfaceStressMirrored = true;
    expectInterfaceSums<3>(spec, 3e-6, "3D rock blast, mirrored interface stress");
}

TEST(RockPairSums, InterfaceMirroredReducedRockBlast2D) {
    CaseSpec spec = readCase(std::string(BLASTSPH_SOURCE_DIR) + "/tests/verification/cases/rock_small_short.toml");
    spec.materials[0].solid->damage = false;
    spec.numerics.interfaceStressMirrored = true;
    expectInterfaceSums<2>(spec, 4e-6, "2D rock blast without damage, mirrored interface stress");
}

