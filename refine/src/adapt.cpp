#include "riemesh/refine/adapt.hpp"

#include "riemesh/core/enum_names.hpp"
#include "riemesh/core/error.hpp"
#include "riemesh/core/mesh_quality.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <utility>

namespace riemesh::refine {

namespace {

/// Distance from p to segment ab.
double segmentDistance(const core::Point2& p, const core::Point2& a, const core::Point2& b) {
    const core::Point2 d = b - a;
    const double len2 = d.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    return (p - (a + t * d)).norm();
}

/// One boundary loop (mesh vertex indices, the mesh on the left) and the marker of the edge
/// leaving each vertex.
struct BoundaryLoop {
    std::vector<int> vertices, markers;
};

/// The vertices of `loop` to keep: a greedy walk from a corner that extends each chain while
/// every vertex it skips is within `tolerance` of the chain's chord and the marker stays the same.
std::vector<std::size_t> simplifiedLoop(const core::TriMesh& mesh, const BoundaryLoop& loop, double tolerance) {
    const std::size_t n = loop.vertices.size();
    const auto at = [&](std::size_t i) -> const core::Point2& {
        return mesh.vertices[std::size_t(loop.vertices[i % n])];
    };
    // The lexicographically smallest vertex is a strict corner of the loop's hull: a safe start.
    std::size_t first = 0;
    for (std::size_t i = 1; i < n; ++i)
        if (std::pair(at(i).x(), at(i).y()) < std::pair(at(first).x(), at(first).y())) first = i;
    std::vector<std::size_t> kept{first};
    std::size_t a = first;
    while (a < first + n) {
        std::size_t b = a + 1;
        while (b + 1 <= first + n && loop.markers[(b) % n] == loop.markers[a % n]) {
            bool fits = true;
            for (std::size_t k = a + 1; k <= b && fits; ++k)
                fits = segmentDistance(at(k), at(a), at(b + 1)) <= tolerance;
            if (!fits) break;
            ++b;
        }
        if (b < first + n) kept.push_back(b % n);
        a = b;
    }
    return kept;
}

}  // namespace

core::Domain boundaryDomain(const core::TriMesh& mesh, double tolerance) {
    std::map<std::pair<int, int>, int> markers;
    for (const core::ConstrainedEdge& e : mesh.edges) markers[{std::min(e.a, e.b), std::max(e.a, e.b)}] = e.marker;
    std::map<int, int> next;
    for (const auto& [a, b] : core::boundaryEdges(mesh)) next[a] = b;
    if (next.empty()) throw core::InputError("adapt: the mesh has no boundary");
    core::Point2 lo = mesh.vertices[std::size_t(next.begin()->first)], hi = lo;
    for (const auto& [v, unused] : next) {
        lo = lo.cwiseMin(mesh.vertices[std::size_t(v)]);
        hi = hi.cwiseMax(mesh.vertices[std::size_t(v)]);
    }
    const double tol = tolerance > 0 ? tolerance : 1e-9 * (hi - lo).norm();
    core::PolyData d;
    d.segmentMarkers = true;
    std::map<int, bool> seen;
    for (const auto& [start, unused] : next) {
        if (seen[start]) continue;
        BoundaryLoop loop;
        for (int v = start; !seen[v]; v = next[v]) {
            seen[v] = true;
            loop.vertices.push_back(v);
            const auto m = markers.find({std::min(v, next[v]), std::max(v, next[v])});
            loop.markers.push_back(m != markers.end() && m->second != 0 ? m->second : 1);
        }
        const std::vector<std::size_t> kept = simplifiedLoop(mesh, loop, tol);
        const int base = int(d.vertices.size());
        double area2 = 0;
        for (std::size_t i = 0; i < kept.size(); ++i) {
            const core::Point2& p = mesh.vertices[std::size_t(loop.vertices[kept[i]])];
            const core::Point2& q = mesh.vertices[std::size_t(loop.vertices[kept[(i + 1) % kept.size()]])];
            d.vertices.push_back(p);
            d.segments.push_back({base + int(i), base + int((i + 1) % kept.size()), loop.markers[kept[i]]});
            area2 += p.x() * q.y() - q.x() * p.y();
        }
        if (area2 >= 0) continue;
        // A hole (clockwise with the mesh on the left): a point just right of its longest edge.
        std::size_t best = 0;
        double len = -1;
        for (std::size_t i = 0; i < kept.size(); ++i) {
            const double l =
                (d.vertices[std::size_t(base) + (i + 1) % kept.size()] - d.vertices[std::size_t(base) + i]).norm();
            if (l > len) {
                len = l;
                best = i;
            }
        }
        const core::Point2 p = d.vertices[std::size_t(base) + best];
        const core::Point2 q = d.vertices[std::size_t(base) + (best + 1) % kept.size()];
        const core::Point2 dir = (q - p) / len;
        d.holes.push_back(0.5 * (p + q) + 1e-3 * len * core::Point2(dir.y(), -dir.x()));
    }
    d.lines.source = "mesh boundary";
    return core::Domain(std::move(d));
}

core::Domain splitSegments(const core::Domain& domain, const core::MetricField& metric, double length) {
    if (!(length > 0) || !std::isfinite(length))
        throw core::InputError("adapt: the boundary edge length must be positive, got " + std::to_string(length));
    core::PolyData d = domain.data();
    const std::vector<core::DomainSegment> input = d.segments;
    d.segments.clear();
    const std::string source = d.lines.source;
    d.lines = core::PolySourceLines{};
    d.lines.source = source;
    const auto addVertex = [&](const core::Point2& p, int marker) {
        d.vertices.push_back(p);
        if (!d.vertexMarkers.empty()) d.vertexMarkers.push_back(marker);
        if (d.attributeCount > 0) d.vertexAttributes.resize(d.vertices.size() * std::size_t(d.attributeCount), 0.0);
        return int(d.vertices.size()) - 1;
    };
    std::vector<double> cumulative;
    for (const core::DomainSegment& s : input) {
        const core::Point2 a = d.vertices[std::size_t(s.a)], b = d.vertices[std::size_t(s.b)];
        // Cumulative metric length on pieces short enough for the canvas (a few per node).
        const double cells = (b - a).norm() / metric.geometry().spacing;
        const int pieces = int(std::clamp(4 * cells, 8.0, 1e7));
        cumulative.assign(std::size_t(pieces) + 1, 0.0);
        const core::Point2 step = (b - a) / pieces;
        for (int k = 0; k < pieces; ++k)
            cumulative[std::size_t(k) + 1] = cumulative[std::size_t(k)] + metric.at(a + (k + 0.5) * step).norm(step);
        const double total = cumulative.back();
        const int n = std::max(1, int(std::lround(total / length)));
        int previous = s.a;
        std::size_t k = 0;
        for (int i = 1; i < n; ++i) {
            const double want = total * i / n;
            while (cumulative[k + 1] < want) ++k;
            const double f = (want - cumulative[k]) / std::max(cumulative[k + 1] - cumulative[k], 1e-300);
            const int v = addVertex(a + (double(k) + f) * step, s.marker);
            d.segments.push_back({previous, v, s.marker});
            previous = v;
        }
        d.segments.push_back({previous, s.b, s.marker});
    }
    return core::Domain(std::move(d));
}

double meshCanvasSpacing(const core::MeshMetric& metric) {
    const core::TriMesh& mesh = metric.mesh();
    const std::size_t n = mesh.vertices.size();
    std::vector<double> shortest(n, std::numeric_limits<double>::infinity());
    for (const auto& tri : mesh.triangles)
        for (std::size_t k = 0; k < 3; ++k) {
            const std::size_t a = std::size_t(tri[k]), b = std::size_t(tri[(k + 1) % 3]);
            if (a >= n || b >= n) continue;
            const double l = (mesh.vertices[a] - mesh.vertices[b]).norm();
            shortest[a] = std::min(shortest[a], l);
            shortest[b] = std::min(shortest[b], l);
        }
    double needed = std::numeric_limits<double>::infinity();
    for (std::size_t v = 0; v < n; ++v)
        needed = std::min(needed, 0.5 * std::max(1 / std::sqrt(metric.vertex(v).eigen().l2), shortest[v]));
    core::Point2 lo = mesh.vertices.front(), hi = lo;
    for (const core::Point2& p : mesh.vertices) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    const double box = std::max(hi.x() - lo.x(), hi.y() - lo.y());
    return std::clamp(needed, box / 2048, box / 256);
}

namespace {
constexpr core::EnumName<AdaptMethod> kMethodNames[] = {{AdaptMethod::Mesher, "mesher"},
                                                        {AdaptMethod::Remesh, "remesh"}};
}  // namespace

const char* toString(AdaptMethod method) { return core::nameOf(method, kMethodNames); }

AdaptMethod parseAdaptMethod(std::string_view name) { return core::parseName(name, kMethodNames, "adapt method"); }

DomainMeshOptions adaptMeshRecipe() {
    DomainMeshOptions o = unitMeshRecipe();
    o.boundary.maxBallRadius = 1;
    return o;
}

namespace {

using Clock = std::chrono::steady_clock;

/// Wall clock and processor time since construction.
struct PartTimer {
    Clock::time_point wall = Clock::now();
    std::clock_t cpu = std::clock();
    /// Stores both in `wallSeconds` and `cpuSeconds` and restarts.
    void lap(double& wallSeconds, double& cpuSeconds) {
        const Clock::time_point w = Clock::now();
        const std::clock_t c = std::clock();
        wallSeconds = std::chrono::duration<double>(w - wall).count();
        cpuSeconds = double(c - cpu) / CLOCKS_PER_SEC;
        wall = w;
        cpu = c;
    }
};

/// The adaptation metric on `mesh` (r.metric) with its predictions and gradation figures: the
/// Lp metric of the field, intersected and graded, rescaled while the prediction of the result
/// (gradation and intersection make it finer) is off a vertex target by more than 0.5 %.
void designMetric(const core::TriMesh& mesh, const std::vector<double>& values,
                  const std::vector<core::MeshMetric>& intersectWith, const AdaptOptions& o, AdaptResult& r) {
    core::LpMetricOptions lp = o.metric;
    if (!std::isfinite(lp.hmax) && !mesh.vertices.empty()) {
        core::Point2 lo = mesh.vertices[0], hi = lo;
        for (const core::Point2& p : mesh.vertices) {
            lo = lo.cwiseMin(p);
            hi = hi.cwiseMax(p);
        }
        lp.hmax = std::max(hi.x() - lo.x(), hi.y() - lo.y()) / 4;
    }
    lp.maxAnisotropy = std::min(lp.maxAnisotropy, o.maxAnisotropy);
    const core::RecoveredDerivatives der = core::recoverDerivatives(mesh, values);
    const std::vector<double> area = core::vertexAreas(mesh);
    const std::vector<std::array<int, 2>> boundary = core::boundaryEdges(mesh);
    const std::vector<std::array<int, 2>> edges =
        o.gradation > 0 ? core::meshEdges(mesh) : std::vector<std::array<int, 2>>{};
    std::vector<core::Tensor2> m;
    const double target = lp.vertices;
    for (r.normalisationRounds = 1;; ++r.normalisationRounds) {
        m = core::lpMetric(der.hessian, area, lp);
        for (const core::MeshMetric& other : intersectWith)
            for (std::size_t v = 0; v < m.size(); ++v) m[v] = core::intersectMetrics(m[v], other.vertex(v));
        if (o.gradation > 0) r.gradation = core::gradeTensors(mesh.vertices, edges, m, {.beta = o.gradation});
        r.predictedVertices = core::predictedVertices(mesh, m, area, boundary);
        if (!o.normaliseResult || lp.error > 0 || r.normalisationRounds >= o.maxNormalisationRounds ||
            std::abs(r.predictedVertices / target - 1) < 0.005)
            break;
        lp.vertices *= target / r.predictedVertices;
    }
    if (!(r.predictedVertices <= double(o.mesher.maxPoints))) {
        const std::string asked = std::isfinite(r.predictedVertices)
                                      ? "about " + std::to_string(std::llround(std::min(r.predictedVertices, 1e18)))
                                      : "an unbounded number of";
        throw core::InputError("adapt: the metric asks for " + asked + " vertices, above the point budget of " +
                               std::to_string(o.mesher.maxPoints) +
                               " (ask for a larger error or fewer vertices, or raise the budget)");
    }
    r.predictedError = core::lpInterpolationError(der.hessian, m, area, lp.p);
    core::TriMesh plain = mesh;
    plain.attributeCount = 0;
    plain.attributes.clear();
    r.metric = core::MeshMetric(std::move(plain), std::move(m), "adaptation metric");
}

}  // namespace

AdaptResult adaptMesh(const core::TriMesh& mesh, const std::vector<double>& values,
                      const std::vector<core::MeshMetric>& intersectWith, const AdaptOptions& o) {
    PartTimer whole, part;
    AdaptResult r;
    if (!(o.maxAnisotropy >= 1)) throw core::InputError("adapt: maxAnisotropy must be >= 1");
    for (const core::MeshMetric& other : intersectWith)
        if (other.tensors().size() != mesh.vertices.size())
            throw core::InputError("adapt: a metric to intersect with has " + std::to_string(other.tensors().size()) +
                                   " tensors for the mesh's " + std::to_string(mesh.vertices.size()) + " vertices");
    designMetric(mesh, values, intersectWith, o, r);
    part.lap(r.seconds.metric, r.cpuSeconds.metric);
    const double spacing =
        o.canvasSpacing > 0 || o.method == AdaptMethod::Remesh ? o.canvasSpacing : meshCanvasSpacing(r.metric);
    r.gridMetric = r.metric.toGrid(r.metric.canvasFor(spacing));
    part.lap(r.seconds.grid, r.cpuSeconds.grid);
    if (o.method == AdaptMethod::Remesh) {
        r.mesh = r.metric.mesh();
        MeshOptimizationOptions steps = o.mesher.steps;
        if (!(steps.qualityTargetLength > 0)) steps.qualityTargetLength = 1;
        if (steps.remeshLength > 0)
            for (double level : o.coarseLevels) steps.coarseRemeshLengths.push_back(level * steps.remeshLength);
        r.remesh = optimizeMesh(r.mesh, &r.gridMetric, steps);
    } else {
        const core::Domain domain = splitSegments(boundaryDomain(mesh, o.boundaryTolerance), r.gridMetric,
                                                  o.mesher.targetEdge > 0 ? o.mesher.targetEdge : 1.0);
        r.mesher = meshDomain(domain, &r.gridMetric, o.mesher);
        r.mesh = std::move(r.mesher.mesh);
        r.mesher.mesh = {};
    }
    part.lap(r.seconds.mesh, r.cpuSeconds.mesh);
    // The last optimisation steps measured the output in the same metric: at length 1, reuse that.
    const double stepsLength = o.mesher.steps.qualityTargetLength;
    const double length = stepsLength > 0                                                 ? stepsLength
                          : o.method == AdaptMethod::Remesh || !(o.mesher.targetEdge > 0) ? 1.0
                                                                                          : o.mesher.targetEdge;
    const std::optional<MeshOptimizationResult>& last = o.method == AdaptMethod::Remesh ? r.remesh
                                                        : r.mesher.repair               ? r.mesher.repair
                                                                                        : r.mesher.optimization;
    core::QualityReport own;
    if (!last || length != 1.0) own = core::measureQuality(r.mesh, &r.gridMetric, {.targetLength = 1.0});
    const core::QualityReport& q = last && length == 1.0 ? last->after : own;
    r.unitEdgeShare = q.shareEdgesNearTarget;
    r.meanQuality = q.q.mean;
    r.minQuality = q.q.min;
    part.lap(r.seconds.quality, r.cpuSeconds.quality);
    whole.lap(r.seconds.total, r.cpuSeconds.total);
    return r;
}

}  // namespace riemesh::refine
