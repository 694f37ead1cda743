#include "riemesh/refine/mesh_topology.hpp"

#include "riemesh/core/error.hpp"
#include "riemesh/core/mesh_quality.hpp"
#include "test_meshes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <tuple>
#include <utility>
#include <vector>

using namespace riemesh;
using namespace riemesh::refine;
using core::Point2;

namespace {

/// Every live half-edge's twin points back and runs the other way; every corner of a live
/// triangle is a live vertex, and every live vertex's handle is a half-edge of a live triangle
/// that starts at it (the boundary one when the vertex is on the boundary).
void expectConsistent(const HalfEdgeMesh& m) {
    std::vector<char> onBoundary(std::size_t(m.vertexSlots()), 0);
    for (int h = 0; h < 3 * m.triangleSlots(); ++h) {
        if (!m.triangleAlive(h / 3)) continue;
        ASSERT_TRUE(m.vertexAlive(m.origin(h))) << "triangle " << h / 3 << " uses a dead vertex";
        const int g = m.twin(h);
        if (g < 0) onBoundary[std::size_t(m.origin(h))] = 1;
        if (g < 0) continue;
        ASSERT_TRUE(m.triangleAlive(g / 3));
        EXPECT_EQ(m.twin(g), h);
        EXPECT_EQ(m.origin(g), m.target(h));
        EXPECT_EQ(m.target(g), m.origin(h));
    }
    std::size_t incident = 0;
    for (int v = 0; v < m.vertexSlots(); ++v) {
        if (!m.vertexAlive(v)) continue;
        ASSERT_TRUE(m.triangleAlive(m.outgoing(v) / 3)) << "vertex " << v << ": handle in a deleted triangle";
        ASSERT_EQ(m.origin(m.outgoing(v)), v);
        EXPECT_EQ(m.onBoundary(v), onBoundary[std::size_t(v)] != 0) << "vertex " << v;
        m.forEachOutgoing(v, [&](int) { ++incident; });
    }
    EXPECT_EQ(incident, 3 * m.liveTriangles());  // every triangle reached from each corner once
    EXPECT_TRUE(core::checkMesh(m.toTriMesh()).ok()) << core::checkMesh(m.toTriMesh()).summary();
}

/// True when moving v onto w keeps every triangle around v that does not contain w positive.
bool collapseKeepsOrientation(const HalfEdgeMesh& m, int v, int w) {
    bool ok = true;
    m.forEachOutgoing(v, [&](int h) {
        const int b = m.target(h), c = m.target(HalfEdgeMesh::next(h));
        if (b != w && c != w && core::orient2d(m.position(w), m.position(b), m.position(c)) <= 0) ok = false;
    });
    return ok;
}

/// Collapses up to `most` edges (each non-corner vertex onto its first neighbour that allows it
/// without inverting a triangle); returns how many.
int collapseSome(HalfEdgeMesh& m, int most) {
    int collapses = 0;
    for (int v = 0; v < m.vertexSlots() && collapses < most; ++v) {
        if (!m.vertexAlive(v) || m.kind(v) == VertexKind::Corner) continue;
        for (int w : m.neighbourVertices(v))
            if (m.collapseAllowed(v, w) && collapseKeepsOrientation(m, v, w) && m.collapse(v, w, m.position(w))) {
                ++collapses;
                break;
            }
    }
    return collapses;
}

int countKind(const HalfEdgeMesh& m, VertexKind k) {
    int n = 0;
    for (int v = 0; v < m.vertexSlots(); ++v) n += m.vertexAlive(v) && m.kind(v) == k;
    return n;
}

}  // namespace

TEST(MeshTopology, ClassifiesCornersCurvesAndInterior) {
    const core::TriMesh sq = testmesh::squareWithHole(6, 0.3, 0.7);
    HalfEdgeMesh m(sq);
    expectConsistent(m);
    EXPECT_EQ(countKind(m, VertexKind::Corner), 8);  // 4 outer + 4 hole corners
    EXPECT_EQ(m.curves().size(), 8u);                // one straight curve per side
    const HalfEdgeMesh ring(testmesh::annulus(3, 24, 0.5, 1.0));
    EXPECT_EQ(countKind(ring, VertexKind::Corner), 0);  // turns of 15 degrees < 30
    ASSERT_EQ(ring.curves().size(), 2u);
    EXPECT_TRUE(ring.curves()[0].closed);
    TopologyOptions sharp;
    sharp.cornerAngleDeg = 10;
    EXPECT_EQ(countKind(HalfEdgeMesh(testmesh::annulus(3, 24, 0.5, 1.0), sharp), VertexKind::Corner), 48);
}

