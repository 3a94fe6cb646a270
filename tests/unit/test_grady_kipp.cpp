// Tests of the Grady-Kipp / Benz-Asphaug tensile damage model (Grady & Kipp 1980; Melosh et al.
// 1992; Benz & Asphaug 1995; physics.md section 4 "tensile damage", "Weibull defaults").
// Units: k m^-3, volumes m^3, stresses Pa, speeds m/s, lengths m, times s.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Geometry>

#include "material/GradyKipp.hpp"

using namespace blastsph;

namespace {
// The paper's rock (section 4.3) and the Weibull defaults.
constexpr double kE = 17.83e9, kSigmaT = 5e6, kM = 9.0, kVref = 5e-5;
}  // namespace

TEST(GradyKipp, WeibullCalibration) {
    const Weibull w = Weibull::fromStrength(kM, kSigmaT, kE, kVref);
    EXPECT_EQ(w.m, kM);
    EXPECT_NEAR(w.k * kVref * std::pow(kSigmaT / kE, kM), 1.0, 1e-12);
    // (17.83e9/5e6)^9/5e-5 = 3566^9/5e-5
    EXPECT_NEAR(w.k / (std::pow(3566.0, 9.0) / 5e-5), 1.0, 1e-12);
    // the weakest flaw of the reference volume activates at sigma_t/E
    EXPECT_NEAR(w.activationStrain(1, kVref), kSigmaT / kE, 1e-12 * kSigmaT / kE);
    // n(eps) = k eps^m: flaw j of volume V activates at eps with k V eps^m = j
    const double V = 1e-2;
    for (std::uint64_t j : {1ull, 7ull, 1000ull}) {
        const double eps = w.activationStrain(j, V);
        EXPECT_NEAR(w.k * V * std::pow(eps, kM), static_cast<double>(j), 1e-10 * j);
    }
    EXPECT_THROW(Weibull::fromStrength(0.0, kSigmaT, kE, kVref), std::invalid_argument);
    EXPECT_THROW(Weibull::fromStrength(kM, kSigmaT, kE, 0.0), std::invalid_argument);
}

TEST(GradyKipp, Mt19937_64IsTheStandardSequence) {
    // C++ standard [rand.predef]: the 10000th output of a default-constructed mt19937_64.
    std::mt19937_64 g;
    g.discard(9999);
    EXPECT_EQ(g(), 9981545732273789042ull);
}

TEST(GradyKipp, FlawAssignmentCoversEveryParticle) {
    const Weibull w = Weibull::fromStrength(kM, kSigmaT, kE, kVref);
    const std::size_t N = 2000;
    const double V = 0.01;  // m^3
    const FlawTable t = FlawTable::assign(N, V, w, 12345);
    ASSERT_EQ(t.numParticles(), N);
    std::size_t sum = 0;
    for (std::size_t i = 0; i < N; ++i) {
        EXPECT_GE(t.flawCount(i), 1) << i;
        sum += t.flawCount(i);
        const auto s = t.activationStrains(i);
        EXPECT_TRUE(std::is_sorted(s.begin(), s.end())) << i;
        EXPECT_EQ(t.minActivationStrain(i), s.front());
    }
    EXPECT_EQ(sum, t.totalFlaws());
    // the strains are exactly eps_j, j = 1..total, each used once
    std::vector<double> all = t.strains();
    std::sort(all.begin(), all.end());
    for (std::size_t j = 0; j < all.size(); ++j) ASSERT_EQ(all[j], w.activationStrain(j + 1, V));
    // the assignment stops as soon as every particle has a flaw: the last flaw is the only
    // one of its particle
    const double last = w.activationStrain(t.totalFlaws(), V);
    int owners = 0;
    for (std::size_t i = 0; i < N; ++i)
        if (t.activationStrains(i).back() == last) {
            ++owners;
            EXPECT_EQ(t.flawCount(i), 1);
        }
    EXPECT_EQ(owners, 1);
}

