// Cell-list neighbour search, O(N), rebuilt every step (architecture.md "Neighbour grid").
// Cells are cubes of side >= max(h), searched two cells around; particles are counting-sorted into cells (stable, so the
// result does not depend on the thread count). Neighbour lists are stored in CSR form (one buffer
// per fixed chunk of 512 particles) and hold
// every b != a with r_ab < 2 h_ab, h_ab = (h_a + h_b)/2 (Eq. 15 with k = 2).
// The grid reads positions and smoothing lengths only (a narrow interface): ghost or halo
// particles can be appended to those arrays later.
#pragma once
#include <cstdint>
#include <vector>

#include "core/Dim.hpp"

namespace blastsph {

template <int D>
class NeighborGrid {
public:
    using Vec = typename Dim<D>::Vec;

    /// Build cells and neighbour lists for positions x with smoothing lengths h.
    void build(const std::vector<Vec>& x, const std::vector<double>& h);

    /// Neighbours of particle a: [begin(a), end(a)) into indices().
    const std::uint32_t* begin(std::size_t a) const {
        const std::size_t ch = a / kChunk;
        return chunkLists_[ch].data() + (offset_[a] - offset_[ch * kChunk]);
    }
    const std::uint32_t* end(std::size_t a) const { return begin(a) + count(a); }
    std::size_t count(std::size_t a) const { return offset_[a + 1] - offset_[a]; }
    std::size_t totalPairs() const { return offset_.empty() ? 0 : offset_.back(); }

    /// Linear cell index of every particle after the last build (for storage reordering).
    const std::vector<std::int64_t>& cellOf() const { return cellOf_; }

private:
    template <class F>
    void forCandidates(std::size_t a, const std::vector<Vec>& x, F&& f) const;

    double cell_ = 0;
    int reach_ = 2;
    std::vector<std::vector<std::uint32_t>> chunkLists_;
    Vec origin_;
    Eigen::Matrix<std::int64_t, D, 1> dims_;
    std::vector<std::int64_t> cellOf_;
    std::vector<std::int64_t> cellStart_;
    std::vector<std::uint32_t> sorted_;
    static constexpr std::size_t kChunk = 512;  ///< particles per neighbour-list chunk
    std::vector<std::size_t> offset_;           ///< global prefix of neighbour counts
};

}  // namespace blastsph
