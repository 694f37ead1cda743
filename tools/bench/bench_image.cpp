/// \file bench_image.cpp
/// Image approximation on camera.png (512 x 512): PSNR at 0.5 / 1 / 2 / 3 % of the pixels as
/// vertices, by metric kind and fit, with the time of the whole pipeline (read to rendering, one
/// core) and the peak memory. Two baselines, computed here at the same vertex budgets: a uniform
/// grid and Garland-Heckbert greedy insertion (greedy_insertion.hpp), both with the least-squares
/// fit of the vertex values that riemesh uses (imaging::fitVertexValues).
///
///   bench_image [IMAGE] [--benchmark_...]   Google Benchmark run (counters: PSNR_dB, vertices, peakMB)
///   bench_image --table [IMAGE]             markdown table (density x metric x fit) with both baselines
///   bench_image --one PERCENT [IMAGE] [--kind K] [--fit l2|interpolate] [--insert-fraction F]
///               [--batch F] [--relocate N] [--step PX] [--flip-rounds N] [--spacing PX] [--steps]
///                                           one run with PSNR and the time of each stage
///                                           (wall, and CPU of all threads; with --steps the
///                                           improvement's steps by kind too)
///   bench_image --upscale IMAGE SIZE OUT    IMAGE resized to SIZE x SIZE (bicubic, cv::INTER_CUBIC),
///                                           the large inputs of docs/figures.md

#include "bench_memory.hpp"
#include "greedy_insertion.hpp"

#include "riemesh/imaging/approximation.hpp"
#include "riemesh/imaging/grid_mesh.hpp"
#include "riemesh/imaging/image_approximation.hpp"
#include "riemesh/imaging/image_io.hpp"
#include "riemesh/imaging/image_quality.hpp"
#include "riemesh/imaging/render.hpp"

#include <benchmark/benchmark.h>
#include <opencv2/imgproc.hpp>
#include <sys/resource.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

using namespace riemesh;

