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
    // Loop over the 3^D block of cells around c, in a fixed order.
    Eigen::Matrix<std::int64_t, D, 1> lo, hi;
    for (int k = 0; k < D; ++k) {
        lo[k] = std::max<std::int64_t>(c[k] - 1, 0);
        hi[k] = std::min<std::int64_t>(c[k] + 1, dims_[k] - 1);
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
    if (n == 0) { offset_.assign(1, 0); list_.clear(); return; }
    cell_ = 2.0 * hmax;
    // Keep the cell count bounded (a few escaping particles must not create a huge grid).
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
    // Two passes: count, then fill (each particle writes only its own slots).
    offset_.assign(n + 1, 0);
    auto isNeighbor = [&](std::size_t a, std::size_t b) {
        if (a == b) return false;
        const double hab = 0.5 * (h[a] + h[b]);
        return (x[a] - x[b]).squaredNorm() < 4.0 * hab * hab;
    };
#pragma omp parallel for schedule(static)
    for (std::size_t a = 0; a < n; ++a) {
        std::size_t cnt = 0;
        forCandidates(a, x, [&](std::uint32_t b) { cnt += isNeighbor(a, b); });
        offset_[a + 1] = cnt;
    }
    for (std::size_t a = 0; a < n; ++a) offset_[a + 1] += offset_[a];
    list_.resize(offset_[n]);
#pragma omp parallel for schedule(static)
    for (std::size_t a = 0; a < n; ++a) {
        std::size_t k = offset_[a];
        forCandidates(a, x, [&](std::uint32_t b) {
            if (isNeighbor(a, b)) list_[k++] = b;
        });
    }
}

template class NeighborGrid<1>;
template class NeighborGrid<2>;
template class NeighborGrid<3>;

}  // namespace blastsph
