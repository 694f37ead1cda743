// TriMesh: signed areas and the consistency checks (checkMesh, its problem table and summary,
// validateMesh).

#include "riemesh/core/trimesh.hpp"

#include "riemesh/core/error.hpp"
#include "riemesh/core/internal/predicates.hpp"

#include <algorithm>
#include <cstdint>
#include <sstream>
#include <string_view>

namespace riemesh::core {

double TriMesh::doubleArea(std::size_t t) const {
    const auto& tri = triangles[t];
    return orient2d(vertices[std::size_t(tri[0])], vertices[std::size_t(tri[1])], vertices[std::size_t(tri[2])]);
}

namespace {

void note(MeshCheck& r, std::vector<std::size_t>& kind, std::size_t t, std::size_t maxListed) {
    if (kind.size() < maxListed) kind.push_back(t);
    if (r.firstBadTriangles.size() < maxListed &&
        std::find(r.firstBadTriangles.begin(), r.firstBadTriangles.end(), t) == r.firstBadTriangles.end())
        r.firstBadTriangles.push_back(t);
}

/// Counts (and lists the smallest `maxListed` of) the undirected edges that more than two
/// triangles share or that two triangles use in the same direction. `valid` flags the triangles
/// whose half-edges count (indices in range, three distinct corners). The directed half-edges
/// are bucketed by origin (a counting sort, no hashing) and each bucket sorted by target, so
/// that each edge's uses in both directions are counted in the two buckets of its ends.
void countNonManifold(const TriMesh& mesh, const std::vector<char>& valid, MeshCheck& r, std::size_t maxListed) {
    const std::size_t n = mesh.vertices.size();
    std::vector<int> start(n + 1, 0);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
        if (valid[t])
            for (int v : mesh.triangles[t]) ++start[std::size_t(v) + 1];
    for (std::size_t v = 0; v < n; ++v) start[v + 1] += start[v];
    std::vector<int> targets(static_cast<std::size_t>(start[n])), fill(start.begin(), start.end() - 1);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
        if (valid[t])
            for (int k = 0; k < 3; ++k) {
                const auto& tri = mesh.triangles[t];
                targets[std::size_t(fill[std::size_t(tri[std::size_t(k)])]++)] = tri[std::size_t((k + 1) % 3)];
            }
    const auto bucket = [&](int a) {
        return std::pair(targets.begin() + start[std::size_t(a)], targets.begin() + start[std::size_t(a) + 1]);
    };
    for (int a = 0; a < int(n); ++a) std::sort(bucket(a).first, bucket(a).second);
    std::vector<std::array<int, 2>> bad;
    for (int a = 0; a < int(n); ++a)
        for (auto [it, end] = bucket(a); it != end;) {
            const int b = *it;
            const auto runEnd = std::upper_bound(it, end, b);
            const auto [bFirst, bLast] = bucket(b);
            const auto count = runEnd - it,
                       back = std::upper_bound(bFirst, bLast, a) - std::lower_bound(bFirst, bLast, a);
            // Count each offending undirected edge once (from its smaller end).
            if ((count > 1 || back > 1) && (a < b || back == 0)) bad.push_back({std::min(a, b), std::max(a, b)});
            it = runEnd;
        }
    r.nonManifoldEdges = bad.size();
    const std::size_t listed = std::min(maxListed, bad.size());
    std::partial_sort(bad.begin(), bad.begin() + std::ptrdiff_t(listed), bad.end());
    r.nonManifoldEdgeList.assign(bad.begin(), bad.begin() + std::ptrdiff_t(listed));
}

}  // namespace

MeshCheck checkMesh(const TriMesh& mesh, std::size_t maxListed) {
    MeshCheck r;
    const int n = int(mesh.vertices.size());
    std::vector<char> used(mesh.vertices.size(), 0);
    // Directed half-edges of the valid triangles: a manifold, consistently oriented mesh uses
    // each at most once, and each undirected edge at most twice.
    std::vector<char> valid(mesh.triangles.size(), 0);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto& tri = mesh.triangles[t];
        for (int v : tri)
            if (v >= 0 && v < n) used[std::size_t(v)] = 1;
        if (std::any_of(tri.begin(), tri.end(), [n](int v) { return v < 0 || v >= n; })) {
            ++r.outOfRange;
            note(r, r.outOfRangeList, t, maxListed);
            continue;
        }
        if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) {
            ++r.repeatedVertex;
            note(r, r.repeatedVertexList, t, maxListed);
            continue;
        }
        const double a = mesh.doubleArea(t);
        if (a < 0) {
            ++r.inverted;
            note(r, r.invertedList, t, maxListed);
        } else if (a == 0) {
            ++r.degenerate;
            note(r, r.degenerateList, t, maxListed);
        }
        valid[t] = 1;
    }
    countNonManifold(mesh, valid, r, maxListed);
    for (std::size_t v = 0; v < used.size(); ++v)
        if (!used[v] && r.unreferenced++ < maxListed) r.unreferencedList.push_back(v);
    if (mesh.attributeCount < 0 ||
        mesh.attributes.size() != mesh.vertices.size() * std::size_t(std::max(mesh.attributeCount, 0)) ||
        (!mesh.triangleAttributes.empty() && mesh.triangleAttributes.size() != mesh.triangles.size()))
        r.badAttributes = 1;
    for (std::size_t i = 0; i < mesh.edges.size(); ++i) {
        const ConstrainedEdge& e = mesh.edges[i];
        if ((e.a < 0 || e.b < 0 || e.a >= n || e.b >= n || e.a == e.b) && r.badEdges++ < maxListed)
            r.badEdgeList.push_back(i);
    }
    return r;
}

