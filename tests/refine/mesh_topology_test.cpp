#include "riemesh/refine/mesh_topology.hpp"

#include "riemesh/core/error.hpp"
#include "riemesh/core/mesh_quality.hpp"
#include "test_meshes.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace riemesh;
using namespace riemesh::refine;
using core::Point2;

namespace {

/// Every live half-edge's twin points back and runs the other way; every live vertex's
/// handle starts at it (and is on the boundary when the vertex is).
void expectConsistent(const HalfEdgeMesh& m) {
    for (int h = 0; h < 3 * m.triangleSlots(); ++h) {
        if (!m.triangleAlive(h / 3)) continue;
        const int g = m.twin(h);
        if (g < 0) continue;
        ASSERT_TRUE(m.triangleAlive(g / 3));
        EXPECT_EQ(m.twin(g), h);
        EXPECT_EQ(m.origin(g), m.target(h));
        EXPECT_EQ(m.target(g), m.origin(h));
    }
    std::size_t incident = 0;
    for (int v = 0; v < m.vertexSlots(); ++v) {
        if (!m.vertexAlive(v)) continue;
        EXPECT_EQ(m.origin(m.outgoing(v)), v);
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
    for (int v = 0; v < m.vertexSlots() && collapses < 10; ++v) {
        if (!m.vertexAlive(v) || m.kind(v) == VertexKind::Corner) continue;
        for (int w : m.neighbourVertices(v))
            if (m.collapseAllowed(v, w) && collapseKeepsOrientation(m, v, w) && m.collapse(v, w, m.position(w))) {
                ++collapses;
                break;
            }
    }
    EXPECT_GT(collapses, 0);
    expectConsistent(m);
    // Boundary still made of the hole and the outer square: corners are all there.
    EXPECT_EQ(countKind(m, VertexKind::Corner), 8);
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
