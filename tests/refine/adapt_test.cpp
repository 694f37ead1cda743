#include "riemesh/core/error.hpp"
#include "riemesh/core/mesh_quality.hpp"
#include "riemesh/refine/adapt.hpp"

#include "../core/square_mesh.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

using namespace riemesh;

namespace {

double front(const core::Point2& p) { return std::tanh(50 * (p.x() * p.x() + p.y() * p.y() - 0.25)); }

/// L2 norm of f minus its linear interpolant on `mesh` (midpoint rule on 36 sub-triangles each).
template <class F>
double l2Error(const core::TriMesh& mesh, F&& f) {
    constexpr int k = 6;
    double sum = 0;
    for (const auto& t : mesh.triangles) {
        const core::Point2 a = mesh.vertices[std::size_t(t[0])], b = mesh.vertices[std::size_t(t[1])],
                           c = mesh.vertices[std::size_t(t[2])];
        const double fa = f(a), fb = f(b), fc = f(c);
        double s = 0;
        int n = 0;
        for (int i = 0; i < k; ++i)
            for (int j = 0; i + j < k; ++j)
                for (int up = 0; up < 2; ++up) {
                    if (up && i + j == k - 1) continue;
                    const double u = (i + (up ? 2.0 : 1.0) / 3) / k, v = (j + (up ? 2.0 : 1.0) / 3) / k;
                    const double e = f((1 - u - v) * a + u * b + v * c) - ((1 - u - v) * fa + u * fb + v * fc);
                    s += e * e;
                    ++n;
                }
        sum += 0.5 * std::abs(core::orient2d(a, b, c)) * s / n;
    }
    return std::sqrt(sum);
}

refine::AdaptResult adaptStep(const core::TriMesh& mesh, const refine::AdaptOptions& o) {
    std::vector<double> u;
    for (const core::Point2& p : mesh.vertices) u.push_back(front(p));
    return refine::adaptMesh(mesh, u, {}, o);
}

}  // namespace

TEST(Adapt, BoundaryDomainKeepsCornersAndMarkerChangesOnly) {
    core::TriMesh mesh = test::squareMesh(8);
    // Bottom side: marker 2 on its left half, 5 on its right half; the rest unmarked (1).
    for (int j = 0; j < 8; ++j) mesh.edges.push_back({j, j + 1, j < 4 ? 2 : 5});
    const core::Domain d = refine::boundaryDomain(mesh);
    ASSERT_EQ(d.vertices().size(), 5u);
    EXPECT_NEAR(d.area(), 1, 1e-12);
    int two = 0, five = 0, one = 0;
    for (const core::DomainSegment& s : d.segments()) {
        two += s.marker == 2;
        five += s.marker == 5;
        one += s.marker == 1;
    }
    EXPECT_EQ(two, 1);
    EXPECT_EQ(five, 1);
    EXPECT_EQ(one, 3);
    // A loop that is not straight keeps its vertices unless the tolerance allows dropping them.
    core::TriMesh fan;
    fan.vertices.push_back({0, 0});
    for (int k = 0; k < 24; ++k) fan.vertices.push_back({std::cos(k * M_PI / 12), std::sin(k * M_PI / 12)});
    for (int k = 0; k < 24; ++k) fan.triangles.push_back({0, 1 + k, 1 + (k + 1) % 24});
    EXPECT_EQ(refine::boundaryDomain(fan).vertices().size(), 24u);
    const double sagitta = 1 - std::cos(M_PI / 12);  // of a chord over two edges
    EXPECT_LT(refine::boundaryDomain(fan, 1.01 * sagitta).vertices().size(), 24u);
}

TEST(Adapt, BoundaryDomainFindsHoles) {
    core::TriMesh mesh = test::squareMesh(6);
    std::vector<std::array<int, 3>> kept;
    for (const auto& t : mesh.triangles) {
        const core::Point2 c =
            (mesh.vertices[std::size_t(t[0])] + mesh.vertices[std::size_t(t[1])] + mesh.vertices[std::size_t(t[2])]) /
            3.0;
        if (std::abs(c.x() - 0.5) > 1.0 / 6 || std::abs(c.y() - 0.5) > 1.0 / 6) kept.push_back(t);
    }
    mesh.triangles = kept;
    const core::Domain d = refine::boundaryDomain(mesh);
    EXPECT_EQ(d.holeCount(), 1u);
    EXPECT_EQ(d.vertices().size(), 8u);  // the corners of both squares
    EXPECT_NEAR(d.area(), 1 - 1.0 / 9, 1e-12);
}