std::vector<MeshProblem> MeshCheck::problems() const {
    std::vector<std::size_t> edges;
    for (const auto& [a, b] : nonManifoldEdgeList) edges.insert(edges.end(), {std::size_t(a), std::size_t(b)});
    return {{"outOfRange", "triangle(s) with a vertex index out of range", "triangles", outOfRange, outOfRangeList},
            {"repeatedVertex", "triangle(s) using one vertex twice", "triangles", repeatedVertex, repeatedVertexList},
            {"inverted", "inverted (clockwise) triangle(s)", "triangles", inverted, invertedList},
            {"degenerate", "degenerate (zero-area) triangle(s)", "triangles", degenerate, degenerateList},
            {"nonManifoldEdges", "non-manifold or inconsistently oriented edge(s)", "edges", nonManifoldEdges, edges},
            {"unreferenced", "unreferenced vertex(es)", "vertices", unreferenced, unreferencedList},
            {"badAttributes", "attribute array of the wrong size", "", badAttributes, {}},
            {"badEdges", "constrained edge(s) with a bad vertex index", "constrainedEdges", badEdges, badEdgeList}};
}

std::string MeshCheck::summary() const {
    std::ostringstream os;
    for (const MeshProblem& p : problems()) {
        if (p.count == 0) continue;
        os << p.count << ' ' << p.what;
        const std::size_t step = std::string_view(p.listedAs) == "edges" ? 2 : 1;
        for (std::size_t i = 0; i < p.listed.size(); i += step) {
            os << (i == 0 ? ": " : " ") << p.listed[i];
            if (step == 2) os << '-' << p.listed[i + 1];
        }
        os << (p.listed.size() / step < p.count && !p.listed.empty() ? " ...\n" : "\n");
    }
    return os.str();
}

void validateMesh(const TriMesh& mesh, const std::string& what, bool allowUnreferenced) {
    MeshCheck c = checkMesh(mesh);
    if (allowUnreferenced) c.unreferenced = 0;
    if (c.ok()) return;
    std::string s = c.summary();
    if (!s.empty() && s.back() == '\n') s.pop_back();
    for (std::size_t i = 0; (i = s.find('\n', i)) != std::string::npos;) s.replace(i, 1, "; ");
    throw InputError(what + ": invalid mesh: " + s);
}

}  // namespace riemesh::core
