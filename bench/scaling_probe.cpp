// What two threads can gain on this machine, independently of blastsph: the throughput of 1 and
// 2 OpenMP threads on (a) a pure floating-point loop (four independent multiply-add chains per
// thread, no memory traffic) and (b) a streaming loop (each thread updates its own 128 MB array).
// Each thread does the same work whatever the thread count, so throughput ratio = 2 t1 / t2.
// Pure compute near 2 means two real cores; the streaming ratio is the ceiling for code whose
// time goes to memory traffic (docs/benchmarks.md, "What the machine allows").
// usage: scaling_probe [rounds]   (fastest of `rounds` alternating runs, default 3)
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {

double compute(int threads) {
    const auto t0 = std::chrono::steady_clock::now();
    double sink = 0;
#pragma omp parallel num_threads(threads) reduction(+ : sink)
    {
        double a = 1.0001, b = 0.9999, c = 1.00001, d = 0.99999;
        for (long i = 0; i < 300000000L; ++i) {
            a = a * 1.0000001 + 1e-9;
            b = b * 0.9999999 + 1e-9;
            c = c * 1.0000002 - 1e-9;
            d = d * 0.9999998 + 2e-9;
        }
        sink = a + b + c + d;
    }
    if (sink == 0) std::puts("");  // keep the loop
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double stream(int threads) {
    double seconds = 0;
#pragma omp parallel num_threads(threads) reduction(max : seconds)
    {
        std::vector<double> v(std::size_t{1} << 24, 1.0);  // 128 MB per thread, touched first
#pragma omp barrier
        const auto t0 = std::chrono::steady_clock::now();
        for (int r = 0; r < 20; ++r)
            for (double& x : v) x = x * 1.0000001 + 1e-9;
        seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (v[12345] == 0) std::puts("");
    }
    return seconds;
}

}  // namespace

int main(int argc, char** argv) {
    const int rounds = argc > 1 ? std::atoi(argv[1]) : 3;
    double c1 = 1e300, c2 = 1e300, s1 = 1e300, s2 = 1e300;
    for (int k = 0; k < rounds; ++k) {
        c1 = std::min(c1, compute(1));
        c2 = std::min(c2, compute(2));
        s1 = std::min(s1, stream(1));
        s2 = std::min(s2, stream(2));
    }
    std::printf("pure compute: 1 thread %.3f s, 2 threads %.3f s (same work each): throughput x%.2f\n", c1, c2, 2 * c1 / c2);
    std::printf("streaming:    1 thread %.3f s, 2 threads %.3f s (same work each): throughput x%.2f\n", s1, s2, 2 * s1 / s2);
}
