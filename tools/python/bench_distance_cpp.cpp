// C++ reference for tools/bench/bench_python.py: times the run that riemesh.distance() makes
// (FastMarcher construction + one source + propagation, result moved out) on a 1024 x 1024
// constant metric M = R(0.3) diag(1, mu^2) R(0.3)^T over [-1, 1]^2, best thread CPU time (and best
// wall time) of `repeats` runs.
// Usage: bench_distance_cpp [side=1024] [mu=10] [repeats=5]; prints "cpu_seconds <best>", "wall_seconds <best>".
#include "riemesh/fastmarch/fast_marching.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <limits>

using namespace riemesh;

namespace {
// Thread CPU time (s): the machine is shared, so wall time would measure the neighbours.
double cpuNow() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}
}  // namespace

int main(int argc, char** argv) {
    const int side = argc > 1 ? std::atoi(argv[1]) : 1024;
    const double mu = argc > 2 ? std::atof(argv[2]) : 10.0;
    const int repeats = argc > 3 ? std::atoi(argv[3]) : 5;
    core::GridGeometry g;
    g.width = g.height = side;
    g.origin = {-1, -1};
    g.spacing = 2.0 / (side - 1);
    const core::MetricField metric = core::MetricField::constant(g, core::Tensor2::fromEigen(1, mu * mu, 0.3));
    const std::vector<fastmarch::Source> sources{fastmarch::Source{{0, 0}}};
    double best = std::numeric_limits<double>::infinity(), bestWall = best, checksum = 0;
    for (int r = 0; r < repeats; ++r) {
        const auto w0 = std::chrono::steady_clock::now();
        const double t0 = cpuNow();
        fastmarch::FastMarchResult res = fastmarch::fastMarch(metric, sources);
        const double t1 = cpuNow();
        const auto w1 = std::chrono::steady_clock::now();
        best = std::min(best, t1 - t0);
        bestWall = std::min(bestWall, std::chrono::duration<double>(w1 - w0).count());
        checksum += res.distance[res.distance.size() - 1];
    }
    std::printf("cpu_seconds %.6f\nwall_seconds %.6f\nchecksum %.6f\n", best, bestWall, checksum / repeats);
    return 0;
}
