#include "riemesh/core/trimesh.hpp"
#include "riemesh/core/error.hpp"

#include <gtest/gtest.h>

using namespace riemesh::core;

namespace {
TriMesh square() {
    TriMesh m;
    m.vertices = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    return m;
}
}  // namespace

TEST(TriMesh, ValidSquare) {
    const TriMesh m = square();
    EXPECT_TRUE(checkMesh(m).ok()) << checkMesh(m).summary();
    EXPECT_NEAR(m.doubleArea(0), 1.0, 1e-15);
    EXPECT_NO_THROW(validateMesh(m, "square"));
}

TEST(TriMesh, DetectsEachProblem) {
    TriMesh m = square();
    m.triangles[1] = {0, 3, 2};  // clockwise
    MeshCheck c = checkMesh(m);
    EXPECT_EQ(c.inverted, 1u);
    EXPECT_EQ(c.nonManifoldEdges, 1u);  // edge 0-2 used twice in the same direction
    EXPECT_EQ(c.firstBadTriangles, std::vector<std::size_t>{1});

    m = square();
    m.triangles.push_back({0, 1, 7});
    EXPECT_EQ(checkMesh(m).outOfRange, 1u);

    m = square();
    m.vertices.push_back({5, 5});
    EXPECT_EQ(checkMesh(m).unreferenced, 1u);
    EXPECT_NO_THROW(validateMesh(m, "m", true));
    EXPECT_THROW(validateMesh(m, "m"), InputError);

    m = square();
    m.vertices.push_back({2, 0});
    m.triangles.push_back({1, 4, 4});
    EXPECT_EQ(checkMesh(m).repeatedVertex, 1u);

    m = square();
    m.vertices.push_back({2, 0});
    m.triangles.push_back({0, 1, 4});  // collinear
    EXPECT_EQ(checkMesh(m).degenerate, 1u);

    m = square();
    m.vertices.push_back({0.5, -1});
    m.vertices.push_back({0.5, 2});
    m.triangles.push_back({0, 4, 2});  // third triangle on edge 0-2 (non-manifold)
    m.triangles.push_back({0, 2, 5});
    EXPECT_GE(checkMesh(m).nonManifoldEdges, 1u);

    m = square();
    m.attributeCount = 3;
    m.attributes.assign(11, 0.0);
    EXPECT_EQ(checkMesh(m).badAttributes, 1u);

    m = square();
    m.edges.push_back({0, 9, 1});
    EXPECT_EQ(checkMesh(m).badEdges, 1u);
    try {
        validateMesh(m, "x.ele");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("x.ele: invalid mesh: 1 constrained edge"), std::string::npos) << e.what();
    }
}

TEST(TriMesh, ListsTheFirstOffendersOfEachKind) {
    TriMesh m = square();
    for (int k = 0; k < 5; ++k) m.vertices.push_back({5.0 + k, 5});  // vertices 4..8 unreferenced
    m.triangles.push_back({0, 2, 1});                                // 2: inverted
    m.triangles.push_back({0, 1, 9});                                // 3: out of range
    const MeshCheck c = checkMesh(m, 3);
    EXPECT_EQ(c.invertedList, std::vector<std::size_t>{2});
    EXPECT_EQ(c.outOfRangeList, std::vector<std::size_t>{3});
    EXPECT_EQ(c.unreferenced, 5u);
    EXPECT_EQ(c.unreferencedList, (std::vector<std::size_t>{4, 5, 6}));  // truncated to 3, count exact
    EXPECT_EQ(c.nonManifoldEdges, 1u);                                   // 0 -> 2 is used by triangles 1 and 2
    EXPECT_EQ(c.nonManifoldEdgeList, (std::vector<std::array<int, 2>>{{0, 2}}));
    const std::vector<MeshProblem> p = c.problems();
    ASSERT_EQ(p.size(), 8u);
    EXPECT_STREQ(p[2].key, "inverted");
    EXPECT_STREQ(p[4].listedAs, "edges");
    EXPECT_EQ(p[4].listed.size(), 2 * c.nonManifoldEdgeList.size());
    const std::string s = c.summary();
    EXPECT_NE(s.find("1 inverted (clockwise) triangle(s): 2\n"), std::string::npos) << s;
    EXPECT_NE(s.find("5 unreferenced vertex(es): 4 5 6 ...\n"), std::string::npos) << s;
    EXPECT_NE(s.find("1 non-manifold or inconsistently oriented edge(s): 0-2\n"), std::string::npos) << s;
    EXPECT_EQ(s.find("degenerate"), std::string::npos) << s;
}

TEST(TriMesh, EdgeOfThreeTrianglesCountedOnceAmongManyGoodOnes) {
    // a 20 x 20 grid of squares (every interior edge shared by two triangles, opposite ways), then
    // two triangles more on the bottom edge 0-1 and one (22, 43, 0) that runs 22 -> 43 and 0 -> 22
    // a second time: those three edges are non-manifold, listed once each in order, the others not
    TriMesh m;
    for (int r = 0; r <= 20; ++r)
        for (int c = 0; c <= 20; ++c) m.vertices.push_back({double(c), double(r)});
    for (int r = 0; r < 20; ++r)
        for (int c = 0; c < 20; ++c) {
            const int v = r * 21 + c;
            m.triangles.push_back({v, v + 1, v + 22});
            m.triangles.push_back({v, v + 22, v + 21});
        }
    ASSERT_TRUE(checkMesh(m).ok()) << checkMesh(m).summary();
    m.vertices.push_back({0.5, -1});  // 441
    m.vertices.push_back({0.5, -2});  // 442
    m.triangles.push_back({1, 0, 441});
    m.triangles.push_back({1, 0, 442});  // 1 -> 0 twice
    m.triangles.push_back({22, 43, 0});  // (21, 22, 43) and (0, 22, 21) have 22 -> 43 and 0 -> 22
    const MeshCheck c = checkMesh(m);
    EXPECT_EQ(c.nonManifoldEdges, 3u);
    EXPECT_EQ(c.nonManifoldEdgeList, (std::vector<std::array<int, 2>>{{0, 1}, {0, 22}, {22, 43}}));
}
