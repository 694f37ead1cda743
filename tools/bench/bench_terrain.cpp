/// \file bench_terrain.cpp
/// Height-field meshing within a max vertical error (imaging/terrain.hpp) on ridged 16-bit
/// terrains generated at run time (imaging::ridgedTerrain, rounded to 16 bits as a PNG would be):
/// the Garland-Heckbert greedy-insertion baseline (decimate = false; fogleman's hmm does the
/// same) against riemesh (greedy insertion, then error-preserving collapses), at the same bound.
///
///   bench_terrain [--benchmark_...]   Google Benchmark run (counters: triangles, vertices, maxError, peakMB,
///                                     and for 4096^2 meshGrowthMB: the peak memory meshing adds, in a child)
///   bench_terrain --table             markdown table: triangles, ratio and times at 1024^2, and the 4096^2 run
///   bench_terrain --png N FILE        writes the N x N terrain as a 16-bit PNG (for timing `riemesh terrain`)

#include "bench_memory.hpp"

#include "riemesh/imaging/image_io.hpp"
#include "riemesh/imaging/terrain.hpp"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <map>
#include <string>
#include <vector>

using namespace riemesh;
using riemesh::bench::peakMB;

namespace {

/// The ridged terrain of side n, rounded to 16 bits; generated once per size.
const imaging::HeightField& terrainOf(int n) {
    static std::map<int, imaging::HeightField> cache;
    auto it = cache.find(n);
    if (it == cache.end()) {
        imaging::HeightField f = imaging::ridgedTerrain(n, n, 1);
        for (float& v : f.values) v = float(std::lround(double(v) * 65535.0) / 65535.0);
        it = cache.emplace(n, std::move(f)).first;
    }
    return it->second;
}

imaging::TerrainResult meshOnce(int n, double e, bool decimate) {
    imaging::TerrainOptions o;
    o.maxError = e;
    o.decimate = decimate;
    return imaging::terrainMesh(terrainOf(n), o);
}

void BM_Terrain(benchmark::State& state, int n, double e, bool decimate) {
    terrainOf(n);
    imaging::TerrainResult r;
    for (auto _ : state) r = meshOnce(n, e, decimate);
    if (n >= 4096)  // one more run in a child process: the memory meshing adds to the field's
        state.counters["meshGrowthMB"] = riemesh::bench::childPeakBytes(
                                             state, [&] { meshOnce(n, e, decimate); }, true) /
                                         1048576.0;
    state.counters["triangles"] = double(r.triangles.size());
    state.counters["vertices"] = double(r.vertices.size());
    state.counters["maxError"] = r.error.maxError;
    state.counters["peakMB"] = peakMB();
}

struct Timed {
    imaging::TerrainResult r;
    double wall = 0, cpu = 0;
};

Timed timed(int n, double e, bool decimate) {
    const auto w0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    Timed t{meshOnce(n, e, decimate)};
    t.cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
    t.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    return t;
}

int table() {
    std::printf("| size | E (of range) | method | triangles | vs baseline | wall s | CPU s | max error |\n");
    std::printf("| ---- | ------------ | ------ | --------- | ----------- | ------ | ----- | --------- |\n");
    for (double e : {0.01, 0.003}) {
        terrainOf(1024);
        const Timed gh = timed(1024, e, false), rm = timed(1024, e, true);
        for (const auto& [name, t] : {std::pair{"Garland-Heckbert greedy", &gh}, std::pair{"riemesh", &rm}})
            std::printf("| 1024^2 | %.1f %% | %s | %zu | %.3fx | %.3f | %.3f | %.6f |\n", 100 * e, name,
                        t->r.triangles.size(), double(t->r.triangles.size()) / double(gh.r.triangles.size()), t->wall,
                        t->cpu, t->r.error.maxError);
    }
    terrainOf(4096);
    const Timed big = timed(4096, 0.01, true);
    std::printf("| 4096^2 | 1.0 %% | riemesh | %zu | - | %.3f | %.3f | %.6f |\n", big.r.triangles.size(), big.wall,
                big.cpu, big.r.error.maxError);
    std::printf(
        "\n4096^2: peak resident memory of the process %.0f MB, of which the height field %.0f MB (32-bit floats)\n",
        peakMB(), double(terrainOf(4096).values.size()) * 4 / 1048576);
    return 0;
}

/// The n x n terrain of the benchmark as a 16-bit grey PNG.
int writePng(int n, const std::string& path) {
    const imaging::HeightField& f = terrainOf(n);
    cv::Mat png(n, n, CV_16UC1);
    for (int row = 0; row < n; ++row)
        for (int col = 0; col < n; ++col)
            png.at<std::uint16_t>(row, col) = std::uint16_t(std::lround(double(f.at(col, row)) * 65535.0));
    imaging::writeImage(path, png);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<char*> rest;
    for (int i = 0; i < argc; ++i) {
        if (std::strcmp(argv[i], "--table") == 0) return table();
        if (std::strcmp(argv[i], "--png") == 0 && i + 2 < argc) return writePng(std::atoi(argv[i + 1]), argv[i + 2]);
        rest.push_back(argv[i]);
    }
    for (double e : {0.01, 0.003})
        for (bool decimate : {false, true}) {
            const std::string name =
                std::string("terrain/1024/") + (decimate ? "riemesh/" : "greedy/") + (e == 0.01 ? "1%" : "0.3%");
            benchmark::RegisterBenchmark(name.c_str(), BM_Terrain, 1024, e, decimate)
                ->Unit(benchmark::kMillisecond)
                ->Iterations(2);
        }
    benchmark::RegisterBenchmark("terrain/4096/riemesh/1%", BM_Terrain, 4096, 0.01, true)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
    return bench::runRegisteredBenchmarks(rest);
}
