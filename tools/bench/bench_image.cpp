/// \file bench_image.cpp
/// Image approximation on camera.png (512 x 512): PSNR at 0.5 / 1 / 2 / 3 % of the pixels as
/// vertices, by metric kind and fit, with the time of the whole pipeline (read to rendering, one
/// core) and the peak memory. Reference floors (issue 6): Garland-Heckbert greedy insertion with
/// least-squares refit 25.5 / 27.1 / 28.5 / 29.5 dB, uniform grid least squares 21.7 / 22.6 / 23.7 / 24.4 dB.
///
///   bench_image [IMAGE] [--benchmark_...]   Google Benchmark run (counters: PSNR_dB, vertices, peakMB)
///   bench_image --table [IMAGE]             markdown table (density x metric x fit), also the grid baseline

#include "riemesh/imaging/approximation.hpp"
#include "riemesh/imaging/grid_mesh.hpp"
#include "riemesh/imaging/image_approximation.hpp"
#include "riemesh/imaging/image_io.hpp"
#include "riemesh/imaging/image_quality.hpp"
#include "riemesh/imaging/render.hpp"

#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

using namespace riemesh;

namespace {

std::string gImage = "/work/shared/data/images/camera.png";
const std::vector<double> kDensities = {0.5, 1, 2, 3};
const std::vector<std::string> kKinds = {"euclidean", "gradient", "structure", "hessian"};

double peakMB() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_maxrss) / 1024.0;
}

struct Run {
    double psnr = 0, seconds = 0;
    std::size_t vertices = 0;
};

/// The whole pipeline from reading the file to the rendering and its PSNR.
Run runPipeline(double density, const std::string& kind, imaging::FitMethod fit) {
    const auto t0 = std::chrono::steady_clock::now();
    const imaging::ImageValues img = imaging::toImageValues(imaging::readImage(gImage));
    imaging::ImageApproximationOptions o;
    o.vertices = std::size_t(std::lround(density / 100.0 * double(img.pixelCount())));
    o.metric.kind = imaging::imageMetricKindFromName(kind);
    o.fit = fit;
    const auto r = imaging::approximateImage(img, o);
    Run run;
    run.psnr = r.psnr;
    run.vertices = r.mesh.vertexCount();
    run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return run;
}

/// Uniform grid with least-squares values (the lower reference).
double gridPsnr(double density) {
    const imaging::ImageValues img = imaging::toImageValues(imaging::readImage(gImage));
    const auto n = int(std::lround(density / 100.0 * double(img.pixelCount())));
    const core::TriMesh m = imaging::rectangleGridMeshWithBudget(img.width, img.height, n);
    const auto map = imaging::rasterizeMesh(m, img.width, img.height);
    const auto fit = imaging::fitVertexValues(m, map, img);
    return imaging::psnr(imaging::toMat8(img), imaging::toMat8(imaging::renderPiecewiseLinear(m, map, fit.values, img.channels)));
}

void BM_Image(benchmark::State& state, double density, std::string kind, imaging::FitMethod fit) {
    Run run;
    for (auto _ : state) run = runPipeline(density, kind, fit);
    state.counters["PSNR_dB"] = run.psnr;
    state.counters["vertices"] = double(run.vertices);
    state.counters["peakMB"] = peakMB();
}

int table() {
    const double gh[] = {25.5, 27.1, 28.5, 29.5};
    std::printf("| density | vertices | grid LS | GH refit | fit | euclidean | gradient | structure | hessian |\n");
    std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
    for (std::size_t d = 0; d < kDensities.size(); ++d)
        for (auto fit : {imaging::FitMethod::LeastSquares, imaging::FitMethod::Interpolate}) {
            std::string row;
            std::size_t vertices = 0;
            for (const std::string& k : kKinds) {
                const Run r = runPipeline(kDensities[d], k, fit);
                vertices = r.vertices;
                char cell[64];
                std::snprintf(cell, sizeof cell, " %.2f dB, %.2f s |", r.psnr, r.seconds);
                row += cell;
            }
            std::printf("| %.1f %% | %zu | %.2f | %.1f | %s |%s\n", kDensities[d], vertices, gridPsnr(kDensities[d]), gh[d],
                        fit == imaging::FitMethod::LeastSquares ? "l2" : "interpolate", row.c_str());
            std::fflush(stdout);
        }
    std::printf("\npeak memory of the whole table run: %.0f MB\n", peakMB());
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<char*> rest;
    bool wantTable = false;
    for (int i = 0; i < argc; ++i) {
        if (std::strcmp(argv[i], "--table") == 0) wantTable = true;
        else if (i > 0 && argv[i][0] != '-') gImage = argv[i];
        else rest.push_back(argv[i]);
    }
    if (wantTable) return table();
    for (double d : kDensities)
        for (const std::string& k : kKinds)
            benchmark::RegisterBenchmark(("image/" + k + "/l2/" + std::to_string(d).substr(0, 3) + "%").c_str(), BM_Image,
                                         d, k, imaging::FitMethod::LeastSquares)
                ->Unit(benchmark::kMillisecond)
                ->Iterations(1);
    int n = int(rest.size());
    benchmark::Initialize(&n, rest.data());
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
