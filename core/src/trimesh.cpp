#include "riemesh/core/trimesh.hpp"

#include "riemesh/core/error.hpp"

#include <algorithm>
#include <cstdint>
#include <sstream>
#include <unordered_map>

namespace riemesh::core {

double TriMesh::doubleArea(std::size_t t) const {
    const auto& tri = triangles[t];
    return orient2d(vertices[std::size_t(tri[0])], vertices[std::size_t(tri[1])], vertices[std::size_t(tri[2])]);
}

namespace {

std::uint64_t edgeKey(int a, int b) { return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b); }

void note(MeshCheck& r, std::size_t t, std::size_t maxListed) {
    if (r.firstBadTriangles.size() < maxListed &&
        std::find(r.firstBadTriangles.begin(), r.firstBadTriangles.end(), t) == r.firstBadTriangles.end())
        r.firstBadTriangles.push_back(t);
}

}  // namespace

MeshCheck checkMesh(const TriMesh& mesh, std::size_t maxListed) {
    MeshCheck r;
    const int n = int(mesh.vertices.size());
    std::vector<char> used(mesh.vertices.size(), 0);
    // Directed half-edges: a manifold, consistently oriented mesh uses each at most once,
    // and each undirected edge at most twice.
    std::unordered_map<std::uint64_t, int> directed;
    directed.reserve(mesh.triangles.size() * 3);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto& tri = mesh.triangles[t];
        if (std::any_of(tri.begin(), tri.end(), [n](int v) { return v < 0 || v >= n; })) {
            ++r.outOfRange;
            note(r, t, maxListed);
            continue;
        }
        for (int v : tri) used[std::size_t(v)] = 1;
        if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) {
            ++r.repeatedVertex;
            note(r, t, maxListed);
            continue;
        }
        const double a = mesh.doubleArea(t);
        if (a < 0) {
            ++r.inverted;
            note(r, t, maxListed);
        } else if (a == 0) {
            ++r.degenerate;
            note(r, t, maxListed);
        }
        for (int k = 0; k < 3; ++k) ++directed[edgeKey(tri[k], tri[(k + 1) % 3])];
    }
    for (const auto& [key, count] : directed) {
        const int a = int(key >> 32), b = int(key & 0xffffffffu);
        const auto rev = directed.find(edgeKey(b, a));
        const int back = rev == directed.end() ? 0 : rev->second;
        // Count each offending undirected edge once (from its smaller end).
        if ((count > 1 || back > 1) && (a < b || back == 0)) ++r.nonManifoldEdges;
    }
    r.unreferenced = std::size_t(std::count(used.begin(), used.end(), 0));
    if (mesh.attributeCount < 0 ||
        mesh.attributes.size() != mesh.vertices.size() * std::size_t(std::max(mesh.attributeCount, 0)))
        r.badAttributes = 1;
    for (const auto& e : mesh.edges)
        if (e.a < 0 || e.b < 0 || e.a >= n || e.b >= n || e.a == e.b) ++r.badEdges;
    return r;
}

std::string MeshCheck::summary() const {
    std::ostringstream os;
    auto line = [&os](std::size_t count, const char* what) {
        if (count) os << count << ' ' << what << '\n';
    };
    line(outOfRange, "triangle(s) with a vertex index out of range");
    line(repeatedVertex, "triangle(s) using one vertex twice");
    line(inverted, "inverted (clockwise) triangle(s)");
    line(degenerate, "degenerate (zero-area) triangle(s)");
    line(nonManifoldEdges, "non-manifold or inconsistently oriented edge(s)");
    line(unreferenced, "unreferenced vertex(es)");
    line(badAttributes, "attribute array of the wrong size");
    line(badEdges, "constrained edge(s) with a bad vertex index");
    if (!firstBadTriangles.empty()) {
        os << "first bad triangles:";
        for (auto t : firstBadTriangles) os << ' ' << t;
        os << '\n';
    }
    return os.str();
}

void validateMesh(const TriMesh& mesh, const std::string& what, bool allowUnreferenced) {
    MeshCheck c = checkMesh(mesh);
    if (allowUnreferenced) c.unreferenced = 0;
    if (c.ok()) return;
    std::string s = c.summary();
    std::replace(s.begin(), s.end(), '\n', ';');
    if (!s.empty() && s.back() == ';') s.pop_back();
    throw InputError(what + ": invalid mesh: " + s);
}

}  // namespace riemesh::core
