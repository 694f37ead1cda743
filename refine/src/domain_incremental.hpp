#pragma once
/// \file domain_incremental.hpp
/// Private to refine: the domain mesher's incremental path (incremental_refinement.hpp) without
/// Lloyd, for any metric (Euclidean, constant or varying): no canvas.

#include "riemesh/core/domain.hpp"
#include "riemesh/core/metric_field.hpp"
#include "riemesh/refine/delaunay_refinement.hpp"
#include "riemesh/refine/domain_mesher.hpp"

namespace riemesh::refine {

/// True when meshDomain takes the incremental path: no Lloyd (the metric does not matter).
bool incrementalApplies(const core::MetricField* metric, const DomainMeshOptions& options);

/// Refines incrementally with the bounds of `bounds` (refinementOptions and faceBounds of the
/// mesher) and fills res (mesh, flags, stop, stats, bounds, timings; the canvas stays empty).
/// Throws InputError when the metric does not cover the domain or the point budget is reached.
void meshDomainIncrementally(const core::Domain& domain, const core::MetricField* metric,
                             const DomainMeshOptions& options, const RefinementOptions& bounds, DomainMeshResult& res);

/// Lloyd's start from the incremental refinement (no canvas).
struct LloydSeed {
    std::vector<MeshPoint> points;  ///< the refined points (input vertices first, index = vertex index)
    /// Per point: pinned during Lloyd (the boundary points of the triangles next to a small angle).
    std::vector<char> fixed;
    double maxCircumradius = 0;  ///< the U* of the seed (calibrated when DomainMeshOptions::calibrateSize)
    std::size_t triangles = 0;   ///< triangles of the seed's mesh
    std::size_t boundarySplits = 0, steinerPoints = 0;  ///< of the seed's refinement
};

/// Refines incrementally with `bounds` (as meshDomainIncrementally); with a size and
/// calibrateSize, first once at options.sizeFactor, then again at the factor rescaled by
/// sqrt(T / T*) (clamped to [1.1, 2]), as the canvas path calibrates. Sets res.idealTriangles.
/// Throws InputError as meshDomainIncrementally.
LloydSeed incrementalLloydSeed(const core::Domain& domain, const core::MetricField* metric,
                               const DomainMeshOptions& options, const RefinementOptions& bounds,
                               DomainMeshResult& res);

}  // namespace riemesh::refine
