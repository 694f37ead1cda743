// Benchmarks of planar domain meshing (refine/domain_mesher.hpp), Release, one core.
//
// - BM_EuclideanHoles: samples/letter_a.poly (a letter with two holes), min angle 28, size
//   chosen for about 100,000 triangles (target <= 3 s, peak <= 1 GB); the same run also times
//   CGAL's Delaunay_mesher_2 on the same domain (counters cgal_*; ratio = ours / CGAL).
// - BM_CgalReference: CGAL alone at 20.7 and 28 degrees with an edge bound giving ~100k triangles.
// - BM_AnisotropicSquare: the unit square with the BAMG benchmark metric,
//   R(t) diag(1/0.05^2, 1/h2^2) R(t)^T, t = pi (x + y) / 2, h2 = 0.005 + 0.0225 (1 + sin 2 pi x);
//   ideal count ~2,900 triangles (the metric area / (sqrt 3 / 4)); counters: triangles, ideal,
//   unit-edge share, min / mean quality q; reference FreeFem++ BAMG: 2,861 triangles, 99.9%
//   unit edges, mean q 0.956, min 0.63, 1.4 s.
// - BM_AnisotropicSquareOptimized/L/R: the whole pipeline timed, meshing with L Lloyd
//   iterations then the steps of `riemesh domain` in the metric: recipe R = 0 is
//   `--flips --odt 5`, R = 1 is `--remesh 1 --flips --odt 10 --angles 35,110`; counters cpu_s_STEP
//   give each optimisation step's processor time (robust on a shared machine).
// - BM_PslgSquare/F: the square [0, 10]^2, min angle 28, size 0.045 (about 100k triangles);
//   F = 1 adds 1,000 interior segments (open cracks of length 0.09, random directions, one per
//   cell of a 32 x 32 grid, 1,024 in all) and 1,000 free points (one per cell, 0.1 from the
//   crack's centre); F = 0 is the bare square. Counters: triangles, seconds, s_per_ktri.
// - BM_LetterVsCgal: samples/letter_a.poly at 28 degrees, about 100k triangles (size 0.028),
//   then CGAL's Delaunay_mesher_2 at 28 degrees with its edge bound rescaled once so that its
//   triangle count matches ours (within a few %): seconds, triangles per second and the ratio.
// - BM_CoastlineVsCgal: a generated fractal coastline (4,096 vertices, two fractal holes of 512
//   vertices; shortest segment about 0.001 of the domain) at 28 degrees and about 100k
//   triangles, CGAL matched as above; the memory each adds is measured in a forked child.
// - BM_LetterMillion: samples/letter_a.poly at 28 degrees and about one million triangles:
//   seconds and the peak of a forked child.
// - BM_LloydSquare/C: the unit square with the benchmark metric on 201 x 201 nodes, size 1,
//   10 Lloyd iterations (as `riemesh domain ... --size 1 --lloyd 10`); C = the iterations
//   on Lloyd's canvas after the coarse stage (2 = the default, 10 = all on Lloyd's canvas).
//   Counters: the Lloyd stage's seconds, re-marched nodes, unit-edge share and mean q.
// - BM_LloydMarch/Q: one multi-source march of Lloyd's canvas of that square (606 x 606 nodes)
//   from 1,541 random sources; Q = 0 the 4-ary lazy heap, 1 the radix heap.
// - BM_AnisotropicRefinement/S: the refinement alone (no canvas, no steps) of the unit square in
//   the benchmark metric on 801 x 801 nodes at size S / 1000 (200: about 65k triangles, the
//   start of the size-0.2 recipe; 63: about 650k): triangles, unit-edge share, us_per_tri.
// Run one benchmark per process for a meaningful peak: --benchmark_filter=BM_EuclideanHoles

#include "bench_memory.hpp"

#include "riemesh/core/domain.hpp"
#include "riemesh/core/mesh_quality.hpp"
#include "riemesh/fastmarch/fast_marching.hpp"
#include "riemesh/refine/conforming_triangulation.hpp"
#include "riemesh/refine/domain_canvas.hpp"
#include "riemesh/refine/domain_mesher.hpp"
#include "riemesh/refine/reference_mesher.hpp"

