/// Every optimisation step on domains with holes: no inverted triangle, boundary vertices
/// stay on the input's boundary polyline, corners stay put.

#include "riemesh/core/mesh_quality.hpp"
#include "riemesh/refine/angle_bounds.hpp"
#include "riemesh/refine/edge_flips.hpp"
#include "riemesh/refine/remeshing.hpp"
#include "riemesh/refine/smoothing.hpp"
#include "test_meshes.hpp"

#include <gtest/gtest.h>

using namespace riemesh;
using namespace riemesh::refine;
using core::Point2;

namespace {

struct Domain {
    const char* name;
    core::TriMesh mesh;
    std::vector<Point2> corners;
    double areaTol;  ///< relative area a step may lose by chords across a curved boundary
};

std::vector<Domain> domains() {
    core::TriMesh square = testmesh::squareWithHole(10, 0.3, 0.7);
    testmesh::jitterInterior(square, 0.035, 11);
    core::TriMesh ring = testmesh::annulus(4, 32, 0.5, 1.0);
    testmesh::jitterInterior(ring, 0.03, 12);
    return {{"square with a square hole", square,
             {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.3, 0.3}, {0.7, 0.3}, {0.7, 0.7}, {0.3, 0.7}}, 1e-12},
            {"annulus", ring, {}, 0.02}};
}

}  // namespace

TEST(BoundaryConformity, SmoothingStepByStep) {
    for (const Domain& d : domains())
        for (SmoothingMethod method : {SmoothingMethod::Odt, SmoothingMethod::Cpt}) {
            SCOPED_TRACE(d.name);
            HalfEdgeMesh m(d.mesh);
            SmoothingOptions o;
            o.method = method;
            o.maxIterations = 15;
            Smoother s(m, nullptr, o);
            s.init();
            while (s.step()) testmesh::expectConforming(d.mesh, m.toTriMesh(), d.corners, d.areaTol);
            EXPECT_GT(s.result().moves, 0u);
        }
}

TEST(BoundaryConformity, AnisotropicSmoothingAndFlips) {
    const core::MetricField metric = testmesh::constantMetric(core::Tensor2::fromEigen(1, 25, 0.6));
    for (const Domain& d : domains()) {
        SCOPED_TRACE(d.name);
        core::TriMesh mesh = d.mesh;
        smoothMesh(mesh, &metric, {});
        testmesh::expectConforming(d.mesh, mesh, d.corners, d.areaTol);
        flipEdges(mesh, &metric);
        FlipOptions valence;
        valence.criterion = FlipCriterion::Valence;
        flipEdges(mesh, &metric, valence);
        testmesh::expectConforming(d.mesh, mesh, d.corners, d.areaTol);
    }
}

TEST(BoundaryConformity, RemeshingIsotropicAndAnisotropic) {
    const core::MetricField aniso = testmesh::constantMetric(core::Tensor2::fromSizes(0.08, 0.02, 0.4));
    for (const Domain& d : domains()) {
        SCOPED_TRACE(d.name);
        for (const core::MetricField* metric : {static_cast<const core::MetricField*>(nullptr), &aniso}) {
            core::TriMesh mesh = d.mesh;
            RemeshOptions o;
            o.targetLength = metric ? 1.0 : 0.06;
            remesh(mesh, metric, o);
            testmesh::expectConforming(d.mesh, mesh, d.corners, d.areaTol);
            core::QualityOptions qo;
            qo.targetLength = o.targetLength;
            EXPECT_GE(core::measureQuality(mesh, metric, qo).shareEdgesNearTarget, 0.9);
        }
    }
}

TEST(BoundaryConformity, AngleRepair) {
    for (const Domain& d : domains()) {
        SCOPED_TRACE(d.name);
        core::TriMesh mesh = d.mesh;
        AngleBoundsOptions o;
        o.minAngleDeg = 30;
        o.maxAngleDeg = 100;
        const AngleBoundsResult r = removeBadAngles(mesh, nullptr, o);
        testmesh::expectConforming(d.mesh, mesh, d.corners, d.areaTol);
        EXPECT_GT(r.badBefore, 0u);
        EXPECT_LT(r.badAfter, r.badBefore);
    }
}
