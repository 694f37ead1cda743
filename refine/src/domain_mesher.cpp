#include "riemesh/refine/domain_mesher.hpp"

#include "riemesh/core/error.hpp"
#include "riemesh/refine/conforming_triangulation.hpp"

#include "domain_incremental.hpp"
#include "domain_steps.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

namespace riemesh::refine {

using core::InputError;

namespace {

using Clock = std::chrono::steady_clock;

/// Canvas nodes per target edge where the canvas only steers a refinement (automatic spacing).
/// The BAMG square at size 0.2 refines to 65.3k-65.5k triangles with 92.6 % unit edges at 0.75,
/// 1 and 1.5 alike; the refinement's CPU time falls with the node count (9.8 s at 1.5, 5.5 s at 1).
constexpr double kSteeringNodesPerEdge = 1.0;
/// The same for the size calibration and the refinement after Lloyd, which decide the final
/// point count: 1.5 (the rotating-metric unit mesh loses 0.2 % of its unit edges at 1).
constexpr double kLloydSteeringNodesPerEdge = 1.5;

/// Lloyd's canvas when the incremental refinement seeds it (the metric turns slowly): 2.5 nodes
/// per target edge (BAMG square: 99.5 % unit edges after Lloyd at 2.5 and at 3, 99.3-99.4 % at 2).
constexpr double kLloydNodesPerEdgeIncremental = 2.5;
/// The incremental refinement seeds Lloyd when the metric's axes turn by at most this over one
/// target edge (radians; the BAMG square 6.4 degrees, the rotating-metric test 12.7 degrees, where
/// the incremental seed ends at 92.5 % unit edges after Lloyd against 95.5 % from the canvas's).
constexpr double kMaxSeedTurnPerEdge = 9.0 * 3.14159265358979323846 / 180;
/// Nodes whose metric axes differ by less than this ratio (sqrt of the eigenvalue ratio) have no
/// direction to turn: they are left out of the turn.
constexpr double kMinTurnAnisotropy = 2.0;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

RefinementOptions refinementOptions(const DomainMeshOptions& o) {
    if (o.minAngleDeg < 0 || !std::isfinite(o.minAngleDeg))
        throw InputError("min angle must be in (0, " + std::to_string(int(kMaxMinAngleDeg)) + "] degrees");
    if (o.minAngleDeg > kMaxMinAngleDeg)
        throw InputError("a min angle of " + std::to_string(o.minAngleDeg) + " degrees cannot be reached: Delaunay " +
                         "refinement terminates only up to about " + std::to_string(int(kMaxMinAngleDeg)) +
                         " degrees (guaranteed up to 20.7)");
    if (o.targetEdge < 0 || !std::isfinite(o.targetEdge) || (o.targetEdge == 0 && std::signbit(o.targetEdge)))
        throw InputError("size must be positive, got " + std::to_string(o.targetEdge));
    if (!(o.sizeFactor > 0)) throw InputError("size factor must be positive");
    RefinementOptions r;
    r.maxRadiusEdge = o.minAngleDeg > 0 ? radiusEdgeForMinAngle(o.minAngleDeg) : o.maxRadiusEdge;
    r.maxCircumradius =
        o.targetEdge > 0 ? o.sizeFactor * o.targetEdge / std::sqrt(3.0) : std::numeric_limits<double>::infinity();
    r.maxPoints = o.maxPoints;
    r.boundary = o.boundary;
    return r;
}

/// Runs a refiner round by round with progress; throws when the point budget stops it.
RefinementStop runRefiner(DelaunayRefiner& r, const DomainMeshOptions& o, const std::string& stage,
                          Clock::time_point t0) {
    r.init();
    while (r.step())
        if (o.progress) o.progress({stage, r.stats().rounds, r.points().size(), r.mesh().triangles.size(), since(t0)});
    if (r.stopReason() == RefinementStop::PointBudget)
        throw InputError(stage + " reached the point budget of " + std::to_string(o.maxPoints) +
                         " points before the bounds held (with a varying metric the budget is at most 20 times "
                         "the ideal count of the size: a metric that turns faster than the size resolves); "
                         "relax --size / --min-angle, refine the canvas or raise the budget");
    return r.stopReason();
}

/// Throws unless the triangles tile the domain (their area equals the domain's to 1e-9): a
/// metric that turns faster than the canvas and the size resolve can make samples coincide,
/// and the triangulation of such a sample no longer covers the domain.
void requireCoverage(const core::Domain& domain, const core::TriMesh& mesh) {
    double area = 0;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) area += 0.5 * mesh.doubleArea(t);
    const double want = domain.area();
    if (!(std::abs(area - want) <= 1e-9 * want))
        throw InputError("the mesh does not cover the domain (area " + std::to_string(area) + " of " +
                         std::to_string(want) + "): the metric varies faster than the canvas and the size " +
                         "resolve; use a finer --canvas-spacing or a smaller --size");
}

/// With a varying metric and a size, the point budget of a refinement: at most 20 times the
/// ideal count T* (a metric that turns faster than the size resolves otherwise refines on
/// without end), and never above the user's budget.
DomainMeshOptions withRunawayBudget(DomainMeshOptions o, double idealTriangles, bool constantMetric) {
    if (constantMetric || !(idealTriangles > 0)) return o;
    const double cap = std::max(2000.0, 20 * idealTriangles);
    if (cap < double(o.maxPoints)) o.maxPoints = std::size_t(cap);
    return o;
}

/// Riemannian area of the domain on the canvas: sum over inside nodes of sqrt(det M) h^2.
double metricArea(const DomainCanvas& cv) {
    const double h = cv.geometry().spacing;
    double a = 0;
    for (std::size_t k = 0; k < cv.inside.size(); ++k)
        if (cv.inside[k]) a += std::sqrt(std::max(cv.metric.node(k).det(), 0.0));
    return a * h * h;
}

/// The largest turn of the metric's axes over one target edge L (radians): at canvas nodes
/// inside the domain whose right and upper neighbours are anisotropic too (kMinTurnAnisotropy),
/// the turn rate (the norm of the angles to those two neighbours between the cheap directions,
/// per spacing) times the physical length of a unit edge along the cheap direction
/// (L / sqrt(l1)). 0 for a constant metric.
double maxTurnPerEdge(const DomainCanvas& cv, double targetEdge) {
    if (cv.constantMetric) return 0;
    const core::GridGeometry& g = cv.geometry();
    std::vector<core::TensorEigen> e(g.size());
    for (std::size_t k = 0; k < g.size(); ++k)
        if (cv.inside[k]) e[k] = cv.metric.node(k).eigen();
    auto anisotropic = [&](std::size_t k) {
        return cv.inside[k] && e[k].l2 >= kMinTurnAnisotropy * kMinTurnAnisotropy * e[k].l1;
    };
    auto turn = [&](std::size_t k, std::size_t j) {  // radians between the cheap directions
        return std::acos(std::min(1.0, std::abs(e[k].e1.dot(e[j].e1))));
    };
    double worst = 0;
    for (int r = 0; r + 1 < g.height; ++r)
        for (int c = 0; c + 1 < g.width; ++c) {
            const std::size_t k = g.index(r, c), right = g.index(r, c + 1), up = g.index(r + 1, c);
            if (!anisotropic(k) || !anisotropic(right) || !anisotropic(up)) continue;
            const double rate = std::hypot(turn(k, right), turn(k, up)) / g.spacing;  // radians per length
            worst = std::max(worst, rate * targetEdge / std::sqrt(std::min({e[k].l1, e[right].l1, e[up].l1})));
        }
    return worst;
}

/// Per-face bounds: each region's max area, and U* from the --region-size of its attribute.
void faceBounds(const core::Domain& domain, const DomainMeshOptions& o, RefinementOptions& r) {
    const std::size_t nf = domain.faces().size();
    r.faceMaxArea.assign(nf, 0.0);
    r.faceMaxCircumradius.assign(nf, 0.0);
    for (std::size_t f = 0; f < nf; ++f) r.faceMaxArea[f] = std::max(domain.faceMaxArea(int(f)), 0.0);
    for (const auto& [attribute, size] : o.regionSizes) {
        if (!(size > 0) || !std::isfinite(size))
            throw InputError("region size for attribute " + std::to_string(attribute) + " must be positive, got " +
                             std::to_string(size));
        bool found = false;
        for (std::size_t f = 0; f < nf; ++f) {
            if (domain.faces()[f].region < 0 || domain.faceAttribute(int(f)) != attribute) continue;
            r.faceMaxCircumradius[f] = o.sizeFactor * size / std::sqrt(3.0);
            found = true;
        }
        if (!found)
            throw InputError("region size for attribute " + std::to_string(attribute) +
                             ": no region of the domain has this attribute");
    }
}

}  // namespace

