// The processes of a distributed run (MPI ranks, docs/design.md "Several machines"): each holds
// every particle (replicated data) and computes the neighbour lists and pair sums of its own
// contiguous share of them; the shares' results are then exchanged, so that every process has the
// whole state again and continues bitwise identically to the others and to a one-process run.
// This interface keeps the core free of MPI: by default there is one process (Ranks::serial());
// the MPI implementation (parallel/MpiRanks.cpp) is linked into the executable only.
#pragma once
#include <algorithm>
#include <cstddef>
#include <vector>

namespace blastsph {

class Ranks {
public:
    virtual ~Ranks() = default;
    virtual int rank() const { return 0; }
    virtual int size() const { return 1; }
    bool root() const { return rank() == 0; }
    bool distributed() const { return size() > 1; }

    /// The first particle of each rank's contiguous share of n, and n at the end (size() + 1
    /// entries), for the ranks' fractions of the particles (empty: equal shares).
    std::vector<std::size_t> shares(std::size_t n, const std::vector<double>& fractions = {}) const {
        const auto ranks = static_cast<std::size_t>(size());
        std::vector<std::size_t> s(ranks + 1, 0);
        double before = 0;
        for (std::size_t r = 1; r < ranks; ++r) {
            if (fractions.size() == ranks) {
                before += fractions[r - 1];
                s[r] = std::min(n, static_cast<std::size_t>(before * static_cast<double>(n)));
            } else {
                s[r] = n * r / ranks;
            }
            s[r] = std::max(s[r], s[r - 1]);
        }
        s[ranks] = n;
        return s;
    }

    /// In place: items [shares[r], shares[r+1]) of the array at `data` (items of `itemBytes`
    /// bytes) from rank r to every rank. A no-op for one process.
    virtual void allgather(void* /*data*/, std::size_t /*itemBytes*/, const std::vector<std::size_t>& /*shares*/) const {}
    /// Every rank's value, in rank order, on every rank.
    virtual std::vector<double> gather(double local) const { return {local}; }
    /// Sum over the ranks (exact for integers).
    virtual std::size_t sum(std::size_t local) const { return local; }
    /// True when every rank has this value, to the bit (a check that the ranks' states agree).
    virtual bool same(double /*local*/) const { return true; }
    /// True on every rank when it is true on some rank.
    virtual bool any(bool local) const { return local; }
    /// Stop every process with this exit status (after an error on some of them only).
    virtual void abort(int /*status*/) const {}

    /// allgather of a std::vector's shares.
    template <class T>
    void allgather(std::vector<T>& a, const std::vector<std::size_t>& shares) const {
        if (distributed() && !a.empty()) allgather(a.data(), sizeof(T), shares);
    }

    /// One process: what the core uses unless given another.
    static const Ranks& serial();
    /// The executable's processes: serial() unless main() installed MPI's.
    static const Ranks& world();
    static void setWorld(const Ranks* world);
};

}  // namespace blastsph
