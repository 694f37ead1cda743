#include "riemesh/refine/remeshing.hpp"

#include "riemesh/core/error.hpp"
#include "riemesh/core/mesh_quality.hpp"
#include "test_meshes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

using namespace riemesh;
using namespace riemesh::refine;
using core::Point2;

TEST(Remeshing, ConstantAnisotropicMetricOfRatio10) {
    // Unit-mesh edges of 0.1 along 30 degrees and 0.01 across: anisotropy ratio 10.
    const core::MetricField metric = testmesh::constantMetric(core::Tensor2::fromSizes(0.1, 0.01, M_PI / 6));
    core::TriMesh mesh = testmesh::latticeSquare(10);  // isotropic start, h = 0.1
    const core::TriMesh start = mesh;
    core::QualityOptions qo;
    qo.targetLength = 1;
    const core::QualityReport before = core::measureQuality(mesh, &metric, qo);
    RemeshOptions o;
    o.targetLength = 1;
    o.maxIterations = 12;
    const RemeshResult r = remesh(mesh, &metric, o);
    const core::QualityReport after = core::measureQuality(mesh, &metric, qo);
    std::printf(
        "ratio 10: %zu -> %zu triangles, edges near target %.3f -> %.3f, mean q %.3f -> %.3f, min q %.3f, "
        "%d rounds (%s)\n",
        before.triangleCount, after.triangleCount, before.shareEdgesNearTarget, after.shareEdgesNearTarget,
        before.q.mean, after.q.mean, after.q.min, r.iterations, toString(r.stop));
    EXPECT_GE(after.shareEdgesNearTarget, 0.95);
    EXPECT_GE(after.q.mean, 0.90);
    testmesh::expectConforming(start, mesh, {{0, 0}, {1, 0}, {1, 1}, {0, 1}});
    ASSERT_FALSE(r.rounds.empty());
    EXPECT_EQ(r.rounds.back().triangles, mesh.triangles.size());
}

TEST(Remeshing, InteriorSplitsAtTheMetricMidpoint) {
    // Quad [0,10] x [0,5] cut along the diagonal (0,0)-(10,5); isotropic metric of size 1 / (1 + x),
    // so a length element (1 + x) ds: only the diagonal (length ~67) exceeds the limit 62, and its
    // metric midpoint lies where x + x^2 / 2 = 30, x = sqrt(61) - 1 ~ 6.81, not at x = 5.
    core::GridGeometry g;
    g.width = 111;
    g.height = 56;
    g.spacing = 0.1;
    core::Grid2<core::Tensor2> t(g);
    for (int r = 0; r < g.height; ++r)
        for (int c = 0; c < g.width; ++c) {
            const double w = 1 + g.position(r, c).x();
            t(r, c) = core::Tensor2(w * w, 0, w * w);
        }
    const core::MetricField metric(std::move(t));
    core::TriMesh mesh;
    mesh.vertices = {{0, 0}, {10, 0}, {10, 5}, {0, 5}};
    mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
    HalfEdgeMesh m(mesh);
    ASSERT_EQ(splitLongEdges(m, &metric, 62, 64), 1u);
    ASSERT_EQ(m.vertexSlots(), 5);
    const Point2 mid = m.position(4);
    EXPECT_NEAR(mid.x(), std::sqrt(61.0) - 1, 0.02);
    EXPECT_NEAR(mid.y(), mid.x() / 2, 1e-9);  // on the diagonal
    EXPECT_NEAR(core::integratedLength(metric, {0, 0}, mid, 64), core::integratedLength(metric, mid, {10, 5}, 64),
                0.05);
}

TEST(Remeshing, IsotropicTargetLength) {
    core::TriMesh mesh = testmesh::squareWithHole(5, 0.4, 0.6);
    const core::TriMesh start = mesh;
    RemeshOptions o;
    o.targetLength = 0.05;
    const RemeshResult r = remesh(mesh, nullptr, o);
    core::QualityOptions qo;
    qo.targetLength = 0.05;
    const core::QualityReport q = core::measureQuality(mesh, nullptr, qo);
    EXPECT_GE(q.shareEdgesNearTarget, 0.95);
    EXPECT_GE(q.q.mean, 0.85);
    EXPECT_NE(r.rounds.size(), 0u);
    testmesh::expectConforming(start, mesh,
                               {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.4, 0.4}, {0.6, 0.4}, {0.6, 0.6}, {0.4, 0.6}});
}

