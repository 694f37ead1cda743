// Meshing whole planar straight-line graphs (domain_mesher.hpp on a core::Domain with interior
// interfaces, open polylines, free points, regions and holes): every segment is a union of mesh
// edges with triangles on the side(s) the domain lies on, every free point is a vertex, the
// regional attributes and areas follow the faces, markers land on the right edges, and the angle
// bound holds everywhere (an open polyline's end is not a small angle).

#include "riemesh/refine/domain_mesher.hpp"

#include "riemesh/core/error.hpp"
#include "riemesh/refine/boundary_sampling.hpp"
#include "riemesh/refine/conforming_triangulation.hpp"

#include "domain_fixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

using namespace riemesh;
using namespace dtest;
using core::PolyData;

namespace {

/// Square [0,4]^2 (markers 1) split at x = 2 by an interface (marker 5, through (2,1) and (2,3));
/// an open crack from the left side into the left face (marker 6) and one fully inside it
/// (marker 7); a square hole [2.8,3.2] x [0.8,1.2] in the right face (marker 8); free points in
/// the right face, one 0.05 from the interface; regions: left attribute 1, right attribute 2 with
/// max area 0.05.
PolyData testPslg() {
    PolyData d;
    d.vertices = {{0, 0},     {2, 0},      {4, 0},     {4, 4},     {2, 4}, {0, 4},  // 0-5 outline
                  {2, 1},     {2, 3},                                               // 6-7 interface
                  {0, 3},     {1, 3.5},                                             // 8-9 crack at the side
                  {0.5, 1.5}, {1.2, 1.9},  {1.5, 1.2},                              // 10-12 crack inside
                  {2.8, 0.8}, {3.2, 0.8},  {3.2, 1.2}, {2.8, 1.2},                  // 13-16 hole
                  {3.0, 3.0}, {2.05, 2.0}, {3.5, 2.2}};                             // 17-19 free points
    d.vertexMarkers.assign(d.vertices.size(), 0);
    d.vertexMarkers[17] = 42;
    d.segments = {{0, 1, 1},   {1, 2, 1},   {2, 3, 1},   {3, 4, 1},   {4, 5, 1},  {5, 8, 1},
                  {8, 0, 1},   {1, 6, 5},   {6, 7, 5},   {7, 4, 5},   {8, 9, 6},  {10, 11, 7},
                  {11, 12, 7}, {13, 16, 8}, {16, 15, 8}, {15, 14, 8}, {14, 13, 8}};
    d.segmentMarkers = true;
    d.holes = {{3.0, 1.0}};
    d.regions = {{{1.0, 0.5}, 1.0, -1}, {{3.0, 2.0}, 2.0, 0.05}};
    return d;
}

using EdgeUse = std::map<std::pair<int, int>, int>;

EdgeUse edgeUse(const core::TriMesh& m) {
    EdgeUse use;
    for (const auto& T : m.triangles)
        for (int k = 0; k < 3; ++k) ++use[{std::min(T[k], T[(k + 1) % 3]), std::max(T[k], T[(k + 1) % 3])}];
    return use;
}

/// Mesh vertices on segment s (relative tolerance 1e-12 off its line), by parameter.
std::vector<std::pair<double, int>> verticesOn(const Domain& dom, const core::TriMesh& m, std::size_t s) {
    const Point2& a = dom.vertices()[std::size_t(dom.segments()[s].a)];
    const Point2& b = dom.vertices()[std::size_t(dom.segments()[s].b)];
    const Point2 d = b - a;
    std::vector<std::pair<double, int>> on;
    for (std::size_t v = 0; v < m.vertices.size(); ++v) {
        const Point2 e = m.vertices[v] - a;
        const double t = e.dot(d) / d.squaredNorm();
        if (t < 0 || t > 1 || std::abs(e.x() * d.y() - e.y() * d.x()) > 1e-12 * d.squaredNorm()) continue;
        on.push_back({t, int(v)});
    }
    std::sort(on.begin(), on.end());
    return on;
}

/// Every segment, one by one, is a chain of mesh edges from its first vertex to its last, each
/// with triangles on both sides for an interior segment and on one for a boundary segment, and
/// each listed as a constrained edge with the segment's marker (1 when it has none).
void expectSegmentsAreMeshEdges(const Domain& dom, const core::TriMesh& m) {
    const EdgeUse use = edgeUse(m);
    std::map<std::pair<int, int>, int> constrained;
    for (const auto& e : m.edges) constrained[{std::min(e.a, e.b), std::max(e.a, e.b)}] = e.marker;
    std::size_t chained = 0;
    for (std::size_t s = 0; s < dom.segments().size(); ++s) {
        SCOPED_TRACE("segment " + std::to_string(s));
        const auto on = verticesOn(dom, m, s);
        ASSERT_GE(on.size(), 2u);
        EXPECT_EQ(m.vertices[std::size_t(on.front().second)], dom.vertices()[std::size_t(dom.segments()[s].a)]);
        EXPECT_EQ(m.vertices[std::size_t(on.back().second)], dom.vertices()[std::size_t(dom.segments()[s].b)]);
        const int sides = dom.segmentKind(s) == core::SegmentKind::Boundary ? 1 : 2;
        const int marker = dom.segments()[s].marker != 0 ? dom.segments()[s].marker : 1;
        for (std::size_t k = 0; k + 1 < on.size(); ++k) {
            const std::pair<int, int> e{std::min(on[k].second, on[k + 1].second),
                                        std::max(on[k].second, on[k + 1].second)};
            const auto it = use.find(e);
            ASSERT_NE(it, use.end()) << "no mesh edge between consecutive vertices " << e.first << ", " << e.second;
            EXPECT_EQ(it->second, sides);
            const auto c = constrained.find(e);
            ASSERT_NE(c, constrained.end()) << "edge " << e.first << "-" << e.second << " is not constrained";
            EXPECT_EQ(c->second, marker);
            ++chained;
        }
    }
    EXPECT_EQ(chained, m.edges.size());  // and no constrained edge lies on no segment
}

void expectFreePointsAreVertices(const Domain& dom, const core::TriMesh& m) {
    const std::set<std::pair<double, double>> verts = [&] {
        std::set<std::pair<double, double>> s;
        for (const Point2& p : m.vertices) s.insert({p.x(), p.y()});
        return s;
    }();
    for (int v : dom.freeVertices())
        EXPECT_TRUE(verts.count({dom.vertices()[std::size_t(v)].x(), dom.vertices()[std::size_t(v)].y()}))
            << "free vertex " << v << " is not a mesh vertex";
}

void expectMinAngle(const refine::DomainMeshResult& r, double deg) {
    for (std::size_t t = 0; t < r.mesh.triangles.size(); ++t)
        if (!r.nearSmallAngle[t]) {
            EXPECT_GE(minAngleDeg(r.mesh, t), deg - 1e-9) << "triangle " << t;
        }
}

/// Meshes `dom` Euclidean at min angle 28 and checks the graph's invariants and the bound.
refine::DomainMeshResult meshAt28(const Domain& dom) {
    refine::DomainMeshOptions o;
    o.minAngleDeg = 28;
    auto r = refine::meshDomain(dom, nullptr, o);
    EXPECT_EQ(r.stop, refine::RefinementStop::QualityReached);
    expectSegmentsAreMeshEdges(dom, r.mesh);
    expectFreePointsAreVertices(dom, r.mesh);
    expectMinAngle(r, 28);
    return r;
}

}  // namespace

