// Tests of the pair loops' load balance (sim/LoadBalance.hpp): contiguous per-thread ranges that
// cover every particle once, and shares of the work that follow the threads' measured speeds.
// The timings are made up inside a real two-thread OpenMP region, so the test does not depend on
// the machine's speed.
#include "sim/LoadBalance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include <omp.h>

#include "core/Ranks.hpp"
#include "sph/NeighborGrid.hpp"

using namespace blastsph;

namespace {

/// A square lattice of n x n particles, spacing 1, h = 1.2: a grid with neighbours.
NeighborGrid<2> latticeGrid(int n) {
    std::vector<Dim<2>::Vec> x;
    std::vector<double> h;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            x.emplace_back(i * 1.0, j * 1.0);
            h.push_back(1.2);
        }
    NeighborGrid<2> grid;
    grid.build(x, h);
    return grid;
}

/// Pair-loop work (neighbours plus one per particle) of the particles [first, last).
double work(const NeighborGrid<2>& grid, std::size_t first, std::size_t last) {
    double w = 0;
    for (std::size_t a = first; a < last; ++a) w += static_cast<double>(grid.count(a) + 1);
    return w;
}

/// One call of a pair loop on two threads whose speeds (work per second) are `speed`: returns
/// the two ranges the threads got, and records the seconds their work would have taken.
std::vector<std::pair<std::size_t, std::size_t>> runOnce(LoadBalance& balance, const NeighborGrid<2>& grid,
                                                         const double speed[2]) {
    std::vector<std::pair<std::size_t, std::size_t>> ranges(2);
    balance.prepare();
#pragma omp parallel num_threads(2)
    {
        const auto t = static_cast<std::size_t>(omp_get_thread_num());
        const auto [first, last] = balance.range(grid);
        ranges[t] = {first, last};
        balance.record(work(grid, first, last) / speed[t]);
    }
    balance.update();
    return ranges;
}

class LoadBalanceTest : public ::testing::Test {
protected:
    void SetUp() override {
        threads_ = omp_get_max_threads();
        omp_set_num_threads(2);  // prepare() sizes the shares from omp_get_max_threads()
        omp_set_dynamic(0);
    }
    void TearDown() override { omp_set_num_threads(threads_); }
    int threads_ = 1;
};

}  // namespace

TEST_F(LoadBalanceTest, RangesCoverEveryParticleOnceInOrder) {
    const NeighborGrid<2> grid = latticeGrid(40);
    const std::size_t n = 40 * 40;
    LoadBalance balance;
    const double speed[2] = {1.0, 0.4};
    for (int call = 0; call < 6; ++call) {
        const auto r = runOnce(balance, grid, speed);
        EXPECT_EQ(r[0].first, 0u);
        EXPECT_EQ(r[0].second, r[1].first);
        EXPECT_EQ(r[1].second, n);
    }
}

TEST_F(LoadBalanceTest, EqualSpeedsKeepEqualShares) {
    const NeighborGrid<2> grid = latticeGrid(40);
    LoadBalance balance;
    const double speed[2] = {1.0, 1.0};
    for (int call = 0; call < 10; ++call) runOnce(balance, grid, speed);
    ASSERT_EQ(balance.shares().size(), 2u);
    // within one particle's work of an even split (each particle has about 13 neighbours)
    EXPECT_NEAR(balance.shares()[0], 0.5, 0.01);
    const auto r = runOnce(balance, grid, speed);
    const double total = work(grid, 0, 40 * 40);
    EXPECT_NEAR(work(grid, r[0].first, r[0].second) / total, 0.5, 0.01);
}

TEST_F(LoadBalanceTest, SharesFollowTheThreadsSpeeds) {
    // thread 1 runs at 60% of thread 0's speed (a slower core): the threads finish together when
    // thread 0 has 1/1.6 = 62.5% of the work; equal shares would leave thread 0 idle 40% of the time
    const NeighborGrid<2> grid = latticeGrid(60);
    LoadBalance balance;
    const double speed[2] = {1.0, 0.6};
    const auto first = runOnce(balance, grid, speed);
    const double total = work(grid, 0, 60 * 60);
    EXPECT_NEAR(work(grid, first[0].first, first[0].second) / total, 0.5, 0.01);  // no measurement yet
    std::vector<std::pair<std::size_t, std::size_t>> r;
    for (int call = 0; call < 30; ++call) r = runOnce(balance, grid, speed);
    EXPECT_NEAR(balance.shares()[0], 0.625, 0.005);
    const double t0 = work(grid, r[0].first, r[0].second) / speed[0];
    const double t1 = work(grid, r[1].first, r[1].second) / speed[1];
    EXPECT_NEAR(t0 / t1, 1.0, 0.02) << "the two threads should finish together";
}

