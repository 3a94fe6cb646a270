// Tests of the cubic B-spline kernel (sph/Kernel.hpp, Eq. 18; physics.md section 1).
// Normalisation is checked numerically in every dimension, by radial quadrature and by Cartesian
// lattice sums around a shifted, non-symmetric centre; the derivative against finite differences
// of the value and against the first-moment identity  int x_i dW/dx_j dV = -delta_ij.
#include "sph/Kernel.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>

using namespace blastsph;

namespace {

constexpr double kPi = std::numbers::pi;

// 5-point Gauss-Legendre on [a, b], composite over n sub-intervals (exact for the piecewise
// polynomials of the kernel when the break points s = 1, 2 are sub-interval ends).
template <class F>
double gauss(F&& f, double a, double b, int n) {
    static constexpr std::array<double, 5> x = {0.0, -0.5384693101056831, 0.5384693101056831,
                                                -0.9061798459386640, 0.9061798459386640};
    static constexpr std::array<double, 5> w = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                                                0.2369268850561891, 0.2369268850561891};
    double sum = 0;
    const double dx = (b - a) / n;
    for (int i = 0; i < n; ++i) {
        const double c = a + (i + 0.5) * dx;
        for (int k = 0; k < 5; ++k) sum += w[k] * f(c + 0.5 * dx * x[k]);
    }
    return sum * 0.5 * dx;
}

// Radial integral of W over D-space: 1D 2 int W dr, 2D 2 pi int W r dr, 3D 4 pi int W r^2 dr.
// Split at r = h and r = 2h (the kernel's break points) and integrate a little past the support.
template <int D>
double radialIntegral(double h) {
    auto f = [h](double r) {
        const double w = CubicSpline<D>::value(r, h);
        if constexpr (D == 1) return 2.0 * w;
        else if constexpr (D == 2) return 2.0 * kPi * r * w;
        else return 4.0 * kPi * r * r * w;
    };
    return gauss(f, 0.0, h, 64) + gauss(f, h, 2.0 * h, 64) + gauss(f, 2.0 * h, 2.5 * h, 8);
}

// Cartesian lattice sum (midpoint rule on a fine grid) around the centre c, lattice spacing dx:
// sum over i of f(x_i - c) dx^D with x_i = (i + 1/2) dx covering the support.
template <int D, class F>
void latticeSum(double h, const std::array<double, 3>& c, double dx, F&& f) {
    const int n = static_cast<int>(std::ceil((2.0 * h + 2.0 * std::abs(c[0]) + 2.0 * dx) / dx));
    const int nz = D >= 3 ? n : 0, ny = D >= 2 ? n : 0;
    for (int k = -nz; k <= nz; ++k)
        for (int j = -ny; j <= ny; ++j)
            for (int i = -n; i <= n; ++i) {
                std::array<double, 3> r = {(i + 0.5) * dx - c[0], (j + 0.5) * dx - c[1], (k + 0.5) * dx - c[2]};
                if (D < 3) r[2] = 0;
                if (D < 2) r[1] = 0;
                f(r);
            }
}

template <int D>
double latticeIntegral(double h, const std::array<double, 3>& c, double dx) {
    double sum = 0;
    latticeSum<D>(h, c, dx, [&](const std::array<double, 3>& r) {
        sum += CubicSpline<D>::value(std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]), h);
    });
    return sum * std::pow(dx, D);
}

// Integral of grad W (a D-vector) and of the first moment M_ij = int r_i (grad W)_j.
template <int D>
void latticeGradient(double h, const std::array<double, 3>& c, double dx, std::array<double, 3>& g,
                     std::array<std::array<double, 3>, 3>& m) {
    g = {0, 0, 0};
    m = {};
    latticeSum<D>(h, c, dx, [&](const std::array<double, 3>& r) {
        const double rr = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
        if (rr == 0) return;  // grad W(0) = 0
        const double dw = CubicSpline<D>::derivative(rr, h) / rr;
        for (int a = 0; a < D; ++a) {
            g[a] += r[a] * dw;
            for (int b = 0; b < D; ++b) m[a][b] += r[a] * r[b] * dw;
        }
    });
    const double vol = std::pow(dx, D);
    for (int a = 0; a < 3; ++a) {
        g[a] *= vol;
        for (int b = 0; b < 3; ++b) m[a][b] *= vol;
    }
}

// A shifted, non-symmetric centre: the lattice is not symmetric about it in any direction.
const std::array<double, 3> kCentre = {0.1234567, -0.0712345, 0.0377777};

}  // namespace

// ---------------------------------------------------------------------------------------------
// Normalisation

TEST(Kernel, RadialIntegralIsOne1D) {
    for (double h : {1.0, 0.37, 2.5e-5}) EXPECT_NEAR(radialIntegral<1>(h), 1.0, 1e-6) << "h = " << h;
}

TEST(Kernel, RadialIntegralIsOne2D) {
    for (double h : {1.0, 0.37, 2.5e-5}) EXPECT_NEAR(radialIntegral<2>(h), 1.0, 1e-6) << "h = " << h;
}