TEST(PslgDomain, FacesSidesAndAnglesOfTheTestGraph) {
    const Domain dom(testPslg());
    ASSERT_EQ(dom.faces().size(), 2u);
    EXPECT_NEAR(dom.area(), 16 - 0.16, 1e-12);
    const int left = dom.faceAt({1, 0.5}), right = dom.faceAt({3, 2});
    ASSERT_GE(left, 0);
    ASSERT_GE(right, 0);
    EXPECT_NE(left, right);
    EXPECT_EQ(dom.faceAt({3, 1}), -1);  // the hole
    EXPECT_EQ(dom.faceAt({5, 1}), -1);
    EXPECT_EQ(dom.faceAttribute(left), 1.0);
    EXPECT_EQ(dom.faceAttribute(right), 2.0);
    EXPECT_EQ(dom.faceMaxArea(right), 0.05);
    EXPECT_NEAR(dom.faces()[std::size_t(left)].area, 8, 1e-12);
    EXPECT_NEAR(dom.faces()[std::size_t(right)].area, 8 - 0.16, 1e-12);
    EXPECT_EQ(dom.segmentKind(0), core::SegmentKind::Boundary);
    EXPECT_EQ(dom.segmentKind(8), core::SegmentKind::Interface);
    EXPECT_EQ(dom.segmentKind(10), core::SegmentKind::Open);
    EXPECT_EQ(dom.segmentKind(12), core::SegmentKind::Open);
    EXPECT_EQ(dom.segmentKind(13), core::SegmentKind::Boundary);
    const auto kinds = dom.segmentKindCounts();
    EXPECT_EQ(kinds[0], 11u);
    EXPECT_EQ(kinds[1], 3u);
    EXPECT_EQ(kinds[2], 3u);
    EXPECT_EQ(dom.freeVertices(), (std::vector<int>{17, 18, 19}));
    EXPECT_EQ(dom.loops().size(), 2u);
    EXPECT_EQ(dom.holeCount(), 1u);
    // The interface meets the outline at vertex 1 (degree 3): two angles of 90 degrees inside.
    // The crack at vertex 8 (degree 3): 63.43 and 116.57 degrees. Crack ends (degree 1): none.
    std::map<int, std::vector<double>> at;
    for (const auto& a : dom.angles()) at[a.vertex].push_back(a.angleDeg);
    for (auto& [v, list] : at) std::sort(list.begin(), list.end());
    ASSERT_EQ(at[1].size(), 2u);
    EXPECT_NEAR(at[1][0], 90, 1e-9);
    EXPECT_NEAR(at[1][1], 90, 1e-9);
    ASSERT_EQ(at[8].size(), 2u);
    EXPECT_NEAR(at[8][0], std::atan2(1.0, 0.5) * 180 / std::numbers::pi, 1e-9);
    EXPECT_EQ(at.count(9), 0u);
    EXPECT_EQ(at.count(10), 0u);
    ASSERT_EQ(at[11].size(), 2u);  // the inside crack's middle vertex: both sides, 360 degrees in all
    EXPECT_NEAR(at[11][0] + at[11][1], 360, 1e-9);
    // contains() and rasterize() agree and follow the faces.
    const GridGeometry g = square(-0.5, 4.5, 101);
    const auto mask = dom.rasterize(g);
    std::size_t disagree = 0;
    for (int i = 0; i < g.height; ++i)
        for (int j = 0; j < g.width; ++j) disagree += (mask(i, j) != 0) != dom.contains(g.position(i, j));
    EXPECT_LE(disagree, 2u);  // nodes exactly on a segment may go either way
}

