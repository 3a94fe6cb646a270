// Tests of the fragment size distribution (analysis/SizeDistribution.hpp): passing curve and
// percentiles on hand-made and known distributions, and Rosin-Rammler / Swebrec fits recovering
// the parameters of synthetic samples (deterministic RNG) whose mass-passing curve is the fitted
// formula: equal masses drawn from the distribution, or masses ~ size^3 drawn from the matching
// number distribution.
#include "analysis/SizeDistribution.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "analysis/Fragments.hpp"

using namespace blastsph;

namespace {

constexpr double kLn2 = std::numbers::ln2;

/// Uniform in (0, 1) from the raw mt19937_64 output (portable, unlike std distributions).
struct Uniform {
    std::mt19937_64 rng;
    explicit Uniform(std::uint64_t seed) : rng(seed) {}
    double operator()() { return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53; }
    double normal() {  // Box-Muller
        const double u1 = (*this)(), u2 = (*this)();
        return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
    }
    /// Gamma(a, 1), Marsaglia & Tsang (2000), with the a < 1 boost G(a) = G(a + 1) U^(1/a).
    double gamma(double a) {
        if (a < 1.0) return gamma(a + 1.0) * std::pow((*this)(), 1.0 / a);
        const double d = a - 1.0 / 3.0, c = 1.0 / std::sqrt(9.0 * d);
        for (;;) {
            const double z = normal(), v = std::pow(1.0 + c * z, 3);
            if (v <= 0.0) continue;
            if (std::log((*this)()) < 0.5 * z * z + d - d * v + d * std::log(v)) return d * v;
        }
    }
};

double rrInverse(double P, double x50, double n) { return x50 * std::pow(-std::log1p(-P) / kLn2, 1.0 / n); }

double swebrecInverse(double P, double x50, double xmax, double b) {
    const double q = std::pow((1.0 - P) / P, 1.0 / b);
    return xmax * std::exp(-q * std::log(xmax / x50));
}

void expectRelative(double got, double want, double tol, const char* what) {
    EXPECT_NEAR(got, want, tol * std::abs(want)) << what;
}

}  // namespace

TEST(SizeDistribution, PassingCurveAndPercentilesByHand) {
    // Sizes out of order and with a tie; passing is by mass.
    const SizeDistribution d = sizeDistribution({3.0, 1.0, 2.0, 2.0}, {2.0, 1.0, 0.5, 0.5});
    EXPECT_EQ(d.fragments, 4);
    EXPECT_DOUBLE_EQ(d.totalMass, 4.0);
    ASSERT_EQ(d.size, (std::vector<double>{1.0, 2.0, 3.0}));
    EXPECT_EQ(d.mass, (std::vector<double>{1.0, 1.0, 2.0}));
    EXPECT_EQ(d.passing, (std::vector<double>{0.25, 0.5, 1.0}));
    EXPECT_EQ(d.passingMid, (std::vector<double>{0.125, 0.375, 0.75}));
    EXPECT_NEAR(d.x20, 1.0 + (0.2 - 0.125) / 0.25, 1e-14);
    EXPECT_NEAR(d.x50, 2.0 + (0.5 - 0.375) / 0.375, 1e-14);
    EXPECT_DOUBLE_EQ(d.x80, 3.0);  // beyond the last mid-step point: the largest size
    EXPECT_DOUBLE_EQ(passingSize(d, 0.05), 1.0);
    EXPECT_TRUE(d.rosinRammler.ok);  // 3 points, 2 parameters
    EXPECT_FALSE(d.swebrec.ok);      // needs 4 points
    EXPECT_TRUE(std::isnan(d.swebrec.x50));
}

