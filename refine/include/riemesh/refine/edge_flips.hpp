#pragma once
/// \file edge_flips.hpp
/// Edge flips to the metric Delaunay property and to equalise valences (docs/design.md 2.7).
///
/// Only interior, unconstrained edges are flipped (boundary and feature edges never), and
/// only when the two triangles form a strictly convex quad, so a flip never inverts a
/// triangle and never moves the boundary.
/// - **Metric Delaunay**: edge ab with apexes c (left) and d (right) is flipped when d lies
///   strictly inside the circumcircle of abc measured in the metric of the edge (the mean of its
///   ends' cached tensors: the metric linear along the edge, at its midpoint); with a constant metric this is the Delaunay triangulation of the
///   points mapped by M^{1/2}, and flipping ends (Lawson).
/// - **Valence**: a flip is made when it lowers sum over the four vertices of
///   (valence - ideal)^2, with ideal 6 inside and round(boundary angle / 60 deg) + 1 on a
///   boundary or feature curve (4 on a straight boundary), provided the smallest metric
///   quality q of the two triangles stays at least `valenceQualityRatio` times what it was.

#include "riemesh/core/metric_field.hpp"
#include "riemesh/core/trimesh.hpp"
#include "riemesh/refine/mesh_topology.hpp"
#include "riemesh/refine/optimize_stop.hpp"

#include <cstddef>
#include <string_view>
#include <vector>

namespace riemesh::refine {

enum class FlipCriterion {
    MetricDelaunay,  ///< incircle test in the metric
    Valence,         ///< equalise valences (quality-guarded)
};

/// "delaunay" (MetricDelaunay) or "valence".
const char* toString(FlipCriterion criterion);
/// The criterion named "delaunay" or "valence"; throws core::InputError listing both otherwise.
FlipCriterion parseFlipCriterion(std::string_view name);

struct FlipOptions {
    FlipCriterion criterion = FlipCriterion::MetricDelaunay;
    /// Sweeps: the first over every edge, each later one over the edges whose quad a flip of
    /// the sweep before changed (local work; the criteria depend on the quad alone).
    int maxSweeps = 50;
    double valenceQualityRatio = 0.7;  ///< Valence: new min q of the pair >= ratio x old min q (in [0, 1])
    TopologyOptions topology;          ///< corner detection (TriMesh overload)
};

struct FlipResult {
    OptimizeStop stop = OptimizeStop::Converged;  ///< Converged: a sweep flipped nothing
    std::size_t flips = 0;
    int sweeps = 0;
    /// TriMesh overload: per input vertex, its index in the output (no vertex is removed, but the
    /// output drops unreferenced input vertices: -1). Empty from the HalfEdgeMesh form.
    std::vector<int> vertexMap;
};

/// True when edge h (interior, unconstrained) violates the metric Delaunay property.
bool violatesMetricDelaunay(const HalfEdgeMesh& mesh, int h, const core::MetricField* metric);

/// Flips edges of `mesh` by the criterion until a sweep flips nothing or maxSweeps passes.
FlipResult flipEdges(HalfEdgeMesh& mesh, const core::MetricField* metric, const FlipOptions& options = {});
/// Local form after an edit: the first sweep visits only the edges of the triangles around the
/// vertices `around` lists (the later sweeps are local anyway); the four vertices of every
/// flipped quad are appended to `changed` when given.
FlipResult flipEdgesNear(HalfEdgeMesh& mesh, const core::MetricField* metric, const FlipOptions& options,
                         const std::vector<int>& around, std::vector<int>* changed = nullptr);
/// The same on a TriMesh in place (validated like smoothMesh).
FlipResult flipEdges(core::TriMesh& mesh, const core::MetricField* metric, const FlipOptions& options = {});

/// Ideal valence of vertex v: 6 inside, round(angle / 60 deg) + 1 on a curve (angle = the
/// Euclidean angle of the domain at v), at least 2.
int idealValence(const HalfEdgeMesh& mesh, int v);

}  // namespace riemesh::refine