TEST(Kernel, RadialIntegralIsOne3D) {
    for (double h : {1.0, 0.37, 2.5e-5}) EXPECT_NEAR(radialIntegral<3>(h), 1.0, 1e-6) << "h = " << h;
}

TEST(Kernel, LatticeIntegralIsOne1D) {
    const double h = 0.8;
    EXPECT_NEAR(latticeIntegral<1>(h, kCentre, h / 200.0), 1.0, 1e-6);
}

TEST(Kernel, LatticeIntegralIsOne2D) {
    const double h = 0.8;
    EXPECT_NEAR(latticeIntegral<2>(h, kCentre, h / 100.0), 1.0, 1e-6);
}

TEST(Kernel, LatticeIntegralIsOne3D) {
    const double h = 0.8;
    EXPECT_NEAR(latticeIntegral<3>(h, kCentre, h / 40.0), 1.0, 1e-6);
}

// physics.md section 1: the 3D normalisation is 3/(2 pi h^3); the paper's 1/(2 pi h^3) is a typo.
TEST(Kernel, Normalisation3DIsThreeOverTwoPi) {
    const double h = 0.6;
    // W(0) = G_3 * 2/3 = 1/(pi h^3) with G_3 = 3/(2 pi h^3); the typo would give 1/(3 pi h^3).
    EXPECT_NEAR(CubicSpline<3>::value(0.0, h), 1.0 / (kPi * h * h * h), 1e-12 / (h * h * h));
    EXPECT_NEAR(CubicSpline<3>::norm(), 3.0 / (2.0 * kPi), 1e-15);
    // (With the paper's constant the integral would be 1/3: the integral tests above rule it out.)
}