TEST(GradyKipp, TotalFlawsIsAboutNLogN) {
    // Coupon collector: E[total] = N H_N, sd ~ pi N/sqrt(6).
    const Weibull w{1e30, 9.0};
    const std::size_t N = 1000;
    double hN = 0.0;
    for (std::size_t i = 1; i <= N; ++i) hN += 1.0 / i;
    const int nSeeds = 40;
    double mean = 0.0;
    for (int s = 0; s < nSeeds; ++s) mean += FlawTable::assign(N, 1.0, w, 1000 + s).totalFlaws();
    mean /= nSeeds;
    const double sd = std::numbers::pi * N / std::sqrt(6.0);
    EXPECT_NEAR(mean, N * hN, 4.0 * sd / std::sqrt(nSeeds));
    EXPECT_NEAR(mean / (N * std::log(N)), 1.0, 0.2);
}

TEST(GradyKipp, FlawsPerParticleAreUniform) {
    // With uniform owners, particle i's count over the whole run has the same mean for every i:
    // check that the first and the last tenth of the particles get their share.
    const Weibull w{1e30, 9.0};
    const std::size_t N = 5000;
    const FlawTable t = FlawTable::assign(N, 1.0, w, 99);
    double lowTenth = 0, highTenth = 0;
    for (std::size_t i = 0; i < N / 10; ++i) lowTenth += t.flawCount(i);
    for (std::size_t i = N - N / 10; i < N; ++i) highTenth += t.flawCount(i);
    const double expected = t.totalFlaws() / 10.0;
    EXPECT_NEAR(lowTenth / expected, 1.0, 0.05);
    EXPECT_NEAR(highTenth / expected, 1.0, 0.05);
}

TEST(GradyKipp, FlawAssignmentIsReproducible) {
    const Weibull w = Weibull::fromStrength(kM, kSigmaT, kE, kVref);
    const FlawTable a = FlawTable::assign(500, 0.01, w, 7);
    const FlawTable b = FlawTable::assign(500, 0.01, w, 7);
    const FlawTable c = FlawTable::assign(500, 0.01, w, 8);
    EXPECT_EQ(a.offsets(), b.offsets());
    EXPECT_EQ(a.strains(), b.strains());
    EXPECT_NE(a.offsets(), c.offsets());
    // Platform independence: golden values of this (seed, N) pair, fixed by the standard
    // mt19937_64 sequence and the documented integer mapping. A change here changes every
    // simulation's flaws.
    const FlawTable g = FlawTable::assign(10, 1.0, Weibull{1.0, 1.0}, 42);
    std::vector<int> counts;
    for (std::size_t i = 0; i < 10; ++i) counts.push_back(g.flawCount(i));
    EXPECT_EQ(g.totalFlaws(), 18u);
    EXPECT_EQ(counts, (std::vector<int>{2, 1, 1, 2, 1, 2, 3, 3, 1, 2}));
}