TEST(Adapt, SplitSegmentsGivesPiecesOfUnitMetricLength) {
    core::Grid2<core::Tensor2> t(core::GridGeometry{11, 11, {0, 0}, 0.1});
    for (std::size_t i = 0; i < t.size(); ++i) t[i] = core::Tensor2(100.0 * 100.0, 0, 20.0 * 20.0);
    const core::MetricField metric(std::move(t));
    const core::Domain d = refine::splitSegments(refine::boundaryDomain(test::squareMesh(3)), metric);
    EXPECT_EQ(d.segments().size(), 2u * 100 + 2 * 20);
    for (const core::DomainSegment& s : d.segments())
        EXPECT_NEAR(core::integratedLength(metric, d.vertices()[std::size_t(s.a)], d.vertices()[std::size_t(s.b)], 1),
                    1, 1e-9);
    EXPECT_THROW(refine::splitSegments(d, metric, 0), core::InputError);
}

TEST(Adapt, SharpFrontGivesTheTargetCountAUnitMeshAndTheTargetError) {
    refine::AdaptOptions o;
    o.metric.vertices = 1000;
    o.gradation = 1.5;
    core::TriMesh mesh = test::squareMesh(24);
    refine::AdaptResult r;
    for (int step = 0; step < 2; ++step) {
        r = adaptStep(mesh, o);
        mesh = r.mesh;
    }
    // The graded metric is rescaled to predict N; the mesh follows it (BAMG's figures: within
    // 5 % of N, 99 % unit edges, mean quality 0.95).
    EXPECT_NEAR(r.predictedVertices, 1000, 5);
    EXPECT_NEAR(double(mesh.vertices.size()), 1000, 50);
    EXPECT_GE(r.unitEdgeShare, 0.99);
    EXPECT_GE(r.meanQuality, 0.95);
    EXPECT_GE(r.minQuality, 0.5);
    // A target error instead: the achieved L2 error of the analytic field is near it.
    const double e = 6e-4;
    refine::AdaptOptions byError = o;
    byError.metric.error = e;
    const refine::AdaptResult s = adaptStep(mesh, byError);
    EXPECT_LE(s.predictedError, e * (1 + 1e-3));  // the gradation only lowers it
    const double achieved = l2Error(s.mesh, front);
    EXPECT_GT(achieved, 0.7 * e);
    EXPECT_LT(achieved, 0.95 * e);
}

TEST(Adapt, RemeshingTheInputMeshAlsoGivesTheTargetCountAndAUnitMesh) {
    refine::AdaptOptions o;
    o.metric.vertices = 1000;
    o.gradation = 1.5;
    o.method = refine::AdaptMethod::Remesh;
    core::TriMesh mesh = test::squareMesh(24);
    refine::AdaptResult r;
    for (int step = 0; step < 2; ++step) {
        r = adaptStep(mesh, o);
        mesh = r.mesh;
    }
    ASSERT_TRUE(r.remesh.has_value());
    EXPECT_TRUE(r.remesh->checkAfter.ok());
    EXPECT_NEAR(double(mesh.vertices.size()), 1000, 50);
    EXPECT_GE(r.unitEdgeShare, 0.99);
    EXPECT_GE(r.meanQuality, 0.95);
    EXPECT_GE(r.minQuality, 0.5);
    EXPECT_EQ(refine::parseAdaptMethod("remesh"), refine::AdaptMethod::Remesh);
    EXPECT_THROW(refine::parseAdaptMethod("mmg"), core::InputError);
}

namespace {

/// The square mesh bent into the quarter annulus 0.5 <= r <= 1, 0 <= theta <= pi / 2 (x -> r,
/// y -> theta): two of its sides are arcs, polylines of the input's boundary vertices.
core::TriMesh quarterAnnulus(int n) {
    core::TriMesh m = test::squareMesh(n);
    for (core::Point2& p : m.vertices) {
        const double r = 0.5 + 0.5 * p.x(), t = p.y() * M_PI / 2;
        p = {r * std::cos(t), r * std::sin(t)};
    }
    return m;
}

/// The boundary edges of a mesh (edges of one triangle) as point pairs.
std::vector<std::pair<core::Point2, core::Point2>> boundarySegments(const core::TriMesh& m) {
    std::map<std::pair<int, int>, int> count;
    for (const auto& t : m.triangles)
        for (int k = 0; k < 3; ++k) ++count[{std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])}];
    std::vector<std::pair<core::Point2, core::Point2>> out;
    for (const auto& [e, c] : count)
        if (c == 1) out.push_back({m.vertices[std::size_t(e.first)], m.vertices[std::size_t(e.second)]});
    return out;
}

