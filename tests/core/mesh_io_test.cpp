#include "riemesh/core/error.hpp"
#include "riemesh/core/mesh_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace riemesh::core;
namespace fs = std::filesystem;

namespace {

/// A 3 x 3 grid of vertices, 8 ccw triangles, 3 colour attributes, markers and boundary edges.
TriMesh gridMesh(int attrs = 3) {
    TriMesh m;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) m.vertices.emplace_back(0.5 * j + 0.1, 0.25 * i - 1.0 / 3.0);
    for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) {
            const int a = 3 * i + j;
            m.triangles.push_back({a, a + 1, a + 4});
            m.triangles.push_back({a, a + 4, a + 3});
        }
    m.attributeCount = attrs;
    for (int v = 0; v < 9; ++v)
        for (int k = 0; k < attrs; ++k) m.attributes.push_back((v * 7 + k * 3) % 10 / 10.0);
    m.vertexMarkers = {1, 1, 1, 1, 0, 1, 1, 1, 1};
    m.edges = {{0, 1, 3}, {1, 2, 3}, {2, 5, 7}, {5, 8, 7}};
    return m;
}

fs::path tmpDir() {
    const fs::path d = fs::temp_directory_path() /
                       ("riemesh_mesh_io_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
    fs::create_directories(d);
    return d;
}

void expectSame(const TriMesh& a, const TriMesh& b, bool markers = true) {
    EXPECT_EQ(a.vertices, b.vertices);
    EXPECT_EQ(a.triangles, b.triangles);
    EXPECT_EQ(a.attributeCount, b.attributeCount);
    EXPECT_EQ(a.attributes, b.attributes);
    if (markers) {
        EXPECT_EQ(a.vertexMarkers, b.vertexMarkers);
    }
    ASSERT_EQ(a.edges.size(), b.edges.size());
    for (std::size_t e = 0; e < a.edges.size(); ++e) {
        EXPECT_EQ(a.edges[e].a, b.edges[e].a);
        EXPECT_EQ(a.edges[e].b, b.edges[e].b);
        EXPECT_EQ(a.edges[e].marker, b.edges[e].marker);
    }
}

std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::size_t countLines(const std::string& text, const std::string& prefix) {
    std::size_t n = 0;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) n += line.rfind(prefix, 0) == 0;
    return n;
}

}  // namespace

TEST(MeshIo, TriangleRoundTrip) {
    const fs::path d = tmpDir();
    const TriMesh m = gridMesh();
    writeMesh((d / "grid.ele").string(), m);
    EXPECT_TRUE(fs::exists(d / "grid.node"));
    EXPECT_TRUE(fs::exists(d / "grid.edge"));
    expectSame(readMesh((d / "grid.node").string()), m);
    TriMesh noEdges = m;
    noEdges.edges.clear();
    writeMesh((d / "grid.node").string(), noEdges);  // the old grid.edge must not come back
    expectSame(readMesh((d / "grid.ele").string()), noEdges);
    fs::remove_all(d);
}

TEST(MeshIo, TriangleOneBasedAndSixNodeInput) {
    std::istringstream node("# one-based\n4 2 1 0\n1 0 0 5\n2 1 0 6\n3 1 1 7\n4 0 1 8\n");
    std::istringstream ele("2 6 1\n1 1 2 3 1 2 3 0.5\n2 1 3 4 1 3 4 0.5\n");
    const TriMesh m = parseTriangleMesh(node, "q.node", ele, "q.ele");
    ASSERT_EQ(m.triangles.size(), 2u);
    EXPECT_EQ(m.triangles[1], (std::array<int, 3>{0, 2, 3}));
    EXPECT_EQ(m.attribute(3, 0), 8.0);
}

TEST(MeshIo, GmshRoundTrip) {
    const fs::path d = tmpDir();
    for (int attrs : {0, 1, 2, 3}) {
        TriMesh m = gridMesh(attrs);
        m.vertexMarkers.clear();  // .msh keeps no vertex markers
        writeMesh((d / "grid.msh").string(), m);
        expectSame(readMesh((d / "grid.msh").string()), m);
    }
    fs::remove_all(d);
}

