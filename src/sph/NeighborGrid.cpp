#include "sph/NeighborGrid.hpp"

#include <algorithm>
#include <cmath>

namespace blastsph {

template <int D>
template <class F>
void NeighborGrid<D>::forCandidates(std::size_t a, const std::vector<Vec>& x, F&& f) const {
    Eigen::Matrix<std::int64_t, D, 1> c;
    for (int k = 0; k < D; ++k)
        c[k] = std::clamp<std::int64_t>(
            static_cast<std::int64_t>(std::floor((x[a][k] - origin_[k]) / cell_)), 0, dims_[k] - 1);
    // Loop over the block of cells within `reach_` cells of c, in a fixed order.
    Eigen::Matrix<std::int64_t, D, 1> lo, hi;
    for (int k = 0; k < D; ++k) {
        lo[k] = std::max<std::int64_t>(c[k] - reach_, 0);
        hi[k] = std::min<std::int64_t>(c[k] + reach_, dims_[k] - 1);
    }
    auto visitCell = [&](std::int64_t lin) {
        for (std::int64_t s = cellStart_[lin]; s < cellStart_[lin + 1]; ++s) f(sorted_[s]);
    };
    if constexpr (D == 1) {
        for (std::int64_t i = lo[0]; i <= hi[0]; ++i) visitCell(i);
    } else if constexpr (D == 2) {
        for (std::int64_t j = lo[1]; j <= hi[1]; ++j)
            for (std::int64_t i = lo[0]; i <= hi[0]; ++i) visitCell(i + dims_[0] * j);
    } else {
        for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
            for (std::int64_t j = lo[1]; j <= hi[1]; ++j)
                for (std::int64_t i = lo[0]; i <= hi[0]; ++i)
                    visitCell(i + dims_[0] * (j + dims_[1] * k));
    }
}

template <int D>
void NeighborGrid<D>::build(const std::vector<Vec>& x, const std::vector<double>& h) {
    const std::size_t n = x.size();
    Vec lo = Vec::Constant(1e300), hi = Vec::Constant(-1e300);
    double hmax = 0;
    for (std::size_t a = 0; a < n; ++a) {
        lo = lo.cwiseMin(x[a]);
        hi = hi.cwiseMax(x[a]);
        hmax = std::max(hmax, h[a]);
    }
    if (n == 0) { offset_.assign(1, 0); chunkLists_.clear(); return; }
    // Cells of side hmax, searched two cells around (support 2 h_ab <= 2 hmax): fewer candidates
    // than 2hmax cells searched one around. Widen the cells if there would be too many of them
    // (a few escaping particles must not create a huge grid).
    reach_ = 2;
    cell_ = hmax;
    const double maxCells = 4.0 * static_cast<double>(n) + 64.0;
    for (;;) {
        double total = 1;
        for (int k = 0; k < D; ++k) total *= std::floor((hi[k] - lo[k]) / cell_) + 1;
        if (total <= maxCells) break;
        cell_ *= 1.25;
    }
    origin_ = lo;
    std::int64_t ncell = 1;
    for (int k = 0; k < D; ++k) {
        dims_[k] = static_cast<std::int64_t>(std::floor((hi[k] - lo[k]) / cell_)) + 1;
        ncell *= dims_[k];
    }
    cellOf_.resize(n);
#pragma omp parallel for schedule(static)
    for (std::size_t a = 0; a < n; ++a) {
        std::int64_t lin = 0, stride = 1;
        for (int k = 0; k < D; ++k) {
            auto ck = std::clamp<std::int64_t>(
                static_cast<std::int64_t>(std::floor((x[a][k] - origin_[k]) / cell_)), 0, dims_[k] - 1);
            lin += ck * stride;
            stride *= dims_[k];
        }
        cellOf_[a] = lin;
    }
    // Stable counting sort into cells.
    cellStart_.assign(ncell + 1, 0);
    for (std::size_t a = 0; a < n; ++a) ++cellStart_[cellOf_[a] + 1];
    for (std::int64_t c = 0; c < ncell; ++c) cellStart_[c + 1] += cellStart_[c];
    sorted_.resize(n);
    {
        std::vector<std::int64_t> fill(cellStart_.begin(), cellStart_.end() - 1);
        for (std::size_t a = 0; a < n; ++a) sorted_[fill[cellOf_[a]]++] = static_cast<std::uint32_t>(a);
    }
    // One pass over fixed chunks of particles (the partition does not depend on the thread
    // count), each into its own buffer, which the pair loops read directly.
    auto isNeighbor = [&](std::size_t a, std::size_t b) {
        if (a == b) return false;
        const double hab = 0.5 * (h[a] + h[b]);
        return (x[a] - x[b]).squaredNorm() < 4.0 * hab * hab;
    };
    const std::size_t chunkSize = kChunk;
    const std::size_t nChunks = (n + chunkSize - 1) / chunkSize;
    chunkLists_.resize(nChunks);
    offset_.assign(n + 1, 0);
#pragma omp parallel for schedule(dynamic, 1)
    for (std::size_t ch = 0; ch < nChunks; ++ch) {
        auto& buf = chunkLists_[ch];
        buf.clear();
        const std::size_t a0 = ch * chunkSize, a1 = std::min(n, a0 + chunkSize);
        for (std::size_t a = a0; a < a1; ++a) {
            const std::size_t before = buf.size();
            forCandidates(a, x, [&](std::uint32_t b) {
                if (isNeighbor(a, b)) buf.push_back(b);
            });
            offset_[a + 1] = buf.size() - before;
        }
    }
    for (std::size_t a = 0; a < n; ++a) offset_[a + 1] += offset_[a];
}

template class NeighborGrid<1>;
template class NeighborGrid<2>;
template class NeighborGrid<3>;

}  // namespace blastsph
