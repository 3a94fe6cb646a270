// Blast design features: charges lit only by their own detonators (delays), joints weakening
// the flaws in their band, the measurable effect of a joint on the damage, and the radial cracks
// of the cube-root crack growth law; the 3D bench with inclined, delayed holes.
#include <gtest/gtest.h>

#include <cmath>
#include <fmt/format.h>
#include <string>
#include <vector>

#include "VerifyUtil.hpp"
#include "analysis/Fragments.hpp"
#include "sim/Run.hpp"
#include "sim/SetupReport.hpp"
#include "sph/NeighborGrid.hpp"

using namespace blastsph;

TEST(BlastDesign, EachDetonatorLightsOnlyItsOwnCharge) {
    const CaseSpec spec = verify::loadCase("two_holes_delay.toml");
    const Particles<2> P = setupParticles<2>(spec);
    const double D = std::get<Jwl>(spec.materials[1].eos).Dcj;
    int holeA = 0, holeB = 0;
    for (std::size_t a = 0; a < P.size(); ++a) {
        if (P.material[a] != 1) { EXPECT_TRUE(std::isinf(P.burnTime[a])); continue; }
        const bool inB = P.x[a][0] > 0;
        const Vec3 det = inB ? Vec3(0.015, 0, 0) : Vec3(-0.015, 0, 0);
        const double expected = (inB ? 25e-6 : 0.0) + (embed<2>(P.x[a]) - det).norm() / D;
        EXPECT_NEAR(P.burnTime[a], expected, 1e-15);  // not lit across the rock by the other detonator
        (inB ? holeB : holeA)++;
    }
    EXPECT_GT(holeA, 100);
    EXPECT_EQ(holeA, holeB);
}

// A charge beside the block (hole B moved to x = 0.2 m; the rock ends at 0.12 m) is valid but
// blasts nothing: a warning names the detonator that lights it, and only that one.
TEST(BlastDesign, AChargeTouchingNoRockWarns) {
    CaseSpec spec = verify::loadCase("two_holes_delay.toml");
    std::vector<std::string> none;
    const Particles<2> P = setupParticles<2>(spec);
    chargeWarnings<2>(spec, P, none);
    EXPECT_TRUE(none.empty()) << none.front();
    // `check` states the charge as a powder factor: explosive mass per tonne of rock
    double explosive = 0, rock = 0;
    for (std::size_t a = 0; a < P.size(); ++a) (P.material[a] == 0 ? rock : explosive) += P.mass[a];
    const std::string report = checkCase(spec);
    EXPECT_NE(report.find(fmt::format("explosive per rock mass: {:.3g} kg per tonne of rock", 1e3 * explosive / rock)),
              std::string::npos) << report;
    spec.regions[2].shape.center = Vec3(0.2, 0.0, 0.0);
    spec.detonators[1].position = Vec3(0.2, 0.0, 0.0);
    std::vector<std::string> w;
    chargeWarnings<2>(spec, setupParticles<2>(spec), w);
    ASSERT_EQ(w.size(), 1u);
    EXPECT_NE(w[0].find(fmt::format(":{}: key 'detonator[1].position': the charge it lights touches no rock",
                                    spec.detonators[1].line)), std::string::npos) << w[0];
    EXPECT_NE(w[0].find("mm beyond): a hole beside the block, or a decoupled charge"), std::string::npos) << w[0];
}

TEST(BlastDesign, JointWeakensTheFlawsOfItsBand) {
    const CaseSpec spec = verify::loadCase("rock_joint_2d.toml");
    const Particles<2> P = setupParticles<2>(spec);
    int weak = 0;
    for (std::size_t a = 0; a < P.size(); ++a) {
        const bool inBand = std::abs(P.x[a][0] - 0.02) <= 0.5e-3 * (1 + 1e-9) && P.material[a] == 0;
        EXPECT_EQ(P.flawStrength[a], inBand ? 0.1 : 1.0) << "particle at x = " << P.x[a][0];
        weak += inBand;
    }
    EXPECT_EQ(weak, 200) << "two lattice columns of 100 particles straddle the joint line";
}

TEST(BlastDesign, OpenJointStartsFullyDamaged) {
    CaseSpec spec = verify::loadCase("rock_joint_2d.toml");
    spec.joints[0].initialDamage = 1.0;
    const Particles<2> P = setupParticles<2>(spec);
    int band = 0;
    for (std::size_t a = 0; a < P.size(); ++a) {
        const bool inBand = std::abs(P.x[a][0] - 0.02) <= 0.5e-3 * (1 + 1e-9) && P.material[a] == 0;
        EXPECT_EQ(P.damage[a], inBand ? 1.0 : 0.0) << "particle at x = " << P.x[a][0];
        band += inBand;
    }
    EXPECT_EQ(band, 200) << "two lattice columns of 100 particles straddle the joint line";
}

