#include "riemesh/core/error.hpp"
#include "riemesh/core/mesh_metric.hpp"

#include "square_mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

using namespace riemesh::core;

using riemesh::test::squareMesh;

namespace {

void expectNear(const Tensor2& a, const Tensor2& b, double tol) {
    EXPECT_NEAR(a.m11, b.m11, tol);
    EXPECT_NEAR(a.m12, b.m12, tol);
    EXPECT_NEAR(a.m22, b.m22, tol);
}

/// The unit square on 6 x 6 cells without the triangles of its upper right quarter: an L shape.
TriMesh lShapeMesh() {
    TriMesh mesh = squareMesh(6);
    std::vector<std::array<int, 3>> kept;
    for (const auto& tri : mesh.triangles) {
        const Point2 c = (mesh.vertices[tri[0]] + mesh.vertices[tri[1]] + mesh.vertices[tri[2]]) / 3;
        if (!(c.x() > 0.5 && c.y() > 0.5)) kept.push_back(tri);
    }
    mesh.triangles = kept;
    return mesh;
}

}  // namespace

TEST(MeshMetric, LogAndExpAreInverse) {
    const Tensor2 m = Tensor2::fromEigen(0.25, 9, 0.7);
    expectNear(tensorExp(tensorLog(m)), m, 1e-12);
    expectNear(tensorLog(Tensor2::isotropic(2)), Tensor2(std::log(4.0), 0, std::log(4.0)), 1e-14);
    EXPECT_THROW(tensorLog(Tensor2(1, 2, 1)), InputError);
}

TEST(MeshMetric, ExpInClosedFormMatchesTheEigenDecomposition) {
    // exp(L) = R diag(e^l1, e^l2) R^T on random symmetric L: log-eigenvalues in [-12, 12], and
    // near-isotropic ones (half the spread d from 0 through both sides of the series' 1e-3).
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-12, 12), angle(0, std::numbers::pi);
    auto check = [](double l1, double l2, double a) {
        const Tensor2 l = Tensor2::fromEigen(l1, l2, a);
        const Tensor2 want = Tensor2::fromEigen(std::exp(l1), std::exp(l2), a), got = tensorExp(l);
        const double scale = std::hypot(want.m11, want.m22, std::sqrt(2.0) * want.m12);
        const double err = std::hypot(got.m11 - want.m11, got.m22 - want.m22, std::sqrt(2.0) * (got.m12 - want.m12));
        EXPECT_LE(err, 1e-12 * scale) << l1 << " " << l2 << " " << a;
    };
    for (int k = 0; k < 2000; ++k) check(u(rng), u(rng), angle(rng));
    for (double d : {0.0, 1e-300, 1e-12, 1e-7, 9.99e-4, 1e-3, 1.001e-3, 0.1})
        for (int k = 0; k < 50; ++k) {
            const double a = u(rng);
            check(a + d, a - d, angle(rng));
        }
    expectNear(tensorExp(Tensor2(0, 0, 0)), Tensor2::identity(), 0);
}

TEST(MeshMetric, ExactAtVerticesAndLogEuclideanInside) {
    const TriMesh mesh = squareMesh(4);
    std::vector<Tensor2> t;
    for (const Point2& p : mesh.vertices) t.push_back(Tensor2::fromEigen(1 + p.x(), 4 + 10 * p.y(), p.x() - p.y()));
    const MeshMetric m(mesh, t);
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) expectNear(m.at(mesh.vertices[v]), t[v], 1e-10);
    // Centre of triangle 0: exp of the mean of the logs of its corners.
    const auto& tri = mesh.triangles[0];
    const Point2 c = (mesh.vertices[tri[0]] + mesh.vertices[tri[1]] + mesh.vertices[tri[2]]) / 3;
    const Tensor2 expected =
        tensorExp((tensorLog(t[tri[0]]) + tensorLog(t[tri[1]]) + tensorLog(t[tri[2]])) * (1.0 / 3));
    expectNear(m.at(c), expected, 1e-10);
    const MeshLocation loc = m.locate(c);
    EXPECT_EQ(loc.triangle, 0);
    EXPECT_NEAR(loc.barycentric[1], 1.0 / 3, 1e-12);
}

TEST(MeshMetric, IsotropicSizesInterpolateGeometrically) {
    // Sizes 1 and 4 at the ends of an edge: the midpoint has size 2 (geometric mean), where the
    // entry-wise mean of the tensors would give 1 / sqrt((1 + 1/16) / 2) = 1.37.
    TriMesh mesh;
    mesh.vertices = {{0, 0}, {1, 0}, {0, 1}};
    mesh.triangles = {{0, 1, 2}};
    const MeshMetric m(mesh, {Tensor2::isotropic(1), Tensor2::isotropic(0.25), Tensor2::isotropic(1)});
    expectNear(m.at({0.5, 0}), Tensor2::isotropic(0.5), 1e-12);
}

