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

}  // namespace riemesh::refine
