// Disjoint sets (union-find) with path halving, used to group particles into connected sets:
// explosive charges (sim/Charges.cpp), rock fragments (analysis/Fragments.cpp) and crack arcs
// (analysis/RadialCracks.cpp).
// The root of a set is its smallest index, so the grouping and its numbering in index order do not
// depend on the order in which links are made.
#pragma once
#include <cstddef>
#include <numeric>
#include <vector>

namespace blastsph {

class UnionFind {
public:
    explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), std::size_t(0)); }
    /// The root of a's set: its smallest index.
    std::size_t find(std::size_t a) {
        while (parent_[a] != a) {
            parent_[a] = parent_[parent_[a]];
            a = parent_[a];
        }
        return a;
    }
    void unite(std::size_t a, std::size_t b) {
        a = find(a);
        b = find(b);
        if (a < b) parent_[b] = a;
        else if (b < a) parent_[a] = b;
    }

private:
    std::vector<std::size_t> parent_;
};

}  // namespace blastsph
