#include "riemesh/refine/edge_flips.hpp"

#include "riemesh/core/mesh_quality.hpp"
#include "test_meshes.hpp"

#include <gtest/gtest.h>

using namespace riemesh;
using namespace riemesh::refine;
using core::Point2;

namespace {

std::size_t violations(const core::TriMesh& mesh, const core::MetricField* metric) {
    const HalfEdgeMesh m(mesh);
    std::size_t n = 0;
    for (int h = 0; h < 3 * m.triangleSlots(); ++h)
        if (m.twin(h) > h && violatesMetricDelaunay(m, h, metric)) ++n;
    return n;
}

}  // namespace

TEST(EdgeFlips, RestoreTheDelaunayPropertyOfAJitteredMesh) {
    core::TriMesh mesh = testmesh::latticeSquare(12);
    testmesh::jitterInterior(mesh, 0.4 / 12, 5);
    const std::size_t before = violations(mesh, nullptr);
    ASSERT_GT(before, 0u);
    const double minAngle0 = core::measureQuality(mesh, nullptr).minAngleDeg.min;
    const core::TriMesh start = mesh;
    const FlipResult r = flipEdges(mesh, nullptr);
    EXPECT_EQ(r.stop, OptimizeStop::Converged);
    EXPECT_GE(r.flips, before);
    EXPECT_EQ(violations(mesh, nullptr), 0u);
    // Delaunay maximises the smallest angle.
    EXPECT_GE(core::measureQuality(mesh, nullptr).minAngleDeg.min, minAngle0);
    testmesh::expectConforming(start, mesh, {{0, 0}, {1, 0}, {1, 1}, {0, 1}});
    EXPECT_EQ(mesh.vertices, start.vertices);  // flips never move a vertex
}

TEST(EdgeFlips, MetricDelaunayDependsOnTheMetric) {
    // Square with diagonal (0,0)-(1,1): Delaunay-neutral in the Euclidean metric. A metric that
    // is cheap across (1,1) makes that diagonal long; the flip to (1,0)-(0,1) is then wanted.
    core::TriMesh quad;
    quad.vertices = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    quad.triangles = {{0, 1, 2}, {0, 2, 3}};
    const core::MetricField along = testmesh::constantMetric(core::Tensor2::fromEigen(1, 9, M_PI / 4));
    const core::MetricField across = testmesh::constantMetric(core::Tensor2::fromEigen(1, 9, -M_PI / 4));
    core::TriMesh a = quad, b = quad;
    EXPECT_EQ(flipEdges(a, &along).flips, 0u);  // (0,0)-(1,1) is already the short diagonal in the metric
    EXPECT_EQ(flipEdges(b, &across).flips, 1u);
    EXPECT_EQ(violations(b, &across), 0u);
}

TEST(EdgeFlips, ValenceFlipsLowerTheValenceDeviation) {
    core::TriMesh mesh = testmesh::squareWithHole(8, 2, 3);  // alternating-diagonal grid: valences 4 and 8
    const HalfEdgeMesh start(mesh);
    auto deviation = [](const HalfEdgeMesh& m) {
        long d = 0;
        for (int v = 0; v < m.vertexSlots(); ++v)
            if (m.vertexAlive(v)) d += long(std::pow(m.valence(v) - idealValence(m, v), 2));
        return d;
    };
    const long d0 = deviation(start);
    FlipOptions o;
    o.criterion = FlipCriterion::Valence;
    o.valenceQualityRatio = 0.5;
    HalfEdgeMesh m(mesh);
    const FlipResult r = flipEdges(m, nullptr, o);
    EXPECT_GT(r.flips, 0u);
    EXPECT_LT(deviation(m), d0);
    testmesh::expectConforming(mesh, m.toTriMesh(), {{0, 0}, {1, 0}, {1, 1}, {0, 1}});
}