TEST(BlastDesign, JointBandDamagesNoLessThanIntactRock) {
    // Mean damage of the rock in the band |x - 20 mm| < 0.6 mm, |y| < 40 mm while the outgoing wave
    // crosses it (it reaches the band at about 6 us) and after: the weakened band never lags the
    // same band without the joint (0.005 allows for the runs' different time steps) and is ahead
    // of it at 17.7 us. (Beyond the band the joint has no measurable effect: docs/validation.md.)
    const std::vector<double> times = {7e-6, 8e-6, 10e-6, 12e-6, 17.7e-6};
    auto bandDamage = [&](const std::string& file) {
        CaseSpec spec = verify::loadCase(file);
        std::vector<double> mean;
        verify::runTo<2>(spec, times, [&](const Simulation<2>& sim) {
            const auto& P = sim.particles();
            double sum = 0;
            int n = 0;
            for (std::size_t a = 0; a < P.size(); ++a)
                if (P.material[a] == 0 && std::abs(P.x[a][0] - 0.02) < 0.6e-3 && std::abs(P.x[a][1]) < 0.04) {
                    sum += P.damage[a];
                    ++n;
                }
            mean.push_back(sum / n);
        });
        return mean;
    };
    const auto intact = bandDamage("rock_blast_2d_small.toml"), jointed = bandDamage("rock_joint_2d.toml");
    ASSERT_EQ(intact.size(), times.size());
    ASSERT_EQ(jointed.size(), times.size());
    for (std::size_t k = 0; k < times.size(); ++k) {
        std::printf("joint band mean damage at %.1f us: %.3f without the joint, %.3f with it\n", times[k] * 1e6,
                    intact[k], jointed[k]);
        EXPECT_GE(jointed[k], intact[k] - 0.005) << "at " << times[k];
    }
    EXPECT_GT(jointed.back(), intact.back()) << "at 17.7 us";
}

TEST(BlastDesign, AJointCrossingNoRockIsAnError) {
    // A joint line beyond the rock (x = 0.2 m; the rock ends at 0.05 m), closed or open, would
    // change nothing: the set-up refuses it, naming the joint's table.
    for (const double aperture : {0.0, 2e-3}) {
        CaseSpec spec = verify::loadCase("rock_joint_2d.toml");
        spec.joints[0].point = Vec3(0.2, 0.0, 0.0);
        spec.joints[0].aperture = aperture;
        try {
            setupParticles<2>(spec);
            ADD_FAILURE() << "no error for a joint outside the rock, aperture " << aperture;
        } catch (const InputError& e) {
            EXPECT_EQ(e.key(), "joint[0]") << e.what();
            EXPECT_EQ(e.line(), spec.joints[0].line) << e.what();
            EXPECT_NE(std::string(e.what()).find("crosses no rock particle"), std::string::npos) << e.what();
        }
    }
    CaseSpec edge = verify::loadCase("rock_joint_2d.toml");
    edge.joints[0].point = Vec3(0.0499, 0.0, 0.0);  // within half a spacing of the last column
    EXPECT_NO_THROW(setupParticles<2>(edge));
}

TEST(BlastDesign, JointApertureLeavesAnOpenGap) {
    const CaseSpec spec = verify::loadCase("rock_open_joint_2d.toml");
    const Particles<2> P = setupParticles<2>(spec);
    const Particles<2> intact = setupParticles<2>(verify::loadCase("rock_blast_2d_small.toml"));
    int gapFaces = 0;
    for (std::size_t a = 0; a < P.size(); ++a) {
        if (P.material[a] != 0) {
            EXPECT_EQ(P.body[a], 0) << "the explosive is not cut into bodies";
            continue;
        }
        const double d = P.x[a][0] - 0.03;
        EXPECT_GE(std::abs(d), 1e-3) << "rock particle inside the 2 mm gap";
        gapFaces += std::abs(d) < 2e-3;
        EXPECT_EQ(P.body[a], d > 0 ? (1 | 1 << kMaxOpenJoints) : 1 << kMaxOpenJoints) << "x = " << P.x[a][0];
    }
    EXPECT_EQ(P.size() + 200, intact.size()) << "the gap removes the two lattice columns on the line";
    EXPECT_EQ(gapFaces, 200) << "one column of 100 particles on each face of the gap";
}

