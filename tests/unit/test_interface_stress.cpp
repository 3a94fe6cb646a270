// The dummy gas particle's interfacial stress sigma~ (physics/InterfaceStress.hpp; the paper's
// Eqs. 26-27 and the mirrored alternative). The traction the rock feels across the interface is
// the mean of the rock's interpolated stress sigma^ and sigma~, acting on the wall normal n; the
// gas carries -p n only. Checked for the state of a pressurised hole's wall (Lame: radial stress
// -p, hoop stress +p in plane strain, sigma_zz = nu (sigma_rr + sigma_tt) = 0), with the wall's
// normal along x and at 45 degrees to the axes.
#include <cmath>

#include <gtest/gtest.h>

#include "physics/InterfaceStress.hpp"

using namespace blastsph;

namespace {

constexpr double kP = 100e6;  // gas pressure, Pa

/// The Lame wall stress -p n n^T + p t t^T for the wall normal n at angle theta to x.
Mat3 wallStress(double theta) {
    const Eigen::Vector3d n(std::cos(theta), std::sin(theta), 0), t(-std::sin(theta), std::cos(theta), 0);
    return -kP * n * n.transpose() + kP * t * t.transpose();
}

Eigen::Vector3d traction(const Mat3& sigmaHat, bool mirrored, double theta) {
    const Eigen::Vector3d n(std::cos(theta), std::sin(theta), 0);
    return 0.5 * (sigmaHat + interfaceStress(sigmaHat, kP, mirrored)) * n;
}

}  // namespace

TEST(InterfaceStress, PaperRuleMirrorsTheDiagonalAndKeepsTheShear) {
    Mat3 s;
    s << 1e6, 2e6, 3e6, 2e6, -4e6, 5e6, 3e6, 5e6, 6e6;
    const Mat3 paper = interfaceStress(s, kP, false), mirrored = interfaceStress(s, kP, true);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            const double diag = -2 * kP - s(i, j);
            EXPECT_EQ(paper(i, j), i == j ? diag : s(i, j)) << i << j;
            EXPECT_EQ(mirrored(i, j), i == j ? diag : -s(i, j)) << i << j;
        }
}

TEST(InterfaceStress, MirroredTractionIsTheGasPressureForEveryWallDirection) {
    for (double theta : {0.0, 0.3, M_PI / 4, 1.2, M_PI / 2}) {
        const Eigen::Vector3d t = traction(wallStress(theta), true, theta);
        const Eigen::Vector3d expected = -kP * Eigen::Vector3d(std::cos(theta), std::sin(theta), 0);
        EXPECT_LT((t - expected).norm(), 1e-9 * kP) << theta;
    }
}

// The paper's rule gives -p n where the wall's normal is a coordinate axis, but at 45 degrees
// the kept shear sigma^_xy = -p adds -p along n: the rock feels twice the gas pressure there.
TEST(InterfaceStress, PaperTractionDependsOnTheWallDirection) {
    const Eigen::Vector3d t0 = traction(wallStress(0), false, 0);
    EXPECT_LT((t0 - Eigen::Vector3d(-kP, 0, 0)).norm(), 1e-9 * kP);
    const double q = M_PI / 4;
    const Eigen::Vector3d n(std::cos(q), std::sin(q), 0);
    const Eigen::Vector3d t45 = traction(wallStress(q), false, q);
    EXPECT_NEAR(t45.dot(n), -2 * kP, 1e-9 * kP);
    EXPECT_NEAR((t45 - t45.dot(n) * n).norm(), 0, 1e-9 * kP);
}

// Rotating the rock's stress and then taking sigma~ is the same as rotating sigma~ for the
// mirrored rule (it is frame-independent) and not for the paper's.
TEST(InterfaceStress, OnlyTheMirroredRuleIsIndependentOfTheAxes) {
    Mat3 s;
    s << -3e8, 4e7, 0, 4e7, 1e8, 0, 0, 0, -5e7;
    const Mat3 R = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    for (bool mirrored : {true, false}) {
        const Mat3 rotatedAfter = R * interfaceStress(s, kP, mirrored) * R.transpose();
        const Mat3 rotatedBefore = interfaceStress(R * s * R.transpose(), kP, mirrored);
        const double diff = (rotatedAfter - rotatedBefore).norm() / kP;
        if (mirrored)
            EXPECT_LT(diff, 1e-12);
        else
            EXPECT_GT(diff, 0.5);
    }
}