DomainMeshResult meshDomain(const core::Domain& domain, const core::MetricField* metric,
                            const DomainMeshOptions& options) {
    const auto t0 = Clock::now();
    RefinementOptions ro = refinementOptions(options);
    faceBounds(domain, options, ro);
    if (options.lloydIterations < 0) throw InputError("Lloyd iterations must be >= 0");
    if (options.lloydFineIterations < 0) throw InputError("Lloyd fine iterations must be >= 0");
    requireWithinBudget(estimateMeshSize(domain, metric, options), options);
    DomainMeshResult res;
    res.maxRadiusEdge = ro.maxRadiusEdge;
    res.maxCircumradius = ro.maxCircumradius;
    if (incrementalApplies(metric, options)) {  // Euclidean or constant metric: one CDT, no canvas
        meshDomainIncrementally(domain, metric, options, ro, res);
        if (options.steps.any()) {
            optimizeDomainMesh(domain, metric, options, res);
            labelTriangles(domain, res.mesh);
        }
        res.seconds.total = since(t0);
        return res;
    }
    CanvasOptions co = options.canvas;
    if (co.targetEdge <= 0) co.targetEdge = options.targetEdge;
    // A canvas that only steers a refinement (staleness, sizes; the triangulation is exact) needs
    // about one node per target edge: the refinement without Lloyd, the size calibration and the
    // refinement after Lloyd use it.
    // Lloyd's energy and centres, and the canvas refinement that seeds Lloyd where the metric
    // turns fast (its start decides where Lloyd ends there), get the requested resolution
    // (CanvasOptions::nodesPerEdge), a second canvas built only when Lloyd runs; where the
    // metric turns slowly the incremental refinement seeds Lloyd and its canvas has at most
    // kLloydNodesPerEdgeIncremental nodes per edge.
    CanvasOptions lloydCo = co;
    if (co.spacing <= 0)
        co.nodesPerEdge =
            std::min(co.nodesPerEdge, options.lloydIterations > 0 ? kLloydSteeringNodesPerEdge : kSteeringNodesPerEdge);
    auto t = Clock::now();
    const DomainCanvas canvas = makeDomainCanvas(domain, metric, co);
    const bool seedIncrementally = options.lloydIterations > 0 && (canvas.constantMetric || options.targetEdge > 0) &&
                                   maxTurnPerEdge(canvas, options.targetEdge) <= kMaxSeedTurnPerEdge &&
                                   BoundarySampling(domain, options.boundary, metric).apices().empty();
    if (seedIncrementally) lloydCo.nodesPerEdge = std::min(lloydCo.nodesPerEdge, kLloydNodesPerEdgeIncremental);
    std::optional<DomainCanvas> own;
    if (options.lloydIterations > 0 && lloydCo.spacing <= 0 && lloydCo.nodesPerEdge > co.nodesPerEdge)
        own = makeDomainCanvas(domain, metric, lloydCo);
    const DomainCanvas& lloydCanvas = own ? *own : canvas;
    res.canvas = canvas.geometry();
    res.seconds.canvas = since(t);

    t = Clock::now();
    if (options.targetEdge > 0)
        res.idealTriangles = metricArea(canvas) / (std::sqrt(3.0) / 4 * options.targetEdge * options.targetEdge);
    const DomainMeshOptions budgeted = withRunawayBudget(options, res.idealTriangles, canvas.constantMetric);
    ro.maxPoints = budgeted.maxPoints;
    RefinementOptions ro2 = ro;
    std::unique_ptr<DelaunayRefiner> refiner;
    std::vector<MeshPoint> start;
    std::vector<char> fixed;
    res.canvasBytes = canvas.geometry().size() * (sizeof(core::Tensor2) + 2) +
                      (own ? own->geometry().size() * (sizeof(core::Tensor2) + 2) : 0);
    if (seedIncrementally) {
        const double ideal = res.idealTriangles;
        LloydSeed seed = incrementalLloydSeed(domain, metric, budgeted, ro, res);
        res.idealTriangles = ideal;  // measured on the canvas, as the canvas path does
        ro2.maxCircumradius = res.maxCircumradius = seed.maxCircumradius;
        res.refinement.boundarySplits = seed.boundarySplits;
        res.refinement.triplePoints = seed.steinerPoints;
        start = std::move(seed.points);
        fixed = std::move(seed.fixed);
    } else {
        if (options.targetEdge > 0 && options.calibrateSize && options.lloydIterations > 0) {
            RefinementOptions seed = ro;
            seed.tensor = TriangleTensor::CornerMean;
            DelaunayRefiner first(domain, canvas, seed);
            runRefiner(first, budgeted, "refinement (size calibration)", t0);
            const double f = std::clamp(options.sizeFactor * std::sqrt(double(first.mesh().triangles.size()) /
                                                                       std::max(res.idealTriangles, 1.0)),
                                        1.1, 2.0);
            ro2.maxCircumradius = f * options.targetEdge / std::sqrt(3.0);
            res.maxCircumradius = ro2.maxCircumradius;
        }
        // A refinement that only seeds Lloyd measures in the corner-mean tensor: smoother where the
        // metric turns, a better start (the refinement after Lloyd measures at the centroid).
        if (options.lloydIterations > 0) ro2.tensor = TriangleTensor::CornerMean;
        refiner = std::make_unique<DelaunayRefiner>(domain, lloydCanvas, ro2);
        res.stop = runRefiner(*refiner, budgeted, "refinement", t0);
        res.refinement = refiner->stats();
        res.canvasBytes += refiner->memoryBytes();
        start = refiner->points();
        fixed.assign(start.size(), 0);
        for (std::size_t i = 0; i < fixed.size(); ++i)
            fixed[i] = start[i].kind != PointKind::Interior && refiner->boundary().inProtectingBall(start[i].position);
    }
    res.seconds.refine = since(t);
    const DelaunayRefiner* last = refiner.get();

    DelaunayRefiner* again = nullptr;
    std::unique_ptr<DelaunayRefiner> second;
    if (options.lloydIterations > 0) {
        t = Clock::now();
        LloydOptions lo;
        res.lloydCanvas = lloydCanvas.geometry();
        const int coarse = own ? std::max(0, options.lloydIterations - options.lloydFineIterations) : 0;
        auto iterate = [&](const DomainCanvas& cv, int iterations, int first) {
            lo.maxIterations = iterations;
            GeodesicLloyd lloyd(domain, cv, start, lo, fixed);
            lloyd.init();
            while (lloyd.step())
                if (options.progress)
                    options.progress(
                        {"lloyd", first + int(lloyd.energy().size()) - 1, lloyd.points().size(), 0, since(t0)});
            start = lloyd.points();
            return lloyd.result();
        };
        // The coarse stage does not backtrack: a full step that finds no descent hands over to the
        // fine canvas, whose finer distances may still descend (halving on the coarse canvas
        // mostly ends in no descent anyway, at four marches).
        lo.maxBacktracks = 0;
        if (coarse > 0) res.lloydCoarse = iterate(canvas, coarse, 0);
        lo.maxBacktracks = LloydOptions{}.maxBacktracks;
        const int done = coarse > 0 ? res.lloydCoarse.iterations : 0;
        res.lloyd = iterate(lloydCanvas, options.lloydIterations - done, done);
        res.seconds.lloyd = since(t);

        t = Clock::now();
        ro2.tensor = ro.tensor;
        second = std::make_unique<DelaunayRefiner>(domain, canvas, ro2, res.lloyd.points);
        again = second.get();
        res.stop = runRefiner(*again, budgeted, "refinement after Lloyd", t0);
        res.rerefinement = again->stats();
        res.seconds.rerefine = since(t);
        last = again;
    }
    res.mesh = compactMesh(last->mesh());
    requireCoverage(domain, res.mesh);
    res.nearSmallAngle.resize(res.mesh.triangles.size());
    for (std::size_t k = 0; k < res.mesh.triangles.size(); ++k)
        res.nearSmallAngle[k] = last->nearSmallAngle(res.mesh, k);
    if (options.steps.any()) {
        optimizeDomainMesh(domain, metric, options, res);
        labelTriangles(domain, res.mesh);  // the steps rebuild the triangles: regional attributes again
    }
    res.seconds.total = since(t0);
    return res;
}

}  // namespace riemesh::refine