TEST(PslgDomain, MeshConformsToEverySegmentAndRegion) {
    const Domain dom(testPslg());
    refine::DomainMeshOptions o;
    o.minAngleDeg = 28;
    o.targetEdge = 0.5;
    const auto r = refine::meshDomain(dom, nullptr, o);
    EXPECT_EQ(r.stop, refine::RefinementStop::QualityReached);
    const core::TriMesh& m = r.mesh;
    ASSERT_TRUE(core::checkMesh(m).ok()) << core::checkMesh(m).summary();
    expectSegmentsAreMeshEdges(dom, m);
    expectFreePointsAreVertices(dom, m);
    // No input angle is below 60 degrees (crack ends are none): nothing is exempt.
    for (char c : r.nearSmallAngle) EXPECT_EQ(c, 0);
    expectMinAngle(r, 28);
    // Attributes: left of the interface 1, right 2; areas per region; the right's max area.
    ASSERT_EQ(m.triangleAttributes.size(), m.triangles.size());
    double area1 = 0, area2 = 0;
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
        const auto& T = m.triangles[t];
        const Point2 c = (m.vertices[T[0]] + m.vertices[T[1]] + m.vertices[T[2]]) / 3.0;
        EXPECT_EQ(m.triangleAttributes[t], c.x() < 2 ? 1.0 : 2.0) << "triangle " << t;
        (c.x() < 2 ? area1 : area2) += 0.5 * m.doubleArea(t);
        if (c.x() > 2) {
            EXPECT_LE(0.5 * m.doubleArea(t), 0.05 * (1 + 1e-12)) << "triangle " << t;
        }
    }
    EXPECT_NEAR(area1, 8, 1e-12);
    EXPECT_NEAR(area2, 8 - 0.16, 1e-12);
    // The input vertex's marker goes to its vertex.
    for (std::size_t v = 0; v < m.vertices.size(); ++v)
        if (m.vertices[v] == Point2(3.0, 3.0)) {
            EXPECT_EQ(m.vertexMarkers[v], 42);
        }
}

TEST(PslgDomain, AnisotropicWithLloydKeepsTheGraph) {
    const Domain dom(testPslg());
    const MetricField metric = rotatingMetric(square(-1, 5, 61), 0.25, 0.6, 6);
    refine::DomainMeshOptions o;
    o.targetEdge = 1;
    o.lloydIterations = 3;
    const auto r = refine::meshDomain(dom, &metric, o);
    ASSERT_TRUE(core::checkMesh(r.mesh).ok());
    expectSegmentsAreMeshEdges(dom, r.mesh);
    expectFreePointsAreVertices(dom, r.mesh);
    for (std::size_t t = 0; t < r.mesh.triangles.size(); ++t) {
        const auto& T = r.mesh.triangles[t];
        const Point2 c = (r.mesh.vertices[T[0]] + r.mesh.vertices[T[1]] + r.mesh.vertices[T[2]]) / 3.0;
        EXPECT_EQ(r.mesh.triangleAttributes[t], c.x() < 2 ? 1.0 : 2.0);
    }
}

