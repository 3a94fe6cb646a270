// The paper's 2D TNT slab (section 4.2) at reduced resolution (cases/tnt_slab_2d_small.toml,
// dx = 0.5 mm): what must hold at any resolution. The paper-resolution numbers (peak pressures at
// gauges 3 and 4, peak velocity) are produced by `make paper` and compared in docs/validation.md.
//  - the detonation front runs along the centre line at D_CJ within 1% (gauge arrival times);
//  - peak pressure grows from gauge 1 to gauge 3 (the diverging front becomes planar) and stays
//    below the CJ pressure plus 5% and above 0.75 P_CJ; the free-surface gauge 4 peaks lower than
//    gauge 2 beside it;
//  - conservation: mass exact, momentum to round-off, total energy drift under 0.5%.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "VerifyUtil.hpp"
#include "analysis/ExactDetonation.hpp"

using namespace blastsph;

TEST(Slab2d, FrontSpeedGaugesAndConservation) {
    const CaseSpec spec = verify::loadCase("tnt_slab_2d_small.toml");
    const Jwl& jwl = std::get<Jwl>(spec.materials.front().eos);
    const double pcj = chapmanJouguet(jwl).p;
    const std::size_t ng = spec.gauges.size();
    ASSERT_EQ(ng, 4u);
    std::vector<std::vector<double>> pHist(ng), tHist(ng);
    std::vector<std::int64_t> gid(ng);
    Conserved c0, c1;
    std::vector<double> times;
    for (double t = 0.05e-6; t <= 16e-6 + 1e-12; t += 0.05e-6) times.push_back(t);
    bool first = true;
    verify::runTo<2>(spec, times, [&](const Simulation<2>& sim) {
        const auto& P = sim.particles();
        if (first) {
            c0 = sim.conserved();
            for (std::size_t g = 0; g < ng; ++g) {  // material gauges: nearest particle at the start
                double best = 1e300;
                for (std::size_t a = 0; a < P.size(); ++a) {
                    const double d = (embed<2>(P.x[a]) - spec.gauges[g].position).squaredNorm();
                    if (d < best) { best = d; gid[g] = P.id[a]; }
                }
            }
            first = false;
        }
        for (std::size_t g = 0; g < ng; ++g) {
            pHist[g].push_back(P.p[sim.indexOf(gid[g])]);
            tHist[g].push_back(sim.time());
        }
        c1 = sim.conserved();
    });
    std::vector<double> peak(ng), arrival(ng);
    for (std::size_t g = 0; g < ng; ++g) {
        peak[g] = *std::max_element(pHist[g].begin(), pHist[g].end());
        for (std::size_t i = 0; i < pHist[g].size(); ++i)
            if (pHist[g][i] > 0.5 * peak[g]) {  // interpolate the half-peak crossing
                const double f = i ? (0.5 * peak[g] - pHist[g][i - 1]) / (pHist[g][i] - pHist[g][i - 1]) : 0;
                arrival[g] = i ? tHist[g][i - 1] + f * (tHist[g][i] - tHist[g][i - 1]) : tHist[g][0];
                break;
            }
        std::printf("slab (small): gauge %zu peak p = %.2f GPa, arrival %.3f us\n", g + 1, peak[g] / 1e9, arrival[g] * 1e6);
    }
    // front speed from gauges 1-3 at y = 20, 50, 90 mm
    const double y[3] = {0.02, 0.05, 0.09};
    double mt = 0, my = 0;
    for (int g = 0; g < 3; ++g) { mt += arrival[g] / 3; my += y[g] / 3; }
    double sxy = 0, sxx = 0;
    for (int g = 0; g < 3; ++g) { sxy += (arrival[g] - mt) * (y[g] - my); sxx += (arrival[g] - mt) * (arrival[g] - mt); }
    const double speed = sxy / sxx;
    std::printf("slab (small): front speed %.1f m/s (D_CJ %.1f)\n", speed, jwl.Dcj);
    EXPECT_NEAR(speed, jwl.Dcj, 0.01 * jwl.Dcj);
    EXPECT_LT(peak[0], peak[1]);
    EXPECT_LT(peak[1], peak[2]);
    EXPECT_LT(peak[2], 1.05 * pcj);
    // A floor against a fizzle: a detonation, not a constant-volume burn (8.4 GPa). At this
    // spacing (h = 0.6 mm, as long as the reaction zone) SPH measured 16.9 GPa, 15% under the
    // converged model's 19.98 GPa (docs/validation.md); 0.75 P_CJ = 15.75 GPa is a regression band
    // around that, not a reference.
    EXPECT_GT(peak[2], 0.75 * pcj);
    EXPECT_LT(peak[3], peak[1]) << "the free-surface gauge must peak below the centre-line gauge beside it";
    EXPECT_EQ(c1.mass, c0.mass);
    EXPECT_LT(c1.momentum.norm(), 1e-12 * c1.momentumScale);
    const double drift = (c1.total() - c0.total()) / c0.total();
    std::printf("slab (small): energy drift %.3e\n", drift);
    EXPECT_LT(std::abs(drift), 0.005);
}
