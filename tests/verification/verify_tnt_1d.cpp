// The paper's 1D TNT detonation (section 4.1) at paper resolution (4000 particles) against the
// exact CJ detonation + Taylor wave with a free surface at x = 0 (physics.md section 3):
//  - pressure front within 1% of D t at 6 and 12 us; reaches x = 0.1 m at 14.4 us +- 1%;
//  - peak pressure within 5% of P_CJ once the front is past 0.05 m, and within 1% of the exact end
//    state of the model's steady reaction zone: the weak point of the Rayleigh line at the burn's
//    D = 6930 m/s, 0.65 m/s above the set's D_CJ (20.63 GPa), also for Fig. 7's widest zone;
//  - L1 errors of p, rho, v on [0, D t] at 12 us under 5% of the CJ values;
//  - conservation: mass exact, momentum to round-off, total energy drift under 0.5%;
//  - Fig. 7: the peak pressure approaches P_CJ as the reaction zone grows past dx.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "VerifyUtil.hpp"
#include "analysis/ExactDetonation.hpp"

using namespace blastsph;

namespace {

const Jwl& tntOf(const CaseSpec& spec) { return std::get<Jwl>(spec.materials.front().eos); }

/// Leading edge of the detonation: the right-most particle with p > P_CJ / 2.
double frontPosition(const Simulation<1>& sim, double pcj) {
    double xf = -1e300;
    const auto& P = sim.particles();
    for (std::size_t a = 0; a < P.size(); ++a)
        if (P.p[a] > 0.5 * pcj) xf = std::max(xf, P.x[a][0]);
    return xf;
}

double peakPressure(const Simulation<1>& sim) {
    const auto& p = sim.particles().p;
    return *std::max_element(p.begin(), p.end());
}

}  // namespace

TEST(Tnt1d, AgainstExactSolution) {
    const CaseSpec spec = verify::loadCase("tnt_1d.toml");
    const Jwl& jwl = tntOf(spec);
    const TaylorWave wave(jwl, DetonationEnd::FreeSurface);
    const CjState cj = wave.cj();
    const OverdrivenStates ends = overdrivenStates(jwl, jwl.Dcj);  // the burn lights at jwl.Dcj
    std::vector<double> times;
    times.push_back(0.0);  // the initial state: conservation is measured from it
    for (double t = 0.5e-6; t < 14.41e-6; t += 0.5e-6) times.push_back(t);
    times.push_back(6e-6);
    times.push_back(12e-6);
    times.push_back(14.43e-6);
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end(), [](double a, double b) { return std::abs(a - b) < 1e-12; }), times.end());

    Conserved c0;
    bool first = true;
    int frontChecks = 0, l1Checks = 0, conservationChecks = 0, peakChecks = 0;  // each block must run
    std::vector<double> ft, fx;  // front history for the arrival time at x = 0.1 m
    verify::runTo<1>(spec, times, [&](const Simulation<1>& sim) {
        const double t = sim.time();
        if (first) { c0 = sim.conserved(); first = false; }  // momentum and energy are those of t = 0
        const double xf = frontPosition(sim, cj.p);
        if (xf > 0.05 && xf < 0.099) { ft.push_back(t); fx.push_back(xf); }
        if (std::abs(t - 6e-6) < 1e-12 || std::abs(t - 12e-6) < 1e-12) {
            std::printf("TNT 1D: t = %.1f us  front %.5f m  D t = %.5f m  (%.2f%%)\n", t * 1e6, xf, cj.D * t,
                        100 * (xf / (cj.D * t) - 1));
            EXPECT_NEAR(xf, cj.D * t, 0.01 * cj.D * t) << "front position at t = " << t;
            ++frontChecks;
        }
        if (xf > 0.05 && xf < 0.0995) {
            const double pk = peakPressure(sim);
            std::printf("TNT 1D: t = %.1f us  front %.4f m  peak p = %.3f GPa (P_CJ %.3f)\n", t * 1e6, xf, pk / 1e9, cj.p / 1e9);
            EXPECT_NEAR(pk, cj.p, 0.05 * cj.p) << "peak pressure at t = " << t;
            EXPECT_NEAR(pk, ends.pWeak, 0.01 * ends.pWeak) << "peak pressure against the weak point at t = " << t;
            ++peakChecks;
        }
        if (std::abs(t - 12e-6) < 1e-12) {
            const auto& P = sim.particles();
            std::vector<std::size_t> o(P.size());
            std::iota(o.begin(), o.end(), 0);
            std::sort(o.begin(), o.end(), [&](auto a, auto b) { return P.x[a][0] < P.x[b][0]; });
            std::vector<double> x, p, pe, r, re, v, ve;
            for (auto a : o) {
                const DetonationPoint s = wave.sample(P.x[a][0], t);
                x.push_back(P.x[a][0]);
                p.push_back(P.p[a]); pe.push_back(s.p);
                r.push_back(P.rho[a]); re.push_back(s.rho);
                v.push_back(P.v[a][0]); ve.push_back(s.u);
            }
            const double hi = cj.D * t;
            const double ep = verify::l1(x, p, pe, 0, hi) / cj.p, er = verify::l1(x, r, re, 0, hi) / cj.rho,
                         ev = verify::l1(x, v, ve, 0, hi) / cj.u;
            std::printf("TNT 1D: L1 at 12 us on [0, D t]: p %.4f  rho %.4f  v %.4f (of the CJ values)\n", ep, er, ev);
            EXPECT_LT(ep, 0.05);
            EXPECT_LT(er, 0.05);
            EXPECT_LT(ev, 0.05);
            ++l1Checks;
        }
        if (t > 14.4e-6) {
            const Conserved c = sim.conserved();
            EXPECT_EQ(c.mass, c0.mass);
            EXPECT_LT(std::abs(c.momentum[0]), 1e-12 * c.momentumScale) << "momentum to round-off";
            const double drift = (c.total() - c0.total()) / c0.total();
            std::printf("TNT 1D: energy drift %.3e, momentum %.3e of sum m|v|\n", drift, std::abs(c.momentum[0]) / c.momentumScale);
            EXPECT_LT(std::abs(drift), 0.005);
            ++conservationChecks;
        }
    });
    EXPECT_EQ(frontChecks, 2) << "the run passes 6 and 12 us exactly";
    EXPECT_EQ(l1Checks, 1);
    EXPECT_EQ(conservationChecks, 1);
    EXPECT_GE(peakChecks, 5);
    // Least-squares line through the front positions between 0.05 and 0.099 m (the free end at
    // 0.1 m releases the pressure of the last particles), solved for x = 0.1 m.
    ASSERT_GE(ft.size(), 5u);
    const double n = static_cast<double>(ft.size());
    const double mt = std::accumulate(ft.begin(), ft.end(), 0.0) / n, mx = std::accumulate(fx.begin(), fx.end(), 0.0) / n;
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < ft.size(); ++i) { sxy += (ft[i] - mt) * (fx[i] - mx); sxx += (ft[i] - mt) * (ft[i] - mt); }
    const double speed = sxy / sxx, arrival = mt + (0.1 - mx) / speed;
    std::printf("TNT 1D: front speed %.1f m/s (D_CJ %.1f)\n", speed, cj.D);
    EXPECT_NEAR(speed, cj.D, 0.01 * cj.D);
    std::printf("TNT 1D: front reaches x = 0.1 m at %.3f us (D_CJ: %.3f us)\n", arrival * 1e6, 0.1 / cj.D * 1e6);
    EXPECT_NEAR(arrival, 14.4e-6, 0.01 * 14.4e-6);
}

