#include "riemesh/refine/conforming_triangulation.hpp"

#include "riemesh/core/error.hpp"
#include "riemesh/core/internal/predicates.hpp"

#include "cdt_faces.hpp"

#include <algorithm>
#include <array>
#include <deque>
#include <string>
#include <unordered_map>

namespace riemesh::refine {

using core::InputError;
using core::Point2;
using core::Tensor2;

namespace {

using cdt2::CDT;
using cdt2::markFaces;

/// Triangles with adjacency for Lawson flips (edge i of a triangle is opposite corner i).
struct FlipMesh {
    std::vector<std::array<int, 3>> tri;
    std::vector<std::array<int, 3>> adj;     ///< neighbour across edge i, -1 none
    std::vector<std::array<bool, 3>> fixed;  ///< edge i constrained
    const std::vector<Point2>* pos = nullptr;
    const std::vector<Tensor2>* m = nullptr;

    static int nx(int i) { return i == 2 ? 0 : i + 1; }
    static int pv(int i) { return i == 0 ? 2 : i - 1; }
    int mirror(int t, int i) const {
        const int u = adj[std::size_t(t)][std::size_t(i)];
        for (int j = 0; j < 3; ++j)
            if (adj[std::size_t(u)][std::size_t(j)] == t) return j;
        return -1;
    }
    /// True when the edge opposite corner i of t should flip (and may).
    bool wantsFlip(int t, int i) const {
        const int u = adj[std::size_t(t)][std::size_t(i)];
        if (u < 0 || fixed[std::size_t(t)][std::size_t(i)]) return false;
        const int j = mirror(t, i);
        const auto& T = tri[std::size_t(t)];
        const int a = T[std::size_t(i)], b = T[std::size_t(nx(i))], c = T[std::size_t(pv(i))];
        const int d = tri[std::size_t(u)][std::size_t(j)];
        const auto& P = *pos;
        if (core::orient2d(P[a], P[b], P[d]) <= 0 || core::orient2d(P[d], P[c], P[a]) <= 0) return false;
        const Tensor2 M = ((*m)[a] + (*m)[b] + (*m)[c] + (*m)[d]) * 0.25;
        return core::internal::metricInCircle(P[a], P[b], P[c], P[d], M).sign() == core::internal::Sign::Positive;
    }
    /// Flips edge opposite corner i of t; new triangles (a, b, d) in t and (d, c, a) in u.
    void flip(int t, int i, std::vector<std::pair<int, int>>& stack) {
        const int u = adj[std::size_t(t)][std::size_t(i)], j = mirror(t, i);
        const auto T = tri[std::size_t(t)], U = tri[std::size_t(u)];
        const int a = T[std::size_t(i)], b = T[std::size_t(nx(i))], c = T[std::size_t(pv(i))];
        const int d = U[std::size_t(j)];
        const int nB = adj[std::size_t(t)][std::size_t(nx(i))], nC = adj[std::size_t(t)][std::size_t(pv(i))];
        const bool fB = fixed[std::size_t(t)][std::size_t(nx(i))], fC = fixed[std::size_t(t)][std::size_t(pv(i))];
        const int mC = adj[std::size_t(u)][std::size_t(nx(j))], mB = adj[std::size_t(u)][std::size_t(pv(j))];
        const bool gC = fixed[std::size_t(u)][std::size_t(nx(j))], gB = fixed[std::size_t(u)][std::size_t(pv(j))];
        tri[std::size_t(t)] = {a, b, d};
        adj[std::size_t(t)] = {mC, u, nC};
        fixed[std::size_t(t)] = {gC, false, fC};
        tri[std::size_t(u)] = {d, c, a};
        adj[std::size_t(u)] = {nB, t, mB};
        fixed[std::size_t(u)] = {fB, false, gB};
        auto relink = [&](int n, int from, int to) {
            if (n < 0) return;
            for (auto& x : adj[std::size_t(n)])
                if (x == from) x = to;
        };
        relink(mC, u, t);
        relink(nB, t, u);
        stack.insert(stack.end(), {{t, 0}, {t, 2}, {u, 0}, {u, 2}});
    }
};

/// Lawson flips toward the metric Delaunay criterion; returns the number of flips.
std::size_t metricFlips(FlipMesh& fm, std::size_t budget, bool& budgetReached) {
    std::vector<std::pair<int, int>> stack;
    for (int t = 0; t < int(fm.tri.size()); ++t)
        for (int i = 0; i < 3; ++i) stack.push_back({t, i});
    std::size_t flips = 0;
    budgetReached = false;
    while (!stack.empty()) {
        auto [t, i] = stack.back();
        stack.pop_back();
        if (!fm.wantsFlip(t, i)) continue;
        if (flips >= budget) {
            budgetReached = true;
            break;
        }
        fm.flip(t, i, stack);
        ++flips;
    }
    return flips;
}

}  // namespace

ConformingTriangulationResult conformingTriangulation(const core::Domain& domain, const std::vector<MeshPoint>& points,
                                                      const std::vector<SubCurve>& subCurves,
                                                      const ConformingTriangulationOptions& options) {
    if (!options.mapTensor.isSPD()) throw InputError("conforming triangulation: the map tensor is not SPD");
    const Tensor2 A = options.mapTensor.sqrt();
    std::vector<std::pair<cdt2::K::Point_2, int>> input;
    input.reserve(points.size());
    for (std::size_t k = 0; k < points.size(); ++k) {
        const Point2 q = A.apply(points[k].position);
        input.push_back({cdt2::K::Point_2(q.x(), q.y()), int(k)});
    }
    CDT cdt;
    cdt.insert(input.begin(), input.end());
    std::vector<CDT::Vertex_handle> handle(points.size());
    ConformingTriangulationResult res;
    for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) handle[std::size_t(v->info())] = v;
    for (auto& h : handle)
        if (h == CDT::Vertex_handle()) ++res.duplicates;
    for (const SubCurve& c : subCurves) {
        if (c.a < 0 || c.b < 0 || std::size_t(c.a) >= points.size() || std::size_t(c.b) >= points.size())
            throw InputError("conforming triangulation: sub-curve of segment " + std::to_string(c.segment) +
                             " uses a point out of range");
        if (handle[std::size_t(c.a)] == CDT::Vertex_handle() || handle[std::size_t(c.b)] == CDT::Vertex_handle())
            continue;
        cdt.insert_constraint(handle[std::size_t(c.a)], handle[std::size_t(c.b)]);
    }
    markFaces(cdt, domain, subCurves, handle);