double distanceToPolyline(const core::Point2& p, const std::vector<std::pair<core::Point2, core::Point2>>& edges) {
    double best = INFINITY;
    for (const auto& [a, b] : edges) {
        const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
        best = std::min(best, (p - (a + t * (b - a))).norm());
    }
    return best;
}

}  // namespace

TEST(Adapt, CoarseLevelsCoarsenFirstAndKeepTheBoundaryAndConformity) {
    // A uniform mesh of a curved domain, and a field whose metric wants most vertices on a front:
    // the first coarse level removes most of the input, the result is valid, its boundary
    // vertices all lie on the input's boundary (arcs included) and the corners are kept. The
    // coarse levels collapse boundary ears (a curve vertex with a single triangle), which once
    // left the apex with a handle into the deleted triangle: on the 1/128 canvas that read out
    // of bounds and aborted (whether it crashes depends on the memory layout; the deterministic
    // checks are in mesh_topology_test).
    const core::TriMesh mesh = quarterAnnulus(30);
    std::vector<double> u;
    for (const core::Point2& p : mesh.vertices) u.push_back(std::tanh(30 * (p.squaredNorm() - 0.5625)));
    const auto input = boundarySegments(mesh);
    for (const double spacing : {0.0, 1.0 / 128}) {
        SCOPED_TRACE("canvas spacing " + std::to_string(spacing));
        refine::AdaptOptions o;
        o.metric.vertices = 600;
        o.gradation = 1.5;
        o.canvasSpacing = spacing;
        o.method = refine::AdaptMethod::Remesh;
        const refine::AdaptResult r = refine::adaptMesh(mesh, u, {}, o);
        ASSERT_TRUE(r.remesh.has_value());
        ASSERT_EQ(r.remesh->coarseRemesh.size(), o.coarseLevels.size());
        EXPECT_LT(r.remesh->coarseRemesh.front().rounds.front().triangles, mesh.triangles.size() / 4);
        EXPECT_TRUE(r.remesh->checkAfter.ok());
        EXPECT_NEAR(double(r.mesh.vertices.size()), 600, 60);
        for (const auto& [a, b] : boundarySegments(r.mesh)) {
            EXPECT_LT(distanceToPolyline(a, input), 1e-12);
            EXPECT_LT(distanceToPolyline(b, input), 1e-12);
        }
        for (const core::Point2& corner :
             {core::Point2(0.5, 0), core::Point2(1, 0), core::Point2(0, 1), core::Point2(0, 0.5)})
            EXPECT_TRUE(std::any_of(r.mesh.vertices.begin(), r.mesh.vertices.end(),
                                    [&](const core::Point2& p) { return (p - corner).norm() < 1e-12; }));
        // Bad coarse lengths are refused.
        refine::MeshOptimizationOptions bad = o.mesher.steps;
        bad.coarseRemeshLengths = {4, 0};
        core::TriMesh copy = mesh;
        EXPECT_THROW(refine::optimizeMesh(copy, &r.gridMetric, bad), core::InputError);
    }
}

TEST(Adapt, MeshCanvasSpacingIsHalfTheLargerOfTheFinestSizeAndTheShortestEdge) {
    const core::TriMesh mesh = test::squareMesh(200);  // edges of 0.005 (and diagonals)
    const auto spacingFor = [&](double finest) {
        std::vector<core::Tensor2> t;
        for (const core::Point2& p : mesh.vertices)
            t.push_back(core::Tensor2::fromSizes(finest + 0.1 * p.x(), 0.05, 0.3));
        return refine::meshCanvasSpacing(core::MeshMetric(mesh, t));
    };
    EXPECT_NEAR(spacingFor(0.004), 0.0025, 1e-12);    // the edges bound it: half of 0.005
    EXPECT_NEAR(spacingFor(1e-6), 0.0025, 1e-12);     // however small the sizes
    EXPECT_NEAR(spacingFor(0.006), 0.003, 1e-12);     // sizes above the edges: half the finest size
    EXPECT_NEAR(spacingFor(0.02), 1.0 / 256, 1e-15);  // but at most side / 256
}
