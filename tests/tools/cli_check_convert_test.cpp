// `riemesh check` and `riemesh convert`.
#include "run_cli.hpp"

#include "riemesh/core/mesh_io.hpp"
#include "riemesh/core/metric_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using riemesh::test::runCli;
using riemesh::test::scratchDir;
namespace fs = std::filesystem;

namespace {
const std::string kSamples = std::string(RIEMESH_SOURCE_DIR) + "/samples/";
const std::string kMalformed = std::string(RIEMESH_TEST_DATA) + "/malformed/";
}  // namespace

TEST(CliCheck, SummaryAndDrawing) {
    const std::string dir = scratchDir("check");
    const auto r = runCli("check " + kSamples + "key.poly --svg " + dir + "/key.svg");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("vertices:             13"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("(1 outer, 2 holes)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("area:                 58\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("bounding box:         [0, 10] x [0, 10]"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("smallest input angle: 90 deg"), std::string::npos) << r.out;
    EXPECT_TRUE(fs::file_size(dir + "/key.svg") > 500);
    const auto w = runCli("check " + kSamples + "sharp_wedge.poly");
    EXPECT_NE(w.out.find("smallest input angle: 10 deg (at vertex 0)"), std::string::npos) << w.out;
}

TEST(CliCheck, SummaryOfAPlanarStraightLineGraph) {
    const auto f = runCli("check " + kSamples + "face.poly");
    ASSERT_EQ(f.status, 0) << f.err;
    for (const char* line : {"segments:             48 (32 boundary, 0 interface, 16 on open polylines)",
                             "boundary loops:       1 (1 outer, 0 holes)", "open polylines:       3",
                             "free points:          2", "faces:                1"})
        EXPECT_NE(f.out.find(line), std::string::npos) << line << "\n" << f.out;
    const auto r = runCli("check " + kSamples + "regions.poly");
    ASSERT_EQ(r.status, 0) << r.err;
    for (const char* line : {"(72 boundary, 74 interface, 0 on open polylines)", "faces:                6",
                             "regions:              6", "region 1: attribute 2, area 3, max triangle area 0.02"})
        EXPECT_NE(r.out.find(line), std::string::npos) << line << "\n" << r.out;
}

TEST(CliCheck, BadDomainIsOneLocatedLineAndNoDrawing) {
    const std::string dir = scratchDir("check_bad");
    const auto r = runCli("check " + kMalformed + "missing_vertex.poly --svg " + dir + "/out.svg");
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("missing_vertex.poly:9: segment 2 uses vertex 40; the file has 4 vertices"), std::string::npos)
        << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
    EXPECT_TRUE(fs::is_empty(dir));
}

TEST(CliConvert, BetweenFormats) {
    const std::string dir = scratchDir("convert");
    std::ofstream(dir + "/sq.node") << "4 2 1 0\n0 0 0 0.5\n1 1 0 0.5\n2 1 1 1\n3 0 1 0\n";
    std::ofstream(dir + "/sq.ele") << "2 3 0\n0 0 1 2\n1 0 2 3\n";
    auto r = runCli("convert " + dir + "/sq.ele " + dir + "/sq.msh");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("4 vertices, 2 triangles, 1 attributes"), std::string::npos) << r.out;
    r = runCli("convert " + dir + "/sq.msh " + dir + "/back.node");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto a = riemesh::core::readMesh(dir + "/sq.node");
    const auto b = riemesh::core::readMesh(dir + "/back.ele");
    EXPECT_EQ(a.vertices, b.vertices);
    EXPECT_EQ(a.triangles, b.triangles);
    EXPECT_EQ(a.attributes, b.attributes);
    for (const char* ext : {"vtk", "obj", "svg"}) {
        r = runCli("convert " + dir + "/sq.msh " + dir + "/out." + ext);
        EXPECT_EQ(r.status, 0) << r.err;
        EXPECT_TRUE(fs::exists(dir + "/out." + ext));
    }
}

