#pragma once
/// \file domain_mesher.hpp
/// The planar domain meshing pipeline: a `.poly` domain and an optional metric in,
/// an exactly conforming quality mesh out.
///
/// Without Lloyd (whatever the metric: none, constant or varying), steps 1 and 2 are the
/// incremental refinement of incremental_refinement.hpp instead: one constrained Delaunay
/// triangulation kept across the run, the metric looked up once per inserted point, no canvas
/// (DomainMeshResult::canvas stays empty, refinement.rounds is 0), nearSmallAngle = the
/// triangles with a corner at a small-angle apex. The canvas steps below serve Lloyd.
/// 1. Canvas (domain_canvas.hpp): a grid over the domain with the metric sampled on it.
/// 2. Ruppert-style refinement on the canvas (delaunay_refinement.hpp) to the radius-edge bound
///    rho* (or min angle) and the size bound.
/// 3. Optional geodesic Lloyd (geodesic_lloyd.hpp): corners and the protecting points of
///    small angles stay, boundary points slide along their segment. Coarse to fine: the
///    iterations before the last lloydFineIterations run on the steering canvas, the rest on
///    Lloyd's own. Lloyd's seed: where the metric's axes turn by at most 9 degrees over one
///    target edge and the domain has no small angle, the incremental refinement (no canvas,
///    the size calibrated to T* within 2 %) and a Lloyd canvas of at most 2.5 nodes per edge;
///    otherwise the refinement of step 2 on Lloyd's canvas, measuring triangles in the mean of
///    their corner tensors (smoother where the metric turns fast: a better start, 95.6% against
///    90.5% unit edges after Lloyd in the rotating-metric test).
/// 4. After Lloyd, refinement runs again from the moved points, measuring at the centroid, so
///    the bounds of step 2 hold for the output too in the metric of core::measureQuality
///    (Lloyd may stretch a few triangles; usually few points are added).
/// 5. The output: the conforming constrained Delaunay triangulation of the final points
///    (conforming_triangulation.hpp), unreferenced points removed.
/// 6. Optional optimisation steps (DomainMeshOptions::steps, mesh_optimization.hpp) in the
///    domain's metric, the domain's input vertices and the protection of small angles fixed,
///    then the refinement's radius-edge bound re-imposed (see DomainMeshOptions::steps).
///    unitMeshRecipe() gives the best measured anisotropic unit-mesh recipe.
///
/// Size: `targetEdge` L is the wanted edge length in metric units (1 for a unit mesh). The
/// refinement's circumradius bound is U* = sizeFactor x L / sqrt(3) (the circumradius of an
/// equilateral triangle of side L, times a slack: Ruppert splits any triangle above U*, which
/// leaves edges mostly below L). With Lloyd and calibrateSize the slack is corrected once from the
/// triangle count against the ideal count T* = metric area / (sqrt(3)/4 L^2), which centres
/// the edge lengths after Lloyd on about L.
///
/// Errors (core::InputError, nothing returned): a bad domain or metric, a metric that does not
/// cover the domain, a size <= 0, a min angle above 34 degrees (refinement would not
/// terminate), a size whose estimated point count (estimateMeshSize) exceeds the point budget
/// (refused before any work), and a run that reaches the point budget ("... point budget of N points ...").

#include "riemesh/core/domain.hpp"
#include "riemesh/core/metric_field.hpp"
#include "riemesh/core/trimesh.hpp"
#include "riemesh/refine/delaunay_refinement.hpp"
#include "riemesh/refine/domain_canvas.hpp"
#include "riemesh/refine/geodesic_lloyd.hpp"
#include "riemesh/refine/mesh_optimization.hpp"

#include <cstddef>
#include <functional>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace riemesh::refine {

/// One progress report of meshDomain (after each refinement round and Lloyd iteration).
struct DomainMeshProgress {
    std::string stage;          ///< "refinement", "lloyd", "refinement after Lloyd", ...
    int round = 0;              ///< round or iteration of the stage (from 1)
    std::size_t points = 0;     ///< points of the sample
    std::size_t triangles = 0;  ///< triangles of the current triangulation (0 for Lloyd)
    double seconds = 0;         ///< wall-clock seconds since meshDomain started
};