TEST(MeshTopology, FixedVerticesAreCorners) {
    TopologyOptions o;
    o.fixedVertices = {0, 5, 30, -1, 1000};  // two inner-circle vertices, an interior one, two out of range
    const HalfEdgeMesh ring(testmesh::annulus(3, 24, 0.5, 1.0), o);
    EXPECT_EQ(ring.kind(0), VertexKind::Corner);
    EXPECT_EQ(ring.kind(5), VertexKind::Corner);
    EXPECT_EQ(ring.kind(30), VertexKind::Corner);  // a free point: never moved, never removed
    EXPECT_EQ(countKind(ring, VertexKind::Corner), 3);
    ASSERT_EQ(ring.curves().size(), 3u);  // the inner circle cut in two open curves, the outer one closed
    int closed = 0;
    for (const ConstraintCurve& c : ring.curves()) closed += c.closed;
    EXPECT_EQ(closed, 1);
}

TEST(MeshTopology, MarkerChangesMakeCorners) {
    core::TriMesh m = testmesh::squareWithHole(4, 2, 3);  // no hole: a 4 x 4 grid
    // List the bottom side's edges with two markers: the vertex between them becomes a corner.
    m.edges = {{0, 1, 1}, {1, 2, 1}, {2, 3, 2}, {3, 4, 2}};
    HalfEdgeMesh he(m);
    EXPECT_EQ(he.kind(2), VertexKind::Corner);
    EXPECT_EQ(he.kind(1), VertexKind::Curve);
    const core::TriMesh back = he.toTriMesh();
    EXPECT_EQ(back.edges.size(), 4u);
}

TEST(MeshTopology, FlipSplitCollapseKeepTheStructureConsistent) {
    const core::TriMesh start = testmesh::squareWithHole(6, 0.3, 0.7);
    HalfEdgeMesh m(start);
    int flips = 0, splits = 0, collapses = 0;
    for (int h = 0; h < 3 * m.triangleSlots() && flips < 10; ++h)
        if (m.triangleAlive(h / 3) && m.canFlip(h) && m.flip(h)) ++flips;
    expectConsistent(m);
    std::size_t expected = m.liveTriangles();
    for (int h = 0; h < 3 * m.triangleSlots() && splits < 20; h += 7) {
        if (!m.triangleAlive(h / 3)) continue;
        expected += m.twin(h) < 0 ? 1 : 2;  // a boundary split adds one triangle, an interior one two
        m.split(h, 0.5 * (m.position(m.origin(h)) + m.position(m.target(h))));
        ++splits;
    }
    expectConsistent(m);
    EXPECT_EQ(m.liveTriangles(), expected);
    collapses = collapseSome(m, 10);
    EXPECT_GT(collapses, 0);
    expectConsistent(m);
    // Boundary still made of the hole and the outer square: corners are all there.
    EXPECT_EQ(countKind(m, VertexKind::Corner), 8);
}

TEST(MeshTopology, CollapsingABoundaryEarKeepsTheApexHandle) {
    // A square fanned around its centre m, with an ear (c, a, b) hanging below its bottom side:
    // a turns by about 11 degrees, a curve vertex with a single triangle. Collapsing a into b
    // (or into c) deletes that triangle, and c's handle (its boundary half-edge c -> a), the
    // apex's or the kept vertex's, must move to the new boundary edge c - b: it once stayed in
    // the deleted slot.
    core::TriMesh ear;
    ear.vertices = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}, {0.5, -0.05}};
    const int c = 0, b = 1, a = 5;
    ear.triangles = {{c, a, b}, {c, b, 4}, {b, 2, 4}, {2, 3, 4}, {3, c, 4}};
    for (const auto& [from, to] : {std::pair(a, b), std::pair(a, c)}) {
        HalfEdgeMesh m(ear);
        ASSERT_EQ(m.kind(a), VertexKind::Curve);
        ASSERT_EQ(m.kind(c), VertexKind::Corner);
        ASSERT_TRUE(m.collapse(from, to, m.position(to)));
        expectConsistent(m);
        EXPECT_EQ(m.liveTriangles(), 4u);
        const int kept = from == a && to == b ? c : b;  // the apex of the deleted ear
        EXPECT_TRUE(m.onBoundary(kept));
        EXPECT_EQ(m.valence(kept), 3);
        EXPECT_NE(m.constraint(c, b), nullptr);  // the ear's two boundary edges became c - b
        const core::TriMesh back = m.toTriMesh();
        EXPECT_EQ(back.vertices.size(), 5u);
        EXPECT_TRUE(core::checkMesh(back).ok()) << core::checkMesh(back).summary();
    }
}

