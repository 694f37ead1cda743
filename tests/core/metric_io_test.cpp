#include "riemesh/core/error.hpp"
#include "riemesh/core/mesh_io.hpp"
#include "riemesh/core/metric_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace riemesh::core;
namespace fs = std::filesystem;

namespace {

MeshMetric sample() {
    TriMesh m;
    m.vertices = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.4, 0.6}};
    m.triangles = {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
    m.edges = {{0, 1, 1}, {1, 2, 2}, {2, 3, 3}, {3, 0, 4}};
    m.vertexMarkers = {1, 1, 1, 1, 0};
    std::vector<Tensor2> t;
    for (std::size_t v = 0; v < m.vertices.size(); ++v)
        t.push_back(Tensor2::fromEigen(1.0 / 3 + double(v), 100.0 / 7 + double(v * v), 0.1 * double(v) - 0.2));
    return MeshMetric(m, t);
}

fs::path tmpDir() {
    const fs::path d = fs::temp_directory_path() /
                       ("riemesh_metric_io_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
    fs::create_directories(d);
    return d;
}

std::string errorOf(const std::string& sol, std::size_t vertices = 3) {
    std::istringstream in(sol);
    try {
        parseSol(in, "m.sol", vertices);
    } catch (const InputError& e) {
        return e.what();
    }
    return "no error";
}

}  // namespace

TEST(MetricIo, RoundTripsThroughSolMshAndNode) {
    const fs::path d = tmpDir();
    const MeshMetric m = sample();
    writeMesh((d / "a.mesh").string(), m.mesh());
    writeMeshMetric((d / "a.sol").string(), m);
    writeMeshMetric((d / "b.msh").string(), m);
    writeMeshMetric((d / "c.node").string(), m);
    for (const char* f : {"a.sol", "b.msh", "c.node"}) {
        SCOPED_TRACE(f);
        const MeshMetric back = readMeshMetric((d / f).string());
        EXPECT_EQ(back.mesh().vertices, m.mesh().vertices);
        EXPECT_EQ(back.mesh().triangles, m.mesh().triangles);
        EXPECT_EQ(back.mesh().attributeCount, 0);
        ASSERT_EQ(back.tensors().size(), m.tensors().size());
        for (std::size_t v = 0; v < m.tensors().size(); ++v) EXPECT_EQ(back.vertex(v), m.vertex(v));  // exact
    }
    // A .sol with an explicit mesh path, and a mesh of another size.
    fs::copy_file(d / "a.mesh", d / "other.mesh");
    EXPECT_EQ(readMeshMetric((d / "a.sol").string(), (d / "other.mesh").string()).tensors(), m.tensors());
    TriMesh small = m.mesh();
    small.vertices.pop_back();
    small.vertexMarkers.pop_back();
    small.triangles = {{0, 1, 2}, {0, 2, 3}};
    writeMesh((d / "small.mesh").string(), small);
    EXPECT_THROW(readMeshMetric((d / "a.sol").string(), (d / "small.mesh").string()), InputError);
    EXPECT_THROW(readMeshMetric((d / "b.msh").string(), (d / "small.mesh").string()), InputError);
    EXPECT_THROW(readMeshMetric((d / "missing.sol").string()), InputError);
    fs::remove_all(d);
}

TEST(MetricIo, ScalarSolIsASize) {
    std::istringstream in("MeshVersionFormatted 2\nDimension 2\nSolAtVertices\n2\n1 1\n0.5\n4\nEnd\n");
    const auto t = parseSol(in, "s.sol", 2);
    EXPECT_EQ(t[0], Tensor2::isotropic(2));
    EXPECT_EQ(t[1], Tensor2(1.0 / 16, 0, 1.0 / 16));
}

TEST(MetricIo, MalformedSolIsLocated) {
    const std::string head = "MeshVersionFormatted 2\nDimension 2\nSolAtVertices\n3\n1 3\n";
    EXPECT_EQ(errorOf(head + "1 0 1\n1 0 1\n1 2 1\nEnd\n"),
              "m.sol:8: the tensor (1, 2, 1) at vertex 3 is not positive definite");
    EXPECT_EQ(errorOf(head + "1 0 1\n1 0\n"), "m.sol:7: unexpected end of file; expected m22 at vertex 2");
    EXPECT_EQ(errorOf(head + "1 0 1\n1 0 1\n1 0 1\n", 4),
              "m.sol:4: the solution has 3 values, the mesh has 4 vertices");
    EXPECT_EQ(errorOf("MeshVersionFormatted 2\nDimension 2\nSolAtVertices\n3\n1 2\n"),
              "m.sol:5: solution type 2 (vector) is not a metric; expected 1 (scalar size) or 3 (tensor)");
    EXPECT_EQ(errorOf("MeshVersionFormatted 2\nDimension 2\nSolAtVertices\n3\n1 1\n1\n-2\n"),
              "m.sol:7: the size at vertex 2 must be positive, got -2");
    EXPECT_EQ(errorOf(head + "1 0 nan\n"), "m.sol:6: m22 at vertex 1 must be finite, got 'nan'");
    EXPECT_EQ(errorOf("MeshVersionFormatted 2\nDimension 2\nSolAtTriangles\n"),
              "m.sol:3: expected SolAtVertices, got 'SolAtTriangles' (only vertex solutions are supported)");
    EXPECT_EQ(errorOf(head + "1 0 1\n1 0 1\n1 0 1\n7\n"), "m.sol:9: expected End after the values, got '7'");
}

TEST(MetricIo, AttributeMetricsNeedThreeOrOneValues) {
    TriMesh m = sample().mesh();
    m.attributeCount = 2;
    m.attributes.assign(10, 1.0);
    EXPECT_THROW(metricFromAttributes(m, "x.msh"), InputError);
    m.attributeCount = 1;
    m.attributes.assign(5, 0.5);
    EXPECT_EQ(metricFromAttributes(m, "x.msh")[4], Tensor2::isotropic(2));
    m.attributes[3] = 0;
    EXPECT_THROW(metricFromAttributes(m, "x.msh"), InputError);
    EXPECT_FALSE(isMeshMetricPath("m.npy"));
    EXPECT_TRUE(isMeshMetricPath("m.SOL"));
}
