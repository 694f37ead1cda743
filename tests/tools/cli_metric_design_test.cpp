// `riemesh metric MESH ...`: metric design on a mesh.
#include "../core/square_mesh.hpp"
#include "run_cli.hpp"

#include "riemesh/core/mesh_io.hpp"
#include "riemesh/core/metric_io.hpp"
#include "riemesh/core/metric_ops.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

using riemesh::test::runCli;
using riemesh::test::scratchDir;
namespace core = riemesh::core;
namespace fs = std::filesystem;

namespace {

/// A 9 x 9 vertex grid on the unit square with the field u = x^2 + 10 y^2 as attribute 0.
std::string writeFieldMesh(const std::string& dir) {
    core::TriMesh m = riemesh::test::squareMesh(8);
    m.attributeCount = 1;
    for (const auto& p : m.vertices) m.attributes.push_back(p.x() * p.x() + 10 * p.y() * p.y());
    core::writeMesh(dir + "/sq.node", m);
    return dir + "/sq.node";
}

}  // namespace

TEST(CliMetricDesign, LpMetricOfAFieldThenIntersectionAndGradation) {
    const std::string dir = scratchDir("metric_design");
    const std::string mesh = writeFieldMesh(dir);
    auto r = runCli("metric " + mesh + " --field-from-mesh 0 -n 500 -o " + dir + "/m.sol");
    ASSERT_EQ(r.status, 0) << r.err;
    const core::MeshMetric m = core::readMeshMetric(dir + "/m.sol", mesh);
    // A quadratic: |H| = diag(2, 20) everywhere, so M = c diag(2, 20) with sqrt(det M) = 500 sqrt(3) / 2;
    // the unit square's boundary is 2 (sqrt(2 c) + sqrt(20 c)) long in it, half as many vertices.
    const double c = 500 * std::sqrt(3.0) / 2 / std::sqrt(40.0);
    const long boundary = std::lround(std::sqrt(2 * c) + std::sqrt(20 * c));
    EXPECT_NE(r.out.find("predicted " + std::to_string(500 + boundary) + " vertices: 2 C / sqrt(3) = 500, boundary " +
                         std::to_string(boundary) + ")"),
              std::string::npos)
        << r.out;
    for (const auto& t : m.tensors()) {
        EXPECT_NEAR(t.m11, 2 * c, 1e-6 * c);
        EXPECT_NEAR(t.m12, 0, 1e-6 * c);
        EXPECT_NEAR(t.m22, 20 * c, 1e-6 * c);
    }
    // Implied metric, intersected with the Lp one and graded: finer than both, within the bound.
    r = runCli("metric " + mesh + " --implied -o " + dir + "/i.msh --intersect " + dir + "/m.sol --gradation 1.2");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("gradation 1.2"), std::string::npos) << r.out;
    const core::MeshMetric g = core::readMeshMetric(dir + "/i.msh");
    const core::MeshMetric implied = core::impliedMetric(core::readMesh(mesh));
    for (std::size_t v = 0; v < g.tensors().size(); ++v) {
        EXPECT_GE(g.vertex(v).m22, m.vertex(v).m22 * (1 - 1e-9));
        EXPECT_GE(g.vertex(v).m11, implied.vertex(v).m11 * (1 - 1e-9));
    }
    EXPECT_EQ(core::gradeMetric(g, {.beta = 1.2}).stats.changedTensors, 0u);
}

TEST(CliMetricDesign, Errors) {
    const std::string dir = scratchDir("metric_design_bad");
    const std::string mesh = writeFieldMesh(dir);
    auto r = runCli("metric " + mesh + " -o " + dir + "/m.sol");
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("exactly one of --field, --field-from-mesh, --implied"), std::string::npos) << r.err;
    r = runCli("metric " + mesh + " --field-from-mesh 3 -o " + dir + "/m.sol");
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("the mesh has 1 vertex attributes"), std::string::npos) << r.err;
    r = runCli("metric " + mesh + " --implied -o " + dir + "/m.npy");
    EXPECT_EQ(r.status, 2);
    EXPECT_FALSE(fs::exists(dir + "/m.sol"));
    EXPECT_FALSE(fs::exists(dir + "/m.npy"));
}

TEST(CliMetricDesign, TargetErrorInsteadOfAVertexCount) {
    const std::string dir = scratchDir("metric_design_error");
    const std::string mesh = writeFieldMesh(dir);
    auto r = runCli("metric " + mesh + " --field-from-mesh 0 --error 1e-3 -o " + dir + "/m.sol");
    ASSERT_EQ(r.status, 0) << r.err;
    const core::MeshMetric m = core::readMeshMetric(dir + "/m.sol", mesh);
    const core::TriMesh input = core::readMesh(mesh);
    std::vector<double> u;
    for (std::size_t v = 0; v < input.vertices.size(); ++v) u.push_back(input.attribute(v, 0));
    const auto d = core::recoverDerivatives(input, u);
    EXPECT_NEAR(core::lpInterpolationError(d.hessian, m.tensors(), core::vertexAreas(input), 2), 1e-3, 1e-6);
    // adapt with --error: the prediction is the target (no gradation), the mesh is written.
    r = runCli("adapt " + mesh + " --field-from-mesh 0 --error 1e-3 -o " + dir + "/a.msh --metric-out " + dir +
               "/a.sol");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("predicted L2 error 0.001;"), std::string::npos) << r.out;
    EXPECT_GT(core::readMesh(dir + "/a.msh").vertices.size(), 50u);
    // At most one target; the implied metric has no error to aim at.
    r = runCli("adapt " + mesh + " --field-from-mesh 0 -n 100 --error 1e-3 -o " + dir + "/b.msh");
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("at most one of --vertices, --error"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/b.msh"));
    r = runCli("metric " + mesh + " --implied --error 1e-3 -o " + dir + "/i.sol");
    EXPECT_EQ(r.status, 2);
    EXPECT_FALSE(fs::exists(dir + "/i.sol"));
}

TEST(CliMetricDesign, PngOfTheMetricOverTheMesh) {
    const std::string dir = scratchDir("metric_design_png");
    const std::string mesh = writeFieldMesh(dir);
    auto r = runCli("metric " + mesh + " --field-from-mesh 0 -o " + dir + "/m.sol --png " + dir + "/m.png");
    ASSERT_EQ(r.status, 0) << r.err;
    ASSERT_TRUE(fs::exists(dir + "/m.png"));
    EXPECT_GT(fs::file_size(dir + "/m.png"), 1000u);
    r = runCli("metric " + mesh + " --field-from-mesh 0 -o " + dir + "/n.sol --png " + dir + "/n.jpg");
    EXPECT_EQ(r.status, 2);
    EXPECT_FALSE(fs::exists(dir + "/n.sol"));
}
