#pragma once
/// \file domain_incremental.hpp
/// Private to refine: the domain mesher's incremental path (incremental_refinement.hpp) for a
/// Euclidean or constant metric without Lloyd: no canvas.

#include "riemesh/core/domain.hpp"
#include "riemesh/core/metric_field.hpp"
#include "riemesh/refine/delaunay_refinement.hpp"
#include "riemesh/refine/domain_mesher.hpp"

namespace riemesh::refine {

/// True when meshDomain takes the incremental path: no Lloyd, and no metric or a metric whose
/// nodes all carry the same tensor.
bool incrementalApplies(const core::MetricField* metric, const DomainMeshOptions& options);

/// Refines incrementally with the bounds of `bounds` (refinementOptions and faceBounds of the
/// mesher) and fills res (mesh, flags, stop, stats, bounds, timings; the canvas stays empty).
/// Throws InputError when the metric does not cover the domain or the point budget is reached.
void meshDomainIncrementally(const core::Domain& domain, const core::MetricField* metric,
                             const DomainMeshOptions& options, const RefinementOptions& bounds, DomainMeshResult& res);

}  // namespace riemesh::refine