TEST(SizeDistribution, EmptyAndInvalidInput) {
    const SizeDistribution e = sizeDistribution({}, {});
    EXPECT_TRUE(e.size.empty());
    EXPECT_TRUE(std::isnan(e.x50));
    EXPECT_FALSE(e.rosinRammler.ok);
    EXPECT_FALSE(e.swebrec.ok);
    const SizeDistribution one = sizeDistribution({0.1, 0.1}, {1.0, 2.0});
    EXPECT_DOUBLE_EQ(one.x20, 0.1);
    EXPECT_DOUBLE_EQ(one.x80, 0.1);
    EXPECT_FALSE(one.rosinRammler.ok);
    EXPECT_THROW(sizeDistribution({1.0, 2.0}, {1.0}), std::invalid_argument);
    EXPECT_THROW(sizeDistribution({1.0, -2.0}, {1.0, 1.0}), std::invalid_argument);
    EXPECT_THROW(sizeDistribution({1.0, 2.0}, {1.0, 0.0}), std::invalid_argument);
    EXPECT_THROW(sizeDistribution({1.0, 2.0}, {1.0, std::numeric_limits<double>::quiet_NaN()}),
                 std::invalid_argument);
}

TEST(SizeDistribution, PercentilesOfAKnownDistribution) {
    // Equal masses at the quantiles (i + 1/2)/K of Rosin-Rammler: the mid-step curve is exact.
    const double x50 = 0.12, n = 1.7;
    const int K = 2000;
    std::vector<double> x, m(K, 1.0);
    for (int i = 0; i < K; ++i) x.push_back(rrInverse((i + 0.5) / K, x50, n));
    const SizeDistribution d = sizeDistribution(x, m);
    expectRelative(d.x20, rrInverse(0.2, x50, n), 1e-4, "x20");
    expectRelative(d.x50, x50, 1e-4, "x50");
    expectRelative(d.x80, rrInverse(0.8, x50, n), 1e-4, "x80");
    expectRelative(passingSize(d, 0.95), rrInverse(0.95, x50, n), 1e-3, "x95");
    // Noise-free points: the fit is exact.
    ASSERT_TRUE(d.rosinRammler.ok);
    expectRelative(d.rosinRammler.x50, x50, 1e-6, "RR x50");
    expectRelative(d.rosinRammler.n, n, 1e-6, "RR n");
    EXPECT_GT(d.rosinRammler.r2, 1.0 - 1e-10);
    EXPECT_LT(d.rosinRammler.rms, 1e-7);
    // Swebrec is a different shape: a worse fit.
    ASSERT_TRUE(d.swebrec.ok);
    EXPECT_GT(d.swebrec.rms, d.rosinRammler.rms);
}

TEST(SizeDistribution, SwebrecExactCurveIsRecovered) {
    const double x50 = 0.08, xmax = 0.5, b = 1.8;
    std::vector<double> x, P;
    for (int i = 0; i < 400; ++i) {
        const double p = (i + 0.5) / 400.0;
        x.push_back(swebrecInverse(p, x50, xmax, b));
        P.push_back(p);
    }
    const SwebrecFit f = fitSwebrec(x, P);
    ASSERT_TRUE(f.ok);
    EXPECT_TRUE(f.bounded);
    expectRelative(f.x50, x50, 1e-6, "x50");
    expectRelative(f.xmax, xmax, 1e-5, "xmax");
    expectRelative(f.b, b, 1e-5, "b");
    EXPECT_GT(f.r2, 1.0 - 1e-10);
    EXPECT_NEAR(swebrecPassing(x50, x50, xmax, b), 0.5, 1e-15);
    EXPECT_EQ(swebrecPassing(xmax, x50, xmax, b), 1.0);
    EXPECT_NEAR(rosinRammlerPassing(x50, x50, 2.0), 0.5, 1e-15);
}

// A log-logistic curve, P = 1 / (1 + (x50 / x)^c), has no largest size: the Swebrec fit's xmax
// runs away (to about 1e63 m, with b about 200) and the fit is flagged unbounded, which the
// summary reports as "no bounded fit" instead of quoting a meaningless xmax.
TEST(SizeDistribution, SwebrecOfACurveWithoutAMaximumIsUnbounded) {
    const double x50 = 0.05, c = 1.5;
    std::vector<double> x, P;
    for (int i = 0; i < 400; ++i) {
        const double p = (i + 0.5) / 400.0;
        x.push_back(x50 * std::pow(p / (1 - p), 1.0 / c));
        P.push_back(p);
    }
    const SwebrecFit f = fitSwebrec(x, P);
    ASSERT_TRUE(f.ok);
    EXPECT_GT(f.xmax, 10.0 * x.back());
    EXPECT_FALSE(f.bounded);
}