TEST(PslgDomain, RegionSizeBoundsTheTrianglesOfItsAttribute) {
    const Domain dom(testPslg());
    refine::DomainMeshOptions o;
    o.minAngleDeg = 25;
    auto count = [](const core::TriMesh& m, double attribute) {
        return std::count(m.triangleAttributes.begin(), m.triangleAttributes.end(), attribute);
    };
    const auto plain = refine::meshDomain(dom, nullptr, o);
    o.regionSizes = {{1.0, 0.2}};
    const auto r = refine::meshDomain(dom, nullptr, o);
    EXPECT_EQ(count(plain.mesh, 2.0) > 0, true);
    EXPECT_GT(count(r.mesh, 1.0), 4 * count(plain.mesh, 1.0));
    const double bound = o.sizeFactor * 0.2 / std::sqrt(3.0);  // circumradius bound U* of the region
    std::size_t left = 0;
    for (std::size_t t = 0; t < r.mesh.triangles.size(); ++t) {
        if (r.mesh.triangleAttributes[t] != 1.0) continue;
        ++left;
        const auto& T = r.mesh.triangles[t];
        const Point2 &a = r.mesh.vertices[T[0]], &b = r.mesh.vertices[T[1]], &c = r.mesh.vertices[T[2]];
        const double R = (a - b).norm() * (b - c).norm() * (c - a).norm() / (2 * r.mesh.doubleArea(t));
        EXPECT_LE(R, bound * (1 + 1e-9)) << "triangle " << t;
    }
    EXPECT_EQ(std::ptrdiff_t(left), count(r.mesh, 1.0));
    o.regionSizes = {{3.0, 0.2}};
    EXPECT_THROW(refine::meshDomain(dom, nullptr, o), core::InputError);
}

TEST(PslgDomain, SampleGraphsMeshAtTwentyEightDegrees) {
    for (const char* name : {"face.poly", "regions.poly"}) {
        SCOPED_TRACE(name);
        const Domain dom = load(name);
        const auto r = meshAt28(dom);
        std::map<double, double> areaOf;
        for (std::size_t t = 0; t < r.mesh.triangles.size(); ++t)
            if (!r.mesh.triangleAttributes.empty()) areaOf[r.mesh.triangleAttributes[t]] += 0.5 * r.mesh.doubleArea(t);
        for (std::size_t f = 0; f < dom.faces().size(); ++f)
            if (dom.faces()[f].region >= 0) {
                EXPECT_NEAR(areaOf[dom.faceAttribute(int(f))], dom.faces()[f].area, 1e-9) << "face " << f;
            }
    }
    const Domain dom = riemesh::core::readPoly(std::string(RIEMESH_TEST_DATA) + "/square_circle_points.poly");
    meshAt28(dom);
    EXPECT_EQ(dom.freeVertices().size(), 300u);
}

TEST(PslgDomain, SmallAnglesAtAVertexOfDegreeThree) {
    // Two interior segments from the bottom-left corner at 10 and 20 degrees: three angles
    // there (10, 10, 70), the two small ones protected; the segments' far ends are free.
    PolyData d;
    const double a1 = 10 * std::numbers::pi / 180, a2 = 20 * std::numbers::pi / 180;
    d.vertices = {
        {0, 0}, {4, 0}, {4, 4}, {0, 4}, {3 * std::cos(a1), 3 * std::sin(a1)}, {3 * std::cos(a2), 3 * std::sin(a2)}};
    d.segments = {{0, 1, 1}, {1, 2, 1}, {2, 3, 1}, {3, 0, 1}, {0, 4, 2}, {0, 5, 3}};
    const Domain dom(d);
    refine::BoundarySampling bs(dom);
    ASSERT_EQ(bs.apices().size(), 1u);
    EXPECT_EQ(bs.apices()[0].vertex, 0);
    EXPECT_EQ(bs.apices()[0].smallAngles.size(), 2u);
    EXPECT_NEAR(bs.apices()[0].angleDeg, 10, 1e-9);
    refine::DomainMeshOptions o;
    o.minAngleDeg = 28;
    const auto r = refine::meshDomain(dom, nullptr, o);
    EXPECT_EQ(r.stop, refine::RefinementStop::QualityReached);
    expectSegmentsAreMeshEdges(dom, r.mesh);
    expectMinAngle(r, 28);
}

TEST(PslgDomain, FreePointVeryNearASegment) {
    // 1e-4 above the bottom side, right above the side's midpoint (where its first split falls):
    // the triangles between them are far smaller than the canvas cells, and must still be refined.
    for (const Point2& p : {Point2(0.5, 1e-4), Point2(0.5, 1.1e-4), Point2(0.3, 1e-3)}) {
        PolyData d;
        d.vertices = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, p};
        d.segments = {{0, 1, 1}, {1, 2, 1}, {2, 3, 1}, {3, 0, 1}};
        meshAt28(Domain(d));
    }
}