TEST(GradyKipp, ActiveFlawsCountsStrainsBelowEps) {
    const Weibull w = Weibull::fromStrength(kM, kSigmaT, kE, kVref);
    const FlawTable t = FlawTable::assign(300, 0.01, w, 3);
    std::mt19937_64 g(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (std::size_t i = 0; i < t.numParticles(); ++i) {
        const auto s = t.activationStrains(i);
        EXPECT_EQ(t.activeFlaws(i, 0.0), 0);
        EXPECT_EQ(t.activeFlaws(i, -1.0), 0);
        EXPECT_EQ(t.activeFlaws(i, 0.999999 * s.front()), 0);
        EXPECT_EQ(t.activeFlaws(i, s.front()), 1);  // eps_j <= eps counts
        EXPECT_EQ(t.activeFlaws(i, s.back()), t.flawCount(i));
        EXPECT_EQ(t.activeFlaws(i, 1.0), t.flawCount(i));
        for (int k = 0; k < 5; ++k) {
            const double eps = s.front() + u(g) * (s.back() - s.front()) * 1.1;
            const int brute = static_cast<int>(std::count_if(s.begin(), s.end(), [&](double e) { return e <= eps; }));
            EXPECT_EQ(t.activeFlaws(i, eps), brute);
        }
    }
}

TEST(GradyKipp, CsrConstructorValidates) {
    const FlawTable t({0, 2, 3}, {1e-4, 2e-4, 5e-5});
    EXPECT_EQ(t.numParticles(), 2u);
    EXPECT_EQ(t.flawCount(0), 2);
    EXPECT_EQ(t.activeFlaws(0, 1.5e-4), 1);
    EXPECT_THROW(FlawTable({0, 2, 3}, {2e-4, 1e-4, 5e-5}), std::invalid_argument);  // unsorted
    EXPECT_THROW(FlawTable({0, 2, 4}, {1e-4, 2e-4, 5e-5}), std::invalid_argument);  // bad end
    EXPECT_THROW(FlawTable({1, 2, 3}, {1e-4, 2e-4, 5e-5}), std::invalid_argument);  // bad start
}

TEST(GradyKipp, LocalStrainIsMaxPrincipalStressOverE) {
    const Mat3 Q = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
    const Mat3 s = Q * Vec3(-3e6, 5e6, -1e8).asDiagonal() * Q.transpose();
    EXPECT_NEAR(localTensileStrain(s, kE), 5e6 / kE, 1e-15);
    EXPECT_LT(localTensileStrain(-1e9 * Mat3::Identity(), kE), 0.0);
}

TEST(GradyKipp, GrowthLawMatchesAnalytic) {
    // all flaws active (cap 1): D^(1/3) = n c_g t/R_s until D = 1
    const double cl = 3143.0, Rs = 0.48e-3;
    const int n = 3;
    const double rate = n * 0.4 * cl / Rs;
    EXPECT_NEAR(damageRate(n, cl, Rs), rate, 1e-9 * rate);
    EXPECT_EQ(damageRate(0, cl, Rs), 0.0);
    const double tFail = 1.0 / rate;  // D reaches 1
    double D = 0.0, t = 0.0;
    std::mt19937_64 g(1);
    std::uniform_real_distribution<double> u(0.5, 1.5);
    while (t < 0.9 * tFail) {
        const double dt = 1e-3 * tFail * u(g);  // variable step
        D = advanceDamage(D, n, n, cl, Rs, dt);
        t += dt;
        ASSERT_NEAR(std::cbrt(D), rate * t, 1e-12) << t;
    }
    for (int i = 0; i < 200; ++i) D = advanceDamage(D, n, n, cl, Rs, 1e-3 * tFail);
    EXPECT_EQ(D, 1.0);
}

TEST(GradyKipp, DamageIsCappedAtActiveFraction) {
    const double cl = 3143.0, Rs = 0.48e-3, dt = 1e-8;
    double D = 0.0;
    for (int i = 0; i < 10000; ++i) D = advanceDamage(D, 2, 5, cl, Rs, dt);
    EXPECT_DOUBLE_EQ(D, 0.4);
    // more flaws activate: grows towards the new cap
    for (int i = 0; i < 10000; ++i) D = advanceDamage(D, 4, 5, cl, Rs, dt);
    EXPECT_DOUBLE_EQ(D, 0.8);
    // strain drops (fewer active flaws): D stays, never decreases
    EXPECT_EQ(advanceDamage(D, 1, 5, cl, Rs, dt), D);
    EXPECT_EQ(advanceDamage(D, 0, 5, cl, Rs, dt), D);
    // no active flaw: no growth from zero
    EXPECT_EQ(advanceDamage(0.0, 0, 5, cl, Rs, 1.0), 0.0);
}

TEST(GradyKipp, DamageIsMonotoneAndBounded) {
    const double cl = 3143.0, Rs = 0.48e-3;
    std::mt19937_64 g(21);
    std::uniform_int_distribution<int> na(0, 8);  // test-only randomness: platform-specific is fine
    std::uniform_real_distribution<double> udt(0.0, 2e-8);
    const int nTot = 8;
    double D = 0.0, maxCap = 0.0;
    for (int i = 0; i < 20000; ++i) {
        const int nAct = na(g);
        maxCap = std::max(maxCap, static_cast<double>(nAct) / nTot);
        const double Dn = advanceDamage(D, nAct, nTot, cl, Rs, udt(g));
        ASSERT_GE(Dn, D);
        ASSERT_LE(Dn, 1.0);
        ASSERT_LE(Dn, std::max(D, static_cast<double>(nAct) / nTot) + 1e-15);
        ASSERT_LE(Dn, maxCap + 1e-15);
        D = Dn;
    }
    EXPECT_GT(D, 0.5);
}

TEST(GradyKipp, DamageNeverDecreasesThroughRounding) {
    // A step too small to move D^(1/3) must not lose D to the cbrt/cube round trip.
    const double cl = 3143.0, Rs = 0.48e-3;
    for (int i = 1; i < 1000; ++i) {
        const double D = i / 1000.0;
        ASSERT_GE(advanceDamage(D, 4, 4, cl, Rs, 1e-300), D) << D;
    }
}

TEST(GradyKipp, MinFlawsPerParticle) {
    // Assignment continues until every particle holds minFlaws; it stops at the flaw that brings
    // the last particle to minFlaws, and minFlaws = 1 is the Benz-Asphaug assignment exactly.
    const Weibull w = Weibull::fromStrength(kM, kSigmaT, kE, kVref);
    const std::size_t N = 300;
    const FlawTable t = FlawTable::assign(N, 0.01, w, 5, 40);
    int exactlyMin = 0;
    for (std::size_t i = 0; i < N; ++i) {
        ASSERT_GE(t.flawCount(i), 40) << i;
        if (t.flawCount(i) == 40) ++exactlyMin;
    }
    EXPECT_GE(exactlyMin, 1);
    const double last = w.activationStrain(t.totalFlaws(), 0.01);
    int owners = 0;
    for (std::size_t i = 0; i < N; ++i)
        if (t.activationStrains(i).back() == last) {
            ++owners;
            EXPECT_EQ(t.flawCount(i), 40);
        }
    EXPECT_EQ(owners, 1);
    const FlawTable one = FlawTable::assign(N, 0.01, w, 5, 1), plain = FlawTable::assign(N, 0.01, w, 5);
    EXPECT_EQ(one.offsets(), plain.offsets());
    EXPECT_EQ(one.strains(), plain.strains());
    EXPECT_THROW(FlawTable::assign(N, 0.01, w, 5, 0), std::invalid_argument);
    // more than 5e8 flaws in all is refused before anything is allocated
    EXPECT_THROW(FlawTable::assign(1000, 0.01, w, 5, 1000000), std::invalid_argument);
}

TEST(GradyKipp, CubeRootGrowthIsTheCrackVolumeSum) {
    // damage_growth = "cube_root": d(D^(1/3))/dt = n^(1/3) c_g/R_s, so with n flaws active from
    // t = 0, D = n (c_g t/R_s)^3: n cracks of volume (c_g t)^3 in a particle of size R_s^3.
    const double cl = 3143.0, Rs = 0.48e-3, cg = 0.4 * cl;
    const int n = 8;
    EXPECT_NEAR(damageRate(n, cl, Rs, CrackGrowth::CubeRoot), 2.0 * cg / Rs, 1e-9 * cg / Rs);
    EXPECT_NEAR(damageRate(n, cl, Rs, CrackGrowth::Linear), 8.0 * cg / Rs, 1e-9 * cg / Rs);
    EXPECT_EQ(damageRate(0, cl, Rs, CrackGrowth::CubeRoot), 0.0);
    double D = 0.0, t = 0.0;
    const double dt = 1e-3 * Rs / cg;
    for (int i = 0; i < 100; ++i) {
        D = advanceDamage(D, n, n, cl, Rs, dt, CrackGrowth::CubeRoot);
        t += dt;
        ASSERT_NEAR(D, n * std::pow(cg * t / Rs, 3), 1e-12) << t;
    }
}
