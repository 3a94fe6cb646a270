// Neighbour blocks of the pair loops (PairForces.cpp, GasPairForces.cpp, GradientCorrection.cpp): for a particle a,
// its neighbours b in blocks of up to 32 with x_ab, r, h_ab = (h_a + h_b)/2, the cubic-spline
// kernel W(r, h_ab) (Eq. 18) and (dW/dr)/r, so that grad_a W_ab = x_ab (dW/dr)/r.
// Internal to src/sim.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>

#include "core/Dim.hpp"
#include "sph/Kernel.hpp"

namespace blastsph {

/// W(r, h_ab) and (dW/dr)/r of a pair with r > 0, from one division for both 1/h_ab and 1/r.
template <int D>
inline void kernelTerms(double r, double hab, double& W, double& dWoverR) {
    const double inv = 1.0 / (r * hab);
    double dW;
    CubicSpline<D>::valueAndDerivativeInv(r, r * inv, W, dW);  // 1/h_ab = r inv
    dWoverR = dW * (hab * inv);                                // 1/r = h_ab inv
}

/// Geometry of a block of up to kSize neighbours b of a particle a: x_ab, r, h_ab = (h_a + h_b)/2,
/// W(r, h_ab) and (dW/dr)/r, so that grad_a W_ab = x_ab (dW/dr)/r. Computed for the whole block
/// before the sums: the loop over the block has no loads through the neighbour list and no
/// branch, so GCC runs its square roots and divisions two neighbours at a time in SSE2 registers
/// (the pair loops' files are compiled with -fno-math-errno
/// -fno-trapping-math for that; benchmarks.md).
/// Coincident particles (r < 1e-9 h_ab) have no direction: apart() false, W = (dW/dr)/r = 0.
template <int D>
struct NeighbourBlock {
    using Vec = typename Dim<D>::Vec;
    static constexpr std::size_t kSize = 32;
    std::array<Vec, kSize> xab;
    std::array<double, kSize> r, hab, W, dWr;

    /// The block list[0 .. m) (m <= kSize) of neighbours of a particle at xa with h = ha.
    template <class Parts>
    void set(const Parts& P, const Vec& xa, double ha, const std::uint32_t* list, std::size_t m) {
        std::array<double, kSize> r2;
        for (std::size_t j = 0; j < m; ++j) {
            const std::size_t b = list[j];
            xab[j] = xa - P.x[b];
            r2[j] = xab[j].squaredNorm();
            hab[j] = 0.5 * (ha + P.h[b]);
        }
        for (std::size_t j = 0; j < m; ++j) {
            r[j] = std::sqrt(r2[j]);
            const bool apartj = apart(j);
            double Wj, dWrj;
            kernelTerms<D>(apartj ? r[j] : hab[j], hab[j], Wj, dWrj);  // any r > 0 when coincident
            W[j] = apartj ? Wj : 0.0;
            dWr[j] = apartj ? dWrj : 0.0;
        }
    }
    Vec gradW(std::size_t j) const { return xab[j] * dWr[j]; }
    bool apart(std::size_t j) const { return r[j] >= 1e-9 * hab[j]; }
};

/// Calls f(block, list, m) for each block of up to kSize neighbours of particle a, list[0 .. m)
/// their indices, in list order.
template <int D, class Parts, class Grid, class F>
inline void forEachNeighbourBlock(const Parts& P, const Grid& grid, std::size_t a, F&& f) {
    NeighbourBlock<D> blk;
    const std::uint32_t* list = grid.begin(a);
    const std::size_t count = grid.count(a);
    const typename Dim<D>::Vec xa = P.x[a];
    const double ha = P.h[a];
    for (std::size_t j0 = 0; j0 < count; j0 += NeighbourBlock<D>::kSize) {
        const std::size_t m = std::min(NeighbourBlock<D>::kSize, count - j0);
        blk.set(P, xa, ha, list + j0, m);
        f(std::as_const(blk), list + j0, m);
    }
}

/// Calls f(block, j, b) for every neighbour b of particle a, j its place in the current block.
template <int D, class Parts, class Grid, class F>
inline void forNeighbourBlocks(const Parts& P, const Grid& grid, std::size_t a, F&& f) {
    forEachNeighbourBlock<D>(P, grid, a, [&](const NeighbourBlock<D>& blk, const std::uint32_t* list, std::size_t m) {
        for (std::size_t j = 0; j < m; ++j) f(blk, j, static_cast<std::size_t>(list[j]));
    });
}

}  // namespace blastsph