TEST(BlastDesign, FacesOfAnOpenGapAreNotNeighboursUntilTheyTouch) {
    // Two columns 2 mm apart (a 1 mm gap between 1 mm particles), h = 1.2 mm: within the kernel
    // support (2.4 mm) they are neighbours as one body, not as two bodies; moved to 0.9 mm apart
    // (touching: closer than one spacing) the facing particles are neighbours again.
    std::vector<Dim<2>::Vec> x;
    std::vector<double> h, s;
    std::vector<int> body;
    for (int side = 0; side < 2; ++side)
        for (int j = 0; j < 10; ++j) {
            x.emplace_back(side * 2e-3, j * 1e-3);
            h.push_back(1.2e-3);
            s.push_back(1e-3);
            body.push_back(side + 1);
        }
    auto acrossPairs = [&](const std::vector<int>* ids) {
        NeighborGrid<2> g;
        if (ids) {
            const NeighborGrid<2>::Bodies bodies{*ids, s};
            g.build(x, h, &bodies);
        } else {
            g.build(x, h);
        }
        int across = 0;
        for (std::size_t a = 0; a < x.size(); ++a)
            for (auto it = g.begin(a); it != g.end(a); ++it) across += (a < 10) != (*it < 10);
        return across;
    };
    EXPECT_GT(acrossPairs(nullptr), 0) << "one body: the columns interact through the kernel";
    EXPECT_EQ(acrossPairs(&body), 0) << "two bodies 2 mm apart do not";
    const std::vector<int> unCut(x.size(), 0);
    EXPECT_GT(acrossPairs(&unCut), 0) << "body 0 interacts with every body";
    for (std::size_t a = 10; a < x.size(); ++a) x[a][0] = 0.9e-3;
    EXPECT_EQ(acrossPairs(&body), 2 * 10) << "touching: each particle and the one facing it (the next is 1.35 mm off)";
}

TEST(BlastDesign, OpenJointShieldsTheRockBeyondIt) {
    // Mean damage of the rock 4-16 mm beyond the joint line x = 30 mm (34 < x < 46 mm, |y| < 10 mm)
    // and of its mirror image on the other side of the hole (-46 < x < -34 mm), at 17.7 us: the
    // outgoing wave (c_p 3143 m/s) has crossed the mirror region and reflected from the free face
    // by then. The open gap (aperture 2 mm) reflects the wave, so the rock beyond it stays far
    // less damaged than its mirror image. (The weak band without a gap has no effect beyond it:
    // docs/validation.md.)
    auto meanDamage = [](const Simulation<2>& sim, double x0, double x1) {
        const auto& P = sim.particles();
        double sum = 0;
        int n = 0;
        for (std::size_t a = 0; a < P.size(); ++a)
            if (P.material[a] == 0 && P.x[a][0] > x0 && P.x[a][0] < x1 && std::abs(P.x[a][1]) < 0.01) {
                sum += P.damage[a];
                ++n;
            }
        return sum / n;
    };
    double beyond = 0, mirror = 0;
    verify::runTo<2>(verify::loadCase("rock_open_joint_2d.toml"), {17.7e-6}, [&](const Simulation<2>& sim) {
        beyond = meanDamage(sim, 0.034, 0.046);
        mirror = meanDamage(sim, -0.046, -0.034);
    });
    std::printf("mean damage 4-16 mm beyond the open joint / on the mirror side at 17.7 us: %.3f / %.3f\n", beyond,
                mirror);
    EXPECT_GT(mirror, 0.3) << "the wave damages the rock on the side without the joint";
    EXPECT_LT(beyond, 0.25 * mirror) << "the open joint shields the rock beyond it";
}