TEST(MeshTopology, EveryEditOfARandomSequenceKeepsTheStructureConsistent) {
    // Random flips, splits and collapses on an annulus, the structure checked after each edit:
    // the collapses thin it out until boundary ears appear and are collapsed too.
    HalfEdgeMesh m(testmesh::annulus(2, 24, 0.5, 1.0));
    std::mt19937 rng(7);
    int ears = 0, collapses = 0;
    for (int step = 0; step < 3000 && m.liveTriangles() > 12; ++step) {
        const int v = int(rng() % unsigned(m.vertexSlots()));
        if (!m.vertexAlive(v)) continue;
        const std::vector<int> around = m.neighbourVertices(v);
        const int w = around[rng() % around.size()];
        if (step % 5 == 0) {
            const int h = m.findHalfEdge(v, w);
            if (h >= 0 && m.canFlip(h)) m.flip(h);
        } else if (step % 5 == 1) {
            const int h = m.findHalfEdge(v, w);
            if (h >= 0) m.split(h, 0.5 * (m.position(v) + m.position(w)));
        } else if (m.collapseAllowed(v, w) && collapseKeepsOrientation(m, v, w)) {
            const bool ear = m.valence(v) == 2;
            ASSERT_TRUE(m.collapse(v, w, m.position(w)));
            ears += ear;
            ++collapses;
        }
        expectConsistent(m);
        if (HasFatalFailure()) return;
    }
    EXPECT_GT(collapses, 100);
    EXPECT_GT(ears, 0);
}

TEST(MeshTopology, SplitOfABoundaryEdgeStaysOnTheCurve) {
    const core::TriMesh ring = testmesh::annulus(2, 16, 0.5, 1.0);
    HalfEdgeMesh m(ring);
    int h = 0;
    while (m.twin(h) >= 0) ++h;
    const Point2 a = m.position(m.origin(h)), b = m.position(m.target(h));
    const int v = m.split(h, {5, 5});  // a free position is ignored on a curve
    EXPECT_EQ(m.kind(v), VertexKind::Curve);
    EXPECT_NEAR((m.position(v) - 0.5 * (a + b)).norm(), 0, 1e-12);  // the chord is the curve
    const auto n = m.curveNeighbours(v);
    EXPECT_GE(n.second, 0);
    EXPECT_LT(n.dsFirst * n.dsSecond, 0);  // one neighbour on each side
    expectConsistent(m);
}

TEST(MeshTopology, RejectsNonManifoldVerticesAndBadMeshes) {
    core::TriMesh bow;  // two triangles sharing only vertex 0
    bow.vertices = {{0, 0}, {1, 0}, {1, 1}, {-1, 0}, {-1, -1}};
    bow.triangles = {{0, 1, 2}, {0, 3, 4}};
    EXPECT_THROW(HalfEdgeMesh{bow}, core::InputError);
    core::TriMesh bad = testmesh::latticeSquare(3);
    bad.triangles[0][0] = 999;
    EXPECT_THROW(HalfEdgeMesh{bad}, core::InputError);
    core::TriMesh unknownEdge = testmesh::latticeSquare(3);
    unknownEdge.edges = {{0, int(unknownEdge.vertices.size()) - 1, 1}};
    EXPECT_THROW(HalfEdgeMesh{unknownEdge}, core::InputError);
}