TEST(MeshIo, MeditRoundTrip) {
    const fs::path d = tmpDir();
    TriMesh m = gridMesh(0);
    m.triangleAttributes = {1, 1, 2, 2, 1, 1, 2, 7};
    writeMesh((d / "grid.mesh").string(), m);
    const TriMesh back = readMesh((d / "grid.mesh").string());
    expectSame(back, m);
    EXPECT_EQ(back.triangleAttributes, m.triangleAttributes);
    m.triangleAttributes = {0.5, 0.5, 0.5, 0.5, 2.5, 2.5, 2.5, 2.5};  // not integers: written by rank
    writeMesh((d / "grid.mesh").string(), m);
    EXPECT_EQ(readMesh((d / "grid.mesh").string()).triangleAttributes, (std::vector<double>{1, 1, 1, 1, 2, 2, 2, 2}));
    fs::remove_all(d);
}

TEST(MeshIo, MeditFreeFormAndSkippedSections) {
    // Tokens may span lines; keywords are case-insensitive; Dimension 3 with z = 0 is planar.
    std::istringstream in(
        "MeshVersionFormatted\n1\nDimension 3\n# a comment\nVERTICES 3\n0 0 0 1  1 0 0 2\n0 1 0 0\n"
        "Corners 2 1 2\nTriangles\n1\n1 2 3 4\nEdges 1\n1 2 5\nEnd\n");
    const TriMesh m = parseMedit(in, "free.mesh");
    ASSERT_EQ(m.vertices.size(), 3u);
    EXPECT_EQ(m.vertices[1], Point2(1, 0));
    EXPECT_EQ(m.vertexMarkers, (std::vector<int>{1, 2, 0}));
    EXPECT_EQ(m.triangles[0], (std::array<int, 3>{0, 1, 2}));
    EXPECT_EQ(m.triangleAttributes, (std::vector<double>{4}));
    ASSERT_EQ(m.edges.size(), 1u);
    EXPECT_EQ(m.edges[0].marker, 5);
}