TEST(SizeDistribution, RosinRammlerRandomSampleEqualMasses) {
    const double x50 = 0.25, n = 1.3;
    Uniform u(2024);
    const int K = 40000;
    std::vector<double> x, m(K, 3.5);
    for (int i = 0; i < K; ++i) x.push_back(rrInverse(u(), x50, n));
    const SizeDistribution d = sizeDistribution(x, m);
    ASSERT_TRUE(d.rosinRammler.ok);
    expectRelative(d.rosinRammler.x50, x50, 0.02, "RR x50");
    expectRelative(d.rosinRammler.n, n, 0.02, "RR n");
    EXPECT_GT(d.rosinRammler.r2, 0.999);
    EXPECT_LT(d.rosinRammler.rms, 0.01);
    expectRelative(d.x50, x50, 0.02, "x50");
    expectRelative(d.x80, rrInverse(0.8, x50, n), 0.02, "x80");
}

TEST(SizeDistribution, SwebrecRandomSampleEqualMasses) {
    const double x50 = 0.2, xmax = 1.0, b = 2.2;
    Uniform u(77);
    const int K = 40000;
    std::vector<double> x, m(K, 1.0);
    for (int i = 0; i < K; ++i) x.push_back(swebrecInverse(u(), x50, xmax, b));
    const SizeDistribution d = sizeDistribution(x, m);
    ASSERT_TRUE(d.swebrec.ok);
    expectRelative(d.swebrec.x50, x50, 0.02, "Swebrec x50");
    expectRelative(d.swebrec.xmax, xmax, 0.02, "Swebrec xmax");
    expectRelative(d.swebrec.b, b, 0.02, "Swebrec b");
    EXPECT_GT(d.swebrec.r2, 0.999);
    EXPECT_LT(d.swebrec.rms, d.rosinRammler.rms);
    expectRelative(d.x20, swebrecInverse(0.2, x50, xmax, b), 0.02, "x20");
}

TEST(SizeDistribution, RosinRammlerByMassWithMassProportionalToVolume) {
    // 3D fragments: mass ~ x^3. If the mass-passing curve is Rosin-Rammler (x50, n), the number
    // density is ~ x^-3 dP/dx, i.e. t = ln2 (x/x50)^n is Gamma((n - 3)/n)-distributed (n > 3).
    // Most fragments are small; the mass sits in the large ones.
    const double x50 = 0.3, n = 4.0;
    Uniform u(5);
    const int K = 100000;
    std::vector<double> x, m;
    for (int i = 0; i < K; ++i) {
        const double t = u.gamma((n - 3.0) / n);
        x.push_back(x50 * std::pow(t / kLn2, 1.0 / n));
        m.push_back(2700.0 * std::pow(x.back(), 3));
    }
    const SizeDistribution d = sizeDistribution(x, m);
    // By number the median is far below x50 (the curve is by mass).
    std::vector<double> sorted = x;
    std::nth_element(sorted.begin(), sorted.begin() + K / 2, sorted.end());
    EXPECT_LT(sorted[K / 2], 0.5 * x50);
    ASSERT_TRUE(d.rosinRammler.ok);
    expectRelative(d.rosinRammler.x50, x50, 0.02, "RR x50");
    expectRelative(d.rosinRammler.n, n, 0.02, "RR n");
    expectRelative(d.x50, x50, 0.02, "x50");
    EXPECT_GT(d.rosinRammler.r2, 0.999);
}

TEST(SizeDistribution, FromFragmentReportAndOutputs) {
    FragmentReport R;
    R.dim = 2;
    for (int i = 0; i < 50; ++i) {
        Fragment f;
        f.id = i;
        f.diameter = rrInverse((i + 0.5) / 50.0, 0.05, 2.0);
        f.mass = 10.0;
        R.fragments.push_back(f);
    }
    const SizeDistribution d = sizeDistribution(R);
    EXPECT_EQ(d.fragments, 50);
    EXPECT_DOUBLE_EQ(d.totalMass, 500.0);
    expectRelative(d.rosinRammler.x50, 0.05, 1e-5, "RR x50");
    const std::string json = sizeDistributionJson(d).str();
    for (const char* key : {"\"x50\"", "\"x80\"", "\"rosin_rammler\"", "\"swebrec\"", "\"r2\"", "\"xmax\""})
        EXPECT_NE(json.find(key), std::string::npos) << key << " in " << json;
    const std::string csv = passingCurveCsv(d);
    EXPECT_EQ(csv.rfind("size,mass,passing,passing_mid,rosin_rammler,swebrec\n", 0), 0u);
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 51);
}