TEST(Kernel, CentralValuesMatchEq18) {
    const double h = 0.5;
    EXPECT_NEAR(CubicSpline<1>::value(0.0, h), (1.0 / h) * 2.0 / 3.0, 1e-12);
    EXPECT_NEAR(CubicSpline<2>::value(0.0, h), 15.0 / (7.0 * kPi * h * h) * 2.0 / 3.0, 1e-12);
    // s = 1.5: (2 - s)^3 / 6 = 1/48
    EXPECT_NEAR(CubicSpline<1>::value(1.5 * h, h), (1.0 / h) / 48.0, 1e-12);
    // s = 0.5: 2/3 - 1/4 + 1/16 = 23/48
    EXPECT_NEAR(CubicSpline<2>::value(0.5 * h, h), 15.0 / (7.0 * kPi * h * h) * 23.0 / 48.0, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Gradient

template <int D>
void checkGradientIntegrals(double h, double dx) {
    std::array<double, 3> g;
    std::array<std::array<double, 3>, 3> m;
    latticeGradient<D>(h, kCentre, dx, g, m);
    // int grad W dV = 0 (scaled by h: |grad W| ~ 1/h^(D+1), its integral of modulus ~ 1/h).
    for (int a = 0; a < D; ++a) EXPECT_NEAR(g[a] * h, 0.0, 1e-6) << "D = " << D << ", component " << a;
    // int r_i (grad W)_j dV = -delta_ij int W dV = -delta_ij (integration by parts).
    for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b)
            EXPECT_NEAR(m[a][b], a == b ? -1.0 : 0.0, 1e-6) << "D = " << D << ", M(" << a << "," << b << ")";
}

TEST(Kernel, GradientIntegralVanishes1D) { checkGradientIntegrals<1>(0.8, 0.8 / 400.0); }
TEST(Kernel, GradientIntegralVanishes2D) { checkGradientIntegrals<2>(0.8, 0.8 / 100.0); }
TEST(Kernel, GradientIntegralVanishes3D) { checkGradientIntegrals<3>(0.8, 0.8 / 40.0); }

// The lattice sum must be able to see a non-zero gradient integral: the same sum of the gradient
// of a kernel shifted off the centre only on one side (a broken, non-radial kernel) is not zero.
TEST(Kernel, GradientLatticeSumDetectsAsymmetry) {
    const double h = 0.8, dx = h / 100.0;
    double gx = 0;
    latticeSum<2>(h, kCentre, dx, [&](const std::array<double, 3>& r) {
        const double rr = std::sqrt(r[0] * r[0] + r[1] * r[1]);
        if (rr == 0 || r[0] < 0) return;  // half-space only
        gx += r[0] / rr * CubicSpline<2>::derivative(rr, h);
    });
    EXPECT_GT(std::abs(gx * dx * dx * h), 1e-2);
}

template <int D>
void checkDerivativeFiniteDifference() {
    for (double h : {1.0, 0.3, 4e-5}) {
        const double scale = CubicSpline<D>::norm() / (CubicSpline<D>::hPow(h) * h);  // |dW/dr| ~ scale
        for (int i = 1; i < 200; ++i) {
            const double s = 0.01 * i + 0.003;  // avoid landing exactly on s = 1
            const double r = s * h, d = 1e-6 * h;
            const double fd = (CubicSpline<D>::value(r + d, h) - CubicSpline<D>::value(r - d, h)) / (2 * d);
            EXPECT_NEAR(CubicSpline<D>::derivative(r, h), fd, 1e-7 * scale) << "D = " << D << " s = " << s << " h = " << h;
        }
    }
}

TEST(Kernel, DerivativeMatchesFiniteDifference1D) { checkDerivativeFiniteDifference<1>(); }
TEST(Kernel, DerivativeMatchesFiniteDifference2D) { checkDerivativeFiniteDifference<2>(); }
TEST(Kernel, DerivativeMatchesFiniteDifference3D) { checkDerivativeFiniteDifference<3>(); }

TEST(Kernel, DerivativeAtOriginIsZeroAndNegativeInside) {
    const double h = 0.7;
    EXPECT_EQ(CubicSpline<3>::derivative(0.0, h), 0.0);
    for (int i = 1; i < 200; ++i) EXPECT_LT(CubicSpline<2>::derivative(0.01 * i * h, h), 0.0) << "s = " << 0.01 * i;
}

// ---------------------------------------------------------------------------------------------
// Continuity and support

template <int D>
void checkContinuity() {
    const double h = 0.45;
    const double scaleW = CubicSpline<D>::norm() / CubicSpline<D>::hPow(h);
    const double scaleD = scaleW / h;
    const double eps = 1e-10;
    // s = 1: both branches give W = 1/6, dW/ds = -1/2.
    const double wl = CubicSpline<D>::value(h * (1 - eps), h), wr = CubicSpline<D>::value(h * (1 + eps), h);
    EXPECT_NEAR(wl, wr, 1e-8 * scaleW);
    EXPECT_NEAR(CubicSpline<D>::value(h, h), scaleW / 6.0, 1e-12 * scaleW);
    const double dl = CubicSpline<D>::derivative(h * (1 - eps), h), dr = CubicSpline<D>::derivative(h * (1 + eps), h);
    EXPECT_NEAR(dl, dr, 1e-8 * scaleD);
    EXPECT_NEAR(CubicSpline<D>::derivative(h, h), -0.5 * scaleD, 1e-12 * scaleD);
    // s = 2: W and dW/dr go to zero from below.
    EXPECT_NEAR(CubicSpline<D>::value(2 * h * (1 - eps), h), 0.0, 1e-8 * scaleW);
    EXPECT_NEAR(CubicSpline<D>::derivative(2 * h * (1 - eps), h), 0.0, 1e-8 * scaleD);
    EXPECT_GT(CubicSpline<D>::value(2 * h * (1 - 1e-3), h), 0.0);
}

TEST(Kernel, ContinuousAtBreakPoints1D) { checkContinuity<1>(); }
TEST(Kernel, ContinuousAtBreakPoints2D) { checkContinuity<2>(); }
TEST(Kernel, ContinuousAtBreakPoints3D) { checkContinuity<3>(); }

template <int D>
void checkSupport() {
    for (double h : {1.0, 0.2, 3e-5}) {
        EXPECT_EQ(CubicSpline<D>::value(2.0 * h, h), 0.0);
        EXPECT_EQ(CubicSpline<D>::derivative(2.0 * h, h), 0.0);
        for (double s : {2.0000001, 2.1, 3.0, 10.0, 1e6}) {
            EXPECT_EQ(CubicSpline<D>::value(s * h, h), 0.0) << "s = " << s;
            EXPECT_EQ(CubicSpline<D>::derivative(s * h, h), 0.0) << "s = " << s;
        }
        for (int i = 0; i < 200; ++i) EXPECT_GT(CubicSpline<D>::value(0.01 * i * h, h), 0.0);
    }
    EXPECT_EQ(CubicSpline<D>::support, 2.0);
}

TEST(Kernel, ZeroBeyondSupport1D) { checkSupport<1>(); }
TEST(Kernel, ZeroBeyondSupport2D) { checkSupport<2>(); }
TEST(Kernel, ZeroBeyondSupport3D) { checkSupport<3>(); }

// The branch-free form used by the pair loops, valueAndDerivativeInv, must give the piecewise
// Eq. 18 and its derivative at every s, including beyond the support (0) and at s = 1 and 2.
template <int D>
void checkBranchFreeForm() {
    for (double h : {1.0, 0.3, 4e-5}) {
        const double wScale = CubicSpline<D>::norm() / CubicSpline<D>::hPow(h);
        for (int i = 0; i <= 250; ++i) {
            const double r = 0.01 * i * h;
            double W, dW;
            CubicSpline<D>::valueAndDerivativeInv(r, 1.0 / h, W, dW);
            EXPECT_NEAR(W, CubicSpline<D>::value(r, h), 1e-14 * wScale) << "D = " << D << " s = " << 0.01 * i;
            EXPECT_NEAR(dW, CubicSpline<D>::derivative(r, h), 1e-14 * wScale / h) << "D = " << D << " s = " << 0.01 * i;
        }
    }
}

TEST(Kernel, BranchFreeFormMatchesEq18In1D) { checkBranchFreeForm<1>(); }
TEST(Kernel, BranchFreeFormMatchesEq18In2D) { checkBranchFreeForm<2>(); }
TEST(Kernel, BranchFreeFormMatchesEq18In3D) { checkBranchFreeForm<3>(); }