TEST_F(LoadBalanceTest, AStalledThreadKeepsAQuarterOfItsShare) {
    // A thread preempted (100 times slower) for several calls loses a fifth of the way to its
    // measured share per call, but keeps a quarter of the even share; the shares come back once it
    // runs at full speed again.
    const NeighborGrid<2> grid = latticeGrid(40);
    LoadBalance balance;
    const double equal[2] = {1.0, 1.0}, stalled[2] = {1.0, 0.01};
    runOnce(balance, grid, equal);
    runOnce(balance, grid, stalled);
    const double d = LoadBalance::kDamping;
    EXPECT_NEAR(balance.shares()[1], (1 - d) * 0.5 + d * 0.01 / 1.01, 0.01);
    for (int call = 0; call < 8; ++call) runOnce(balance, grid, stalled);
    EXPECT_NEAR(balance.shares()[1], 0.25 * 0.5, 1e-12);  // the clamp
    const auto r = runOnce(balance, grid, stalled);
    EXPECT_GT(r[1].second - r[1].first, 40u * 40u / 10u);
    for (int call = 0; call < 25; ++call) runOnce(balance, grid, equal);
    EXPECT_NEAR(balance.shares()[1], 0.5, 0.01);
}

TEST_F(LoadBalanceTest, AChangedThreadCountStartsFromEqualShares) {
    const NeighborGrid<2> grid = latticeGrid(30);
    LoadBalance balance;
    const double speed[2] = {1.0, 0.5};
    for (int call = 0; call < 8; ++call) runOnce(balance, grid, speed);
    EXPECT_GT(balance.shares()[0], 0.6);
    omp_set_num_threads(1);
    balance.prepare();
    ASSERT_EQ(balance.shares().size(), 1u);
    EXPECT_EQ(balance.shares()[0], 1.0);
    std::pair<std::size_t, std::size_t> r;
#pragma omp parallel num_threads(1)
    r = balance.range(grid);
    EXPECT_EQ(r.first, 0u);
    EXPECT_EQ(r.second, 30u * 30u);
}

// The ranks of a distributed run (core/Ranks.hpp) divide the particles into contiguous shares by
// their fractions, and rebalance moves the fractions as it moves the threads' shares.
TEST(RankShares, ContiguousSharesFollowTheFractions) {
    struct FourRanks : Ranks {
        int size() const override { return 4; }
    } ranks;
    const std::vector<std::size_t> equal = ranks.shares(1001);
    EXPECT_EQ(equal, (std::vector<std::size_t>{0, 250, 500, 750, 1001}));
    const std::vector<std::size_t> uneven = ranks.shares(1000, {0.1, 0.2, 0.3, 0.4});
    ASSERT_EQ(uneven.size(), 5u);
    EXPECT_EQ(uneven.front(), 0u);
    EXPECT_EQ(uneven.back(), 1000u);
    const std::size_t expected[] = {0, 100, 300, 600, 1000};
    for (std::size_t r = 0; r < 5; ++r) EXPECT_NEAR(static_cast<double>(uneven[r]), static_cast<double>(expected[r]), 1.0);
    // fewer particles than ranks: empty shares, still in order and covering all
    const std::vector<std::size_t> few = ranks.shares(2, {0.1, 0.2, 0.3, 0.4});
    for (std::size_t r = 0; r < 4; ++r) EXPECT_LE(few[r], few[r + 1]);
    EXPECT_EQ(few.back(), 2u);
    EXPECT_EQ(Ranks::serial().shares(7), (std::vector<std::size_t>{0, 7}));
}

TEST(RankShares, RebalanceMovesTowardsTheMeasuredSpeeds) {
    std::vector<double> share{0.5, 0.5};
    // rank 0 took three times as long for the same share: the balanced shares are 1/4, 3/4
    for (int k = 0; k < 200; ++k) {
        const std::vector<double> seconds{3.0 * share[0], 1.0 * share[1]};
        rebalance(share, seconds);
    }
    EXPECT_NEAR(share[0], 0.25, 1e-6);
    EXPECT_NEAR(share[1], 0.75, 1e-6);
    // a missing measurement leaves the shares as they are
    rebalance(share, {0.0, 1.0});
    EXPECT_NEAR(share[0], 0.25, 1e-6);
    // a rank far slower keeps a quarter of the even share
    for (int k = 0; k < 200; ++k) rebalance(share, {100.0 * share[0], share[1]});
    EXPECT_NEAR(share[0], 0.125, 1e-9);
    EXPECT_NEAR(share[1], 0.875, 1e-9);
}
