// Micro benchmarks: kernel evaluation, neighbour-grid build (2D, 3D) and one full SPH step of the reduced
// 2D slab (particle-steps/s). Run: build/bench/bench_micro
#include <benchmark/benchmark.h>

#include <random>

#include "io/CaseSpec.hpp"
#include "sim/Setup.hpp"
#include "sim/Simulation.hpp"
#include "sph/Kernel.hpp"
#include "sph/NeighborGrid.hpp"

using namespace blastsph;

static void BM_KernelValueAndDerivativeInv(benchmark::State& state) {
    double r = 0.1, acc = 0;
    for (auto _ : state) {
        double W, dW;
        CubicSpline<2>::valueAndDerivativeInv(r, 1.0, W, dW);
        acc += W + dW;
        r = r < 1.9 ? r + 1e-3 : 0.1;
    }
    benchmark::DoNotOptimize(acc);
}
BENCHMARK(BM_KernelValueAndDerivativeInv);

static void BM_NeighborGrid2d(benchmark::State& state) {
    const int n = static_cast<int>(state.range(0));
    std::vector<Dim<2>::Vec> x;
    std::vector<double> h;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            x.emplace_back(i * 1.0, j * 1.0);
            h.push_back(1.2);
        }
    NeighborGrid<2> grid;
    for (auto _ : state) grid.build(x, h);
    state.SetItemsProcessed(state.iterations() * n * n);
}
BENCHMARK(BM_NeighborGrid2d)->Arg(64)->Arg(256);

// A 3D lattice at the rock cases' h = 1.2 dx, jittered by up to 0.1 dx (a fixed seed).
static void BM_NeighborGrid3d(benchmark::State& state) {
    const int n = static_cast<int>(state.range(0));
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> jitter(-0.1, 0.1);
    std::vector<Dim<3>::Vec> x;
    std::vector<double> h;
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                x.emplace_back(i + jitter(rng), j + jitter(rng), k + jitter(rng));
                h.push_back(1.2);
            }
    NeighborGrid<3> grid;
    for (auto _ : state) grid.build(x, h);
    state.SetItemsProcessed(state.iterations() * n * n * n);
    state.counters["pairs/particle"] = static_cast<double>(grid.totalPairs()) / static_cast<double>(x.size());
}
BENCHMARK(BM_NeighborGrid3d)->Arg(32);

static void BM_SlabStep(benchmark::State& state) {
    const CaseSpec spec = readCase(std::string(BLASTSPH_SOURCE_DIR_BENCH) + "/cases/tnt_slab_2d_small.toml");
    Simulation<2> sim(spec, setupParticles<2>(spec));
    sim.initialise();
    for (int k = 0; k < 100; ++k) sim.step(1.0);  // into the detonation
    for (auto _ : state) sim.step(1.0);
    state.SetItemsProcessed(state.iterations() * static_cast<long>(sim.particles().size()));
}
BENCHMARK(BM_SlabStep)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
