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

#include <vector>

namespace riemesh::refine {

struct AdaptOptions {
    /// p, target vertices N, size bounds (physical units). An infinite hmax becomes the longer
    /// side of the mesh's bounding box / 4, and the anisotropy is capped at maxAnisotropy: a flat
    /// field would otherwise ask for sizes and ratios the mesher cannot reach in reasonable time.
    core::LpMetricOptions metric;
    double maxAnisotropy = 100;  ///< largest ratio of the sizes at a vertex (>= 1; also metric.maxAnisotropy)
    double gradation = 0;        ///< beta > 1 of the size gradation; 0 = none
    double canvasSpacing = 0;    ///< spacing of the grid the metric is sampled on (0 = MeshMetric::canvasFor)
    DomainMeshOptions mesher = unitMeshRecipe();  ///< the mesher and its optimisation steps
};

struct AdaptResult {
    core::TriMesh mesh;            ///< the adapted mesh
    core::MeshMetric metric;       ///< the metric on the input mesh (after intersection and gradation)
    core::MetricField gridMetric;  ///< that metric sampled on the canvas the mesher used
    double predictedVertices = 0;  ///< 2 C / sqrt(3) of the metric's complexity C
    core::GradationStats gradation;
    DomainMeshResult mesher;   ///< the mesher's result (its mesh moved to `mesh`)
    double unitEdgeShare = 0;  ///< share of edges of metric length in [1/sqrt 2, sqrt 2]
    double meanQuality = 0;    ///< mean q of the triangles in the metric
    double minQuality = 0;
};

/// The domain a mesh covers: its boundary edges as segments (markers from the mesh's
/// constrained edges where they match, else 1) and a hole point in every hole.
core::Domain boundaryDomain(const core::TriMesh& mesh);

/// One adaptation step of `mesh` to the field `values` (one per vertex); `intersectWith` are
/// metrics on the same mesh. Throws InputError for mismatched sizes or a bad mesh.
AdaptResult adaptMesh(const core::TriMesh& mesh, const std::vector<double>& values,
                      const std::vector<core::MeshMetric>& intersectWith = {}, const AdaptOptions& options = {});

}  // namespace riemesh::refine
