#include "riemesh/refine/adapt.hpp"

#include "riemesh/core/error.hpp"
#include "riemesh/core/mesh_quality.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace riemesh::refine {

core::Domain boundaryDomain(const core::TriMesh& mesh) {
    // Directed edges whose reverse is not in the mesh: the boundary, with the mesh on the left.
    std::map<std::pair<int, int>, int> directed;
    for (const auto& t : mesh.triangles)
        for (int k = 0; k < 3; ++k) directed[{t[k], t[(k + 1) % 3]}] = 0;
    std::map<std::pair<int, int>, int> markers;
    for (const core::ConstrainedEdge& e : mesh.edges) markers[{std::min(e.a, e.b), std::max(e.a, e.b)}] = e.marker;
    core::PolyData d;
    std::map<int, int> index;  // mesh vertex -> domain vertex
    const auto vertexOf = [&](int v) {
        const auto [it, added] = index.emplace(v, int(d.vertices.size()));
        if (added) d.vertices.push_back(mesh.vertices[std::size_t(v)]);
        return it->second;
    };
    std::vector<std::pair<int, int>> boundary;
    for (const auto& [e, unused] : directed)
        if (!directed.count({e.second, e.first})) boundary.push_back(e);
    if (boundary.empty()) throw core::InputError("adapt: the mesh has no boundary");
    for (const auto& [a, b] : boundary) {
        const auto m = markers.find({std::min(a, b), std::max(a, b)});
        d.segments.push_back({vertexOf(a), vertexOf(b), m != markers.end() && m->second != 0 ? m->second : 1});
    }
    d.segmentMarkers = true;
    // Loops traversed with the mesh on the left: outer ones counter-clockwise, holes clockwise.
    std::map<int, int> next;
    for (const auto& [a, b] : boundary) next[a] = b;
    std::map<int, bool> seen;
    for (const auto& [start, unused] : next) {
        if (seen[start]) continue;
        double area2 = 0;
        std::vector<int> loop;
        for (int v = start; !seen[v]; v = next[v]) {
            seen[v] = true;
            loop.push_back(v);
        }
        for (std::size_t i = 0; i < loop.size(); ++i) {
            const core::Point2 &p = mesh.vertices[std::size_t(loop[i])],
                               &q = mesh.vertices[std::size_t(loop[(i + 1) % loop.size()])];
            area2 += p.x() * q.y() - q.x() * p.y();
        }
        if (area2 >= 0) continue;
        // A hole: a point just right of its longest edge (outside the mesh, inside the hole).
        std::size_t best = 0;
        double len = -1;
        for (std::size_t i = 0; i < loop.size(); ++i) {
            const double l =
                (mesh.vertices[std::size_t(loop[(i + 1) % loop.size()])] - mesh.vertices[std::size_t(loop[i])]).norm();
            if (l > len) {
                len = l;
                best = i;
            }
        }
        const core::Point2 p = mesh.vertices[std::size_t(loop[best])];
        const core::Point2 q = mesh.vertices[std::size_t(loop[(best + 1) % loop.size()])];
        const core::Point2 dir = (q - p) / len;
        d.holes.push_back(0.5 * (p + q) + 1e-3 * len * core::Point2(dir.y(), -dir.x()));
    }
    d.lines.source = "mesh boundary";
    return core::Domain(std::move(d));
}

AdaptResult adaptMesh(const core::TriMesh& mesh, const std::vector<double>& values,
                      const std::vector<core::MeshMetric>& intersectWith, const AdaptOptions& o) {
    AdaptResult r;
    if (!(o.maxAnisotropy >= 1)) throw core::InputError("adapt: maxAnisotropy must be >= 1");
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
    core::MeshMetric m = core::lpMetric(mesh, values, lp);
    for (const core::MeshMetric& other : intersectWith) m = core::intersectMetrics(m, other);
    if (o.gradation > 0) {
        core::GradedMeshMetric g = core::gradeMetric(m, {.beta = o.gradation});
        m = std::move(g.metric);
        r.gradation = g.stats;
    }
    r.predictedVertices = 2 * core::metricComplexity(m) / std::sqrt(3.0);
    r.gridMetric = m.toGrid(m.canvasFor(o.canvasSpacing));
    r.metric = std::move(m);
    const core::Domain domain = boundaryDomain(mesh);
    r.mesher = meshDomain(domain, &r.gridMetric, o.mesher);
    r.mesh = std::move(r.mesher.mesh);
    r.mesher.mesh = {};
    const core::QualityReport q = core::measureQuality(r.mesh, &r.gridMetric, {.targetLength = 1.0});
    r.unitEdgeShare = q.shareEdgesNearTarget;
    r.meanQuality = q.q.mean;
    r.minQuality = q.q.min;
    return r;
}

}  // namespace riemesh::refine
