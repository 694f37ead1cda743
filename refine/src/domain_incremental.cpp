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

/// Refinements at most for the seed of Lloyd (the first at DomainMeshOptions::sizeFactor).
constexpr int kSeedRuns = 4;
/// The seed's triangle count is close enough to T* within this relative difference.
constexpr double kSeedCountTolerance = 0.02;

bool constantMetric(const core::MetricField& metric) {
    const auto& t = metric.tensors();
    for (std::size_t k = 1; k < t.size(); ++k)
        if (!(t[k] == t[0])) return false;
    return true;
}

/// The incremental refinement's options for the mesher's bounds; sets res.idealTriangles.
IncrementalRefinementOptions incrementalOptions(const core::Domain& domain, const core::MetricField* metric,
                                                const DomainMeshOptions& options, const RefinementOptions& bounds,
                                                DomainMeshResult& res, bool& varying) {
    IncrementalRefinementOptions o;
    varying = metric && !constantMetric(*metric);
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
    return o;
}

/// refineIncrementally, throwing when the point budget stops it.
IncrementalRefinementResult refineOrThrow(const core::Domain& domain, const IncrementalRefinementOptions& o,
                                          bool varying) {
    IncrementalRefinementResult r = refineIncrementally(domain, o);
    if (r.stop == RefinementStop::PointBudget)
        throw core::InputError("refinement reached the point budget of " + std::to_string(o.maxPoints) +
                               " points before the bounds held" +
                               (varying ? " (with a varying metric the budget is at most 20 times the ideal count "
                                          "of the size: a metric that turns faster than the size resolves)"
                                        : "") +
                               "; relax --size / --min-angle or raise the budget");
    return r;
}

}  // namespace

bool incrementalApplies(const core::MetricField*, const DomainMeshOptions& options) {
    return options.lloydIterations == 0;
}

void meshDomainIncrementally(const core::Domain& domain, const core::MetricField* metric,
                             const DomainMeshOptions& options, const RefinementOptions& bounds, DomainMeshResult& res) {
    const auto t0 = std::chrono::steady_clock::now();
    bool varying = false;
    IncrementalRefinementOptions o = incrementalOptions(domain, metric, options, bounds, res, varying);
    if (options.progress)
        o.progress = [&](std::size_t points, std::size_t triangles) {
            options.progress({"refinement", 1, points, triangles,
                              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()});
        };
    IncrementalRefinementResult r = refineOrThrow(domain, o, varying);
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

LloydSeed incrementalLloydSeed(const core::Domain& domain, const core::MetricField* metric,
                               const DomainMeshOptions& options, const RefinementOptions& bounds,
                               DomainMeshResult& res) {
    bool varying = false;
    IncrementalRefinementOptions o = incrementalOptions(domain, metric, options, bounds, res, varying);
    LloydSeed seed;
    seed.maxCircumradius = o.maxCircumradius;
    const auto t0 = std::chrono::steady_clock::now();
    if (options.progress)
        o.progress = [&](std::size_t points, std::size_t triangles) {
            options.progress({"refinement (Lloyd's seed)", 1, points, triangles,
                              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()});
        };
    IncrementalRefinementResult r = refineOrThrow(domain, o, varying);
    // The count answers the factor only roughly as 1 / f^2 where the metric turns: a few
    // rescalings (each a fraction of a canvas refinement's cost) bring it within 2 % of T*.
    double f = options.sizeFactor;
    for (int run = 1; options.targetEdge > 0 && options.calibrateSize && run < kSeedRuns; ++run) {
        const double ratio = double(r.mesh.triangles.size()) / std::max(res.idealTriangles, 1.0);
        const double next = std::clamp(f * std::sqrt(ratio), 1.1, 2.0);
        if (run > 1 && (std::abs(ratio - 1) <= kSeedCountTolerance || next == f)) break;
        f = next;
        o.maxCircumradius = seed.maxCircumradius = f * options.targetEdge / std::sqrt(3.0);
        r = refineOrThrow(domain, o, varying);
    }
    seed.fixed.assign(r.points.size(), 0);
    for (std::size_t t = 0; t < r.mesh.triangles.size(); ++t) {
        if (!r.nearSmallAngle[t]) continue;
        for (int v : r.mesh.triangles[t])
            if (r.points[std::size_t(v)].kind != PointKind::Interior) seed.fixed[std::size_t(v)] = 1;
    }
    seed.points = std::move(r.points);
    seed.triangles = r.mesh.triangles.size();
    seed.boundarySplits = r.stats.segmentSplits;
    seed.steinerPoints = r.stats.steinerPoints;
    return seed;
}

}  // namespace riemesh::refine