// The cached vertex tensors and edge lengths follow the vertices: a moved vertex is looked up
// again, an edge whose end moved is measured again, and forgetMetric() picks up a metric that
// changed in place.
TEST(MeshTopology, MetricCacheFollowsMovesAndForget) {
    core::GridGeometry g;
    g.width = g.height = 11;
    g.spacing = 0.1;
    core::Grid2<core::Tensor2> t(g);
    for (int r = 0; r < g.height; ++r)
        for (int c = 0; c < g.width; ++c) {
            const double w = 1 + g.position(r, c).x();
            t(r, c) = core::Tensor2(w * w, 0, 1);
        }
    core::MetricField metric(std::move(t));
    core::TriMesh mesh;
    mesh.vertices = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}};
    mesh.triangles = {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
    HalfEdgeMesh m(mesh);
    const int h = m.findHalfEdge(0, 4) >= 0 ? m.findHalfEdge(0, 4) : m.findHalfEdge(4, 0);
    ASSERT_GE(h, 0);
    EXPECT_NEAR(m.vertexMetric(4, metric).m11, 2.25, 1e-12);
    EXPECT_DOUBLE_EQ(m.edgeLength(h, metric, 4), core::integratedLength(metric, {0, 0}, {0.5, 0.5}, 4));
    m.setPosition(4, {0.7, 0.4});
    EXPECT_NEAR(m.vertexMetric(4, metric).m11, 1.7 * 1.7, 1e-12);
    EXPECT_DOUBLE_EQ(m.edgeLength(h, metric, 4), core::integratedLength(metric, {0, 0}, {0.7, 0.4}, 4));
    EXPECT_DOUBLE_EQ(m.edgeLength(h, metric, 2), core::integratedLength(metric, {0, 0}, {0.7, 0.4}, 2));
    for (std::size_t k = 0; k < metric.tensors().size(); ++k) metric.tensors()[k] = core::Tensor2(9, 0, 9);
    m.forgetMetric();
    EXPECT_DOUBLE_EQ(m.vertexMetric(4, metric).m11, 9);
    EXPECT_NEAR(m.edgeLength(h, metric, 4), 3 * std::hypot(0.7, 0.4), 1e-12);
}

namespace {

using PointKey = std::pair<double, double>;
PointKey keyOf(const Point2& p) { return {p.x(), p.y()}; }

/// Everything renumberSpatially() must keep, by position (independent of the numbering): each
/// triangle as its corners from the smallest, in its own (counter-clockwise) order; each
/// constrained edge with marker, listing, curve and the curve parameter at each end; each
/// vertex's kind, marker, attributes and curve neighbours' offsets.
struct MeshByPosition {
    std::set<std::array<PointKey, 3>> triangles;
    std::set<std::tuple<PointKey, PointKey, int, bool, int, double, double>> constraints;
    std::map<PointKey, std::tuple<VertexKind, int, std::vector<double>, double, double>> vertices;
};

MeshByPosition byPosition(const HalfEdgeMesh& m) {
    MeshByPosition r;
    for (int t = 0; t < m.triangleSlots(); ++t) {
        if (!m.triangleAlive(t)) continue;
        std::array<PointKey, 3> c;
        for (int k = 0; k < 3; ++k) c[std::size_t(k)] = keyOf(m.position(m.triangle(t)[std::size_t(k)]));
        std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
        r.triangles.insert(c);
    }
    const core::TriMesh out = m.toTriMesh();
    for (int v = 0; v < m.vertexSlots(); ++v) {
        if (!m.vertexAlive(v)) continue;
        for (int w : m.neighbourVertices(v))
            if (const ConstraintInfo* c = m.constraint(v, w); c && keyOf(m.position(v)) < keyOf(m.position(w)))
                r.constraints.insert({keyOf(m.position(v)), keyOf(m.position(w)), c->marker, c->listed, c->curve,
                                      v < w ? c->sLow : c->sHigh, v < w ? c->sHigh : c->sLow});
        const HalfEdgeMesh::CurveNeighbours n = m.curveNeighbours(v);
        r.vertices[keyOf(m.position(v))] = {m.kind(v), 0, {}, n.dsFirst + n.dsSecond, n.s};
    }
    for (std::size_t v = 0; v < out.vertices.size(); ++v) {
        auto& [kind, marker, attributes, ds, s] = r.vertices.at(keyOf(out.vertices[v]));
        marker = out.vertexMarkers.empty() ? 0 : out.vertexMarkers[v];
        for (int k = 0; k < out.attributeCount; ++k)
            attributes.push_back(out.attributes[v * std::size_t(out.attributeCount) + std::size_t(k)]);
    }
    return r;
}

bool sameMesh(const MeshByPosition& a, const MeshByPosition& b) {
    return a.triangles == b.triangles && a.constraints == b.constraints && a.vertices == b.vertices;
}

}  // namespace