TEST(MeshIo, MeditErrorsAreLocated) {
    const auto message = [](const std::string& text) {
        std::istringstream in(text);
        try {
            parseMedit(in, "e.mesh");
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    const std::string head = "MeshVersionFormatted 2\nDimension 2\n";
    EXPECT_EQ(message(head + "Vertices 3\n0 0 0\n1 0 0\n0 1 0\nTriangles 1\n1 2 4 0\n"),
              "e.mesh:8: triangle 1 uses vertex 4; the file has 3 vertices (numbered from 1)");
    EXPECT_EQ(message(head + "Vertices 2\n0 0 0\n1 x 0\n"),
              "e.mesh:5: expected y of vertex 2 of 2 (a number), got 'x'");
    EXPECT_EQ(message(head + "Vertices 2\n0 0 0\n"), "e.mesh:4: unexpected end of file; expected x of vertex 2 of 2");
    EXPECT_NE(message(head + "Tetrahedra 0\n").find("e.mesh:3: section 'Tetrahedra' is not supported"),
              std::string::npos);
    EXPECT_EQ(message("MeshVersionFormatted 2\nDimension 4\n"), "e.mesh:2: the dimension must be from 2 to 3, got 4");
    EXPECT_NE(message(head + "Vertices 3\n0 0 0\n1 0 0\n0 1 0\nTriangles 1\n1 3 2 0\n").find("e.mesh: invalid mesh"),
              std::string::npos);
}

TEST(MeshIo, GmshClockwiseInputIsFlipped) {
    std::istringstream in(
        "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Comments\nanything\n$EndComments\n"
        "$Nodes\n1 3 1 3\n2 1 0 3\n1\n2\n3\n0 0 0\n0 1 0\n1 0 0\n$EndNodes\n"
        "$Elements\n1 1 1 1\n2 1 2 1\n1 1 2 3\n$EndElements\n");
    const TriMesh m = parseGmsh(in, "cw.msh");
    ASSERT_EQ(m.triangles.size(), 1u);
    EXPECT_GT(m.doubleArea(0), 0);
}

TEST(MeshIo, VtkStructure) {
    const fs::path d = tmpDir();
    writeMesh((d / "grid.vtk").string(), gridMesh());
    const std::string s = slurp(d / "grid.vtk");
    EXPECT_EQ(s.rfind("# vtk DataFile Version 3.0\n", 0), 0u);
    EXPECT_NE(s.find("DATASET UNSTRUCTURED_GRID\nPOINTS 9 double\n"), std::string::npos);
    EXPECT_NE(s.find("CELLS 12 44\n"), std::string::npos);  // 8 triangles and the 4 constrained edges as lines
    EXPECT_EQ(countLines(s, "3 "), 8u);
    EXPECT_EQ(countLines(s, "2 "), 4u);
    EXPECT_NE(s.find("CELL_TYPES 12\n"), std::string::npos);
    EXPECT_NE(
        s.find("CELL_DATA 12\nSCALARS edge_marker int 1\nLOOKUP_TABLE default\n0\n0\n0\n0\n0\n0\n0\n0\n3\n3\n7\n7\n"),
        std::string::npos);
    EXPECT_NE(s.find("POINT_DATA 9\nSCALARS attributes double 3\n"), std::string::npos);
    EXPECT_NE(s.find("SCALARS marker int 1\n"), std::string::npos);
    fs::remove_all(d);
}

TEST(MeshIo, RegionalAttributesAndMarkersInEachFormat) {
    const fs::path d = tmpDir();
    TriMesh m = gridMesh(0);
    m.triangleAttributes = {1, 1, 2, 2, 1, 1, 2, 2.5};
    writeMesh((d / "r.ele").string(), m);
    const TriMesh back = readMesh((d / "r.ele").string());
    EXPECT_EQ(back.triangleAttributes, m.triangleAttributes);
    ASSERT_EQ(back.edges.size(), m.edges.size());
    for (std::size_t e = 0; e < m.edges.size(); ++e) EXPECT_EQ(back.edges[e].marker, m.edges[e].marker);
    // .msh: one curve entity per marker with that physical tag, one surface per attribute (the
    // attribute as physical tag when it is a positive integer, else its rank).
    writeMesh((d / "r.msh").string(), m);
    const std::string msh = slurp(d / "r.msh");
    const std::string box = "0.1 -0.3333333333333333 0 1.1 0.16666666666666669 0";
    EXPECT_NE(msh.find("$Entities\n0 2 3 0\n3 " + box + " 1 3 0\n7 " + box + " 1 7 0\n1 " + box + " 1 1 0\n2 " + box +
                       " 1 2 0\n3 " + box + " 1 3 0\n$EndEntities"),
              std::string::npos)
        << msh;
    EXPECT_NE(msh.find("2 1 2 4\n"), std::string::npos);  // 4 triangles of attribute 1 in surface 1
    EXPECT_NE(msh.find("2 3 2 1\n"), std::string::npos);  // 1 of attribute 2.5 in surface 3
    const TriMesh fromMsh = readMesh((d / "r.msh").string());
    EXPECT_EQ(fromMsh.triangles.size(), 8u);
    EXPECT_EQ(fromMsh.edges.size(), 4u);
    writeMesh((d / "r.vtk").string(), m);
    const std::string vtk = slurp(d / "r.vtk");
    EXPECT_NE(vtk.find("SCALARS region double 1\nLOOKUP_TABLE default\n1\n1\n2\n2\n1\n1\n2\n2.5\n0\n0\n0\n0\n"),
              std::string::npos)
        << vtk;
    m.triangleAttributes.pop_back();
    EXPECT_THROW(writeMesh((d / "bad.ele").string(), m), InputError);
    EXPECT_FALSE(fs::exists(d / "bad.ele"));
    fs::remove_all(d);
}

TEST(MeshIo, ObjStructureAndColours) {
    std::ostringstream s;
    writeObj(s, gridMesh());
    EXPECT_EQ(countLines(s.str(), "v "), 9u);
    EXPECT_EQ(countLines(s.str(), "f "), 8u);
    EXPECT_NE(s.str().find("\nv 0.1 -0.3333333333333333 0 0 0.3 0.6\n"), std::string::npos) << s.str();
    TriMesh bytes = gridMesh();
    for (double& a : bytes.attributes) a *= 255;
    std::ostringstream b;
    writeObj(b, bytes);
    EXPECT_NE(b.str().find("\nv 0.1 -0.3333333333333333 0 0 0.3 0.6\n"), std::string::npos) << b.str();
    TriMesh other = gridMesh(2);  // not colours: plain vertices
    std::ostringstream o;
    writeObj(o, other);
    EXPECT_NE(o.str().find("\nv 0.1 -0.3333333333333333 0\n"), std::string::npos);
}

TEST(MeshIo, SvgThroughWriteMesh) {
    const fs::path d = tmpDir();
    writeMesh((d / "grid.svg").string(), gridMesh());
    const std::string s = slurp(d / "grid.svg");
    EXPECT_EQ(countLines(s, "<polygon "), 8u);
    fs::remove_all(d);
}

TEST(MeshIo, UnknownAndWriteOnlyExtensions) {
    try {
        writeMesh("mesh.stl", gridMesh());
        ADD_FAILURE();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("unknown mesh file extension '.stl'"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find(".node/.ele"), std::string::npos);
    }
    EXPECT_THROW(readMesh("mesh.vtk"), InputError);
    EXPECT_THROW(readMesh("/nonexistent/mesh.msh"), InputError);
    EXPECT_EQ(meshFormatOf("A.MSH"), MeshFormat::Gmsh);
    EXPECT_EQ(meshFormatOf("a.mesh"), MeshFormat::Medit);
}

TEST(MeshIo, BrokenMeshIsNotWritten) {
    const fs::path d = tmpDir();
    TriMesh m = gridMesh();
    m.triangles.push_back({0, 1, 99});
    EXPECT_THROW(writeMesh((d / "bad.msh").string(), m), InputError);
    EXPECT_THROW(writeMesh((d / "bad.node").string(), m), InputError);
    EXPECT_FALSE(fs::exists(d / "bad.msh"));
    EXPECT_FALSE(fs::exists(d / "bad.node"));
    EXPECT_TRUE(fs::is_empty(d));
    fs::remove_all(d);
}

TEST(MeshIo, ReaderErrorsAreLocated) {
    std::istringstream node("3 2 0 0\n0 0 0\n1 1 0\n2 0 1\n");
    std::istringstream ele("1 3 0\n0 0 1 3\n");
    try {
        parseTriangleMesh(node, "m.node", ele, "m.ele");
        ADD_FAILURE();
    } catch (const InputError& e) {
        EXPECT_STREQ(e.what(), "m.ele:2: triangle 0 uses vertex 3; the .node file has 3 vertices (numbered from 0)");
    }
    std::istringstream msh("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 1 1 1\n2 1 0 1\n1\n0 0 0.5\n$EndNodes\n");
    try {
        parseGmsh(msh, "z.msh");
        ADD_FAILURE();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("z.msh:8: node has z = 0.5"), std::string::npos) << e.what();
    }
}

namespace {

const fs::path kMalformed = fs::path(RIEMESH_TEST_DATA) / "malformed";

MeshCheck checkUnvalidated(const std::string& file) {
    return checkMesh(readMesh((kMalformed / file).string(), {.validate = false}));
}

}  // namespace

TEST(MeshIo, UnvalidatedReadKeepsEveryKindOfProblem) {
    // mixed.msh holds one problem of each kind (see its $Comment).
    const MeshCheck c = checkUnvalidated("mixed.msh");
    EXPECT_EQ(c.outOfRangeList, std::vector<std::size_t>{6});
    EXPECT_EQ(c.repeatedVertexList, std::vector<std::size_t>{5});
    EXPECT_EQ(c.invertedList, std::vector<std::size_t>{3});
    EXPECT_EQ(c.degenerateList, std::vector<std::size_t>{4});
    EXPECT_EQ(c.nonManifoldEdges, 3u);
    EXPECT_EQ(c.nonManifoldEdgeList, (std::vector<std::array<int, 2>>{{0, 1}, {0, 2}, {1, 2}}));
    EXPECT_EQ(c.unreferencedList, (std::vector<std::size_t>{7, 11}));
    EXPECT_EQ(c.outOfRange + c.repeatedVertex + c.inverted + c.degenerate + c.unreferenced, 6u);

    const MeshCheck index = checkUnvalidated("bad_ele_index.ele");
    EXPECT_EQ(index.outOfRange, 1u);
    EXPECT_EQ(index.outOfRangeList, std::vector<std::size_t>{1});
    EXPECT_EQ(checkUnvalidated("clockwise.ele").inverted, 2u);  // .ele triangles are never flipped
    EXPECT_EQ(checkUnvalidated("nonmanifold.ele").nonManifoldEdges, 3u);
    EXPECT_EQ(checkUnvalidated("degenerate.ele").degenerate, 1u);
    EXPECT_EQ(checkUnvalidated("repeated_corner.ele").repeatedVertex, 1u);
    EXPECT_EQ(checkUnvalidated("bad_node_tag.msh").outOfRange, 1u);
}

TEST(MeshIo, DefaultReadStillRejectsBrokenMeshesOnOneLine) {
    for (const char* file : {"mixed.msh", "bad_ele_index.ele", "clockwise.ele", "nonmanifold.ele", "degenerate.ele",
                             "repeated_corner.ele"}) {
        SCOPED_TRACE(file);
        try {
            readMesh((kMalformed / file).string());
            ADD_FAILURE();
        } catch (const InputError& e) {
            EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
        }
    }
    try {
        readMesh((kMalformed / "clockwise.ele").string());
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("clockwise.ele: invalid mesh: 2 inverted (clockwise) triangle(s): 0 1"),
                  std::string::npos)
            << e.what();
    }
}