    core::TriMesh& mesh = res.mesh;
    mesh.vertices.resize(points.size());
    for (std::size_t k = 0; k < points.size(); ++k) mesh.vertices[k] = points[k].position;
    // Handles of merged duplicates may come back: map CGAL vertices to their own info index.
    FlipMesh fm;
    std::unordered_map<const void*, int> faceIndex;
    std::vector<CDT::Face_handle> faces;
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
        if (f->info() < 0) continue;
        faceIndex[&*f] = int(faces.size());
        faces.push_back(f);
        res.triangleFaces.push_back(f->info());
        fm.tri.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
    }
    fm.adj.resize(faces.size());
    fm.fixed.resize(faces.size());
    for (std::size_t t = 0; t < faces.size(); ++t)
        for (int i = 0; i < 3; ++i) {
            auto it = faceIndex.find(&*faces[t]->neighbor(i));
            fm.adj[t][std::size_t(i)] = it == faceIndex.end() ? -1 : it->second;
            fm.fixed[t][std::size_t(i)] = cdt.is_constrained(CDT::Edge(faces[t], i));
        }
    if (options.metric && options.metricFlips) {
        std::vector<Tensor2> m(points.size());
        for (std::size_t k = 0; k < points.size(); ++k) m[k] = options.metric->at(points[k].position);
        fm.pos = &mesh.vertices;
        fm.m = &m;
        const auto budget = std::size_t(options.maxFlipsPerTriangle * double(fm.tri.size())) + 16;
        res.flips = metricFlips(fm, budget, res.flipBudgetReached);
    }
    mesh.triangles = std::move(fm.tri);
    if (!domain.data().regions.empty())
        for (int f : res.triangleFaces) mesh.triangleAttributes.push_back(domain.faceAttribute(f));
    mesh.vertexMarkers.assign(points.size(), 0);
    const auto& segs = domain.segments();
    for (const SubCurve& c : subCurves) {
        const int marker = segs[std::size_t(c.segment)].marker != 0 ? segs[std::size_t(c.segment)].marker : 1;
        mesh.edges.push_back(core::ConstrainedEdge{c.a, c.b, marker});
        mesh.vertexMarkers[std::size_t(c.a)] = mesh.vertexMarkers[std::size_t(c.b)] = marker;
    }
    // Input vertex markers go to the input vertices (point index = vertex index for Corner points).
    const auto& vm = domain.data().vertexMarkers;
    for (std::size_t k = 0; k < points.size(); ++k)
        if (points[k].kind == PointKind::Corner && points[k].segment >= 0 &&
            std::size_t(points[k].segment) < vm.size() && vm[std::size_t(points[k].segment)] != 0)
            mesh.vertexMarkers[k] = vm[std::size_t(points[k].segment)];
    return res;
}

void labelTriangles(const core::Domain& domain, core::TriMesh& mesh) {
    mesh.triangleAttributes.clear();
    if (domain.data().regions.empty()) return;
    mesh.triangleAttributes.reserve(mesh.triangles.size());
    for (const auto& T : mesh.triangles) {
        const Point2 g =
            (mesh.vertices[std::size_t(T[0])] + mesh.vertices[std::size_t(T[1])] + mesh.vertices[std::size_t(T[2])]) /
            3.0;
        const int f = domain.faceAt(g);
        mesh.triangleAttributes.push_back(f >= 0 ? domain.faceAttribute(f) : 0.0);
    }
}

core::TriMesh compactMesh(const core::TriMesh& mesh) {
    std::vector<int> remap(mesh.vertices.size(), -1);
    for (const auto& t : mesh.triangles)
        for (int v : t) remap[std::size_t(v)] = 0;
    core::TriMesh out;
    out.attributeCount = mesh.attributeCount;
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
        if (remap[v] < 0) continue;
        remap[v] = int(out.vertices.size());
        out.vertices.push_back(mesh.vertices[v]);
        if (!mesh.vertexMarkers.empty()) out.vertexMarkers.push_back(mesh.vertexMarkers[v]);
        for (int k = 0; k < mesh.attributeCount; ++k) out.attributes.push_back(mesh.attribute(v, k));
    }
    for (const auto& t : mesh.triangles)
        out.triangles.push_back({remap[std::size_t(t[0])], remap[std::size_t(t[1])], remap[std::size_t(t[2])]});
    out.triangleAttributes = mesh.triangleAttributes;
    for (const auto& e : mesh.edges)
        if (remap[std::size_t(e.a)] >= 0 && remap[std::size_t(e.b)] >= 0)
            out.edges.push_back({remap[std::size_t(e.a)], remap[std::size_t(e.b)], e.marker});
    return out;
}

}  // namespace riemesh::refine
