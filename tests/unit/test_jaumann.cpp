// The Jaumann rotation of the deviatoric stress (physics.md section 4,
// dS/dt = 2G(eps_dot - tr(eps_dot) I/3) + S Omega^T + Omega S; src/physics/SolidStress.cpp).
//
// A plane-strain block of elastic rock carries a uniform deviatoric stress S0 = diag(s, -s, 0)
// and spins rigidly, v = omega (-(y - yc), x - xc), with nothing to hold it on a circle: each
// particle keeps its velocity, so x(t) = (I + W t) x0 with W the spin matrix. The velocity field
// is then v = W (I + W t)^-1 x, whose gradient is L = (W + omega^2 t I)/(1 + omega^2 t^2): a spin
// omega/(1 + omega^2 t^2) and an isotropic in-plane stretch. The stretch adds equal amounts to
// S_xx and S_yy and nothing to S_xy; the spin turns the principal axes of S through
// phi = atan(omega t), the angle the material lines turn through. So, exactly,
//   S_xy = s sin(2 phi),   (S_xx - S_yy)/2 = s cos(2 phi).
// A spin term of the wrong sign gives S_xy = -s sin(2 phi); none at all gives 0. The interior is
// uniform, so it feels no force until the free faces' release arrives. The kernel-gradient
// correction makes the SPH gradient of this linear field exact (on a plain lattice it is about 2%
// off, docs/validation.md "Rock"), so the check can be to 0.1% (measured: 2e-5 in 2D, 2e-4 in 3D).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "io/CaseSpec.hpp"
#include "../support/CaseFile.hpp"
#include "sim/Setup.hpp"
#include "sim/Simulation.hpp"

using namespace blastsph;

namespace {

/// A cube (square in 2D) of the paper's rock, elastic (no plasticity, no damage), of side `side`,
/// 1 mm spacing, centred on side/2.
CaseSpec spinningBlock(int dimension, double side) {
    const std::string file = ::testing::TempDir() + "/jaumann_block_" + std::to_string(dimension) + "d.toml";
    const std::string corner = dimension == 2 ? "[0.0, 0.0]" : "[0.0, 0.0, 0.0]";
    const std::string far = dimension == 2 ? "[S, S]" : "[S, S, S]";
    std::string shape = "shape = { type = \"box\", min = " + corner + ", max = " + far + " }";
    for (std::size_t k; (k = shape.find('S')) != std::string::npos;) shape.replace(k, 1, std::to_string(side));
    std::ofstream(file) << "[case]\ndimension = " << dimension << R"(
end_time = 1e-5

[[material]]
name = "rock"
file = "data/rocks/paper_rock.toml"
plasticity = false
damage = false

[[region]]
material = "rock"
spacing = 1e-3
)" << shape << R"(

[numerics]
artificial_stress = false
xsph_epsilon = 0.0
gradient_correction = true
)";
    return blastsph::test::readCaseAndRemove(file);
}

/// Spins the block of side `side` about its centre in the plane of axes i and j (i -> j) with
/// S0 = s (e_i e_i - e_j e_j) until `until`, then checks the particles within `radius` of the
/// centre, which the faces' release (at c_p, plus the kernel's reach) must not have reached.
template <int D>
void checkRigidSpin(double side, int i, int j, double omega, double until, double radius) {
    const CaseSpec spec = spinningBlock(D, side);
    const double s = 1e9, c = side / 2;
    Particles<D> P = setupParticles<D>(spec);
    for (std::size_t a = 0; a < P.size(); ++a) {
        P.v[a].setZero();
        P.v[a][i] = -omega * (P.x[a][j] - c);
        P.v[a][j] = omega * (P.x[a][i] - c);
        P.S[a].setZero();
        P.S[a](i, i) = s;
        P.S[a](j, j) = -s;
    }
    Simulation<D> sim(spec, std::move(P));
    sim.initialise();
    while (sim.time() < until) sim.step(1.0);
    ASSERT_LT(sim.time() * 3143.0, c - radius - 0.003) << "the free faces' release must not reach the centre";
    const double phi = std::atan(omega * sim.time());
    ASSERT_GT(phi, 0.04) << "the axes must turn far enough for the check to bite";
    const double shear = s * std::sin(2 * phi), normal = s * std::cos(2 * phi);
    const Particles<D>& Q = sim.particles();
    int checked = 0;
    for (std::size_t a = 0; a < Q.size(); ++a) {
        if ((Q.x[a] - Dim<D>::Vec::Constant(c)).norm() > radius) continue;
        ++checked;
        EXPECT_NEAR(Q.S[a](i, j), shear, 1e-3 * shear) << "particle " << Q.id[a];
        EXPECT_NEAR(Q.S[a](j, i), shear, 1e-3 * shear) << "particle " << Q.id[a];
        EXPECT_NEAR(0.5 * (Q.S[a](i, i) - Q.S[a](j, j)), normal, 1e-3 * normal) << "particle " << Q.id[a];
        EXPECT_NEAR(Q.S[a].trace(), 0.0, 1e-9 * s) << "particle " << Q.id[a] << ": S must stay deviatoric";
    }
    EXPECT_GT(checked, 50);
}

}  // namespace

// Plane strain, spin about z.
TEST(Jaumann, RigidSpinTurnsThePrincipalAxesOfTheStress) { checkRigidSpin<2>(0.06, 0, 1, 1e4, 5e-6, 0.005); }

// 3D, spin about x (y -> z): the other rows and columns of Omega.
TEST(Jaumann, RigidSpinTurnsThePrincipalAxesIn3D) { checkRigidSpin<3>(0.03, 1, 2, 3e4, 2e-6, 0.003); }
