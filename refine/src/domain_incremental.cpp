#include "domain_incremental.hpp"

#include "riemesh/core/error.hpp"
#include "riemesh/refine/conforming_triangulation.hpp"
#include "riemesh/refine/incremental_refinement.hpp"

#include <chrono>
#include <cmath>
#include <string>

namespace riemesh::refine {

bool incrementalApplies(const core::MetricField* metric, const DomainMeshOptions& options) {
    if (options.lloydIterations != 0) return false;
    if (!metric) return true;
    const auto& t = metric->tensors();
    for (std::size_t k = 1; k < t.size(); ++k)
        if (!(t[k] == t[0])) return false;
    return true;
}

void meshDomainIncrementally(const core::Domain& domain, const core::MetricField* metric,
                             const DomainMeshOptions& options, const RefinementOptions& bounds, DomainMeshResult& res) {
    const auto t0 = std::chrono::steady_clock::now();
    IncrementalRefinementOptions o;
    if (metric) {
        requireMetricCovers(domain, *metric);
        o.metric = metric->tensors()[0];
    }
    o.maxRadiusEdge = bounds.maxRadiusEdge;
    o.maxCircumradius = bounds.maxCircumradius;
    o.maxEdgeLength = bounds.maxEdgeLength;
    o.faceMaxCircumradius = bounds.faceMaxCircumradius;
    o.faceMaxArea = bounds.faceMaxArea;
    o.maxPoints = bounds.maxPoints;
    o.smallAngleDeg = bounds.boundary.smallAngleDeg;
    IncrementalRefinementResult r = refineIncrementally(domain, o);
    if (r.stop == RefinementStop::PointBudget)
        throw core::InputError("refinement reached the point budget of " + std::to_string(o.maxPoints) +
                               " points before the bounds held; relax --size / --min-angle or raise the budget");
    res.maxRadiusEdge = bounds.maxRadiusEdge;
    res.maxCircumradius = bounds.maxCircumradius;
    if (options.targetEdge > 0)
        res.idealTriangles =
            domain.area() * std::sqrt(o.metric.det()) / (std::sqrt(3.0) / 4 * options.targetEdge * options.targetEdge);
    res.stop = r.stop;
    res.refinement.boundarySplits = r.stats.segmentSplits;
    res.refinement.triplePoints = r.stats.steinerPoints;
    res.refinement.exemptTriangles = r.stats.exemptTriangles;
    res.mesh = std::move(r.mesh);
    res.nearSmallAngle = std::move(r.nearSmallAngle);
    res.seconds.refine = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace riemesh::refine
