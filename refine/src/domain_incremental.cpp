#include "domain_incremental.hpp"

#include "riemesh/core/error.hpp"
#include "riemesh/refine/conforming_triangulation.hpp"
#include "riemesh/refine/incremental_refinement.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

namespace riemesh::refine {

namespace {

bool constantMetric(const core::MetricField& metric) {
    const auto& t = metric.tensors();
    for (std::size_t k = 1; k < t.size(); ++k)
        if (!(t[k] == t[0])) return false;
    return true;
}

}  // namespace

bool incrementalApplies(const core::MetricField*, const DomainMeshOptions& options) {
    return options.lloydIterations == 0;
}

void meshDomainIncrementally(const core::Domain& domain, const core::MetricField* metric,
                             const DomainMeshOptions& options, const RefinementOptions& bounds, DomainMeshResult& res) {
    const auto t0 = std::chrono::steady_clock::now();
    IncrementalRefinementOptions o;
    const bool varying = metric && !constantMetric(*metric);
    if (metric) {
        requireMetricCovers(domain, *metric);
        o.metric = metric->tensors()[0];
        if (varying) o.field = metric;
    }
    o.maxRadiusEdge = bounds.maxRadiusEdge;
    o.maxCircumradius = bounds.maxCircumradius;
    o.maxEdgeLength = bounds.maxEdgeLength;
    o.faceMaxCircumradius = bounds.faceMaxCircumradius;
    o.faceMaxArea = bounds.faceMaxArea;
    o.maxPoints = bounds.maxPoints;
    if (options.targetEdge > 0) {
        const double area =
            varying ? estimateMeshSize(domain, metric, options).metricArea : domain.area() * std::sqrt(o.metric.det());
        res.idealTriangles = area / (std::sqrt(3.0) / 4 * options.targetEdge * options.targetEdge);
        // A varying metric that turns faster than the size resolves would refine on: at most
        // 20 times the ideal count.
        if (varying) o.maxPoints = std::min(o.maxPoints, std::size_t(std::max(2000.0, 20 * res.idealTriangles)));
    }
    o.smallAngleDeg = bounds.boundary.smallAngleDeg;
    if (options.progress)
        o.progress = [&](std::size_t points, std::size_t triangles) {
            options.progress({"refinement", 1, points, triangles,
                              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()});
        };
    IncrementalRefinementResult r = refineIncrementally(domain, o);
    if (r.stop == RefinementStop::PointBudget)
        throw core::InputError("refinement reached the point budget of " + std::to_string(o.maxPoints) +
                               " points before the bounds held" +
                               (varying ? " (with a varying metric the budget is at most 20 times the ideal count "
                                          "of the size: a metric that turns faster than the size resolves)"
                                        : "") +
                               "; relax --size / --min-angle or raise the budget");
    res.maxRadiusEdge = bounds.maxRadiusEdge;
    res.maxCircumradius = bounds.maxCircumradius;
    res.stop = r.stop;
    res.refinement.boundarySplits = r.stats.segmentSplits;
    res.refinement.triplePoints = r.stats.steinerPoints;
    res.refinement.exemptTriangles = r.stats.exemptTriangles;
    res.mesh = std::move(r.mesh);
    res.nearSmallAngle = std::move(r.nearSmallAngle);
    res.seconds.refine = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace riemesh::refine