// The step-wise contract: step() before init() throws std::logic_error, done() is false before
// init(), and run() on a fresh object (it calls init() itself) equals init() + step() until done().
TEST(Remeshing, StepWiseAndOneShotAgree) {
    const core::MetricField metric = testmesh::constantMetric(core::Tensor2::fromSizes(0.2, 0.05, 0.3));
    const core::TriMesh start = testmesh::latticeSquare(6);
    RemeshOptions o;
    o.maxIterations = 4;
    HalfEdgeMesh a(start), b(start);
    Remesher oneShot(a, &metric, o);
    const RemeshResult ra = oneShot.run();
    Remesher stepWise(b, &metric, o);
    EXPECT_FALSE(stepWise.done());
    EXPECT_THROW(stepWise.step(), std::logic_error);
    EXPECT_EQ(b.toTriMesh().triangles, start.triangles) << "a refused step() must not edit anything";
    stepWise.init();
    while (!stepWise.done()) {
        stepWise.step();
        EXPECT_TRUE(core::checkMesh(b.toTriMesh()).ok());
    }
    EXPECT_EQ(ra.iterations, stepWise.result().iterations);
    const core::TriMesh ma = a.toTriMesh(), mb = b.toTriMesh();
    EXPECT_EQ(ma.vertices, mb.vertices);
    EXPECT_EQ(ma.triangles, mb.triangles);
}

TEST(Remeshing, RejectsBadOptions) {
    core::TriMesh mesh = testmesh::latticeSquare(3);
    RemeshOptions o;
    o.targetLength = 0;
    EXPECT_THROW(remesh(mesh, nullptr, o), core::InputError);
    o.targetLength = 1;
    o.splitRatio = 0.5;
    EXPECT_THROW(remesh(mesh, nullptr, o), core::InputError);
}

// Lattice edges of 0.68 L: every boundary edge is short, and collapsing a boundary vertex would
// make a 1.36 L edge, over the rounds' 4/3 L limit, so the rounds leave them. The band pass
// collapses them (1.36 L is inside [L / sqrt 2, L sqrt 2]), the kept vertex in the middle of the
// curve piece: afterwards no boundary edge is outside the band.
TEST(Remeshing, BandPassBringsShortCurveEdgesIntoTheBand) {
    const core::TriMesh start = testmesh::latticeSquare(10);
    const double L = 0.1 / 0.68, lo = L / std::sqrt(2.0), hi = L * std::sqrt(2.0);
    const auto outsideOnBoundary = [&](const core::TriMesh& m) {
        int n = 0;
        for (const auto& [a, b] : testmesh::boundaryEdges(m)) {
            const double len = (m.vertices[std::size_t(b)] - m.vertices[std::size_t(a)]).norm();
            n += len < lo || len > hi;
        }
        return n;
    };
    RemeshOptions o;
    o.targetLength = L;
    for (const bool band : {false, true}) {
        core::TriMesh mesh = start;
        o.bandPass = band;
        remesh(mesh, nullptr, o);
        ASSERT_TRUE(core::checkMesh(mesh).ok());
        testmesh::expectConforming(start, mesh, {{0, 0}, {1, 0}, {1, 1}, {0, 1}});
        if (band)
            EXPECT_EQ(outsideOnBoundary(mesh), 0);
        else
            EXPECT_GT(outsideOnBoundary(mesh), 0) << "the case no longer needs the band pass";
    }
}

// The band pass after the last round only collapses, splits and moves where fewer edges end up
// outside the band: on an anisotropic metric the share of edges in the band rises, the worst
// quality stays above its floor.
TEST(Remeshing, BandPassRaisesTheShareOfUnitEdges) {
    const core::MetricField metric = testmesh::constantMetric(core::Tensor2::fromSizes(0.1, 0.01, M_PI / 6));
    const core::TriMesh start = testmesh::latticeSquare(10);
    core::QualityOptions qo;
    qo.targetLength = 1;
    RemeshOptions o;
    o.maxIterations = 12;
    double share[2] = {0, 0}, worst[2] = {0, 0};
    for (const bool band : {false, true}) {
        core::TriMesh mesh = start;
        o.bandPass = band;
        remesh(mesh, &metric, o);
        ASSERT_TRUE(core::checkMesh(mesh).ok());
        testmesh::expectConforming(start, mesh, {{0, 0}, {1, 0}, {1, 1}, {0, 1}});
        const core::QualityReport q = core::measureQuality(mesh, &metric, qo);
        share[band] = q.shareEdgesNearTarget;
        worst[band] = q.q.min;
    }
    std::printf("band pass: edges near target %.4f -> %.4f, min q %.3f -> %.3f\n", share[0], share[1], worst[0],
                worst[1]);
    EXPECT_GT(share[1], share[0]);
    EXPECT_GE(worst[1], std::min(worst[0], o.relocateQuality));
}