namespace {

/// Sum of squared residuals of the passing fraction (the fits' objective), from our own formulas.
template <class Curve>
double squaredResiduals(const SizeDistribution& d, Curve&& P) {
    double s = 0;
    for (std::size_t i = 0; i < d.size.size(); ++i) s += std::pow(P(d.size[i]) - d.passingMid[i], 2);
    return s;
}

}  // namespace

// Sizes bunched round one value (ten within 0.5%, one a third below, two half again above, as
// the last states of a small rock blast give): the least-squares Rosin-Rammler curve is a steep
// one (n = 499, residual 0.022). A single start from the regression stopped at n = 4.1 with a
// residual of 0.49. The fit must be no worse than the best point of a fine grid over (x50, n)
// (0.090: the minimum is a narrow valley between the bunched sizes).
TEST(SizeDistribution, RosinRammlerFitIsTheLeastSquaresMinimumOnBunchedSizes) {
    const double x0 = 1.125e-3;
    std::vector<double> x{x0 / 1.5, 1.5 * x0, 1.515 * x0}, m;
    for (int k = 0; k < 10; ++k) x.push_back(x0 * (1 + 5e-4 * k));
    m.assign(x.size(), 1.0);
    const SizeDistribution d = sizeDistribution(x, m);
    ASSERT_TRUE(d.rosinRammler.ok);
    const auto rr = [](double x50, double n) {
        return [=](double s) { return 1.0 - std::exp(-std::numbers::ln2 * std::pow(s / x50, n)); };
    };
    const double fitted = squaredResiduals(d, rr(d.rosinRammler.x50, d.rosinRammler.n));
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= 400; ++i)
        for (int j = 0; j <= 400; ++j) {
            const double x50 = x0 / 1.5 * std::pow(2.25, i / 400.0), n = 0.1 * std::pow(1e5, j / 400.0);
            best = std::min(best, squaredResiduals(d, rr(x50, n)));
        }
    EXPECT_LE(fitted, best * (1 + 1e-6)) << "x50 " << d.rosinRammler.x50 << " n " << d.rosinRammler.n;
}

// The Swebrec x_max is the largest size there is: never below the largest fragment. A sample of
// a Swebrec curve with one fragment far beyond its x_max: the fit keeps x_max at or above it and
// is no worse than the best point of a grid over that domain.
TEST(SizeDistribution, SwebrecMaximumIsNotBelowTheLargestFragment) {
    const double x50 = 0.2, xmax = 1.0, b = 2.2;
    Uniform u(11);
    std::vector<double> x, m;
    for (int i = 0; i < 120; ++i) x.push_back(swebrecInverse(u(), x50, xmax, b));
    x.push_back(1.5);
    m.assign(x.size(), 1.0);
    const SizeDistribution d = sizeDistribution(x, m);
    ASSERT_TRUE(d.swebrec.ok);
    EXPECT_GE(d.swebrec.xmax, 1.5);
    const auto sw = [](double x50, double xmax, double b) {
        return [=](double s) { return s >= xmax ? 1.0 : 1.0 / (1.0 + std::pow(std::log(xmax / s) / std::log(xmax / x50), b)); };
    };
    const double fitted = squaredResiduals(d, sw(d.swebrec.x50, d.swebrec.xmax, d.swebrec.b));
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= 60; ++i)
        for (int j = 0; j <= 60; ++j)
            for (int k = 0; k <= 60; ++k) {
                const double g50 = 0.05 * std::pow(20.0, i / 60.0), gmax = 1.5 * std::pow(10.0, j / 60.0), gb = 0.3 * std::pow(30.0, k / 60.0);
                if (g50 < gmax) best = std::min(best, squaredResiduals(d, sw(g50, gmax, gb)));
            }
    EXPECT_LE(fitted, best * (1 + 1e-6)) << "x50 " << d.swebrec.x50 << " xmax " << d.swebrec.xmax << " b " << d.swebrec.b;
}
