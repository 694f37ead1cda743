// TriMesh: signed areas and the consistency checks (checkMesh, its problem table and summary,
// validateMesh).

#include "riemesh/core/trimesh.hpp"

#include "riemesh/core/error.hpp"
#include "riemesh/core/internal/predicates.hpp"

#include <algorithm>
#include <cstdint>
#include <sstream>
#include <string_view>
#include <vector>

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

/// A half-edge a -> b as its undirected edge {min, max} with the direction in the lowest bit
/// (vertex indices are below 2^31): sorted, the two halves of an edge are neighbours.
std::uint64_t halfEdgeKey(int a, int b) { return internal::undirectedEdgeKey(a, b) << 1 | (a > b ? 1u : 0u); }

/// Counts (and lists the smallest `maxListed` of) the undirected edges that more than two
/// triangles share or that two triangles use in the same direction. `halves` (halfEdgeKey of
/// every triangle side) is sorted here: a sort is linear in memory traffic where a hash map of a
/// large mesh's edges misses the cache on every side.
void countNonManifold(std::vector<std::uint64_t>& halves, MeshCheck& r, std::size_t maxListed) {
    std::sort(halves.begin(), halves.end());
    std::vector<std::array<int, 2>> bad;
    for (std::size_t i = 0; i < halves.size();) {
        const std::uint64_t edge = halves[i] >> 1;
        std::size_t count[2] = {0, 0};  // min -> max, max -> min
        for (; i < halves.size() && halves[i] >> 1 == edge; ++i) ++count[halves[i] & 1];
        if (count[0] > 1 || count[1] > 1) bad.push_back({int(edge >> 32), int(edge & 0xffffffffu)});
    }
    r.nonManifoldEdges = bad.size();
    const std::size_t listed = std::min(maxListed, bad.size());
    r.nonManifoldEdgeList.assign(bad.begin(), bad.begin() + std::ptrdiff_t(listed));  // in order already
}

}  // namespace

MeshCheck checkMesh(const TriMesh& mesh, std::size_t maxListed) {
    MeshCheck r;
    const int n = int(mesh.vertices.size());
    std::vector<char> used(mesh.vertices.size(), 0);
    // Directed half-edges: a manifold, consistently oriented mesh uses each at most once,
    // and each undirected edge at most twice.
    std::vector<std::uint64_t> halves;
    halves.reserve(mesh.triangles.size() * 3);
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
        for (int k = 0; k < 3; ++k) halves.push_back(halfEdgeKey(tri[k], tri[(k + 1) % 3]));
    }
    countNonManifold(halves, r, maxListed);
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