#include <benchmark/benchmark.h>
#include <malloc.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <numbers>
#include <random>
#include <string>

namespace {

using namespace riemesh;

using riemesh::bench::peakMB;

core::Domain letter() { return core::readPoly(std::string(RIEMESH_SOURCE_DIR) + "/samples/letter_a.poly"); }

double minAngle(const core::TriMesh& m) { return core::measureQuality(m, nullptr).minAngleDeg.min; }

void BM_EuclideanHoles(benchmark::State& state) {
    const core::Domain dom = letter();
    refine::DomainMeshOptions o;
    o.minAngleDeg = 28;
    o.targetEdge = double(state.range(0)) * 1e-3;  // physical units
    refine::DomainMeshResult r;
    for (auto _ : state) {
        r = refine::meshDomain(dom, nullptr, o);
        benchmark::DoNotOptimize(r.mesh.triangles.data());
    }
    state.counters["tri"] = double(r.mesh.triangles.size());
    state.counters["min_angle"] = minAngle(r.mesh);
    state.counters["rounds"] = r.refinement.rounds;
    state.counters["canvas_nodes"] = double(r.canvas.size());
    state.counters["s_canvas"] = r.seconds.canvas;
    state.counters["s_refine"] = r.seconds.refine;
    state.counters["peak_MB"] = peakMB();
    // CGAL's Delaunay_mesher_2 in the same run, same domain, edge bound = our longest edge.
    const auto q = core::measureQuality(r.mesh, nullptr);
    const auto ref28 = refine::cgalReferenceMesh(dom, 28, q.edgeLength.max);
    state.counters["cgal28_tri"] = double(ref28.mesh.triangles.size());
    state.counters["cgal28_s"] = ref28.seconds;
    state.counters["cgal28_min_angle"] = minAngle(refine::compactMesh(ref28.mesh));
    state.counters["ratio_to_cgal28"] = r.seconds.total / ref28.seconds;
    const auto ref20 = refine::cgalReferenceMesh(dom, 20.7, q.edgeLength.max);
    state.counters["cgal20_tri"] = double(ref20.mesh.triangles.size());
    state.counters["cgal20_s"] = ref20.seconds;
    state.counters["ratio_to_cgal20"] = r.seconds.total / ref20.seconds;
}
BENCHMARK(BM_EuclideanHoles)->Arg(28)->Unit(benchmark::kMillisecond)->Iterations(1);

/// A star-shaped fractal loop around c: radius r (1 + sum of 2^-0.6k amplitude sines with random
/// phases, k = 1 .. 9 octaves), n vertices at equal angles (star-shaped, hence simple); CCW, or
/// clockwise for a hole. Deterministic (std::mt19937's raw output, the same everywhere).
void fractalLoop(core::PolyData& d, core::Point2 c, double r, int n, double amplitude, std::uint32_t seed, bool hole) {
    std::mt19937 rng(seed);
    std::vector<std::pair<double, double>> waves;  // (frequency, phase)
    for (int k = 0; k < 9; ++k)
        for (int j = 0; j < 3; ++j)
            waves.push_back({std::exp2(k) * (1 + j) + j, 2 * std::numbers::pi * double(rng()) / 4294967296.0});
    const int base = int(d.vertices.size());
    for (int i = 0; i < n; ++i) {
        const double t = 2 * std::numbers::pi * (hole ? n - i : i) / n;
        double f = 0, norm = 0;
        for (const auto& [freq, phase] : waves) {
            const double a = std::pow(freq, -0.6);
            f += a * std::sin(freq * t + phase);
            norm += a;
        }
        const double rad = r * (1 + amplitude * f / norm * 2.5);
        d.vertices.push_back(c + rad * core::Point2(std::cos(t), std::sin(t)));
    }
    for (int i = 0; i < n; ++i) d.segments.push_back({base + i, base + (i + 1) % n, hole ? 2 : 1});
}

/// The coastline of BM_CoastlineVsCgal: the outer loop of radius 0.5 and two holes.
core::Domain coastline() {
    core::PolyData d;
    fractalLoop(d, {0, 0}, 0.5, 4096, 0.12, 7, false);
    fractalLoop(d, {-0.17, 0.02}, 0.07, 512, 0.12, 11, true);
    fractalLoop(d, {0.16, -0.05}, 0.06, 512, 0.12, 13, true);
    d.holes = {{-0.17, 0.02}, {0.16, -0.05}};
    return core::Domain(std::move(d));
}

/// Process CPU seconds so far (the machine is shared: wall time counts the neighbours too).
double cpuSeconds() { return double(std::clock()) / CLOCKS_PER_SEC; }

/// CGAL at 28 degrees with its edge bound rescaled once from our longest edge so that its
/// triangle count matches `triangles`; the second run's wall time is in `seconds`, its CPU time
/// in `cpu`.
refine::ReferenceMeshResult matchedCgal(const core::Domain& dom, double longestEdge, std::size_t triangles,
                                        double& cpu) {
    const auto first = refine::cgalReferenceMesh(dom, 28, longestEdge);
    const double f = std::sqrt(double(first.mesh.triangles.size()) / double(triangles));
    const double c0 = cpuSeconds();
    auto r = refine::cgalReferenceMesh(dom, 28, longestEdge * f);
    cpu = cpuSeconds() - c0;
    return r;
}

/// Ours then the matched CGAL on `dom` at size `size`: times, counts, rates, and (with
/// `memory`) the memory each adds, measured in forked children.
void versusCgal(benchmark::State& state, const core::Domain& dom, double size, bool memory) {
    refine::DomainMeshOptions o;
    o.minAngleDeg = 28;
    o.targetEdge = size;
    refine::DomainMeshResult r;
    double cpu = 0, cgalCpu = 0;
    for (auto _ : state) {
        const double c0 = cpuSeconds();
        r = refine::meshDomain(dom, nullptr, o);
        cpu = cpuSeconds() - c0;
        benchmark::DoNotOptimize(r.mesh.triangles.data());
    }
    const double tri = double(r.mesh.triangles.size());
    const auto q = core::measureQuality(r.mesh, nullptr);
    const auto ref = matchedCgal(dom, q.edgeLength.max, r.mesh.triangles.size(), cgalCpu);
    const double cgalTri = double(ref.mesh.triangles.size());
    state.counters["vertices_in"] = double(dom.vertices().size());
    state.counters["tri"] = tri;
    state.counters["min_angle"] = q.minAngleDeg.min;
    state.counters["s_ours"] = r.seconds.total;
    state.counters["tri_per_s"] = tri / r.seconds.total;
    state.counters["cgal_tri"] = cgalTri;
    state.counters["cgal_s"] = ref.seconds;
    state.counters["cgal_tri_per_s"] = cgalTri / ref.seconds;
    state.counters["ratio_time_per_tri"] = (r.seconds.total / tri) / (ref.seconds / cgalTri);
    state.counters["cpu_s_ours"] = cpu;
    state.counters["cpu_s_cgal"] = cgalCpu;
    state.counters["cpu_ratio_per_tri"] = (cpu / tri) / (cgalCpu / cgalTri);
    if (!memory) return;
    const double cgalEdge = q.edgeLength.max * std::sqrt(cgalTri / tri);
    malloc_trim(0);  // the children start from what this process really holds
    state.counters["MB_ours"] =
        riemesh::bench::childPeakBytes(
            state, [&] { benchmark::DoNotOptimize(refine::meshDomain(dom, nullptr, o)); }, true) /
        1048576.0;
    state.counters["MB_cgal"] =
        riemesh::bench::childPeakBytes(
            state, [&] { benchmark::DoNotOptimize(refine::cgalReferenceMesh(dom, 28, cgalEdge)); }, true) /
        1048576.0;
}

void BM_LetterVsCgal(benchmark::State& state) { versusCgal(state, letter(), 0.028, true); }
BENCHMARK(BM_LetterVsCgal)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_CoastlineVsCgal(benchmark::State& state) {
    const core::Domain dom = coastline();
    const auto [seg, shortest] = dom.shortestSegment();
    state.counters["shortest_segment"] = shortest;
    versusCgal(state, dom, double(state.range(0)) * 1e-4, true);
}
BENCHMARK(BM_CoastlineVsCgal)->Arg(40)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_LetterMillion(benchmark::State& state) {
    const core::Domain dom = letter();
    refine::DomainMeshOptions o;
    o.minAngleDeg = 28;
    o.targetEdge = 0.0088;
    refine::DomainMeshResult r;
    double mb = 0;
    for (auto _ : state) {
        mb = riemesh::bench::childPeakBytes(
                 state, [&] { benchmark::DoNotOptimize(refine::meshDomain(dom, nullptr, o)); }, false) /
             1048576.0;
        const auto t0 = std::chrono::steady_clock::now();
        const double c0 = cpuSeconds();
        r = refine::meshDomain(dom, nullptr, o);
        state.counters["cpu_s_ours"] = cpuSeconds() - c0;
        state.counters["s_ours"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    state.counters["tri"] = double(r.mesh.triangles.size());
    state.counters["min_angle"] = minAngle(r.mesh);
    state.counters["peak_MB_child"] = mb;
}
BENCHMARK(BM_LetterMillion)->Unit(benchmark::kMillisecond)->Iterations(1);

core::MetricField issueMetric(int n) {
    core::GridGeometry g;
    g.width = g.height = n;
    g.origin = core::Point2(0, 0);
    g.spacing = 1.0 / (n - 1);
    core::Grid2<core::Tensor2> t(g);
    for (int r = 0; r < n; ++r)
        for (int c = 0; c < n; ++c) {
            const core::Point2 p = g.position(r, c);
            const double h2 = 0.005 + 0.0225 * (1 + std::sin(2 * std::numbers::pi * p.x()));
            t(r, c) = core::Tensor2::fromSizes(0.05, h2, std::numbers::pi * (p.x() + p.y()) / 2);
        }
    return core::MetricField(std::move(t));
}

core::Domain unitSquare() { return core::readPoly(std::string(RIEMESH_SOURCE_DIR) + "/samples/unit_square.poly"); }

/// Unit mesh of the benchmark metric with `lloyd` Lloyd iterations, canvas of 2 nodes per
/// smallest target edge (default 3).
refine::DomainMeshOptions squareOptions(int lloyd) {
    refine::DomainMeshOptions o;
    o.targetEdge = 1;
    o.lloydIterations = lloyd;
    o.canvas.nodesPerEdge = 2;
    return o;
}

/// Times meshDomain on the unit square; returns the last result.
refine::DomainMeshResult timeSquare(benchmark::State& state, const core::MetricField& metric,
                                    const refine::DomainMeshOptions& o) {
    const core::Domain dom = unitSquare();
    refine::DomainMeshResult r;
    for (auto _ : state) {
        r = refine::meshDomain(dom, &metric, o);
        benchmark::DoNotOptimize(r.mesh.triangles.data());
    }
    return r;
}

/// Quality of a unit mesh, measured at length 1 in the metric.
core::QualityReport unitQuality(const refine::DomainMeshResult& r, const core::MetricField& metric) {
    core::QualityOptions qo;
    qo.targetLength = 1;
    return core::measureQuality(r.mesh, &metric, qo);
}

void BM_AnisotropicSquare(benchmark::State& state) {
    const core::MetricField metric = issueMetric(401);
    const refine::DomainMeshResult r = timeSquare(state, metric, squareOptions(int(state.range(0))));
    double area = 0;  // metric area, for the ideal count
    const auto& g = metric.geometry();
    for (std::size_t k = 0; k < g.size(); ++k) area += std::sqrt(metric.node(k).det());
    area *= 1.0 / double(g.size());
    const auto q = unitQuality(r, metric);
    state.counters["tri"] = double(r.mesh.triangles.size());
    state.counters["ideal_tri"] = area / (std::sqrt(3.0) / 4);
    state.counters["unit_edges_%"] = 100 * q.shareEdgesNearTarget;
    state.counters["q_min"] = q.q.min;
    state.counters["q_mean"] = q.q.mean;
    state.counters["rho_max"] = q.radiusEdge.max;
    state.counters["s_refine"] = r.seconds.refine;
    state.counters["s_lloyd"] = r.seconds.lloyd + r.seconds.rerefine;
    state.counters["peak_MB"] = peakMB();
}
BENCHMARK(BM_AnisotropicSquare)->Arg(0)->Arg(6)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_LloydSquare(benchmark::State& state) {
    const core::MetricField metric = issueMetric(201);
    refine::DomainMeshOptions o;
    o.targetEdge = 1;
    o.lloydIterations = 10;
    o.lloydFineIterations = int(state.range(0));
    const refine::DomainMeshResult r = timeSquare(state, metric, o);
    const auto q = unitQuality(r, metric);
    state.counters["tri"] = double(r.mesh.triangles.size());
    state.counters["unit_edges_%"] = 100 * q.shareEdgesNearTarget;
    state.counters["q_mean"] = q.q.mean;
    state.counters["s_refine"] = r.seconds.refine;
    state.counters["s_lloyd"] = r.seconds.lloyd;
    state.counters["remarched"] = double(r.lloyd.remarchedNodes + r.lloydCoarse.remarchedNodes);
}
BENCHMARK(BM_LloydSquare)->Arg(2)->Arg(10)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_LloydMarch(benchmark::State& state) {
    const core::Domain dom = unitSquare();
    const core::MetricField metric = issueMetric(201);
    refine::CanvasOptions co;
    co.targetEdge = 1;
    const refine::DomainCanvas cv = refine::makeDomainCanvas(dom, &metric, co);
    fastmarch::FastMarchOptions fo;
    fo.heap = state.range(0) ? fastmarch::HeapKind::Radix : fastmarch::HeapKind::Lazy;
    fastmarch::FastMarcher fm(cv.metric, fo, &cv.mask);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.01, 0.99);
    std::vector<core::Point2> pts;
    for (int i = 0; i < 1541; ++i) pts.emplace_back(u(rng), u(rng));
    for (auto _ : state) {
        fm.init();
        for (const core::Point2& p : pts) fm.addSource(fastmarch::Source{p});
        fm.run();
        benchmark::DoNotOptimize(fm.distance().data().data());
    }
    state.counters["nodes"] = double(cv.geometry().size());
    state.counters["s_per_node"] = benchmark::Counter(
        double(cv.geometry().size()), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_LloydMarch)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_AnisotropicRefinement(benchmark::State& state) {
    const core::Domain dom = unitSquare();
    const core::MetricField metric = issueMetric(801);
    refine::DomainMeshOptions o;
    o.targetEdge = double(state.range(0)) / 1000;
    refine::DomainMeshResult r;
    for (auto _ : state) {
        r = refine::meshDomain(dom, &metric, o);
        benchmark::DoNotOptimize(r.mesh.triangles.data());
    }
    core::QualityOptions qo;
    qo.targetLength = o.targetEdge;
    const auto q = core::measureQuality(r.mesh, &metric, qo);
    state.counters["tri"] = double(r.mesh.triangles.size());
    state.counters["ideal_tri"] = r.idealTriangles;
    state.counters["unit_edges_%"] = 100 * q.shareEdgesNearTarget;
    state.counters["q_mean"] = q.q.mean;
    state.counters["us_per_tri"] = 1e6 * r.seconds.refine / double(r.mesh.triangles.size());
    state.counters["valid"] = core::checkMesh(r.mesh).ok();
    state.counters["peak_MB"] = peakMB();
}
BENCHMARK(BM_AnisotropicRefinement)->Arg(200)->Arg(63)->Unit(benchmark::kMillisecond)->Iterations(1);

/// The optimisation recipes of BM_AnisotropicSquareOptimized, as `riemesh domain` runs them:
/// 0 = --flips --odt 5; 1 = --remesh 1 --flips --odt 10 --angles 35,110 (refine::unitMeshRecipe).
refine::MeshOptimizationOptions recipeSteps(int recipe) {
    if (recipe == 1) return refine::unitMeshRecipe(1.0).steps;
    refine::MeshOptimizationOptions o;
    o.flips = true;
    o.smoothingSweeps = 5;
    return o;
}

/// The whole pipeline, timed: meshDomain with `lloyd` Lloyd iterations and a recipe's steps
/// (input vertices fixed, the refinement bound re-imposed, as the command line).
void BM_AnisotropicSquareOptimized(benchmark::State& state) {
    const core::Domain dom = unitSquare();
    const core::MetricField metric = issueMetric(401);
    refine::DomainMeshOptions o = squareOptions(int(state.range(0)));
    o.steps = recipeSteps(int(state.range(1)));
    refine::DomainMeshResult r;
    for (auto _ : state) {
        r = refine::meshDomain(dom, &metric, o);
        benchmark::DoNotOptimize(r.mesh.triangles.data());
    }
    const core::QualityReport& q0 = r.optimization->before;  // measured at targetEdge = 1
    const core::QualityReport& q = r.repair ? r.repair->after : r.optimization->after;
    state.counters["tri"] = double(r.mesh.triangles.size());
    state.counters["unit_edges_%_before"] = 100 * q0.shareEdgesNearTarget;
    state.counters["unit_edges_%"] = 100 * q.shareEdgesNearTarget;
    state.counters["q_min_before"] = q0.q.min;
    state.counters["q_min"] = q.q.min;
    state.counters["q_mean_before"] = q0.q.mean;
    state.counters["q_mean"] = q.q.mean;
    state.counters["above_bound"] = double(r.trianglesAboveAtEnd);
    state.counters["valid"] = core::checkMesh(r.mesh).ok();
    state.counters["peak_MB"] = peakMB();
    for (const refine::OptimizationStepRecord& step : r.optimization->steps)  // processor time of each step
        state.counters[std::string("cpu_s_") + refine::toString(step.step)] = step.cpuSeconds;
}
BENCHMARK(BM_AnisotropicSquareOptimized)
    ->Args({6, 0})
    ->Args({0, 1})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace

/// The benchmark PSLG: the square [0, 10]^2, with (features) one crack and one free point per
/// cell of a 32 x 32 grid (1,024 segments, 1,000 free points: the last 24 cells have none).
core::Domain pslgSquare(bool features) {
    core::PolyData d;
    d.vertices = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
    d.segments = {{0, 1, 1}, {1, 2, 1}, {2, 3, 1}, {3, 0, 1}};
    if (features) {
        const int n = 32;
        const double cell = 10.0 / n;
        unsigned seed = 12345;
        auto uniform = [&seed] {  // a fixed LCG: the same domain on every run
            seed = seed * 1103515245u + 12345u;
            return double((seed >> 8) & 0xffffff) / double(0x1000000);
        };
        std::vector<core::Point2> free;
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                const core::Point2 c((j + 0.5) * cell, (i + 0.5) * cell);
                const double a = std::numbers::pi * uniform();
                const core::Point2 u(std::cos(a), std::sin(a));
                const int base = int(d.vertices.size());
                d.vertices.push_back(c - 0.045 * u);
                d.vertices.push_back(c + 0.045 * u);
                d.segments.push_back({base, base + 1, 2});
                if (int(free.size()) < 1000) free.push_back(c + 0.1 * core::Point2(-u.y(), u.x()));
            }
        d.vertices.insert(d.vertices.end(), free.begin(), free.end());
    }
    return core::Domain(std::move(d));
}

void BM_PslgSquare(benchmark::State& state) {
    const core::Domain dom = pslgSquare(state.range(0) != 0);
    refine::DomainMeshOptions o;
    o.minAngleDeg = 28;
    o.targetEdge = 0.045;
    refine::DomainMeshResult r;
    for (auto _ : state) {
        r = refine::meshDomain(dom, nullptr, o);
        benchmark::DoNotOptimize(r.mesh.triangles.data());
    }
    state.counters["tri"] = double(r.mesh.triangles.size());
    state.counters["segments"] = double(dom.segments().size());
    state.counters["free_points"] = double(dom.freeVertices().size());
    state.counters["min_angle"] = minAngle(r.mesh);
    state.counters["s_mesher"] = r.seconds.total;
    state.counters["s_per_ktri"] = r.seconds.total / (double(r.mesh.triangles.size()) * 1e-3);
    state.counters["peak_MB"] = peakMB();
}
BENCHMARK(BM_PslgSquare)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

BENCHMARK_MAIN();
