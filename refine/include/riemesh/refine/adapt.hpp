#pragma once
/// \file adapt.hpp
/// One step of metric-based mesh adaptation: the Lp-optimal metric of a field at the vertices
/// of a mesh (core/metric_ops.hpp), optionally intersected with other metrics and graded, then
/// the domain mesher on the mesh's boundary with that metric and the unit-mesh recipe
/// (unitMeshRecipe), and the figures that say how well the result follows the metric.

#include "riemesh/core/domain.hpp"
#include "riemesh/core/mesh_metric.hpp"
#include "riemesh/core/metric_ops.hpp"
#include "riemesh/refine/domain_mesher.hpp"

#include <optional>
#include <string_view>
#include <vector>

namespace riemesh::refine {

/// `domain` with every segment split into pieces of equal metric length, about `length` (metric
/// units, > 0; at least one piece), in `metric` (which must cover the domain); new vertices take
/// the segment's marker. As BAMG discretises the boundary in the new metric before meshing the
/// inside: the boundary vertices of the adapted mesh are then where the metric wants them.
core::Domain splitSegments(const core::Domain& domain, const core::MetricField& metric, double length = 1);

/// The canvas spacing of an adaptation step's mesher (physical units): the minimum over the
/// vertices of half the larger of the vertex's finest metric size (1/sqrt(l2)) and its shortest
/// edge, clamped to [1/2048, 1/256] of the longer side of the mesh's bounding box. The
/// interpolant varies no faster than the mesh (finer nodes only sample its linear pieces), and a
/// unit mesh of the metric sees nothing below its sizes. From a uniform 317 x 317 mesh it gives
/// 633 x 633 nodes where MeshMetric::canvasFor gives 2049 x 2049, with the same quality figures.
double meshCanvasSpacing(const core::MeshMetric& metric);

/// The mesher of an adaptation step: unitMeshRecipe() with small-angle protecting balls of at
/// most one unit (boundary.maxBallRadius = 1). The boundary of the domain then has long
/// straight segments, and the adapted metric at a corner is often anisotropic enough to make its
/// right angle small in the metric: a ball of 0.3 segment lengths there would leave the
/// triangles around it unrefined (all of them, at 30,000 vertices on the unit square).
DomainMeshOptions adaptMeshRecipe();

/// How an adaptation step builds the new mesh.
enum class AdaptMethod {
    Mesher,  ///< meshDomain on the input's boundary (re-discretised in the metric), then the steps
    Remesh,  ///< the optimisation steps of `mesher.steps` on the input mesh itself (MMG's way: local operations)
};
/// "mesher" or "remesh".
const char* toString(AdaptMethod method);
/// Parses "mesher" or "remesh"; throws InputError listing both otherwise.
AdaptMethod parseAdaptMethod(std::string_view name);

struct AdaptOptions {
    /// p, target vertices N or target error, size bounds (physical units). An infinite hmax becomes the longer
    /// side of the mesh's bounding box / 4, and the anisotropy is capped at maxAnisotropy: a flat
    /// field would otherwise ask for sizes and ratios the mesher cannot reach in reasonable time.
    core::LpMetricOptions metric;
    double maxAnisotropy = 100;  ///< largest ratio of the sizes at a vertex (>= 1; also metric.maxAnisotropy)
    double gradation = 0;        ///< beta > 1 of the size gradation; 0 = none
    /// With a vertex target (metric.error == 0): rescale the Lp metric until the metric after
    /// intersection and gradation (both make it finer) predicts metric.vertices vertices, within
    /// 0.5 % (at most maxNormalisationRounds rounds); false = normalise before them only.
    bool normaliseResult = true;
    int maxNormalisationRounds = 8;  ///< rounds of that rescaling (>= 1)
    double boundaryTolerance = 0;    ///< boundaryDomain's tolerance, physical units (0 = straight runs only)
    /// Spacing of the grid the metric is sampled on, physical units (0 = meshCanvasSpacing for the
    /// Mesher, MeshMetric::canvasFor for Remesh)
    double canvasSpacing = 0;
    DomainMeshOptions mesher = adaptMeshRecipe();  ///< the mesher and its optimisation steps
    /// Mesher (the default) or Remesh: no canvas refinement, so much faster on large meshes
    /// (the steps alone; the input's boundary vertices slide along it and collapse away).
    AdaptMethod method = AdaptMethod::Mesher;
    /// Remesh: the coarse remeshing lengths, in units of the steps' remeshing length
    /// (MeshOptimizationOptions::coarseRemeshLengths; empty = straight to it). From a uniform
    /// 100,000-vertex mesh and a metric concentrated on a front, remeshing at 8, 4 and 2 first
    /// (2 rounds each) leaves about a third less to split and collapse at the target.
    std::vector<double> coarseLevels = {8, 4, 2};
};

/// Seconds of the parts of an adaptation step (wall clock, or processor time).
struct AdaptSeconds {
    double metric = 0;   ///< recovered Hessian, Lp metric, intersection, gradation, normalisation rounds
    double grid = 0;     ///< sampling the metric on the canvas (MeshMetric::toGrid)
    double mesh = 0;     ///< the mesher or the optimisation steps (Remesh: with the coarse levels)
    double quality = 0;  ///< the figures of the result in the metric
    double total = 0;
};

struct AdaptResult {
    core::TriMesh mesh;            ///< the adapted mesh
    core::MeshMetric metric;       ///< the metric on the input mesh (after intersection and gradation)
    core::MetricField gridMetric;  ///< that metric sampled on the canvas the mesher used
    /// 2 C / sqrt(3) + B / 2: C the metric's complexity, B its length of the mesh's boundary (a
    /// unit mesh has about 4 C / sqrt(3) triangles and B boundary vertices, V = T / 2 + B / 2 + 1)
    double predictedVertices = 0;
    /// The continuous model's Lp interpolation error of the field on a unit mesh of the metric
    /// (core::lpInterpolationError, the norm of metric.p)
    double predictedError = 0;
    int normalisationRounds = 0;  ///< Lp metrics computed (see AdaptOptions::normaliseResult)
    core::GradationStats gradation;
    DomainMeshResult mesher;                       ///< Mesher: the mesher's result (its mesh moved to `mesh`)
    std::optional<MeshOptimizationResult> remesh;  ///< Remesh: the steps' result
    double unitEdgeShare = 0;                      ///< share of edges of metric length in [1/sqrt 2, sqrt 2]
    double meanQuality = 0;                        ///< mean q of the triangles in the metric
    double minQuality = 0;
    AdaptSeconds seconds;     ///< wall clock
    AdaptSeconds cpuSeconds;  ///< processor time (std::clock: the whole process)
};

/// The domain a mesh covers: its boundary loops as segments (markers from the mesh's
/// constrained edges where they match, else 1) and a hole point in every hole. A boundary
/// vertex is dropped when its loop's chord past it stays within `tolerance` (physical units;
/// 0 = 1e-9 of the boundary's bounding-box diagonal, i.e. only vertices on straight runs) of every
/// vertex it skips and the marker does not change: the mesher then places the boundary's
/// vertices where the new metric wants them instead of keeping the old mesh's (which fixes the
/// boundary at the old sizes, and counts the old boundary vertices again in every step).
core::Domain boundaryDomain(const core::TriMesh& mesh, double tolerance = 0);

/// One adaptation step of `mesh` to the field `values` (one per vertex); `intersectWith` are
/// metrics on the same mesh. Throws InputError for mismatched sizes or a bad mesh.
AdaptResult adaptMesh(const core::TriMesh& mesh, const std::vector<double>& values,
                      const std::vector<core::MeshMetric>& intersectWith = {}, const AdaptOptions& options = {});

}  // namespace riemesh::refine