namespace {

/// A 5 x 5 vertex grid on the unit square (MEDIT), with a metric of sizes 0.05 across x and 0.2 along y.
void writeSquareMeshAndSol(const std::string& dir) {
    std::ofstream mesh(dir + "/sq.mesh"), sol(dir + "/sq.sol");
    mesh << "MeshVersionFormatted 2\nDimension 2\nVertices\n25\n";
    sol << "MeshVersionFormatted 2\nDimension 2\nSolAtVertices\n25\n1 3\n";
    for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j) {
            mesh << j * 0.25 << " " << i * 0.25 << " 0\n";
            sol << 400 << " 0 " << 25 << "\n";
        }
    mesh << "Triangles\n32\n";
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            const int a = 5 * i + j + 1;
            mesh << a << " " << a + 1 << " " << a + 6 << " 0\n" << a << " " << a + 6 << " " << a + 5 << " 0\n";
        }
    mesh << "End\n";
    sol << "End\n";
}

}  // namespace

TEST(CliConvert, MetricBetweenSolMshAndNode) {
    const std::string dir = scratchDir("convert_metric");
    writeSquareMeshAndSol(dir);
    auto r = runCli("convert " + dir + "/sq.mesh " + dir + "/a.msh --metric " + dir + "/sq.sol --metric-out " + dir +
                    "/m.msh");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("25 tensors"), std::string::npos) << r.out;
    r = runCli("convert " + dir + "/a.msh " + dir + "/b.node --metric " + dir + "/m.msh --metric-out " + dir +
               "/m.node");
    ASSERT_EQ(r.status, 0) << r.err;
    r = runCli("convert " + dir + "/b.node " + dir + "/c.mesh --metric " + dir + "/m.node --metric-out " + dir +
               "/c.sol");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto back = riemesh::core::readMeshMetric(dir + "/c.sol");
    ASSERT_EQ(back.tensors().size(), 25u);
    for (const auto& t : back.tensors()) EXPECT_EQ(t, riemesh::core::Tensor2(400, 0, 25));
    // A mesh metric is a --metric everywhere: the unit mesh of sizes 0.05 x 0.2 on the unit square.
    r = runCli("domain " + kSamples + "unit_square.poly -o " + dir + "/d.msh --metric " + dir + "/c.sol");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto d = riemesh::core::readMesh(dir + "/d.msh");
    EXPECT_GT(d.vertexCount(), 60u);  // about 1 / (0.05 * 0.2) / 0.87 = 115 vertices
    EXPECT_LT(d.vertexCount(), 250u);
    // A metric file of another mesh, and a bad output name, are refused before anything is written.
    const std::string bad = scratchDir("convert_metric_bad");
    std::ofstream(bad + "/t.node") << "3 2 0 0\n0 0 0\n1 1 0\n2 0 1\n";
    std::ofstream(bad + "/t.ele") << "1 3 0\n0 0 1 2\n";
    r = runCli("convert " + bad + "/t.node " + bad + "/x.msh --metric " + dir + "/m.msh --metric-out " + bad +
               "/x.sol");
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("vertices"), std::string::npos) << r.err;
    r = runCli("convert " + bad + "/t.node " + bad + "/x.msh --metric " + dir + "/m.msh --metric-out " + bad +
               "/x.npy");
    EXPECT_EQ(r.status, 2);
    fs::remove(bad + "/t.node");
    fs::remove(bad + "/t.ele");
    EXPECT_TRUE(fs::is_empty(bad));
}

TEST(CliConvert, Errors) {
    const std::string dir = scratchDir("convert_bad");
    auto r = runCli("convert " + kMalformed + "clockwise.ele " + dir + "/x.msh");
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("invalid mesh"), std::string::npos) << r.err;
    r = runCli("convert " + kMalformed + "clockwise.ele " + dir + "/x.stl");
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("unknown mesh file extension '.stl'"), std::string::npos) << r.err;
    r = runCli("convert " + dir + "/missing.msh " + dir + "/x.vtk");
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("cannot open"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::is_empty(dir));
    r = runCli("convert onlyone.msh");
    EXPECT_EQ(r.status, 2);
}