namespace {

std::string gImage = RIEMESH_SOURCE_DIR "/samples/camera.png";
const std::vector<double> kDensities = {0.5, 1, 2, 3};
const std::vector<std::string> kKinds = {"euclidean", "gradient", "structure", "hessian"};

using riemesh::bench::peakMB;

struct Run {
    double psnr = 0, seconds = 0;
    std::size_t vertices = 0;
};

/// The whole pipeline from reading the file to the rendering and its PSNR.
Run runPipeline(double density, const std::string& kind, imaging::FitMethod fit) {
    const auto t0 = std::chrono::steady_clock::now();
    const imaging::ImageValues img = imaging::toImageValues(imaging::readImage(gImage));
    // The library's defaults are those of `riemesh image` (insertion, flip rounds, relocation,
    // metric options): only the vertex budget, the metric kind and the fit are set here.
    imaging::ImageApproximationOptions o;
    o.vertices = std::size_t(std::lround(density / 100.0 * double(img.pixelCount())));
    o.metric.kind = imaging::parseImageMetricKind(kind);
    o.fit = fit;
    const auto r = imaging::approximateImage(img, o);
    Run run;
    run.psnr = r.psnr;
    run.vertices = r.mesh.vertexCount();
    run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return run;
}

/// CPU seconds (user + system, all threads) of this process so far.
double processCpuSeconds() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

/// Parses `--one` runs: the pipeline's tuning options from the command line, stage timings out.
int one(int argc, char** argv) {
    double density = 2;
    std::string kind = imaging::toString(imaging::ImageMetricOptions{}.kind);
    imaging::ImageApproximationOptions o;
    for (int i = 1; i + 1 < argc; ++i) {
        const std::string a = argv[i];
        const char* v = argv[i + 1];
        if (a == "--one")
            density = std::atof(v);
        else if (a == "--kind")
            kind = v;
        else if (a == "--fit")
            o.fit = imaging::parseFitMethod(v);
        else if (a == "--insert-fraction")
            o.insertFraction = std::atof(v);
        else if (a == "--batch")
            o.insertBatchFraction = std::atof(v);
        else if (a == "--relocate")
            o.relocationPasses = std::atoi(v);
        else if (a == "--step")
            o.relocationStepPx = std::atof(v);
        else if (a == "--flip-rounds")
            o.flipRounds = std::atoi(v);
        else if (a == "--boundary")
            o.boundarySpacingFactor = std::atof(v);
        else if (a == "--spacing")
            o.samplingSpacingPx = std::atoi(v);
        else
            continue;
        ++i;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const imaging::ImageValues img = imaging::toImageValues(imaging::readImage(gImage));
    const double read = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    o.vertices = std::size_t(std::lround(density / 100.0 * double(img.pixelCount())));
    o.metric.kind = imaging::parseImageMetricKind(kind);
    // CPU seconds of each stage (all threads), from the progress calls at each stage's start:
    // the figures that hold on a loaded machine, where the report's wall seconds do not.
    std::vector<std::pair<std::string, double>> cpu;
    // with --steps, the improvement's steps too (insertion, flip rounds, relocation passes), summed by kind
    bool steps = false;
    for (int i = 1; i < argc; ++i) steps = steps || std::strcmp(argv[i], "--steps") == 0;
    o.progress = [&cpu, steps](const std::string& stage) {
        if (stage.find(':') == std::string::npos || steps) cpu.emplace_back(stage, processCpuSeconds());
    };
    const auto r = imaging::approximateImage(img, o);
    cpu.emplace_back("end", processCpuSeconds());
    const auto& t = r.timings;
    std::printf("%.1f %% %s: %zu vertices, PSNR %.2f dB (before improve %.2f), SSIM %.4f, %zu flips\n", density,
                kind.c_str(), r.mesh.vertexCount(), r.psnr, r.psnrBeforeImprove, r.ssim, r.flips);
    std::printf(
        "seconds: read %.3f metric %.3f sampling %.3f triangulation %.3f fit %.3f improve %.3f render %.3f "
        "total %.3f; peak %.0f MB\n",
        read, t.metric, t.sampling, t.triangulation, t.fit, t.improve, t.render, read + t.total(), peakMB());
    std::printf("cpu seconds:");
    std::vector<std::pair<std::string, double>> byKind;  // stage or step kind (digits dropped), in order
    for (std::size_t k = 0; k + 1 < cpu.size(); ++k) {
        std::string name = cpu[k].first;
        name.erase(std::remove_if(name.begin(), name.end(), [](char c) { return std::isdigit(c) != 0; }), name.end());
        name.erase(name.find_last_not_of(' ') + 1);
        auto it = std::find_if(byKind.begin(), byKind.end(), [&](const auto& e) { return e.first == name; });
        if (it == byKind.end()) it = byKind.insert(byKind.end(), {name, 0.0});
        it->second += cpu[k + 1].second - cpu[k].second;
    }
    for (const auto& [name, seconds] : byKind) std::printf(" %s %.3f", name.c_str(), seconds);
    std::printf("; process %.3f\n", processCpuSeconds());
    return 0;
}

/// PSNR of a mesh of the image with least-squares vertex values (riemesh's fit).
double leastSquaresPsnr(const core::TriMesh& m, const imaging::ImageValues& img) {
    const core::MeshCheck check = core::checkMesh(m);
    if (!check.ok()) throw std::runtime_error("baseline mesh is broken: " + check.summary());
    const auto map = imaging::rasterizeMesh(m, img.width, img.height);
    const auto fit = imaging::fitVertexValues(m, map, img);
    return imaging::psnr(imaging::toMat8(img),
                         imaging::toMat8(imaging::renderPiecewiseLinear(m, map, fit.values, img.channels)));
}

/// Uniform grid with least-squares values (the lower reference).
double gridPsnr(double density) {
    const imaging::ImageValues img = imaging::toImageValues(imaging::readImage(gImage));
    const auto n = int(std::lround(density / 100.0 * double(img.pixelCount())));
    return leastSquaresPsnr(imaging::rectangleGridMeshWithBudget(img.width, img.height, n), img);
}

/// Garland-Heckbert greedy insertion to the same vertex budget, least-squares values.
Run greedyInsertionRun(double density) {
    const auto t0 = std::chrono::steady_clock::now();
    const imaging::ImageValues img = imaging::toImageValues(imaging::readImage(gImage));
    const auto n = std::size_t(std::lround(density / 100.0 * double(img.pixelCount())));
    const core::TriMesh m = bench::greedyInsertionMesh(img, n);
    Run run;
    run.psnr = leastSquaresPsnr(m, img);
    run.vertices = m.vertexCount();
    run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return run;
}

void BM_Image(benchmark::State& state, double density, std::string kind, imaging::FitMethod fit) {
    Run run;
    for (auto _ : state) run = runPipeline(density, kind, fit);
    state.counters["PSNR_dB"] = run.psnr;
    state.counters["vertices"] = double(run.vertices);
    state.counters["peakMB"] = peakMB();
}

int table() {
    std::printf(
        "| density | vertices | grid LS | Garland-Heckbert LS | fit | euclidean | gradient | structure | hessian |\n");
    std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
    for (std::size_t d = 0; d < kDensities.size(); ++d) {
        const Run gh = greedyInsertionRun(kDensities[d]);
        const double grid = gridPsnr(kDensities[d]);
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
            std::printf("| %.1f %% | %zu | %.2f | %.2f dB, %.2f s (%zu vertices) | %s |%s\n", kDensities[d], vertices,
                        grid, gh.psnr, gh.seconds, gh.vertices,
                        fit == imaging::FitMethod::LeastSquares ? "l2" : "interpolate", row.c_str());
            std::fflush(stdout);
        }
    }
    std::printf("\npeak memory of the whole table run: %.0f MB\n", peakMB());
    return 0;
}

/// bench_image --upscale IMAGE SIZE OUT: a large test photo from a bundled one.
int upscale(int argc, char** argv) {
    if (argc != 5 || std::atoi(argv[3]) < 2) {
        std::fprintf(stderr, "usage: bench_image --upscale IMAGE SIZE OUT\n");
        return 2;
    }
    cv::Mat big;
    const int size = std::atoi(argv[3]);
    cv::resize(imaging::readImage(argv[2]), big, cv::Size(size, size), 0, 0, cv::INTER_CUBIC);
    imaging::writeImage(argv[4], big);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc > 1 && std::strcmp(argv[1], "--upscale") == 0) return upscale(argc, argv);
    std::vector<char*> rest;
    bool wantTable = false, wantOne = false;
    for (int i = 0; i < argc; ++i) {
        if (std::strcmp(argv[i], "--table") == 0)
            wantTable = true;
        else if (std::strcmp(argv[i], "--one") == 0)
            wantOne = true, ++i;
        else if (std::strcmp(argv[i], "--steps") == 0)
            continue;  // a flag without a value
        else if (wantOne && argv[i][0] == '-')
            ++i;  // option value
        else if (i > 0 && argv[i][0] != '-')
            gImage = argv[i];
        else
            rest.push_back(argv[i]);
    }
    if (wantOne) return one(argc, argv);
    if (wantTable) return table();
    for (double d : kDensities)
        for (const std::string& k : kKinds)
            benchmark::RegisterBenchmark(("image/" + k + "/l2/" + std::to_string(d).substr(0, 3) + "%").c_str(),
                                         BM_Image, d, k, imaging::FitMethod::LeastSquares)
                ->Unit(benchmark::kMillisecond)
                ->Iterations(1);
    return bench::runRegisteredBenchmarks(rest);
}