TEST(MeshMetric, OutsideTakesTheNearestVertex) {
    const TriMesh mesh = squareMesh(3);
    std::vector<Tensor2> t;
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) t.push_back(Tensor2::isotropic(1.0 + double(v)));
    const MeshMetric m(mesh, t);
    EXPECT_EQ(m.locate({1.5, 0.5}).triangle, -1);
    EXPECT_EQ(m.nearestVertex({1.5, 0.01}), 3);
    expectNear(m.at({1.5, 0.01}), t[3], 0);
    expectNear(m.at({-7, 40}), t[12], 0);  // far away: vertex (0, 1)
    // Brute force agrees with the bucket search everywhere around the mesh.
    for (double x = -0.6; x < 1.6; x += 0.137)
        for (double y = -0.6; y < 1.6; y += 0.113) {
            double best = 1e300;
            for (const Point2& q : mesh.vertices) best = std::min(best, (q - Point2(x, y)).norm());
            EXPECT_DOUBLE_EQ((mesh.vertices[std::size_t(m.nearestVertex({x, y}))] - Point2(x, y)).norm(), best);
        }
}

TEST(MeshMetric, LocateFindsEveryPointOfANonConvexMesh) {
    const TriMesh mesh = lShapeMesh();
    const MeshMetric m(mesh, std::vector<Tensor2>(mesh.vertices.size(), Tensor2::identity()));
    for (double x = 0.01; x < 1; x += 0.05)
        for (double y = 0.01; y < 1; y += 0.05) {
            const MeshLocation loc = m.locate({x, y});
            EXPECT_EQ(loc.triangle >= 0, !(x > 0.5 && y > 0.5)) << x << " " << y;
            if (loc.triangle < 0) continue;
            const auto& tri = mesh.triangles[std::size_t(loc.triangle)];
            Point2 back(0, 0);
            for (int k = 0; k < 3; ++k) back += loc.barycentric[k] * mesh.vertices[tri[k]];
            EXPECT_NEAR((back - Point2(x, y)).norm(), 0, 1e-12);
        }
}

TEST(MeshMetric, ToGridSamplesTheInterpolant) {
    const TriMesh mesh = squareMesh(5);
    std::vector<Tensor2> t;
    for (const Point2& p : mesh.vertices) t.push_back(Tensor2::fromSizes(0.004 + 0.1 * p.x(), 0.05, 0.3));
    const MeshMetric m(mesh, t);
    const GridGeometry g = m.canvasFor();
    EXPECT_EQ(g.origin, Point2(0, 0));
    EXPECT_NEAR(g.spacing, 0.002, 1e-12);  // half the finest size 0.004
    EXPECT_EQ(g.width, 501);
    EXPECT_EQ(m.canvasFor(0.25).width, 5);  // a given spacing is used as it is
    const MeshMetric coarse(mesh, std::vector<Tensor2>(mesh.vertices.size(), Tensor2::identity()));
    EXPECT_NEAR(coarse.canvasFor().spacing, 1.0 / 256, 1e-15);  // at most side / 256
    const MetricField f = m.toGrid(g);
    f.validate();
    for (std::size_t i = 0; i < f.tensors().size(); i += 37) expectNear(f.node(i), m.at(g.position(i)), 1e-9);
}

TEST(MeshMetric, ToGridEqualsTheInterpolantAtEveryNodeOfANonConvexMesh) {
    // On the L shape, nodes in the missing quarter take the
    // nearest vertex's tensor, nodes on edges and vertices either neighbour's (the same) value.
    const TriMesh mesh = lShapeMesh();
    std::vector<Tensor2> t;
    for (const Point2& p : mesh.vertices)
        t.push_back(Tensor2::fromSizes(0.01 + 0.2 * p.x() * p.y(), 0.05 + 0.1 * p.y(), p.x()));
    const MeshMetric m(mesh, t);
    const GridGeometry g = m.canvasFor(1.0 / 48);  // nodes on every vertex and edge of the 6 x 6 mesh
    const MetricField f = m.toGrid(g);
    for (std::size_t i = 0; i < f.tensors().size(); ++i) {
        const Tensor2 want = m.at(g.position(i));
        expectNear(f.node(i), want, 1e-12 * std::max(std::abs(want.m11), std::abs(want.m22)));
    }
}

TEST(MeshMetric, RejectsBadTensorsAndCounts) {
    const TriMesh mesh = squareMesh(1);
    EXPECT_THROW(MeshMetric(mesh, std::vector<Tensor2>(3)), InputError);
    std::vector<Tensor2> t(4);
    t[2] = Tensor2(1, 0, -1);
    try {
        MeshMetric(mesh, t, "m.sol");
        ADD_FAILURE();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("m.sol: the tensor (1.000000, 0.000000, -1.000000) at vertex 2"),
                  std::string::npos)
            << e.what();
    }
}