TEST(MeshIo, UnvalidatedReadStillRejectsBadSyntax) {
    for (const char* file : {"truncated.msh", "version22.msh", "ele_fields.ele", "ele_corners.ele", "bad_node.ele"}) {
        SCOPED_TRACE(file);
        EXPECT_THROW(readMesh((kMalformed / file).string(), {.validate = false}), InputError);
    }
    std::istringstream node("3 2 0 0\n0 0 0\n1 1 0\n2 0 1\n");
    std::istringstream ele("1 3 0\n0 0 1 x\n");
    EXPECT_THROW(parseTriangleMesh(node, "m.node", ele, "m.ele", nullptr, "", {.validate = false}), InputError);
}

TEST(MeshIo, UnvalidatedGmshFlipsWhenEveryMeasurableTriangleIsClockwise) {
    std::istringstream in(
        "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
        "$Nodes\n1 3 1 3\n2 1 0 3\n1\n2\n3\n0 0 0\n0 1 0\n1 0 0\n$EndNodes\n"
        "$Elements\n1 2 1 2\n2 1 2 2\n1 1 2 3\n2 1 2 9\n$EndElements\n");
    const TriMesh m = parseGmsh(in, "cw.msh", {.validate = false});
    ASSERT_EQ(m.triangles.size(), 2u);
    EXPECT_GT(m.doubleArea(0), 0);
    const MeshCheck c = checkMesh(m);
    EXPECT_EQ(c.outOfRange, 1u);
    EXPECT_EQ(c.inverted, 0u);
}
