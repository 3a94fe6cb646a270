// Tests of the artificial stress of Gray, Monaghan & Swift (2001) (physics.md section 5; the R
// terms of the paper's Eq. 28). Tension positive; sigma in Pa, rho in kg/m^3.
#include <gtest/gtest.h>

#include <random>

#include <Eigen/Geometry>

#include "physics/ArtificialStress.hpp"

using namespace blastsph;

namespace {

Mat3 rotation(std::mt19937_64& g) {
    std::normal_distribution<double> n(0.0, 1.0);
    const Vec3 axis(n(g), n(g), n(g));
    return Eigen::AngleAxisd(3.0 * n(g), axis.normalized()).toRotationMatrix();
}

constexpr double kRho = 2261.0;

}  // namespace

TEST(ArtificialStress, ZeroForCompressiveStress) {
    std::mt19937_64 g(1);
    for (int it = 0; it < 100; ++it) {
        const Mat3 Q = rotation(g);
        const Mat3 s = Q * Vec3(-1e6, -3e8, -2e7).asDiagonal() * Q.transpose();
        EXPECT_EQ(artificialStress(s, kRho), Mat3::Zero());
    }
    EXPECT_EQ(artificialStress(-5e9 * Mat3::Identity(), kRho), Mat3::Zero());
    EXPECT_EQ(artificialStress(Mat3::Zero(), kRho), Mat3::Zero());
}

TEST(ArtificialStress, UniaxialTension) {
    Mat3 s = Mat3::Zero();
    s(0, 0) = 4e6;
    s(1, 1) = -2e6;  // compressive component ignored
    const Mat3 R = artificialStress(s, kRho);
    Mat3 expected = Mat3::Zero();
    expected(0, 0) = -0.3 * 4e6 / (kRho * kRho);
    EXPECT_LT((R - expected).norm(), 1e-14 * std::abs(expected(0, 0)));
    EXPECT_LT(R(0, 0), 0.0);  // opposes the tension
    // linear in eps, 1/rho^2
    EXPECT_NEAR(artificialStress(s, kRho, 0.6)(0, 0), 2.0 * R(0, 0), 1e-14 * std::abs(R(0, 0)));
    EXPECT_NEAR(artificialStress(s, 2.0 * kRho)(0, 0), 0.25 * R(0, 0), 1e-14 * std::abs(R(0, 0)));
}

TEST(ArtificialStress, PrincipalFrameAndSign) {
    std::mt19937_64 g(2);
    for (int it = 0; it < 200; ++it) {
        const Mat3 Q = rotation(g);
        const Vec3 d(5e6, -1e7, 2e6);
        const Mat3 s = Q * d.asDiagonal() * Q.transpose();
        const Mat3 R = artificialStress(s, kRho);
        const double f = -0.3 / (kRho * kRho);
        const Mat3 expected = Q * Vec3(f * 5e6, 0.0, f * 2e6).asDiagonal() * Q.transpose();
        EXPECT_LT((R - expected).norm(), 1e-13 * expected.norm());
        // negative semidefinite: R . n <= 0 along every direction
        Eigen::SelfAdjointEigenSolver<Mat3> es(R);
        EXPECT_LE(es.eigenvalues().maxCoeff(), 1e-13 * expected.norm());
        // the compressive direction carries nothing
        EXPECT_LT((R * Q.col(1)).norm(), 1e-13 * expected.norm());
    }
}

TEST(ArtificialStress, RotationInvariance) {
    std::mt19937_64 g(3);
    std::normal_distribution<double> n(0.0, 1e7);
    for (int it = 0; it < 500; ++it) {
        Mat3 a;
        for (int k = 0; k < 9; ++k) a.data()[k] = n(g);
        const Mat3 s = 0.5 * (a + a.transpose());
        const Mat3 Q = rotation(g);
        const Mat3 lhs = artificialStress(Q * s * Q.transpose(), kRho);
        const Mat3 rhs = Q * artificialStress(s, kRho) * Q.transpose();
        const double scale = 0.3 * s.norm() / (kRho * kRho);
        EXPECT_LT((lhs - rhs).norm(), 1e-13 * scale);
        EXPECT_LT((lhs - lhs.transpose()).norm(), 1e-14 * scale);
    }
}

TEST(ArtificialStress, PairFactor) {
    EXPECT_DOUBLE_EQ(artificialStressFactor(1.3, 1.3), 1.0);
    EXPECT_DOUBLE_EQ(artificialStressFactor(0.5, 1.0), 0.0625);
    EXPECT_DOUBLE_EQ(artificialStressFactor(0.5, 1.0, 2), 0.25);
    EXPECT_EQ(artificialStressFactor(0.5, 0.0), 0.0) << "a kernel that no longer reaches the spacing: no factor, not inf";
    EXPECT_DOUBLE_EQ(artificialStressFactor(2.0, 1.0, 3), 8.0);
    EXPECT_DOUBLE_EQ(artificialStressFactor(0.0, 1.0), 0.0);
    EXPECT_DOUBLE_EQ(artificialStressFactor(0.3, 0.7, 0), 1.0);
}
