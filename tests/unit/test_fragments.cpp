// Tests of the fragment analysis (analysis/Fragments.hpp) on constructed damage fields with known
// answers: lattice blocks cut by lines/planes of damaged particles (1D, 2D, 3D), thresholds,
// non-rock particles, storage-order independence, and the crushed zone and radial cracks round a
// hole (a crushed disc plus straight radial damage lines of known lengths); and the analysis of a
// snapshot file (analysis/FragmentRun.hpp), whose errors name the file at fault.
#include "analysis/Fragments.hpp"
#include "analysis/FragmentRun.hpp"
#include "io/DirectoryLock.hpp"
#include "io/Vtu.hpp"
#include "io/VtuReader.hpp"
#include "sim/Charges.hpp"
#include "sim/Outputs.hpp"
#include "sim/Setup.hpp"
#include "sim/SetupReport.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <numbers>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

using namespace blastsph;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kRock = 1, kGas = 0;
constexpr double kRho = 2600.0;

/// The whole content of a file, as bytes.
std::string textOf(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The lines of a text file (a CSV), without their line ends.
std::vector<std::string> linesOf(const std::filesystem::path& file) {
    std::ifstream in(file);
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

/// Square (cubic) lattice of n[0] x ... particles at (i + 1/2) dx, h = 1.2 dx, rock, undamaged;
/// id = lattice index (i fastest), v = (x, 2y, 3z).
template <int D>
Particles<D> lattice(const std::array<int, D>& n, double dx) {
    Particles<D> P;
    std::size_t N = 1;
    for (int k = 0; k < D; ++k) N *= static_cast<std::size_t>(n[k]);
    P.resize(N);
    for (std::size_t a = 0; a < N; ++a) {
        std::size_t rem = a;
        for (int k = 0; k < D; ++k) {
            P.x[a][k] = (static_cast<double>(rem % n[k]) + 0.5) * dx;
            rem /= n[k];
            P.v[a][k] = (k + 1) * P.x[a][k];
        }
        P.id[a] = static_cast<std::int64_t>(a);
        P.material[a] = kRock;
        P.rho[a] = kRho;
        P.mass[a] = kRho * std::pow(dx, D);
        P.h[a] = 1.2 * dx;
    }
    return P;
}

/// Lattice coordinate k of particle a (valid before any reordering).
template <int D>
int coord(const std::array<int, D>& n, std::size_t a, int k) {
    for (int j = 0; j < k; ++j) a /= n[j];
    return static_cast<int>(a % n[k]);
}

/// Pieces of [0, n) between cut lines: first index and length of each piece.
std::vector<std::pair<int, int>> pieces(int n, const std::set<int>& cuts) {
    std::vector<std::pair<int, int>> p;
    int start = 0;
    for (int i = 0; i <= n; ++i)
        if (i == n || cuts.count(i)) {
            if (i > start) p.push_back({start, i - start});
            start = i + 1;
        }
    return p;
}

int pieceOf(const std::vector<std::pair<int, int>>& p, int i) {
    for (std::size_t k = 0; k < p.size(); ++k)
        if (i >= p[k].first && i < p[k].first + p[k].second) return static_cast<int>(k);
    return -1;
}

/// Cuts the 2D lattice by damaging the rows and columns in `cuts`, then checks the report
/// against the known pieces: count, ids in order of the lowest particle id (row-major corner),
/// particle counts, area, diameter, centroid, velocity.
void checkGridCut2D(int n, const std::set<int>& cuts, double damage, FragmentOptions opt = {}) {
    const double dx = 0.01;
    const std::array<int, 2> dims{n, n};
    Particles<2> P = lattice<2>(dims, dx);
    for (std::size_t a = 0; a < P.size(); ++a)
        if (cuts.count(coord<2>(dims, a, 0)) || cuts.count(coord<2>(dims, a, 1))) P.damage[a] = damage;
    const FragmentReport R = findFragments(P, {kRock}, opt);
    const auto p = pieces(n, cuts);
    const int k = static_cast<int>(p.size());
    ASSERT_EQ(R.fragments.size(), static_cast<std::size_t>(k * k));
    for (std::size_t a = 0; a < P.size(); ++a) {
        const int bi = pieceOf(p, coord<2>(dims, a, 0)), bj = pieceOf(p, coord<2>(dims, a, 1));
        const int expected = bi < 0 || bj < 0 ? -1 : bi + k * bj;
        ASSERT_EQ(R.fragmentOf[a], expected) << "particle " << a;
    }
    for (int bj = 0; bj < k; ++bj)
        for (int bi = 0; bi < k; ++bi) {
            const Fragment& f = R.fragments[static_cast<std::size_t>(bi + k * bj)];
            const long count = static_cast<long>(p[bi].second) * p[bj].second;
            EXPECT_EQ(f.id, bi + k * bj);
            EXPECT_EQ(f.firstParticle, p[bi].first + n * p[bj].first);
            EXPECT_EQ(f.particles, count);
            EXPECT_NEAR(f.size, count * dx * dx, 1e-12 * count * dx * dx);
            EXPECT_NEAR(f.mass, count * kRho * dx * dx, 1e-9 * f.mass);
            EXPECT_NEAR(f.diameter, std::sqrt(4.0 * f.size / kPi), 1e-12);
            const double cx = (p[bi].first + 0.5 * p[bi].second) * dx, cy = (p[bj].first + 0.5 * p[bj].second) * dx;
            EXPECT_NEAR(f.centroid[0], cx, 1e-12);
            EXPECT_NEAR(f.centroid[1], cy, 1e-12);
            EXPECT_EQ(f.centroid[2], 0.0);
            EXPECT_NEAR(f.velocity[0], cx, 1e-12);
            EXPECT_NEAR(f.velocity[1], 2.0 * cy, 1e-12);
        }
}

}  // namespace

TEST(Fragments, UncutBlockIsOneFragment) {
    const std::array<int, 2> dims{60, 60};
    const Particles<2> P = lattice<2>(dims, 0.01);
    const FragmentReport R = findFragments(P, {kRock});
    ASSERT_EQ(R.fragments.size(), 1u);
    EXPECT_EQ(R.fragments[0].particles, 3600);
    EXPECT_EQ(R.fragments[0].firstParticle, 0);
    EXPECT_NEAR(R.fragments[0].size, 0.36, 1e-12);
    EXPECT_NEAR(R.fragments[0].centroid[0], 0.3, 1e-12);
    EXPECT_EQ(R.solidParticles, 3600);
    EXPECT_EQ(R.intactParticles, 3600);
    EXPECT_DOUBLE_EQ(R.hbar, 0.012);
    for (int f : R.fragmentOf) ASSERT_EQ(f, 0);
}

// hbar is the median h of the rock: for an even count the mean of the two middle values (the
// upper one was taken, as for the PPV rings' medians).
TEST(Fragments, MedianOfAnEvenCountIsTheMeanOfTheMiddleTwo) {
    const std::array<int, 2> dims{10, 10};
    Particles<2> P = lattice<2>(dims, 0.01);
    for (std::size_t a = 0; a < P.size(); ++a) P.h[a] = a < 50 ? 0.010 : 0.014;
    EXPECT_DOUBLE_EQ(findFragments(P, {kRock}).hbar, 0.012);
    P.h[0] = 0.014;  // 51 of 100 at 0.014: the middle two are both 0.014
    EXPECT_DOUBLE_EQ(findFragments(P, {kRock}).hbar, 0.014);
}

TEST(Fragments, BodiesCutByAnOpenJointAreSeparateUnlessTheyTouch) {
    // A 40 x 20 block whose column i = 20 is removed (an open gap one spacing wide): the faces are
    // 2 dx apart, within the kernel support 2.4 dx. One body: one fragment; two bodies (the
    // simulation's open-joint sides): two, of 20 and 19 columns.
    const std::array<int, 2> dims{40, 20};
    const Particles<2> full = lattice<2>(dims, 0.01);
    Particles<2> P;
    for (std::size_t a = 0; a < full.size(); ++a) {
        if (coord<2>(dims, a, 0) == 20) continue;
        const std::size_t b = P.size();
        P.resize(b + 1);
        P.x[b] = full.x[a], P.v[b] = full.v[a], P.id[b] = static_cast<std::int64_t>(b);
        P.material[b] = kRock, P.rho[b] = kRho, P.mass[b] = full.mass[a], P.h[b] = full.h[a];
    }
    EXPECT_EQ(findFragments(P, {kRock}).fragments.size(), 1u) << "one body: linked across the gap";
    for (std::size_t a = 0; a < P.size(); ++a) P.body[a] = P.x[a][0] > 0.2 ? 3 : 2;
    const FragmentReport R = findFragments(P, {kRock});
    ASSERT_EQ(R.fragments.size(), 2u) << "two bodies: not linked across the open gap";
    EXPECT_EQ(R.fragments[0].particles + R.fragments[1].particles, 780);
    EXPECT_EQ(std::min(R.fragments[0].particles, R.fragments[1].particles), 380);
}

TEST(Fragments, GridOfOneParticleLinesGivesKSquaredPieces) {
    checkGridCut2D(60, {19, 39}, 1.0);           // 3 x 3
    checkGridCut2D(60, {14, 29, 44}, 1.0);       // 4 x 4
    checkGridCut2D(60, {0, 30, 59}, 1.0);        // lines on the edges too: 2 x 2
}

TEST(Fragments, GridOfTwoParticleLinesGivesKSquaredPieces) {
    checkGridCut2D(60, {19, 20, 39, 40}, 1.0);   // 3 x 3
    checkGridCut2D(60, {11, 12, 23, 24, 35, 36, 47, 48}, 1.0);  // 5 x 5
}

TEST(Fragments, DamageThreshold) {
    // Below the threshold nothing is cut: one fragment of all particles.
    {
        const std::array<int, 2> dims{60, 60};
        Particles<2> P = lattice<2>(dims, 0.01);
        for (std::size_t a = 0; a < P.size(); ++a)
            if (coord<2>(dims, a, 0) == 30 || coord<2>(dims, a, 1) == 30) P.damage[a] = 0.85;
        const FragmentReport R = findFragments(P, {kRock});
        ASSERT_EQ(R.fragments.size(), 1u);
        EXPECT_EQ(R.fragments[0].particles, 3600);
    }
    // At the threshold the particle is damaged (intact means damage < threshold).
    checkGridCut2D(60, {19, 39}, 0.9);
    FragmentOptions lax;
    lax.damageThreshold = 0.95;
    {
        const std::array<int, 2> dims{60, 60};
        Particles<2> P = lattice<2>(dims, 0.01);
        for (std::size_t a = 0; a < P.size(); ++a)
            if (coord<2>(dims, a, 0) == 30) P.damage[a] = 0.9;
        EXPECT_EQ(findFragments(P, {kRock}, lax).fragments.size(), 1u);
        EXPECT_EQ(findFragments(P, {kRock}).fragments.size(), 2u);
    }
}

TEST(Fragments, WithoutBondCutsOnlyLinesWiderThanTheSupportSeparate) {
    // bondBlockRadius = 0: plain kernel-support linking. With h = 1.2 dx the particles either side
    // of a one-particle line are 2 dx < 2.4 dx apart and stay bonded; a two-particle line cuts.
    FragmentOptions plain;
    plain.bondBlockRadius = 0.0;
    const std::array<int, 2> dims{60, 60};
    Particles<2> P = lattice<2>(dims, 0.01);
    for (std::size_t a = 0; a < P.size(); ++a)
        if (coord<2>(dims, a, 0) == 19 || coord<2>(dims, a, 0) == 39) P.damage[a] = 1.0;
    EXPECT_EQ(findFragments(P, {kRock}, plain).fragments.size(), 1u);
    EXPECT_EQ(findFragments(P, {kRock}).fragments.size(), 3u);
    checkGridCut2D(60, {19, 20, 39, 40}, 1.0, plain);
}

TEST(Fragments, DiagonalOneParticleCrackSeparates) {
    const std::array<int, 2> dims{60, 60};
    Particles<2> P = lattice<2>(dims, 0.01);
    for (std::size_t a = 0; a < P.size(); ++a)
        if (coord<2>(dims, a, 0) == coord<2>(dims, a, 1)) P.damage[a] = 1.0;
    const FragmentReport R = findFragments(P, {kRock});
    ASSERT_EQ(R.fragments.size(), 2u);
    EXPECT_EQ(R.fragments[0].particles, 1770);  // below the diagonal (i > j), lowest id 1
    EXPECT_EQ(R.fragments[0].firstParticle, 1);
    EXPECT_EQ(R.fragments[1].particles, 1770);
    EXPECT_EQ(R.fragments[1].firstParticle, 60);
}

TEST(Fragments, NonRockParticlesAreExcludedAndSeparate) {
    const std::array<int, 2> dims{60, 60};
    Particles<2> P = lattice<2>(dims, 0.01);
    // Undamaged gas in the cut lines: excluded, and it separates the rock pieces.
    for (std::size_t a = 0; a < P.size(); ++a)
        if (coord<2>(dims, a, 0) == 29 || coord<2>(dims, a, 1) == 29) P.material[a] = kGas;
    FragmentReport R = findFragments(P, {kRock});
    ASSERT_EQ(R.fragments.size(), 4u);
    EXPECT_EQ(R.solidParticles, 3600 - 119);
    long total = 0;
    for (const Fragment& f : R.fragments) total += f.particles;
    EXPECT_EQ(total, 3600 - 119);
    for (std::size_t a = 0; a < P.size(); ++a)
        if (P.material[a] == kGas) {
            ASSERT_EQ(R.fragmentOf[a], -1);
        }
    // Both materials listed as rock: one fragment again.
    R = findFragments(P, {kRock, kGas});
    ASSERT_EQ(R.fragments.size(), 1u);
    EXPECT_EQ(R.fragments[0].particles, 3600);
    // A second rock material bonds with the first.
    for (std::size_t a = 0; a < P.size(); ++a)
        if (P.material[a] == kGas) P.material[a] = 2;
    EXPECT_EQ(findFragments(P, {kRock, 2}).fragments.size(), 1u);
    // Nothing listed as rock: no fragments.
    R = findFragments(P, {7});
    EXPECT_TRUE(R.fragments.empty());
    EXPECT_EQ(R.solidParticles, 0);
}

TEST(Fragments, IdsDoNotDependOnStorageOrder) {
    const std::array<int, 2> dims{60, 60};
    Particles<2> P = lattice<2>(dims, 0.01);
    std::mt19937_64 rng(7);
    for (std::size_t a = 0; a < P.size(); ++a) {
        if (coord<2>(dims, a, 0) % 13 == 5 || coord<2>(dims, a, 1) % 17 == 3) P.damage[a] = 1.0;
        if ((rng() >> 11) % 10 == 0) P.damage[a] = 1.0;  // scattered damage: irregular pieces
    }
    const FragmentReport R1 = findFragments(P, {kRock});
    std::vector<std::size_t> order(P.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::shuffle(order.begin(), order.end(), std::mt19937_64(3));
    Particles<2> Q = P;
    Q.reorder(order);
    const FragmentReport R2 = findFragments(Q, {kRock});
    ASSERT_EQ(R1.fragments.size(), R2.fragments.size());
    EXPECT_GT(R1.fragments.size(), 20u);
    for (std::size_t f = 0; f < R1.fragments.size(); ++f) {
        EXPECT_EQ(R1.fragments[f].firstParticle, R2.fragments[f].firstParticle);
        EXPECT_EQ(R1.fragments[f].particles, R2.fragments[f].particles);
        EXPECT_EQ(R1.fragments[f].mass, R2.fragments[f].mass);  // summed in id order: bitwise equal
        EXPECT_EQ(R1.fragments[f].centroid, R2.fragments[f].centroid);
        if (f > 0) {
            EXPECT_LT(R1.fragments[f - 1].firstParticle, R1.fragments[f].firstParticle);
        }
    }
    for (std::size_t i = 0; i < order.size(); ++i) ASSERT_EQ(R2.fragmentOf[i], R1.fragmentOf[order[i]]);
    EXPECT_EQ(fragmentsCsv(R1), fragmentsCsv(R2));
}

TEST(Fragments, CubeCutByPlanesGivesEightPieces) {
    const std::array<int, 3> dims{20, 20, 20};
    const double dx = 0.01;
    Particles<3> P = lattice<3>(dims, dx);
    for (std::size_t a = 0; a < P.size(); ++a)
        if (coord<3>(dims, a, 0) == 9 || coord<3>(dims, a, 1) == 9 || coord<3>(dims, a, 2) == 9) P.damage[a] = 1.0;
    const FragmentReport R = findFragments(P, {kRock});
    ASSERT_EQ(R.fragments.size(), 8u);
    const int len[2] = {9, 10}, start[2] = {0, 10};
    for (int c = 0; c < 8; ++c) {
        const int bi = c & 1, bj = (c >> 1) & 1, bk = c >> 2;
        const Fragment& f = R.fragments[static_cast<std::size_t>(c)];
        const long count = static_cast<long>(len[bi]) * len[bj] * len[bk];
        EXPECT_EQ(f.particles, count);
        EXPECT_EQ(f.firstParticle, start[bi] + 20 * (start[bj] + 20 * start[bk]));
        EXPECT_NEAR(f.size, count * dx * dx * dx, 1e-12 * f.size);
        EXPECT_NEAR(f.diameter, std::cbrt(6.0 * f.size / kPi), 1e-12);
        EXPECT_NEAR(f.centroid[2], (start[bk] + 0.5 * len[bk]) * dx, 1e-12);
        EXPECT_NEAR(f.velocity[2], 3.0 * (start[bk] + 0.5 * len[bk]) * dx, 1e-12);
    }
    // Uncut cube: one fragment.
    P.damage.assign(P.size(), 0.0);
    EXPECT_EQ(findFragments(P, {kRock}).fragments.size(), 1u);
}

TEST(Fragments, LineCutIntoSegments1D) {
    const std::array<int, 1> dims{100};
    const double dx = 0.001;
    Particles<1> P = lattice<1>(dims, dx);
    P.damage[30] = P.damage[70] = 1.0;
    const FragmentReport R = findFragments(P, {kRock});
    ASSERT_EQ(R.fragments.size(), 3u);
    EXPECT_EQ(R.fragments[0].particles, 30);
    EXPECT_EQ(R.fragments[1].particles, 39);
    EXPECT_EQ(R.fragments[2].particles, 29);
    EXPECT_NEAR(R.fragments[1].diameter, 39 * dx, 1e-12);
}

namespace {

struct CrackField {
    Particles<2> P;
    double dx, holeRadius, R0;
    Vec3 centre;
    std::vector<double> angles, tips;  // the radial cracks from the crushed disc
    double isolatedAngle, isolatedFrom, isolatedTo;
};

/// 120 x 120 lattice, hole of radius 5 dx filled with explosive (not rock) at the centre, a disc
/// of full damage to R0 = 15 dx, six radial damage lines (1.5 dx wide) from the disc to known tip
/// radii, one radial line from 32 to 50 dx not touching the disc, below-threshold background
/// damage and isolated damaged particles (noise, > 3 dx apart) far from the lines.
CrackField crackField() {
    CrackField f;
    f.dx = 1e-3;
    const double dx = f.dx;
    f.P = lattice<2>({120, 120}, dx);
    f.centre = Vec3(60 * dx, 60 * dx, 0.0);
    f.holeRadius = 5 * dx;
    f.R0 = 15 * dx;
    for (int k = 0; k < 6; ++k) {
        f.angles.push_back(0.3 + k * kPi / 3.0 - (k >= 3 ? 2.0 * kPi : 0.0));
        f.tips.push_back(f.R0 + (10 + 4 * k) * dx);
    }
    f.isolatedAngle = 0.3 + kPi / 6.0;
    f.isolatedFrom = 32 * dx;
    f.isolatedTo = 50 * dx;
    std::mt19937_64 rng(11);
    std::vector<std::size_t> noise;
    auto line = [&](const Eigen::Vector2d& d, double angle, double from, double to, double width) {
        const Eigen::Vector2d e(std::cos(angle), std::sin(angle));
        const double s = d.dot(e), perp = std::abs(d[0] * e[1] - d[1] * e[0]);
        return s >= from && s <= to && perp < width;
    };
    for (std::size_t a = 0; a < f.P.size(); ++a) {
        const Eigen::Vector2d d = f.P.x[a] - f.centre.head<2>();
        const double r = d.norm();
        if (r < f.holeRadius) { f.P.material[a] = kGas; continue; }
        f.P.damage[a] = 0.6 * static_cast<double>(rng() >> 11) / 9007199254740992.0;  // < 0.9
        if (r < f.R0) f.P.damage[a] = 1.0;
        bool nearLine = false;
        for (int k = 0; k < 6; ++k) {
            if (line(d, f.angles[k], f.R0 - dx, f.tips[k], 0.75 * dx)) f.P.damage[a] = 1.0;
            nearLine = nearLine || line(d, f.angles[k], 0.0, 1.0, 4 * dx);
        }
        if (line(d, f.isolatedAngle, f.isolatedFrom, f.isolatedTo, 0.75 * dx)) f.P.damage[a] = 1.0;
        nearLine = nearLine || line(d, f.isolatedAngle, 0.0, 1.0, 4 * dx);
        if (!nearLine && r > 52 * dx && r < 58 * dx && (rng() >> 11) % 40 == 0) {
            bool isolated = true;
            for (std::size_t b : noise) isolated = isolated && (f.P.x[b] - f.P.x[a]).norm() > 3 * dx;
            if (isolated) {
                f.P.damage[a] = 1.0;
                noise.push_back(a);
            }
        }
    }
    return f;
}

}  // namespace

TEST(Fragments, CrushedRadiusAndRadialCracks) {
    const CrackField f = crackField();
    const double dx = f.dx;
    long noise = 0;
    for (std::size_t a = 0; a < f.P.size(); ++a)
        noise += f.P.damage[a] == 1.0 && (f.P.x[a] - f.centre.head<2>()).norm() > 52 * dx;
    ASSERT_GT(noise, 10);  // the field does hold isolated damaged particles

    FragmentOptions opt;
    opt.holes = {{f.centre}};
    const FragmentReport R = findFragments(f.P, {kRock}, opt);
    ASSERT_EQ(R.holes.size(), 1u);
    const HoleReport& h = R.holes[0];
    EXPECT_NEAR(h.holeRadius, f.holeRadius, 1.0 * dx);
    EXPECT_NEAR(h.crushedRadius, f.R0, 1.0 * dx);  // measured 15.12 dx against 15 (docs/validation.md)
    ASSERT_EQ(h.crackCount, 6);
    std::string list;
    for (const RadialCrack& c : h.cracks)
        list += "angle " + std::to_string(c.angle) + " r " + std::to_string(c.rInner / dx) + ".." +
                std::to_string(c.rOuter / dx) + " dx" + (c.fromCrushedZone ? " (from crushed zone)\n" : "\n");
    ASSERT_EQ(h.cracks.size(), 7u) << list;  // six from the crushed zone, one isolated; noise dropped
    int k = 0;
    for (const RadialCrack& c : h.cracks) {
        if (!c.fromCrushedZone) {
            EXPECT_NEAR(c.angle, f.isolatedAngle, 1.5 * dx / c.rInner);
            EXPECT_NEAR(c.rInner, f.isolatedFrom, 2.0 * dx);
            EXPECT_NEAR(c.rOuter, f.isolatedTo, 2.0 * dx);
            EXPECT_NEAR(c.length, f.isolatedTo - f.isolatedFrom, 2.0 * dx);
            continue;
        }
        // Sorted by angle: crack k of the field in the order -2.84, -1.79, -0.75, 0.3, 1.35, 2.39.
        const int expected = (k + 3) % 6;
        EXPECT_NEAR(c.angle, f.angles[expected], 1.5 * dx / c.rInner) << "crack " << k;  // 1.5 dx of arc
        EXPECT_NEAR(c.tipAngle, f.angles[expected], 1.5 * dx / c.rOuter) << "crack " << k;
        EXPECT_NEAR(c.length, f.tips[expected] - f.holeRadius, 1.0 * dx) << "crack " << k;
        EXPECT_NEAR(c.rOuter, f.tips[expected], 1.5 * dx) << "crack " << k;
        ++k;
    }
    EXPECT_NEAR(h.maxCrackLength, f.tips[5] - f.holeRadius, 2.0 * dx);
    EXPECT_NEAR(h.referenceRadius, 1.5 * h.crushedRadius, 1e-12);
    EXPECT_EQ(h.arcsAtReference, 6);
    EXPECT_EQ(h.circleRadius.size(), h.circleArcs.size());

    // With the hole radius given, lengths are measured from it.
    opt.holeRadii = {f.holeRadius};
    const FragmentReport R2 = findFragments(f.P, {kRock}, opt);
    EXPECT_DOUBLE_EQ(R2.holes[0].holeRadius, f.holeRadius);
    EXPECT_EQ(R2.holes[0].crackCount, 6);
    EXPECT_NEAR(R2.holes[0].maxCrackLength, f.tips[5] - f.holeRadius, 2.0 * dx);

    // JSON summary carries the hole results.
    const std::string json = fragmentsJson(R).str();
    EXPECT_NE(json.find("\"crack_count\": 6"), std::string::npos) << json;
    EXPECT_NE(json.find("\"crushed_radius\""), std::string::npos);
}

// Peak particle velocity against distance: the crack field's rock given PPV = K d^-beta exactly
// (K = 2 m/s, beta = 1.3): the fit over the complete rings beyond the crushed disc recovers both,
// and stops before the first ring the block's faces cut (its inscribed circle, 60 dx). Where the
// wave has not got yet (PPV 0 beyond 40 dx) the fit stops there. Without peak speeds, no PPV.
TEST(Fragments, PeakParticleVelocityAttenuationIsFitted) {
    CrackField f = crackField();
    const double dx = f.dx, K = 2.0, beta = 1.3;
    f.P.peakSpeed.resize(f.P.size());
    for (std::size_t a = 0; a < f.P.size(); ++a)
        f.P.peakSpeed[a] = K * std::pow((f.P.x[a] - f.centre.head<2>()).norm(), -beta);
    FragmentOptions opt;
    opt.holes = {{f.centre}};
    const FragmentReport R = findFragments(f.P, {kRock}, opt);
    const HoleReport& h = R.holes[0];
    ASSERT_TRUE(h.ppvFitted);
    EXPECT_NEAR(h.ppvExponent, beta, 0.01 * beta);
    EXPECT_NEAR(h.ppvCoefficient, K, 0.05 * K);
    EXPECT_NEAR(h.ppvFitFrom, h.crushedRadius + R.hbar, 1e-12);
    EXPECT_GT(h.ppvFitTo, 50 * dx);
    EXPECT_LT(h.ppvFitTo, 60 * dx);
    EXPECT_GE(h.ppvRings, 10);
    ASSERT_EQ(h.ppvDistance.size(), h.ppvMedian.size());
    for (std::size_t r = 0; r < h.ppvDistance.size(); ++r) EXPECT_GE(h.ppvMax[r], h.ppvMedian[r]);
    const std::string json = fragmentsJson(R).str();
    EXPECT_NE(json.find("\"peak_particle_velocity\": {"), std::string::npos) << json;
    EXPECT_NE(json.find("\"exponent\": "), std::string::npos) << json;

    for (std::size_t a = 0; a < f.P.size(); ++a)
        if ((f.P.x[a] - f.centre.head<2>()).norm() > 40 * dx) f.P.peakSpeed[a] = 0.0;
    const HoleReport early = findFragments(f.P, {kRock}, opt).holes[0];
    ASSERT_TRUE(early.ppvFitted);
    EXPECT_LT(early.ppvFitTo, 40 * dx);
    EXPECT_NEAR(early.ppvExponent, beta, 0.01 * beta);

    f.P.peakSpeed.clear();
    const FragmentReport none = findFragments(f.P, {kRock}, opt);
    EXPECT_TRUE(none.holes[0].ppvDistance.empty());
    EXPECT_FALSE(none.holes[0].ppvFitted);
    EXPECT_EQ(fragmentsJson(none).str().find("peak_particle_velocity"), std::string::npos);
}

// The same in 1D, where a ring of width 2 hbar = 2.4 dx holds two or three particles on each side
// of the hole: a ring is complete when each side holds at least the particles a lattice must put
// in it (its width less one particle). A 400-particle bar, the hole at its centre, crushed to
// 10 dx, PPV = K d^-beta: the fit runs out to the bar's ends (200 dx) and recovers K and beta.
// With the bar cut at 120 dx on one side the fit stops there.
TEST(Fragments, PeakParticleVelocityAttenuationIsFitted1D) {
    const double dx = 0.001, K = 2.0, beta = 1.3;
    Particles<1> P = lattice<1>({400}, dx);
    const Vec3 centre(200 * dx, 0, 0);
    P.peakSpeed.resize(P.size());
    for (std::size_t a = 0; a < P.size(); ++a) {
        const double d = std::abs(P.x[a][0] - centre[0]);
        if (d < 10 * dx) P.damage[a] = 1.0;
        P.peakSpeed[a] = K * std::pow(d, -beta);
    }
    FragmentOptions opt;
    opt.holes = {{centre}};
    const HoleReport h = findFragments(P, {kRock}, opt).holes[0];
    ASSERT_TRUE(h.ppvFitted) << h.ppvRings << " rings of " << h.ppvDistance.size();
    EXPECT_NEAR(h.ppvExponent, beta, 0.01 * beta);
    EXPECT_NEAR(h.ppvCoefficient, K, 0.05 * K);
    EXPECT_GT(h.ppvFitTo, 190 * dx);
    EXPECT_GE(h.ppvRings, 60);

    Particles<1> cut;
    std::vector<std::size_t> keep;
    for (std::size_t a = 0; a < P.size(); ++a)
        if (P.x[a][0] < centre[0] + 120 * dx) keep.push_back(a);
    cut.resize(keep.size());
    for (std::size_t i = 0; i < keep.size(); ++i) {
        const std::size_t a = keep[i];
        cut.x[i] = P.x[a], cut.v[i] = P.v[a], cut.id[i] = P.id[a], cut.material[i] = P.material[a];
        cut.rho[i] = P.rho[a], cut.mass[i] = P.mass[a], cut.h[i] = P.h[a], cut.damage[i] = P.damage[a];
        cut.peakSpeed[i] = P.peakSpeed[a];
    }
    const HoleReport c = findFragments(cut, {kRock}, opt).holes[0];
    ASSERT_TRUE(c.ppvFitted);
    EXPECT_LT(c.ppvFitTo, 120 * dx);
    EXPECT_GT(c.ppvFitTo, 110 * dx);
    EXPECT_NEAR(c.ppvExponent, beta, 0.01 * beta);
}

TEST(Fragments, NoCrushedZoneAndNoCracks) {
    CrackField f = crackField();
    for (std::size_t a = 0; a < f.P.size(); ++a) f.P.damage[a] = std::min(f.P.damage[a], 0.5);
    FragmentOptions opt;
    opt.holes = {{f.centre}};
    opt.holeRadii = {f.holeRadius};
    const FragmentReport R = findFragments(f.P, {kRock}, opt);
    EXPECT_DOUBLE_EQ(R.holes[0].crushedRadius, f.holeRadius);
    EXPECT_EQ(R.holes[0].crackCount, 0);
    EXPECT_TRUE(R.holes[0].cracks.empty());
    ASSERT_EQ(R.fragments.size(), 1u);  // a ring of rock round the hole
}

TEST(Fragments, CrushedSphere3D) {
    const std::array<int, 3> dims{30, 30, 30};
    const double dx = 0.01;
    Particles<3> P = lattice<3>(dims, dx);
    const Vec3 c(0.15, 0.15, 0.15);
    for (std::size_t a = 0; a < P.size(); ++a) {
        const double r = (P.x[a] - c).norm();
        if (r < 3 * dx) P.material[a] = kGas;
        else if (r < 9 * dx) P.damage[a] = 1.0;
    }
    FragmentOptions opt;
    opt.holes = {{c}};
    const FragmentReport R = findFragments(P, {kRock}, opt);
    EXPECT_NEAR(R.holes[0].holeRadius, 3 * dx, 1.0 * dx);
    EXPECT_NEAR(R.holes[0].crushedRadius, 9 * dx, 2.0 * dx);
    EXPECT_TRUE(R.holes[0].cracks.empty());  // a compact 3D hole has no crack count
    ASSERT_EQ(R.fragments.size(), 1u);
}

// A long 3D charge is a cylindrical hole: the 2D crack field extruded along z over the charged
// length (six layers), with intact rock beyond both ends (three layers each), measured along the
// axis gives the 2D field's report: the same wall, crushed radius and cracks (traced in the
// mid-plane). Measured spherically (axis 0), the intact rock beyond the ends hides the crushed
// zone, which is why a long charge needs its axis.
namespace {

/// The crack field extruded along z into `layers` layers of dx, the middle `charged` of them
/// holding the field (its hole, crushed disc and cracks), the rest intact rock; in the charged
/// layers for which `cracked(k)` is false only the field's crushed disc and hole (r < R0).
Particles<3> extrude(const CrackField& f, int layers, int charged, const std::function<bool(int)>& cracked) {
    const double dx = f.dx;
    Particles<3> P;
    P.resize(f.P.size() * static_cast<std::size_t>(layers));
    for (int k = 0; k < layers; ++k) {
        const bool inCharge = k >= (layers - charged) / 2 && k < (layers + charged) / 2;
        for (std::size_t a = 0; a < f.P.size(); ++a) {
            const std::size_t b = a + f.P.size() * static_cast<std::size_t>(k);
            const bool disc = (f.P.x[a] - f.centre.head<2>()).norm() < f.R0;
            const bool field = inCharge && (cracked(k) || disc);
            P.x[b] = Vec3(f.P.x[a][0], f.P.x[a][1], (k + 0.5) * dx);
            P.v[b] = Vec3::Zero();
            P.id[b] = static_cast<std::int64_t>(b);
            P.material[b] = inCharge ? f.P.material[a] : kRock;
            P.damage[b] = field ? f.P.damage[a] : 0.0;
            P.rho[b] = kRho;
            P.mass[b] = kRho * dx * dx * dx;
            P.h[b] = 1.2 * dx;
        }
    }
    return P;
}

}  // namespace

TEST(Fragments, CylindricalHole3DIsTheExtrudedCrossSection) {
    const CrackField f = crackField();
    const double dx = f.dx;
    constexpr int kLayers = 12, kCharged = 6;  // charged layers 3..8, the centre between 5 and 6
    Particles<3> P = extrude(f, kLayers, kCharged, [](int) { return true; });
    const BlastHole hole{Vec3(f.centre[0], f.centre[1], 0.5 * kLayers * dx), Vec3::UnitZ(), 0.5 * kCharged * dx, dx};
    FragmentOptions opt;
    opt.holes = {{f.centre}};
    const HoleReport flat = findFragments(f.P, {kRock}, opt).holes[0];
    opt.holes = {hole};
    const FragmentReport R = findFragments(P, {kRock}, opt);
    ASSERT_EQ(R.holes.size(), 1u);
    const HoleReport& h = R.holes[0];
    EXPECT_EQ(h.axis, Vec3::UnitZ());
    EXPECT_DOUBLE_EQ(h.halfLength, 3 * dx);
    EXPECT_NEAR(h.holeRadius, flat.holeRadius, 1e-12 * dx);
    EXPECT_NEAR(h.crushedRadius, flat.crushedRadius, 1e-9 * dx);
    EXPECT_NEAR(h.crushedRadius, f.R0, 1.0 * dx);
    EXPECT_FALSE(h.crushedToEdge);
    ASSERT_EQ(flat.crackCount, 6);
    EXPECT_EQ(h.crackCount, 6);
    ASSERT_EQ(h.cracks.size(), flat.cracks.size());
    for (std::size_t k = 0; k < h.cracks.size(); ++k) {
        EXPECT_NEAR(h.cracks[k].angle, flat.cracks[k].angle, 1e-9) << "crack " << k;
        EXPECT_NEAR(h.cracks[k].length, flat.cracks[k].length, 1e-9 * dx) << "crack " << k;
        EXPECT_EQ(h.cracks[k].fromCrushedZone, flat.cracks[k].fromCrushedZone) << "crack " << k;
    }
    EXPECT_EQ(h.circleArcs, flat.circleArcs);
    const std::string json = fragmentsJson(R).str();
    EXPECT_NE(json.find("\"axis\": [0, 0, 1]"), std::string::npos) << json.substr(0, 600);
    EXPECT_NE(json.find("\"half_length\""), std::string::npos);

    EXPECT_TRUE(h.cracksTraced);

    // Which rock is measured does not hang on round-off: densities changed by 1e-6 (the volumes,
    // so the particles' own spacings, with them) and the lattice moved along the axis by 1e-4 dx
    // (the end layers and the layers either side of the mid-plane sit at exact multiples of
    // dx / 2 from the centre) give the same report.
    Particles<3> moved = P;
    for (std::size_t a = 0; a < moved.size(); ++a) {
        moved.rho[a] *= 1.0 + 1e-6 * static_cast<double>(a % 3);
        moved.x[a][2] += 1e-4 * dx * static_cast<double>(static_cast<int>(a % 3) - 1);
    }
    const HoleReport hm = findFragments(moved, {kRock}, opt).holes[0];
    EXPECT_NEAR(hm.holeRadius, h.holeRadius, 1e-9 * dx);
    EXPECT_NEAR(hm.crushedRadius, h.crushedRadius, 1e-4 * dx);
    EXPECT_EQ(hm.crackCount, h.crackCount);
    EXPECT_EQ(hm.circleArcs, h.circleArcs);

    const std::string json3 = fragmentsJson(R).str();
    for (const char* key : {"\"cracks_traced\": true", "\"crack_tip_angles\": [", "\"rock_particles_measured\": ",
                            "\"spacing\": "})
        EXPECT_NE(json3.find(key), std::string::npos) << key;

    // A charge on a finer lattice than the rock's (its spacing dx/2): the end margin and the
    // mid-plane band follow the rock's spacing as set up, so the layers at +-dx/2 are still found.
    for (std::size_t a = 0; a < P.size(); ++a) P.spacing[a] = dx;
    opt.holes = {{hole.centre, hole.axis, hole.halfLength, 0.5 * dx}};
    const HoleReport fine = findFragments(P, {kRock}, opt).holes[0];
    EXPECT_TRUE(fine.cracksTraced);
    EXPECT_EQ(fine.crackCount, 6);
    EXPECT_DOUBLE_EQ(fine.spacing, dx);

    // Tilted by 0.1 rad towards +y, the hole keeps a right-handed frame with w near y: the
    // cracks keep their directions (to within the tilt), not their mirror images.
    const Vec3 tilted = Vec3(0.0, std::sin(0.1), std::cos(0.1));
    opt.holes = {{hole.centre, tilted, hole.halfLength, dx}};
    const HoleReport t = findFragments(P, {kRock}, opt).holes[0];
    ASSERT_EQ(t.crackCount, 6);
    for (std::size_t k = 0; k < t.cracks.size() && k < flat.cracks.size(); ++k)
        EXPECT_NEAR(std::remainder(t.cracks[k].angle - flat.cracks[k].angle, 2 * kPi), 0.0, 0.08) << "crack " << k;

    opt.holes = {{hole.centre}};  // the same hole measured spherically
    const HoleReport round = findFragments(P, {kRock}, opt).holes[0];
    EXPECT_LT(round.crushedRadius, 0.5 * f.R0);
    EXPECT_TRUE(round.cracks.empty());
    EXPECT_FALSE(round.cracksTraced);
}

// The profile along a cylindrical hole: the crack field extruded over ten charged layers (two
// intact ones beyond each end), the crushed disc in all of them, the radial cracks only in the
// top four. Five planes 1.6 dx apart (the measured half-length 4 dx): the crushed radius in each,
// the six cracks in the top two only, and none in the mid-plane, which the hole's own fields keep.
TEST(Fragments, ProfileAlongACylindricalHole) {
    const CrackField f = crackField();
    const double dx = f.dx;
    constexpr int kLayers = 14, kCharged = 10;  // charged layers 2..11, the centre at 7 dx
    Particles<3> P = extrude(f, kLayers, kCharged, [](int k) { return k >= 8; });  // z > 8 dx
    FragmentOptions opt;
    opt.holes = {{Vec3(f.centre[0], f.centre[1], 7 * dx), Vec3::UnitZ(), 5 * dx, dx}};
    const FragmentReport R = findFragments(P, {kRock}, opt);
    const HoleReport& h = R.holes[0];
    EXPECT_EQ(h.crackCount, 0);
    ASSERT_EQ(h.profile.size(), 5u);
    const int expected[5] = {0, 0, 0, 6, 6};
    for (std::size_t i = 0; i < 5; ++i) {
        const PlaneProfile& p = h.profile[i];
        EXPECT_NEAR(p.along, (-3.2 + 1.6 * static_cast<double>(i)) * dx, 1e-12) << "plane " << i;
        EXPECT_GT(p.rockParticles, 0) << "plane " << i;
        EXPECT_NEAR(p.holeRadius, h.holeRadius, 1e-9 * dx) << "plane " << i;
        EXPECT_NEAR(p.crushedRadius, f.R0, 1.0 * dx) << "plane " << i;
        EXPECT_EQ(p.crackCount, expected[i]) << "plane " << i;
        EXPECT_EQ(p.cracksToFace, 0) << "plane " << i;
        if (expected[i] > 0) EXPECT_NEAR(p.maxCrackLength, f.tips[5] - f.holeRadius, 2.0 * dx) << "plane " << i;
    }
    const std::string json = fragmentsJson(R).str();
    EXPECT_NE(json.find("\"profile\": {"), std::string::npos) << json;
    EXPECT_NE(json.find("\"crack_count\": [0, 0, 0, 6, 6]"), std::string::npos) << json;
    opt.profilePlanes = 0;
    EXPECT_TRUE(findFragments(P, {kRock}, opt).holes[0].profile.empty());
    opt.profilePlanes = -1;
    EXPECT_THROW(findFragments(P, {kRock}, opt), std::invalid_argument);
    // A 2D hole has no profile.
    opt.profilePlanes = 5;
    opt.holes = {{f.centre}};
    EXPECT_TRUE(findFragments(f.P, {kRock}, opt).holes[0].profile.empty());
}

// The mid-plane of a horizontal hole is drawn with w up: a hole along y with one damaged sheet
// rising from its crushed zone (+z) has that crack at angle +pi/2 in (u, w) = (-x, z), seen from +y.
TEST(Fragments, HorizontalHoleCracksAreMeasuredWithWUp) {
    const std::array<int, 3> dims{40, 12, 40};
    const double dx = 0.01;
    Particles<3> P = lattice<3>(dims, dx);
    const Vec3 c(0.2, 0.06, 0.2);
    for (std::size_t a = 0; a < P.size(); ++a) {
        const Eigen::Vector2d q(P.x[a][0] - c[0], P.x[a][2] - c[2]);  // (x, z) about the axis
        if (q.norm() < 3 * dx) P.material[a] = kGas;
        else if (q.norm() < 6 * dx || (std::abs(q[0]) < 0.75 * dx && q[1] > 0 && q[1] < 15 * dx)) P.damage[a] = 1.0;
    }
    FragmentOptions opt;
    opt.holes = {{c, Vec3::UnitY(), 6 * dx, dx}};
    const HoleReport h = findFragments(P, {kRock}, opt).holes[0];
    ASSERT_EQ(h.crackCount, 1);
    EXPECT_NEAR(h.cracks[0].angle, kPi / 2, 0.1);
    EXPECT_NEAR(h.cracks[0].length, 15 * dx - h.holeRadius, 1.5 * dx);
}

// Two holes: each is measured over its own rock (nearer to it than to the other). Hole A has a
// crushed disc and three radial cracks, hole B a smaller disc and none; B's circles, which cross
// A's crushed disc and cracks, find none of them.
TEST(Fragments, EachHoleIsMeasuredOverItsOwnRock) {
    const double dx = 1e-3;
    Particles<2> P = lattice<2>({110, 80}, dx);
    const Vec3 A(30 * dx, 40 * dx, 0.0), B(75 * dx, 40 * dx, 0.0);
    const double angles[3] = {kPi / 2, 7 * kPi / 6, -kPi / 2};
    for (std::size_t a = 0; a < P.size(); ++a) {
        const Eigen::Vector2d ra = P.x[a] - A.head<2>(), rb = P.x[a] - B.head<2>();
        if (ra.norm() < 3 * dx || rb.norm() < 3 * dx) { P.material[a] = kGas; continue; }
        if (ra.norm() < 10 * dx || rb.norm() < 7 * dx) P.damage[a] = 1.0;
        for (double t : angles) {
            const Eigen::Vector2d e(std::cos(t), std::sin(t));
            if (ra.dot(e) > 9 * dx && ra.dot(e) < 30 * dx && std::abs(ra[0] * e[1] - ra[1] * e[0]) < 0.75 * dx)
                P.damage[a] = 1.0;
        }
    }
    FragmentOptions opt;
    opt.holes = {{A}, {B}};
    const FragmentReport R = findFragments(P, {kRock}, opt);
    ASSERT_EQ(R.holes.size(), 2u);
    EXPECT_NEAR(R.holes[0].crushedRadius, 10 * dx, 1.0 * dx);
    EXPECT_EQ(R.holes[0].crackCount, 3);
    EXPECT_NEAR(R.holes[0].maxCrackLength, 30 * dx - R.holes[0].holeRadius, 1.5 * dx);
    EXPECT_NEAR(R.holes[1].crushedRadius, 7 * dx, 1.0 * dx);
    EXPECT_TRUE(R.holes[1].cracks.empty()) << R.holes[1].cracks.size() << " cracks, the first at angle "
                                           << (R.holes[1].cracks.empty() ? 0.0 : R.holes[1].cracks[0].angle);
    // Measured alone, hole B's circles reach hole A's damage: what the partition keeps out.
    opt.holes = {{B}};
    EXPECT_FALSE(findFragments(P, {kRock}, opt).holes[0].cracks.empty());
}

// Cracks that reach a free face end there. A hole 40 dx above the bottom face of a block whose
// bottom 3 dx are fully damaged (spall); crack A runs straight down into that band, crack B
// 35 degrees beside it into the band too, crack C upwards, ending inside the rock. A and B stay two
// cracks (they do not join through the band), each ends at the face instead of running along the
// band to the block's corners, and C does not reach a face. The band alone is no crack. The same
// block with an open gap (no particles) instead of the band: A ends at the gap, a free face too.
TEST(Fragments, CracksEndAtTheFreeFaceTheyReach) {
    const double dx = 1e-3;
    Vec3 c(60 * dx, 40.5 * dx, 0.0);
    const double down = -kPi / 2, beside = -kPi / 2 + 35.0 * kPi / 180.0, up = kPi / 2;
    auto field = [&](bool band) {
        Particles<2> P = lattice<2>({120, 100}, dx);
        std::mt19937_64 rng(5);
        for (std::size_t a = 0; a < P.size(); ++a) {
            const Eigen::Vector2d d = P.x[a] - c.head<2>();
            if (d.norm() < 4 * dx) { P.material[a] = kGas; continue; }
            P.damage[a] = 0.6 * static_cast<double>(rng() >> 11) / 9007199254740992.0;  // < 0.9
            if (d.norm() < 10 * dx || (band && P.x[a][1] < 3 * dx)) P.damage[a] = 1.0;
            for (const auto& [t, to] : {std::pair{down, 50.0}, std::pair{beside, 60.0}, std::pair{up, 30.0}}) {
                const Eigen::Vector2d e(std::cos(t), std::sin(t));
                if (d.dot(e) > 9 * dx && d.dot(e) < to * dx && std::abs(d[0] * e[1] - d[1] * e[0]) < 0.75 * dx)
                    P.damage[a] = 1.0;
            }
        }
        return P;
    };
    FragmentOptions opt;
    opt.holes = {{c}};
    auto describe = [dx](const HoleReport& r) {
        std::string list;
        for (const RadialCrack& k : r.cracks)
            list += "angle " + std::to_string(k.angle) + " r " + std::to_string(k.rInner / dx) + ".." +
                    std::to_string(k.rOuter / dx) + " dx" + (k.reachesFace ? " to the face" : "") +
                    (k.fromCrushedZone ? " (from crushed zone)\n" : "\n");
        return list;
    };
    const HoleReport h = findFragments(field(true), {kRock}, opt).holes[0];
    const std::string list = describe(h);
    ASSERT_EQ(h.crackCount, 3) << list;
    EXPECT_EQ(h.cracksToFace, 2) << list;
    ASSERT_EQ(h.cracks.size(), 3u) << list;  // the band is not a crack
    // Sorted by angle: A (-pi/2), B (-0.96), C (pi/2). A sample sees rock within hbar = 1.2 dx of
    // a particle, so the circles see the face at the last particle row, 40 dx below the centre,
    // plus hbar, and B reach the band (top row at 2.5 dx) at (40.5 - 2.5) dx / cos 35 + hbar, less
    // the hbar of arc by which arcs link; circles are 0.6 dx apart.
    const RadialCrack &A = h.cracks[0], &B = h.cracks[1], &C = h.cracks[2];
    EXPECT_NEAR(A.angle, down, 0.1);
    EXPECT_NEAR(B.angle, beside, 0.1);
    EXPECT_NEAR(C.angle, up, 0.1);
    EXPECT_TRUE(A.reachesFace);
    EXPECT_TRUE(B.reachesFace);
    EXPECT_FALSE(C.reachesFace);
    EXPECT_NEAR(A.rOuter, 41.2 * dx, 0.75 * dx) << list;
    EXPECT_NEAR(B.rOuter, 38 * dx / std::cos(35.0 * kPi / 180.0), 2.0 * dx) << list;
    EXPECT_NEAR(C.rOuter, 30 * dx, 1.5 * dx) << list;
    EXPECT_NEAR(A.length, A.rOuter - h.holeRadius, 1e-12);
    EXPECT_GE(A.rOuter, A.faceRadius);
    // The same wherever the hole sits on the lattice (the field moves with it): the exterior void
    // was read at the raster cell of a sample, whose centre can be within hbar of the face's
    // particles while the sample is not, and in 7 of these 20 shifts the band joined A and B into
    // one crack or was listed as cracks of its own (a review's finding).
    for (double sx : {0.0, 0.13, 0.27, 0.41})
        for (double sy : {0.0, 0.07, 0.19, 0.33, 0.45}) {
            c = Vec3((60 + sx) * dx, (40.5 + sy) * dx, 0.0);
            opt.holes = {{c}};
            const HoleReport shifted = findFragments(field(true), {kRock}, opt).holes[0];
            EXPECT_EQ(shifted.crackCount, 3) << "shift " << sx << ", " << sy << " dx:\n" << describe(shifted);
            EXPECT_EQ(shifted.cracksToFace, 2) << "shift " << sx << ", " << sy << " dx:\n" << describe(shifted);
            EXPECT_EQ(shifted.cracks.size(), 3u) << "shift " << sx << ", " << sy << " dx:\n" << describe(shifted);
        }
    c = Vec3(60 * dx, 40.5 * dx, 0.0);
    opt.holes = {{c}};

    // The same cracks without the band, the block cut at 16 dx < y < 20 dx by an open gap (no
    // particles): A and B end at the gap's upper face, a free face without damage, met
    // perpendicularly by A (its last row 20 dx below the centre, seen at 20 dx + hbar) and at
    // 35 degrees by B (20 dx / cos 35, less the linking hbar of arc). An enclosed void of 6 x 6 dx
    // on C's path, 18-24 dx above the centre (an opened crack, not a face), cuts C in two, and
    // neither part reaches a face.
    Particles<2> gap = field(false);
    auto removed = [&](const Particles<2>::Vec& x) {
        return (x[1] > 16 * dx && x[1] < 20 * dx) ||
               (std::abs(x[0] - c[0]) < 3 * dx && x[1] > c[1] + 18 * dx && x[1] < c[1] + 24 * dx);
    };
    std::vector<std::size_t> order;
    for (std::size_t a = 0; a < gap.size(); ++a)
        if (!removed(gap.x[a])) order.push_back(a);
    const std::size_t kept = order.size();
    for (std::size_t a = 0; a < gap.size(); ++a)
        if (removed(gap.x[a])) order.push_back(a);
    gap.reorder(order);
    gap.resize(kept);
    const HoleReport g = findFragments(gap, {kRock}, opt).holes[0];
    const std::string glist = describe(g);
    ASSERT_EQ(g.crackCount, 3) << glist;
    EXPECT_EQ(g.cracksToFace, 2) << glist;
    for (const RadialCrack& k : g.cracks) {
        if (!k.fromCrushedZone) {  // A's and B's parts below the gap reach it; C's beyond the void
            EXPECT_EQ(k.reachesFace, std::abs(k.angle - up) > 0.1) << glist;
            continue;
        }
        if (std::abs(k.angle - down) < 0.1) EXPECT_NEAR(k.rOuter, 21.2 * dx, 0.75 * dx) << glist;
        else if (std::abs(k.angle - beside) < 0.1)
            EXPECT_NEAR(k.rOuter, 20 * dx / std::cos(35.0 * kPi / 180.0), 2.0 * dx) << glist;
        else EXPECT_FALSE(k.reachesFace) << glist;
    }

    // The same with the gap and the enclosed void filled with explosive products (gas particles on
    // the removed lattice points: products vented into the joint and into the opening): a fluid
    // does not close a void, so the cracks end at the gap's face as before, and the opening on C's
    // path, still enclosed by rock, is not a face. (Until 2026-12-21 the products hid the face:
    // no crack reached one.)
    Particles<2> vented = field(false);
    for (std::size_t a = 0; a < vented.size(); ++a)
        if (removed(vented.x[a])) vented.material[a] = kGas;
    const HoleReport v = findFragments(vented, {kRock}, opt).holes[0];
    EXPECT_EQ(v.crackCount, g.crackCount) << describe(v);
    EXPECT_EQ(v.cracksToFace, 2) << describe(v);
    EXPECT_EQ(describe(v), glist);
}

// Crushed rock out to the farthest rock particle: the crushed radius is the block's, flagged.
TEST(Fragments, CrushedToTheEdgeIsFlagged) {
    CrackField f = crackField();
    for (std::size_t a = 0; a < f.P.size(); ++a) f.P.damage[a] = 1.0;
    FragmentOptions opt;
    opt.holes = {{f.centre}};
    const HoleReport h = findFragments(f.P, {kRock}, opt).holes[0];
    EXPECT_TRUE(h.crushedToEdge);
    EXPECT_GT(h.crushedRadius, 59 * f.dx);  // the corners of the 120 dx block: 84 dx
    EXPECT_NE(fragmentsJson(findFragments(f.P, {kRock}, opt)).str().find("\"crushed_to_edge\": true"), std::string::npos);
    // and a crushed disc inside the block is not
    EXPECT_FALSE(findFragments(crackField().P, {kRock}, opt).holes[0].crushedToEdge);
    // Crushed to the edge, no ring lies beyond the crushed zone: the PPV rings are reported, but
    // nothing is fitted and no fit_to is written (it would be 0, a distance nothing was fitted to).
    f.P.peakSpeed.assign(f.P.size(), 1.0);
    const FragmentReport R = findFragments(f.P, {kRock}, opt);
    ASSERT_FALSE(R.holes[0].ppvDistance.empty());
    EXPECT_EQ(R.holes[0].ppvRings, 0);
    EXPECT_FALSE(R.holes[0].ppvFitted);
    const std::string json = fragmentsJson(R).str();
    EXPECT_NE(json.find("\"rings_fitted\": 0"), std::string::npos) << json;
    EXPECT_EQ(json.find("\"fit_to\""), std::string::npos) << json;
}

// The blast hole of a charge: an elongated 3D charge has its axis and half-length; a compact one,
// and every 2D charge, has none.
TEST(Fragments, BlastHolesOfCharges) {
    // charges of the points of an n lattice (spacing 1 mm) inside `inside` (in units of dx), masses massOf(x)
    auto holesOf = [](int dim, const std::function<bool(const Vec3&)>& inside, const Eigen::Vector3i& n,
                      const std::function<double(const Vec3&)>& massOf = [](const Vec3&) { return 1.0; }) {
        const double dx = 1e-3;
        std::vector<Vec3> x;
        std::vector<double> mass, spacing;
        std::vector<bool> explosive;
        for (int k = 0; k < n[2]; ++k)
            for (int j = 0; j < n[1]; ++j)
                for (int i = 0; i < n[0]; ++i) {
                    x.emplace_back((i + 0.5) * dx, (j + 0.5) * dx, dim == 3 ? (k + 0.5) * dx : 0.0);
                    mass.push_back(massOf(x.back()));
                    spacing.push_back(dx);
                    explosive.push_back(inside(x.back() / dx));
                }
        return blastHoles(x, mass, spacing, explosiveCharges(x, spacing, explosive), dim);
    };
    // a cylinder of radius 4 along z, 24 long, centred at (10, 10, 15) (units of dx)
    auto cylinder = [](const Vec3& p) {
        return (p.head<2>() - Eigen::Vector2d(10, 10)).norm() < 4 && std::abs(p[2] - 15) < 12;
    };
    const std::vector<BlastHole> c = holesOf(3, cylinder, {20, 20, 30});
    ASSERT_EQ(c.size(), 1u);
    EXPECT_NEAR((c[0].centre - Vec3(0.010, 0.010, 0.015)).norm(), 0.0, 1e-12);
    EXPECT_EQ(c[0].axis, Vec3::UnitZ());
    EXPECT_NEAR(c[0].halfLength, 0.012, 1e-12);  // cells from z = 3 to 27
    EXPECT_DOUBLE_EQ(c[0].spacing, 1e-3);
    // heavier in its top quarter (a booster): centred on the middle of its length, not on its mass
    const std::vector<BlastHole> heavy =
        holesOf(3, cylinder, {20, 20, 30}, [](const Vec3& p) { return p[2] > 0.021 ? 3.0 : 1.0; });
    ASSERT_EQ(heavy.size(), 1u);
    EXPECT_EQ(heavy[0].axis, Vec3::UnitZ());
    EXPECT_NEAR((heavy[0].centre - Vec3(0.010, 0.010, 0.015)).norm(), 0.0, 1e-12);
    EXPECT_NEAR(heavy[0].halfLength, 0.012, 1e-12);
    // an inclined charge points up whichever way it leans, and a horizontal one along its first
    // largest component: a rod 20 long, radius 2, through (12, 10, 12) along d
    auto rod = [](const Vec3& d) {
        return [d](const Vec3& p) {
            const Vec3 r = p - Vec3(12, 10, 12);
            const double s = r.dot(d);
            return std::abs(s) < 10 && (r - s * d).norm() < 2;
        };
    };
    for (const Vec3& d : {Vec3(-std::sin(kPi / 3), 0.0, std::cos(kPi / 3)), Vec3(std::sin(kPi / 3), 0.0, -std::cos(kPi / 3)),
                          Vec3(-1.0, 0.0, 1.0).normalized(), Vec3(1.0, -1.0, 0.0).normalized()}) {
        SCOPED_TRACE(d.transpose());
        const std::vector<BlastHole> r = holesOf(3, rod(d), {24, 20, 24});
        ASSERT_EQ(r.size(), 1u);
        const Vec3 e = d.z() < 0 || (d.z() == 0 && d.x() < 0) ? Vec3(-d) : d;
        EXPECT_GT(r[0].axis.dot(e), std::cos(1.0 * kPi / 180.0)) << r[0].axis.transpose();
    }
    // a thin rod along a body diagonal, radius 0.8: its points touch only across body diagonals
    // (sqrt 3 spacings), and it is one charge (with links up to 1.5 spacings it fell apart)
    const std::vector<BlastHole> thin = holesOf(3, [](const Vec3& p) {
        const Vec3 d = Vec3(1, 1, 1).normalized(), r = p - Vec3(10, 10, 10);
        const double s = r.dot(d);
        return std::abs(s) < 8 && (r - s * d).norm() < 0.8;
    }, {20, 20, 20});
    ASSERT_EQ(thin.size(), 1u);
    EXPECT_GT(thin[0].axis.dot(Vec3(1, 1, 1).normalized()), std::cos(1.0 * kPi / 180.0)) << thin[0].axis.transpose();
    // two particles in a row: too short to be a cylinder
    const std::vector<BlastHole> pair = holesOf(3, [](const Vec3& p) { return p[1] < 1 && p[2] < 1 && p[0] < 2; }, {6, 6, 6});
    ASSERT_EQ(pair.size(), 1u);
    EXPECT_EQ(pair[0].axis, Vec3::Zero());
    // a box charge 20 long along x, 3 x 3 across, and a 6 x 6 x 6 cube beside it
    auto two = [](const Vec3& p) {
        return (p[0] > 2 && p[0] < 22 && p[1] > 2 && p[1] < 5 && p[2] > 2 && p[2] < 5) ||
               (p[0] > 5 && p[0] < 11 && p[1] > 10 && p[1] < 16 && p[2] > 2 && p[2] < 8);
    };
    const std::vector<BlastHole> b = holesOf(3, two, {24, 18, 10});
    ASSERT_EQ(b.size(), 2u);
    EXPECT_EQ(b[0].axis, Vec3::UnitX());
    EXPECT_NEAR(b[0].halfLength, 0.010, 1e-12);
    EXPECT_EQ(b[1].axis, Vec3::Zero());
    EXPECT_EQ(b[1].halfLength, 0.0);
    EXPECT_NEAR((b[1].centre - Vec3(0.008, 0.013, 0.005)).norm(), 0.0, 1e-12);
    // 2D: a long strip is still a cross-section
    const std::vector<BlastHole> s = holesOf(2, [](const Vec3& p) { return p[0] < 20 && p[1] < 2; }, {24, 6, 1});
    ASSERT_EQ(s.size(), 1u);
    EXPECT_EQ(s[0].axis, Vec3::Zero());
}

// A hole's axis must be a unit vector, and only in 3D.
TEST(Fragments, RejectsABadHoleAxis) {
    Particles<3> P = lattice<3>({4, 4, 4}, 0.01);
    FragmentOptions opt;
    opt.holes = {{Vec3::Zero(), Vec3(0.0, 0.0, 2.0), 0.03, 0.01}};
    EXPECT_THROW(findFragments(P, {kRock}, opt), std::invalid_argument);
    opt.holes = {{Vec3::Zero(), Vec3::UnitZ(), 0.01, 0.01}};  // no longer than its spacing
    EXPECT_THROW(findFragments(P, {kRock}, opt), std::invalid_argument);
    opt.holes = {{Vec3::Zero(), Vec3::UnitZ(), 0.03, 0.0}};
    EXPECT_THROW(findFragments(P, {kRock}, opt), std::invalid_argument);
    Particles<2> Q = lattice<2>({4, 4}, 0.01);
    opt.holes = {{Vec3::Zero(), Vec3::UnitZ(), 0.03, 0.01}};
    EXPECT_THROW(findFragments(Q, {kRock}, opt), std::invalid_argument);
    EXPECT_NO_THROW(findFragments(P, {kRock}, opt));
}

TEST(Fragments, OutputsCsvJsonVtu) {
    const std::array<int, 2> dims{20, 20};
    Particles<2> P = lattice<2>(dims, 0.01);
    for (std::size_t a = 0; a < P.size(); ++a)
        if (coord<2>(dims, a, 0) == 9) P.damage[a] = 1.0;
    const FragmentReport R = findFragments(P, {kRock});
    ASSERT_EQ(R.fragments.size(), 2u);
    const std::string csv = fragmentsCsv(R);
    std::istringstream in(csv);
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "id,first_particle_id,particles,mass,size,diameter,x,y,z,vx,vy,vz");
    std::getline(in, line);
    EXPECT_EQ(line.rfind("0,0,180,", 0), 0u) << line;
    std::getline(in, line);
    EXPECT_EQ(line.rfind("1,10,200,", 0), 0u) << line;
    EXPECT_FALSE(std::getline(in, line));
    const std::string json = fragmentsJson(R).str();
    EXPECT_NE(json.find("\"fragments\": 2"), std::string::npos) << json;
    EXPECT_NE(json.find("\"intact_particles\": 380"), std::string::npos) << json;
    const VtuField v = fragmentVtuField(R);
    EXPECT_EQ(v.name, "fragment");
    ASSERT_EQ(v.data.size(), P.size());
    EXPECT_EQ(v.data[9], -1.0);
    EXPECT_EQ(v.data[10], 1.0);
    const auto dir = std::filesystem::temp_directory_path() / ("blastsph_fragments_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    writeFragmentReport(dir, R);
    EXPECT_EQ(textOf(dir / "fragments.csv"), csv);
    EXPECT_EQ(textOf(dir / "fragments.json"), json + "\n");
    std::filesystem::remove_all(dir);
}

TEST(Fragments, RejectsInconsistentInput) {
    Particles<2> P = lattice<2>({4, 4}, 0.01);
    FragmentOptions opt;
    opt.holes = {{Vec3::Zero()}, {Vec3::Ones()}};
    opt.holeRadii = {0.01};
    EXPECT_THROW(findFragments(P, {kRock}, opt), std::invalid_argument);
    P.damage.pop_back();
    EXPECT_THROW(findFragments(P, {kRock}), std::invalid_argument);
}

namespace {

/// Writes P as a snapshot VTU at `time`, with the fields the fragment analysis reads (velocity
/// with `velocityComponents` components, zero; a run writes 3).
template <int D>
void writeSnapshotOf(const Particles<D>& P, const std::filesystem::path& vtu, double time, int velocityComponents = 3) {
    const std::size_t n = P.size();
    std::vector<std::array<double, 3>> pts(n);
    VtuField id{"id", 1, {}}, mat{"material", 1, {}}, mass{"mass", 1, P.mass}, rho{"density", 1, P.rho},
        h{"smoothing_length", 1, P.h}, damage{"damage", 1, P.damage},
        vel{"velocity", velocityComponents, std::vector<double>(n * velocityComponents, 0.0)};
    for (std::size_t a = 0; a < n; ++a) {
        const Vec3 x = embed<D>(P.x[a]);
        pts[a] = {x[0], x[1], x[2]};
        id.data.push_back(static_cast<double>(P.id[a]));
        mat.data.push_back(P.material[a]);
    }
    writeVtu(vtu, pts, {id, mat, mass, rho, h, damage, vel}, time);
}

/// A 1D granite bar (50 particles) and a snapshot of it: `velocityComponents` values a particle
/// in its velocity field (a run writes 3).
struct SnapshotOfABar {
    std::filesystem::path dir, vtu;
    CaseSpec spec;
    /// `edit` changes the particles before they are written (damage, a NaN position).
    explicit SnapshotOfABar(int velocityComponents, const std::function<void(Particles<1>&)>& edit = {},
                            double time = 0.0) {
        dir = std::filesystem::temp_directory_path() / ("blastsph_fragment_run_" + std::to_string(::getpid()));
        std::filesystem::remove_all(dir);
        std::filesystem::create_directories(dir);
        std::ofstream(dir / "bar.toml")
            << "[case]\ndimension = 1\nend_time = 1e-6\n\n[[material]]\nname = \"granite\"\ntype = \"rock\"\n"
               "rho0 = 2261.0\nE = 17.83e9\nnu = 0.271\nsigma_c = 106e6\nsigma_t = 5e6\n\n[[region]]\n"
               "material = \"granite\"\nspacing = 0.02\nshape = { type = \"segment\", min = 0.0, max = 1.0 }\n";
        spec = readCase(dir / "bar.toml");
        Particles<1> P = setupParticles<1>(spec);
        if (edit) edit(P);
        vtu = dir / "snap.vtu";
        writeSnapshotOf<1>(P, vtu, time, velocityComponents);
    }
    ~SnapshotOfABar() { std::filesystem::remove_all(dir); }
};

/// The message of the std::runtime_error that f throws ("" if none).
std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    ADD_FAILURE() << "no exception";
    return "";
}

}  // namespace

TEST(FragmentRun, AnalysesASnapshotOfTheCase) {
    const SnapshotOfABar s(3, {}, 2.5e-7);  // a snapshot at 0.25 us
    const std::string summary = fragmentsFromSnapshot(s.spec, s.vtu, s.dir / "out", 0.9);
    EXPECT_NE(summary.find("fragments: 1 "), std::string::npos) << summary;
    EXPECT_TRUE(std::filesystem::exists(s.dir / "out" / "fragments.csv"));
    EXPECT_EQ(readVtu(s.dir / "out" / "fragments.vtu").time, 2.5e-7) << "labelled with the snapshot's time";
}

// A velocity of one component (n values where 3n are needed) is an error naming the snapshot and
// the field; the analysis used to read past the end of the array.
TEST(FragmentRun, VelocityWithOneComponentIsAnError) {
    const SnapshotOfABar s(1);
    const std::string what = errorOf([&] { fragmentsFromSnapshot(s.spec, s.vtu, s.dir / "out", 0.9); });
    EXPECT_EQ(what.rfind(s.vtu.string() + ": ", 0), 0u) << what;
    EXPECT_NE(what.find("field velocity has 1 components"), std::string::npos) << what;
    EXPECT_FALSE(std::filesystem::exists(s.dir / "out"));
}

// An output folder (-o) that is a regular file: the error names it, not the snapshot, and the
// file is left as it was.
TEST(FragmentRun, OutputFolderThatIsAFileIsNamed) {
    const SnapshotOfABar s(3);
    const auto out = s.dir / "plainfile";
    std::ofstream(out) << "keep\n";
    const std::string what = errorOf([&] { fragmentsFromSnapshot(s.spec, s.vtu, out, 0.9); });
    EXPECT_EQ(what.rfind(out.string() + ": ", 0), 0u) << what;
    EXPECT_NE(what.find("not a directory"), std::string::npos) << what;
    EXPECT_EQ(what.find(s.vtu.string()), std::string::npos) << what;
    EXPECT_EQ(textOf(out), "keep\n");
}

// A snapshot with a non-finite position (a blow-up's last state) is refused, naming the particle;
// an infinite one used to make the analysis loop for ever.
TEST(FragmentRun, NonFinitePositionIsAnError) {
    for (double bad : {std::nan(""), HUGE_VAL}) {
        const SnapshotOfABar s(3, [&](Particles<1>& P) { P.x[7][0] = bad; });
        const std::string what = errorOf([&] { fragmentsFromSnapshot(s.spec, s.vtu, s.dir / "out", 0.9); });
        EXPECT_EQ(what.rfind(s.vtu.string() + ": ", 0), 0u) << what;
        EXPECT_NE(what.find("particle 7"), std::string::npos) << what;
        EXPECT_NE(what.find("non-finite position"), std::string::npos) << what;
    }
    // the field that is wrong is the one named (a NaN damage was reported as a bad position,
    // mass, density or smoothing length)
    const SnapshotOfABar s(3, [&](Particles<1>& P) { P.damage[4] = std::nan(""); });
    const std::string what = errorOf([&] { fragmentsFromSnapshot(s.spec, s.vtu, s.dir / "out", 0.9); });
    EXPECT_NE(what.find("particle 4 (id 4) has a non-finite damage ("), std::string::npos) << what;
    EXPECT_EQ(what.find("position"), std::string::npos) << what;
}

// The size distribution of an earlier analysis into the same folder does not outlive one that
// finds fewer than two fragments (it used to stay beside a fragments.json of 1 fragment).
TEST(FragmentRun, FewerThanTwoFragmentsRemoveAnEarlierDistribution) {
    // damage 0.5 everywhere but particle 0, and 1 at particle 25: two fragments below damage 0.9
    // (the bar cut at 25), one (particle 0) below 0.4
    const SnapshotOfABar cut(3, [](Particles<1>& P) {
        for (std::size_t a = 1; a < P.size(); ++a) P.damage[a] = 0.5;
        P.damage[25] = 1.0;
    });
    const auto out = cut.dir / "out";
    const std::string two = fragmentsFromSnapshot(cut.spec, cut.vtu, out, 0.9);
    EXPECT_NE(two.find("fragments: 2 "), std::string::npos) << two;
    ASSERT_TRUE(std::filesystem::exists(out / "passing.csv"));
    ASSERT_TRUE(std::filesystem::exists(out / "size_distribution.json"));
    EXPECT_NE(two.find("only 2 fragments: the percentiles and fits below are indicative"), std::string::npos) << two;
    // and the fits say why there are none (the summary was silent)
    EXPECT_NE(two.find("Rosin-Rammler: no fit (2 distinct sizes, too few)"), std::string::npos) << two;
    EXPECT_NE(two.find("Swebrec: no fit (2 distinct sizes, too few)"), std::string::npos) << two;
    EXPECT_EQ(two.find("single particles"), std::string::npos) << two;
    const std::string one = fragmentsFromSnapshot(cut.spec, cut.vtu, out, 0.4);
    EXPECT_NE(one.find("fragments: 1 "), std::string::npos) << one;
    EXPECT_NE(one.find("1 of the 1 fragments are single particles"), std::string::npos) << one;
    EXPECT_FALSE(std::filesystem::exists(out / "passing.csv"));
    EXPECT_FALSE(std::filesystem::exists(out / "size_distribution.json"));
}

// The history of a run: every snapshot in name order, each analysed into its own folder, one CSV
// row per snapshot (the bar has no charge: the hole columns are empty); the run's folder or its
// snapshots/ give the same. A folder without snapshots, or a file, is an error naming it.
TEST(FragmentRun, HistoryOfEverySnapshotOfARun) {
    const auto run = std::filesystem::temp_directory_path() / ("blastsph_history_" + std::to_string(::getpid()));
    std::filesystem::remove_all(run);
    std::filesystem::create_directories(run / "snapshots");
    std::ofstream(run / "used_parameters.toml") << kUsedParametersHeader << "a bar\n";  // a run's folder
    CaseSpec spec;
    {
        const SnapshotOfABar intact(3);
        std::filesystem::copy_file(intact.vtu, run / "snapshots" / "snap_0000.vtu");
    }
    {
        const SnapshotOfABar cut(3, [](Particles<1>& P) { P.damage[25] = 1.0; });
        std::filesystem::copy_file(cut.vtu, run / "snapshots" / "snap_0001.vtu");
        spec = cut.spec;
    }
    std::filesystem::copy_file(run / "snapshots" / "snap_0000.vtu", run / "snapshots" / "stopped_state.vtu");
    const std::string table = fragmentHistory(spec, run, run, 0.9);
    const std::vector<std::string> rows = linesOf(run / "fragments_history.csv");
    ASSERT_EQ(rows.size(), 3u) << table;  // header, two snapshots (not the stopped state)
    EXPECT_EQ(rows[1], "0,snap_0000.vtu,,,,,,,,1,1,,,") << table;
    EXPECT_EQ(rows[2].rfind("0,snap_0001.vtu,,,,,,,,2,", 0), 0u) << rows[2];
    EXPECT_TRUE(std::filesystem::exists(run / "fragments_history" / "snap_0001" / "fragments.json"));
    EXPECT_EQ(runSnapshots(run / "snapshots"), runSnapshots(run));

    // A damaged snapshot stops the analysis before anything is replaced: the earlier history (its
    // CSV and every snapshot's folder, here one marked as older) is intact and no staging folder
    // is left. (The analysis used to rewrite the snapshots' folders one by one up to the bad one.)
    std::ofstream(run / "fragments_history" / "snap_0000" / "fragments.json") << "{\"older\": true}\n";
    const std::string csvBefore = textOf(run / "fragments_history.csv");
    std::ofstream(run / "snapshots" / "snap_0002.vtu", std::ios::binary)
        << textOf(run / "snapshots" / "snap_0001.vtu").substr(0, 1000);
    EXPECT_NE(errorOf([&] { fragmentHistory(spec, run, run, 0.9); }).find("snap_0002.vtu"), std::string::npos);
    {  // a run writing into the folder (it holds the folder's lock): refused, nothing touched
        const DirectoryLock running(run);
        const std::string what = errorOf([&] { fragmentHistory(spec, run, run, 0.9); });
        EXPECT_NE(what.find("another blastsph run"), std::string::npos) << what;
        EXPECT_NE(what.find(run.string()), std::string::npos) << what;
        const SnapshotOfABar one(3);
        EXPECT_NE(errorOf([&] { fragmentsFromSnapshot(one.spec, one.vtu, run, 0.9); }).find("another blastsph run"),
                  std::string::npos);
        // and so is one into a folder inside the run's, new or not (a snapshot's own
        // snap_NNNN_fragments/ is one), without leaving a lock file there
        for (const auto& inside : {run / "snapshots" / "snap_0001_fragments", run / "fragments_history"}) {
            const std::string refused = errorOf([&] { fragmentsFromSnapshot(one.spec, one.vtu, inside, 0.9); });
            EXPECT_NE(refused.find("another blastsph run"), std::string::npos) << inside << ": " << refused;
            EXPECT_FALSE(std::filesystem::exists(inside / DirectoryLock::kFileName)) << inside;
        }
        EXPECT_FALSE(std::filesystem::exists(run / "snapshots" / "snap_0001_fragments"));
        // a folder above with a lock file that is not a run's (an analysis once wrote there) does
        // not stand in the way of one below it, even while it is locked
        const auto plain = run.parent_path() / ("blastsph_plain_" + std::to_string(::getpid()));
        std::filesystem::create_directories(plain);
        const DirectoryLock other(plain);
        EXPECT_NO_THROW(fragmentsFromSnapshot(one.spec, one.vtu, plain / "out", 0.9));
        std::filesystem::remove_all(plain);
    }
    EXPECT_EQ(textOf(run / "fragments_history.csv"), csvBefore);
    EXPECT_EQ(textOf(run / "fragments_history" / "snap_0000" / "fragments.json"), "{\"older\": true}\n");
    EXPECT_TRUE(std::filesystem::exists(run / "fragments_history" / "snap_0001" / "fragments.json"));
    EXPECT_FALSE(std::filesystem::exists(run / "fragments_history" / "snap_0002"));
    for (const auto& e : std::filesystem::directory_iterator(run))
        EXPECT_EQ(e.path().filename().string().find(".fragments_history"), std::string::npos) << e.path();
    std::filesystem::remove(run / "snapshots" / "snap_0002.vtu");
    // and the history made again replaces the old one whole
    fragmentHistory(spec, run, run, 0.9);
    EXPECT_TRUE(std::filesystem::exists(run / "fragments_history" / "snap_0001" / "fragments.json"));

    std::filesystem::create_directories(run / "empty");
    EXPECT_NE(errorOf([&] { fragmentHistory(spec, run / "empty", run / "out", 0.9); })
                  .find((run / "empty").string() + ": holds no snapshot"), std::string::npos);
    EXPECT_NE(errorOf([&] { runSnapshots(run / "fragments_history.csv"); }).find("not a folder"), std::string::npos);
    std::filesystem::remove_all(run);
}

namespace {

/// An empty temporary folder named prefix + the process id.
std::filesystem::path freshTempDir(const std::string& prefix) {
    const auto dir = std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

/// [case] and the two materials of the hole tests: a granite given inline, the emulsion's file.
std::string holeCaseHead(int dim) {
    return "[case]\ndimension = " + std::to_string(dim) +
           "\nend_time = 1e-6\n\n[[material]]\nname = \"granite\"\ntype = \"rock\"\n"
           "rho0 = 2261.0\nE = 17.83e9\nnu = 0.271\nsigma_c = 106e6\nsigma_t = 5e6\n\n"
           "[[material]]\nname = \"emulsion\"\nfile = \"data/explosives/emulsion.toml\"\n\n";
}

/// A [[region]] of the hole tests: `material` at 1 mm spacing in `shape` (an inline TOML table).
std::string region(const std::string& material, const std::string& shape) {
    return "[[region]]\nmaterial = \"" + material + "\"\nspacing = 1e-3\nshape = " + shape + "\n\n";
}

/// Writes the case `text` as dir/name.toml, sets it up and analyses the particles as set up, as
/// the end of a run would, into dir/name; returns the summary.
template <int D>
std::string analyseSetUp(const std::filesystem::path& dir, const std::string& name, const std::string& text) {
    std::ofstream(dir / (name + ".toml")) << text;
    const CaseSpec spec = readCase(dir / (name + ".toml"));
    const Particles<D> P = setupParticles<D>(spec);
    return writeFragmentAnalysis<D>(P, spec, chargeHoles<D>(spec, P), dir / name, 0.9, 0.0);
}

}  // namespace

// An inclined charge (a cylinder from start to end) is a cylindrical hole along its own axis.
TEST(FragmentRun, InclinedChargeIsAHoleAlongItsAxis) {
    const auto dir = freshTempDir("blastsph_inclined_");
    std::ofstream(dir / "inclined.toml")
        << holeCaseHead(3) + region("granite", "{ type = \"box\", min = [0.0, 0.0, 0.0], max = [0.03, 0.02, 0.03] }") +
           region("emulsion", "{ type = \"cylinder\", start = [0.006, 0.01, 0.004], end = [0.024, 0.01, 0.028], radius = 0.003 }") +
           "[[detonator]]\nposition = [0.015, 0.01, 0.016]\n";
    const CaseSpec spec = readCase(dir / "inclined.toml");
    const Particles<3> P = setupParticles<3>(spec);
    const std::vector<BlastHole> holes = chargeHoles<3>(spec, P);
    ASSERT_EQ(holes.size(), 1u);
    const Vec3 axis = Vec3(0.018, 0.0, 0.024).normalized();  // (3, 0, 4) / 5
    EXPECT_GT(holes[0].axis.dot(axis), std::cos(0.5 * kPi / 180.0)) << holes[0].axis.transpose();  // within 0.5 degree
    EXPECT_EQ(holes[0].axis[1], 0.0);
    // 30 mm long: its particles' cells reach within about half a spacing of each end disc
    EXPECT_NEAR(holes[0].halfLength, 0.015, 0.5e-3 + 1e-12);
    EXPECT_NEAR((holes[0].centre - Vec3(0.015, 0.01, 0.016)).norm(), 0.0, 0.5e-3);
    const std::string summary = writeFragmentAnalysis<3>(P, spec, holes, dir / "out", 0.9, 0.0);
    EXPECT_NE(summary.find("hole 0 (cylindrical, axis (0.6"), std::string::npos) << summary;
    EXPECT_NE(summary.find("along its axis, bottom to top (5 planes"), std::string::npos) << summary;
    // a horizontal hole's profile runs from its end at -axis, not "bottom to top"
    std::ofstream(dir / "horizontal.toml")
        << holeCaseHead(3) + region("granite", "{ type = \"box\", min = [0.0, 0.0, 0.0], max = [0.03, 0.02, 0.03] }") +
           region("emulsion", "{ type = \"cylinder\", start = [0.004, 0.01, 0.015], end = [0.026, 0.01, 0.015], radius = 0.003 }") +
           "[[detonator]]\nposition = [0.015, 0.01, 0.015]\n";
    const CaseSpec flat = readCase(dir / "horizontal.toml");
    const Particles<3> Q = setupParticles<3>(flat);
    const std::string across = writeFragmentAnalysis<3>(Q, flat, chargeHoles<3>(flat, Q), dir / "out2", 0.9, 0.0);
    EXPECT_NE(across.find("along its axis, from its end at -axis (5 planes"), std::string::npos) << across;
    std::filesystem::remove_all(dir);
}

// The summary says why a hole has no crack count: 1D, or no rock of its own measured.
TEST(FragmentRun, SummarySaysWhyAHoleHasNoCracks) {
    const auto dir = freshTempDir("blastsph_nocracks_");
    const std::string s1 = analyseSetUp<1>(
        dir, "line",
        holeCaseHead(1) + region("granite", "{ type = \"segment\", min = 0.0, max = 0.02 }") +
                          region("emulsion", "{ type = \"segment\", min = 0.008, max = 0.012 }") +
                          "[[detonator]]\nposition = 0.01\n");
    EXPECT_NE(s1.find("no cracks (1D)"), std::string::npos) << s1;
    // a second charge in the air beside the block owns no rock
    const std::string s2 = analyseSetUp<2>(
        dir, "two",
        holeCaseHead(2) + region("granite", "{ type = \"box\", min = [0.0, 0.0], max = [0.02, 0.02] }") +
                          region("emulsion", "{ type = \"disc\", center = [0.01, 0.01], radius = 0.003 }") +
                          region("emulsion", "{ type = \"disc\", center = [0.06, 0.01], radius = 0.003 }") +
                          "[[detonator]]\nposition = [0.01, 0.01]\n\n[[detonator]]\nposition = [0.06, 0.01]\n");
    EXPECT_NE(s2.find("hole 1: wall 0.00 mm, crushed radius 0.00 mm, no rock measured"), std::string::npos) << s2;
    EXPECT_EQ(s2.find("hole 0: wall 0.00 mm"), std::string::npos) << s2;
    // a cylinder no longer than two rock spacings: the rock beside it is measured a spacing in from
    // its ends, so none is; the summary says so rather than blaming another hole
    const std::string s3 = analyseSetUp<3>(
        dir, "short",
        holeCaseHead(3) +
            "[[region]]\nmaterial = \"granite\"\nspacing = 5e-3\nshape = { type = \"box\", min = [0.0, 0.0, 0.0], "
            "max = [0.04, 0.04, 0.04] }\n\n" +
            region("emulsion", "{ type = \"cylinder\", start = [0.02, 0.02, 0.016], end = [0.02, 0.02, 0.024], radius = 0.0015 }") +
            "[[detonator]]\nposition = [0.02, 0.02, 0.02]\n");
    EXPECT_NE(s3.find("(cylindrical, axis (0, 0, 1)"), std::string::npos) << s3;
    EXPECT_NE(s3.find("no rock measured (the rock beside a cylinder is measured a spacing, 5.00 mm, in from its ends"),
              std::string::npos) << s3;
    std::filesystem::remove_all(dir);
}

// A hole fires when its charge's first particle is lit: a hole analysed before then is flagged, so
// that the damage another charge's wave did to its rock is not read as its own; a hole that is
// never lit (set-up refuses such a charge, but the analysis takes holes from its callers) never fires.
TEST(FragmentRun, AHoleNotYetFiredIsFlagged) {
    const auto dir = freshTempDir("blastsph_delay_");
    const std::string head = holeCaseHead(2) + region("granite", "{ type = \"box\", min = [0.0, 0.0], max = [0.04, 0.02] }") +
                             region("emulsion", "{ type = \"disc\", center = [0.01, 0.01], radius = 0.003 }") +
                             region("emulsion", "{ type = \"disc\", center = [0.03, 0.01], radius = 0.003 }") +
                             "[[detonator]]\nposition = [0.01, 0.01]\n\n";
    std::ofstream(dir / "delay.toml") << head + "[[detonator]]\nposition = [0.032, 0.01]\ntime = 25e-6\n";
    const CaseSpec spec = readCase(dir / "delay.toml");
    const Particles<2> P = setupParticles<2>(spec);
    const std::vector<BlastHole> holes = chargeHoles<2>(spec, P);
    ASSERT_EQ(holes.size(), 2u);
    // t_b = t_k + |x - x_k| / D_CJ at the particle nearest the detonator: the lattice points sit at
    // (i + 1/2) mm, so it is 0.71 mm from each detonator; D_CJ = 5500 m/s
    const double nearest = std::sqrt(0.5) * 1e-3 / 5500.0;
    EXPECT_NEAR(holes[0].firesAt, nearest, 1e-12);
    EXPECT_NEAR(holes[1].firesAt, 25e-6 + nearest, 1e-12);
    for (const double t : {1e-6, 24e-6}) {
        const std::string s = writeFragmentAnalysis<2>(P, spec, holes, dir / "early", 0.9, t);
        EXPECT_NE(s.find("hole 1 fires at 25"), std::string::npos) << s;
        EXPECT_EQ(s.find("hole 0 fires"), std::string::npos) << s;
        const std::string json = textOf(dir / "early" / "fragments.json");
        const auto second = json.find("\"1\": {");
        ASSERT_NE(second, std::string::npos) << json;
        EXPECT_NE(json.find("\"fired\": true"), std::string::npos) << json;
        EXPECT_LT(json.find("\"fired\": true"), second) << json;
        EXPECT_GT(json.find("\"fired\": false"), second) << json;
        EXPECT_NE(json.find("\"fires_at\": 2.5", second), std::string::npos) << json;
    }
    const std::string late = writeFragmentAnalysis<2>(P, spec, holes, dir / "late", 0.9, 26e-6);
    EXPECT_EQ(late.find(" fires at "), std::string::npos) << late;
    std::vector<BlastHole> unlit = holes;
    unlit[1].firesAt = std::numeric_limits<double>::infinity();
    const std::string never = writeFragmentAnalysis<2>(P, spec, unlit, dir / "never", 0.9, 1.0);
    EXPECT_NE(never.find("hole 1 is never lit"), std::string::npos) << never;
    const std::string json = textOf(dir / "never" / "fragments.json");
    const auto second = json.find("\"1\": {");
    ASSERT_NE(second, std::string::npos) << json;
    EXPECT_EQ(json.find("\"fires_at\"", second), std::string::npos) << json;
    EXPECT_NE(json.find("\"fired\": false", second), std::string::npos) << json;

    // The history of two snapshots, at 1 us and 26 us: the second hole's row at 1 us is flagged
    // (fired 0, marked * in the table), the others are not.
    const auto run = dir / "run";
    std::filesystem::create_directories(run / "snapshots");
    writeSnapshotOf<2>(P, run / "snapshots" / "snap_0000.vtu", 1e-6);
    writeSnapshotOf<2>(P, run / "snapshots" / "snap_0001.vtu", 26e-6);
    const std::string table = fragmentHistory(spec, run, run, 0.9);
    const std::vector<std::string> rows = linesOf(run / "fragments_history.csv");
    ASSERT_EQ(rows.size(), 5u) << table;
    EXPECT_EQ(rows[0].substr(rows[0].rfind(',')), ",fired");
    const std::vector<std::string> fired = {",1", ",0", ",1", ",1"};  // snapshot 0 holes 0, 1; snapshot 1
    for (std::size_t r = 1; r < rows.size(); ++r)
        EXPECT_EQ(rows[r].substr(rows[r].rfind(',')), fired[r - 1]) << rows[r];
    std::size_t marks = 0;
    for (std::size_t at = table.find("1*"); at != std::string::npos; at = table.find("1*", at + 1)) ++marks;
    EXPECT_EQ(marks, 1u) << table;
    EXPECT_EQ(table.find("0*"), std::string::npos) << table;
    std::filesystem::remove_all(dir);
}

// One hole per charge, centred on the charge: a disc charge lit by two detonators either side of
// its centre is one hole at the disc's centre (every detonator used to be a hole, on itself).
TEST(FragmentRun, OneHolePerChargeAtItsCentre) {
    const auto dir = freshTempDir("blastsph_holes_");
    const std::string summary = analyseSetUp<2>(
        dir, "out",
        holeCaseHead(2) + region("granite", "{ type = \"box\", min = [0.0, 0.0], max = [0.02, 0.02] }") +
                          region("emulsion", "{ type = \"disc\", center = [0.01, 0.01], radius = 0.003 }") +
                          "[[detonator]]\nposition = [0.008, 0.01]\n\n[[detonator]]\nposition = [0.0115, 0.0105]\n");
    EXPECT_NE(summary.find("hole 0:"), std::string::npos) << summary;
    EXPECT_EQ(summary.find("hole 1:"), std::string::npos) << summary;
    const std::string json = textOf(dir / "out" / "fragments.json");
    const auto at = json.find("\"centre\"");
    ASSERT_NE(at, std::string::npos) << json;
    double cx = 0, cy = 0;
    ASSERT_EQ(std::sscanf(json.c_str() + json.find('[', at), "[%lf, %lf", &cx, &cy), 2) << json.substr(at, 80);
    EXPECT_NEAR(cx, 0.01, 1e-12);
    EXPECT_NEAR(cy, 0.01, 1e-12);
    // the hole wall is the charge's radius, within a particle
    const auto wallAt = json.find("\"hole_radius\"");
    ASSERT_NE(wallAt, std::string::npos) << json;
    const double wall = std::strtod(json.c_str() + json.find(':', wallAt) + 1, nullptr);
    EXPECT_NEAR(wall, 0.003, 1e-3) << json.substr(wallAt, 40);
    std::filesystem::remove_all(dir);
}
