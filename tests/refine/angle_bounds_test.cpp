#include "riemesh/refine/angle_bounds.hpp"

#include "riemesh/core/error.hpp"
#include "riemesh/core/mesh_quality.hpp"
#include "test_meshes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

using namespace riemesh;
using namespace riemesh::refine;

TEST(AngleBounds, RemovesSmallAndLargeAngles) {
    core::TriMesh mesh = testmesh::latticeSquare(14);
    testmesh::jitterInterior(mesh, 0.4 / 14, 21);
    const core::QualityReport before = core::measureQuality(mesh, nullptr);
    const core::TriMesh start = mesh;
    AngleBoundsOptions o;
    o.minAngleDeg = 30;
    o.maxAngleDeg = 100;
    const AngleBoundsResult r = removeBadAngles(mesh, nullptr, o);
    const core::QualityReport after = core::measureQuality(mesh, nullptr);
    std::printf(
        "angles [30, 100]: %zu -> %zu bad triangles, min angle %.1f -> %.1f, max angle %.1f -> %.1f, %d rounds (%s)\n",
        r.badBefore, r.badAfter, before.minAngleDeg.min, after.minAngleDeg.min, before.maxAngleDeg.max,
        after.maxAngleDeg.max, r.iterations, toString(r.stop));
    // The bad triangles counted here, from the angles of the meshes themselves.
    const std::size_t badBefore = testmesh::countBadAngles(start, 30, 100),
                      badAfter = testmesh::countBadAngles(mesh, 30, 100);
    EXPECT_GT(badBefore, 20u);
    EXPECT_LE(badAfter, badBefore / 10);
    EXPECT_EQ(r.badBefore, badBefore);
    EXPECT_EQ(r.badAfter, badAfter);
    EXPECT_GT(after.minAngleDeg.min, before.minAngleDeg.min);
    EXPECT_LT(after.maxAngleDeg.max, before.maxAngleDeg.max);
    testmesh::expectConforming(start, mesh, {{0, 0}, {1, 0}, {1, 1}, {0, 1}});
    EXPECT_EQ(HalfEdgeMesh(mesh).liveTriangles(), mesh.triangles.size());
}

TEST(AngleBounds, RejectsImpossibleBounds) {
    core::TriMesh mesh = testmesh::latticeSquare(3);
    AngleBoundsOptions o;
    o.minAngleDeg = 70;
    EXPECT_THROW(removeBadAngles(mesh, nullptr, o), core::InputError);
}

// The local rounds against the whole-mesh rounds on a lattice with a few distorted spots (and
// the half triangles along its sides): the local pass leaves no more triangles outside the window
// than the global one, its running count of bad triangles is exact (it re-measures only what it
// changed), and it moves no vertex far from a triangle that was bad at the start.
TEST(AngleBounds, LocalRoundsMatchWholeMeshRounds) {
    for (const bool anisotropic : {false, true}) {
        // metric diag(4, 1): the lattice with x halved is the same lattice in the metric
        const core::MetricField metric = testmesh::constantMetric(core::Tensor2(4, 0, 1));
        const core::MetricField* m = anisotropic ? &metric : nullptr;
        const double sx = anisotropic ? 0.5 : 1;
        core::TriMesh unit = testmesh::latticeSquare(40);
        const double h = 1.0 / 40;
        for (const Point2& s : {Point2(0.2, 0.3), Point2(0.7, 0.2), Point2(0.5, 0.5), Point2(0.3, 0.8)}) {
            std::size_t best = 0;
            for (std::size_t v = 0; v < unit.vertices.size(); ++v)
                if ((unit.vertices[v] - s).norm() < (unit.vertices[best] - s).norm()) best = v;
            unit.vertices[best].y() += 0.42 * h;
        }
        std::vector<Point2> badCentres;  // in the unit (metric) frame
        for (std::size_t t = 0; t < unit.triangles.size(); ++t) {
            const auto a = testmesh::anglesDeg(unit, t);
            if (*std::min_element(a.begin(), a.end()) < 35 || *std::max_element(a.begin(), a.end()) > 110) {
                const auto& x = unit.triangles[t];
                badCentres.push_back((unit.vertices[std::size_t(x[0])] + unit.vertices[std::size_t(x[1])] +
                                      unit.vertices[std::size_t(x[2])]) /
                                     3.0);
            }
        }
        core::TriMesh start = unit;
        for (Point2& p : start.vertices) p.x() *= sx;
        AngleBoundsOptions o;
        o.minAngleDeg = 35;
        o.maxAngleDeg = 110;
        const std::size_t bad0 = countBadAngles(HalfEdgeMesh(start), m, 35, 110);
        ASSERT_EQ(bad0, badCentres.size());
        core::TriMesh local = start, global = start;
        const AngleBoundsResult rl = removeBadAngles(local, m, o);
        o.local = false;
        const AngleBoundsResult rg = removeBadAngles(global, m, o);
        EXPECT_EQ(rl.badBefore, bad0);
        EXPECT_EQ(rg.badBefore, bad0);
        EXPECT_EQ(rl.badAfter, countBadAngles(HalfEdgeMesh(local), m, 35, 110));
        EXPECT_EQ(rg.badAfter, countBadAngles(HalfEdgeMesh(global), m, 35, 110));
        EXPECT_LE(rl.badAfter, rg.badAfter);
        EXPECT_LT(rl.badAfter, bad0);
        std::printf("angles [35, 110], %s: %zu -> %zu bad (local, %d rounds), %zu (whole mesh, %d rounds)\n",
                    anisotropic ? "metric diag(4, 1)" : "Euclidean", bad0, rl.badAfter, rl.iterations, rg.badAfter,
                    rg.iterations);
        testmesh::expectConforming(start, local, {{0, 0}, {sx, 0}, {sx, 1}, {0, 1}});
        EXPECT_TRUE(core::checkMesh(local).ok());
        // Locality: a vertex that survived and moved lies within a few lattice steps of a bad triangle.
        std::size_t moved = 0;
        for (std::size_t v = 0; v < start.vertices.size(); ++v) {
            const int w = rl.vertexMap[v];
            if (w < 0 || local.vertices[std::size_t(w)] == start.vertices[v]) continue;
            ++moved;
            double nearest = 1e9;
            for (const Point2& c : badCentres) nearest = std::min(nearest, (unit.vertices[v] - c).norm());
            EXPECT_LT(nearest, 6 * h) << "vertex " << v << " moved far from every bad triangle";
        }
        EXPECT_GT(moved, 0u);
    }
}