// Renumbering after edits (deleted slots, added vertices, a slid curve vertex) keeps every
// triangle, orientation, constraint, curve parameter, kind, marker and attribute; the returned
// map carries every position; a second renumbering changes nothing.
TEST(MeshTopology, RenumberSpatiallyKeepsTheMesh) {
    core::TriMesh start = testmesh::squareWithHole(8, 0.25, 0.75);
    start.attributeCount = 1;
    start.vertexMarkers.assign(start.vertices.size(), 0);
    for (std::size_t v = 0; v < start.vertices.size(); ++v) {
        start.attributes.push_back(start.vertices[v].x() + 3 * start.vertices[v].y());
        start.vertexMarkers[v] = int(v % 3);
    }
    start.edges = {{start.triangles[5][0], start.triangles[5][1], 7}};  // one listed edge with a marker
    HalfEdgeMesh m(start);
    for (int h = 0, splits = 0; h < 3 * m.triangleSlots() && splits < 25; h += 5)
        if (m.triangleAlive(h / 3)) m.split(h, 0.5 * (m.position(m.origin(h)) + m.position(m.target(h)))), ++splits;
    ASSERT_GT(collapseSome(m, 8), 0);
    for (int v = 0; v < m.vertexSlots(); ++v)
        if (m.vertexAlive(v) && m.kind(v) == VertexKind::Curve && m.curveNeighbours(v).second >= 0) {
            m.slideOnCurve(v, 0.3 * m.curveNeighbours(v).dsFirst);
            break;
        }
    const MeshByPosition before = byPosition(m);
    std::vector<Point2> positions(std::size_t(m.vertexSlots()));
    for (int v = 0; v < m.vertexSlots(); ++v) positions[std::size_t(v)] = m.position(v);
    const std::size_t live = m.liveTriangles();
    const std::vector<int> map = m.renumberSpatially();
    ASSERT_EQ(map.size(), positions.size());
    for (std::size_t v = 0; v < map.size(); ++v) {
        if (map[v] >= 0) {
            EXPECT_EQ(m.position(map[v]), positions[v]);
        }
    }
    EXPECT_EQ(std::size_t(m.triangleSlots()), live);  // deleted slots dropped
    expectConsistent(m);
    EXPECT_TRUE(sameMesh(byPosition(m), before));
    std::vector<std::array<int, 3>> triangles;
    for (int t = 0; t < m.triangleSlots(); ++t) triangles.push_back(m.triangle(t));
    const std::vector<int> again = m.renumberSpatially();
    for (std::size_t v = 0; v < again.size(); ++v) EXPECT_EQ(again[v], int(v));
    for (int t = 0; t < m.triangleSlots(); ++t) EXPECT_EQ(m.triangle(t), triangles[std::size_t(t)]);
}

// After renumbering a shuffled lattice, consecutive vertex slots are near in space (a Hilbert
// curve steps between neighbouring cells), and the edge lengths cached before are kept (a
// metric changed in place without forgetMetric() still gives the old lengths).
TEST(MeshTopology, RenumberSpatiallyOrdersByPositionAndKeepsCaches) {
    core::TriMesh mesh = testmesh::latticeSquare(24);
    std::vector<int> perm(mesh.vertices.size());
    for (std::size_t v = 0; v < perm.size(); ++v) perm[v] = int(v);
    std::shuffle(perm.begin(), perm.end(), std::mt19937(7));
    std::vector<Point2> shuffled(mesh.vertices.size());
    for (std::size_t v = 0; v < perm.size(); ++v) shuffled[std::size_t(perm[v])] = mesh.vertices[v];
    mesh.vertices = shuffled;
    for (auto& t : mesh.triangles)
        for (int& v : t) v = perm[std::size_t(v)];
    HalfEdgeMesh m(mesh);
    const auto walk = [&] {
        double sum = 0;
        for (int v = 0; v + 1 < m.vertexSlots(); ++v) sum += (m.position(v + 1) - m.position(v)).norm();
        return sum;
    };
    core::GridGeometry g;
    g.width = g.height = 3;
    g.spacing = 0.5;
    core::Grid2<core::Tensor2> grid(g);
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) grid(r, c) = core::Tensor2(4 + r, c, 4 + c);
    core::MetricField metric(std::move(grid));
    std::map<std::pair<PointKey, PointKey>, double> lengths;
    for (int h = 0; h < 3 * m.triangleSlots(); ++h)
        lengths[{keyOf(m.position(m.origin(h))), keyOf(m.position(m.target(h)))}] = m.edgeLength(h, metric, 3);
    EXPECT_GT(walk(), 0.3 * m.vertexSlots());  // shuffled: about a third of the square per step
    m.renumberSpatially();
    EXPECT_LT(walk(), 2.0 * m.vertexSlots() / 24);  // within two lattice spacings per step on average
    for (std::size_t k = 0; k < metric.tensors().size(); ++k) metric.tensors()[k] = core::Tensor2(9, 0, 9);
    for (int h = 0; h < 3 * m.triangleSlots(); ++h)
        EXPECT_EQ(m.edgeLength(h, metric, 3),
                  lengths.at({keyOf(m.position(m.origin(h))), keyOf(m.position(m.target(h)))}));
}
