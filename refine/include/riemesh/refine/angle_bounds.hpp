#pragma once
/// \file angle_bounds.hpp
/// Removal of triangles whose angles (in the metric of the triangle, the mean of its corners' tensors) fall outside
/// [minAngleDeg, maxAngleDeg] (after Wang, Yan et al., IEEE TVCG 2019, "Isotropic surface remeshing without
/// large and small angles"): large angles are removed by flipping or splitting the opposite
/// edge (at the metric foot of the altitude), small angles by collapsing the shortest edge
/// when the collapse improves the worst angle of the star, each round followed by metric
/// Delaunay flips and a few ODT sweeps. Boundary conformity as in mesh_topology.hpp: a
/// domain corner sharper than minAngleDeg cannot be repaired and is reported as remaining.

#include "riemesh/core/metric_field.hpp"
#include "riemesh/core/trimesh.hpp"
#include "riemesh/refine/mesh_topology.hpp"
#include "riemesh/refine/optimize_stop.hpp"

#include <cstddef>
#include <vector>

namespace riemesh::refine {

struct AngleBoundsOptions {
    double minAngleDeg = 25;      ///< smallest acceptable angle in the metric, degrees (in [0, 60))
    double maxAngleDeg = 120;     ///< largest acceptable angle in the metric, degrees (in (60, 180])
    int maxIterations = 10;       ///< rounds
    int smoothingIterations = 2;  ///< ODT sweeps after each round (0 = none)
    /// Local rounds: each round works on the bad triangles and their neighbourhood only (flips,
    /// fixes and smoothing around them) and re-measures only the triangles it changed; false =
    /// whole-mesh flips, fixes, smoothing and count every round (the result is the same in kind:
    /// the same repairs, tried on every triangle instead of the bad ones).
    bool local = true;
    TopologyOptions topology;  ///< corner detection (TriMesh overload)
};

struct AngleBoundsResult {
    OptimizeStop stop = OptimizeStop::MaxIterations;  ///< Converged: no triangle outside the bounds
    int iterations = 0;
    std::size_t splits = 0, collapses = 0, flips = 0;
    std::size_t badBefore = 0;  ///< triangles outside the bounds at the start
    std::size_t badAfter = 0;   ///< ... at the end
    /// TriMesh overload: per input vertex, its index in the output (-1 when collapsed). Empty from
    /// the HalfEdgeMesh form, whose vertex slots are stable (mesh_topology.hpp).
    std::vector<int> vertexMap;
};

/// Number of live triangles with an angle outside [minAngleDeg, maxAngleDeg] in the metric.
std::size_t countBadAngles(const HalfEdgeMesh& mesh, const core::MetricField* metric, double minAngleDeg,
                           double maxAngleDeg);

/// Repairs angles in place. Throws core::InputError for bounds outside the ranges above.
AngleBoundsResult removeBadAngles(HalfEdgeMesh& mesh, const core::MetricField* metric,
                                  const AngleBoundsOptions& options = {});
/// The same on a TriMesh (validated like smoothMesh).
AngleBoundsResult removeBadAngles(core::TriMesh& mesh, const core::MetricField* metric,
                                  const AngleBoundsOptions& options = {});

}  // namespace riemesh::refine
