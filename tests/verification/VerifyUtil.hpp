// Helpers for whole-case verification tests: read a case from cases/, adjust it, and advance a
// Simulation to given times (hitting them exactly), calling back at each.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "io/CaseSpec.hpp"
#include "sim/Setup.hpp"
#include "sim/Simulation.hpp"

namespace blastsph::verify {

inline CaseSpec loadCase(const std::string& name) {
    return readCase(std::string(BLASTSPH_SOURCE_DIR) + "/cases/" + name);
}

/// Run `spec` and call `at(sim)` at each of `times` (ascending).
template <int D>
void runTo(const CaseSpec& spec, const std::vector<double>& times, const std::function<void(const Simulation<D>&)>& at) {
    Simulation<D> sim(spec, setupParticles<D>(spec));
    sim.initialise();
    for (double t : times) {
        while (sim.time() < t * (1 - 1e-13)) sim.step(t - sim.time());
        at(sim);
    }
}

/// Trapezoidal integral of |f - g| over x in [lo, hi] at sorted sample points.
inline double l1(const std::vector<double>& x, const std::vector<double>& f, const std::vector<double>& g, double lo,
                 double hi) {
    double s = 0;
    for (std::size_t i = 0; i + 1 < x.size(); ++i) {
        const double a = std::max(x[i], lo), b = std::min(x[i + 1], hi);
        if (b <= a) continue;
        s += 0.5 * (std::abs(f[i] - g[i]) + std::abs(f[i + 1] - g[i + 1])) * (b - a);
    }
    return s / (hi - lo);
}

}  // namespace blastsph::verify