struct DomainMeshOptions {
    /// Minimum angle in degrees (> 0 overrides maxRadiusEdge by rho* = 1 / (2 sin theta)); <= 34.
    double minAngleDeg = 0;
    /// rho*: circumradius / shortest edge bound, metric (used when minAngleDeg is 0).
    double maxRadiusEdge = std::numbers::sqrt2;
    /// Target edge length L in metric units; 0 = no size bound (quality only).
    double targetEdge = 0;
    /// U* = sizeFactor x L / sqrt(3) (see the file comment); unitless, > 0.
    double sizeFactor = 1.4;
    /// With a size and Lloyd (which equalises edges, so the point count sets their length):
    /// after a first refinement, rescale sizeFactor once by sqrt(T / T*) (T the
    /// triangle count, T* = metric area / (sqrt(3)/4 L^2) the count of an ideal unit mesh),
    /// clamped to [1.1, 2], and refine again, so the density matches L whatever the metric.
    bool calibrateSize = true;
    /// Target edge length per regional attribute: (attribute, L in metric units). The faces of
    /// the regions with that attribute get U* = sizeFactor x L / sqrt(3) when it is below the
    /// global one. A region's max area (its .poly record) bounds its triangles' physical area.
    std::vector<std::pair<double, double>> regionSizes;
    int lloydIterations = 0;  ///< geodesic Lloyd iterations after refinement (0 = none)
    /// Coarse-to-fine Lloyd (automatic spacing): the last lloydFineIterations iterations run on
    /// Lloyd's canvas, the ones before on the steering canvas (1.5 nodes per target edge, 3 to 4
    /// times fewer nodes), which hands over early when a full step finds no descent there
    /// (iterations, >= 0; lloydIterations or more = all fine).
    int lloydFineIterations = 2;
    /// Point budget (points): meshDomain refuses at once when the estimate of the size
    /// (estimateMeshSize) exceeds it, and each refinement stops with an error when it reaches it.
    std::size_t maxPoints = 20'000'000;
    /// Canvas resolution: the refinement without Lloyd uses at most 1 node per target edge, the
    /// size calibration and the refinement after Lloyd 1.5; Lloyd and the refinement seeding it use nodesPerEdge (automatic spacing); an
    /// explicit spacing serves all.
    CanvasOptions canvas;
    BoundarySamplingOptions boundary;  ///< small-angle protection
    /// Called after each refinement round and Lloyd iteration (the library prints nothing).
    std::function<void(const DomainMeshProgress&)> progress;
    /// Optimisation steps on the output (none by default, as `riemesh domain` without step
    /// options), in the domain's metric. The domain's input vertices and the boundary vertices
    /// of the triangles next to small input angles stay fixed (they replace any
    /// steps.topology.fixedVertices); the quality figures are measured at targetEdge (1 without
    /// a size) unless steps.qualityTargetLength is set. The steps optimise means, so a few
    /// triangles may end above the refinement's radius-edge bound rho*: those are then repaired
    /// by angle repair at the bound's angle (min asin(1 / (2 rho*)), at most 59 degrees, max 180)
    /// and what remains is counted (DomainMeshResult::trianglesAboveAtEnd).
    MeshOptimizationOptions steps;
};

/// The anisotropic unit-mesh recipe: size targetEdge (metric units), then remeshing to
/// targetEdge, flips, 10 ODT sweeps and angle repair to [35, 110] degrees (the best of the
/// measured recipes on the BAMG square: 99.96 % unit edges, mean q 0.964). Other fields default.
DomainMeshOptions unitMeshRecipe(double targetEdge = 1.0);

/// Wall-clock seconds of each stage.
struct DomainMeshTimings {
    double canvas = 0, refine = 0, lloyd = 0, rerefine = 0, steps = 0, total = 0;  ///< steps: optimisation and repair
};

struct DomainMeshResult {
    core::TriMesh mesh;  ///< conforming, CCW, inside the domain
    /// Per triangle: next to a small input angle (exempt from the bounds). Decided once, on the
    /// mesher's own mesh; after optimisation steps, a triangle is flagged when it touches a
    /// protected vertex (a boundary vertex of a triangle flagged then), followed by index.
    std::vector<char> nearSmallAngle;
    RefinementStop stop = RefinementStop::NotStarted;  ///< of the last refinement
    RefinementStats refinement;                        ///< first refinement
    RefinementStats rerefinement;                      ///< refinement after Lloyd (zero without Lloyd)
    LloydResult lloyd;                                 ///< Lloyd history on Lloyd's canvas (empty without Lloyd)
    LloydResult lloydCoarse;    ///< the coarse iterations before it, on the steering canvas (empty when none ran)
    core::GridGeometry canvas;  ///< the canvas grid of the last refinement (and of the size calibration)
    core::GridGeometry
        lloydCanvas;              ///< the canvas grid of Lloyd and of the refinement seeding it (empty without Lloyd)
    double maxRadiusEdge = 0;     ///< the rho* used
    double maxCircumradius = 0;   ///< the U* used (+inf without size)
    double idealTriangles = 0;    ///< T* (0 without size)
    std::size_t canvasBytes = 0;  ///< canvas and marcher memory, bytes
    DomainMeshTimings seconds;
    /// With steps: their figures; optimization->vertexMap maps the mesher's mesh to the mesh after the steps.
    std::optional<MeshOptimizationResult> optimization;
    /// When the steps left triangles above rho*: the angle repair at repairAngles (its vertexMap
    /// maps the mesh after the steps to the output).
    std::optional<MeshOptimizationResult> repair;
    AngleRange repairAngles{0, 180};  ///< the repair's bounds, degrees (see DomainMeshOptions::steps)
    /// With steps: unflagged triangles above rho* in the metric after the steps.
    std::size_t trianglesAboveAfterSteps = 0;
    std::size_t trianglesAboveAtEnd = 0;  ///< ... in the output (after the repair)
};

/// The size of the mesh that options ask for, estimated before any work.
struct MeshSizeEstimate {
    double metricArea = 0;  ///< the domain's area in the metric (integral of sqrt(det M)), metric units^2
    double triangles = 0;   ///< sum over faces of max(metric area / (sqrt(3)/4 L^2), area / max area)
    double points = 0;      ///< triangles / 2 (Euler's relation for a large planar triangulation)
};

/// Estimates the output size from the domain's area in the metric (sampled on at most about
/// 256 x 256 nodes), the target edge L (a region's own size where smaller) and the regions' max
/// areas; zero triangles when neither a size nor a max area bounds them (quality only).
MeshSizeEstimate estimateMeshSize(const core::Domain& domain, const core::MetricField* metric,
                                  const DomainMeshOptions& options);

/// Throws InputError naming the estimate and the budget when e.points exceeds options.maxPoints.
void requireWithinBudget(const MeshSizeEstimate& e, const DomainMeshOptions& options);

/// Runs the pipeline. `metric` nullptr = Euclidean.
DomainMeshResult meshDomain(const core::Domain& domain, const core::MetricField* metric,
                            const DomainMeshOptions& options = {});

}  // namespace riemesh::refine