TEST(BlastDesign, CubeRootCrackGrowthGivesRadialCracks) {
    // The reduced blast refined to dx = 0.5 mm (40,000 particles) at 17.7 and 26.9 us, with
    // physics.md's growth law and with damage_growth = "cube_root" (docs/design.md "Crack growth
    // law"): the slower growth stops the damage at a smaller crushed zone, beyond which it runs out
    // in radial cracks (the paper's "intersecting radial crack zones"). Counted by the fragment
    // analysis (crushed zone D > 0.99; cracks = damaged arcs linked from circle to circle,
    // src/analysis/Fragments.hpp). At the time of writing: cube root 9 / 5 cracks, crushed radius
    // 22.9 / 24.4 mm; linear 2 / 1, 30.3 / 31.6 mm (paper resolution, 0.4 mm: 11 / 12 against 3 / 1;
    // at 0.7 mm and coarser the counts of the two laws are not told apart: 4 against 5 at 0.7 mm).
    auto analyse = [](CrackGrowth law) {
        CaseSpec spec = verify::loadCase("rock_blast_2d_small.toml");
        spec.materials[0].solid->crackGrowth = law;
        for (RegionSpec& r : spec.regions) r.spacing = 5e-4;
        std::vector<HoleReport> holes;
        verify::runTo<2>(spec, {17.7e-6, 26.9e-6}, [&](const Simulation<2>& sim) {
            FragmentOptions opt;
            opt.holes.push_back({spec.detonators[0].position});
            holes.push_back(findFragments<2>(sim.particles(), {0}, opt).holes[0]);
        });
        return holes;
    };
    const std::vector<HoleReport> linear = analyse(CrackGrowth::Linear), cube = analyse(CrackGrowth::CubeRoot);
    ASSERT_EQ(linear.size(), 2u);
    ASSERT_EQ(cube.size(), 2u);
    for (int k = 0; k < 2; ++k) {
        std::printf("blast at dx = 0.5 mm, %s us: linear growth: crushed radius %.1f mm, %d radial cracks; cube-root "
                    "growth: crushed radius %.1f mm, %d radial cracks (longest %.1f mm)\n",
                    k == 0 ? "17.7" : "26.9", 1e3 * linear[k].crushedRadius, linear[k].crackCount,
                    1e3 * cube[k].crushedRadius, cube[k].crackCount, 1e3 * cube[k].maxCrackLength);
        EXPECT_LT(cube[k].crushedRadius, 0.9 * linear[k].crushedRadius);
        EXPECT_GE(cube[k].crackCount, 4) << "at least four radial cracks from the crushed zone";
        EXPECT_GT(cube[k].crackCount, linear[k].crackCount);
    }
}

// The 3D bench (cases/bench_3d.toml): two holes inclined 15 degrees towards the free face, the
// second fired 5 us after the first. Each charge is found as a cylindrical hole along its own
// axis, pointing up and leaning towards the face (the principal axis of the 150 lattice points
// of a charge at 2 mm spacing is 16.8 degrees from the vertical, docs/validation.md), and each is
// measured over its own rock: at 5 us the first has a crushed zone while the second, lit only
// now, has none yet (and is flagged as not fired: its first particle lights just after 5 us); at
// 10 us both have fired and have one.
TEST(BlastDesign, BenchWithInclinedDelayedHoles) {
    const CaseSpec spec = verify::loadCase("bench_3d.toml");
    const std::vector<BlastHole> holes = chargeHoles<3>(spec, setupParticles<3>(spec));
    ASSERT_EQ(holes.size(), 2u);
    const Vec3 designed = Vec3(0.02 - 0.0259, 0.0, 0.022).normalized();
    for (const BlastHole& h : holes) {
        EXPECT_GT(h.axis.z(), 0.9);
        EXPECT_LT(h.axis.x(), 0.0);  // leaning towards the face x = 0
        EXPECT_GT(h.axis.dot(designed), std::cos(3.0 * std::acos(-1.0) / 180.0)) << h.axis.transpose();
        EXPECT_NEAR(2.0 * h.halfLength, 0.024, 2e-3);  // 22 mm of charge, in 2 mm cells
    }
    EXPECT_NEAR(holes[0].centre.y(), -0.012, 1e-3);
    EXPECT_NEAR(holes[1].centre.y(), 0.012, 1e-3);
    std::vector<std::vector<HoleReport>> at;
    verify::runTo<3>(spec, {5e-6, 10e-6}, [&](const Simulation<3>& sim) {
        FragmentOptions opt;
        opt.holes = holes;
        opt.time = sim.time();
        at.push_back(findFragments<3>(sim.particles(), {0}, opt).holes);
    });
    ASSERT_EQ(at.size(), 2u);
    for (const auto& reports : at)
        for (const HoleReport& r : reports) {
            EXPECT_GT(r.measuredParticles, 1000);
            EXPECT_TRUE(r.cracksTraced);
        }
    EXPECT_GT(at[0][0].crushedRadius, at[0][0].holeRadius + 3e-3);     // measured 8.4 mm, wall 3.6 mm
    EXPECT_DOUBLE_EQ(at[0][1].crushedRadius, at[0][1].holeRadius);     // not crushed yet
    EXPECT_TRUE(at[0][0].fired);
    EXPECT_GT(holes[1].firesAt, 5e-6);  // lit at 5 us plus its detonator's distance to its nearest particle over D_CJ
    EXPECT_FALSE(at[0][1].fired);
    EXPECT_TRUE(at[1][0].fired && at[1][1].fired);
    EXPECT_GT(at[1][1].crushedRadius, at[1][1].holeRadius + 3e-3);     // measured 8.2 mm, wall 3.7 mm
    EXPECT_GT(at[1][0].crushedRadius, at[1][1].crushedRadius);         // the first, fired earlier: 19.0 mm
}
