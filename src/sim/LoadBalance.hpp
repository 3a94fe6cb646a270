// Load balance of a pair loop (PairForces.cpp, GasPairForces.cpp, GradientCorrection.cpp) over the threads: each
// thread gets one contiguous range of particles, and the ranges' shares of the pair-loop work
// follow the speeds the threads showed in the loop's previous call.
//
// One contiguous range per thread keeps a thread's neighbours' fields in its own cache (the
// interleaved chunks of a dynamic schedule made both threads fetch the same ones, and a dynamic
// schedule of long chunks lost 5% on two equal vCPUs, docs/benchmarks.md, 2026-12-20).
// Equal shares of the estimated work (neighbours plus one per particle, NeighborGrid::workSplitAt)
// leave a thread waiting when the estimate is off or a core runs slower than the other: a shared
// or throttled virtual CPU, or the efficiency core of a hybrid CPU. So each thread times its
// range, and the next call moves the shares a fifth of the way (kDamping) towards the ones that
// would have made the threads finish together (share_t proportional to share_t / seconds_t).
// Not all the way: one call's timings vary by a few per cent, and a boundary that followed them
// would move particles between the cores' caches at every step.
//
// The results do not depend on the split: each particle writes only its own results, in the
// same order of operations whichever thread computes it. Only the timing does.
// Internal to src/sim.
#pragma once
#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#include <omp.h>

namespace blastsph {

/// Move `share` (fractions summing to 1, one per worker) a fraction kDamping of the way towards the
/// shares that would have made the workers finish together, given the seconds each took for its
/// share (share_t proportional to share_t / seconds_t). Each share stays within [1/4, 7/4] of the
/// even one: a worker preempted for a while keeps part of its range, and measures its speed again
/// when it runs. Unchanged when some worker has no measurement.
inline void rebalance(std::vector<double>& share, const std::vector<double>& seconds, double damping = 0.2) {
    const std::size_t workers = share.size();
    if (workers < 2 || seconds.size() != workers) return;
    double total = 0;  // the workers' summed speeds, work per second
    for (std::size_t t = 0; t < workers; ++t) {
        if (!(seconds[t] > 0) || !(share[t] > 0)) return;
        total += share[t] / seconds[t];
    }
    const double even = 1.0 / static_cast<double>(workers);
    double sum = 0;
    for (std::size_t t = 0; t < workers; ++t) {
        const double balanced = share[t] / seconds[t] / total;  // the share that finishes with the others
        share[t] = std::clamp((1 - damping) * share[t] + damping * balanced, 0.25 * even, 1.75 * even);
        sum += share[t];
    }
    for (double& s : share) s /= sum;
}

class LoadBalance {
public:
    /// The fraction of the way to the measured balance that one call moves the shares.
    static constexpr double kDamping = 0.2;

    /// Before the parallel region: make one share per thread of the region (omp_get_max_threads()),
    /// equal when the number of threads has changed.
    void prepare() {
        const auto threads = static_cast<std::size_t>(std::max(1, omp_get_max_threads()));
        if (share_.size() != threads) share_.assign(threads, 1.0 / static_cast<double>(threads));
        seconds_.assign(threads, 0.0);
    }

    /// Inside the region: the calling thread's particles [first, last).
    template <class Grid>
    std::pair<std::size_t, std::size_t> range(const Grid& grid) const {
        const auto t = static_cast<std::size_t>(omp_get_thread_num());
        const auto threads = static_cast<std::size_t>(omp_get_num_threads());
        if (threads != share_.size()) return {grid.workSplit(t, threads), grid.workSplit(t + 1, threads)};
        double before = 0;
        for (std::size_t k = 0; k < t; ++k) before += share_[k];
        // the last range ends at the last particle whatever the rounding of the shares' sum
        return {grid.workSplitAt(before), grid.workSplitAt(t + 1 == threads ? 1.0 : before + share_[t])};
    }

    /// Inside the region, when the calling thread has done its range: the seconds it took.
    void record(double seconds) {
        const auto t = static_cast<std::size_t>(omp_get_thread_num());
        if (t < seconds_.size()) seconds_[t] = seconds;
    }

    /// After the region: move the shares towards the threads' measured speeds (kDamping).
    void update() { rebalance(share_, seconds_, kDamping); }

    /// The threads' current shares of the work (sum 1; empty before the first prepare()).
    const std::vector<double>& shares() const { return share_; }

private:
    std::vector<double> share_;    ///< thread t's fraction of the pair-loop work
    std::vector<double> seconds_;  ///< thread t's time in the current call
};

}  // namespace blastsph
