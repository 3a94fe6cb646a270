// Per-pair expressions shared by the pair loops (PairForces.cpp, RockPairTerms.hpp): the pair
// densities of Eqs. 19-21 and XSPH, and Monaghan's artificial viscosity (Eqs. 22-23).
// Internal to src/sim.
#pragma once
#include <algorithm>

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
// A function compiled twice, for AVX2 and for the baseline x86-64 (SSE2), the CPU picking one at
// load time; flatten: everything it calls is compiled into each version (clang cannot combine
// the two). Neither uses fused multiply-adds (AVX2 does not imply FMA), so both give the same
// results to the bit (docs/benchmarks.md).
#define BLASTSPH_X86_CLONES __attribute__((flatten, target_clones("avx2", "default")))
#else
#define BLASTSPH_X86_CLONES
#endif

namespace blastsph {

/// 1/rho_b and 1/rho_ab (rho_ab = (rho_a + rho_b)/2) from one division.
struct PairDensity {
    double invRhoB, invRhoBar;
    PairDensity(double rhoa, double rhob) {
        const double inv = 1.0 / (rhob * (rhoa + rhob));
        invRhoB = (rhoa + rhob) * inv;
        invRhoBar = 2.0 * rhob * inv;
    }
};

/// T g with each row summed in column order, (T_d0 g_0 + T_d1 g_1) + T_d2 g_2, as the staged
/// loops sum it (RockPairTerms.hpp), on every instruction set. Eigen's own product sums the third
/// row of a 3 x 3 matrix as T_20 g_0 + (T_21 g_1 + T_22 g_2), unlike the first two.
template <class Tensor, class Vec>
inline Vec productInOrder(const Tensor& T, const Vec& g) {
    constexpr int n = Vec::RowsAtCompileTime;
    Vec r;
    for (int d = 0; d < n; ++d) {
        double s = T(d, 0) * g[0];
        for (int e = 1; e < n; ++e) s += T(d, e) * g[e];
        r[d] = s;
    }
    return r;
}

/// Monaghan artificial viscosity Pi_ab, Eqs. 22-23 (beta = betaOverAlpha alpha); vx = v_ab . x_ab.
inline double monaghanPi(double vx, double r, double hab, double alpha, double cbar, double invRhoBar,
                         double betaOverAlpha) {
    // branch-free: mu = 0 (so Pi = 0) for separating pairs, whose sign is unpredictable
    const double mu = hab * std::min(vx, 0.0) / (r * r + 0.01 * hab * hab);
    return (-alpha * cbar * mu + betaOverAlpha * alpha * mu * mu) * invRhoBar;
}

}  // namespace blastsph