TEST(Tnt1d, PeakPressureConvergesWithReactionZone) {
    // Fig. 7: with no reaction zone the peak overshoots P_CJ; as w grows past dx = 2.5e-5 m the
    // peak comes down to P_CJ. Measured as the mean peak pressure over 6-8 us (front past 0.04 m).
    CaseSpec base = verify::loadCase("tnt_1d.toml");
    const double pcj = chapmanJouguet(tntOf(base)).p;
    std::vector<double> zones = {0.0, 2.5e-5, 1e-4}, dev, peaks;
    for (double w : zones) {
        CaseSpec spec = base;
        spec.burn.reactionZone = w;
        spec.endTime = 8e-6;
        std::vector<double> times;
        for (double t = 6e-6; t <= 8.001e-6; t += 0.25e-6) times.push_back(t);
        double sum = 0;
        int n = 0;
        verify::runTo<1>(spec, times, [&](const Simulation<1>& sim) { sum += peakPressure(sim); ++n; });
        const double peak = sum / n;
        std::printf("Fig. 7: w = %.2e m (w/dx = %.1f): mean peak p = %.3f GPa, %+.2f%% of P_CJ\n", w, w / 2.5e-5,
                    peak / 1e9, 100 * (peak / pcj - 1));
        dev.push_back(std::abs(peak / pcj - 1));
        peaks.push_back(peak);
    }
    // The paper's trend: the peak falls as the reaction zone widens (no zone: the highest peak),
    // and with a zone of at least dx it lies within 5% of P_CJ. (The paper's overshoot without a
    // reaction zone is larger than ours; docs/validation.md gives both.)
    for (std::size_t i = 1; i < peaks.size(); ++i) EXPECT_LT(peaks[i], peaks[i - 1]) << "w = " << zones[i];
    for (std::size_t i = 1; i < dev.size(); ++i) EXPECT_LT(dev[i], 0.05) << "w = " << zones[i];
    // The exact end state of the steady reaction zone of the program burn at D = 6930 m/s (slightly
    // overdriven): the weak point of the Rayleigh line. (Without a zone there is no steady structure
    // to compare with; the peak is still rising in this window.)
    const OverdrivenStates ends = overdrivenStates(tntOf(base), tntOf(base).Dcj);
    EXPECT_NEAR(peaks.back(), ends.pWeak, 0.01 * ends.pWeak) << "w = 1e-4 m against the weak point";
}
